//! # gripper-plant
//!
//! A simulated pneumatic soft gripper, used as ground truth for the
//! mechanoreception estimator (paper: "Mechanoreception for Soft Robots via
//! Intuitive Body Cues", described in `docs/model.md`; corrections to its
//! equations in `docs/corrections.md`, cited as "ERRATA n").
//!
//! It is deliberately richer than the estimator's model, so that every
//! simplification of the paper shows up as a measurable error:
//! - [`linkage`]: the six-bar linkage from joint positions, the loop closed
//!   by Newton's method, J and gravity from the mass centres (Lagrange);
//! - [`bellows`]: the exact Eq. 5 bellows stiffness integrated (not the
//!   linear k_a y of Eq. 24), the chamber volume and effective area from the
//!   convolution geometry (changing with extension);
//! - [`mechanics`]: viscous, Coulomb and structural friction, end stops;
//! - [`gas`]: both chambers as lumped ideal-gas volumes with mass and energy
//!   balance and heat exchange with walls that have their own heat capacity
//!   (not Boyle's law, ERRATA 6), ISO 6358 valves, dead volumes, tubing
//!   between manifold, sensors and chamber, an optional leak;
//! - [`contact`]: objects with linear, foam (densifying) and near-rigid laws,
//!   Hunt–Crossley damping, off-centre placement and compliant fingers;
//! - [`sensor`]: XGZP6847-class sensors with lag, offset, noise, clipping,
//!   12-bit quantisation and sample-and-hold;
//! - [`plant`]: the equation of motion, the calibration rig of Fig. 9–11,
//!   the external push of Fig. 17, and the Dormand–Prince integration;
//!
//! None of it uses the estimator crate: the plant is an independent
//! formulation, checked against the estimator only in the ideal-limit test
//! (`tests/ideal_limit.rs`), where every mismatch effect is off.
//! - [`params`]: every parameter with its default and source;
//! - [`fmu`]: the FMI 2.0 Co-Simulation wrapper (`GripperPlant.fmu`): the
//!   variable table over the `fmi2` layer, whose [`fmi2::export_fmu!`]
//!   expands the `fmi2*` C symbols here, in the crate built as
//!   `libgripper_plant.so`. Every physics module forbids `unsafe`; only
//!   that expansion has any.
//!
//! Units are SI throughout: Pa, m, N, rad, s, kg, K.

pub mod bellows;
pub mod contact;
pub mod fmu;
pub mod gas;
pub mod linkage;
pub mod mechanics;
pub mod params;
pub mod plant;
pub mod sensor;

pub use params::{PlantError, PlantParams};
pub use plant::{Energy, Plant, PlantInputs, PlantOutputs, PlantState};

pub use fmu::GripperPlant;

fmi2::export_fmu!(GripperPlant);
// The fmi3* symbols of the same model beside the fmi2* ones: one binary
// serves the FMI 2.0 and the FMI 3.0 package.
fmi3::export_fmu3!(GripperPlant);
// What fmu-build packages beside this library (the model descriptions, the
// documentation, the default resources), read from the library itself.
fmu_metadata::export_metadata!(fmi3::package_metadata::<GripperPlant>);

/// `modelDescription.xml` of this FMU (checked in as `plant/modelDescription.xml`).
pub fn model_description_xml() -> String {
    fmi2::xml::model_description::<GripperPlant>()
        .expect("the variable table is validated by the tests")
}

/// `documentation/index.html` of this FMU.
pub fn documentation_html() -> String {
    fmi2::docs::index_html::<GripperPlant>().expect("the default parameters are valid")
}

/// The GUID written in the model description and checked by `fmi2Instantiate`.
pub fn guid() -> String {
    fmi2::xml::guid::<GripperPlant>(&fmi2::default_model::<GripperPlant>().expect("defaults"))
}

/// The FMI 3.0 `modelDescription.xml` of this FMU (the `-fmi3` package),
/// from the same variable table.
pub fn model_description_fmi3_xml() -> String {
    fmi3::xml::model_description::<GripperPlant>().expect("the variable table is validated by the tests")
}

/// The `instantiationToken` of the FMI 3.0 model description.
pub fn instantiation_token() -> String {
    fmi3::token::<GripperPlant>(&fmi2::default_model::<GripperPlant>().expect("defaults"))
}
