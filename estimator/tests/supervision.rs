//! The sensor supervision (`faults.*`) inside the estimator: a noisy,
//! quantised grasp passes untouched; a stuck sensor, spikes and an offset
//! step are flagged, and the estimate stays with the fault-free one.
use mechanoreception_testplant as common;

use common::grasp_scenario;
use estimator::faults::FaultParams;
use estimator::{Estimator, Input, Output, Params};

/// 12-bit ADC step over −100…300 kPa, as on the simulated gripper.
const LSB: f64 = 400_000.0 / 4095.0;
const NOISE: f64 = 80.0;

/// Deterministic Gaussian noise (xorshift64* and Box–Muller), so the test needs no crate.
struct Noise(u64);
impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn gauss(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * core::f64::consts::PI * v).cos()
    }
}

fn quantise(p: f64) -> f64 {
    (p / LSB).round() * LSB
}

/// The grasp of `common` as a noisy 12-bit sensor would report it (absolute).
fn noisy_grasp(seed: u64) -> Vec<(Input<f64>, f64)> {
    let mut n = Noise(seed);
    grasp_scenario(1.7)
        .into_iter()
        .map(|(i, y, _)| {
            let p1 = quantise(i.p1 + NOISE * n.gauss());
            let p2 = quantise(i.p2 + NOISE * n.gauss());
            (Input { p1, p2, ..i }, y)
        })
        .collect()
}

fn supervised_params() -> Params<f64> {
    let d = Params::default();
    Params {
        faults: FaultParams::recommended(),
        passive: estimator::passive::PassiveParams {
            noise_p1: NOISE,
            noise_p2: NOISE,
            ..d.passive
        },
        ..d
    }
}

fn supervised() -> Estimator<f64> {
    Estimator::new(supervised_params()).unwrap()
}

fn run(est: &mut Estimator<f64>, inputs: &[Input<f64>]) -> Vec<Output<f64>> {
    inputs.iter().map(|i| est.step(i)).collect()
}

fn inputs(seed: u64) -> Vec<Input<f64>> {
    noisy_grasp(seed).into_iter().map(|s| s.0).collect()
}

#[test]
fn a_healthy_noisy_sensor_raises_no_fault_and_is_not_altered() {
    for seed in 1..=5 {
        let inp = inputs(seed);
        let mut plain = Estimator::new(Params {
            faults: FaultParams::default(),
            ..*supervised().params()
        })
        .unwrap();
        let mut sup = supervised();
        let a = run(&mut plain, &inp);
        let b = run(&mut sup, &inp);
        assert!(
            b.iter().all(|o| !o.sensor_fault),
            "seed {seed}: false fault"
        );
        // Nothing compensated: the estimate is bit for bit the unsupervised one.
        assert_eq!(a, b, "seed {seed}");
    }
}

#[test]
fn a_stuck_sensor_is_flagged_after_stuck_readings_and_its_samples_skipped() {
    let inp = inputs(7);
    let mut faulty = inp.clone();
    // P2 freezes at 0.9 s (sealed, holding) for 0.2 s.
    let (k0, k1) = (900, 1100);
    for i in &mut faulty[k0..k1] {
        i.p2 = inp[k0 - 1].p2;
    }
    let mut est = supervised();
    let out = run(&mut est, &faulty);
    // 50 repeats: the first flagged sample is k0 + 49 (k0 repeats k0 - 1).
    assert!(out[..k0 + 49].iter().all(|o| !o.sensor_fault));
    assert!(out[k0 + 49..k1].iter().all(|o| o.sensor_fault));
    assert!(out[k1..].iter().all(|o| !o.sensor_fault));
    // The flagged samples repeat the last good output.
    assert!(out[k0 + 49..k1].iter().all(|o| o.y == out[k0 + 48].y));
}

#[test]
fn spikes_are_skipped_and_leave_the_trajectory_as_without_them() {
    let inp = inputs(3);
    let mut faulty = inp.clone();
    let spikes = [
        (300, 40_000.0, 0.0),
        (500, 0.0, -15_000.0),
        (901, 30_000.0, 10_000.0),
    ];
    for &(k, d1, d2) in &spikes {
        faulty[k].p1 += d1;
        faulty[k].p2 += d2;
    }
    let mut clean = supervised();
    let mut est = supervised();
    let a = run(&mut clean, &inp);
    let b = run(&mut est, &faulty);
    for (k, y) in b.iter().enumerate() {
        let spike = spikes.iter().any(|s| s.0 == k);
        assert_eq!(y.sensor_fault, spike, "sample {k}");
    }
    // Skipping a sample is not replaying it: the filter misses one period of
    // motion, an error of about |ẏ| T that the tracking loop and the observer
    // (both contracting) forget within a few of their time constants
    // (1/ω_v = 2.5 ms, 1/K_O = 20 ms).
    let v_max = a.iter().map(|o| o.y_dot.abs()).fold(0.0, f64::max);
    let dy = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x.y - y.y).abs())
        .fold(0.0, f64::max);
    println!("dy {dy} m, |ydot|max T = {} m", v_max * 1e-3);
    assert!(dy < 3.0 * v_max * 1e-3);
    for (k, (x, y)) in a.iter().zip(&b).enumerate().skip(901 + 200) {
        assert!(
            (x.y - y.y).abs() < 1e-7 && (x.F_e - y.F_e).abs() < 1e-3,
            "sample {k}: not rejoined: dy {} dF {}", (x.y - y.y).abs(), (x.F_e - y.F_e).abs()
        );
    }
    assert_eq!(
        b.last().unwrap().contact_lost,
        a.last().unwrap().contact_lost
    );
}

#[test]
fn an_offset_step_on_p2_is_compensated_while_it_lasts() {
    let inp = noisy_grasp(11);
    let mut faulty: Vec<Input<f64>> = inp.iter().map(|s| s.0).collect();
    let (k0, k1) = (850, 1250);
    for i in &mut faulty[k0..k1] {
        i.p2 += 5_000.0;
    }
    let mut est = supervised();
    let out = run(&mut est, &faulty);
    assert!(out[..k0].iter().all(|o| !o.sensor_fault));
    assert!(
        out[k0..k1].iter().all(|o| o.sensor_fault),
        "flag dropped during the offset"
    );
    // 20 ms after the step back the compensation is gone.
    assert!(out[k1 + 20..].iter().all(|o| !o.sensor_fault));
    // Uncompensated, 5 kPa would read as 2.8 mm (Eq. 22); compensated, the
    // error stays that of the noise and the model (the scenario's plant
    // moves slower than the filter's bandwidth).
    let err = out[k0 + 25..k1]
        .iter()
        .zip(&inp[k0 + 25..k1])
        .map(|(o, s)| (o.y - s.1).abs())
        .fold(0.0, f64::max);
    assert!(err < 0.3e-3, "y error under compensation {err} m");
}

#[test]
fn nan_samples_leave_the_estimation_state_untouched_with_the_supervision_on() {
    let inp = inputs(5);
    let mut est = supervised();
    run(&mut est, &inp[..600]);
    let before = *est.state();
    let o = est.step(&Input {
        p1: f64::NAN,
        ..inp[600]
    });
    assert!(o.sensor_fault);
    let after = *est.state();
    // Only the supervision's clock and the skipped time moved.
    assert_eq!(
        estimator::EstimatorState {
            monitor: before.monitor,
            skipped: before.skipped,
            ..after
        },
        before
    );
    assert!(after.monitor.p1.since_ref > before.monitor.p1.since_ref);
    assert_eq!(after.skipped, 1e-3);
    // The next good sample spans both periods, and the count restarts.
    est.step(&inp[601]);
    assert_eq!(est.state().skipped, 0.0);
}

#[test]
fn supervision_parameters_are_checked_by_name() {
    let mut p = Params::default();
    p.faults.max_rate_p2 = -1.0;
    assert_eq!(
        Estimator::new(p).unwrap_err().to_string(),
        "faults.max_rate_p2 (-1 Pa/s) must not be negative"
    );
    p.faults.max_rate_p2 = 0.0;
    p.faults.stuck_readings = f64::NAN;
    assert_eq!(
        Estimator::new(p).unwrap_err().to_string(),
        "faults.stuck_readings (NaN) must be finite"
    );
}

#[test]
fn f32_flags_the_same_samples() {
    let inp = inputs(9);
    let mut faulty = inp.clone();
    faulty[400].p1 += 40_000.0;
    for i in &mut faulty[1000..1200] {
        i.p1 = inp[999].p1;
    }
    let mut e64 = supervised();
    let p32 = supervised_params().cast::<f32>();
    let mut e32 = Estimator::<f32>::new(p32).unwrap();
    for (k, i) in faulty.iter().enumerate() {
        let a = e64.step(i);
        let b = e32.step(&i.cast::<f32>());
        assert_eq!(a.sensor_fault, b.sensor_fault, "sample {k}");
    }
}
