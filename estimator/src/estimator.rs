//! The estimator: parameters, validation, and the per-sample `step`.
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
//! 8. contact, contact loss and stiffness ([`crate::detection`]).
use crate::bellows::Bellows;
use crate::detection::{ContactDetector, ContactEvent, DetectParams, StiffnessEstimator};
use crate::dynamics::SpringModel;
use crate::faults::{ChannelLimits, FaultParams, SensorMonitor, JUMP_SIGMAS};
use crate::filter::TrackingFilter;
use crate::gas::ThermalState;
use crate::kinematics::{FixedAngles, Linkage};
use crate::observer::{self, AdaptiveGains, InnovationMonitor, MomentumObserver};
use crate::stop::{StopMonitor, StopParams};
use crate::passive::{PassiveMonitor, PassiveParams, PassiveSample};
use crate::{c, Real};
use core::fmt;
use serde::{Deserialize, Serialize};

/// Half-stroke the linkage must reach for a parameter set to be accepted, m.
///
/// The paper's antagonistic pair works in |y| < 16.1 mm (ERRATA 1) and its
/// stiffness is linear over the inner ±8 mm (ERRATA 4); the gripper of Fig. 17
/// is driven to y = 6 mm and beyond. 10 mm is a stroke every usable gripper reaches.
pub const STROKE_CHECK: f64 = 0.010;

/// Largest |calib.P1_offset| accepted, Pa: ten times the zero error of the
/// sensors this gripper uses (XGZP6847-class, ±600 Pa); more is a wrong unit
/// or a broken sensor, not an offset.
pub const MAX_P1_OFFSET: f64 = 20e3;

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

/// Which restoring-force law the observer uses (`calib.spring_model`: 0, 1, 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpringKind {
    /// 0: the paper's linear k_a y.
    Linear,
    /// 1: the analytic F_a(y) from the bellows geometry.
    Analytic,
    /// 2: the calibrated odd polynomial k1 y + k3 y³ + k5 y⁵.
    OddPolynomial,
}

/// Calibration constants (`calib.*`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[allow(non_snake_case)]
pub struct Calib<T> {
    /// Effective length of the passive chamber S2 = N h0 + S_inactive, m (Eq. 22).
    pub S: T,
    /// Rest pressure of the passive chamber P0,2 (absolute), Pa.
    pub P0: T,
    /// Take P0 from the first valid P2 sample (a known rest at start-up).
    pub tare_at_init: bool,
    /// Thermal time constant of the sealed chamber, s; 0 = isothermal (Eq. 22).
    pub tau_th: T,
    /// Effective length of the active chamber S1, m (passive-mode second measurement).
    pub S1: T,
    /// Restoring-force law used by the observer.
    pub spring_model: SpringKind,
    /// Linear antagonistic stiffness k_a, N/m (paper: 2.3167 N/mm).
    pub k_a: T,
    /// Odd polynomial coefficient of y, N/m.
    pub k1: T,
    /// Odd polynomial coefficient of y³, N/m³.
    pub k3: T,
    /// Odd polynomial coefficient of y⁵, N/m⁵.
    pub k5: T,
    /// Zero offset of the P1 sensor, Pa: what it reads above the true
    /// pressure. Subtracted from every P1 sample before anything else.
    ///
    /// Why: F_a = A_eff (P1 − P2) (Eq. 25) turns a P1 offset into a constant
    /// force that the observer reports as contact force (about 0.1 N per
    /// kPa on the paper's gripper), a bias of a held grasp. P1 has a known
    /// zero, atmospheric pressure with the active chamber vented, which the
    /// force experiment records (`mechano calibrate --force`). P2's offset
    /// has no such zero (the chamber is sealed) and is left alone: the tare
    /// of P0 absorbs it for y.
    pub P1_offset: T,
}

/// Actuator constants (`actuator.*`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[allow(non_snake_case)]
pub struct Actuator<T> {
    /// Effective piston area at y = 0, m²: F_a = A_eff(y) (P1 − P2) (Eq. 25;
    /// paper: π d²/4).
    pub A_eff: T,
    /// Change of the effective area with extension, m²/m:
    /// A_eff(y) = A_eff + dA_eff_dy · y at the estimated y.
    ///
    /// Why: a bellows' effective area is that of its mean convolution
    /// diameter, and the convolutions change shape as the bellows extends or
    /// compresses, so the area is not quite constant over the stroke (on a
    /// rolling or convoluted bellows typically a fraction of a percent per
    /// millimetre). The paper treats it as constant; 0, the default, is that.
    /// `mechano calibrate --area` fits the slope where the data shows one.
    pub dA_eff_dy: T,
}

/// Observer constants (`observer.*`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[allow(non_snake_case)]
pub struct ObserverParams<T> {
    /// Momentum-observer gain K_O, 1/s (Eq. 30–32).
    pub K_O: T,
    /// Nominal sample period, s. `step` uses each sample's own `Input::dt`; this is
    /// the period the FMU sub-steps at.
    pub dt: T,
    /// Bandwidth of the velocity filter ω_v, rad/s ([`crate::filter`]).
    pub omega_v: T,
    /// Highest bandwidth of the velocity filter during a transient, rad/s
    /// ([`crate::observer`]); at most ω_v keeps it fixed.
    pub omega_max: T,
    /// Highest gain the observer uses during a transient, 1/s
    /// ([`crate::observer`]); at most K_O keeps the gain fixed at K_O.
    pub K_max: T,
    /// Transient threshold n: the mean innovation must leave n of its
    /// standard deviations before the gain rises ([`crate::observer`]).
    pub n_sigma: T,
    /// Model part σ_model of the F_e uncertainty `F_e_sigma`, N.
    pub sigma_model: T,
}

/// Every estimator parameter, grouped as the FMU names them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params<T> {
    /// Atmospheric pressure, Pa (added to gauge readings, ERRATA 5).
    pub p_atm: T,
    /// Inputs are gauge pressures (true) or absolute (false).
    pub gauge_inputs: bool,
    /// Lowest plausible absolute pressure from the sensor, Pa.
    pub p_min: T,
    /// Highest plausible absolute pressure from the sensor, Pa.
    pub p_max: T,
    pub bellows: Bellows<T>,
    pub calib: Calib<T>,
    pub actuator: Actuator<T>,
    pub linkage: Linkage<T>,
    pub observer: ObserverParams<T>,
    pub detect: DetectParams<T>,
    pub passive: PassiveParams<T>,
    /// Stroke limits of the slider ([`crate::stop`]).
    pub stop: StopParams<T>,
    /// Sensor supervision over time (stuck, spike, offset step); all off by default.
    pub faults: FaultParams<T>,
}

impl Default for Params<f64> {
    /// The paper's gripper where the paper gives numbers, documented choices elsewhere:
    ///
    /// - bellows of Table 1, A_eff = π d²/4 = 4.909 cm² (Eq. 25 text);
    /// - S = 58.658 mm (Fig. 11 calibration, in m: ERRATA 5), S1 = S (the two
    ///   chambers are the same bellows; calibrate S1 separately if the tubing differs);
    /// - P0 = 101 325 Pa, taken again from the first sample (`tare_at_init`);
    /// - k_a = 2316.7 N/m (measured, Fig. 10b), linear spring model as in Eq. 24;
    /// - τ_th = 0: the paper's isothermal Eq. 22 (set it to the chamber's thermal
    ///   time constant to correct fast strokes, ERRATA 6);
    /// - XGZP6847 range −100…+300 kPa gauge: 1.325…401.325 kPa absolute at
    ///   standard atmosphere;
    /// - K_O = 100 1/s: a 10 ms force time constant (Eq. 32). The inflation
    ///   valve raises a grip force at up to ~100 N/s, which a 20 ms observer
    ///   (K_O = 50) trails by more than 1 N (co-simulated against the plant,
    ///   Fig. 13 scenario: max error 1.41 N at 50, 0.92 N at 100); the price is
    ///   about twice the force noise; K_O T = 0.1;
    /// - transients (`observer.K_max`, `n_sigma`, `omega_max`, [`crate::observer`]):
    ///   the gain rises to K_max = 500 1/s when the mean innovation leaves 3 of its
    ///   standard deviations. Measured on the demo's recorded runs against the
    ///   fixed K_O = 100: Fig. 13 spring p99 error 0.66 → 0.59 N, std 0.186 →
    ///   0.172 N; grasp cycles max 1.05 → 1.00 N. Scheduling the velocity
    ///   filter's bandwidth too (ω up to 1200 rad/s) made the spring's onset
    ///   overshoot to 6.2 N, so `omega_max` defaults to ω_v (off);
    /// - ω_v = 400 rad/s: the default linkage's small-signal modes
    ///   √(k_a (∂y/∂θ)²/M) span 25–90 rad/s over |y| ≤ 10 mm, and the type-2
    ///   loop follows 90 rad/s within 5 %; ẏ lags 4.6 ms on accelerations, ŷ
    ///   not at all on ramps; σ_ŷ = 0.65 σ_y and σ_ẏ = 124 σ_y per second
    ///   ([`crate::filter`]); for 50 Pa of sensor noise at rest that is
    ///   σ_y = 19 µm and σ_F = 31 mN (16 mN at K_O = 50), mostly from the momentum term
    ///   (measured in `tests/noise.rs`; ω_v = 100 rad/s would give less noise
    ///   but a 20 % tracking error at the linkage's modes).
    fn default() -> Self {
        let bellows = Bellows::default();
        let s = 0.058658;
        Params {
            p_atm: 101_325.0,
            gauge_inputs: false,
            p_min: 1_325.0,
            p_max: 401_325.0,
            bellows,
            calib: Calib {
                S: s,
                P0: 101_325.0,
                tare_at_init: true,
                tau_th: 0.0,
                S1: s,
                spring_model: SpringKind::Linear,
                k_a: 2316.7,
                k1: 2316.7,
                k3: 0.0,
                k5: 0.0,
                P1_offset: 0.0,
            },
            actuator: Actuator {
                A_eff: core::f64::consts::PI * bellows.d * bellows.d / 4.0,
                dA_eff_dy: 0.0,
            },
            linkage: Linkage::default(),
            observer: ObserverParams {
                K_O: 100.0,
                dt: 1e-3,
                omega_v: 400.0,
                omega_max: 400.0,
                K_max: 500.0,
                n_sigma: 3.0,
                sigma_model: 0.05,
            },
            detect: DetectParams::default(),
            passive: PassiveParams::default(),
            stop: StopParams::default(),
            faults: FaultParams::default(),
        }
    }
}

impl Params<f64> {
    /// The same parameters in another scalar (f32 for a microcontroller).
    pub fn cast<T: Real>(&self) -> Params<T> {
        let k = &self.calib;
        Params {
            p_atm: c(self.p_atm),
            gauge_inputs: self.gauge_inputs,
            p_min: c(self.p_min),
            p_max: c(self.p_max),
            bellows: self.bellows.cast(),
            calib: Calib {
                S: c(k.S),
                P0: c(k.P0),
                tare_at_init: k.tare_at_init,
                tau_th: c(k.tau_th),
                S1: c(k.S1),
                spring_model: k.spring_model,
                k_a: c(k.k_a),
                k1: c(k.k1),
                k3: c(k.k3),
                k5: c(k.k5),
                P1_offset: c(k.P1_offset),
            },
            actuator: Actuator {
                A_eff: c(self.actuator.A_eff),
                dA_eff_dy: c(self.actuator.dA_eff_dy),
            },
            linkage: self.linkage.cast(),
            observer: ObserverParams {
                K_O: c(self.observer.K_O),
                dt: c(self.observer.dt),
                omega_v: c(self.observer.omega_v),
                omega_max: c(self.observer.omega_max),
                K_max: c(self.observer.K_max),
                n_sigma: c(self.observer.n_sigma),
                sigma_model: c(self.observer.sigma_model),
            },
            detect: self.detect.cast(),
            passive: self.passive.cast(),
            stop: self.stop.cast(),
            faults: self.faults.cast(),
        }
    }
}

impl<T: Real> Params<T> {
    /// The restoring-force law selected by `calib.spring_model`.
    pub fn spring(&self) -> SpringModel<T> {
        match self.calib.spring_model {
            SpringKind::Linear => SpringModel::Linear {
                k_a: self.calib.k_a,
            },
            SpringKind::Analytic => SpringModel::Analytic(self.bellows),
            SpringKind::OddPolynomial => SpringModel::OddPolynomial {
                k1: self.calib.k1,
                k3: self.calib.k3,
                k5: self.calib.k5,
            },
        }
    }
}

/// One sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct Input<T> {
    /// Active-chamber pressure, Pa (absolute, or gauge if `gauge_inputs`).
    pub p1: T,
    /// Passive-chamber pressure, Pa (absolute, or gauge if `gauge_inputs`).
    pub p2: T,
    /// Inflation valve open.
    pub valve_inflate: bool,
    /// Exhaust valve open.
    pub valve_exhaust: bool,
    /// −Ŷ_G·Z_U: 1 when the gripper points down, 0 horizontal (A23).
    pub gravity_dir: T,
    /// Time since the previous sample, s.
    pub dt: T,
}

impl Input<f64> {
    /// The same sample in another scalar, rounded to nearest: what an f32
    /// estimator fed by the same sensors would see (compare [`Params::cast`]).
    pub fn cast<T: Real>(&self) -> Input<T> {
        Input {
            p1: c(self.p1),
            p2: c(self.p2),
            valve_inflate: self.valve_inflate,
            valve_exhaust: self.valve_exhaust,
            gravity_dir: c(self.gravity_dir),
            dt: c(self.dt),
        }
    }
}

/// What the estimator knows after a sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[allow(non_snake_case)]
pub struct Output<T> {
    /// Actuator displacement ŷ (filtered, [`crate::filter`]), m; > 0 closes the fingers.
    pub y: T,
    /// Actuator velocity, m/s.
    pub y_dot: T,
    /// Crank angle θ, rad (π/2 at y = 0 for the default linkage).
    pub theta: T,
    /// Right fingertip position x_f, m (the contour trace, Fig. 19).
    pub x_f: T,
    /// Per-finger contact force, N (> 0 pushes the fingers apart, ERRATA 10);
    /// at an end stop without the stop's force ([`crate::stop`]).
    pub F_e: T,
    /// 1-σ uncertainty of F_e, N ([`crate::observer`]).
    pub F_e_sigma: T,
    /// The slider is at (or bouncing on) an end stop ([`crate::stop`]).
    pub at_stop: bool,
    /// Contact established (debounced F_e > μ_cd).
    pub contact: bool,
    /// Contact loss latched (Ḟ_e < μ_cld with the exhaust closed).
    pub contact_lost: bool,
    /// Object stiffness since the contact onset, N/m per finger.
    pub stiffness: T,
    /// The compression since onset reached `detect.min_travel`.
    pub stiffness_valid: bool,
    /// The two passive-mode displacement estimates disagree persistently.
    pub leak_suspected: bool,
    /// This sample was rejected (last valid output repeated), y was beyond the
    /// linkage's reach, or a sensor runs with an offset compensation ([`crate::faults`]).
    pub sensor_fault: bool,
}

/// A parameter the constructor refused, e.g. "linkage.L (0.02 m) must exceed linkage.R (0.03 m)".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    /// Dotted name as the FMU exposes it, e.g. "linkage.L".
    pub name: &'static str,
    /// The offending value, SI.
    pub value: f64,
    /// What it must satisfy, e.g. "must exceed linkage.R".
    pub requirement: &'static str,
    /// A second value the requirement refers to (NaN if none).
    pub other: f64,
    /// SI unit of `value` and `other` ("" if dimensionless).
    pub unit: &'static str,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sep = if self.unit.is_empty() { "" } else { " " };
        write!(
            f,
            "{} ({}{}{}) {}",
            self.name, self.value, sep, self.unit, self.requirement
        )?;
        if !self.other.is_nan() {
            write!(f, " ({}{}{})", self.other, sep, self.unit)?;
        }
        Ok(())
    }
}

impl core::error::Error for ParamError {}

/// The whole mutable state: a plain value, copied and serialised by the FMU.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct EstimatorState<T> {
    /// A valid sample has been processed.
    pub initialized: bool,
    /// P0,2 has been taken from a sample (`tare_at_init` or [`Estimator::tare`]).
    pub tared: bool,
    /// Rest pressure of the passive chamber in use, Pa (absolute).
    pub p0: T,
    /// Thermal state of the passive chamber (ERRATA 6).
    pub thermal: ThermalState<T>,
    /// Velocity filter.
    pub filter: TrackingFilter<T>,
    /// Transient monitor of the velocity filter's innovation, m.
    pub y_innovation: InnovationMonitor<T>,
    /// Momentum observer.
    pub observer: MomentumObserver<T>,
    /// Contact and contact loss.
    pub contact: ContactDetector<T>,
    /// Stiffness fit.
    pub stiffness: StiffnessEstimator<T>,
    /// Passive-mode fusion and leak monitor.
    pub passive: PassiveMonitor<T>,
    /// End-stop state.
    pub stop: StopMonitor<T>,
    /// Sensor supervision (advances on rejected samples too).
    pub monitor: SensorMonitor<T>,
    /// Time of the samples rejected since the last processed one, s (counted
    /// with the supervision on only).
    pub skipped: T,
    /// Output of the last valid sample.
    pub last: Output<T>,
}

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

fn to_f64<T: Real>(x: T) -> f64 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}

fn err<T: Real>(
    name: &'static str,
    x: T,
    unit: &'static str,
    requirement: &'static str,
) -> ParamError {
    ParamError {
        name,
        value: to_f64(x),
        requirement,
        other: f64::NAN,
        unit,
    }
}

fn err2<T: Real>(
    name: &'static str,
    x: T,
    unit: &'static str,
    requirement: &'static str,
    other: T,
) -> ParamError {
    ParamError {
        name,
        value: to_f64(x),
        requirement,
        other: to_f64(other),
        unit,
    }
}

fn finite<T: Real>(name: &'static str, x: T, unit: &'static str) -> Result<(), ParamError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(err(name, x, unit, "must be finite"))
    }
}

fn positive<T: Real>(name: &'static str, x: T, unit: &'static str) -> Result<(), ParamError> {
    finite(name, x, unit)?;
    if x > T::zero() {
        Ok(())
    } else {
        Err(err(name, x, unit, "must be positive"))
    }
}

fn non_negative<T: Real>(name: &'static str, x: T, unit: &'static str) -> Result<(), ParamError> {
    finite(name, x, unit)?;
    if x >= T::zero() {
        Ok(())
    } else {
        Err(err(name, x, unit, "must not be negative"))
    }
}

/// Checks every parameter; the first violation is reported.
fn validate<T: Real>(p: &Params<T>) -> Result<(), ParamError> {
    positive("p_atm", p.p_atm, "Pa")?;
    positive("p_min", p.p_min, "Pa")?;
    positive("p_max", p.p_max, "Pa")?;
    if p.p_max <= p.p_min {
        return Err(err2("p_max", p.p_max, "Pa", "must exceed p_min", p.p_min));
    }

    let b = &p.bellows;
    positive("bellows.d", b.d, "m")?;
    positive("bellows.t", b.t, "m")?;
    positive("bellows.N", b.N, "")?;
    positive("bellows.D0", b.D0, "m")?;
    positive("bellows.h0", b.h0, "m")?;
    positive("bellows.E", b.E, "Pa")?;
    non_negative("bellows.mu", b.mu, "")?;
    if b.mu >= c(0.5) {
        return Err(err("bellows.mu", b.mu, "", "must be below 0.5"));
    }
    if b.D0 <= b.d {
        return Err(err2("bellows.D0", b.D0, "m", "must exceed bellows.d", b.d));
    }
    if b.h0 <= b.t * c(2.0) {
        return Err(err2(
            "bellows.h0",
            b.h0,
            "m",
            "must exceed twice bellows.t",
            b.t,
        ));
    }

    let k = &p.calib;
    positive("calib.S", k.S, "m")?;
    positive("calib.P0", k.P0, "Pa")?;
    non_negative("calib.tau_th", k.tau_th, "s")?;
    positive("calib.S1", k.S1, "m")?;
    positive("calib.k_a", k.k_a, "N/m")?;
    finite("calib.k1", k.k1, "N/m")?;
    finite("calib.k3", k.k3, "N/m3")?;
    finite("calib.k5", k.k5, "N/m5")?;
    if !(k.P1_offset.is_finite() && k.P1_offset.abs() <= c::<T>(MAX_P1_OFFSET)) {
        return Err(err(
            "calib.P1_offset",
            k.P1_offset,
            "Pa",
            "must be a finite zero offset of at most 20 kPa in magnitude",
        ));
    }
    let stroke = c::<T>(STROKE_CHECK);
    match k.spring_model {
        SpringKind::Linear => {}
        SpringKind::Analytic => {
            // Eq. 11 with ERRATA 1: the analytic force is undefined beyond the workable stroke.
            let reach = b.antagonistic_stroke();
            if !reach.is_finite() || reach <= stroke {
                return Err(err2(
                    "bellows.D0",
                    b.D0,
                    "m",
                    "gives an antagonistic half-stroke (Eq. 11, ERRATA 1) under the 10 mm check stroke:",
                    reach,
                ));
            }
        }
        SpringKind::OddPolynomial => {
            positive("calib.k1", k.k1, "N/m")?;
            // The restoring force must keep rising over the stroke: dF/dy > 0 at |y| = 10 mm.
            let y2 = stroke * stroke;
            let slope = k.k1 + c::<T>(3.0) * k.k3 * y2 + c::<T>(5.0) * k.k5 * y2 * y2;
            if !slope.is_finite() || slope <= T::zero() {
                return Err(err(
                    "calib.k3",
                    k.k3,
                    "N/m3",
                    "with calib.k1 and calib.k5 gives a non-positive stiffness dF_s/dy at |y| = 10 mm",
                ));
            }
        }
    }

    positive("actuator.A_eff", p.actuator.A_eff, "m2")?;

    let l = &p.linkage;
    positive("linkage.L", l.L, "m")?;
    positive("linkage.R", l.R, "m")?;
    positive("linkage.l", l.l, "m")?;
    if l.L <= l.R {
        return Err(err2("linkage.L", l.L, "m", "must exceed linkage.R", l.R));
    }
    finite("linkage.y_C", l.y_C, "m")?;
    finite("linkage.theta_0", l.theta_0, "rad")?;
    finite("linkage.beta_0", l.beta_0, "rad")?;
    finite("linkage.x_tip", l.x_tip, "m")?;
    finite("linkage.y_E", l.y_E, "m")?;
    finite("linkage.r_c2", l.r_c2, "m")?;
    finite("linkage.r_c3", l.r_c3, "m")?;
    finite("linkage.r_c4", l.r_c4, "m")?;
    finite("linkage.s", l.s, "m")?;
    finite("linkage.h", l.h, "m")?;
    non_negative("linkage.m1", l.m1, "kg")?;
    non_negative("linkage.m2", l.m2, "kg")?;
    non_negative("linkage.m3", l.m3, "kg")?;
    non_negative("linkage.m4", l.m4, "kg")?;
    non_negative("linkage.m5", l.m5, "kg")?;
    non_negative("linkage.I2", l.I2, "kg m2")?;
    non_negative("linkage.I3", l.I3, "kg m2")?;
    non_negative("linkage.I4", l.I4, "kg m2")?;
    // The whole stroke must be reachable, away from the dead points, with a
    // positive inertia and a fingertip that moves (∂x/∂θ ≠ 0, one sign: Eq. 34 divides by it).
    let margin = c::<T>(THETA_MARGIN);
    let y_hi = l.y_of_theta(margin);
    let y_lo = l.y_of_theta(T::pi() - margin);
    if !y_hi.is_finite() || y_hi < stroke {
        return Err(err2(
            "linkage.y_C",
            l.y_C,
            "m",
            "puts y = +10 mm beyond the linkage's reach; the largest reachable y is",
            y_hi,
        ));
    }
    if !y_lo.is_finite() || y_lo > -stroke {
        return Err(err2(
            "linkage.y_C",
            l.y_C,
            "m",
            "puts y = -10 mm beyond the linkage's reach; the smallest reachable y is",
            y_lo,
        ));
    }
    // A_eff(y) = A_eff + dA_eff_dy · y is linear, so it is positive over the
    // reach [y_lo, y_hi] (where the estimated y is clamped) when it is at
    // the end the slope points away from.
    finite("actuator.dA_eff_dy", p.actuator.dA_eff_dy, "m2/m")?;
    let slope = p.actuator.dA_eff_dy;
    let y_end = if slope < T::zero() { y_hi } else { y_lo };
    if !(p.actuator.A_eff + slope * y_end > T::zero()) {
        return Err(err2(
            "actuator.dA_eff_dy",
            slope,
            "m2/m",
            "with actuator.A_eff makes A_eff(y) = A_eff + dA_eff_dy y non-positive within the linkage's reach; \
             its magnitude must stay under A_eff / |y| at the reach's end:",
            p.actuator.A_eff / y_end.abs(),
        ));
    }
    let mut dx_sign = T::zero();
    for i in 0..=20 {
        let y = stroke * (c::<T>(i as f64 / 10.0) - T::one());
        let theta = match l.theta_of_y(y) {
            Some(th) => th,
            None => {
                return Err(err(
                    "linkage.y_C",
                    l.y_C,
                    "m",
                    "leaves part of |y| <= 10 mm outside the linkage's reach",
                ))
            }
        };
        let m = l.mass(theta);
        if !m.is_finite() || m <= T::zero() {
            return Err(err(
                "linkage.m1",
                l.m1,
                "kg",
                "with the other masses and inertias gives no positive inertia M(θ) (A17)",
            ));
        }
        let dx = l.dx_dtheta(theta);
        if !dx.is_finite() || dx == T::zero() || dx * dx_sign < T::zero() {
            return Err(err(
                "linkage.theta_0",
                l.theta_0,
                "rad",
                "makes ∂x/∂θ vanish within |y| <= 10 mm, so F_e (Eq. 34) is unobservable there",
            ));
        }
        dx_sign = dx;
    }

    let o = &p.observer;
    positive("observer.K_O", o.K_O, "1/s")?;
    positive("observer.dt", o.dt, "s")?;
    positive("observer.omega_v", o.omega_v, "rad/s")?;
    positive("observer.omega_max", o.omega_max, "rad/s")?;
    positive("observer.K_max", o.K_max, "1/s")?;
    positive("observer.n_sigma", o.n_sigma, "")?;
    non_negative("observer.sigma_model", o.sigma_model, "N")?;

    let st = &p.stop;
    finite("stop.y_min", st.y_min, "m")?;
    finite("stop.y_max", st.y_max, "m")?;
    non_negative("stop.band", st.band, "m")?;
    non_negative("stop.hold", st.hold, "s")?;
    if st.y_max - st.band <= T::zero() {
        return Err(err2(
            "stop.y_max",
            st.y_max,
            "m",
            "minus stop.band must be above y = 0 (the rest position would be at the stop)",
            st.band,
        ));
    }
    if st.y_min + st.band >= T::zero() {
        return Err(err2(
            "stop.y_min",
            st.y_min,
            "m",
            "plus stop.band must be below y = 0 (the rest position would be at the stop)",
            st.band,
        ));
    }

    let d = &p.detect;
    positive("detect.mu_cd", d.mu_cd, "N")?;
    non_negative("detect.hysteresis", d.hysteresis, "N")?;
    if d.hysteresis >= d.mu_cd {
        return Err(err2(
            "detect.hysteresis",
            d.hysteresis,
            "N",
            "must be below detect.mu_cd",
            d.mu_cd,
        ));
    }
    non_negative("detect.debounce", d.debounce, "s")?;
    finite("detect.mu_cld", d.mu_cld, "N/s")?;
    if d.mu_cld >= T::zero() {
        return Err(err(
            "detect.mu_cld",
            d.mu_cld,
            "N/s",
            "must be negative (a force drop rate)",
        ));
    }
    non_negative("detect.tau_fdot", d.tau_fdot, "s")?;
    non_negative("detect.loss_arm", d.loss_arm, "s")?;
    positive("detect.min_travel", d.min_travel, "m")?;
    positive("detect.forgetting", d.forgetting, "")?;
    if d.forgetting > T::one() {
        return Err(err(
            "detect.forgetting",
            d.forgetting,
            "",
            "must not exceed 1",
        ));
    }

    let q = &p.passive;
    positive("passive.leak_threshold", q.leak_threshold, "m")?;
    non_negative("passive.leak_time", q.leak_time, "s")?;
    positive("passive.noise_p1", q.noise_p1, "Pa")?;
    positive("passive.noise_p2", q.noise_p2, "Pa")?;
    non_negative("passive.settle_time", q.settle_time, "s")?;

    let f = &p.faults;
    non_negative("faults.stuck_readings", f.stuck_readings, "")?;
    non_negative("faults.max_rate_p1", f.max_rate_p1, "Pa/s")?;
    non_negative("faults.max_rate_p2", f.max_rate_p2, "Pa/s")?;
    non_negative("faults.step_time", f.step_time, "s")?;
    Ok(())
}

/// Checks a state handed to [`Estimator::set_state`]: every number finite, P0 positive.
fn validate_state<T: Real>(s: &EstimatorState<T>) -> Result<(), ParamError> {
    let fields: [(&'static str, T); 43] = [
        ("state.p0", s.p0),
        ("state.thermal.phi", s.thermal.phi),
        ("state.thermal.p_prev", s.thermal.p_prev),
        ("state.filter.y_hat", s.filter.y_hat),
        ("state.filter.v_hat", s.filter.v_hat),
        ("state.observer.r", s.observer.r),
        ("state.observer.p_prev", s.observer.p_prev),
        ("state.observer.beta_prev", s.observer.beta_prev),
        ("state.observer.innovation.mean", s.observer.innovation.mean),
        ("state.observer.innovation.var", s.observer.innovation.var),
        ("state.observer.gain", s.observer.gain),
        ("state.observer.score", s.observer.score),
        ("state.y_innovation.mean", s.y_innovation.mean),
        ("state.y_innovation.var", s.y_innovation.var),
        ("state.stop.since", s.stop.since),
        ("state.stop.resting", s.stop.resting),
        ("state.contact.timer", s.contact.timer),
        ("state.contact.f_dot", s.contact.f_dot),
        ("state.contact.f_prev", s.contact.f_prev),
        ("state.contact.in_contact", s.contact.in_contact),
        ("state.stiffness.x0", s.stiffness.x0),
        ("state.stiffness.f0", s.stiffness.f0),
        ("state.stiffness.theta[0]", s.stiffness.theta[0]),
        ("state.stiffness.theta[1]", s.stiffness.theta[1]),
        ("state.stiffness.p[0]", s.stiffness.p[0]),
        ("state.stiffness.p[1]", s.stiffness.p[1]),
        ("state.stiffness.p[2]", s.stiffness.p[2]),
        ("state.stiffness.travel", s.stiffness.travel),
        ("state.stiffness.k", s.stiffness.k),
        ("state.passive.since_seal", s.passive.since_seal),
        ("state.passive.p1_seal", s.passive.p1_seal),
        ("state.passive.y_seal", s.passive.y_seal),
        ("state.passive.thermal1.phi", s.passive.thermal1.phi),
        ("state.passive.thermal1.p_prev", s.passive.thermal1.p_prev),
        ("state.passive.y1", s.passive.y1),
        ("state.passive.disagree_time", s.passive.disagree_time),
        ("state.last.y", s.last.y),
        ("state.last.y_dot", s.last.y_dot),
        ("state.last.theta", s.last.theta),
        ("state.last.x_f", s.last.x_f),
        ("state.last.F_e", s.last.F_e),
        ("state.last.F_e_sigma", s.last.F_e_sigma),
        ("state.last.stiffness", s.last.stiffness),
    ];
    for (name, x) in fields {
        finite(name, x, "")?;
    }
    non_negative("state.skipped", s.skipped, "s")?;
    for x in s.monitor.p1.numbers() {
        finite("state.monitor.p1", x, "")?;
    }
    for x in s.monitor.p2.numbers() {
        finite("state.monitor.p2", x, "")?;
    }
    positive("state.p0", s.p0, "Pa")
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
            s.observer
                .update_adaptive(momentum, beta, dt, scale, y_score, regular, &gains.observer);
        }
        let F_e = s.stop.object_force(
            observer::contact_force(s.observer.r, dx_dtheta),
            resting,
        );
        let sigma_r = if at_stop && !resting {
            T::zero()
        } else {
            s.observer.sigma_residual() / scale.abs()
        };
        let F_e_sigma = (sigma_r * sigma_r + prm.observer.sigma_model * prm.observer.sigma_model).sqrt();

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
    pub fn set_state(&mut self, state: EstimatorState<T>) -> Result<(), ParamError> {
        validate_state(&state)?;
        self.state = state;
        Ok(())
    }

    /// The output after the last valid sample.
    pub fn output(&self) -> Output<T> {
        self.state.last
    }
}
