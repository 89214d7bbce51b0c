//! Contact, contact loss, object stiffness and contour from the estimated F_e and x_f.
//!
//! - Contact: the paper declares contact when F_e crosses a threshold μ_cd
//!   (points B_i of Fig. 15). Here F_e must exceed μ_cd for `debounce` seconds;
//!   it is released once F_e stays below μ_cd − `hysteresis` as long.
//! - Contact loss (Fig. 18): a grasped object pulled out makes F_e fall fast,
//!   "cld[F_e(t)] with Ḟ_e < μ_cld". Ḟ_e is the finite difference of F_e
//!   through a first-order low-pass (`tau_fdot`). It only counts while contact
//!   is established and the exhaust valve is closed, because opening the exhaust
//!   is the commanded release, not a loss. `contact_lost` latches until the next
//!   contact onset (or a reset); after a loss, a new onset needs F_e to fall below
//!   the release threshold first, so the decaying estimate of the lost object
//!   cannot re-trigger contact. Besides the rate, a loss needs the depth
//!   (`loss_depth`), a fall that began before the sample, and, where the
//!   fingertip is known, the fingers closing by `loss_travel` since the fall
//!   began: the kinematic sign of an object gone, which a dip of the
//!   estimate lacks (see the fields). Where the fingertip is known, the
//!   fingers must also have closed past the place where the touch has held
//!   them, x_h (below), and the end stop that ends a contact is the closing
//!   one only.
//! - Where the touch holds the fingers (Fig. 18): an object between the
//!   fingers stops them at its surface, and closing them further compresses
//!   it, which raises the force. A force that falls while the fingertip is
//!   beyond every place the touch held it is therefore not an object's: the
//!   object is gone. The ringing after an impact or after a hand's push
//!   begins swings the fingers back and forth *within* that range, so the
//!   falls of its estimate (the observer trails the ringing force by its
//!   lag) do not meet the rule. x_h, the place the touch holds the
//!   fingers, starts at the onset's x_f, follows the fingertip inward at
//!   once (the deepest point reached) and outward only through a
//!   first-order lag of `loss_hold_tau` (τ_h), slow against the ringing's
//!   swings and fast against a hold, implicit Euler over the period T:
//!
//!   ```text
//!   loss needs x_f < x_h;   then x_h ← x_f if x_f < x_h, else x_h + (x_f − x_h) T/(τ_h + T)   (D1)
//!   ```
//!
//!   On the plant the ringing of a hand's 3 N push latched a loss 70–110 ms
//!   after the push began in 20 of the 80 passive runs of a 40-unit study:
//!   the push had swung the fingers open, the ringing closed them by
//!   `loss_travel` while the estimate fell from its overshoot. They were
//!   3.5–10 mm outside x_h then. A grasp's ringing stays outside the
//!   impact's deepest point (unit 148 of the study: 0.9 mm outside x_h when its
//!   estimate fell by a third, 75 ms after the onset, which latched a loss
//!   and hid the real one). After a real loss the fingers close past the
//!   hold at once: x_h has long settled there. A push that held the
//!   fingers open ends as a loss too (the fingers close back past where it
//!   held them), as the end of any touch with the exhaust closed.
//! - An onset the estimate can prove (D2): F_e must also stand
//!   `onset_sigmas` (k) of its own 1-σ uncertainty σ_F (the `F_e_sigma`
//!   output) above zero:
//!
//!   ```text
//!   onset needs F_e > μ_cd and F_e ≥ k σ_F, for `debounce`              (D2)
//!   ```
//!
//!   μ_cd is fixed, but the observer's error is not: it is largest at the
//!   samples where the gain scheduler has raised the gain on a transient,
//!   and σ_F says so. The only two false contacts of the 200-unit
//!   tolerance study (unit 119's free movement at 6.092 s, unit 66's
//!   thermal steps at 10.165 s) were one-sample jumps of the estimate from
//!   −0.4 and −0.3 N to 1.48 and 1.27 N at such a sample, where σ_F was
//!   1.63 and 1.46 N; the sample after it (1.32 and 1.04 N, σ_F 0.08 N)
//!   completed the 2 ms debounce, and the estimate was below μ_cd again
//!   one sample later. The check makes an onset wait for evidence, never a
//!   release or a loss.
//! - End stops ([`crate::stop`]): reaching the closing stop (`stop.y_max`)
//!   during a contact ends it, as a loss with the exhaust closed (the
//!   fingers closed through the place where the object was), else as a
//!   release. The opening stop (`stop.y_min`) is where a force opening the
//!   fingers drives them: the touch that pushes them there is still on, so
//!   the contact goes on under the rules above. Neither stop starts a
//!   contact.
//! - Object stiffness (Fig. 15–16): from the onset B_i, the ratio ΔF/Δx of
//!   force change to compression. Here it is a recursive least-squares fit of
//!   ΔF = k Δx + b over the whole contact phase. The intercept b absorbs the
//!   observer lag: for closing at constant speed v the first-order residual
//!   (Eq. 32) lags the force by v/K_O of travel, a constant offset in ΔF.
//!   Δx = x_f(onset) − x_f is the per-finger compression (positive when closing
//!   on the object) and ΔF = F_e − F_e(onset) the per-finger force change, so k
//!   is in N/m per finger. A body squeezed from both sides is compressed by 2Δx
//!   under F_e, so its own stiffness is k/2.
//! - Contour (Fig. 19): the fingertip trace x_f is itself the contour; the
//!   estimator reports it every sample and stores nothing.
use crate::{c, Real};
use serde::{Deserialize, Serialize};
/// This stage's parameters: declared by their rows in [`crate::schema`], generated in
/// [`crate::params`].
pub use crate::params::DetectParams;


/// Where the slider is, as the contact logic needs it ([`crate::stop`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EndStop {
    /// Off both stops.
    Clear,
    /// At (or bouncing on) the closing stop, `stop.y_max`: the fingers
    /// closed as far as they go, through where any object would be.
    Closing,
    /// At the opening stop, `stop.y_min`: the fingers forced open.
    Opening,
}

/// What changed at a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactEvent {
    None,
    /// Contact declared (debounced rise above μ_cd).
    Onset,
    /// Contact ended normally (debounced fall below μ_cd − hysteresis).
    Release,
    /// Contact loss (Ḟ_e < μ_cld with the exhaust valve closed).
    Lost,
}

/// Contact and contact-loss state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct ContactDetector<T> {
    /// Contact established.
    pub contact: bool,
    /// Latched contact loss.
    pub contact_lost: bool,
    /// After a loss: onset blocked until F_e falls below the release threshold.
    pub disarmed: bool,
    /// How long the pending threshold crossing has persisted, s.
    pub timer: T,
    /// Filtered Ḟ_e, N/s.
    pub f_dot: T,
    /// F_e at the previous sample, N.
    pub f_prev: T,
    /// Time since the contact onset, s (while in contact).
    pub in_contact: T,
    /// False until the first sample.
    pub primed: bool,
    /// F_e where the present fall began (the last sample with Ḟ_e ≥ 0), N:
    /// the reference of [`DetectParams::loss_depth`].
    pub f_before_drop: T,
    /// Ḟ_e was already negative at the previous sample: the present fall
    /// began before this sample.
    pub falling: bool,
    /// x_f where the present fall began, m: the reference of
    /// [`DetectParams::loss_travel`].
    pub x_before_drop: T,
    /// x_h of (D1), m: the place where the touch holds the fingers (x_f
    /// followed inward at once, outward through the lag
    /// [`DetectParams::loss_hold_tau`]).
    pub x_held: T,
}

/// |Ḟ_e| below which the filtered Ḟ_e is set to exactly 0, N/s: the smallest
/// normal f32 (1.2e-38), normal in both scalars.
///
/// A constant F_e (held inputs, a clamped linkage) makes the low-pass decay
/// geometrically into the subnormal range, where it stays at a rounding fixed
/// point (−2.5e-323 N/s, measured); arithmetic on a subnormal costs a hundred
/// cycles on x86, which doubled the time of every later step. The value is
/// some 40 orders of magnitude below any contact-loss threshold μ_cld.
pub const FDOT_FLUSH: f64 = f32::MIN_POSITIVE as f64;

/// Weight of a new raw Ḟ_e sample in the first-order low-pass of time constant
/// `tau_fdot` over `dt`: 1 − exp(−dt/τ) (through expm1), 1 for τ = 0 (no filter).
pub fn fdot_blend<T: Real>(dt: T, tau_fdot: T) -> T {
    if tau_fdot > T::zero() {
        crate::lowpass_weight(dt, tau_fdot)
    } else {
        T::one()
    }
}

/// True once a condition accumulated over whole samples has lasted `needed`
/// seconds; half a sample of slack absorbs the rounding of the running sum.
/// Also the end stop's rest count (S7, [`crate::stop`]).
pub(crate) fn lasted<T: Real>(timer: T, needed: T, dt: T) -> bool {
    timer >= needed - dt * c::<T>(0.5)
}

impl<T: Real> ContactDetector<T> {
    /// Feeds the sample's F_e (N) taken `dt` (> 0) after the previous one,
    /// from the force alone: with no fingertip position the travel check of
    /// [`DetectParams::loss_travel`] is not made.
    pub fn update(
        &mut self,
        f_e: T,
        dt: T,
        exhaust_open: bool,
        p: &DetectParams<T>,
    ) -> ContactEvent {
        let blend = fdot_blend(dt, p.tau_fdot);
        self.update_blended(f_e, T::zero(), T::zero() / T::zero(), dt, blend, exhaust_open, EndStop::Clear, p)
    }

    /// [`ContactDetector::update`] with the Ḟ_e low-pass weight
    /// [`fdot_blend`]`(dt, p.tau_fdot)` already computed: a fixed sample period
    /// needs the exponential only once. `stop`: the end stop the slider is
    /// at ([`crate::stop`]): at either, no onset; at the closing one a
    /// contact ends (a loss with the exhaust closed, else a release). `x_f`:
    /// the fingertip, m (NaN: not known, no travel check and no (D1)).
    /// `f_sigma`: the 1-σ uncertainty of `f_e`, N, for (D2) (0: the force
    /// is taken as exact; NaN: no onset).
    #[allow(clippy::too_many_arguments)]
    pub fn update_blended(
        &mut self,
        f_e: T,
        f_sigma: T,
        x_f: T,
        dt: T,
        fdot_weight: T,
        exhaust_open: bool,
        stop: EndStop,
        p: &DetectParams<T>,
    ) -> ContactEvent {
        let at_stop = stop != EndStop::Clear;
        if self.primed {
            let raw = (f_e - self.f_prev) / dt;
            self.f_dot += fdot_weight * (raw - self.f_dot);
            if self.f_dot.abs() < c::<T>(FDOT_FLUSH) {
                self.f_dot = T::zero();
            }
        } else {
            self.f_dot = T::zero();
            self.primed = true;
        }
        self.f_prev = f_e;
        let off = p.mu_cd - p.hysteresis;

        if self.contact {
            if stop == EndStop::Closing {
                self.contact = false;
                self.timer = T::zero();
                if exhaust_open {
                    return ContactEvent::Release;
                }
                self.contact_lost = true;
                self.disarmed = true;
                return ContactEvent::Lost;
            }
            self.in_contact += dt;
            if self.f_dot >= T::zero() {
                self.f_before_drop = f_e;
                self.x_before_drop = x_f;
            }
            let armed = lasted(self.in_contact, p.loss_arm, dt);
            let deep = f_e < self.f_before_drop * (T::one() - p.loss_depth);
            // The fall must have begun before this sample. The estimate of a
            // held grasp can dip for a single sample (an ADC step of P2
            // moves ŷ by tens of micrometres at once, and the observer's
            // gain rises on it): from a rising or flat F_e, that one sample
            // reached both the rate and the depth and latched a loss on a
            // held grasp (the tolerance study: 11 of 40 units, 100-600 ms
            // after the onset, each one then missing the real loss that
            // followed). A lost object's force falls through the observer's
            // lag over many samples, so Ḟ_e is already negative the sample
            // before the rule is met, and the check costs it no time.
            let was_falling = self.falling;
            self.falling = self.f_dot < T::zero();
            // x_f decreases as the fingers close. NaN (no x_f) compares as
            // unordered: the check is not made.
            let closed_by = self.x_before_drop - x_f;
            let travelled = !matches!(closed_by.partial_cmp(&p.loss_travel), Some(core::cmp::Ordering::Less));
            // (D1): the fingertip must be inside x_h, which then follows it
            // (inward at once, outward through the lag τ_h). A NaN x_f (or
            // x_h) compares as unordered: the check is not made and x_h is
            // left as it was.
            let past_hold = !matches!(
                x_f.partial_cmp(&self.x_held),
                Some(core::cmp::Ordering::Greater | core::cmp::Ordering::Equal)
            );
            if x_f < self.x_held {
                self.x_held = x_f;
            } else if x_f > self.x_held {
                self.x_held += (x_f - self.x_held) * dt / (p.loss_hold_tau + dt);
            }
            if was_falling && travelled && past_hold && armed && self.f_dot < p.mu_cld && deep && !exhaust_open {
                self.contact = false;
                self.contact_lost = true;
                self.disarmed = true;
                self.timer = T::zero();
                return ContactEvent::Lost;
            }
            if f_e < off {
                self.timer += dt;
                if lasted(self.timer, p.debounce, dt) {
                    self.contact = false;
                    self.timer = T::zero();
                    return ContactEvent::Release;
                }
            } else {
                self.timer = T::zero();
            }
        } else {
            if self.disarmed && f_e < off {
                self.disarmed = false;
            }
            // (D2): a NaN σ compares as unordered, and no onset is declared.
            let proven = f_e >= p.onset_sigmas * f_sigma;
            if !self.disarmed && !at_stop && f_e > p.mu_cd && proven {
                self.timer += dt;
                if lasted(self.timer, p.debounce, dt) {
                    self.in_contact = T::zero();
                    self.falling = false;
                    self.f_before_drop = f_e;
                    self.x_before_drop = x_f;
                    self.x_held = x_f;
                    self.contact = true;
                    self.contact_lost = false;
                    self.timer = T::zero();
                    return ContactEvent::Onset;
                }
            } else {
                self.timer = T::zero();
            }
        }
        ContactEvent::None
    }
}

/// Initial RLS covariance (dimensionless, regressor scaled to O(1)): a weak prior
/// k = b = 0 that the first few samples overrule.
const RLS_P0: f64 = 1.0e6;

/// Recursive least squares of ΔF = k Δx + b from the contact onset.
///
/// The regressor is φ = (Δx / min_travel, 1), so both entries are O(1) when the
/// estimate becomes valid and f32 keeps its precision.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct StiffnessEstimator<T> {
    /// A contact phase is being fitted.
    pub active: bool,
    /// x_f at the onset, m.
    pub x0: T,
    /// F_e at the onset, N.
    pub f0: T,
    /// Parameters (k·min_travel, b), N.
    pub theta: [T; 2],
    /// Covariance (P11, P12, P22).
    pub p: [T; 3],
    /// Largest compression since the onset, m.
    pub travel: T,
    /// Fitted stiffness, N/m (per finger).
    pub k: T,
    /// travel ≥ min_travel.
    pub valid: bool,
}

impl<T: Real> StiffnessEstimator<T> {
    /// Starts a new fit at the contact onset.
    pub fn start(&mut self, x_f: T, f_e: T) {
        let p0 = c::<T>(RLS_P0);
        *self = StiffnessEstimator {
            active: true,
            x0: x_f,
            f0: f_e,
            theta: [T::zero(); 2],
            p: [p0, T::zero(), p0],
            travel: T::zero(),
            k: T::zero(),
            valid: false,
        };
    }

    /// Freezes the fit (contact released or lost); k and validity stay readable.
    pub fn stop(&mut self) {
        self.active = false;
    }

    /// Adds a sample of the contact phase.
    pub fn update(&mut self, x_f: T, f_e: T, p: &DetectParams<T>) {
        if !self.active {
            return;
        }
        let dx = self.x0 - x_f;
        let df = f_e - self.f0;
        let phi = [dx / p.min_travel, T::one()];
        let [p11, p12, p22] = self.p;
        let pphi = [p11 * phi[0] + p12 * phi[1], p12 * phi[0] + p22 * phi[1]];
        let den = p.forgetting + phi[0] * pphi[0] + phi[1] * pphi[1];
        let gain = [pphi[0] / den, pphi[1] / den];
        let err = df - (self.theta[0] * phi[0] + self.theta[1] * phi[1]);
        self.theta[0] += gain[0] * err;
        self.theta[1] += gain[1] * err;
        let inv_l = T::one() / p.forgetting;
        self.p = [
            (p11 - gain[0] * pphi[0]) * inv_l,
            (p12 - gain[0] * pphi[1]) * inv_l,
            (p22 - gain[1] * pphi[1]) * inv_l,
        ];
        if dx > self.travel {
            self.travel = dx;
        }
        self.k = self.theta[0] / p.min_travel;
        self.valid = self.travel >= p.min_travel;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1e-3;

    fn params() -> DetectParams<f64> {
        DetectParams::default()
    }

    #[test]
    fn a_held_force_leaves_no_subnormal_rate() {
        // F_e constant after a fall: Ḟ_e decays by exp(−dt/τ) per sample and
        // would settle on a subnormal; it must end at exactly 0, and stay a
        // normal number (or 0) on the way.
        let p = params();
        let mut d = ContactDetector::<f64>::default();
        d.update(3.0, DT, false, &p);
        d.update(2.9, DT, false, &p);
        assert!(d.f_dot < -5.0);
        for k in 0..20_000 {
            d.update(2.9, DT, false, &p);
            assert!(
                d.f_dot == 0.0 || d.f_dot.is_normal(),
                "sample {k}: {:e}",
                d.f_dot
            );
        }
        assert_eq!(d.f_dot, 0.0);
        let mut d32 = ContactDetector::<f32>::default();
        let p32 = p.cast::<f32>();
        d32.update(3.0, 1e-3, false, &p32);
        for _ in 0..20_000 {
            d32.update(2.9, 1e-3, false, &p32);
            assert!(d32.f_dot == 0.0 || d32.f_dot.is_normal());
        }
    }

    /// The debounce mechanics at a 10 ms debounce (the default is 2 ms).
    fn params_10ms() -> DetectParams<f64> {
        DetectParams {
            debounce: 0.01,
            ..params()
        }
    }

    #[test]
    fn onset_needs_the_debounce_time() {
        let p = params_10ms();
        let mut d = ContactDetector::<f64>::default();
        for _ in 0..100 {
            assert_eq!(d.update(0.0, DT, false, &p), ContactEvent::None);
        }
        // A 5-sample spike above μ_cd is ignored.
        for _ in 0..5 {
            assert_eq!(d.update(2.0, DT, false, &p), ContactEvent::None);
        }
        d.update(0.0, DT, false, &p);
        assert!(!d.contact);
        // A sustained rise: contact on the 10th sample above (10 ms at 1 kHz).
        let mut onset_at = None;
        for k in 1..=30 {
            if d.update(1.5, DT, false, &p) == ContactEvent::Onset {
                onset_at = Some(k);
                break;
            }
        }
        assert_eq!(onset_at, Some(10));
        assert!(d.contact && !d.contact_lost);
    }

    #[test]
    fn hysteresis_keeps_contact_between_thresholds() {
        let p = params_10ms();
        let mut d = ContactDetector::<f64>::default();
        for _ in 0..20 {
            d.update(2.0, DT, true, &p);
        }
        assert!(d.contact);
        // 0.8 N is below μ_cd = 1 N but above μ_cd − hysteresis = 0.7 N.
        for _ in 0..200 {
            d.update(0.8, DT, true, &p);
        }
        assert!(d.contact);
        let mut released = None;
        for k in 1..=30 {
            if d.update(0.5, DT, true, &p) == ContactEvent::Release {
                released = Some(k);
                break;
            }
        }
        assert_eq!(released, Some(10));
        assert!(
            !d.contact && !d.contact_lost,
            "a slow release is not a loss"
        );
    }

    #[test]
    fn sudden_drop_with_exhaust_closed_is_a_loss_and_latches() {
        let p = params();
        let mut d = ContactDetector::<f64>::default();
        for _ in 0..50 {
            d.update(3.0, DT, false, &p);
        }
        assert!(d.contact);
        // The observer turns a force step into a 20 ms exponential: 3 N → 0.
        let mut lost_at = None;
        for k in 1..=100 {
            let f = 3.0 * (-(k as f64) * DT * 50.0).exp();
            if d.update(f, DT, false, &p) == ContactEvent::Lost {
                lost_at = Some(k);
            }
        }
        // −150 N/s at the start, through the 5 ms low-pass: below −30 N/s within a few samples.
        assert!(matches!(lost_at, Some(k) if k <= 5), "lost at {lost_at:?}");
        assert!(d.contact_lost && !d.contact);
        // Latched while F_e stays low, no re-trigger from the decaying estimate.
        for _ in 0..500 {
            d.update(0.1, DT, false, &p);
        }
        assert!(d.contact_lost);
        // The next onset clears it.
        for _ in 0..20 {
            d.update(2.0, DT, false, &p);
        }
        assert!(d.contact && !d.contact_lost);
    }

    #[test]
    fn a_bounce_right_after_the_onset_is_not_a_loss() {
        let p = params();
        let mut d = ContactDetector::<f64>::default();
        // Onset on a 3 N impact, then the finger bounces off: the force falls to
        // 0.8 N within 5 ms and comes back, all within detect.loss_arm.
        for _ in 0..10 {
            d.update(3.0, DT, false, &p);
        }
        assert!(d.contact);
        for k in 0..30 {
            let f = if k < 5 { 3.0 - 0.44 * k as f64 } else { 2.0 };
            assert_ne!(d.update(f, DT, false, &p), ContactEvent::Lost, "sample {k}");
        }
        assert!(d.contact && !d.contact_lost);
        // Once armed, the same drop is a loss.
        for _ in 0..100 {
            d.update(2.0, DT, false, &p);
        }
        let lost = (0..10).any(|k| d.update(2.0 - 0.3 * k as f64, DT, false, &p) == ContactEvent::Lost);
        assert!(lost && d.contact_lost);
    }

    /// One sample of a held grasp's estimate dips by a third (what one ADC
    /// step of P2 did to the estimate on the plant: 3.0 → 1.9 N and back)
    /// from a level or rising F_e: not a loss. The same depth reached by a
    /// fall that began before it is one (see the exponential above).
    #[test]
    fn a_single_sample_dip_of_a_held_grasp_is_not_a_loss() {
        let p = params();
        let mut d = ContactDetector::<f64>::default();
        for k in 0..200 {
            // Held at 3 N, rising a little, armed long since.
            d.update(2.9 + 0.1 * (k as f64 / 200.0), DT, false, &p);
        }
        assert!(d.contact);
        for f in [1.9, 2.9, 3.0, 3.0, 1.95, 2.95, 3.0] {
            assert_ne!(d.update(f, DT, false, &p), ContactEvent::Lost, "dip to {f}");
        }
        assert!(d.contact && !d.contact_lost);
        // A real fall: 3 N through a 10 ms lag towards 0, the loss within 5 samples.
        let lost = (1..=5).any(|k| d.update(3.0 * (-(k as f64) * DT * 100.0).exp(), DT, false, &p) == ContactEvent::Lost);
        assert!(lost && d.contact_lost);
    }

    /// With the fingertip known, a fall that reaches the rate and the depth
    /// is a loss only once the tip has closed by `loss_travel` since it
    /// began: a lost object no longer stops the fingers.
    #[test]
    fn a_loss_needs_the_fingers_to_close() {
        let p = params();
        let w = fdot_blend(DT, p.tau_fdot);
        let run = |closing: f64| {
            let mut d = ContactDetector::<f64>::default();
            for _ in 0..200 {
                d.update_blended(3.0, 0.0, 0.017, DT, w, false, EndStop::Clear, &p);
            }
            assert!(d.contact);
            // The force falls through a 10 ms lag; the tip closes at `closing` m/s.
            (1..=40).find(|&k| {
                let (f, x) = (3.0 * (-(k as f64) * DT * 100.0).exp(), 0.017 - closing * k as f64 * DT);
                d.update_blended(f, 0.0, x, DT, w, false, EndStop::Clear, &p) == ContactEvent::Lost
            })
        };
        // Released, the fingers close at 0.1 m/s: 0.5 mm after 5 ms.
        assert!(matches!(run(0.1), Some(k) if (5..=6).contains(&k)), "{:?}", run(0.1));
        // The same fall with the fingers held still is no loss (it ends as a
        // release once F_e stays below the release threshold).
        assert_eq!(run(0.0), None);
    }

    /// Feeds (F_e, x_f) pairs with the exhaust closed and no stop; the
    /// 1-based sample of the first loss, if any.
    fn first_loss(d: &mut ContactDetector<f64>, p: &DetectParams<f64>, samples: &[(f64, f64)]) -> Option<usize> {
        let w = fdot_blend(DT, p.tau_fdot);
        let mut lost = None;
        for (k, &(f, x)) in samples.iter().enumerate() {
            if d.update_blended(f, 0.0, x, DT, w, false, EndStop::Clear, p) == ContactEvent::Lost && lost.is_none() {
                lost = Some(k + 1);
            }
        }
        lost
    }

    /// A hand's 3 N push: the fingers are forced open from 40 to 46 mm within
    /// 20 ms; 70 ms after the onset the estimate falls from its overshoot by
    /// 30 % at −130 N/s while the ringing closes the fingers by 0.8 mm, which
    /// meets the rate, the depth, the arming and `loss_travel`. The fingers
    /// are still far outside the place the touch held them (x_h, D1): no
    /// loss. With τ_h = 0 (x_h is the last sample's x_f, so the check only
    /// asks the fingers to be closing) the same fall is one. When the hand
    /// lets go after 1 s, the fingers close back past where it held them:
    /// that is a loss, within 8 samples.
    #[test]
    fn ringing_of_a_push_that_holds_the_fingers_open_is_not_a_loss() {
        let mut s = vec![(0.0, 0.040); 100];
        s.extend((1..=70).map(|k| (3.5, 0.040 + 0.006 * (k.min(20) as f64 / 20.0))));
        s.extend((1..=8).map(|k| (3.5 * (1.0 - 0.3 * k as f64 / 8.0), 0.046 - 1e-4 * k as f64)));
        let p = params();
        let mut d = ContactDetector::<f64>::default();
        assert_eq!(first_loss(&mut d, &p, &s), None);
        assert!(d.contact && !d.contact_lost);
        let mut d0 = ContactDetector::<f64>::default();
        let p0 = DetectParams { loss_hold_tau: 0.0, ..p };
        assert!(matches!(first_loss(&mut d0, &p0, &s), Some(k) if k > 170), "{d0:?}");
        // The push held 1 s, then let go: F_e through a 10 ms lag, the
        // fingertip accelerating inward at 20 m/s² (0.5 mm after 7 ms).
        let mut hold: Vec<(f64, f64)> = vec![(3.0, 0.046); 1000];
        hold.extend((1..=20).map(|k| {
            let t = k as f64 * DT;
            (3.0 * (-t / 0.01).exp(), 0.046 - 10.0 * t * t)
        }));
        let lost = first_loss(&mut d, &p, &hold);
        assert!(matches!(lost, Some(k) if (1001..=1008).contains(&k)), "{lost:?}");
        assert!(d.contact_lost);
    }

    /// Unit 148 of the tolerance study, in miniature: a grasp's impact
    /// drives the fingers 1.5 mm past where they then ring (16.0 against
    /// 17.5 mm); 60 ms after the onset the estimate falls by a third while
    /// the fingers close by 0.7 mm, still outside the place the impact held
    /// them (x_h, D1): no loss, although every other rule is met (with
    /// τ_h = 0 it is a loss). Held 0.5 s, x_h has come to the hold, and
    /// the object pulled out is a loss within 8 samples.
    #[test]
    fn ringing_after_an_impact_is_not_a_loss_and_a_later_loss_is_still_fast() {
        let p = params();
        let mut s: Vec<(f64, f64)> = vec![(0.0, 0.030); 50];
        s.push((1.5, 0.020));
        s.push((1.5, 0.020)); // onset (2 ms debounce) at x_f = 20 mm
        s.extend((1..=10).map(|k| (1.5 + 0.2 * k as f64, 0.020 - 0.4e-3 * k as f64))); // deepest 16 mm
        s.extend((1..=20).map(|k| (3.5, 0.016 + 0.075e-3 * k as f64))); // rings back to 17.5 mm
        s.extend((0..30).map(|_| (3.5, 0.0175)));
        s.extend((1..=10).map(|k| (3.5 * (1.0 - k as f64 / 30.0), 0.0175 - 0.07e-3 * k as f64)));
        let mut d = ContactDetector::<f64>::default();
        assert_eq!(first_loss(&mut d, &p, &s), None);
        assert!(d.contact && !d.contact_lost);
        let mut d0 = ContactDetector::<f64>::default();
        let p0 = DetectParams { loss_hold_tau: 0.0, ..p };
        assert!(matches!(first_loss(&mut d0, &p0, &s), Some(k) if k > 112), "{d0:?}");
        // The hold, then the loss: F_e through a 10 ms lag, the fingertip
        // accelerating inward at 20 m/s² (0.5 mm after 7 ms).
        let mut hold: Vec<(f64, f64)> = vec![(2.8, 0.0168); 500];
        hold.extend((1..=20).map(|k| {
            let t = k as f64 * DT;
            (2.8 * (-t / 0.01).exp(), 0.0168 - 10.0 * t * t)
        }));
        let lost = first_loss(&mut d, &p, &hold);
        assert!(matches!(lost, Some(k) if (501..=508).contains(&k)), "{lost:?}");
        assert!(d.contact_lost);
    }

    /// At the opening stop the fingers are forced open: a contact there goes
    /// on (no loss, no release while F_e stays up), and a loss off the stop
    /// is still possible; the closing stop ends it (see below).
    #[test]
    fn the_opening_stop_does_not_end_a_contact() {
        let p = params();
        let w = fdot_blend(DT, p.tau_fdot);
        let mut d = ContactDetector::<f64>::default();
        for _ in 0..10 {
            d.update_blended(3.0, 0.0, 0.040, DT, w, false, EndStop::Clear, &p);
        }
        assert!(d.contact);
        for _ in 0..200 {
            assert_eq!(d.update_blended(3.0, 0.0, 0.052, DT, w, false, EndStop::Opening, &p), ContactEvent::None);
        }
        assert!(d.contact && !d.contact_lost);
        // No onset at the opening stop either.
        let mut d = ContactDetector::<f64>::default();
        for _ in 0..200 {
            assert_eq!(d.update_blended(3.0, 0.0, 0.052, DT, w, false, EndStop::Opening, &p), ContactEvent::None);
        }
        assert!(!d.contact);
    }

    #[test]
    fn decaying_estimate_after_loss_does_not_retrigger() {
        let p = params();
        let mut d = ContactDetector::<f64>::default();
        for _ in 0..50 {
            d.update(6.0, DT, false, &p);
        }
        // Fast drop to 2 N, which stays above μ_cd: loss, but no new onset.
        for k in 1..=300 {
            let f = 2.0 + 4.0 * (-(k as f64) * DT * 50.0).exp();
            d.update(f, DT, false, &p);
        }
        assert!(d.contact_lost && !d.contact);
    }

    #[test]
    fn drop_with_exhaust_open_is_a_release_not_a_loss() {
        let p = params();
        let mut d = ContactDetector::<f64>::default();
        for _ in 0..50 {
            d.update(3.0, DT, false, &p);
        }
        for k in 1..=200 {
            let f = 3.0 * (-(k as f64) * DT * 50.0).exp();
            d.update(f, DT, true, &p);
        }
        assert!(!d.contact && !d.contact_lost);
    }

    #[test]
    fn slow_decline_is_not_a_loss() {
        let p = params();
        let mut d = ContactDetector::<f64>::default();
        for _ in 0..50 {
            d.update(3.0, DT, false, &p);
        }
        // −10 N/s ramp down: above μ_cld = −30 N/s.
        for k in 1..=300 {
            d.update(3.0 - 10.0 * k as f64 * DT, DT, false, &p);
        }
        assert!(!d.contact && !d.contact_lost);
    }

    #[test]
    fn no_onset_at_a_stop_and_a_stop_ends_a_contact() {
        let p = params();
        let w = fdot_blend(DT, p.tau_fdot);
        let mut d = ContactDetector::<f64>::default();
        // A stop impact reported as 5 N: no contact however long it lasts.
        for _ in 0..200 {
            assert_eq!(d.update_blended(5.0, 0.0, f64::NAN, DT, w, false, EndStop::Closing, &p), ContactEvent::None);
        }
        assert!(!d.contact);
        // Off the stop the same force is a contact after the debounce.
        let mut onset = None;
        for k in 1..=10 {
            if d.update_blended(5.0, 0.0, f64::NAN, DT, w, false, EndStop::Clear, &p) == ContactEvent::Onset {
                onset = Some(k);
                break;
            }
        }
        assert_eq!(onset, Some(2));
        // Reaching the stop during the contact, exhaust closed: a loss at once.
        assert_eq!(d.update_blended(5.0, 0.0, f64::NAN, DT, w, false, EndStop::Closing, &p), ContactEvent::Lost);
        assert!(d.contact_lost && !d.contact);
        // The same with the exhaust open is a release.
        let mut d = ContactDetector::<f64>::default();
        for _ in 0..10 {
            d.update_blended(5.0, 0.0, f64::NAN, DT, w, true, EndStop::Clear, &p);
        }
        assert!(d.contact);
        assert_eq!(d.update_blended(5.0, 0.0, f64::NAN, DT, w, true, EndStop::Closing, &p), ContactEvent::Release);
        assert!(!d.contact && !d.contact_lost);
    }

    /// (D2): 1.5 N is above μ_cd = 1 N, but with σ_F = 0.9 N it is within
    /// 2σ of zero: no onset however long it lasts. The same force with
    /// σ_F = 0.7 N (2σ = 1.4 N) is a contact after the debounce, as is any
    /// σ with the check switched off; a contact in progress is not ended by
    /// a σ that grows, and a NaN σ starts nothing.
    #[test]
    fn an_onset_needs_the_force_clear_of_its_uncertainty() {
        let p = params();
        assert_eq!(p.onset_sigmas, 2.0);
        let w = fdot_blend(DT, p.tau_fdot);
        let onset_at = |d: &mut ContactDetector<f64>, sigma: f64, p: &DetectParams<f64>| {
            (1..=500).find(|_| {
                d.update_blended(1.5, sigma, 0.03, DT, w, false, EndStop::Clear, p) == ContactEvent::Onset
            })
        };
        let mut d = ContactDetector::<f64>::default();
        assert_eq!(onset_at(&mut d, 0.9, &p), None);
        assert!(!d.contact);
        assert_eq!(onset_at(&mut d, f64::NAN, &p), None);
        // The debounce starts when the force becomes clear of 2σ: 2 samples.
        assert_eq!(onset_at(&mut d, 0.7, &p), Some(2));
        for _ in 0..500 {
            assert_eq!(d.update_blended(1.5, 5.0, 0.03, DT, w, false, EndStop::Clear, &p), ContactEvent::None);
        }
        assert!(d.contact);
        let off = DetectParams { onset_sigmas: 0.0, ..p };
        let mut d = ContactDetector::<f64>::default();
        assert_eq!(onset_at(&mut d, 0.9, &off), Some(2));
    }

    /// Batch least squares of y = k x + b, computed independently of the RLS.
    fn batch_slope(xs: &[f64], ys: &[f64]) -> f64 {
        let n = xs.len() as f64;
        let mx = xs.iter().sum::<f64>() / n;
        let my = ys.iter().sum::<f64>() / n;
        let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
        let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
        sxy / sxx
    }

    #[test]
    fn stiffness_matches_batch_least_squares_and_truth() {
        let p = params();
        let k_true = 800.0; // N/m per finger
        let mut est = StiffnessEstimator::<f64>::default();
        let (x_onset, f_onset) = (0.030, 1.2);
        est.start(x_onset, f_onset);
        let mut seed = 12345u64;
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for k in 1..=1500 {
            // Closing at 2 mm/s; force lags by a constant offset plus ±20 mN noise.
            let dx = 2e-3 * k as f64 * DT;
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let noise = ((seed >> 33) as f64 / (1u64 << 31) as f64 - 0.5) * 0.04;
            let f = f_onset + k_true * dx - 0.04 + noise;
            est.update(x_onset - dx, f, &p);
            xs.push(dx);
            ys.push(f - f_onset);
            if dx < p.min_travel - 1e-9 {
                assert!(!est.valid, "valid too early at dx = {dx}");
            }
        }
        assert!(est.valid);
        let batch = batch_slope(&xs, &ys);
        assert!(
            (est.k - batch).abs() < 1e-3 * batch,
            "RLS {} vs batch {}",
            est.k,
            batch
        );
        assert!((est.k - k_true).abs() < 0.01 * k_true, "k = {}", est.k);
    }

    #[test]
    fn stiffness_in_f32_keeps_precision() {
        let p = params().cast::<f32>();
        let mut est = StiffnessEstimator::<f32>::default();
        est.start(0.03, 1.0);
        for k in 1..=1000 {
            let dx = 1e-3 * k as f32 * 1e-3;
            est.update(0.03 - dx, 1.0 + 2500.0 * dx, &p);
        }
        assert!(est.valid);
        // f32 resolution of x_f near 30 mm is 1.9 nm per 1 mm of travel: 0.2 % worst case.
        assert!((est.k - 2500.0).abs() < 0.005 * 2500.0, "k = {}", est.k);
    }

    #[test]
    fn stopped_fit_is_frozen() {
        let p = params();
        let mut est = StiffnessEstimator::<f64>::default();
        est.start(0.03, 1.0);
        for k in 1..=600 {
            let dx = 1e-6 * k as f64;
            est.update(0.03 - dx, 1.0 + 1000.0 * dx, &p);
        }
        let k = est.k;
        est.stop();
        est.update(0.0, 100.0, &p);
        assert_eq!(est.k, k);
        assert!(est.valid);
    }
}
