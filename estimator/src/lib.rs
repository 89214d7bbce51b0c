//! # mechanoreception-estimator
//!
//! Pressure-only mechanoreception for a pneumatic soft gripper driven by an
//! antagonistic pair of bellows (paper: "Mechanoreception for Soft Robots via
//! Intuitive Body Cues"; the model is described in `docs/model.md`, the
//! corrections to its equations in `docs/corrections.md`, cited as "ERRATA n").
//!
//! From the pressure of the active chamber (P1), of the sealed passive chamber
//! (P2) and the two valve states the [`Estimator`] recovers the actuator
//! displacement `y`, the finger angle `theta`, the fingertip position `x_f`, the
//! external contact force `F_e` and the contact events.
//!
//! The crate is `no_std`, never allocates and is generic over the scalar
//! ([`Real`]): f64 in the FMU, f32 on a microcontroller.
//!
//! Modules are named after the physics they hold:
//! - [`bellows`]: stiffness and force of one bellows and of the antagonistic pair (Eq. 5–16);
//! - [`gas`]: Boyle's law on the sealed chamber (Eq. 17–22) and the thermal correction;
//! - [`kinematics`]: the 6-bar linkage, y ↔ θ ↔ x_f (Eq. A1–A11);
//! - [`dynamics`]: J(θ), M, C, g, the bellows restoring force (Eq. 23–26, A12–A29);
//! - [`filter`]: the velocity filter that gives ẏ;
//! - [`observer`]: the momentum observer (Eq. 27–34);
//! - [`detection`]: contact, contact loss, object stiffness, contour;
//! - [`passive`]: the second displacement measurement when both valves are closed;
//! - [`stop`]: the slider's end stops, whose force is not an object's;
//! - [`faults`]: sensor supervision over time: stuck sensor, dropout, spike, offset step;
//! - [`calibration`]: least-squares fits of S, P0, k_a, the odd polynomial and τ_th;
//! - [`schema`]: every parameter declared once ([`for_each_param!`]);
//! - [`params`]: the parameter types and what the schema generates for them;
//! - [`validation`]: the schema's bounds, the rules between parameters, the state check;
//! - [`state`]: [`Input`], [`Output`] and the [`EstimatorState`];
//! - [`step`]: the validated [`Estimator`] and its `step`, a pipeline of named stages;
//! - [`error`]: [`ParamError`];
//! - [`estimator`]: all of the above under the module's old name.
//!
//! Units are SI throughout: Pa, m, N, rad, s, kg.
#![cfg_attr(not(any(feature = "std", test)), no_std)]
#![forbid(unsafe_code)]

pub mod bellows;
pub mod calibration;
pub mod detection;
pub mod dynamics;
pub mod error;
pub mod estimator;
pub mod faults;
pub mod filter;
pub mod gas;
pub mod kinematics;
pub mod observer;
pub mod params;
pub mod passive;
pub mod schema;
pub mod state;
pub mod step;
pub mod stop;
pub mod tube;
pub mod validation;
#[cfg(any(test, feature = "testing"))]
#[doc(hidden)]
pub mod testing;

pub use estimator::{Estimator, EstimatorState, Input, Output, ParamError, Params};

/// The scalar the estimator is written in: f32 or f64.
///
/// `nalgebra::RealField` brings the transcendental functions through libm in
/// `no_std`, so the same code runs on a PC and on a Cortex-M4F.
pub trait Real: nalgebra::RealField + Copy + Default {}
impl<T: nalgebra::RealField + Copy + Default> Real for T {}

/// Converts an f64 constant into the working scalar.
#[inline(always)]
pub fn c<T: Real>(x: f64) -> T {
    nalgebra::convert::<f64, T>(x)
}
