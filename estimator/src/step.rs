//! The estimator and its per-sample `step`, a pipeline of named stages.
//!
//! Per sample (all pressures absolute inside, ERRATA 5):
//! 1. reject a bad sample (non-finite, non-positive or out-of-range pressure,
//!    bad dt; with `faults.*` set also a stuck sensor, a spike or an
//!    unconfirmed offset step, [`crate::faults`]): the last valid output is
//!    returned with `sensor_fault` and the estimation state is left exactly as
//!    it was, so the next good sample continues as if the bad one never came
//!    (the adskalman policy of skipping the update); only the sensor
//!    supervision keeps time. With the supervision on, the next processed
//!    sample then spans the skipped time too (its dt is its own period plus
//!    the rejected samples'), so the thermal relaxation, the observer's
//!    momentum difference and the detection's rates and timers see the time
//!    that really passed; without it a skipped sample is as if it never came;
//! 2. tare P0,2 on the first valid sample if `calib.tare_at_init`;
//! 3. y2 from P2 by Eq. 22 with the thermal correction (ERRATA 6); in passive
//!    mode fused with the active chamber's Boyle estimate ([`crate::passive`]);
//! 4. ŷ and ẏ from the tracking loop ([`crate::filter`]);
//! 5. θ from the inverse of A7, θ̇ = ẏ / (∂y/∂θ) (A11);
//! 6. the momentum observer (Eq. 27–34, ERRATA 9–10), its gain scheduled on
//!    transients ([`crate::observer`]), gives F_e and its 1-σ uncertainty;
//! 7. the end stops ([`crate::stop`]): at a stop the external force alone is
//!    estimated from the one-sided bound the stop leaves (S1–S5), until the
//!    slider leaves it from rest (S7);
//! 8. contact, contact loss and stiffness ([`crate::detection`]), the
//!    contact decision given F_e less the observer's speed error while the
//!    fingers open (S8).
use crate::detection::{ContactEvent, EndStop};
use crate::error::{err, ParamError};
use crate::faults::{ChannelLimits, JUMP_SIGMAS};
use crate::gas::ThermalState;
use crate::kinematics::{FixedAngles, Linkage, LinkagePoint};
use crate::observer::{self, AdaptiveGains};
use crate::params::Params;
use crate::passive::PassiveSample;
use crate::state::{EstimatorState, Input, Output};
use crate::tube::Tube;
use crate::validation::{validate, validate_state};
use crate::{c, Real};
use serde::{Deserialize, Serialize};

/// Prior standard deviation of the velocity filter's mean innovation, m,
/// until its noise level is learnt ([`crate::observer::InnovationMonitor`]):
/// 50 µm, above the 19 µm of displacement noise at 50 Pa.
pub const Y_PRIOR: f64 = 50e-6;

/// Floor of that standard deviation, m (noise-free inputs).
pub const Y_FLOOR: f64 = 0.1e-6;

/// Closest approach to the linkage's dead points θ = 0 and θ = π, rad.
///
/// ∂y/∂θ vanishes there (A11), so θ̇ = ẏ / (∂y/∂θ) is singular; a y beyond the
/// angle range [margin, π − margin] is clamped and flagged as a sensor fault.
pub const THETA_MARGIN: f64 = 0.05;

/// The validated estimator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimator<T> {
    params: Params<T>,
    state: EstimatorState<T>,
    /// State right after `new` (what `reset` returns to).
    initial: EstimatorState<T>,
    /// Reach of the linkage: y at θ = π − margin and θ = margin, m.
    y_lo: T,
    y_hi: T,
    /// The linkage's fixed-angle trigonometry, so a pose needs no sine or cosine.
    angles: FixedAngles<T>,
    /// The gains of a sample at the nominal period `observer.dt`.
    nominal: PeriodGains<T>,
    /// The tube's constants (T1–T2): parameters only, so built here and not
    /// per sample (Eq. 19's cross-section costs a division). A parameter
    /// change goes through [`Estimator::new`], which builds them again.
    tube: Tube<T>,
}

/// What a sample period fixes: the filter gains, the observer's 1 − γ and the
/// Ḟ_e low-pass weight. Each costs an exponential; `step` computes them only
/// for a dt other than the nominal one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct PeriodGains<T> {
    /// The period they are for, s.
    dt: T,
    /// (α, β) of [`crate::filter::gains`].
    filter: (T, T),
    /// The same at `observer.omega_max`, for transients.
    filter_fast: (T, T),
    /// The observer's weights, [`AdaptiveGains`].
    observer: AdaptiveGains<T>,
    /// [`crate::detection::fdot_blend`].
    fdot: T,
    /// How long an impact at a stop shows in the velocity filter, s (S9,
    /// [`crate::stop::SHADOW_TIME_CONSTANTS`] / ω_v).
    shadow: T,
    /// 1 − exp(−T/τ) of [`crate::stop::ARRIVAL_TAU`].
    approach: T,
}

impl<T: Real> PeriodGains<T> {
    fn new(p: &Params<T>, dt: T) -> Self {
        PeriodGains {
            dt,
            filter: crate::filter::gains(p.observer.omega_v, dt),
            filter_fast: crate::filter::gains(
                if p.observer.omega_max > p.observer.omega_v {
                    p.observer.omega_max
                } else {
                    p.observer.omega_v
                },
                dt,
            ),
            observer: AdaptiveGains::new(p.observer.K_O, p.observer.K_max, p.observer.n_sigma, dt)
                .with_lag_match(p.observer.lag_match),
            fdot: crate::detection::fdot_blend(dt, p.detect.tau_fdot),
            shadow: c::<T>(crate::stop::SHADOW_TIME_CONSTANTS) / p.observer.omega_v,
            approach: crate::lowpass_weight(dt, c::<T>(crate::stop::ARRIVAL_TAU)),
        }
    }
}

impl<T: Real> Estimator<T> {
    /// Validates `params` and builds an estimator at rest (y = 0, no contact).
    pub fn new(params: Params<T>) -> Result<Self, ParamError> {
        validate(&params)?;
        let l = &params.linkage;
        let margin = c::<T>(THETA_MARGIN);
        let y_hi = l.y_of_theta(margin);
        let y_lo = l.y_of_theta(T::pi() - margin);
        // validate() checked that y = 0 is reachable.
        let theta = l.theta_of_y(T::zero()).unwrap_or(T::frac_pi_2());
        let mut initial = EstimatorState {
            p0: params.calib.P0,
            ..EstimatorState::default()
        };
        initial.last = Output {
            theta,
            F_e_sigma: params.observer.sigma_model,
            x_f: l.x_f_of_theta(theta),
            ..Output::default()
        };
        Ok(Estimator {
            angles: l.fixed_angles(),
            nominal: PeriodGains::new(&params, params.observer.dt),
            tube: Tube::of(&params),
            params,
            state: initial,
            initial,
            y_lo,
            y_hi,
        })
    }

    /// The parameters it was built with.
    pub fn params(&self) -> &Params<T> {
        &self.params
    }

    /// Gauge → absolute (ERRATA 5) and the plausibility check; `None` for a bad reading.
    fn absolute(&self, p: T) -> Option<T> {
        if !p.is_finite() {
            return None;
        }
        let abs = if self.params.gauge_inputs {
            p + self.params.p_atm
        } else {
            p
        };
        if abs <= T::zero() || abs < self.params.p_min || abs > self.params.p_max {
            return None;
        }
        Some(abs)
    }

    /// Checks both readings: plausibility, then the supervision over time if
    /// any `faults.*` check is on. `None` rejects the sample.
    ///
    /// `elapsed` is the time since the previous reading, s: the sample period
    /// in [`Estimator::step`]; an FMU that holds its inputs over a
    /// communication step checks once per step with the step size, so a held
    /// input is not taken for a stuck sensor and the rate limits see the real
    /// time between two readings. A non-positive or non-finite `elapsed`
    /// rejects the reading (with the supervision on) and leaves it untouched.
    pub fn check_readings(&mut self, input: &Input<T>, elapsed: T) -> Option<(T, T)> {
        let raw1 = self.absolute(input.p1 - self.params.calib.P1_offset);
        let raw2 = self.absolute(input.p2);
        let f = self.params.faults;
        if !f.any() {
            return Some((raw1?, raw2?));
        }
        if !elapsed.is_finite() || elapsed <= T::zero() {
            return None;
        }
        let prm = &self.params;
        let limits = |max_rate: T, noise: T| ChannelLimits {
            stuck_readings: f.stuck_readings,
            max_rate,
            step_time: f.step_time,
            margin: c::<T>(JUMP_SIGMAS) * noise,
            p_min: prm.p_min,
            p_max: prm.p_max,
        };
        let l1 = limits(f.max_rate_p1, prm.passive.noise_p1);
        let l2 = limits(f.max_rate_p2, prm.passive.noise_p2);
        let m = &mut self.state.monitor;
        let a = m.p1.check(raw1, elapsed, &l1);
        let b = m.p2.check(raw2, elapsed, &l2);
        let (a, b) = (a.ok()?, b.ok()?);
        // A compensation must leave a pressure the gas laws can use.
        let plausible = |p: T| p > T::zero() && p >= prm.p_min && p <= prm.p_max;
        if plausible(a) && plausible(b) {
            Some((a, b))
        } else {
            None
        }
    }

    /// Processes one sample. A bad sample returns the last valid output with
    /// `sensor_fault` set and leaves the estimation state untouched.
    pub fn step(&mut self, input: &Input<T>) -> Output<T> {
        if !Self::timing_ok(input) {
            return self.rejected();
        }
        let readings = self.check_readings(input, input.dt);
        self.step_checked(input, readings)
    }

    fn timing_ok(input: &Input<T>) -> bool {
        input.dt.is_finite() && input.dt > T::zero() && input.gravity_dir.is_finite()
    }

    fn rejected(&self) -> Output<T> {
        Output {
            sensor_fault: true,
            ..self.state.last
        }
    }

    /// [`Estimator::step`] with readings already checked by
    /// [`Estimator::check_readings`] (absolute, compensated; `None` rejects the
    /// sample); the pressures in `input` are not read again.
    #[inline]
    pub fn step_checked(&mut self, input: &Input<T>, readings: Option<(T, T)>) -> Output<T> {
        if !Self::timing_ok(input) {
            return self.rejected();
        }
        let Some((p1, p2)) = readings else {
            if self.params.faults.any() {
                self.state.skipped += input.dt;
            }
            return self.rejected();
        };
        self.step_accepted(input, p1, p2)
    }

    /// The step of an accepted sample. Out of line, so that `fmi2DoStep` and
    /// `fmi3DoStep` share one copy, and with the pressures as two scalar
    /// arguments: the caller's `Option<(T, T)>` from
    /// [`Estimator::check_readings`] is written with two 8-byte stores, and
    /// a callee that read the pair back with one 16-byte load stalled on the
    /// store forwarding every call, until the previous step had retired
    /// (docs/architecture.md, "What an fmi2DoStep costs": 1.76 against
    /// 1.54 times the held step).
    #[inline(never)]
    fn step_accepted(&mut self, input: &Input<T>, p1: T, p2: T) -> Output<T> {
        let supervised = self.params.faults.any();
        let dt = if supervised {
            input.dt + self.state.skipped
        } else {
            input.dt
        };
        let prm = &self.params;
        // A sample that spans rejected samples for longer than the mean
        // innovation's memory (τ_m) says nothing about the noise and is not a
        // transient (crate::observer::MomentumObserver::update_adaptive); a
        // shorter gap, a single spike, is bridged by that memory.
        let fresh;
        let gains = if dt == self.nominal.dt {
            &self.nominal
        } else {
            fresh = PeriodGains::new(prm, dt);
            &fresh
        };
        let mut sample = Accepted {
            input,
            p1,
            p1_chamber: p1,
            p2,
            dt,
            regular: self.state.skipped < c::<T>(observer::TAU_MEAN),
            gains,
        };
        let reach = Reach {
            y_lo: self.y_lo,
            y_hi: self.y_hi,
            angles: &self.angles,
        };
        // Every rejection happens above: from here on the sample is accepted
        // and the state is updated in place (copying the whole state in and
        // out cost a sixth of the step). Keep it so: no early return below.
        let s = &mut self.state;

        let (y2, dy2_dp2) = passive_chamber(s, prm, &sample);
        let y_meas = measured_displacement(s, prm, &sample, y2, dy2_dp2);
        let tracked = track_velocity(s, &sample, y_meas);
        sample.p1_chamber = chamber_pressure(s, prm, &self.tube, &sample, &tracked);
        let kin = linkage_pose(&prm.linkage, &reach, &s.last, &tracked);
        let force = contact_force(s, prm, &sample, &kin, &tracked);
        let x_f = kin.pose.x_f(&prm.linkage);
        detect_contact(s, prm, &sample, x_f, &force);
        publish(s, &kin, &force, x_f)
    }

    /// Takes `p2` (in the input's units: gauge if `gauge_inputs`) as the rest
    /// pressure P0,2, i.e. declares the present position y = 0. The filter restarts
    /// at the next sample so y does not ring, and the active chamber is re-tared
    /// at the next sealed sample. A P2 offset compensation in force applies to
    /// `p2` as to every reading.
    pub fn tare(&mut self, p2: T) -> Result<(), ParamError> {
        let abs = self
            .absolute(p2)
            .map(|p| p - self.state.monitor.p2.offset)
            .filter(|p| *p > T::zero())
            .ok_or_else(|| {
                err(
                    "tare.p2",
                    p2,
                    "Pa",
                    "is not a finite pressure within [p_min, p_max]",
                )
            })?;
        self.state.p0 = abs;
        self.state.tared = true;
        self.state.thermal = ThermalState::at_rest(abs);
        self.state.filter.primed = false;
        self.state.passive.sealed = false;
        Ok(())
    }

    /// Back to the state right after `new`.
    pub fn reset(&mut self) {
        self.state = self.initial;
    }

    /// The whole state (copy it to save it).
    pub fn state(&self) -> &EstimatorState<T> {
        &self.state
    }

    /// Restores a state saved with [`Estimator::state`]; a state with a
    /// non-finite number (or P0 ≤ 0) is refused and the present state kept.
    pub fn set_state(&mut self, state: EstimatorState<T>) -> Result<(), ParamError>
    where
        T: Serialize,
    {
        validate_state(&state)?;
        self.state = state;
        Ok(())
    }

    /// The output after the last valid sample.
    pub fn output(&self) -> Output<T> {
        self.state.last
    }
}

/// An accepted sample as the stages see it: checked absolute pressures, the
/// period it spans and the gains of that period.
struct Accepted<'a, T> {
    input: &'a Input<T>,
    /// Active- and passive-chamber pressures, absolute and compensated, Pa.
    p1: T,
    /// The active chamber's own pressure, P1 less the tube's drop
    /// ([`crate::tube`]; P1 itself with `actuator.C_tube` = 0), Pa: what F_a
    /// (Eq. 25) is taken from.
    p1_chamber: T,
    p2: T,
    /// Time since the last processed sample, s (rejected samples included
    /// with the supervision on).
    dt: T,
    /// No longer gap than the mean innovation's memory precedes it.
    regular: bool,
    gains: &'a PeriodGains<T>,
}

/// The linkage's reach, where a displacement is clamped (see [`Estimator`]).
struct Reach<'a, T> {
    y_lo: T,
    y_hi: T,
    angles: &'a FixedAngles<T>,
}

/// What the velocity filter made of a displacement measurement.
struct Tracked<T> {
    /// Filtered displacement ŷ, m, and velocity, m/s.
    y: T,
    v: T,
    /// Transient score of the filter's innovation (0 when not primed or
    /// after a long gap), [`crate::observer`].
    score: T,
    /// The loop's gains (α, β) at this sample: the lag that ẏ, and so the
    /// momentum, has, which the observer gives its prediction too
    /// ([`crate::observer`], "The velocity filter's lag").
    gains: (T, T),
}

/// The linkage at the filtered displacement.
struct Kinematics<T> {
    /// Displacement, clamped to the reach, m.
    y: T,
    /// θ and its trigonometry.
    pose: LinkagePoint<T>,
    /// y was beyond the reach (or θ not found): the velocities are 0.
    clamped: bool,
    /// ẏ, m/s, and θ̇ = ẏ / (∂y/∂θ) (A11), rad/s.
    y_dot: T,
    theta_dot: T,
}

/// The momentum observer's verdict on one sample.
#[allow(non_snake_case)]
struct Force<T> {
    /// Per-finger contact force, N, and its 1-σ uncertainty, N.
    F_e: T,
    F_e_sigma: T,
    /// The slider is at an end stop ([`crate::stop`]).
    at_stop: bool,
    /// What the contact decision is given, N: F_e less the observer's error
    /// in fast motion while the fingers open (S8, [`contact_evidence`]).
    evidence: T,
}

/// Stage 2–3a: tare P0,2 on the first sample (`calib.tare_at_init`), advance
/// the passive chamber's thermal state (ERRATA 6), and y2 from P2 by Eq. 22:
/// y = S (1 − P0 φ / P), with ∂y/∂P = S P0 φ / P² for the fusion.
#[inline(always)]
fn passive_chamber<T: Real>(s: &mut EstimatorState<T>, prm: &Params<T>, a: &Accepted<T>) -> (T, T) {
    let p2 = a.p2;
    if !s.tared && prm.calib.tare_at_init {
        s.p0 = p2;
        s.tared = true;
    }
    if s.initialized {
        s.thermal.update(p2, a.dt, prm.calib.tau_th);
    } else {
        s.thermal = ThermalState::at_rest(p2);
    }
    let y2 = s.thermal.displacement(prm.calib.S, s.p0, p2);
    let dy2_dp2 = prm.calib.S * s.p0 * s.thermal.phi / (p2 * p2);
    (y2, dy2_dp2)
}

/// Stage 3b: the displacement measurement, y2 alone or, with both valves
/// closed, fused with the active chamber's Boyle estimate ([`crate::passive`]).
#[inline(always)]
fn measured_displacement<T: Real>(
    s: &mut EstimatorState<T>,
    prm: &Params<T>,
    a: &Accepted<T>,
    y2: T,
    dy2_dp2: T,
) -> T {
    let sample = PassiveSample {
        p1: a.p1,
        y2,
        dy2_dp2,
        sealed: !a.input.valve_inflate && !a.input.valve_exhaust,
        dt: a.dt,
    };
    s.passive
        .update(&sample, prm.calib.S1, prm.calib.tau_th, &prm.passive)
}

/// Stage 4: ŷ and ẏ from the tracking loop ([`crate::filter`]). Transients
/// ([`crate::observer`]): the filter's innovation and the observer's own
/// score of the last sample raise the filter bandwidth towards
/// `observer.omega_max` (and, in [`contact_force`], the gain towards K_max).
#[inline(always)]
fn track_velocity<T: Real>(s: &mut EstimatorState<T>, a: &Accepted<T>, y_meas: T) -> Tracked<T> {
    let dt = a.dt;
    let gains = a.gains;
    let y_score = if s.filter.primed && a.regular {
        let e = y_meas - (s.filter.y_hat + dt * s.filter.v_hat);
        s.y_innovation
            .score(e, c::<T>(Y_PRIOR), c::<T>(Y_FLOOR), &gains.observer)
    } else {
        T::zero()
    };
    let score = if s.observer.score > y_score {
        s.observer.score
    } else {
        y_score
    };
    let (a0, b0) = gains.filter;
    let (a1, b1) = gains.filter_fast;
    let ab = (a0 + (a1 - a0) * score, b0 + (b1 - b0) * score);
    let (y, v) = s.filter.update_with_gains(y_meas, dt, ab);
    Tracked {
        y,
        v,
        score: y_score,
        gains: ab,
    }
}

/// Stage 4b: the active chamber's pressure behind the tube from the P1
/// sensor ([`crate::tube`], T1–T2), from the flow that ŷ, ẏ and Ṗ1 show,
/// and the sensor line's lag τ Ṗ1. With `actuator.C_tube` and
/// `actuator.tau_line` both 0 (the sensor on the chamber) it is P1.
#[inline(always)]
fn chamber_pressure<T: Real>(
    s: &mut EstimatorState<T>,
    prm: &Params<T>,
    tube: &Tube<T>,
    a: &Accepted<T>,
    t: &Tracked<T>,
) -> T {
    let (c_tube, tau_line) = (prm.actuator.C_tube, prm.actuator.tau_line);
    if c_tube <= T::zero() && tau_line <= T::zero() {
        return a.p1;
    }
    let flow = match (a.input.valve_inflate, a.input.valve_exhaust) {
        (true, false) => crate::tube::Flow::Inflating,
        (false, true) => crate::tube::Flow::Exhausting,
        // Both open vents the supply through the manifold: no sign to trust.
        _ => crate::tube::Flow::Closed,
    };
    let drop = s.tube.drop(a.p1, t.y, t.v, a.dt, flow, tube);
    // The line's lag, P1 ≈ P − τ Ṗ (Actuator::tau_line), then the drop (T2).
    a.p1 + tau_line * s.tube.rate - drop
}

/// Stage 5: θ from the inverse of A7 and θ̇ = ẏ / (∂y/∂θ) (A11). Beyond the
/// reach the linkage is at a stop: y is clamped, the velocities are 0 and
/// the sample is flagged. The pose carries θ's trigonometry for the rest.
#[inline(always)]
fn linkage_pose<T: Real>(
    l: &Linkage<T>,
    reach: &Reach<T>,
    last: &Output<T>,
    t: &Tracked<T>,
) -> Kinematics<T> {
    let margin = c::<T>(THETA_MARGIN);
    let (y, pose, clamped) = if t.y > reach.y_hi {
        (reach.y_hi, l.point(margin), true)
    } else if t.y < reach.y_lo {
        (reach.y_lo, l.point(T::pi() - margin), true)
    } else {
        match l.point_of_y(reach.angles, t.y) {
            Some(pt) => (t.y, pt, false),
            None => (last.y, l.point(last.theta), true),
        }
    };
    let (y_dot, theta_dot) = if clamped {
        (T::zero(), T::zero())
    } else {
        (t.v, t.v / pose.dy_dtheta(l))
    };
    Kinematics {
        y,
        pose,
        clamped,
        y_dot,
        theta_dot,
    }
}

/// Stages 6–7: the momentum observer (Eq. 27–34, ERRATA 9–10), its gain
/// scheduled on transients, giving F_e (Eq. 34) and its 1-σ uncertainty, and
/// the end stops ([`crate::stop`]): at a stop the observer runs on, but what
/// is reported is the stop's estimate of the external force alone (S1–S5),
/// since the stop's own force is not the object's; once the slider leaves
/// the stop from rest, the stop carries no load and the observer's estimate
/// is reported again (S7).
#[inline(always)]
#[allow(non_snake_case)]
fn contact_force<T: Real>(
    s: &mut EstimatorState<T>,
    prm: &Params<T>,
    a: &Accepted<T>,
    k: &Kinematics<T>,
    t: &Tracked<T>,
) -> Force<T> {
    let l = &prm.linkage;
    let (y, pose, dt) = (k.y, &k.pose, a.dt);
    // A_eff(y) at the estimated y (Actuator::dA_eff_dy); with the default
    // slope 0 this is A_eff exactly (A_eff + 0 · y rounds to A_eff).
    let a_eff = prm.actuator.A_eff + prm.actuator.dA_eff_dy * y;
    let f_a = a_eff * (a.p1_chamber - a.p2);
    let spring = prm.spring();
    let beta = observer::beta_at(l, &spring, f_a, y, pose, k.theta_dot, a.input.gravity_dir);
    let momentum = pose.mass(l) * k.theta_dot;
    let dx_dtheta = pose.dx_dtheta(l);
    let scale = c::<T>(observer::CONTACT_FINGERS) * dx_dtheta;
    let noise_level = s.observer.innovation.var;
    if k.clamped {
        s.observer.hold(momentum, beta);
    } else {
        s.observer.update_adaptive(
            momentum,
            beta,
            dt,
            scale,
            t.score,
            a.regular,
            t.gains,
            &a.gains.observer,
        );
    }
    let f_obs = observer::contact_force(s.observer.r, dx_dtheta);
    let sigma_r = s.observer.sigma_residual() / scale.abs();
    let sigma_model = prm.observer.sigma_model;
    let var_obs = sigma_r * sigma_r + sigma_model * sigma_model;
    let was_at_stop = s.stop.at_stop;
    let was_left = s.stop.left;
    let at_stop = s.stop.update(y, k.y_dot, dt, &prm.stop);
    // S2, S4, S7: the observer's error in fast motion (crate::stop).
    let speed = prm.stop.sigma_speed * k.y_dot;
    let (F_e, F_e_sigma) = if at_stop && s.stop.left {
        // S7: the slider left the stop from rest; the stop carries no load
        // and the held estimate is void: the observer's, with its error in
        // fast motion, on the side S1 leaves (the fingers are still closed,
        // or open, on nothing).
        (s.stop.one_sided(f_obs), (var_obs + speed * speed).sqrt())
    } else if at_stop {
        if !was_at_stop || was_left {
            // S2: what pushed the slider here is the last estimate off the
            // stop (or, back on it after S7, the observer's last), less the
            // observer's known error at its speed (−c_v ẏ, S9), averaged
            // over the approach's last ARRIVAL_TAU.
            let sigma = s.last.F_e_sigma;
            s.stop.arrive(s.stop.approach, (sigma * sigma + speed * speed).sqrt());
        }
        let f = if k.clamped || crate::stop::StopMonitor::beyond(y, &prm.stop) {
            s.stop.hold(a.gains.shadow, dt, &prm.stop)
        } else {
            s.stop.track(f_obs, var_obs + speed * speed, sigma_model, a.gains.shadow, dt, &prm.stop)
        };
        if f.censored {
            // S6: the stop's load stays out of the observer's memory.
            s.observer.set_residual(f.force * scale);
            s.observer.innovation.mean = T::zero();
            s.observer.innovation.var = noise_level;
        }
        (f.force, f.sigma)
    } else {
        (f_obs, var_obs.sqrt())
    };
    // S2's starting point for the next arrival (crate::stop::ARRIVAL_TAU).
    s.stop.follow_approach(F_e + speed, a.gains.approach);
    Force {
        F_e,
        F_e_sigma,
        at_stop,
        evidence: contact_evidence(F_e, k.y_dot, prm.stop.sigma_speed, prm.stop.v_rest),
    }
}

/// S8: the force the contact decision is given, N:
///
/// ```text
/// F_e − c_v max(0, −ẏ − v_rest)                                     (S8)
/// ```
///
/// the observer's error in fast motion (c_v = `stop.sigma_speed`, per m/s)
/// while the fingers open (ẏ < 0) faster than the velocity noise
/// (v_rest = `stop.v_rest`, the speed below which the slider counts as
/// still: without it the noise of ẏ at a sponge's slow onset, where the
/// fingers have all but stopped, took 0.03 N off and delayed the onsets by
/// up to 19 ms on the tolerance study's grippers).
///
/// The observer trails the slider's fast swings: the velocity filter lags a
/// strong deceleration (ẏ by 4.6 ms at constant acceleration; with
/// `observer.lag_match` the observer gives its prediction the same lag, L1–L3
/// in [`crate::observer`], but not while its gain is raised on a transient,
/// as after a release), the model
/// has no friction or damping, and the passive chamber's line delays ŷ. After a
/// hand lets go of a squeeze the fingers swing open at 0.2–0.3 m/s, and at
/// the turn of that swing F_e overshot to 1.0–1.3 N with no touch (all 16 of
/// the tolerance study's passive-mode false contacts, 30–40 ms after the
/// release, at ẏ = −0.14 to −0.26 m/s). Contact is F_e above μ_cd by
/// evidence, so while the fingers open it must exceed μ_cd by that error.
/// Closing is left alone: a grasp closes onto its object (ẏ > 0 up to the
/// onset, 0.03–0.17 m/s on the plant), and a margin there would delay every
/// onset; a force opening the fingers while they already open is a push (a
/// hand forcing them open, +3 N in Fig. 17), which passes the margin. F_e
/// itself, the stiffness fit and the outputs are not changed.
#[inline(always)]
fn contact_evidence<T: Real>(f_e: T, y_dot: T, c_v: T, v_rest: T) -> T {
    let opening = -y_dot - v_rest;
    if opening > T::zero() {
        f_e - c_v * opening
    } else {
        f_e
    }
}

/// Stage 8: contact, contact loss ([`crate::detection`]) and the stiffness
/// fit over the fingertip's travel since the onset. The detector is given
/// F_e less the observer's speed error while the fingers open (S8,
/// [`contact_evidence`]) and F_e_sigma, which an onset must clear (D2);
/// the stiffness fit F_e itself.
#[inline(always)]
fn detect_contact<T: Real>(
    s: &mut EstimatorState<T>,
    prm: &Params<T>,
    a: &Accepted<T>,
    x_f: T,
    f: &Force<T>,
) {
    // Which stop matters to the contact logic: the closing one ends a
    // contact, the opening one does not (crate::detection). `upper` is the
    // stop last reached, the one `at_stop` refers to.
    let stop = match (f.at_stop, s.stop.upper) {
        (false, _) => EndStop::Clear,
        (true, true) => EndStop::Closing,
        (true, false) => EndStop::Opening,
    };
    match s.contact.update_blended(
        f.evidence,
        f.F_e_sigma,
        x_f,
        a.dt,
        a.gains.fdot,
        a.input.valve_exhaust,
        stop,
        &prm.detect,
    ) {
        ContactEvent::Onset => s.stiffness.start(x_f, f.F_e),
        ContactEvent::Release | ContactEvent::Lost => s.stiffness.stop(),
        ContactEvent::None => s.stiffness.update(x_f, f.F_e, &prm.detect),
    }
}

/// The output of an accepted sample, kept as the last valid one.
#[inline(always)]
fn publish<T: Real>(
    s: &mut EstimatorState<T>,
    k: &Kinematics<T>,
    f: &Force<T>,
    x_f: T,
) -> Output<T> {
    let out = Output {
        y: k.y,
        y_dot: k.y_dot,
        theta: k.pose.theta,
        x_f,
        F_e: f.F_e,
        F_e_sigma: f.F_e_sigma,
        at_stop: f.at_stop,
        contact: s.contact.contact,
        contact_lost: s.contact.contact_lost,
        stiffness: s.stiffness.k,
        stiffness_valid: s.stiffness.valid,
        leak_suspected: s.passive.leak_suspected,
        sensor_fault: k.clamped || s.monitor.compensating(),
    };
    s.last = out;
    s.initialized = true;
    s.skipped = T::zero();
    out
}

#[cfg(test)]
mod tests {
    //! Each stage of the pipeline on its own, against what its equation or
    //! its contract says (the whole step is tested in `tests/`).
    use super::*;

    fn setup() -> (Params<f64>, EstimatorState<f64>, PeriodGains<f64>) {
        let prm = Params::<f64>::default();
        let gains = PeriodGains::new(&prm, prm.observer.dt);
        (prm, EstimatorState::default(), gains)
    }

    fn input(p1: f64, p2: f64, inflate: bool, exhaust: bool) -> Input<f64> {
        Input {
            p1,
            p2,
            valve_inflate: inflate,
            valve_exhaust: exhaust,
            gravity_dir: 0.0,
            dt: 1e-3,
        }
    }

    fn accepted<'a>(i: &'a Input<f64>, g: &'a PeriodGains<f64>) -> Accepted<'a, f64> {
        Accepted {
            input: i,
            p1: i.p1,
            p1_chamber: i.p1,
            p2: i.p2,
            dt: i.dt,
            regular: true,
            gains: g,
        }
    }

    /// Eq. 22, isothermal (the default τ_th = 0): P0 S = P (S − y), so a P2
    /// of P0 S / (S − y) is a displacement y, and ∂y/∂P = S P0 / P².
    #[test]
    fn passive_chamber_tares_then_inverts_boyles_law() {
        let (prm, mut s, g) = setup();
        let p0 = 101_000.0;
        let i = input(p0, p0, true, false);
        let (y2, _) = passive_chamber(&mut s, &prm, &accepted(&i, &g));
        assert!(s.tared && s.p0 == p0 && y2 == 0.0, "{y2}");
        s.initialized = true;
        let (big_s, y) = (prm.calib.S, 3e-3);
        let p2 = p0 * big_s / (big_s - y);
        let i = input(p0, p2, true, false);
        let (y2, dy2) = passive_chamber(&mut s, &prm, &accepted(&i, &g));
        assert!((y2 - y).abs() < 1e-12, "{y2}");
        assert!((dy2 - big_s * p0 / (p2 * p2)).abs() < 1e-15, "{dy2}");
    }

    /// With a valve open there is no second measurement: y2 is passed on.
    #[test]
    fn measured_displacement_is_y2_with_a_valve_open() {
        let (prm, mut s, g) = setup();
        let i = input(150_000.0, 110_000.0, true, false);
        let y = measured_displacement(&mut s, &prm, &accepted(&i, &g), 2.5e-3, 5e-8);
        assert_eq!(y, 2.5e-3);
    }

    /// The type-2 tracking loop follows a ramp without lag ([`crate::filter`]):
    /// after 0.2 s (80 time constants at ω_v = 400 rad/s) ŷ and ẏ are the ramp's.
    #[test]
    fn track_velocity_follows_a_ramp() {
        let (_, mut s, g) = setup();
        let i = input(0.0, 0.0, true, false);
        let a = accepted(&i, &g);
        let v = 0.02;
        let mut t = Tracked {
            y: 0.0,
            v: 0.0,
            score: 1.0,
            gains: g.filter,
        };
        for k in 0..200 {
            t = track_velocity(&mut s, &a, v * k as f64 * 1e-3);
            if k == 0 {
                assert_eq!(t.score, 0.0, "no score before the filter is primed");
            }
        }
        assert!((t.y - v * 0.199).abs() < 1e-9, "{}", t.y);
        assert!((t.v - v).abs() < 1e-6, "{}", t.v);
    }

    /// Inside the reach θ is the inverse of A7 and θ̇ = ẏ / (∂y/∂θ) (A11);
    /// beyond it y is clamped and the velocities are 0.
    #[test]
    fn linkage_pose_inverts_a7_and_clamps_beyond_the_reach() {
        let (prm, _, _) = setup();
        let est = Estimator::new(prm).unwrap();
        let l = &prm.linkage;
        let reach = Reach {
            y_lo: est.y_lo,
            y_hi: est.y_hi,
            angles: &est.angles,
        };
        let last = est.output();
        let t = Tracked {
            y: 4e-3,
            v: 0.05,
            score: 0.0,
            gains: (0.5, 0.1),
        };
        let k = linkage_pose(l, &reach, &last, &t);
        let theta = l.theta_of_y(4e-3).unwrap();
        assert!(!k.clamped);
        assert!((k.pose.theta - theta).abs() < 1e-12, "{}", k.pose.theta);
        assert!((l.y_of_theta(k.pose.theta) - 4e-3).abs() < 1e-12);
        assert!((k.theta_dot - 0.05 / l.dy_dtheta(theta)).abs() < 1e-9);
        let beyond = Tracked {
            y: est.y_hi + 1e-3,
            v: 0.05,
            score: 0.0,
            gains: (0.5, 0.1),
        };
        let k = linkage_pose(l, &reach, &last, &beyond);
        assert!(k.clamped && k.y == est.y_hi && k.y_dot == 0.0 && k.theta_dot == 0.0);
        assert_eq!(k.pose.theta, THETA_MARGIN);
    }

    /// At rest with no pressure difference and no gravity the observer sees
    /// no force, and F_e_sigma is at least the model part σ_model.
    #[test]
    fn contact_force_is_zero_at_rest() {
        let (prm, _, g) = setup();
        let est = Estimator::new(prm).unwrap();
        let mut s = *est.state();
        let i = input(101_325.0, 101_325.0, false, false);
        let a = accepted(&i, &g);
        let reach = Reach {
            y_lo: est.y_lo,
            y_hi: est.y_hi,
            angles: &est.angles,
        };
        let rest = Tracked {
            y: 0.0,
            v: 0.0,
            score: 0.0,
            gains: (0.5, 0.1),
        };
        let k = linkage_pose(&prm.linkage, &reach, &s.last, &rest);
        for _ in 0..50 {
            let f = contact_force(&mut s, &prm, &a, &k, &rest);
            assert!(f.F_e.abs() < 1e-12 && !f.at_stop, "{}", f.F_e);
            assert!(f.F_e_sigma >= prm.observer.sigma_model);
        }
    }

    /// S8: while the fingers open, the detector is given F_e less
    /// c_v (|ẏ| − v_rest), so the 1.0–1.3 N overshoot at the turn of a swing
    /// open at 0.2 m/s (1.1 N of speed error) raises no contact, while a
    /// hand's 3 N push does; closing (a grasp) and a still slider are given
    /// F_e as it is.
    #[test]
    fn contact_evidence_discounts_the_speed_error_only_while_opening() {
        let (prm, mut s, g) = setup();
        let (c_v, v_rest) = (prm.stop.sigma_speed, prm.stop.v_rest);
        assert_eq!(contact_evidence(1.3, 0.15, c_v, v_rest), 1.3);
        assert_eq!(contact_evidence(1.3, 0.0, c_v, v_rest), 1.3);
        // Opening within the velocity noise: still.
        assert_eq!(contact_evidence(1.3, -0.9 * v_rest, c_v, v_rest), 1.3);
        assert!((contact_evidence(1.3, -0.2, c_v, v_rest) - (1.3 - (0.2 - v_rest) * c_v)).abs() < 1e-12);
        let i = input(101_325.0, 101_325.0, false, false);
        let a = accepted(&i, &g);
        let n = (prm.detect.debounce / 1e-3).ceil() as usize + 5;
        let force = |f_e: f64, y_dot: f64| Force {
            F_e: f_e,
            F_e_sigma: 0.1,
            at_stop: false,
            evidence: contact_evidence(f_e, y_dot, c_v, v_rest),
        };
        for _ in 0..n {
            detect_contact(&mut s, &prm, &a, 0.04, &force(1.3, -0.2));
        }
        assert!(!s.contact.contact, "an overshoot in a fast swing open raised contact");
        for _ in 0..n {
            detect_contact(&mut s, &prm, &a, 0.04, &force(3.0, -0.2));
        }
        assert!(s.contact.contact, "a 3 N push opening the fingers was not a contact");
    }

    /// A force above μ_cd for longer than the debounce is a contact, and its
    /// onset starts the stiffness fit; `publish` keeps the output as the last
    /// valid one.
    #[test]
    fn detect_contact_and_publish() {
        let (prm, mut s, g) = setup();
        let i = input(101_325.0, 101_325.0, true, false);
        let a = accepted(&i, &g);
        let f = Force {
            F_e: 2.0 * prm.detect.mu_cd,
            F_e_sigma: 0.1,
            at_stop: false,
            evidence: 2.0 * prm.detect.mu_cd,
        };
        let n = (prm.detect.debounce / 1e-3).ceil() as usize + 2;
        for _ in 0..n {
            detect_contact(&mut s, &prm, &a, 0.04, &f);
        }
        assert!(s.contact.contact);
        let k = Kinematics {
            y: 1e-3,
            pose: prm.linkage.point(1.0),
            clamped: false,
            y_dot: 0.0,
            theta_dot: 0.0,
        };
        s.skipped = 2e-3;
        let out = publish(&mut s, &k, &f, 0.04);
        assert!(out.contact && out.F_e == f.F_e && out.theta == 1.0);
        assert_eq!(s.last, out);
        assert!(s.initialized && s.skipped == 0.0);
    }
}
