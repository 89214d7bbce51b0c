//! The P1 sensor's zero offset, `calib.P1_offset`: subtracted from every P1
//! reading, so that F_a = A_eff (P1 − P2) (Eq. 25) sees the true pressure.
use mechanoreception_testplant as common;

use common::{boyle_p2, grasp_scenario};
use estimator::{Estimator, Input, Output, Params};

const P0: f64 = 101_325.0;
const S: f64 = 0.058658;

fn run(params: Params<f64>, inputs: &[Input<f64>]) -> Vec<Output<f64>> {
    let mut est = Estimator::new(params).expect("valid parameters");
    inputs.iter().map(|i| est.step(i)).collect()
}

fn shifted(inputs: &[Input<f64>], dp1: f64) -> Vec<Input<f64>> {
    inputs.iter().map(|i| Input { p1: i.p1 + dp1, ..*i }).collect()
}

/// A sensor that reads 450 Pa high, with that offset calibrated, gives the
/// outputs of a perfect sensor over a whole grasp (inflation, contact,
/// passive mode, release): equal to the rounding of p1 + δ − δ.
#[test]
fn a_calibrated_offset_gives_the_outputs_of_a_perfect_sensor() {
    let inputs: Vec<Input<f64>> = grasp_scenario(1.7).into_iter().map(|s| s.0).collect();
    let perfect = run(Params::default(), &inputs);
    let mut p = Params::default();
    p.calib.P1_offset = 450.0;
    let corrected = run(p, &shifted(&inputs, 450.0));
    let uncorrected = run(Params::default(), &shifted(&inputs, 450.0));
    let worst = |a: &[Output<f64>], b: &[Output<f64>]| {
        a.iter().zip(b).map(|(x, y)| (x.F_e - y.F_e).abs()).fold(0.0, f64::max)
    };
    assert!(worst(&perfect, &corrected) < 1e-6, "{} N", worst(&perfect, &corrected));
    assert!(perfect.iter().zip(&corrected).all(|(a, b)| a.contact == b.contact && (a.y - b.y).abs() < 1e-12));
    // Left uncorrected, the same offset is a visible force error.
    assert!(worst(&perfect, &uncorrected) > 0.03, "{} N", worst(&perfect, &uncorrected));
}

/// At rest Eq. 23 reduces to (F_a − F_s(y)) ∂y/∂θ + 2 F_e ∂x/∂θ = g(θ)
/// (ERRATA 10): an uncorrected offset δ adds A_eff δ to F_a and so moves the
/// held F_e by −A_eff δ ∂y/∂θ / (2 ∂x/∂θ). That is the bias the calibration
/// removes; checked here from the kinematics alone.
#[test]
fn an_uncorrected_offset_biases_a_held_grasp_by_the_virtual_work_amount() {
    let mut p = Params::default();
    p.calib.tare_at_init = false;
    let y_hold = 3e-3;
    let p2 = boyle_p2(P0, S, y_hold);
    let held = |p: Params<f64>, p1: f64| {
        let input = Input { p1, p2, valve_inflate: false, valve_exhaust: false, gravity_dir: 0.0, dt: 1e-3 };
        let outs = run(p, &vec![input; 2000]);
        outs[1500..].iter().map(|o| o.F_e).sum::<f64>() / 500.0
    };
    let delta = 600.0;
    let l = p.linkage;
    let theta = l.theta_of_y(y_hold).unwrap();
    let predicted = -p.actuator.A_eff * delta * l.dy_dtheta(theta) / (2.0 * l.dx_dtheta(theta));
    let change = held(p, p2 + 60e3 + delta) - held(p, p2 + 60e3);
    assert!((change / predicted - 1.0).abs() < 1e-3, "{change} N against {predicted} N");
    let mut q = p;
    q.calib.P1_offset = delta;
    assert!((held(q, p2 + 60e3 + delta) - held(p, p2 + 60e3)).abs() < 1e-9);
}

#[test]
fn an_offset_that_is_not_a_zero_error_is_refused_naming_it() {
    for bad in [25e3, -20.5e3] {
        let mut p = Params::default();
        p.calib.P1_offset = bad;
        let e = Estimator::new(p).unwrap_err().to_string();
        assert!(e.contains("calib.P1_offset") && e.contains("20 kPa"), "{bad}: {e}");
    }
    for bad in [f64::NAN, f64::INFINITY] {
        let mut p = Params::default();
        p.calib.P1_offset = bad;
        let e = Estimator::new(p).unwrap_err().to_string();
        assert!(e.contains("calib.P1_offset") && e.contains("finite"), "{bad}: {e}");
    }
    let mut p = Params::default();
    p.calib.P1_offset = -600.0;
    assert!(Estimator::new(p).is_ok());
}
