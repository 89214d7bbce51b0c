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
//! reaching the closing stop (`stop.y_max`) during a contact ends it: with
//! the exhaust closed as a contact loss (the fingers closed through the
//! place where the object was), with it open as a release. At the opening
//! stop the touch that forces the fingers open goes on
//! ([`crate::detection`]).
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
//! arrival:  P = σ_F⁻² + (c_v ẏ)²,  f⁻ = ⟨F_e + c_v ẏ⟩,  F̂ = min(0, f⁻) if |f⁻| > 2 √P, else 0   (S2)
//! predict:  √P ← √P + r T,  r = stop.drift                                    (S3)
//! e = f_obs − F̂,  R = σ_obs² + σ_model² + (c_v ẏ)²,  c_v = stop.sigma_speed
//! censored if ŷ is in the band, at rest, and e > 3 √(P + R) (or by S9); otherwise, if |e| > 2 √(P + R):   (S4)
//!           K = P / (P + R),  F̂ ← F̂ + K e,  P ← max((1 − K) P, σ_model²)
//! report:   F_e = min(0, F̂),  σ_F = √P                                        (S5)
//! ```
//!
//! (mirrored at the lower stop: max instead of min, −e in the censoring
//! test). F_e⁻ and σ_F⁻ are the estimate and its σ of the sample before
//! arrival, ⟨F_e + c_v ẏ⟩ the estimate less the observer's speed error
//! (S9) averaged over the last [`ARRIVAL_TAU`]: what pushed the slider there (about 0 after a contact loss or
//! when the actuator drove it, the hand's force when a hand squeezed it).
//! σ_obs is the observer's own residual σ ([`crate::observer`]), with the
//! lag of a transient it has not caught up yet.
//!
//! - An impact or a loaded stop makes f_obs jump far above F̂ in the band:
//!   it is censored, F̂ is held and only its variance grows (S3), the
//!   external force being able to change unobserved only while the bound is
//!   not tight.
//! - Where f_obs falls clearly below F̂ the bound is tight (a hand squeezing
//!   harder), and out of the band the slider is clear of the stop by more
//!   than ŷ's error, so f_obs is the external force alone both ways (a hand
//!   letting go, the flights between bounces): F̂ is updated.
//! - Only evidence beyond 2 √(P + R) changes F̂. The observer trails the
//!   force in fast motion (the slider's friction and the bellows' damping,
//!   which the model leaves out: −4.1 N against the hand's −3 N at
//!   0.17 m/s on the plant, −0.7 N against 0 at 0.12 m/s after a contact
//!   loss), and the slider arrives fast and bounces. That error is a bias,
//!   not noise: a filter that averaged it in read −0.5 N through the
//!   bounces after every contact loss (whole-run p99 0.75 N against the
//!   0.6 N of the issue on the legacy plant). `stop.sigma_speed` puts it into
//!   R and P, so an estimate taken at speed is weighed as what it is.
//! - A held F̂ that f_obs keeps contradicting is given up once P has grown
//!   so much that the gate admits f_obs: F̂ is a belief that ages honestly.
//!   The price of the evidence threshold would be paid at a release (the
//!   hand lets go, the slider leaves the stop at 0.3 m/s and the held −3 N
//!   stays until the motion slows, 2.96 N of error 15 ms after the release
//!   on the plant): leaving from rest voids the hold instead (S7, below).
//!
//! The observer itself runs on through the stop, but a censored sample is
//! kept out of its memory (S6): its residual is set to the reported F_e
//! (times 2 ∂x/∂θ, Eq. 34), its mean innovation to 0 and its noise level V
//! back to what it was before the sample. Otherwise the impact's impulse
//! would linger in the residual (its time constant 1/K_O) and be read as
//! object force in the flight after a bounce, and a stop carrying a load
//! for seconds would inflate V as a transient that never ends. When the
//! slider leaves, the first innovations are the change the stop hid (a hand
//! that let go), and the gain rises at once to follow it.
//!
//! # Leaving the stop from rest (S7)
//!
//! The held F̂ rests on the bound (S1), and the bound rests on the stop
//! touching the slider. A slider that rests on the stop (ŷ in the band,
//! |ẏ| ≤ `stop.v_rest` for [`REST_TIME`]) and then moves away from it has
//! lost that support twice over: a stop pushes, never pulls, so it carries
//! no load once the slider moves off it; and a slider at rest starts to move
//! off only when the net force on it points away, i.e. when the external
//! force that held it there has fallen below the holding force f_s (the
//! static balance at the stop's edge, f_obs = F_ext + F_stop = f_s with
//! F_stop = 0 there):
//!
//! ```text
//! resting:  ŷ in the band and |ẏ| ≤ v_rest for REST_TIME (a faster sample costs REST_DRAIN samples of it)
//! leaving:  resting, then ẏ away from the stop (−ẏ at the upper stop) > v_rest,     (S7)
//!           with F̂ ≠ 0 (a held force that claims to have held the slider)
//!           ⇒ F_stop = 0 and F_ext > f_s ≥ F̂ (upper; mirrored at the lower stop):
//!           F̂ is void;  F_e = min(0, f_obs),  σ_F² = R
//! ```
//!
//! (max at the lower stop: the fingers that left it are still open on
//! nothing, as in S1) until ŷ is in the band again without moving away, where the stop may
//! carry a load again and the estimate restarts as an arrival (S2) from the
//! last F_e and σ_F. R keeps the speed term (c_v ẏ)², the observer's error
//! in fast motion, so σ_F stays honest while the slider swings off.
//!
//! The held F̂ is at most f_s (a load makes f_obs > F̂, and a tighter f_obs
//! is followed, S4), so the leaving itself contradicts a held force that
//! claims to have held the slider there. A held 0 it does not contradict
//! (the actuator drove the slider onto the stop and pulls it off again, when
//! the observer trails the valves' transients: reporting it instead of the
//! held 0 raised the whole-run F_e max of the free movement by up to 0.2 N
//! and of the thermal steps by 0.5 N on the tolerance study's grippers).
//! Without S7 the
//! hand's −3 N stayed for the 50 ms of `stop.hold` after it let go (a 2.4–3 N
//! error on the simulated grippers of the tolerance study, the whole-run p99
//! of passive mode at y = 6 mm). A bounce does not rest: the slider crosses
//! the band at 30–180 mm/s, the hand's force is unchanged and the flight
//! after an impact is still read through S4. [`REST_TIME`] (20 ms) exceeds
//! the time the filtered ẏ of a bounce's turn stays near 0, and a ringing
//! faster than `stop.v_rest` stays below it for less than half its period
//! (19–33 ms on the simulated gripper).
//!
//! # The impact's own impulse (S9)
//!
//! S6 clears the observer's memory of a censored impact, but not the
//! velocity filter's ([`crate::filter`]): the filter still owes part of the
//! jump Δv of the slider's velocity that the stop caused, and p = M θ̇
//! catches up with it in the samples after. The observer reads that
//! catching up as a force that opens the fingers: on the stop's side of F̂.
//! For a critically damped type-2 loop of bandwidth ω_v a jump Δv leaves
//! the velocity error Δv (1 − ω_v t) e^(−ω_v t), so the momentum still owed
//! is M Δv (ω_v t − 1) e^(−ω_v t): 13.5 % of the jump at ω_v t = 2, about
//! when a bounce leaves the band, 1.2 % at ω_v t = 6. On the plant, in
//! passive mode at y = 6 mm, it read 2.3 N of opening force against the
//! hand's −3 N 7 ms after the slider left the band, and replaced the held
//! −2.98 N for 19 ms; inside the band the same impulse, smaller than the
//! gate of S4 on the softer bounces, moved F̂ by up to 2 N. A slider that
//! moves in the band is hitting the stop or flying off it within ŷ's error
//! of it. Hence, on the stop's side (e > 0 at the upper stop, e < 0 at the
//! lower), however small:
//!
//! ```text
//! censored in the band while |ẏ| > v_rest,                                      (S9)
//! censored out of the band for t_s after the last sample censored in it (or held beyond it),
//!   t_s = SHADOW_TIME_CONSTANTS / ω_v   (6 / ω_v: 15 ms at 400 rad/s)
//! ```
//!
//! The gate of S4 is left to a slider at rest in the band, where a hand that
//! eases off shows as f_obs rising and a load of the stop's as f_obs far
//! above F̂. e on the other side (a hand squeezing harder) is followed as in
//! S4 everywhere. The censored samples are kept out of the observer's memory
//! (S6), so the observer leaves the shadow from F̂, not from the impulse.
//!
//! With the stop's side closed in the bounces, F̂ is what arrived (S2), so
//! S2 takes the observer's known speed error off the estimate it starts from,
//! F_e + c_v ẏ (the bias the observer shows in fast motion is −c_v ẏ, the
//! −4.1 N against −3 N at 0.17 m/s above; the same correction S8 makes in
//! the contact decision), and averages it over the last [`ARRIVAL_TAU`]
//! rather than taking the sample before alone, which carries the observer's
//! noise at the gain the fast approach has raised. P keeps (c_v ẏ)², since
//! the bias differs from gripper to gripper.
//!
//! The rest is counted with a drain, not a reset: a sample faster than
//! v_rest takes [`REST_DRAIN`] samples of rest off, and at most
//! [`REST_BANK`] × REST_TIME is kept. ẏ's noise on a slider that rests on
//! the stop passes v_rest now and then (in 1–8 % of the samples on the
//! simulated grippers, up to 11 mm/s): with a reset, one such sample in the
//! 20 ms before the hand let go left the held force standing through the
//! release (−3.7 N for 60 ms after the hand's −3 N had gone, on one unit of
//! the tolerance study).
//!
//! The band must exceed the worst error of ŷ near the stop (the Fig. 12
//! displacement error is 0.23 mm at most on the simulated gripper) and stay
//! clear of the y that grasps reach.
use crate::{c, Real};
use serde::{Deserialize, Serialize};
/// This stage's parameters: declared by their rows in [`crate::schema`], generated in
/// [`crate::params`].
pub use crate::params::StopParams;

/// Gate n of (S4), in standard deviations of the innovation: an f_obs more
/// than 3 σ on the stop's side of F̂ is taken for the stop's load (noise
/// passes the gate 99.9 % of the time).
pub const GATE_SIGMAS: f64 = 3.0;

/// Evidence threshold of (S4), in standard deviations of the innovation: an
/// f_obs within 2 σ of F̂ leaves F̂ as it is.
pub const EVIDENCE_SIGMAS: f64 = 2.0;

/// How long a slider in the band must stay slower than `stop.v_rest` to
/// rest on the stop (S7), s: 20 ms, eight time constants 1/ω_v of the
/// velocity filter, so that neither the filtered ẏ passing through 0 at a
/// bounce's turn (within 2–3 ms) nor a ringing on the stop faster than
/// `stop.v_rest` (below it for less than half a period of 38–65 ms) is
/// taken for rest.
pub const REST_TIME: f64 = 0.02;

/// How many samples of rest one sample faster than `stop.v_rest` costs
/// (S7): 4, so a ringing that is slow for less than 80 % of the time (half
/// its period or less, above) never adds up to rest, while ẏ's noise on a
/// slider at rest, which passes v_rest in 1–8 % of the samples on the
/// simulated grippers, does not undo it.
pub const REST_DRAIN: f64 = 4.0;

/// The most rest that is kept, in [`REST_TIME`]s (S7): twice, so that a
/// noise sample just before a release leaves the slider rested.
pub const REST_BANK: f64 = 2.0;

/// Memory of the estimate an arrival starts from (S2), s: 3 ms. The
/// sample before the arrival alone carries the observer's noise at the gain
/// the approach has raised (one unit of the tolerance study arrived on a
/// one-sample −5.1 N after −3.7…−4.2 N), and the hand's force does not
/// change within a few milliseconds of the stop.
pub const ARRIVAL_TAU: f64 = 0.003;

/// How long the velocity filter carries an impact, in its time constants
/// 1/ω_v (S9): after a jump Δv of the true velocity the critically damped
/// type-2 loop ([`crate::filter`]) still owes M Δv (ω t − 1) e^(−ω t) of
/// the momentum, and the observer reads what it owes as force. The
/// fraction is 13.5 % at ω t = 2, about when a bounce leaves the band (on
/// the plant that part alone read 2.3 N of opening force against the hand's
/// −3 N, 7 ms after the slider left the band), and 1.2 % at 6.
pub const SHADOW_TIME_CONSTANTS: f64 = 6.0;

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
    /// How long the slider has rested in the band (|ẏ| ≤ `stop.v_rest`), s (S7).
    pub rest: T,
    /// The slider left the stop from rest and has not come back onto it:
    /// the held estimate is void and F_e is the observer's (S7).
    pub left: bool,
    /// Time left in which an impact censored in the band (or beyond it)
    /// still shows in the velocity filter, s (S9).
    pub shadow: T,
    /// The slider moves faster than `stop.v_rest` (S9).
    pub moving: bool,
    /// The speed-corrected estimate F_e + c_v ẏ averaged over the last
    /// [`ARRIVAL_TAU`], N: what S2 starts from.
    pub approach: T,
}

/// What is reported at the stop for one sample (S5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StopForce<T> {
    /// The object's (external) force, N per finger.
    pub force: T,
    /// Its 1-σ uncertainty, N.
    pub sigma: T,
    /// The observer's estimate was censored as the stop's load (S4): it is
    /// to be kept out of the observer's memory (S6).
    pub censored: bool,
}

impl<T: Real> StopMonitor<T> {
    /// Starts the estimate on arrival (S2) from the estimate `f` (N) and its
    /// 1-σ uncertainty `sigma` (N) of the sample before: what pushed the
    /// slider onto the stop, without the part a stop of this side rules out.
    pub fn arrive(&mut self, f: T, sigma: T) {
        // An estimate within 2 σ of 0 does not show that anything pushed:
        // the actuator drove the slider here (or the fingers closed after a
        // contact loss), and the observer's error in the fast approach is
        // what made it differ from 0.
        let shown = f.abs() > c::<T>(2.0) * sigma;
        self.force = if shown { self.one_sided(f) } else { T::zero() };
        self.var = sigma * sigma;
        self.shadow = T::zero();
    }

    /// Follows the speed-corrected estimate `f` (N) off the stop with the
    /// weight `b` = 1 − exp(−T / ARRIVAL_TAU): the next arrival starts
    /// from it (S2).
    pub fn follow_approach(&mut self, f: T, b: T) {
        self.approach += b * (f - self.approach);
    }

    /// `f` limited to the side an external force can have at this stop:
    /// ≤ 0 at the upper one, ≥ 0 at the lower one (S1). After S7 the
    /// observer's estimate is reported through it: the fingers that left the
    /// upper stop are still closed on nothing, so an external force can
    /// still only close them.
    pub fn one_sided(&self, f: T) -> T {
        if self.upper {
            f.min(T::zero())
        } else {
            f.max(T::zero())
        }
    }

    /// One sample at the stop (S3–S5, S9): `f_obs` is the observer's estimate
    /// (N), `var_obs` its variance with the model part (N², > 0: the model
    /// part and the observer's noise floor), `sigma_model` the model part
    /// alone (N), `shadow` how long an impact shows in the velocity filter
    /// ([`SHADOW_TIME_CONSTANTS`] / ω_v, s), `dt` the period (s).
    pub fn track(&mut self, f_obs: T, var_obs: T, sigma_model: T, shadow: T, dt: T, p: &StopParams<T>) -> StopForce<T> {
        let sd = self.var.sqrt() + p.drift * dt;
        self.var = sd * sd;
        let e = f_obs - self.force;
        let towards_stop = if self.upper { e } else { -e };
        let total = self.var + var_obs;
        // In the band a load of the stop's could have made an f_obs on its
        // side: it is censored. Otherwise f_obs is the external force with
        // the observer's error, and the belief is changed by evidence beyond
        // that error, not by the error itself: in the fast approach and the
        // bounces the error is a bias (the velocity filter's lag, crate::observer,
        // and the friction the model leaves out), not noise, and averaging
        // would keep it.
        // S9: in the band while the slider moves, and out of it within the
        // shadow of an impact, anything on the stop's side may be the
        // impulse the velocity filter still owes, however small.
        let gate = if self.moving { T::zero() } else { c::<T>(GATE_SIGMAS) * total.sqrt() };
        let loaded = self.in_band && towards_stop > gate;
        let censored = loaded || (!self.in_band && self.shadow > T::zero() && towards_stop > T::zero());
        if loaded {
            self.shadow = shadow;
        } else if self.shadow > T::zero() {
            self.shadow -= dt;
        }
        if !censored && total > T::zero() && e.abs() > c::<T>(EVIDENCE_SIGMAS) * total.sqrt() {
            let k = self.var / total;
            self.force += k * e;
            self.var -= k * self.var;
            let floor = sigma_model * sigma_model;
            if self.var < floor {
                self.var = floor;
            }
        }
        StopForce {
            force: self.one_sided(self.force),
            sigma: self.var.sqrt(),
            censored,
        }
    }

    /// One sample at the stop without a usable estimate (S3, S5, S9): θ was
    /// clamped at the linkage's reach, or ŷ is beyond the stop by more than
    /// the band, which no real slider is (the model is off there, as on an
    /// uncalibrated gripper): F̂ is held and its variance grows.
    pub fn hold(&mut self, shadow: T, dt: T, p: &StopParams<T>) -> StopForce<T> {
        // What happened here reaches the observer through the velocity
        // filter after the slider is back (S9).
        self.shadow = shadow;
        let sd = self.var.sqrt() + p.drift * dt;
        self.var = sd * sd;
        StopForce {
            force: self.one_sided(self.force),
            sigma: sd,
            censored: true,
        }
    }

    /// ŷ (m) is beyond a stroke limit by more than the band.
    pub fn beyond(y: T, p: &StopParams<T>) -> bool {
        y > p.y_max + p.band || y < p.y_min - p.band
    }

    /// Feeds the sample's ŷ (m) and ẏ (m/s) after `dt` (s); returns whether
    /// the slider is at a stop. Also decides S7: [`StopMonitor::left`] is set
    /// when a slider that rested on the stop moves away from it faster than
    /// `stop.v_rest`, and cleared when it is in the band again without
    /// moving away (or the stop state ends).
    pub fn update(&mut self, y: T, v: T, dt: T, p: &StopParams<T>) -> bool {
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
                self.shadow = T::zero();
            }
        }
        self.moving = v.abs() > p.v_rest;
        // S7. Away from the stop: −ẏ at the upper one (the fingers open).
        let away = if self.upper { -v } else { v };
        let rested = crate::detection::lasted(self.rest, c::<T>(REST_TIME), dt);
        // A sample faster than v_rest takes REST_DRAIN samples' worth of
        // rest off, not all of it: the noise of ẏ on a slider that rests
        // passes v_rest now and then, and a reset just before a release
        // missed the leaving (S7).
        if in_band && !self.moving {
            self.rest = (self.rest + dt).min(c::<T>(REST_BANK * REST_TIME));
        } else if in_band {
            self.rest = (self.rest - c::<T>(REST_DRAIN) * dt).max(T::zero());
        } else {
            self.rest = T::zero();
        }
        // Only a held force the leaving contradicts is void: one on the
        // stop's side, which claims that an external force held the slider
        // there. A held 0 (S2 saw nothing push the slider here: the actuator
        // drove it onto the stop and now pulls it off) is not contradicted.
        // Not a 2 σ test: P grows while the force is held (S3), and a hand's
        // −2.4 N held for 0.5 s has σ = 1.3 N by the release.
        let claims = self.one_sided(self.force) != T::zero();
        if rested && away > p.v_rest && claims {
            self.left = true;
        } else if (in_band && away <= p.v_rest) || !self.at_stop {
            self.left = false;
        }
        self.at_stop
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Noise;

    const DT: f64 = 1e-3;
    /// S9's shadow at the default ω_v = 400 rad/s.
    const SHADOW: f64 = SHADOW_TIME_CONSTANTS / 400.0;

    /// A monitor that has just arrived at the upper stop (ŷ in the band)
    /// with the estimate `f` ± `sigma` of the sample before.
    fn arrived_upper(f: f64, sigma: f64) -> (StopMonitor<f64>, StopParams<f64>) {
        let p = StopParams::default();
        let mut m = StopMonitor::<f64>::default();
        assert!(m.update(9.8e-3, 0.0, DT, &p));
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
            let out = m.track(f_obs, r * r + sm * sm, sm, SHADOW, DT, &p);
            assert_eq!(out.force, -3.0, "sample {k}");
            assert!(out.sigma > last_sigma, "sample {k}: {} after {last_sigma}", out.sigma);
            last_sigma = out.sigma;
        }
        // σ of the hold: the 0.1 N it arrived with, plus 2 N/s · 0.5 s.
        let expected = 0.1 + p.drift * 0.5;
        assert!((last_sigma - expected).abs() < 1e-9, "{last_sigma} vs {expected}");
    }

    /// S2: an arrival starts from the approach's average, not from a
    /// one-sample spike of the observer just before it (−5.1 N after
    /// −3.8 N on a unit of the tolerance study): the spike enters with the
    /// weight b of one sample only.
    #[test]
    fn an_arrival_starts_from_the_approach_not_from_its_last_sample() {
        let b = crate::lowpass_weight(DT, ARRIVAL_TAU);
        let p = StopParams::default();
        let mut m = StopMonitor::<f64>::default();
        for _ in 0..30 {
            m.follow_approach(-3.8, b);
        }
        m.follow_approach(-5.1, b);
        assert!(m.update(9.8e-3, 0.15, DT, &p));
        m.arrive(m.approach, 0.1);
        // From 0: −3.8 (1 − (1 − b)^30), then one step towards −5.1.
        let expected = -3.8 + b * (-5.1 + 3.8) + 3.8 * (1.0 - b).powi(31);
        assert!((m.force - expected).abs() < 1e-12, "{} vs {expected}", m.force);
        assert!((m.force + 3.8).abs() < 0.4 && (m.force + 5.1).abs() > 0.9, "{}", m.force);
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
        lo.update(-14.8e-3, 0.0, DT, &p);
        lo.arrive(-0.7, 0.1);
        assert_eq!(lo.force, 0.0);
        lo.arrive(0.4, 0.1);
        assert_eq!(lo.force, 0.4);
    }

    /// S1, S4, S5: whatever the observer says, the reported force never
    /// leaves the side the stop allows (≤ 0 at the upper stop, ≥ 0 at the
    /// lower), and a censored sample (in the band, beyond the gate on the
    /// stop's side) never moves it.
    #[test]
    fn the_one_sided_bound_is_never_violated_nor_moved_by_a_load() {
        let p = StopParams::default();
        let mut noise = Noise(3);
        for upper in [true, false] {
            let mut m = StopMonitor::<f64>::default();
            let (y_in, y_out) = if upper { (9.8e-3, 9.0e-3) } else { (-14.8e-3, -14.0e-3) };
            m.update(y_in, 0.0, DT, &p);
            m.arrive(2.0 * noise.gauss(), 0.2);
            let mut censored = 0;
            for k in 0..5000 {
                m.update(if k % 7 < 5 { y_in } else { y_out }, 0.0, DT, &p);
                let load = if k % 200 < 20 { 30.0 } else { 0.0 };
                let f_obs = 3.0 * noise.gauss() + if upper { load } else { -load };
                let before = m.force;
                let shadowed = m.shadow > 0.0;
                let out = m.track(f_obs, 0.01, 0.05, SHADOW, DT, &p);
                if upper {
                    assert!(out.force <= 0.0, "upper, sample {k}: {}", out.force);
                } else {
                    assert!(out.force >= 0.0, "lower, sample {k}: {}", out.force);
                }
                if out.censored {
                    censored += 1;
                    assert!((m.in_band || shadowed) && m.force == before, "sample {k}");
                }
                assert!(out.sigma.is_finite() && out.sigma > 0.0);
            }
            assert!(censored > 0, "the loads were never censored");
        }
    }

    /// S4: a significant drop below the hold is followed (a hand squeezing
    /// harder against the stop), a rise towards the stop's side in the band
    /// is censored (a load could have made it), and out of the band the same
    /// rise is followed (the hand let go and the slider left the stop).
    #[test]
    fn a_tight_bound_is_followed_and_out_of_the_band_both_ways() {
        let (mut m, p) = arrived_upper(-1.0, 0.1);
        let var_obs = 0.05f64 * 0.05 + 0.05 * 0.05;
        // What S4 leaves unresolved: 2 √(P + R), with P at least σ_model².
        let evidence = EVIDENCE_SIGMAS * (0.05f64 * 0.05 + var_obs).sqrt();
        let mut out = m.track(-1.0, var_obs, 0.05, SHADOW, DT, &p);
        for _ in 0..20 {
            out = m.track(-2.5, var_obs, 0.05, SHADOW, DT, &p);
        }
        assert!((out.force + 2.5).abs() <= evidence, "{}", out.force);
        let held = out.force;
        for _ in 0..5 {
            out = m.track(0.0, var_obs, 0.05, SHADOW, DT, &p);
            assert!(out.censored);
        }
        assert_eq!(out.force, held);
        // Out of the band the rise is still censored while the velocity
        // filter may carry the load's impulse (S9), then followed.
        m.update(9.0e-3, 0.0, DT, &p);
        let shadow_samples = (SHADOW / DT).round() as usize;
        for k in 0..shadow_samples {
            out = m.track(0.0, var_obs, 0.05, SHADOW, DT, &p);
            assert!(out.censored && out.force == held, "sample {k} of the shadow");
        }
        for _ in 0..10 {
            out = m.track(0.0, var_obs, 0.05, SHADOW, DT, &p);
        }
        assert!(!out.censored && out.force.abs() <= evidence, "{}", out.force);
    }

    /// S9, on a bounce: the slider hits the upper stop under a hand's −3 N
    /// (the impact censored in the band) and flies off it. In the flight
    /// the observer reads the impulse the velocity filter still owes as
    /// opening force (+2.3 N on the plant, 7 ms out of the band): for the
    /// shadow after the last censored sample that side is censored however
    /// small the step, while a force further on the hand's side is
    /// followed at once (a harder squeeze). After the shadow the opening
    /// side is evidence again.
    #[test]
    fn a_bounce_s_flight_keeps_the_impact_out_for_the_shadow() {
        let (mut m, p) = arrived_upper(-3.0, 0.1);
        let var_obs = 0.05f64 * 0.05 + 0.05 * 0.05;
        for _ in 0..5 {
            assert!(m.track(30.0, var_obs, 0.05, SHADOW, DT, &p).censored);
        }
        m.update(9.0e-3, -0.15, DT, &p);
        assert!(!m.in_band && m.at_stop);
        let shadow_samples = (SHADOW / DT).round() as usize;
        for k in 0..shadow_samples {
            // The filter's tail: (ω t − 1) e^(−ω t) of an impulse, read as
            // up to +2.3 N over the hand's force.
            let tail = 2.3 * (-(k as f64) / 5.0).exp();
            let out = m.track(-3.0 + tail, var_obs, 0.05, SHADOW, DT, &p);
            assert!(out.censored && out.force == -3.0, "sample {k}: {out:?}");
        }
        let out = m.track(-3.0 + 2.0, var_obs, 0.05, SHADOW, DT, &p);
        assert!(!out.censored && out.force > -3.0, "after the shadow: {out:?}");

        // In the band a slider that moves is in the impact: the stop's side
        // is censored below the gate as well; at rest the gate applies.
        let (mut m, p) = arrived_upper(-3.0, 0.1);
        m.update(9.8e-3, -0.15, DT, &p);
        // 0.3 N: beyond the evidence threshold 2 √(P + R), within the gate 3 √(P + R).
        let out = m.track(-3.0 + 0.3, var_obs, 0.05, SHADOW, DT, &p);
        assert!(out.censored && out.force == -3.0, "moving in the band: {out:?}");
        let (mut m, p) = arrived_upper(-3.0, 0.1);
        m.update(9.8e-3, 0.0, DT, &p);
        let out = m.track(-3.0 + 0.3, var_obs, 0.05, SHADOW, DT, &p);
        assert!(!out.censored && out.force > -3.0, "at rest in the band: {out:?}");

        // A harder squeeze inside the shadow is followed.
        let (mut m, p) = arrived_upper(-3.0, 0.1);
        assert!(m.track(30.0, var_obs, 0.05, SHADOW, DT, &p).censored);
        m.update(9.0e-3, -0.15, DT, &p);
        let mut out = m.track(-5.0, var_obs, 0.05, SHADOW, DT, &p);
        for _ in 0..5 {
            out = m.track(-5.0, var_obs, 0.05, SHADOW, DT, &p);
        }
        assert!(!out.censored && out.force < -4.5, "{out:?}");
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
            let out = m.track(-3.0, var_obs, 0.0, SHADOW, DT, &p);
            if given_up.is_none() && out.force > -3.5 {
                given_up = Some(k as f64 * DT);
            }
        }
        let t = given_up.expect("never given up");
        assert!((t - t_gate).abs() <= 2.0 * DT, "given up after {t} s, gate opens at {t_gate} s");
        let evidence = EVIDENCE_SIGMAS * (m.var + var_obs).sqrt();
        assert!((m.force + 3.0).abs() <= evidence, "{} (evidence {evidence})", m.force);
    }

    /// Beyond the stop by more than the band (an uncalibrated gripper's ŷ)
    /// there is no evidence: `hold` keeps F̂ and grows σ by the drift.
    #[test]
    fn beyond_the_stop_the_estimate_is_held() {
        let (mut m, p) = arrived_upper(-2.0, 0.1);
        assert!(!StopMonitor::beyond(p.y_max + 0.4e-3, &p));
        assert!(StopMonitor::beyond(p.y_max + 0.6e-3, &p) && StopMonitor::beyond(p.y_min - 0.6e-3, &p));
        let mut out = m.hold(SHADOW, DT, &p);
        for _ in 1..100 {
            out = m.hold(SHADOW, DT, &p);
        }
        assert_eq!(out.force, -2.0);
        assert!((out.sigma - (0.1 + p.drift * 0.1)).abs() < 1e-9, "{}", out.sigma);
    }

    /// S7's rest count: a noise sample of ẏ above v_rest just before the
    /// release costs REST_DRAIN samples of rest, not all of it, so the
    /// leaving is still seen; a ringing slow for half of each period (what a
    /// ringing faster than v_rest is at most, module doc) never rests.
    #[test]
    fn a_noise_sample_does_not_undo_the_rest_and_a_ringing_never_rests() {
        let p = StopParams::default();
        let v_away = -2.0 * p.v_rest;
        let (mut m, _) = arrived_upper(-3.0, 0.1);
        for _ in 0..(REST_BANK * REST_TIME / DT).round() as usize {
            m.update(9.8e-3, 0.0, DT, &p);
        }
        // One sample at 1.1 v_rest towards the stop, 3 ms before the release.
        m.update(9.8e-3, 1.1 * p.v_rest, DT, &p);
        for _ in 0..3 {
            m.update(9.8e-3, 0.0, DT, &p);
        }
        assert!(m.update(9.7e-3, v_away, DT, &p) && m.left, "rest {} s", m.rest);

        // A ringing on the stop for 1 s, 40 ms period: 22 ms at twice v_rest
        // (either way), then 18 ms slow.
        let (mut m, _) = arrived_upper(-3.0, 0.1);
        for k in 0..1000 {
            let v = if k % 40 >= 22 { 0.0 } else if k % 80 < 40 { 2.0 * p.v_rest } else { -2.0 * p.v_rest };
            m.update(9.8e-3, v, DT, &p);
            assert!(m.rest < REST_TIME - 0.5 * DT, "sample {k}: rest {} s", m.rest);
            assert!(!m.left, "sample {k}");
        }
    }

    /// S7: a slider that rests in the band for REST_TIME and then moves away
    /// from the stop faster than `stop.v_rest` has left it, and only such a
    /// slider: the same motion without the rest before it (a bounce, which
    /// crosses the band at speed) leaves the held estimate in force. Back in
    /// the band without moving away, the stop may be loaded again.
    #[test]
    fn leaving_from_rest_voids_the_hold_and_a_bounce_does_not() {
        let p = StopParams::default();
        let v_away = -2.0 * p.v_rest; // opening: away from the upper stop
        let rest_samples = (REST_TIME / DT).round() as usize;
        // Rested one sample short of REST_TIME (the arrival's sample is the
        // first): moving away is no leaving.
        let (mut m, _) = arrived_upper(-3.0, 0.1);
        for _ in 0..rest_samples - 2 {
            m.update(9.8e-3, 0.5 * p.v_rest, DT, &p);
        }
        m.update(9.7e-3, v_away, DT, &p);
        assert!(!m.left, "left after a rest shorter than REST_TIME");
        // Rested REST_TIME, holding 0 (the actuator drove the slider here):
        // the leaving does not contradict it.
        let mut m = StopMonitor::<f64>::default();
        for _ in 0..rest_samples {
            m.update(9.8e-3, 0.0, DT, &p);
        }
        m.update(9.7e-3, v_away, DT, &p);
        assert!(!m.left, "a held 0 was voided");
        // Rested REST_TIME holding a hand's −3 N: the first sample moving
        // away leaves, in the band.
        let (mut m, _) = arrived_upper(-3.0, 0.1);
        for _ in 0..rest_samples {
            m.update(9.8e-3, -0.5 * p.v_rest, DT, &p);
            assert!(!m.left);
        }
        assert!(m.update(9.7e-3, v_away, DT, &p) && m.in_band && m.left);
        // Still away out of the band: left, and still at the stop (no contact).
        assert!(m.update(9.0e-3, v_away, DT, &p) && m.left);
        // Moving towards the stop out of the band changes nothing until it is
        // in the band again, where it may touch: no longer left.
        assert!(m.update(9.2e-3, -v_away, DT, &p) && m.left);
        assert!(m.update(9.6e-3, -v_away, DT, &p) && !m.left);
        // Moving away from the lower stop is +ẏ: a rest there then +ẏ leaves.
        let mut lo = StopMonitor::<f64>::default();
        lo.update(-14.8e-3, 0.0, DT, &p);
        lo.arrive(2.0, 0.1);
        for _ in 0..rest_samples {
            lo.update(-14.8e-3, 0.0, DT, &p);
        }
        lo.update(-14.7e-3, v_away, DT, &p);
        assert!(!lo.left, "−ẏ pushes onto the lower stop");
        for _ in 0..rest_samples {
            lo.update(-14.8e-3, 0.0, DT, &p);
        }
        lo.update(-14.7e-3, -v_away, DT, &p);
        assert!(lo.left);
        // A bounce: in through the band at 0.1 m/s and out again, reversing
        // within it; |ẏ| stays below v_rest for less than REST_TIME.
        let (mut b, _) = arrived_upper(-3.0, 0.1);
        for k in 0..40 {
            let v = 0.1 * (1.0 - k as f64 / 20.0);
            b.update(9.6e-3 + 1e-4 * (1.0 - ((k as f64 - 20.0) / 20.0).powi(2)), v, DT, &p);
            assert!(!b.left, "sample {k}");
        }
        // The stop state ending clears S7.
        for _ in 0..rest_samples {
            m.update(9.8e-3, 0.0, DT, &p);
        }
        m.update(9.7e-3, v_away, DT, &p);
        assert!(m.left);
        let n = (p.hold / DT).round() as usize;
        for _ in 0..n {
            m.update(5.0e-3, v_away, DT, &p);
        }
        assert!(!m.at_stop && !m.left);
    }

    #[test]
    fn band_and_hold() {
        let p = StopParams::default();
        let mut m = StopMonitor::<f64>::default();
        let dt = 1e-3;
        assert!(!m.update(9.4e-3, 0.0, dt, &p));
        assert!(!m.update(-14.4e-3, 0.0, dt, &p));
        assert!(m.update(9.6e-3, 0.0, dt, &p));
        // Bouncing out of the band: still at the stop for 50 ms, then free.
        let mut free_after = None;
        for k in 1..=100 {
            if !m.update(8.0e-3, 0.0, dt, &p) {
                free_after = Some(k);
                break;
            }
        }
        assert_eq!(free_after, Some(50));
        // A bounce back into the band restarts the hold.
        assert!(m.update(-14.6e-3, 0.0, dt, &p));
        for _ in 0..30 {
            m.update(0.0, 0.0, dt, &p);
        }
        assert!(m.update(9.9e-3, 0.0, dt, &p));
        for _ in 0..49 {
            assert!(m.update(0.0, 0.0, dt, &p));
        }
        assert!(!m.update(0.0, 0.0, dt, &p));
    }
}
