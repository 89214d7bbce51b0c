//! Sensor supervision: the faults a single sample cannot show.
//!
//! The estimator already refuses a sample that is bad on its face (non-finite,
//! or outside [`crate::Params::p_min`, `p_max`]). Three faults look plausible
//! sample by sample and need a rule over time; each rule is off until its
//! threshold is set (`faults.*`), because each depends on the sensor in use:
//!
//! - **Stuck sensor, dropout.** A reading equal bit for bit to the
//!   `stuck_readings` readings before it is a sensor (or a bus) that stopped
//!   updating. The rule counts readings, not time: an importer that steps the
//!   FMU slower than the sensor samples sees fewer readings, each as likely to
//!   repeat. A live sensor dithers: with white noise σ and an ADC step q, a
//!   constant pressure gives
//!   the same code twice with probability at most p = erf(q / (2√2 σ)) (the
//!   pressure at a code centre), so a run of n equal readings has probability
//!   below pⁿ. For the XGZP6847 class on a 12-bit ADC (σ = 80 Pa,
//!   q = 97.7 Pa) p = 0.46; 50 repeats give 0.46⁵⁰ ≈ 1e-17 per reading
//!   (in a simulated hour of grasps the longest natural runs were 19 readings
//!   on P1 and 16 on P2, `tests/fmpy/soak.py`).
//!   A sensor without noise, or pinned at a range end, does repeat itself:
//!   keep the check off for a noiseless sensor, and readings at p_min or p_max
//!   (a saturated sensor, e.g. a chamber at full supply pressure) never count.
//!   A dropout shorter than `stuck_readings` goes unnoticed, and does little harm:
//!   the estimator sees a pressure that paused.
//! - **Spike.** The gas law bounds how fast a chamber pressure changes: the
//!   valves' choked flow into a few tens of millilitres, or the slider's
//!   speed through Eq. 22. A reading that moved from the last accepted one by
//!   more than `max_rate · Δt + 10 σ` (σ = `passive.noise_p1` / `noise_p2`:
//!   10 σ is 7 times the spread of a difference of two samples, a 1e-12
//!   chance) is a jump the physics cannot make. Δt runs from the last
//!   accepted sample, so the allowance grows over a gap of rejected samples
//!   as the unobserved pressure could have moved.
//! - **Offset step.** A jump whose new level persists for `step_time`,
//!   changing no faster than the physics allows, is a shift of the sensor's
//!   zero (a connector, a ground shift). It is compensated from then on: the
//!   jump, first jumped reading minus the last accepted one, is subtracted
//!   from every later reading. `sensor_fault` stays raised while a
//!   compensation is in force; a second step that brings the total back within
//!   10 σ of zero clears it. One exception: if the reading had not changed
//!   for at least `stuck_readings / 2` readings before the jump (a dropout,
//!   detected or not), and the jump is within what the pressure could have
//!   done over that
//!   frozen time as well, the new level is taken as real: the sensor resumed.
//!   A live sensor's natural runs of equal codes are far shorter (a run of
//!   25 at p = 0.46 has a chance of 4e-9), so they do not widen the allowance
//!   for spikes and steps; a dropout shorter than `stuck_readings / 2` in the
//!   middle of a fast transient is the one case taken for an offset step.
//!
//! Jumps smaller than `max_rate · Δt + 10 σ` are not detected; an offset
//! step that small biases the estimate (a P2 offset ΔP moves y by about
//! S ΔP / P0, 0.58 mm per kPa, Eq. 22).
//!
//! A rejected sample leaves the estimation state as it was (the adskalman
//! policy); the supervisor's own clock and references advance, so that the
//! time a pressure went unobserved is known, and the estimator's next
//! processed sample spans the skipped time ([`crate::estimator`]).
use crate::{c, Real};
use serde::{Deserialize, Serialize};
/// This stage's parameters: declared by their rows in [`crate::schema`], generated in
/// [`crate::params`].
pub use crate::params::FaultParams;


/// Noise multiple of the jump allowance (see the module documentation).
pub const JUMP_SIGMAS: f64 = 10.0;

impl FaultParams<f64> {
    /// The recommended thresholds for the simulated gripper's sensors (see the type).
    pub fn recommended() -> Self {
        FaultParams {
            stuck_readings: 50.0,
            max_rate_p1: 4e6,
            max_rate_p2: 2e6,
            step_time: 0.02,
        }
    }

}

impl<T: Real> FaultParams<T> {
    /// Any check is on.
    pub fn any(&self) -> bool {
        self.stuck_readings > T::zero()
            || self.max_rate_p1 > T::zero()
            || self.max_rate_p2 > T::zero()
    }
}

/// The limits one channel is checked against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChannelLimits<T> {
    /// `faults.stuck_readings` (0 = off).
    pub stuck_readings: T,
    /// `faults.max_rate_p1` or `_p2`, Pa/s (0 = off).
    pub max_rate: T,
    /// `faults.step_time`, s (0 = never compensate).
    pub step_time: T,
    /// Noise allowance of a jump, Pa (`JUMP_SIGMAS` σ).
    pub margin: T,
    /// A reading at or beyond these is saturated, not stuck, Pa (absolute).
    pub p_min: T,
    pub p_max: T,
}

/// True once a duration accumulated over whole samples reached `needed`;
/// half a sample of slack absorbs the rounding of the running sum.
fn reached<T: Real>(elapsed: T, needed: T, dt: T) -> bool {
    elapsed >= needed - dt * c::<T>(0.5)
}

/// The supervision state of one pressure channel.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct ChannelMonitor<T> {
    /// A reading has been accepted.
    pub primed: bool,
    /// Last accepted reading, compensated, Pa (absolute).
    pub reference: T,
    /// Time since it was accepted, s.
    pub since_ref: T,
    /// How long the raw reading had been unchanged when the reference was taken, s.
    pub ref_flat: T,
    /// How many repeats of the raw reading preceded the reference.
    pub ref_repeats: T,
    /// A raw reading has been seen (for the flat-line test).
    pub seen: bool,
    /// The previous finite raw reading, Pa.
    pub last_raw: T,
    /// How long the raw reading has been unchanged, s.
    pub flat: T,
    /// How many readings in a row repeated the one before.
    pub repeats: T,
    /// Offset compensation subtracted from every reading, Pa.
    pub offset: T,
    /// A jump is pending (spike or offset step, undecided).
    pub jumped: bool,
    /// First jumped reading, compensated, Pa.
    pub jump_first: T,
    /// Latest jumped reading, compensated, Pa.
    pub jump_last: T,
    /// How long the jumped level has persisted, s.
    pub jump_time: T,
    /// Allowance for the jump that counts the frozen time before it, Pa.
    pub jump_resume_allow: T,
}

/// Why a reading was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refusal {
    /// Non-finite or outside [p_min, p_max].
    Implausible,
    /// Equal to the `stuck_readings` readings before it.
    Stuck,
    /// A jump the physics cannot make (a spike, or an offset step not yet confirmed).
    Jump,
}

impl<T: Real> ChannelMonitor<T> {
    /// An offset compensation is in force.
    pub fn compensating(&self) -> bool {
        self.offset != T::zero()
    }

    fn accept(&mut self, p: T) -> T {
        self.reference = p;
        self.since_ref = T::zero();
        self.ref_flat = self.flat;
        self.ref_repeats = self.repeats;
        self.primed = true;
        self.jumped = false;
        p
    }

    /// Checks one reading `raw` (absolute, Pa; `None` if already implausible)
    /// taken `dt` (> 0) after the previous sample. Returns the compensated
    /// reading, or why it was refused.
    pub fn check(&mut self, raw: Option<T>, dt: T, lim: &ChannelLimits<T>) -> Result<T, Refusal> {
        self.since_ref += dt;
        let r = raw.ok_or(Refusal::Implausible)?;

        if self.seen && r == self.last_raw {
            self.flat += dt;
            self.repeats += T::one();
        } else {
            self.flat = T::zero();
            self.repeats = T::zero();
        }
        self.seen = true;
        self.last_raw = r;
        let saturated = r <= lim.p_min || r >= lim.p_max;
        let half = c::<T>(0.5);
        if lim.stuck_readings > T::zero() && !saturated && self.repeats >= lim.stuck_readings - half
        {
            return Err(Refusal::Stuck);
        }

        let p = r - self.offset;
        if !self.primed || lim.max_rate <= T::zero() {
            return Ok(self.accept(p));
        }
        let allow_ref = lim.max_rate * self.since_ref + lim.margin;
        let off_ref = (p - self.reference).abs();
        let near_ref = off_ref <= allow_ref;

        if self.jumped {
            self.jump_time += dt;
            let off_jump = (p - self.jump_last).abs();
            let near_jump = off_jump <= lim.max_rate * dt + lim.margin;
            // Without step_time a level the allowance has caught up with is taken.
            let never_step = lim.step_time <= T::zero();
            if near_jump && !(near_ref && (off_ref <= off_jump || never_step)) {
                self.jump_last = p;
                if lim.step_time > T::zero() && reached(self.jump_time, lim.step_time, dt) {
                    let step = self.jump_first - self.reference;
                    if step.abs() <= self.jump_resume_allow {
                        // The jump fits the time the reading was frozen: it resumed.
                        return Ok(self.accept(p));
                    }
                    self.offset += step;
                    if self.offset.abs() <= lim.margin {
                        self.offset = T::zero();
                    }
                    return Ok(self.accept(r - self.offset));
                }
                return Err(Refusal::Jump);
            }
            if near_ref {
                // The spike is over.
                return Ok(self.accept(p));
            }
            self.start_jump(p, lim);
            return Err(Refusal::Jump);
        }
        if near_ref {
            return Ok(self.accept(p));
        }
        self.start_jump(p, lim);
        Err(Refusal::Jump)
    }

    fn start_jump(&mut self, p: T, lim: &ChannelLimits<T>) {
        self.jumped = true;
        self.jump_first = p;
        self.jump_last = p;
        self.jump_time = T::zero();
        // A run of half the stuck count has a chance below 1e-8 on a live
        // sensor (0.46^25): the reading was frozen, not the sensor offset.
        let frozen =
            lim.stuck_readings > T::zero() && self.ref_repeats >= lim.stuck_readings * c::<T>(0.5);
        self.jump_resume_allow = if frozen {
            lim.max_rate * (self.since_ref + self.ref_flat) + lim.margin
        } else {
            -T::one()
        };
    }
}

/// The supervision of both channels.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct SensorMonitor<T> {
    /// Active chamber (P1).
    pub p1: ChannelMonitor<T>,
    /// Passive chamber (P2).
    pub p2: ChannelMonitor<T>,
}

impl<T: Real> SensorMonitor<T> {
    /// An offset compensation is in force on either sensor.
    pub fn compensating(&self) -> bool {
        self.p1.compensating() || self.p2.compensating()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1e-3;
    const P: f64 = 150_000.0;

    fn lim<T: Real>() -> ChannelLimits<T> {
        ChannelLimits {
            stuck_readings: c(50.0),
            max_rate: c(2e6),
            step_time: c(0.02),
            margin: c(800.0),
            p_min: c(1_325.0),
            p_max: c(401_325.0),
        }
    }

    /// A reading that dithers by ±100 Pa around `p` (never twice the same).
    fn live(k: usize, p: f64) -> f64 {
        p + [0.0, 100.0, -100.0, 50.0][k % 4]
    }

    fn feed(
        m: &mut ChannelMonitor<f64>,
        xs: impl IntoIterator<Item = f64>,
    ) -> Vec<Result<f64, Refusal>> {
        xs.into_iter()
            .map(|x| m.check(Some(x), DT, &lim()))
            .collect()
    }

    #[test]
    fn a_live_sensor_passes_untouched() {
        let mut m = ChannelMonitor::default();
        for (k, r) in feed(&mut m, (0..1000).map(|k| live(k, P) + 1000.0 * k as f64))
            .into_iter()
            .enumerate()
        {
            // 1 kPa per ms is half the allowed rate.
            assert_eq!(r, Ok(live(k, P) + 1000.0 * k as f64));
        }
        assert!(!m.compensating());
    }

    #[test]
    fn a_flat_line_is_refused_after_stuck_readings_and_resumes_at_the_first_change() {
        let mut m = ChannelMonitor::default();
        feed(&mut m, (0..100).map(|k| live(k, P)));
        // 51 equal readings span 50 ms: the 51st is the first refused.
        let out = feed(&mut m, std::iter::repeat_n(P + 7.0, 200));
        assert!(out[..50].iter().all(|r| r.is_ok()), "{:?}", &out[..50]);
        assert!(out[50..].iter().all(|r| *r == Err(Refusal::Stuck)));
        // It moved meanwhile by 20 kPa: accepted at once (the 250 ms gap allows 500 kPa).
        assert_eq!(feed(&mut m, [P + 20_000.0]), vec![Ok(P + 20_000.0)]);
    }

    #[test]
    fn a_saturated_reading_is_not_stuck() {
        let mut m = ChannelMonitor::default();
        let out = feed(&mut m, std::iter::repeat_n(401_325.0, 500));
        assert!(out.iter().all(|r| r.is_ok()));
    }

    #[test]
    fn a_spike_is_refused_for_its_length_only() {
        let mut m = ChannelMonitor::default();
        feed(&mut m, (0..50).map(|k| live(k, P)));
        for len in [1usize, 3] {
            let spike = std::iter::repeat_n(P + 30_000.0, len);
            let out = feed(&mut m, spike.chain((0..5).map(|k| live(k, P))));
            assert!(
                out[..len].iter().all(|r| *r == Err(Refusal::Jump)),
                "{out:?}"
            );
            assert!(out[len..].iter().all(|r| r.is_ok()), "{out:?}");
        }
        // Just inside the allowance (2 kPa/ms · 1 ms + 800 Pa) passes.
        let base = live(4, P);
        assert_eq!(feed(&mut m, [base + 2_700.0]), vec![Ok(base + 2_700.0)]);
        assert!(!m.compensating());
    }

    #[test]
    fn an_offset_step_is_compensated_and_a_step_back_clears_it() {
        let mut m = ChannelMonitor::default();
        feed(&mut m, (0..50).map(|k| live(k, P)));
        let last = live(49, P);
        let out = feed(&mut m, (0..40).map(|k| live(k, P) + 5_000.0));
        // Refused while undecided (20 ms: samples 0..=19), then compensated.
        assert!(
            out[..20].iter().all(|r| *r == Err(Refusal::Jump)),
            "{out:?}"
        );
        let step = live(0, P) + 5_000.0 - last;
        assert_eq!(m.offset, step);
        for (k, r) in out.iter().enumerate().skip(20) {
            assert_eq!(*r, Ok(live(k, P) + 5_000.0 - step));
        }
        assert!(m.compensating());
        // The offset goes away: refused for 20 ms, then the compensation is dropped.
        let out = feed(&mut m, (0..40).map(|k| live(k, P)));
        assert!(out[..20].iter().all(|r| *r == Err(Refusal::Jump)));
        assert!(!m.compensating(), "offset left: {}", m.offset);
        for (k, r) in out.iter().enumerate().skip(20) {
            assert_eq!(*r, Ok(live(k, P)));
        }
    }

    #[test]
    fn no_compensation_without_step_time() {
        let mut m = ChannelMonitor::default();
        feed(&mut m, (0..50).map(|k| live(k, P)));
        let l = ChannelLimits {
            step_time: 0.0,
            ..lim()
        };
        // A +50 kPa level is refused until the allowance (2 kPa/ms) covers it.
        let out: Vec<_> = (0..40)
            .map(|k| m.check(Some(live(k, P) + 50_000.0), DT, &l))
            .collect();
        let first_ok = out.iter().position(|r| r.is_ok()).unwrap();
        assert!(
            (23..=26).contains(&first_ok),
            "accepted after {first_ok} samples"
        );
        assert!(!m.compensating());
    }

    #[test]
    fn a_jump_after_a_short_dropout_is_a_resume_not_an_offset() {
        let mut m = ChannelMonitor::default();
        // Rising at 1.5 kPa/ms, frozen for 30 readings (below stuck_readings), then live again.
        let ramp = |k: usize| P + 1_500.0 * k as f64 + [0.0, 60.0, -60.0][k % 3];
        feed(&mut m, (0..50).map(ramp));
        let out = feed(&mut m, std::iter::repeat_n(ramp(49), 30));
        assert!(out.iter().all(|r| r.is_ok()));
        let out = feed(&mut m, (80..140).map(ramp));
        // The first readings jump by 45 kPa: held back, then taken as they are.
        assert_eq!(out[0], Err(Refusal::Jump));
        assert!(!m.compensating(), "a resume was compensated: {}", m.offset);
        assert_eq!(*out.last().unwrap(), Ok(ramp(139)));
    }

    #[test]
    fn nan_gap_widens_the_allowance() {
        let mut m = ChannelMonitor::default();
        feed(&mut m, (0..50).map(|k| live(k, P)));
        for _ in 0..20 {
            assert_eq!(m.check(None, DT, &lim()), Err(Refusal::Implausible));
        }
        // 20 kPa after 21 ms: within 2 kPa/ms · 21 ms + 800 Pa.
        assert_eq!(feed(&mut m, [P + 20_000.0]), vec![Ok(P + 20_000.0)]);
    }

    #[test]
    fn checks_off_accept_everything_finite() {
        let mut m = ChannelMonitor::default();
        let l = ChannelLimits {
            stuck_readings: 0.0,
            max_rate: 0.0,
            ..lim()
        };
        for x in [P, P, P, 300_000.0, 2_000.0, P] {
            assert_eq!(m.check(Some(x), DT, &l), Ok(x));
        }
    }

    #[test]
    fn f32_detects_the_same_spike() {
        let mut m = ChannelMonitor::<f32>::default();
        let l = lim::<f32>();
        for k in 0..50 {
            assert!(m.check(Some(live(k, P) as f32), 1e-3, &l).is_ok());
        }
        assert_eq!(m.check(Some(180_000.0), 1e-3, &l), Err(Refusal::Jump));
        assert!(m.check(Some(P as f32), 1e-3, &l).is_ok());
    }
}
