//! The momentum observer against a simulated gripper (the test shape of orocos
//! KDL's external-wrench estimator): exact θ, θ̇ at 1 kHz from an RK4 simulation
//! of Eq. 23, a known F_e switched on at t0, the estimate checked after 5/K_O.
use mechanoreception_testplant as common;

use common::{smooth_step, Plant};
use estimator::dynamics::SpringModel;
use estimator::kinematics::Linkage;
use estimator::observer::{beta, contact_force, MomentumObserver};

const DT: f64 = 1e-3;
const T0: f64 = 0.4;
const F_E: f64 = 2.0;

fn plant(gravity_dir: f64) -> Plant {
    Plant::at_rest(
        Linkage::default(),
        SpringModel::Linear { k_a: 2316.7 },
        core::f64::consts::PI * 0.025f64.powi(2) / 4.0,
        gravity_dir,
    )
}

/// Actuation: 8 N pressure force building up over 0.2 s, then a 1 Hz swell.
fn f_a(t: f64, _theta: f64) -> f64 {
    8.0 * smooth_step(t, 0.02, 0.2) + (2.0 * core::f64::consts::PI * t).sin()
}

fn f_e(t: f64) -> f64 {
    if t >= T0 - 1e-9 {
        F_E
    } else {
        0.0
    }
}

struct Sample {
    t: f64,
    /// Estimated F_e, N.
    f_hat: f64,
    /// True F_e, N.
    f: f64,
    /// Discrete residual r, N m.
    r: f64,
    /// Continuous Eq. 31 residual integrated along the true trajectory, N m.
    r_cont: f64,
}

/// Runs the plant and the observer. `zeta` adds plant damping, which the test
/// hands to the observer as part of the known dynamics (β − b θ̇).
fn run(k_o: f64, t_end: f64, gravity_dir: f64, zeta: f64) -> Vec<Sample> {
    let mut p = plant(gravity_dir);
    p.damping = p.damping_for(zeta, 2316.7, p.theta);
    let mut obs = MomentumObserver::<f64>::default();
    let mut out = Vec::new();
    let n = (t_end / DT).round() as usize;
    let sub = 200;
    let h = DT / sub as f64;
    let tau = |p: &Plant, t: f64| 2.0 * f_e(t) * p.linkage.dx_dtheta(p.theta);
    let mut r_cont = 0.0;
    for k in 0..=n {
        let t = k as f64 * DT;
        let l = &p.linkage;
        let (theta, theta_dot) = (p.theta, p.theta_dot);
        let y = l.y_of_theta(theta);
        let b = beta(
            l,
            &p.spring,
            f_a(t, theta),
            y,
            theta,
            theta_dot,
            gravity_dir,
        ) - p.damping * theta_dot;
        let r = obs.update(l.mass(theta) * theta_dot, b, DT, k_o);
        out.push(Sample {
            t,
            f_hat: contact_force(r, l.dx_dtheta(theta)),
            f: f_e(t),
            r,
            r_cont,
        });
        // Plant by RK4; Eq. 31 (ṙ = K_O (τ_ext − r)) alongside by Heun on the same substeps.
        for j in 0..sub {
            let ts = t + j as f64 * h;
            let tau0 = tau(&p, ts);
            p.advance(h, 1, &f_a, &f_e);
            let tau1 = tau(&p, ts + h);
            let pred = r_cont + h * k_o * (tau0 - r_cont);
            r_cont += 0.5 * h * k_o * ((tau0 - r_cont) + (tau1 - pred));
        }
    }
    out
}

#[test]
fn step_force_is_recovered_after_five_time_constants() {
    let k_o = 50.0;
    let trace = run(k_o, 1.2, 1.0, 0.1);
    // Before the contact the estimate must stay near zero although the linkage moves.
    let before = trace
        .iter()
        .filter(|s| s.t > 5.0 / k_o && s.t < T0)
        .map(|s| s.f_hat.abs())
        .fold(0.0, f64::max);
    // After 5/K_O the first-order lag (Eq. 32) leaves e^-5 F_e = 13.5 mN.
    let after = trace
        .iter()
        .filter(|s| s.t >= T0 + 5.0 / k_o)
        .map(|s| (s.f_hat - s.f).abs())
        .fold(0.0, f64::max);
    println!("max |F_e| before contact {before:.2e} N, max error after 5/K_O {after:.2e} N");
    assert!(before < 2e-3, "before = {before}");
    assert!(after < 0.02, "after = {after}");
    // At t0 + 1/K_O the estimate is near (1 − 1/e) F_e.
    let at_tau = trace
        .iter()
        .find(|s| (s.t - (T0 + 1.0 / k_o)).abs() < 0.5 * DT)
        .unwrap();
    let expected = F_E * (1.0 - (-1.0f64).exp());
    assert!(
        (at_tau.f_hat - expected).abs() < 0.03 * F_E,
        "at 1/K_O: {} vs {expected}",
        at_tau.f_hat
    );
}

#[test]
fn discrete_residual_matches_continuous_eq_31() {
    // Undamped plant: the F_e step leaves a 51 Hz oscillation for ever, so τ_ext
    // = 2 F_e ∂x/∂θ keeps varying and r lags it (a ~30 mN ripple in F_e, which is
    // Eq. 32, not an error). The discrete update must reproduce the continuous
    // residual along the true trajectory, for 5 s (no drift).
    let trace = run(50.0, 5.0, 1.0, 0.0);
    let scale = 2.0 * F_E * Linkage::<f64>::default().l;
    let worst = trace
        .iter()
        .map(|s| (s.r - s.r_cont).abs())
        .fold(0.0, f64::max)
        / scale;
    let late = trace
        .iter()
        .filter(|s| s.t >= 4.0)
        .map(|s| (s.r - s.r_cont).abs())
        .fold(0.0, f64::max)
        / scale;
    let ripple = trace
        .iter()
        .filter(|s| s.t >= 4.0)
        .map(|s| (s.f_hat - s.f).abs())
        .fold(0.0, f64::max);
    println!("|r − r_cont| / (2 F_e l): worst {worst:.2e}, in [4 s, 5 s] {late:.2e}; F_e ripple {ripple:.2e} N");
    // The discrete update holds τ_ext constant over each 1 ms sample: for a 51 Hz
    // ripple of τ that costs O((ω T)²/12) ≈ 1 % of the ripple, i.e. < 1e-3 of the force.
    assert!(worst < 1e-3, "worst = {worst}");
    assert!(late < 1e-3, "late = {late}");
}

#[test]
fn huge_gain_k_o_t_50_is_stable() {
    // K_O T = 50: γ = e^-50, r is the per-sample momentum balance itself.
    let k_o = 50.0 / DT;
    let trace = run(k_o, 1.0, 1.0, 0.1);
    assert!(trace.iter().all(|s| s.f_hat.is_finite()));
    let after = trace
        .iter()
        .filter(|s| s.t >= T0 + 0.05)
        .map(|s| (s.f_hat - s.f).abs())
        .fold(0.0, f64::max);
    let before = trace
        .iter()
        .filter(|s| s.t > 0.01 && s.t < T0)
        .map(|s| s.f_hat.abs())
        .fold(0.0, f64::max);
    println!("K_O T = 50: max |F_e| before {before:.2e} N, max error after {after:.2e} N");
    // Without the lag, r is the per-sample momentum balance; what remains is the
    // trapezoidal mean of β and τ_ext held over each sample during the ringing
    // (1.6 mN measured): 5 mN bounds it, a quarter of the K_O = 50 error.
    assert!(
        after < 5e-3 && before < 5e-3,
        "after = {after}, before = {before}"
    );
}

#[test]
fn gravity_is_modelled_not_estimated_as_contact() {
    // Same run horizontal and pointing down: the estimate must not change by more
    // than the tolerance, because g(θ) is in β (A29).
    for g in [0.0, 1.0, -1.0] {
        let trace = run(50.0, 0.39, g, 0.1);
        let before = trace
            .iter()
            .filter(|s| s.t > 0.1)
            .map(|s| s.f_hat.abs())
            .fold(0.0, f64::max);
        assert!(before < 2e-3, "gravity_dir {g}: {before}");
    }
}
