//! Bad samples, bad parameters, f32 against f64, state round trips.
use mechanoreception_testplant as common;

use common::grasp_scenario;
use estimator::{Estimator, EstimatorState, Input, Output, Params};

fn default_est() -> Estimator<f64> {
    let mut p = Params::default();
    p.calib.tare_at_init = false;
    Estimator::new(p).unwrap()
}

fn inputs() -> Vec<Input<f64>> {
    grasp_scenario(1.7).into_iter().map(|s| s.0).collect()
}

fn same_but_fault(a: &Output<f64>, b: &Output<f64>) -> bool {
    Output {
        sensor_fault: false,
        ..*a
    } == Output {
        sensor_fault: false,
        ..*b
    }
}

#[test]
fn scenario_sanity() {
    // The scenario itself: contact, then a loss while sealed, then the exhaust opens.
    let mut est = default_est();
    let mut saw_contact = false;
    let mut outs = Vec::new();
    for s in grasp_scenario(1.7) {
        let o = est.step(&s.0);
        saw_contact |= o.contact;
        outs.push((s, o));
    }
    assert!(saw_contact);
    let at = |t: f64| &outs[(t / 1e-3).round() as usize];
    // Sealed and holding the object (0.95 s): F_e and y recovered in passive mode too.
    let (s, o) = at(0.95);
    println!(
        "t=0.95: y {:.4} mm (true {:.4}), F_e {:.4} N (true {:.4})",
        o.y * 1e3,
        s.1 * 1e3,
        o.F_e,
        s.2
    );
    assert!((o.y - s.1).abs() < 1e-6 && (o.F_e - s.2).abs() < 0.01);
    assert!(o.contact && !o.contact_lost && !o.leak_suspected);
    // After the pull-out (1.05 s): loss latched.
    let (_, o) = at(1.05);
    assert!(o.contact_lost && !o.contact);
    let (_, o) = at(1.7);
    assert!(o.contact_lost && !o.leak_suspected && !o.sensor_fault);
}

#[test]
fn bad_samples_are_rejected_and_leave_no_trace() {
    let p_atm = 101_325.0;
    let good = inputs();
    let k_bad = 700;
    let bad_variants: Vec<(&str, Input<f64>)> = {
        let g = good[k_bad];
        vec![
            ("p1 NaN", Input { p1: f64::NAN, ..g }),
            ("p2 NaN", Input { p2: f64::NAN, ..g }),
            (
                "p1 +inf",
                Input {
                    p1: f64::INFINITY,
                    ..g
                },
            ),
            (
                "p2 -inf",
                Input {
                    p2: f64::NEG_INFINITY,
                    ..g
                },
            ),
            ("p2 negative", Input { p2: -5_000.0, ..g }),
            ("p1 zero", Input { p1: 0.0, ..g }),
            ("p2 above p_max", Input { p2: 500_000.0, ..g }),
            ("p1 below p_min", Input { p1: 1_000.0, ..g }),
            ("dt zero", Input { dt: 0.0, ..g }),
            ("dt negative", Input { dt: -1e-3, ..g }),
            ("dt NaN", Input { dt: f64::NAN, ..g }),
            (
                "dt inf",
                Input {
                    dt: f64::INFINITY,
                    ..g
                },
            ),
            (
                "gravity NaN",
                Input {
                    gravity_dir: f64::NAN,
                    ..g
                },
            ),
        ]
    };
    let _ = p_atm;

    // Reference run without the bad sample.
    let mut reference = default_est();
    let ref_out: Vec<Output<f64>> = good.iter().map(|i| reference.step(i)).collect();

    for (what, bad) in &bad_variants {
        let mut est = default_est();
        let mut outs = Vec::new();
        for (k, i) in good.iter().enumerate() {
            if k == k_bad {
                let before = *est.state();
                let o = est.step(bad);
                assert!(o.sensor_fault, "{what}: sensor_fault not set");
                assert!(
                    same_but_fault(&o, &ref_out[k - 1]),
                    "{what}: output is not the last valid one"
                );
                assert_eq!(*est.state(), before, "{what}: state touched");
                assert_eq!(est.output(), ref_out[k - 1], "{what}: output() changed");
            }
            outs.push(est.step(i));
        }
        // Bit-identical afterwards (PartialEq on f64 is exact).
        assert_eq!(
            outs, ref_out,
            "{what}: trajectory differs after the bad sample"
        );
        assert_eq!(
            *est.state(),
            *reference.state(),
            "{what}: final state differs"
        );
    }
}

#[test]
fn bad_sample_before_any_good_one() {
    let mut est = default_est();
    let first = est.output();
    let o = est.step(&Input {
        p1: f64::NAN,
        p2: 101_325.0,
        dt: 1e-3,
        ..Input::default()
    });
    assert!(o.sensor_fault);
    assert!(same_but_fault(&o, &first));
    // The rest output is the linkage at y = 0.
    assert_eq!(o.y, 0.0);
    assert!((o.theta - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
}

#[test]
fn gauge_inputs_equal_absolute_inputs() {
    let good = inputs();
    let mut p = Params::default();
    p.calib.tare_at_init = false;
    let mut abs = Estimator::new(p).unwrap();
    p.gauge_inputs = true;
    let mut gauge = Estimator::new(p).unwrap();
    let mut max_dy: f64 = 0.0;
    let mut max_df: f64 = 0.0;
    for i in &good {
        let a = abs.step(i);
        let g = gauge.step(&Input {
            p1: i.p1 - p.p_atm,
            p2: i.p2 - p.p_atm,
            ..*i
        });
        max_dy = max_dy.max((a.y - g.y).abs());
        max_df = max_df.max((a.F_e - g.F_e).abs());
        assert_eq!(a.contact, g.contact);
    }
    // Only the rounding of (p − p_atm) + p_atm differs.
    assert!(max_dy < 1e-12 && max_df < 1e-6, "dy {max_dy}, dF {max_df}");
    // A gauge reading of −101.4 kPa is an absolute pressure below zero.
    let o = gauge.step(&Input {
        p1: 0.0,
        p2: -101_400.0,
        dt: 1e-3,
        ..Input::default()
    });
    assert!(o.sensor_fault);
}

#[test]
fn y_beyond_the_linkage_reach_is_clamped_and_flagged() {
    let mut est = default_est();
    let p = *est.params();
    // P2 for y = 14 mm (the default linkage reaches 12.3 mm at θ = 0.05 rad).
    let p2 = 101_325.0 * p.calib.S / (p.calib.S - 0.014);
    let mut o = Output::default();
    for _ in 0..200 {
        o = est.step(&Input {
            p1: 300_000.0,
            p2,
            dt: 1e-3,
            valve_inflate: true,
            ..Input::default()
        });
    }
    assert!(o.sensor_fault);
    assert!(o.y < 0.0124 && o.y > 0.012, "clamped y = {}", o.y);
    assert!((o.theta - estimator::estimator::THETA_MARGIN).abs() < 1e-12);
    assert!(o.F_e.is_finite() && o.y_dot == 0.0);
}

/// A change to the default parameters.
type Mutation = fn(&mut Params<f64>);

fn msg(mutate: impl Fn(&mut Params<f64>)) -> String {
    let mut p = Params::default();
    mutate(&mut p);
    Estimator::new(p).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn bad_parameters_are_named() {
    assert!(Estimator::new(Params::default()).is_ok());
    // Each mutation of the defaults and the message that must name it.
    let cases: [(Mutation, &str); 13] = [
        (
            |p| {
                p.linkage.L = 0.02;
                p.linkage.R = 0.03
            },
            "linkage.L (0.02 m) must exceed linkage.R (0.03 m)",
        ),
        (
            |p| p.linkage.R = -0.01,
            "linkage.R (-0.01 m) must be positive",
        ),
        (
            |p| p.observer.K_O = 0.0,
            "observer.K_O (0 1/s) must be positive",
        ),
        (|p| p.calib.S = -0.05, "calib.S (-0.05 m) must be positive"),
        (
            |p| p.observer.dt = 0.0,
            "observer.dt (0 s) must be positive",
        ),
        (
            |p| p.calib.P0 = f64::NAN,
            "calib.P0 (NaN Pa) must be finite",
        ),
        (
            |p| p.linkage.m5 = f64::INFINITY,
            "linkage.m5 (inf kg) must be finite",
        ),
        (|p| p.bellows.mu = 0.6, "bellows.mu (0.6) must be below 0.5"),
        (
            |p| p.p_max = 1000.0,
            "p_max (1000 Pa) must exceed p_min (1325 Pa)",
        ),
        (
            |p| p.detect.mu_cld = 5.0,
            "detect.mu_cld (5 N/s) must be negative (a force drop rate)",
        ),
        (
            |p| p.detect.hysteresis = 2.0,
            "detect.hysteresis (2 N) must be below detect.mu_cd (1 N)",
        ),
        (
            |p| p.passive.noise_p1 = 0.0,
            "passive.noise_p1 (0 Pa) must be positive",
        ),
        (
            |p| p.detect.forgetting = 1.5,
            "detect.forgetting (1.5) must not exceed 1",
        ),
    ];
    for (mutate, expected) in cases {
        assert_eq!(msg(mutate), expected);
    }
    // A linkage that cannot reach y = +10 mm: short crank.
    let m = msg(|p| {
        p.linkage.R = 0.008;
        p.linkage.L = 0.030;
        p.linkage.y_C = (0.030f64.powi(2) - 0.008f64.powi(2)).sqrt();
    });
    assert!(
        m.starts_with("linkage.y_C (0.0289") && m.contains("+10 mm beyond the linkage's reach"),
        "{m}"
    );
    // Odd polynomial softening to a negative stiffness within the stroke.
    let m = msg(|p| {
        p.calib.spring_model = estimator::estimator::SpringKind::OddPolynomial;
        p.calib.k3 = -1.0e7;
    });
    assert!(m.starts_with("calib.k3 (-10000000 N/m3)"), "{m}");
}

#[test]
fn input_cast_rounds_each_value_to_nearest() {
    let i = Input {
        p1: 101_325.123_456_789,
        p2: 0.1,
        valve_inflate: true,
        valve_exhaust: false,
        gravity_dir: -0.3,
        dt: 1e-3,
    };
    let j = i.cast::<f32>();
    // `as` rounds to nearest (the Rust reference); the flags pass unchanged.
    assert_eq!(
        (j.p1, j.p2, j.gravity_dir, j.dt),
        (i.p1 as f32, i.p2 as f32, i.gravity_dir as f32, i.dt as f32)
    );
    assert_ne!(j.p1 as f64, i.p1, "p1 is not representable in f32");
    assert!(j.valve_inflate && !j.valve_exhaust);
    assert_eq!(i.cast::<f64>(), i);
}

#[test]
fn f32_follows_f64() {
    let good = inputs();
    let mut p = Params::default();
    p.calib.tare_at_init = false;
    let mut e64 = Estimator::new(p).unwrap();
    let mut e32 = Estimator::<f32>::new(p.cast::<f32>()).unwrap();
    let (mut dy, mut dx, mut df, mut dv) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut flag_mismatch = 0;
    for i in &good {
        let a = e64.step(i);
        let b = e32.step(&i.cast::<f32>());
        dy = dy.max((a.y - b.y as f64).abs());
        dx = dx.max((a.x_f - b.x_f as f64).abs());
        df = df.max((a.F_e - b.F_e as f64).abs());
        dv = dv.max((a.y_dot - b.y_dot as f64).abs());
        if a.contact != b.contact || a.contact_lost != b.contact_lost {
            flag_mismatch += 1;
        }
    }
    println!("f32 vs f64: |dy| {dy:.3e} m, |dx_f| {dx:.3e} m, |dF_e| {df:.3e} N, |dy_dot| {dv:.3e} m/s, flag mismatches {flag_mismatch}");
    // Measured on this grasp: 4.2e-9 m, 2.1e-8 m, 7.1e-6 N (the f32 rounding of
    // 1.6e5 Pa is 0.016 Pa, 7.7e-6 N of A_eff (P1 − P2)). Bounds: about 10×.
    assert!(dy < 5e-8, "dy {dy}");
    assert!(dx < 2e-7, "dx {dx}");
    assert!(df < 1e-4, "dF {df}");
    assert_eq!(flag_mismatch, 0, "flags differ on {flag_mismatch} samples");
}

#[test]
fn state_copy_continues_bit_identically() {
    let good = inputs();
    let mut a = default_est();
    for i in &good[..900] {
        a.step(i);
    }
    let saved: EstimatorState<f64> = *a.state();
    let mut b = default_est();
    b.set_state(saved).unwrap();
    for i in &good[900..] {
        assert_eq!(a.step(i), b.step(i));
    }
    assert_eq!(a.state(), b.state());
}

#[test]
fn reset_returns_to_new() {
    let good = inputs();
    let mut a = default_est();
    let fresh = *a.state();
    let first: Vec<_> = good.iter().map(|i| a.step(i)).collect();
    a.reset();
    assert_eq!(*a.state(), fresh);
    let second: Vec<_> = good.iter().map(|i| a.step(i)).collect();
    assert_eq!(first, second);
}

#[test]
fn set_state_rejects_non_finite() {
    let mut a = default_est();
    a.step(&inputs()[0]);
    let before = *a.state();
    let mut bad = before;
    bad.observer.r = f64::NAN;
    let e = a.set_state(bad).unwrap_err();
    assert_eq!(e.name, "state.observer.r");
    assert_eq!(e.to_string(), "state.observer.r (NaN) must be finite");
    assert_eq!(*a.state(), before);
    let mut bad = before;
    bad.p0 = -1.0;
    assert_eq!(a.set_state(bad).unwrap_err().name, "state.p0");
}

#[test]
fn explicit_tare_declares_zero() {
    let mut est = default_est();
    let p = *est.params();
    // Sitting at y = 3 mm; tare there, then the same pressure reads y = 0.
    let p2 = 101_325.0 * p.calib.S / (p.calib.S - 0.003);
    let i = Input {
        p1: 150_000.0,
        p2,
        dt: 1e-3,
        valve_inflate: true,
        ..Input::default()
    };
    for _ in 0..100 {
        est.step(&i);
    }
    assert!((est.output().y - 0.003).abs() < 1e-9);
    est.tare(p2).unwrap();
    let o = est.step(&i);
    assert!(o.y.abs() < 1e-12 && o.y_dot == 0.0);
    assert_eq!(
        est.tare(f64::NAN).unwrap_err().to_string(),
        "tare.p2 (NaN Pa) is not a finite pressure within [p_min, p_max]"
    );
}
