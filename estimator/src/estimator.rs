//! The estimator as one module, as before its split: parameters
//! ([`crate::params`]), validation ([`crate::validation`]), state
//! ([`crate::state`]), the step ([`crate::step`]) and the error
//! ([`crate::error`]) are re-exported here so that existing paths
//! (`estimator::estimator::SpringKind`, ...) keep working.
pub use crate::error::{FieldPath, Name, ParamError};
pub use crate::params::{
    spring_code, spring_kind, Actuator, Calib, ObserverParams, ParamKind, ParamSpec, ParamValue,
    Params, SpringKind, Variability, MAX_P1_OFFSET, SPECS,
};
pub use crate::state::{EstimatorState, Input, Output};
pub use crate::step::{Estimator, THETA_MARGIN, Y_FLOOR, Y_PRIOR};
pub use crate::validation::STROKE_CHECK;
