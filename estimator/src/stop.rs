//! The slider's end stops: knowing when the force on the linkage is the stop's,
//! not an object's, and what the object's force is there.
//!
//! The momentum observer (Eq. 27–34) sees every external generalised force on
//! the linkage as τ_ext and reports it as the contact force F_e. At the ends
//! of the stroke the slider meets a hard stop; the stop's force then enters
//! τ_ext although no object is there, and the impact and the ringing that
//! follows (the fingers bounce on the stop for tens of milliseconds) look like
//! a hard, fast grasp. After a contact loss the fingers close onto the upper
//! stop, so without this module every loss is followed by false contacts.
//!
//! # When the slider is at a stop
//!
//! The slider is *at the stop* while ŷ is within `stop.band` of `stop.y_min`
//! or `stop.y_max`, and for `stop.hold` seconds after it last was (the
//! bounces leave the band briefly). Contact cannot be declared there, and
//! reaching the stop during a contact ends it: with the exhaust closed as a
//! contact loss (the fingers closed through the place where the object was),
//! with it open as a release ([`crate::detection`]).
//!
//! # The object's force at the stop
//!
//! At the stop the momentum balance (Eq. 29) holds one more unknown, the
//! stop's reaction. In F_e units (Eq. 34, per finger, > 0 opening) the
//! observer's estimate is f_obs = F_ext + F_stop, and a stop pushes, never
//! pulls: the upper stop only opens the fingers (F_stop ≥ 0), the lower one
//! only closes them (F_stop ≤ 0). The closed fingers at the upper stop hold
//! no object, so the only external force there is one closing them (a hand,
//! Fig. 17), and at the lower stop one opening them. Hence, at the upper stop,
//!
//! ```text
//! F_ext ≤ b = min(0, f_obs)                                   (S1)
//! ```
//!
//! and F_ext ≥ max(0, f_obs) at the lower one. The bound is exact while the
//! stop carries no load (f_obs is then the observer's plain estimate of
//! F_ext) and says nothing once it carries one. So F_ext is estimated as a
//! belief started at arrival whose uncertainty grows with time, and observed
//! through f_obs only where f_obs can be the external force alone (a
//! one-sided gate: a measurement on the stop's side beyond the noise is
//! censored, since the stop's load could have made it):
//!
//! ```text
//! arrival:  F̂ = min(0, F_e⁻),  P = σ_F⁻²                    (S2)
//! predict:  √P ← √P + r T,  r = stop.drift                   (S3)
//! e = f_obs − F̂,  R = σ_obs² + σ_model²
//! accept if ŷ is out of the band, or e ≤ n √(P + R):          (S4)
//!           K = P / (P + R),  F̂ ← F̂ + K e,  P ← max((1 − K) P, σ_model²)
//! report:   F_e = min(0, F̂, f_obs),  σ_F = √P  (√R where f_obs is the least)   (S5)
//! ```
//!
//! (mirrored at the lower stop: max instead of min, −e in the test). R is
//! the observer's whole σ, with the lag of a transient it has not caught up
//! yet: right after an impact f_obs still holds the stop's decaying force,
//! R is large and the update moves F̂ little. P is kept at least σ_model²:
//! f_obs's samples are correlated over the observer's time constant, and
//! the model's error is common to all of them, so counting each as a fresh
//! measurement would make F̂ overconfident and slow. The reported F_e never
//! leaves the bound (S1). F_e⁻ and σ_F⁻ are the
//! estimate and its σ of the sample before arrival: what pushed the slider
//! there (about 0 after a contact loss or when the
//! actuator drove it, the hand's force when a hand squeezed it). σ_obs is the
//! observer's own residual σ ([`crate::observer`]), n = [`GATE_SIGMAS`].
//!
//! - An impact or a loaded stop makes f_obs jump far above F̂ (S4 rejects
//!   it): F̂ is held and only its variance grows (S3), the external force
//!   being able to change unobserved only while the bound is not tight.
//! - Where f_obs falls below F̂ the bound is tight: the external force is at
//!   most f_obs, and the filter follows it (a hand squeezing harder).
//! - With ŷ out of the band the slider is clear of the stop by more than ŷ's
//!   error, so f_obs is the external force alone and is taken both ways:
//!   the flights between bounces, and a hand letting go (the slider leaves).
//! - A held F̂ that f_obs keeps contradicting is given up once P has grown
//!   so much that the gate admits f_obs: F̂ is a belief that ages honestly.
//!
//! The observer itself runs on through the stop (its gain rises on the
//! impact as on any transient), so it has caught up when the slider leaves.
//!
//! The band must exceed the worst error of ŷ near the stop (the Fig. 12
//! displacement error is 0.23 mm at most on the simulated gripper) and stay
//! clear of the y that grasps reach.
use crate::{c, Real};
use serde::{Deserialize, Serialize};

/// Gate n of (S4), in standard deviations of the innovation: an f_obs more
/// than 3 σ on the stop's side of F̂ is taken for the stop's load (noise
/// passes the gate 99.9 % of the time).
pub const GATE_SIGMAS: f64 = 3.0;

/// End-stop parameters (`stop.*`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StopParams<T> {
    /// Lower stroke limit (fingers open), m. Default −15 mm, inside the
    /// antagonistic half-stroke of 16.1 mm (Eq. 11, ERRATA 1).
    pub y_min: T,
    /// Upper stroke limit (fingers closed), m. Default 10 mm: the default
    /// linkage reaches y = 12.4 mm at θ = 0, where ∂y/∂θ vanishes (A11), so
    /// the gripper is built to stop short of it.
    pub y_max: T,
    /// Distance from a limit within which the slider counts as at the stop,
    /// m. Default 0.5 mm: twice the worst ŷ error of Fig. 12 (0.23 mm), and
    /// 1.3 mm beyond the largest y of the demo's runs off the stop (8.2 mm in
    /// the free movement of Fig. 12; grasps stay below 7.7 mm).
    pub band: T,
    /// How long the stop state outlasts the band, s. Default 50 ms: after a
    /// contact loss the slider bounces on the stop of the simulated gripper
    /// with a period of about 65 ms, out of the band for up to 45 ms each
    /// time, until the sealed chambers' damping settles it; a grasp within
    /// 50 ms of leaving a stop is not declared.
    pub hold: T,
    /// How fast the external force may change unobserved while the slider is
    /// at a stop, N/s: the σ of the held estimate grows by this much per
    /// second (S3). Default 2 N/s: a held estimate is ±0.5 N (1 σ) after
    /// 0.25 s, and ±2σ spans the 3 N of the hand squeezing the fingers in
    /// Fig. 17 after 0.75 s; the gate (S4) gives up an estimate contradicted
    /// by 1 N within 0.17 s, one contradicted by a stop's load of 5 N within
    /// 0.8 s.
    pub drift: T,
}

/// Whether the slider is at a stop, with the hold-off after it left the band,
/// and the estimate of the external force there (module doc, S1–S5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct StopMonitor<T> {
    /// At (or bouncing on) a stop.
    pub at_stop: bool,
    /// Time since ŷ was last within the band, s (while `at_stop`).
    pub since: T,
    /// ŷ is within the band now.
    pub in_band: bool,
    /// The stop last reached is the upper one (`stop.y_max`).
    pub upper: bool,
    /// F̂: the external force's estimate at the stop, N per finger (S2–S4).
    pub force: T,
    /// P: its variance, N².
    pub var: T,
}

/// What is reported at the stop for one sample (S5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StopForce<T> {
    /// The object's (external) force, N per finger.
    pub force: T,
    /// Its 1-σ uncertainty, N.
    pub sigma: T,
}

impl<T: Real> StopMonitor<T> {
    /// Starts the estimate on arrival (S2) from the estimate `f` (N) and its
    /// 1-σ uncertainty `sigma` (N) of the sample before: what pushed the
    /// slider onto the stop, without the part a stop of this side rules out.
    pub fn arrive(&mut self, f: T, sigma: T) {
        self.force = self.one_sided(f);
        self.var = sigma * sigma;
    }

    /// `f` limited to the side an external force can have at this stop:
    /// ≤ 0 at the upper one, ≥ 0 at the lower one (S1).
    fn one_sided(&self, f: T) -> T {
        if self.upper {
            f.min(T::zero())
        } else {
            f.max(T::zero())
        }
    }

    /// One sample at the stop (S3–S5): `f_obs` is the observer's estimate
    /// (N), `var_obs` its variance with the model part (N², > 0: the model
    /// part and the observer's noise floor), `sigma_model` the model part
    /// alone (N), `dt` the period (s).
    pub fn track(&mut self, f_obs: T, var_obs: T, sigma_model: T, dt: T, p: &StopParams<T>) -> StopForce<T> {
        let sd = self.var.sqrt() + p.drift * dt;
        self.var = sd * sd;
        let e = f_obs - self.force;
        let towards_stop = if self.upper { e } else { -e };
        let total = self.var + var_obs;
        if total > T::zero()
            && (!self.in_band || towards_stop <= c::<T>(GATE_SIGMAS) * total.sqrt())
        {
            let k = self.var / total;
            self.force += k * e;
            self.var -= k * self.var;
            let floor = sigma_model * sigma_model;
            if self.var < floor {
                self.var = floor;
            }
        }
        let held = self.one_sided(self.force);
        let bound = self.one_sided(f_obs);
        if (self.upper && bound < held) || (!self.upper && bound > held) {
            StopForce {
                force: bound,
                sigma: var_obs.sqrt(),
            }
        } else {
            StopForce {
                force: held,
                sigma: self.var.sqrt(),
            }
        }
    }

    /// Feeds the sample's ŷ (m) after `dt` (s); returns whether the slider is at a stop.
    pub fn update(&mut self, y: T, dt: T, p: &StopParams<T>) -> bool {
        let in_band = y >= p.y_max - p.band || y <= p.y_min + p.band;
        self.in_band = in_band;
        if in_band {
            self.upper = y >= p.y_max - p.band;
            self.at_stop = true;
            self.since = T::zero();
        } else if self.at_stop {
            self.since += dt;
            // Half a sample of slack absorbs the rounding of the running sum.
            if self.since >= p.hold - dt * c::<T>(0.5) {
                self.at_stop = false;
                self.since = T::zero();
            }
        }
        self.at_stop
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Noise;

    const DT: f64 = 1e-3;

    /// A monitor that has just arrived at the upper stop (ŷ in the band)
    /// with the estimate `f` ± `sigma` of the sample before.
    fn arrived_upper(f: f64, sigma: f64) -> (StopMonitor<f64>, StopParams<f64>) {
        let p = StopParams::default();
        let mut m = StopMonitor::<f64>::default();
        assert!(m.update(9.8e-3, DT, &p));
        m.arrive(f, sigma);
        (m, p)
    }

    /// S2–S3: a hand's −3 N known at arrival is held through an impact whose
    /// force (f_obs far above it) the gate rejects, and its σ grows by
    /// `stop.drift` per second, from the σ it arrived with.
    #[test]
    fn force_known_at_arrival_is_held_and_its_sigma_grows() {
        let (mut m, p) = arrived_upper(-3.0, 0.1);
        let (r, sm) = (0.05f64, 0.05f64);
        let mut last_sigma = 0.0;
        for k in 1..=500 {
            // The impact, then a stop that stays loaded with 11 N: beyond
            // the gate 3 √(P + R) all along (P reaches (0.1 + 2 · 0.5)² N²).
            let f_obs = if k < 30 { 40.0 } else { -3.0 + 11.0 };
            let out = m.track(f_obs, r * r + sm * sm, sm, DT, &p);
            assert_eq!(out.force, -3.0, "sample {k}");
            assert!(out.sigma > last_sigma, "sample {k}: {} after {last_sigma}", out.sigma);
            last_sigma = out.sigma;
        }
        // σ of the hold: the 0.1 N it arrived with, plus 2 N/s · 0.5 s.
        let expected = 0.1 + p.drift * 0.5;
        assert!((last_sigma - expected).abs() < 1e-9, "{last_sigma} vs {expected}");
    }

    /// S2: what the upper stop rules out is not carried in: a positive force
    /// before arrival (the lag of a lost object's force) starts the hold at 0,
    /// a negative one at the lower stop likewise.
    #[test]
    fn arrival_keeps_only_the_side_the_stop_allows() {
        let (m, _) = arrived_upper(1.2, 0.1);
        assert_eq!(m.force, 0.0);
        let p = StopParams::default();
        let mut lo = StopMonitor::<f64>::default();
        lo.update(-14.8e-3, DT, &p);
        lo.arrive(-0.7, 0.1);
        assert_eq!(lo.force, 0.0);
        lo.arrive(0.4, 0.1);
        assert_eq!(lo.force, 0.4);
    }

    /// S1, S5: whatever the observer says, the reported force never leaves
    /// the side of the bound the stop allows (≤ min(0, f_obs) at the upper
    /// stop, ≥ max(0, f_obs) at the lower), in or out of the band.
    #[test]
    fn the_one_sided_bound_is_never_violated() {
        let p = StopParams::default();
        let mut noise = Noise(3);
        for upper in [true, false] {
            let mut m = StopMonitor::<f64>::default();
            let (y_in, y_out) = if upper { (9.8e-3, 9.0e-3) } else { (-14.8e-3, -14.0e-3) };
            m.update(y_in, DT, &p);
            m.arrive(2.0 * noise.gauss(), 0.2);
            for k in 0..5000 {
                m.update(if k % 7 < 5 { y_in } else { y_out }, DT, &p);
                let f_obs = 3.0 * noise.gauss() + if k % 200 < 20 { 30.0 } else { 0.0 };
                let out = m.track(f_obs, 0.01, 0.05, DT, &p);
                let bound = if upper { f_obs.min(0.0) } else { f_obs.max(0.0) };
                if upper {
                    assert!(out.force <= bound, "upper, sample {k}: {} > {bound}", out.force);
                } else {
                    assert!(out.force >= bound, "lower, sample {k}: {} < {bound}", out.force);
                }
                assert!(out.sigma.is_finite() && out.sigma > 0.0);
            }
        }
    }

    /// S4: a tight bound is followed (a hand squeezing harder against the
    /// stop: f_obs below the hold is the external force), and out of the
    /// band f_obs is taken both ways (the hand lets go and the slider leaves).
    #[test]
    fn a_tight_bound_is_followed_and_out_of_the_band_both_ways() {
        let (mut m, p) = arrived_upper(-1.0, 0.1);
        let var_obs = 0.05f64 * 0.05 + 0.05 * 0.05;
        let mut out = m.track(-1.0, var_obs, 0.05, DT, &p);
        for _ in 0..20 {
            out = m.track(-2.5, var_obs, 0.05, DT, &p);
        }
        assert_eq!(out.force, -2.5);
        // Let go while still in the band: f_obs = 0 is 2.5 N on the stop's
        // side, as a load would be, and is not taken...
        for _ in 0..5 {
            out = m.track(0.0, var_obs, 0.05, DT, &p);
        }
        assert!(out.force < -2.4, "{}", out.force);
        // ...until ŷ leaves the band: the stop carries nothing there.
        m.update(9.0e-3, DT, &p);
        for _ in 0..10 {
            out = m.track(0.0, var_obs, 0.05, DT, &p);
        }
        assert!(out.force.abs() < 0.05, "{}", out.force);
    }

    /// S3–S4: a held estimate that f_obs contradicts by `e` on the stop's
    /// side is given up once the gate n √(P + R) reaches e, P growing as
    /// (σ0 + r t)²: the time is computed from the parameters, not taken from
    /// the output.
    #[test]
    fn a_contradicted_hold_is_given_up_when_the_gate_admits_it() {
        let (sigma0, e, r_obs) = (0.05f64, 1.1, 0.05f64);
        let (mut m, p) = arrived_upper(-4.1, sigma0);
        let var_obs = r_obs * r_obs;
        // n √((σ0 + r t)² + R) = e  ⇒  t = (√((e/n)² − R) − σ0) / r
        let n = GATE_SIGMAS;
        let t_gate = (((e / n) * (e / n) - var_obs).sqrt() - sigma0) / p.drift;
        let mut given_up = None;
        for k in 1..=2000 {
            let out = m.track(-3.0, var_obs, 0.0, DT, &p);
            if given_up.is_none() && out.force > -3.5 {
                given_up = Some(k as f64 * DT);
            }
        }
        let t = given_up.expect("never given up");
        assert!((t - t_gate).abs() <= 2.0 * DT, "given up after {t} s, gate opens at {t_gate} s");
        assert!((m.force + 3.0).abs() < 0.01, "{}", m.force);
    }

    #[test]
    fn band_and_hold() {
        let p = StopParams::default();
        let mut m = StopMonitor::<f64>::default();
        let dt = 1e-3;
        assert!(!m.update(9.4e-3, dt, &p));
        assert!(!m.update(-14.4e-3, dt, &p));
        assert!(m.update(9.6e-3, dt, &p));
        // Bouncing out of the band: still at the stop for 50 ms, then free.
        let mut free_after = None;
        for k in 1..=100 {
            if !m.update(8.0e-3, dt, &p) {
                free_after = Some(k);
                break;
            }
        }
        assert_eq!(free_after, Some(50));
        // A bounce back into the band restarts the hold.
        assert!(m.update(-14.6e-3, dt, &p));
        for _ in 0..30 {
            m.update(0.0, dt, &p);
        }
        assert!(m.update(9.9e-3, dt, &p));
        for _ in 0..49 {
            assert!(m.update(0.0, dt, &p));
        }
        assert!(!m.update(0.0, dt, &p));
    }
}
