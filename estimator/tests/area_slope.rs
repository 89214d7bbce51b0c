//! The piston area's dependence on extension, `actuator.dA_eff_dy`:
//! F_a = A_eff(y) (P1 − P2) with A_eff(y) = A_eff + dA_eff_dy y (Eq. 25).
use mechanoreception_testplant as common;

use common::{boyle_p2, grasp_scenario};
use estimator::{Estimator, Input, Output, Params};

const P0: f64 = 101_325.0;
const S: f64 = 0.058658;

/// FNV-1a over the bits of every output that carries a number or a flag.
fn fingerprint(outs: &[Output<f64>]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: u64| {
        for b in x.to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for o in outs {
        for x in [o.y, o.y_dot, o.theta, o.x_f, o.F_e, o.F_e_sigma, o.stiffness] {
            eat(x.to_bits());
        }
        let flags = [o.at_stop, o.contact, o.contact_lost, o.stiffness_valid, o.leak_suspected, o.sensor_fault];
        eat(flags.iter().enumerate().map(|(i, &f)| (f as u64) << i).sum());
    }
    h
}

fn run(params: Params<f64>, inputs: &[Input<f64>]) -> Vec<Output<f64>> {
    let mut est = Estimator::new(params).expect("valid parameters");
    inputs.iter().map(|i| est.step(i)).collect()
}

/// The grasp of `common::grasp_scenario` (inflate, contact, passive mode,
/// release, vent) with the default parameters, whose slope is 0.
///
/// The fingerprint was recorded with the estimator as it was before
/// `dA_eff_dy` existed (F_a = A_eff (P1 − P2), commit 7d4461d): with the
/// slope at 0 the area is A_eff + 0 · y = A_eff exactly, so every output is
/// the same to the bit.
#[test]
fn with_no_slope_every_output_is_bit_identical_to_the_constant_area() {
    let inputs: Vec<Input<f64>> = grasp_scenario(1.7).into_iter().map(|s| s.0).collect();
    let params = Params::default();
    assert_eq!(params.actuator.dA_eff_dy, 0.0, "the paper's constant area is the default");
    let h = fingerprint(&run(params, &inputs));
    assert_eq!(h, RECORDED_BEFORE_THE_SLOPE, "fingerprint {h:#018x}");
}

/// See [`with_no_slope_every_output_is_bit_identical_to_the_constant_area`].
///
/// Re-recorded (was 0x6f52_38ce_60a5_95b1) when the contact-loss rule came
/// to need a fall begun before the sample and the fingers closing by
/// `detect.loss_travel`: that changes which samples carry `contact` and
/// `contact_lost`, and with the contact episodes the stiffness fit. y,
/// y_dot, θ, x_f, F_e and F_e_sigma do not depend on the detection, and the
/// new tube stage is skipped at its defaults (`actuator.C_tube` =
/// `actuator.tau_line` = 0), so what this test proves, a slope of 0 giving
/// the constant area's outputs bit for bit, still holds.
///
/// Re-recorded again (was 0xdf5c_f418_93c5_8dc3) for two changes of the
/// detection alone:
/// - a loss came to need the fingertip past the place the touch held it
///   (`detect.loss_hold_tau`, D1 in `detection`): this grasp's 3 N force
///   holds the fingers 10 mm open for 0.4 s, and on its own D1 flags the
///   removal 2 samples later (0x7010_46fd_4673_1542);
/// - the contact decision came to be given F_e less the observer's speed
///   error while the fingers open (S8, `contact_evidence` in
///   estimator/src/step.rs): on its own and with D1 it gives the value
///   below (D1 then moves nothing here).
///
/// With D1 switched off (τ_h = 0) and S8's input replaced by F_e itself the
/// old fingerprint comes back to the bit (checked at the merge of both), so
/// y, y_dot, θ, x_f, F_e and F_e_sigma are unchanged and what this test
/// proves still holds.
const RECORDED_BEFORE_THE_SLOPE: u64 = 0x68dc_2362_8e77_0018;

/// A static held grasp at y_hold: P2 from Boyle (Eq. 20), P1 above what the
/// spring needs, valves closed. Returns the mean F_e over the last 0.5 s of 2 s.
fn held_force(params: Params<f64>, y_hold: f64, dp: f64) -> f64 {
    let p2 = boyle_p2(P0, S, y_hold);
    let input = Input { p1: p2 + dp, p2, valve_inflate: false, valve_exhaust: false, gravity_dir: 0.0, dt: 1e-3 };
    let outs = run(params, &vec![input; 2000]);
    let tail = &outs[1500..];
    assert!(tail.iter().all(|o| (o.y - y_hold).abs() < 1e-6 && !o.at_stop && !o.sensor_fault), "{:?}", tail[0]);
    tail.iter().map(|o| o.F_e).sum::<f64>() / tail.len() as f64
}

fn defaults() -> Params<f64> {
    let mut p = Params::default();
    p.calib.tare_at_init = false;
    p
}

/// At rest Eq. 23 reduces to (F_a − F_s(y)) ∂y/∂θ + 2 F_e ∂x/∂θ = g(θ)
/// (ERRATA 10), so a change ΔF_a of the active force moves F_e by
/// −ΔF_a ∂y/∂θ / (2 ∂x/∂θ). With the slope, ΔF_a = dA_eff_dy · y (P1 − P2).
/// Checked on both sides of y = 0 (the change flips sign with y), and
/// against a finite difference in the constant area: a slope s at y acts
/// as the constant area A_eff + s y.
#[test]
fn f_e_follows_the_area_at_the_estimated_y() {
    let dp = 60e3;
    // -0.33 % per mm of the paper's area, about what the realistic plant shows.
    let slope = -0.0033 * defaults().actuator.A_eff / 1e-3;
    for y_hold in [-6e-3, 4e-3] {
        let l = defaults().linkage;
        let theta = l.theta_of_y(y_hold).unwrap();
        let predicted = -(slope * y_hold * dp) * l.dy_dtheta(theta) / (2.0 * l.dx_dtheta(theta));

        let base = held_force(defaults(), y_hold, dp);
        let mut sloped = defaults();
        sloped.actuator.dA_eff_dy = slope;
        let with_slope = held_force(sloped, y_hold, dp);
        let change = with_slope - base;
        assert!(predicted.abs() > 0.05, "a visible change: {predicted} N");
        assert!((change / predicted - 1.0).abs() < 1e-3, "y = {y_hold}: {change} N against {predicted} N");

        // Finite difference: the constant area that equals A_eff(y_hold).
        let mut constant = defaults();
        constant.actuator.A_eff += slope * y_hold;
        let same = held_force(constant, y_hold, dp);
        assert!((same - with_slope).abs() < 1e-9, "y = {y_hold}: {same} N against {with_slope} N");
    }
}

#[test]
fn an_area_that_turns_non_positive_within_the_reach_is_refused_naming_the_values() {
    let mut p = Params::default();
    // A_eff(y) = 4.909 cm² − 0.1 m · y reaches 0 at y = 4.9 mm.
    p.actuator.dA_eff_dy = -0.1;
    let e = Estimator::new(p).unwrap_err().to_string();
    assert!(e.contains("actuator.dA_eff_dy") && e.contains("-0.1") && e.contains("A_eff"), "{e}");
    p.actuator.dA_eff_dy = 0.1;
    assert!(Estimator::new(p).is_err(), "the other sign fails at the other end");
    p.actuator.dA_eff_dy = f64::NAN;
    let e = Estimator::new(p).unwrap_err().to_string();
    assert!(e.contains("actuator.dA_eff_dy") && e.contains("finite"), "{e}");
    // A realistic slope is accepted: 0.5 % per mm.
    p.actuator.dA_eff_dy = 0.005 * p.actuator.A_eff / 1e-3;
    assert!(Estimator::new(p).is_ok());
    p.actuator.dA_eff_dy = -p.actuator.dA_eff_dy;
    assert!(Estimator::new(p).is_ok());
}
