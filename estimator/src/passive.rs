//! Passive mode: both valves closed, a second measurement of y from P1.
//!
//! With the inflation and the exhaust valve closed the active chamber is sealed
//! as well (the paper's "passive mechanical stimuli detection", Fig. 17–19): a
//! squeeze elongates the active chamber and compresses the passive one, so
//! ΔP1 < 0 and ΔP2 > 0. The active chamber's volume grows with y,
//! V1 = A (S1 + y) (the mirror of Eq. 19), and Boyle's law (Eq. 17, absolute
//! pressure: ERRATA 5) on it from the sealing instant gives
//!
//! ```text
//! P1 (S1 + y) = P1_seal (S1 + y_seal) φ1   ⇒   y1 = (S1 + y_seal) (P1_seal/P1) φ1 − S1
//! ```
//!
//! where φ1 = T1/T_w is the same thermal correction as the passive chamber's
//! ([`crate::gas::ThermalState`], ERRATA 6), started at rest when the chamber is
//! sealed. y_seal is the passive chamber's Eq. 22 value y2 at that instant (the
//! raw value, not the filtered one, which can overshoot while the slider
//! still moves). This is the re-tare of the active chamber: its gas amount is
//! unknown while a valve is open, and known from then on.
//!
//! y1 and y2 are independent measurements; they are fused with inverse-variance
//! weights, the variance of each being (∂y/∂P · σ_P)² from its sensor noise.
//! A leak in either chamber breaks one of the two gas laws and makes them
//! disagree: |y1 − y2| above `leak_threshold` for `leak_time` sets
//! `leak_suspected`, which latches until a reset.
//!
//! The noise of y_seal is a constant offset of y1 for the sealed period; the
//! fusion treats it as zero (it is σ_y2 at one sample, a fraction of a 1 mm threshold).
use crate::gas::ThermalState;
use crate::{c, Real};
use serde::{Deserialize, Serialize};
/// This stage's parameters: declared by their rows in [`crate::schema`], generated in
/// [`crate::params`].
pub use crate::params::PassiveParams;


/// The inputs of one passive-mode sample, all absolute pressures in Pa.
#[derive(Clone, Copy, Debug)]
pub struct PassiveSample<T> {
    /// Active-chamber pressure, Pa.
    pub p1: T,
    /// Passive-chamber displacement from Eq. 22 (with thermal correction), m.
    pub y2: T,
    /// Its sensitivity ∂y2/∂P2, m/Pa.
    pub dy2_dp2: T,
    /// Both valves closed.
    pub sealed: bool,
    /// Time since the previous sample, s.
    pub dt: T,
}

/// State of the passive-mode monitor.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[allow(non_snake_case)]
pub struct PassiveMonitor<T> {
    /// Both valves were closed at the last sample.
    pub sealed: bool,
    /// Time since sealing, s.
    pub since_seal: T,
    /// P1 at the re-tare, Pa.
    pub p1_seal: T,
    /// y at the re-tare, m.
    pub y_seal: T,
    /// Thermal state of the sealed active chamber.
    pub thermal1: ThermalState<T>,
    /// Last y1, m (equal to y2 when not sealed).
    pub y1: T,
    /// How long |y1 − y2| has exceeded the threshold, s.
    pub disagree_time: T,
    /// Latched leak flag.
    pub leak_suspected: bool,
}

impl<T: Real> PassiveMonitor<T> {
    /// Processes a sample; returns the displacement measurement to filter: the
    /// fused y in passive mode, y2 otherwise. `S1` is the active chamber's
    /// effective length, m; `tau_th` its thermal time constant, s.
    #[allow(non_snake_case)]
    pub fn update(&mut self, s: &PassiveSample<T>, S1: T, tau_th: T, p: &PassiveParams<T>) -> T {
        if !s.sealed {
            self.sealed = false;
            self.disagree_time = T::zero();
            self.y1 = s.y2;
            return s.y2;
        }
        let half = s.dt * c::<T>(0.5);
        if !self.sealed {
            self.sealed = true;
            self.since_seal = T::zero();
        } else {
            self.since_seal += s.dt;
        }
        if self.since_seal < p.settle_time - half || self.since_seal == T::zero() {
            // Re-tare: from here on the active chamber's gas amount is known.
            self.p1_seal = s.p1;
            self.y_seal = s.y2;
            self.thermal1 = ThermalState::at_rest(s.p1);
            self.y1 = s.y2;
            self.disagree_time = T::zero();
            return s.y2;
        }
        self.thermal1.update(s.p1, s.dt, tau_th);
        let length = S1 + self.y_seal;
        let ratio = self.p1_seal / s.p1 * self.thermal1.phi;
        let y1 = length * ratio - S1;
        self.y1 = y1;

        // Inverse-variance fusion: σ1 = |∂y1/∂P1| σ_P1 = (S1 + y_seal) P1_seal φ1 / P1² · σ_P1.
        let sigma1 = length * ratio / s.p1 * p.noise_p1;
        let sigma2 = s.dy2_dp2.abs() * p.noise_p2;
        let (v1, v2) = (sigma1 * sigma1, sigma2 * sigma2);
        let fused = (y1 * v2 + s.y2 * v1) / (v1 + v2);

        if (y1 - s.y2).abs() > p.leak_threshold {
            self.disagree_time += s.dt;
            if self.disagree_time >= p.leak_time - half {
                self.leak_suspected = true;
            }
        } else {
            self.disagree_time = T::zero();
        }
        fused
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: f64 = 0.058658;
    const S1: f64 = 0.058658;
    const P0: f64 = 101_325.0;
    const DT: f64 = 1e-3;

    /// These tests exercise the measurement itself, so the reference is taken
    /// at the moment of sealing (settle_time = 0; the default waits 5 s).
    fn retare_at_sealing() -> PassiveParams<f64> {
        PassiveParams { settle_time: 0.0, ..PassiveParams::default() }
    }

    /// Isothermal Boyle plant of both chambers (independent of the code under test).
    fn p2_of(y: f64) -> f64 {
        P0 * S / (S - y)
    }
    fn y2_of(p2: f64) -> f64 {
        S * (p2 - P0) / p2
    }
    fn sample(p1: f64, p2: f64, sealed: bool) -> PassiveSample<f64> {
        PassiveSample {
            p1,
            y2: y2_of(p2),
            dy2_dp2: S * P0 / (p2 * p2),
            sealed,
            dt: DT,
        }
    }

    #[test]
    fn sealed_active_chamber_measures_y() {
        let p = retare_at_sealing();
        let mut m = PassiveMonitor::<f64>::default();
        // Inflated to y = 5 mm at 250 kPa, then both valves close.
        let (y_seal, p1_seal) = (0.005, 250_000.0);
        assert_eq!(
            m.update(&sample(p1_seal, p2_of(y_seal), false), S1, 0.0, &p),
            y2_of(p2_of(y_seal))
        );
        m.update(&sample(p1_seal, p2_of(y_seal), true), S1, 0.0, &p);
        // A squeeze to y = 8 mm: Boyle on V1 = A (S1 + y).
        let y = 0.008;
        let p1 = p1_seal * (S1 + y_seal) / (S1 + y);
        let fused = m.update(&sample(p1, p2_of(y), true), S1, 0.0, &p);
        assert!((m.y1 - y).abs() < 1e-12, "y1 = {}", m.y1);
        assert!((fused - y).abs() < 1e-12);
        assert!(p1 < p1_seal, "a squeeze lowers P1 (Fig. 17)");
    }

    #[test]
    fn fusion_weights_follow_the_sensitivities() {
        // Monte Carlo: the fused y must have variance σ1²σ2²/(σ1² + σ2²), with σi the
        // sensitivities (central differences here) times the sensor noise.
        let p = retare_at_sealing();
        let (y, y_seal, p1_seal) = (0.006, 0.004, 300_000.0);
        let p1_true = p1_seal * (S1 + y_seal) / (S1 + y);
        let p2_true = p2_of(y);
        let h = 1.0;
        let d1 = ((p1_seal * (S1 + y_seal) / (p1_true + h))
            - (p1_seal * (S1 + y_seal) / (p1_true - h)))
            / (2.0 * h);
        let d2 = (y2_of(p2_true + h) - y2_of(p2_true - h)) / (2.0 * h);
        let (v1, v2) = ((d1 * 50.0).powi(2), (d2 * 50.0).powi(2));
        let expected_sd = (v1 * v2 / (v1 + v2)).sqrt();

        let mut m = PassiveMonitor::<f64>::default();
        m.update(&sample(p1_seal, p2_of(y_seal), true), S1, 0.0, &p);
        let mut seed = 7u64;
        let mut gauss = || {
            let mut u = [0.0; 2];
            for v in u.iter_mut() {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                *v = ((seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
            }
            (-2.0 * u[0].ln()).sqrt() * (2.0 * core::f64::consts::PI * u[1]).cos()
        };
        let n = 100_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let s = sample(p1_true + 50.0 * gauss(), p2_true + 50.0 * gauss(), true);
            let e = m.update(&s, S1, 0.0, &p) - y;
            sum += e;
            sum2 += e * e;
        }
        let mean = sum / n as f64;
        let sd = (sum2 / n as f64 - mean * mean).sqrt();
        assert!(
            mean.abs() < 5.0 * sd / (n as f64).sqrt() + 1e-9,
            "bias {mean}"
        );
        assert!(
            (sd / expected_sd - 1.0).abs() < 0.02,
            "sd {sd} vs {expected_sd}"
        );
        // Fusion must beat both single measurements.
        assert!(sd < v1.sqrt().min(v2.sqrt()));
    }

    #[test]
    fn leak_is_flagged_after_the_persistence_time_and_latches() {
        let p = retare_at_sealing();
        let mut m = PassiveMonitor::<f64>::default();
        let (y, p1_seal) = (0.005, 250_000.0);
        m.update(&sample(p1_seal, p2_of(y), true), S1, 0.0, &p);
        // The active chamber leaks: P1 decays 2 %/s while y stays put, so y1 drifts up.
        let mut flagged_at = None;
        for k in 1..=3000 {
            let p1 = p1_seal * (1.0 - 0.02 * k as f64 * DT);
            m.update(&sample(p1, p2_of(y), true), S1, 0.0, &p);
            if m.leak_suspected && flagged_at.is_none() {
                flagged_at = Some(k);
            }
        }
        // |y1 − y2| = (S1 + y) 0.02 t / (1 − 0.02 t) crosses 1 mm at t = 0.774 s; + 0.5 s.
        let t_cross = 1e-3 / ((S1 + y) * 0.02 + 1e-3 * 0.02);
        let k = flagged_at.expect("leak flagged");
        assert!(
            ((k as f64) * DT - (t_cross + 0.5)).abs() < 2.5e-3,
            "flagged at {k}, expected {}",
            t_cross + 0.5
        );
        // Latched after the valves open again.
        m.update(&sample(p1_seal, p2_of(y), false), S1, 0.0, &p);
        assert!(m.leak_suspected);
    }

    #[test]
    fn short_disagreement_is_not_a_leak_and_no_leak_without_one() {
        let p = retare_at_sealing();
        let mut m = PassiveMonitor::<f64>::default();
        let (y_seal, p1_seal) = (0.002, 200_000.0);
        m.update(&sample(p1_seal, p2_of(y_seal), true), S1, 0.0, &p);
        for k in 1..=5000 {
            let y = y_seal + 0.004 * (k as f64 * DT * 3.0).sin();
            let mut p1 = p1_seal * (S1 + y_seal) / (S1 + y);
            // A 0.3 s glitch of 2 mm-equivalent on P1 every 2 s.
            if k % 2000 < 300 {
                p1 *= 0.97;
            }
            m.update(&sample(p1, p2_of(y), true), S1, 0.0, &p);
        }
        assert!(!m.leak_suspected);
    }

    #[test]
    fn reseal_retares() {
        let p = retare_at_sealing();
        let mut m = PassiveMonitor::<f64>::default();
        m.update(&sample(200_000.0, p2_of(0.002), true), S1, 0.0, &p);
        m.update(&sample(200_000.0, p2_of(0.002), false), S1, 0.0, &p);
        // Re-inflated to 9 mm at 280 kPa and sealed again: new reference.
        m.update(&sample(280_000.0, p2_of(0.009), true), S1, 0.0, &p);
        assert_eq!((m.p1_seal, m.y_seal), (280_000.0, y2_of(p2_of(0.009))));
        let p1 = 280_000.0 * (S1 + 0.009) / (S1 + 0.007);
        m.update(&sample(p1, p2_of(0.007), true), S1, 0.0, &p);
        assert!((m.y1 - 0.007).abs() < 1e-12);
    }

    #[test]
    fn settle_time_keeps_following_the_reference() {
        let p = PassiveParams {
            settle_time: 0.1,
            ..PassiveParams::default()
        };
        let mut m = PassiveMonitor::<f64>::default();
        // A warm chamber cooling after sealing: P1 falls 5 % in the first 100 ms, then holds.
        for k in 0..=400 {
            let p1 = 250_000.0 * (1.0 - 0.05 * (k.min(99) as f64 / 99.0));
            m.update(&sample(p1, p2_of(0.005), true), S1, 0.0, &p);
        }
        assert!((m.y1 - y2_of(p2_of(0.005))).abs() < 1e-12, "y1 = {}", m.y1);
    }
}
