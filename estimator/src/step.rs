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
//! 6. the end stops ([`crate::stop`]): at a stop the observer restarts from 0;
//! 7. the momentum observer (Eq. 27–34, ERRATA 9–10), its gain scheduled on
//!    transients ([`crate::observer`]), gives F_e and its 1-σ uncertainty;
use crate::detection::ContactEvent;
use crate::error::{err, ParamError};
use crate::faults::{ChannelLimits, JUMP_SIGMAS};
use crate::gas::ThermalState;
use crate::kinematics::FixedAngles;
use crate::observer::{self, AdaptiveGains};
use crate::params::Params;
use crate::passive::PassiveSample;
use crate::state::{EstimatorState, Input, Output};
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
            observer: AdaptiveGains::new(p.observer.K_O, p.observer.K_max, p.observer.n_sigma, dt),
            fdot: crate::detection::fdot_blend(dt, p.detect.tau_fdot),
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
        let raw1 = self.absolute(input.p1);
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
    #[allow(non_snake_case)]
    pub fn step_checked(&mut self, input: &Input<T>, readings: Option<(T, T)>) -> Output<T> {
        if !Self::timing_ok(input) {
            return self.rejected();
        }
        let supervised = self.params.faults.any();
        let Some((p1, p2)) = readings else {
            if supervised {
                self.state.skipped += input.dt;
            }
            return self.rejected();
        };
        let dt = if supervised {
            input.dt + self.state.skipped
        } else {
            input.dt
        };
        let prm = &self.params;
        let l = &prm.linkage;
        // Every rejection happens above: from here on the sample is accepted
        // and the state is updated in place (copying the whole state in and
        // out cost a sixth of the step). Keep it so: no early return below.
        let s = &mut self.state;

        // Tare and the thermal state of the passive chamber.
        if !s.tared && prm.calib.tare_at_init {
            s.p0 = p2;
            s.tared = true;
        }
        if s.initialized {
            s.thermal.update(p2, dt, prm.calib.tau_th);
        } else {
            s.thermal = ThermalState::at_rest(p2);
        }
        // Eq. 22 with the thermal correction; y = S (1 − P0 φ/P), so ∂y/∂P = S P0 φ/P².
        let y2 = s.thermal.displacement(prm.calib.S, s.p0, p2);
        let dy2_dp2 = prm.calib.S * s.p0 * s.thermal.phi / (p2 * p2);

        let sealed = !input.valve_inflate && !input.valve_exhaust;
        let sample = PassiveSample {
            p1,
            y2,
            dy2_dp2,
            sealed,
            dt,
        };
        let y_meas = s
            .passive
            .update(&sample, prm.calib.S1, prm.calib.tau_th, &prm.passive);

        // A sample that spans rejected samples for longer than the mean
        // innovation's memory (τ_m) says nothing about the noise and is not a
        // transient (crate::observer::MomentumObserver::update_adaptive); a
        // shorter gap, a single spike, is bridged by that memory.
        let regular = s.skipped < c::<T>(observer::TAU_MEAN);
        let gains = if dt == self.nominal.dt {
            self.nominal
        } else {
            PeriodGains::new(prm, dt)
        };
        // Transients (crate::observer): the velocity filter's innovation and the
        // observer's own score of the last sample raise the filter bandwidth
        // towards observer.omega_max and the observer gain towards K_max.
        let y_score = if s.filter.primed && regular {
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
        let (y_f, v_f) = s.filter.update_with_gains(y_meas, dt, ab);

        // θ from A7; beyond the reach the linkage is at a stop: clamp and flag.
        // The pose carries θ's trigonometry for everything below.
        let margin = c::<T>(THETA_MARGIN);
        let (y, pose, clamped) = if y_f > self.y_hi {
            (self.y_hi, l.point(margin), true)
        } else if y_f < self.y_lo {
            (self.y_lo, l.point(T::pi() - margin), true)
        } else {
            match l.point_of_y(&self.angles, y_f) {
                Some(pt) => (y_f, pt, false),
                None => (s.last.y, l.point(s.last.theta), true),
            }
        };
        let theta = pose.theta;
        let (y_dot, theta_dot) = if clamped {
            (T::zero(), T::zero())
        } else {
            (v_f, v_f / pose.dy_dtheta(l))
        };

        // Momentum observer (Eq. 27–34).
        // A_eff(y) at the estimated y (Actuator::dA_eff_dy); with the default
        // slope 0 this is A_eff exactly (A_eff + 0 · y rounds to A_eff).
        let a_eff = prm.actuator.A_eff + prm.actuator.dA_eff_dy * y;
        let f_a = a_eff * (p1 - p2);
        let spring = prm.spring();
        let beta = observer::beta_at(l, &spring, f_a, y, &pose, theta_dot, input.gravity_dir);
        let momentum = pose.mass(l) * theta_dot;
        // At an end stop the stop's force is not the object's (crate::stop).
        let was_at_stop = s.stop.at_stop;
        let at_stop = s.stop.update(y, dt, &prm.stop);
        let resting = s.stop.resting(&prm.stop, dt);
        let dx_dtheta = pose.dx_dtheta(l);
        let scale = c::<T>(observer::CONTACT_FINGERS) * dx_dtheta;
        if (at_stop && !resting) || (was_at_stop && !at_stop) {
            s.observer.clear(momentum, beta);
        } else if clamped {
            s.observer.hold(momentum, beta);
        } else {
            s.observer.update_adaptive(
                momentum,
                beta,
                dt,
                scale,
                y_score,
                regular,
                &gains.observer,
            );
        }
        let F_e = s
            .stop
            .object_force(observer::contact_force(s.observer.r, dx_dtheta), resting);
        let sigma_r = if at_stop && !resting {
            T::zero()
        } else {
            s.observer.sigma_residual() / scale.abs()
        };
        let F_e_sigma =
            (sigma_r * sigma_r + prm.observer.sigma_model * prm.observer.sigma_model).sqrt();

        // Detection.
        let x_f = pose.x_f(l);
        match s.contact.update_blended(
            F_e,
            dt,
            gains.fdot,
            input.valve_exhaust,
            at_stop,
            &prm.detect,
        ) {
            ContactEvent::Onset => s.stiffness.start(x_f, F_e),
            ContactEvent::Release | ContactEvent::Lost => s.stiffness.stop(),
            ContactEvent::None => s.stiffness.update(x_f, F_e, &prm.detect),
        }

        let out = Output {
            y,
            y_dot,
            theta,
            x_f,
            F_e,
            F_e_sigma,
            at_stop,
            contact: s.contact.contact,
            contact_lost: s.contact.contact_lost,
            stiffness: s.stiffness.k,
            stiffness_valid: s.stiffness.valid,
            leak_suspected: s.passive.leak_suspected,
            sensor_fault: clamped || s.monitor.compensating(),
        };
        s.last = out;
        s.initialized = true;
        s.skipped = T::zero();
        out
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
