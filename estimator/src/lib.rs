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

/// Weight of a new sample in a first-order low-pass of time constant `tau`
/// over `dt`, x̄ ← x̄ + w (x − x̄) with w = 1 − exp(−dt/τ): the exact
/// discretisation for an input held over the interval. Through expm1, since
/// at dt ≪ τ 1 − exp(−dt/τ) cancels all but a few digits in f32 (dt/τ =
/// 1/500 for the 0.5 s noise level at 1 kHz).
#[inline(always)]
pub fn lowpass_weight<T: Real>(dt: T, tau: T) -> T {
    -(-(dt / tau)).exp_m1()
}

#[cfg(test)]
mod tests {
    use super::lowpass_weight;

    /// At dt/τ = 1/500 (1 kHz against the 0.5 s noise level) in f32 the weight
    /// keeps its digits against the series 1 − e^(−x) = x − x²/2 + x³/6 − …,
    /// where the plain 1 − exp(−x) loses them; at dt = τ it is 1 − 1/e.
    #[test]
    fn lowpass_weight_keeps_its_digits_where_one_minus_exp_cancels() {
        let x = 1.0f64 / 500.0;
        let series = x - x * x / 2.0 + x * x * x / 6.0;
        let rel = |w: f32| ((w as f64) - series).abs() / series;
        assert!(rel(lowpass_weight(1e-3f32, 0.5f32)) < 1e-6);
        assert!(rel(1.0f32 - (-(1e-3f32 / 0.5f32)).exp()) > 1e-6);
        assert!((lowpass_weight(0.25f64, 0.25) - (1.0 - (-1.0f64).exp())).abs() < 1e-15);
    }
}
