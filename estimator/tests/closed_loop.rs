//! The whole estimator on a simulated gripper: linkage dynamics (Eq. 23), a Boyle
//! passive chamber (Eq. 20), an imposed actuation pressure P1 and a known
//! per-finger contact force on both fingers (ERRATA 10).
use mechanoreception_testplant as common;

use common::{boyle_p2, smooth_step, Plant};
use estimator::kinematics::Linkage;
use estimator::{Estimator, Input, Output, Params};

const DT: f64 = 1e-3;
const P0: f64 = 101_325.0;
const S: f64 = 0.058658;

struct Run {
    /// (t, true y, true x_f, true F_e, output)
    samples: Vec<(f64, f64, f64, f64, Output<f64>)>,
}

/// Eq. 25 on the plant: F_a = A_eff (P1 − P2), P2 from Boyle (Eq. 20) at the stage's θ.
fn pressure_force(
    a_eff: f64,
    linkage: Linkage<f64>,
    p1: impl Fn(f64) -> f64,
) -> impl Fn(f64, f64) -> f64 {
    move |t, theta| a_eff * (p1(t) - boyle_p2(P0, S, linkage.y_of_theta(theta)))
}

/// The sample the sensors report while inflating: P1 as imposed, P2 from Boyle
/// on the plant's y (Eq. 20), the plant's orientation.
fn inflating(p1: f64, plant: &Plant) -> Input<f64> {
    Input {
        p1,
        p2: boyle_p2(P0, S, plant.y()),
        valve_inflate: true,
        valve_exhaust: false,
        gravity_dir: plant.gravity_dir,
        dt: DT,
    }
}

/// P1 rises by `dp1` (smoothly, 0.05…0.35 s); F_e switches on smoothly at 0.6 s.
fn simulate(params: Params<f64>, dp1: f64, f_e_on: f64, t_end: f64, gravity_dir: f64) -> Run {
    let linkage = params.linkage;
    let theta0 = linkage.theta_of_y(0.0).unwrap();
    let mut plant = Plant::at_rest(linkage, params.spring(), params.actuator.A_eff, gravity_dir);
    plant.damping = plant.damping_for(0.3, params.calib.k_a, theta0);
    let a_eff = params.actuator.A_eff;
    let p1 = move |t: f64| P0 + dp1 * smooth_step(t, 0.05, 0.3);
    let f_a = pressure_force(a_eff, linkage, p1);
    let f_e = move |t: f64| f_e_on * smooth_step(t, 0.6, 0.05);

    let mut est = Estimator::new(params).expect("valid parameters");
    let mut samples = Vec::new();
    let n = (t_end / DT).round() as usize;
    for k in 0..=n {
        let t = k as f64 * DT;
        let input = inflating(p1(t), &plant);
        let out = est.step(&input);
        samples.push((t, plant.y(), plant.x_f(), f_e(t), out));
        plant.advance(DT, 50, &f_a, &f_e);
    }
    Run { samples }
}

fn max_err(run: &Run, from: f64, f: impl Fn(&(f64, f64, f64, f64, Output<f64>)) -> f64) -> f64 {
    run.samples
        .iter()
        .filter(|s| s.0 >= from)
        .map(f)
        .fold(0.0, f64::max)
}

#[test]
fn y_x_f_and_contact_force_are_recovered() {
    let mut params = Params::default();
    // The plant starts at y = 0 with P2 = P0 and gravity pulling: tare from the
    // first sample would be right here too, but P0 is known exactly.
    params.calib.tare_at_init = false;
    let f_e = 3.0;
    let run = simulate(params, 60_000.0, f_e, 1.5, 1.0);

    let last = run.samples.last().unwrap();
    println!(
        "final: y {:.6} mm (true {:.6}), x_f {:.6} mm (true {:.6}), F_e {:.6} N",
        last.4.y * 1e3,
        last.1 * 1e3,
        last.4.x_f * 1e3,
        last.2 * 1e3,
        last.4.F_e
    );
    // The gripper closed (y > 0, x_f below its rest value) and the object opened it a bit.
    assert!(last.1 > 0.003, "plant y = {}", last.1);

    // Settled: 0.35 s after the force ramp, 17 observer time constants; the
    // ζ = 0.3 plant mode (about 60 rad/s at this y) has decayed by e^-6, which
    // is the 2e-8 m of plant motion still visible in y.
    let settle = 1.0;
    let ey = max_err(&run, settle, |s| (s.4.y - s.1).abs());
    let ex = max_err(&run, settle, |s| (s.4.x_f - s.2).abs());
    let ef = max_err(&run, settle, |s| (s.4.F_e - s.3).abs());
    println!("settled errors: y {ey:.3e} m, x_f {ex:.3e} m, F_e {ef:.3e} N");
    assert!(ey < 1e-7, "y error {ey}");
    assert!(ex < 3e-7, "x_f error {ex}");
    assert!(ef < 1e-3, "F_e error {ef}");

    // Contact declared once F_e passed μ_cd, and no loss.
    assert!(last.4.contact && !last.4.contact_lost && !last.4.sensor_fault);
    // During motion (P1 ramp, no contact) the unknown plant damping is the only
    // unmodelled force; report it and bound it.
    let moving = run
        .samples
        .iter()
        .filter(|s| s.0 > 0.1 && s.0 < 0.55)
        .map(|s| s.4.F_e.abs())
        .fold(0.0, f64::max);
    println!("max |F_e| while closing without contact: {moving:.3e} N");
    assert!(
        moving < 0.5 * params.detect.mu_cd,
        "false force while moving: {moving}"
    );
    assert!(
        run.samples
            .iter()
            .filter(|s| s.0 < 0.6)
            .all(|s| !s.4.contact),
        "contact before the object"
    );
}

#[test]
fn tare_at_init_recovers_y_from_rest() {
    // Horizontal gripper at rest at start: tare at the first sample is exact.
    let mut params = Params::default();
    params.calib.tare_at_init = true;
    params.calib.P0 = 95_000.0; // wrong on purpose: the tare must replace it
    let run = simulate(params, 40_000.0, 0.0, 1.0, 0.0);
    let ey = max_err(&run, 0.7, |s| (s.4.y - s.1).abs());
    let ef = max_err(&run, 0.7, |s| s.4.F_e.abs());
    println!("tared: y error {ey:.3e} m, |F_e| {ef:.3e} N");
    assert!(ey < 1e-7 && ef < 1e-3);
}

#[test]
fn stiffness_of_a_grasped_spring_is_identified() {
    // Close on an elastic object: F_e = k_obj (x_c − x_f) once the finger passes x_c.
    let params = Params::default();
    let linkage = params.linkage;
    let theta0 = linkage.theta_of_y(0.0).unwrap();
    let x_c = linkage.x_f_of_theta(theta0) - 1.0e-3; // contact 1 mm into the closing
    let k_obj = 600.0; // N/m per finger
    let mut plant = Plant::at_rest(linkage, params.spring(), params.actuator.A_eff, 0.0);
    plant.damping = plant.damping_for(0.7, params.calib.k_a, theta0);
    let a_eff = params.actuator.A_eff;
    // A slow inflation (1.5 s) so the grasp is quasi-static.
    let p1 = move |t: f64| P0 + 80_000.0 * smooth_step(t, 0.05, 1.5);
    let f_a = pressure_force(a_eff, linkage, p1);
    // The object force depends on the state; the plant closure reads θ from f_a's argument,
    // so the contact is folded into f_a through the virtual-work equivalence
    // 2 F_e ∂x/∂θ = F_equiv ∂y/∂θ.
    let f_a_total = move |t: f64, theta: f64| {
        let x = linkage.x_f_of_theta(theta);
        let fe = if x < x_c { k_obj * (x_c - x) } else { 0.0 };
        f_a(t, theta) + 2.0 * fe * linkage.dx_dtheta(theta) / linkage.dy_dtheta(theta)
    };
    let no_fe = |_t: f64| 0.0;
    let mut est = Estimator::new(params).unwrap();
    let mut last = Output::default();
    let mut onset_f = None;
    for k in 0..=2000 {
        let t = k as f64 * DT;
        let input = inflating(p1(t), &plant);
        last = est.step(&input);
        if last.contact && onset_f.is_none() {
            onset_f = Some(last.F_e);
        }
        plant.advance(DT, 50, &f_a_total, &no_fe);
    }
    let x_final = plant.x_f();
    println!(
        "stiffness {:.2} N/m (true {k_obj}), valid {}, compression {:.3} mm, F_e {:.3} N",
        last.stiffness,
        last.stiffness_valid,
        (x_c - x_final) * 1e3,
        last.F_e
    );
    assert!(last.contact && last.stiffness_valid);
    assert!(
        (last.stiffness - k_obj).abs() < 0.03 * k_obj,
        "stiffness {}",
        last.stiffness
    );
}

#[test]
fn every_spring_model_recovers_the_force() {
    use estimator::estimator::SpringKind;
    for (kind, k3) in [
        (SpringKind::Linear, 0.0),
        (SpringKind::Analytic, 0.0),
        (SpringKind::OddPolynomial, 3.0e7),
    ] {
        let mut params = Params::default();
        params.calib.tare_at_init = false;
        params.calib.spring_model = kind;
        params.calib.k3 = k3;
        // The plant uses the same law (params.spring()), so only the observer is under test.
        let run = simulate(params, 60_000.0, 2.0, 1.2, 1.0);
        let ef = max_err(&run, 1.0, |s| (s.4.F_e - s.3).abs());
        let ey = max_err(&run, 1.0, |s| (s.4.y - s.1).abs());
        println!("{kind:?}: settled F_e error {ef:.3e} N, y error {ey:.3e} m");
        assert!(
            ef < 1e-3 && ey < 1e-7,
            "{kind:?}: F_e error {ef}, y error {ey}"
        );
    }
}
