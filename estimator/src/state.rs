//! What flows through the estimator: a sample in ([`Input`]), what it knows
//! after it ([`Output`]), and its whole mutable state ([`EstimatorState`]).
use crate::detection::{ContactDetector, StiffnessEstimator};
use crate::faults::SensorMonitor;
use crate::filter::TrackingFilter;
use crate::gas::ThermalState;
use crate::observer::{InnovationMonitor, MomentumObserver};
use crate::passive::PassiveMonitor;
use crate::stop::StopMonitor;
use crate::tube::TubeState;
use crate::{c, Real};
use serde::{Deserialize, Serialize};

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
    /// estimator fed by the same sensors would see (compare [`Params::cast`](crate::params::Params::cast)).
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

/// The whole mutable state: a plain value, copied and serialised by the FMU.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct EstimatorState<T> {
    /// A valid sample has been processed.
    pub initialized: bool,
    /// P0,2 has been taken from a sample (`tare_at_init` or [`Estimator::tare`](crate::step::Estimator::tare)).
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
    /// Pressure drop of the tube to the active chamber ([`crate::tube`]).
    pub tube: TubeState<T>,
    /// Sensor supervision (advances on rejected samples too).
    pub monitor: SensorMonitor<T>,
    /// Time of the samples rejected since the last processed one, s (counted
    /// with the supervision on only).
    pub skipped: T,
    /// Output of the last valid sample.
    pub last: Output<T>,
}
