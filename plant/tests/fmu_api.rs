//! Drives the GripperPlant FMU through its exported C functions, as an
//! importer would, and checks it against the plain Rust API.
use conformance::fmi2::Recorder;
use fmi2::types::fmi2Status::*;
use fmi2::types::*;
use gripper_plant::fmu::VARIABLES;
use gripper_plant::*;
use std::ffi::CString;
use std::ptr;

fn vr(name: &str) -> u32 {
    fmi2::variables::by_name(VARIABLES, name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

struct Fmu {
    c: fmi2Component,
    rec: Box<Recorder>,
}

impl Fmu {
    fn new() -> Self {
        let rec = Box::new(Recorder::default());
        let cb = rec.callbacks();
        let (n, g) = (
            CString::new("plant").unwrap(),
            CString::new(guid()).unwrap(),
        );
        let c = unsafe {
            fmi2Instantiate(
                n.as_ptr(),
                fmi2CoSimulation,
                g.as_ptr(),
                ptr::null(),
                &cb,
                fmi2False,
                fmi2False,
            )
        };
        assert!(!c.is_null(), "{:?}", rec.texts());
        Fmu { c, rec }
    }
    fn init(&self) -> fmi2Status {
        self.ok(unsafe { fmi2SetupExperiment(self.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
        self.ok(unsafe { fmi2EnterInitializationMode(self.c) });
        unsafe { fmi2ExitInitializationMode(self.c) }
    }
    fn ok(&self, s: fmi2Status) {
        assert_eq!(s, fmi2OK, "{:?}", self.rec.texts());
    }
    fn real(&self, name: &str) -> f64 {
        let (r, mut v) = (vr(name), f64::NAN);
        self.ok(unsafe { fmi2GetReal(self.c, &r, 1, &mut v) });
        v
    }
    fn set_real(&self, name: &str, x: f64) -> fmi2Status {
        let r = vr(name);
        unsafe { fmi2SetReal(self.c, &r, 1, &x) }
    }
    fn set_int(&self, name: &str, x: i32) -> fmi2Status {
        let r = vr(name);
        unsafe { fmi2SetInteger(self.c, &r, 1, &x) }
    }
    fn set_bool(&self, name: &str, x: bool) -> fmi2Status {
        let (r, v) = (vr(name), if x { fmi2True } else { fmi2False });
        unsafe { fmi2SetBoolean(self.c, &r, 1, &v) }
    }
    fn time(&self) -> f64 {
        let mut t = f64::NAN;
        self.ok(unsafe { fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut t) });
        t
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }
    fn apply(&self, u: &PlantInputs) {
        self.ok(self.set_bool("valve_inflate", u.valve_inflate));
        self.ok(self.set_bool("valve_exhaust", u.valve_exhaust));
        self.ok(self.set_bool("object_present", u.object_present));
        self.ok(self.set_real("object_half_width", u.object_half_width));
        self.ok(self.set_real("F_push", u.F_push));
        self.ok(self.set_real("gravity_dir", u.gravity_dir));
        self.ok(self.set_real("rig_y", u.rig_y));
        self.ok(self.set_bool("rig_enable", u.rig_enable));
    }
    fn outputs(&self) -> Vec<u64> {
        [
            "P1",
            "P2",
            "true_y",
            "true_y_dot",
            "true_theta",
            "true_x_f",
            "true_F_e",
            "true_P1",
            "true_P2",
            "true_T1",
            "true_T2",
            "rig_force",
        ]
        .iter()
        .map(|n| self.real(n).to_bits())
        .collect()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

fn schedule(k: usize) -> PlantInputs {
    PlantInputs {
        valve_inflate: (20..300).contains(&k),
        valve_exhaust: k >= 600,
        object_present: k < 450,
        object_half_width: 0.02,
        F_push: 0.0,
        gravity_dir: 1.0,
        rig_y: 0.0,
        rig_enable: false,
    }
}

fn plain_outputs(o: &PlantOutputs) -> Vec<u64> {
    [
        o.P1,
        o.P2,
        o.true_y,
        o.true_y_dot,
        o.true_theta,
        o.true_x_f,
        o.true_F_e,
        o.true_P1,
        o.true_P2,
        o.true_T1,
        o.true_T2,
        o.rig_force,
    ]
    .iter()
    .map(|x| x.to_bits())
    .collect()
}

/// The FMU gives exactly the plain plant's outputs, step by step.
#[test]
fn fmu_matches_the_plain_plant_bit_for_bit() {
    let f = Fmu::new();
    f.ok(f.init());
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    let h = 1e-3;
    let mut t = 0.0;
    for k in 0..800 {
        let u = schedule(k);
        f.apply(&u);
        f.ok(f.step(t, h));
        t = f.time();
        // The FMU steps its plant to the layer's drift-free end time.
        let o = plant.step(&u, t - plant.time()).unwrap();
        assert_eq!(f.outputs(), plain_outputs(&o), "step {k}");
    }
    assert!(f.real("true_P1") > 300e3 || f.real("true_y") > 0.0);
}

/// Saving, stepping, restoring and serialising the FMU state continue bit
/// for bit, also in a second instance.
#[test]
fn fmu_state_round_trip_is_bit_identical() {
    let f = Fmu::new();
    f.ok(f.init());
    let h = 1e-3;
    for k in 0..300 {
        f.apply(&schedule(k));
        f.ok(f.step(k as f64 * h, h));
    }
    let mut s: fmi2FMUstate = ptr::null_mut();
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut s) });
    let run = |f: &Fmu| -> Vec<Vec<u64>> {
        (300..500)
            .map(|k| {
                f.apply(&schedule(k));
                f.ok(f.step(k as f64 * h, h));
                f.outputs()
            })
            .collect()
    };
    let first = run(&f);
    f.ok(unsafe { fmi2SetFMUstate(f.c, s) });
    assert_eq!(run(&f), first);

    let mut size = 0usize;
    f.ok(unsafe { fmi2SerializedFMUstateSize(f.c, s, &mut size) });
    let mut blob = vec![0u8; size];
    f.ok(unsafe { fmi2SerializeFMUstate(f.c, s, blob.as_mut_ptr() as *mut fmi2Byte, size) });
    let g = Fmu::new();
    g.ok(g.init());
    let mut s2: fmi2FMUstate = ptr::null_mut();
    g.ok(unsafe { fmi2DeSerializeFMUstate(g.c, blob.as_ptr() as *const fmi2Byte, size, &mut s2) });
    g.ok(unsafe { fmi2SetFMUstate(g.c, s2) });
    assert_eq!(run(&g), first);
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
    g.ok(unsafe { fmi2FreeFMUstate(g.c, &mut s2) });
}

/// A bad fixed parameter is refused when initialization ends, naming it.
#[test]
fn bad_parameter_is_refused_at_initialization() {
    let f = Fmu::new();
    f.ok(f.set_real("gas.S2", 0.005));
    assert_eq!(f.init(), fmi2Error);
    assert!(
        f.rec.has(&["gas.S2", "0.005", "stop.y_max"]),
        "{:?}",
        f.rec.texts()
    );
}

/// The object is tunable: swapping it between grasps takes effect (the
/// measured per-finger stiffness F_e/δ changes from the spring's to the
/// cube's), and an invalid value is refused.
#[test]
fn object_can_be_swapped_while_stepping() {
    let f = Fmu::new();
    f.ok(f.init());
    let h = 1e-3;
    let grasp = |f: &Fmu| {
        for k in 0..500 {
            let mut u = schedule(k);
            u.object_present = true;
            f.apply(&u);
            f.ok(f.step(f.time(), h));
        }
        // Per finger: the right finger's force over its own penetration
        // (the default object sits object.offset off centre, so the two
        // fingers differ; each still sees the object's stiffness).
        let offset = f.real("object.offset");
        f.real("true_F_right") / (0.02 + offset - f.real("true_x_f"))
    };
    let k_spring = grasp(&f);
    // Open again, swap to the rigid cube, grasp again.
    f.ok(f.set_bool("valve_inflate", false));
    f.ok(f.set_bool("valve_exhaust", true));
    f.ok(f.set_bool("object_present", false));
    for _ in 0..1000 {
        f.ok(f.step(f.time(), h));
    }
    f.ok(f.set_int("object.kind", 3));
    let k_rigid = grasp(&f);
    let p = PlantParams::default().object;
    assert!(
        (k_spring / p.k_spring - 1.0).abs() < 0.02,
        "spring: F/δ = {k_spring} N/m"
    );
    assert!(
        (k_rigid / p.k_rigid - 1.0).abs() < 0.02,
        "cube: F/δ = {k_rigid} N/m"
    );

    let g = Fmu::new();
    g.ok(g.init());
    assert_eq!(g.set_int("object.kind", 9), fmi2Error);
    assert!(g.rec.has(&["object.kind"]), "{:?}", g.rec.texts());
}

/// A fixed parameter cannot be changed after initialization.
#[test]
fn fixed_parameter_is_locked_after_initialization() {
    let f = Fmu::new();
    f.ok(f.init());
    assert_eq!(f.set_real("gas.S2", 0.06), fmi2Error);
    assert!(f.rec.has(&["gas.S2", "fixed"]), "{:?}", f.rec.texts());
}
