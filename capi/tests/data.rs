//! The recorded pressures of `examples/data/grasp.csv`.
//!
//! The file is a grasp on the default gripper simulated by the estimator's own
//! closed-loop test plant (crate `mechanoreception-testplant`: Eq. 23 with ERRATA 8–10,
//! Boyle chambers, RK4 at 50 kHz), sampled at 1 kHz with the sensor's noise
//! (50 Pa Gaussian, `passive.noise_p*`) and 0.1 Pa quantisation, the true y and
//! F_e alongside. Regenerate with
//! `cargo test -p mechanoreception-capi --test data -- --ignored`.
use mechanoreception_testplant as plant;

mod csv;

use std::path::Path;

use estimator::testing::Noise;

/// Sensor noise, Pa (the default `passive.noise_p1/p2`).
const SIGMA_P: f64 = 50.0;

#[test]
#[ignore = "writes examples/data/grasp.csv"]
fn regenerate_grasp_csv() {
    let mut noise = Noise(0x2545_F491_4F6C_DD1D);
    let mut text = String::from(csv::HEADER);
    text.push('\n');
    for (k, (input, y, f_e)) in plant::grasp_scenario(1.7).iter().enumerate() {
        let p1 = input.p1 + SIGMA_P * noise.gauss();
        let p2 = input.p2 + SIGMA_P * noise.gauss();
        text.push_str(&format!(
            "{:.3},{:.1},{:.1},{},{},{:.9},{:.6}\n",
            k as f64 * input.dt,
            p1,
            p2,
            input.valve_inflate as u8,
            input.valve_exhaust as u8,
            y,
            f_e
        ));
    }
    std::fs::write(csv::path(), text).unwrap();
}

#[test]
fn recording_is_small_and_well_formed() {
    let bytes = std::fs::metadata(csv::path()).unwrap().len();
    assert!(bytes < 200_000, "{bytes} bytes");
    let rows = csv::read();
    assert_eq!(rows.len(), 1701);
    for (k, r) in rows.iter().enumerate() {
        assert!((r.t - k as f64 * 1e-3).abs() < 1e-9);
        // Inside the XGZP6847's range (p_min, p_max of the default parameters).
        assert!(r.p1 > 1_325.0 && r.p1 < 401_325.0 && r.p2 > 1_325.0 && r.p2 < 401_325.0);
    }
    // The valve schedule of the scenario: inflate until 0.8 s, sealed until 1.3 s, then exhaust.
    assert!(rows[799].valve_inflate && !rows[800].valve_inflate && !rows[800].valve_exhaust);
    assert!(rows[1300].valve_exhaust && !rows[1299].valve_exhaust);
    assert!(Path::new(&csv::path()).exists());
}

/// The estimator, fed the noisy recording, recovers the plant's truth within the
/// noise it documents for 50 Pa (σ_ŷ ≈ 0.65 × 29 µm = 19 µm from ∂y/∂P2 = S P0/P², σ_F ≈ 16 mN
/// per sample): proof that the
/// file is the physically consistent grasp it claims to be.
#[test]
fn estimator_recovers_the_recorded_truth() {
    let rows = csv::read();
    let prm = estimator::Params::default();
    let (s, p_atm) = (prm.calib.S, 101_325.0);
    let mut est = estimator::Estimator::new(prm).unwrap();
    // tare_at_init takes P0 from the first, noisy, P2 sample: y is then offset by
    // S (P_atm − P2[0]) / P2 (Eq. 22), a bias of the sensor, not of the estimator.
    let p2_first = rows[0].p2;
    let (mut sy, mut n, mut f_sum, mut f_n) = (0.0, 0usize, 0.0, 0usize);
    for r in &rows {
        let o = est.step(&r.input());
        if r.t > 0.05 && r.t < 0.8 {
            let p2_true = p_atm * s / (s - r.y_true);
            let y_expected = r.y_true + s * (p_atm - p2_first) / p2_true;
            sy += (o.y - y_expected).powi(2);
            n += 1;
        }
        // Steady 3 N load (reached at 0.65 s), valves open, at least ten observer
        // time constants (K_O = 100 1/s) later: the lag of the 60 N/s load ramp
        // has decayed; the tare offset above adds ~0.02 N.
        if r.t > 0.75 && r.t < 0.80 {
            f_sum += o.F_e - r.f_e_true;
            f_n += 1;
        }
    }
    let rms_y = (sy / n as f64).sqrt();
    let mean_f = f_sum / f_n as f64;
    assert!(rms_y < 25e-6, "rms y error {rms_y} m");
    assert!(mean_f.abs() < 0.05, "mean F_e error {mean_f} N");
}
