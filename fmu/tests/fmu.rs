//! The Mechanoreception FMU driven through its exported C functions, as an
//! importer drives it, checked against the estimator run directly and
//! against closed-form expectations (Eq. 22, A7).
#![allow(non_upper_case_globals)]

use conformance::fmi2::{Api, Harness};
use estimator::{Estimator, Input, Output, Params};
use fmi2::instance::Instance;
use fmi2::types::*;
use mechanoreception::variables::VARIABLES;
use mechanoreception::*;
use std::ptr;

mod support;
use support::vrs::*;

const P_ATM: f64 = 101_325.0;

fn vr(name: &str) -> u32 {
    fmi2::variables::by_name(VARIABLES, name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

static API: Api = conformance::fmi2_api!();

/// One Mechanoreception instance (the shared [`Harness`] with this FMU's
/// defaults and input/output helpers).
struct Fmu(Harness);

impl std::ops::Deref for Fmu {
    type Target = Harness;
    fn deref(&self) -> &Harness {
        &self.0
    }
}

impl Fmu {
    /// `c` is NULL if the FMU refused.
    fn with(resources: Option<&str>, guid: &str) -> Self {
        Fmu(Harness::try_new(&API, "mech", guid, resources, false))
    }
    fn new() -> Self {
        Fmu(Harness::new(&API, "mech", &guid(), None))
    }
    fn ready() -> Self {
        let f = Self::new();
        f.init();
        f
    }
    fn inputs(&self, p1: f64, p2: f64, inflate: bool, exhaust: bool, gravity: f64) {
        let vrs = [P1, P2, GRAVITY];
        self.ok(unsafe { fmi2SetReal(self.c, vrs.as_ptr(), 3, [p1, p2, gravity].as_ptr()) });
        self.ok(self.set_bool(VALVE_INFLATE, inflate));
        self.ok(self.set_bool(VALVE_EXHAUST, exhaust));
    }
    /// All outputs as bits (Reals) and 0/1 (Booleans).
    fn outputs(&self) -> Vec<u64> {
        let mut r = [0.0; 6];
        self.ok(unsafe { fmi2GetReal(self.c, REAL_OUTPUTS.as_ptr(), 6, r.as_mut_ptr()) });
        let mut b = [0; 5];
        self.ok(unsafe { fmi2GetBoolean(self.c, BOOL_OUTPUTS.as_ptr(), 5, b.as_mut_ptr()) });
        r.iter()
            .map(|x| x.to_bits())
            .chain(b.iter().map(|x| *x as u64))
            .collect()
    }
    fn model(&self) -> &Mechanoreception {
        unsafe { Instance::<Mechanoreception>::from_raw(self.c) }
            .unwrap()
            .model()
    }
}

fn bits(o: &Output<f64>) -> Vec<u64> {
    [o.y, o.y_dot, o.theta, o.x_f, o.F_e, o.stiffness]
        .iter()
        .map(|x| x.to_bits())
        .chain(
            [
                o.contact,
                o.contact_lost,
                o.stiffness_valid,
                o.leak_suspected,
                o.sensor_fault,
            ]
            .map(|b| b as u64),
        )
        .collect()
}

/// P2 that Eq. 22 (y = S (1 − P0/P2), isothermal) maps to displacement `y`.
fn p2_for(y: f64) -> f64 {
    let s = Params::<f64>::default().calib.S;
    P_ATM * s / (s - y)
}

#[test]
fn at_rest_the_linkage_sits_at_its_reference_pose() {
    let f = Fmu::ready();
    f.inputs(P_ATM, P_ATM, false, false, 0.0);
    f.ok(f.step(0.0, 0.1));
    let l = Params::<f64>::default().linkage;
    assert!(f.real(Y).abs() < 1e-12, "y = {}", f.real(Y));
    // Default linkage: y = 0 at theta = theta_0 = 90 deg, so x_f = x_tip.
    assert!(
        (f.real(THETA) - std::f64::consts::FRAC_PI_2).abs() < 1e-9,
        "theta = {}",
        f.real(THETA)
    );
    assert!((f.real(X_F) - l.x_tip).abs() < 1e-12);
    assert!(f.real(F_E).abs() < 1e-9, "F_e = {}", f.real(F_E));
    assert!(!f.boolean(CONTACT) && !f.boolean(SENSOR_FAULT));
}

#[test]
fn displacement_follows_boyles_law_and_the_linkage() {
    let f = Fmu::ready();
    f.inputs(P_ATM, P_ATM, true, false, 0.0);
    f.ok(f.step(0.0, 0.05)); // tare P0 at rest
    let y = 0.005;
    f.inputs(P_ATM, p2_for(y), true, false, 0.0);
    f.ok(f.step(0.05, 0.5));
    assert!((f.real(Y) - y).abs() < 1e-9, "y = {}", f.real(Y));
    // A7 inverted in closed form: w = y_C - y, cos(theta) = (L² - R² - w²) / (2 R w).
    let l = Params::<f64>::default().linkage;
    let w = l.y_C - y;
    let theta = ((l.L * l.L - l.R * l.R - w * w) / (2.0 * l.R * w)).acos();
    assert!(
        (f.real(THETA) - theta).abs() < 1e-6,
        "theta {} vs {theta}",
        f.real(THETA)
    );
    let x_f = l.l * (theta - l.theta_0).sin() + l.x_tip;
    assert!((f.real(X_F) - x_f).abs() < 1e-8);
}

/// Input of communication step `j` of the timing test: it changes every
/// step, so a lost or an extra internal period changes the result.
fn comm_input(j: usize) -> Input<f64> {
    let x = j as f64;
    Input {
        p1: 150_000.0 + 20_000.0 * (0.01 * x).sin(),
        p2: p2_for(0.004 * (0.003 * x).sin()),
        valve_inflate: j < 5000,
        valve_exhaust: false,
        gravity_dir: 1.0,
        dt: 1e-3,
    }
}

#[test]
fn ten_thousand_steps_of_0_3_ms_run_exactly_3000_periods() {
    let f = Fmu::ready();
    let mut t = 0.0;
    for j in 0..10_000 {
        let i = comm_input(j);
        f.inputs(i.p1, i.p2, i.valve_inflate, i.valve_exhaust, i.gravity_dir);
        f.ok(f.step(t, 0.3e-3));
        t += 0.3e-3;
    }
    assert!(
        (f.time() - 3.0).abs() <= 4.5e-16,
        "time off by {}",
        f.time() - 3.0
    );
    assert_eq!(f.model().clock.unwrap().ticks, 3000);
    // The estimator run directly: period k (at k ms) falls in the communication
    // step (j·0.3 ms, (j+1)·0.3 ms] with j = ceil(10k/3) − 1, whose input it uses.
    let mut est = Estimator::new(Params::<f64>::default()).unwrap();
    let mut out = est.output();
    for k in 1..=3000usize {
        out = est.step(&comm_input((10 * k).div_ceil(3) - 1));
    }
    assert_eq!(f.outputs(), bits(&out));
    // Shifted by one period the result differs, so the comparison has teeth.
    let mut est = Estimator::new(Params::<f64>::default()).unwrap();
    let mut shifted = est.output();
    for k in 1..=3000usize {
        shifted = est.step(&comm_input((10 * k).div_ceil(3).min(10_000) % 10_000));
    }
    assert_ne!(bits(&shifted), bits(&out));
}

/// Steps with varying inputs and step sizes; returns the outputs after each step.
fn drive(f: &Fmu, t0: f64, n: usize, seed: usize) -> Vec<Vec<u64>> {
    let mut t = t0;
    let mut all = Vec::new();
    for k in 0..n {
        let j = (k + seed) as f64;
        f.inputs(
            P_ATM + 40_000.0 * (0.05 * j).sin().abs(),
            p2_for(0.004 * (0.03 * j).sin()),
            k % 7 != 0,
            false,
            1.0,
        );
        let h = 0.7e-3 * (1 + (k + seed) % 4) as f64;
        f.ok(f.step(t, h));
        t += h;
        all.push(f.outputs());
    }
    all
}

#[test]
fn fmu_state_and_serialization_continue_bit_identically() {
    let f = Fmu::ready();
    drive(&f, 0.0, 300, 0);
    let t1 = f.time();
    let mut s: fmi2FMUstate = ptr::null_mut();
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut s) });
    let first = drive(&f, t1, 400, 300);
    f.ok(unsafe { fmi2SetFMUstate(f.c, s) });
    assert_eq!(f.time(), t1);
    assert_eq!(drive(&f, t1, 400, 300), first);

    let mut size = 0;
    f.ok(unsafe { fmi2SerializedFMUstateSize(f.c, s, &mut size) });
    let mut blob = vec![0u8; size];
    f.ok(unsafe { fmi2SerializeFMUstate(f.c, s, blob.as_mut_ptr() as *mut fmi2Byte, size) });
    let g = Fmu::ready();
    let mut s2: fmi2FMUstate = ptr::null_mut();
    g.ok(unsafe { fmi2DeSerializeFMUstate(g.c, blob.as_ptr() as *const fmi2Byte, size, &mut s2) });
    g.ok(unsafe { fmi2SetFMUstate(g.c, s2) });
    assert_eq!(drive(&g, t1, 400, 300), first);

    // A damaged copy is refused and leaves g usable from its last good state.
    let mut bad = blob.clone();
    bad[size / 2] ^= 0x40;
    let mut s3: fmi2FMUstate = ptr::null_mut();
    g.err(
        unsafe { fmi2DeSerializeFMUstate(g.c, bad.as_ptr() as *const fmi2Byte, size, &mut s3) },
        &["CRC-32"],
    );
    assert!(s3.is_null());
    g.ok(unsafe { fmi2SetFMUstate(g.c, s2) });
    assert_eq!(drive(&g, t1, 400, 300), first);

    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
    g.ok(unsafe { fmi2FreeFMUstate(g.c, &mut s2) });
}

#[test]
fn tunable_parameters_rebuild_the_estimator_and_keep_its_state() {
    let f = Fmu::ready();
    drive(&f, 0.0, 100, 0);
    let state = *f.model().est.as_ref().unwrap().state();
    f.ok(f.set_real(vr("observer.K_O"), 80.0));
    let est = f.model().est.as_ref().unwrap();
    assert_eq!(est.params().observer.K_O, 80.0);
    assert_eq!(*est.state(), state, "retuning must not reset the estimator");
    // A tunable value the estimator refuses: its message, and the old value stays.
    f.err(
        f.set_real(vr("detect.hysteresis"), 5.0),
        &[
            "fmi2SetReal",
            "detect.hysteresis (5 N) must be below detect.mu_cd (1 N)",
        ],
    );
    assert_eq!(
        f.real(vr("detect.hysteresis")),
        Params::<f64>::default().detect.hysteresis
    );
    assert_eq!(
        f.model().est.as_ref().unwrap().params().detect.hysteresis,
        Params::<f64>::default().detect.hysteresis
    );
}

/// `actuator.C_tube` changed while stepping takes effect at the next step:
/// from then on the FMU steps as an estimator built with the new value that
/// carries the state over, and not as one that kept the old value. The
/// tube's constants are built with the estimator (not per sample), so a
/// copy left over from the old value would show here.
#[test]
fn a_tube_conductance_set_while_stepping_takes_effect() {
    let (c_old, c_new) = (1e-8, 3e-9);
    let built_with = |c: f64| {
        let mut p = Params::<f64>::default();
        p.actuator.C_tube = c;
        Estimator::new(p).unwrap()
    };
    let f = Fmu::new();
    f.ok(f.set_real(vr("actuator.C_tube"), c_old));
    f.init();
    let mut old = built_with(c_old);
    let mut t = 0.0;
    let mut step = |f: &Fmu, j: usize| {
        // Inflating with P1 moving: the tube's drop is not zero.
        let i = comm_input(j);
        f.inputs(i.p1, i.p2, i.valve_inflate, i.valve_exhaust, i.gravity_dir);
        f.ok(f.step(t, 1e-3));
        t += 1e-3;
        i
    };
    for j in 0..300 {
        let i = step(&f, j);
        old.step(&i);
    }
    assert_eq!(f.outputs(), bits(&old.output()));
    f.ok(f.set_real(vr("actuator.C_tube"), c_new));
    assert_eq!(f.model().est.as_ref().unwrap().params().actuator.C_tube, c_new);
    let mut new = built_with(c_new);
    new.set_state(*old.state()).unwrap();
    let (mut o_new, mut o_old) = (new.output(), old.output());
    for j in 300..600 {
        let i = step(&f, j);
        o_new = new.step(&i);
        o_old = old.step(&i);
        assert_eq!(f.outputs(), bits(&o_new), "step {j}");
    }
    // The two conductances give different forces, so the comparison has teeth.
    assert_ne!(o_new.F_e.to_bits(), o_old.F_e.to_bits());
}

#[test]
fn fixed_parameters_and_outputs_cannot_be_set_while_stepping() {
    let f = Fmu::ready();
    f.err(
        f.set_real(vr("bellows.d"), 0.03),
        &[
            "'bellows.d'",
            "fixed parameter",
            "cannot be set after initialization",
        ],
    );
    let f = Fmu::ready();
    f.err(f.set_real(vr("observer.dt"), 2e-3), &["'observer.dt'"]);
    let f = Fmu::ready();
    f.err(f.set_bool(vr("gauge_inputs"), true), &["'gauge_inputs'"]);
    let f = Fmu::ready();
    f.err(f.set_real(Y, 0.0), &["'y'", "causality output"]);
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2SetBoolean(f.c, &CONTACT, 1, &fmi2True) },
        &["'contact'", "causality output"],
    );
}

#[test]
fn invalid_parameters_are_reported_at_exit_of_initialization() {
    let f = Fmu::new();
    f.ok(f.set_real(vr("linkage.L"), 0.015));
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.err(
        unsafe { fmi2ExitInitializationMode(f.c) },
        &[
            "fmi2ExitInitializationMode",
            "linkage.L (0.015 m) must exceed linkage.R (0.02 m)",
        ],
    );
    // Bounds of the table are checked at once.
    let f = Fmu::new();
    f.err(
        f.set_real(vr("bellows.mu"), 0.7),
        &["bellows.mu = 0.7 is above its maximum 0.5"],
    );
    let f = Fmu::new();
    f.err(
        unsafe { fmi2SetInteger(f.c, &vr("calib.spring_model"), 1, &3) },
        &["calib.spring_model = 3 is above its maximum 2"],
    );
}

#[test]
fn spring_model_switches_between_the_three_laws() {
    for code in 0..3 {
        let f = Fmu::new();
        f.ok(unsafe { fmi2SetInteger(f.c, &vr("calib.spring_model"), 1, &code) });
        f.init();
        let mut got = -1;
        f.ok(unsafe { fmi2GetInteger(f.c, &vr("calib.spring_model"), 1, &mut got) });
        assert_eq!(got, code);
        let kind = f.model().est.as_ref().unwrap().params().calib.spring_model;
        assert_eq!(mechanoreception::variables::spring_code(kind), code);
    }
}

#[test]
fn gauge_inputs_equal_absolute_inputs_plus_atmosphere() {
    let abs = Fmu::ready();
    let gauge = Fmu::new();
    gauge.ok(gauge.set_bool(vr("gauge_inputs"), true));
    gauge.init();
    let mut t = 0.0;
    for k in 0..200 {
        // Whole pascals: gauge + 101325 is exact in f64.
        let (g1, g2) = ((20_000 + 100 * k) as f64, (3 * k) as f64);
        abs.inputs(g1 + P_ATM, g2 + P_ATM, true, false, 1.0);
        gauge.inputs(g1, g2, true, false, 1.0);
        abs.ok(abs.step(t, 2e-3));
        gauge.ok(gauge.step(t, 2e-3));
        t += 2e-3;
        assert_eq!(abs.outputs(), gauge.outputs(), "step {k}");
    }
    assert!(
        abs.real(Y) > 1e-4,
        "the run must move the actuator (y = {})",
        abs.real(Y)
    );
}

#[test]
fn bad_pressure_samples_raise_sensor_fault_and_hold_the_output() {
    let f = Fmu::ready();
    f.inputs(P_ATM, P_ATM, true, false, 1.0);
    f.ok(f.step(0.0, 0.05));
    f.inputs(P_ATM, p2_for(0.003), true, false, 1.0);
    f.ok(f.step(0.05, 0.2));
    let y = f.real(Y);
    f.inputs(f64::NAN, p2_for(0.003), true, false, 1.0);
    f.ok(f.step(0.25, 0.01));
    assert!(f.boolean(SENSOR_FAULT));
    assert_eq!(f.real(Y), y);
    // A gravity direction outside [-1, 1] is refused at the FMI layer.
    f.err(
        f.set_real(GRAVITY, 2.0),
        &["gravity_dir = 2 is above its maximum 1"],
    );
}

#[test]
fn instances_do_not_share_state() {
    let a = Fmu::ready();
    let b = Fmu::ready();
    let c = Fmu::ready();
    // a and c get identical inputs, b different ones, interleaved.
    let mut t = 0.0;
    for k in 0..300 {
        let j = k as f64;
        a.inputs(
            P_ATM + 30_000.0,
            p2_for(0.002 * (0.02 * j).sin()),
            true,
            false,
            1.0,
        );
        b.inputs(P_ATM + 10_000.0, p2_for(-0.003), true, false, 0.0);
        c.inputs(
            P_ATM + 30_000.0,
            p2_for(0.002 * (0.02 * j).sin()),
            true,
            false,
            1.0,
        );
        a.ok(a.step(t, 1e-3));
        b.ok(b.step(t, 1e-3));
        c.ok(c.step(t, 1e-3));
        t += 1e-3;
    }
    assert_eq!(a.outputs(), c.outputs());
    assert_ne!(a.outputs(), b.outputs());
}

#[test]
fn reset_restores_the_defaults() {
    let f = Fmu::ready();
    f.ok(f.set_real(vr("detect.mu_cd"), 2.5));
    drive(&f, 0.0, 50, 0);
    f.ok(unsafe { fmi2Reset(f.c) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    assert_eq!(
        f.real(vr("detect.mu_cd")),
        Params::<f64>::default().detect.mu_cd
    );
    assert_eq!(f.real(P1), P_ATM);
    assert_eq!(f.real(Y), 0.0);
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    assert_eq!(f.time(), 0.0);
}

#[test]
fn step_errors() {
    let f = Fmu::ready();
    f.err(f.step(0.0, 0.0), &["communicationStepSize = 0 s"]);
    let f = Fmu::ready();
    f.err(
        f.step(0.1, 0.1),
        &["currentCommunicationPoint = 0.1 s does not match the FMU's time 0 s"],
    );
    let f = Fmu::ready();
    f.err(f.step(0.0, 1e5), &["would run 100000000 internal periods"]);
    let f = Fmu::new();
    f.err(
        f.step(0.0, 0.1),
        &["fmi2DoStep: illegal call sequence (state Instantiated)"],
    );
    let refused = Fmu::with(None, "{not-the-guid}");
    assert!(refused.c.is_null());
    assert!(refused
        .rec
        .has(&["fmuGUID '{not-the-guid}' does not match", &guid()]));
    let f = Fmu::ready();
    let mut v = 0.0;
    f.err(
        unsafe { fmi2GetReal(f.c, &12345, 1, &mut v) },
        &["unknown value reference 12345"],
    );
}

#[test]
fn events_are_logged_when_enabled() {
    let f = Fmu::ready();
    let cats = [c"logEvents".as_ptr()];
    f.ok(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, cats.as_ptr()) });
    // Squeeze an object: y held at 3 mm while P1 pushes far harder than the spring.
    f.inputs(P_ATM, P_ATM, true, false, 0.0);
    f.ok(f.step(0.0, 0.05));
    f.inputs(P_ATM + 60_000.0, p2_for(0.003), true, false, 0.0);
    f.ok(f.step(0.05, 0.5));
    assert!(f.boolean(CONTACT), "F_e = {}", f.real(F_E));
    let events: Vec<_> = f
        .rec
        .all()
        .into_iter()
        .filter(|m| m.category == "logEvents")
        .collect();
    assert!(
        events.iter().any(|m| m.text.contains("contact true")),
        "{events:?}"
    );
}

/// A fresh `<tmp>/<name> dir/resources` folder with `calibration.toml` = `text`,
/// and its `file:` URI (the space is percent-encoded).
fn resources(name: &str, text: &str) -> (std::path::PathBuf, String) {
    let root = std::env::temp_dir().join(format!("mech-fmu-{}-{name} dir", std::process::id()));
    let dir = root.join("resources");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("calibration.toml"), text).unwrap();
    let uri = format!("file://{}", dir.display()).replace(' ', "%20");
    (root, uri)
}

#[test]
fn calibration_file_replaces_the_defaults() {
    let (root, uri) = resources(
        "good",
        "[calib]\nS = 0.06\nspring_model = 2\nk1 = 2000\nk3 = 1e6\n",
    );
    let f = Fmu::with(Some(&uri), &guid());
    assert!(!f.c.is_null(), "{:?}", f.rec.texts());
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    assert_eq!(f.real(vr("calib.S")), 0.06);
    assert_eq!(f.real(vr("calib.k3")), 1e6);
    assert_eq!(
        f.real(vr("calib.k_a")),
        Params::<f64>::default().calib.k_a,
        "absent keys keep their defaults"
    );
    // The importer's start values still override the file.
    f.ok(f.set_real(vr("calib.S"), 0.061));
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    assert_eq!(f.model().est.as_ref().unwrap().params().calib.S, 0.061);
    // Reset reads the file again.
    f.ok(unsafe { fmi2Reset(f.c) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    assert_eq!(f.real(vr("calib.S")), 0.06);
    drop(f);
    std::fs::remove_dir_all(root).unwrap();
}

#[test]
fn a_bad_calibration_file_fails_instantiation_naming_the_field() {
    for (name, text, parts) in [
        (
            "neg",
            "[calib]\nS = -1.0\n",
            vec![
                "calibration.toml",
                "calib.S = -1 m is below its minimum 0 m",
            ],
        ),
        (
            "unknown",
            "[calib]\nSx = 1.0\n",
            vec!["unknown field calib.Sx"],
        ),
        (
            "type",
            "[calib]\nS = \"abc\"\n",
            vec!["calib.S = \"abc\" must be a number"],
        ),
        (
            "spring",
            "[calib]\nspring_model = 5\n",
            vec!["calib.spring_model = 5 must be 0"],
        ),
        (
            "refused",
            "[calib]\nspring_model = 2\nk1 = 0\n",
            vec![
                "calibration is refused",
                "calib.k1 (0 N/m) must be positive",
            ],
        ),
        ("syntax", "[calib\nS = 1\n", vec!["is not valid TOML"]),
        ("notable", "S = 1.0\n", vec!["unknown key or table 'S'"]),
        ("nan", "[calib]\nk3 = nan\n", vec!["calib.k3 = NaN"]),
    ] {
        let (root, uri) = resources(name, text);
        let f = Fmu::with(Some(&uri), &guid());
        assert!(f.c.is_null(), "{name}: a bad file must fail instantiation");
        assert!(f.rec.has(&parts), "{name}: {:?}", f.rec.texts());
        std::fs::remove_dir_all(root).unwrap();
    }
    // No file at all is fine.
    let root = std::env::temp_dir().join(format!("mech-fmu-{}-empty", std::process::id()));
    std::fs::create_dir_all(root.join("resources")).unwrap();
    let f = Fmu::with(
        Some(&format!("file://{}/resources", root.display())),
        &guid(),
    );
    assert!(!f.c.is_null(), "{:?}", f.rec.texts());
    drop(f);
    std::fs::remove_dir_all(root).unwrap();
}
