//! # Mechanoreception FMU
//!
//! An FMI 2.0 Co-Simulation FMU over the pressure-only mechanoreception
//! estimator (`estimator` crate; paper "Mechanoreception for Soft Robots via
//! Intuitive Body Cues", described in `docs/model.md`; corrections in
//! `docs/corrections.md`).
//!
//! - [`model`]: the model state (parameters, inputs, estimator, clock) and the
//!   fixed-period stepping;
//! - [`variables`]: the variable table, the single source of the model
//!   description and the get/set dispatch;
//! - [`calibration_file`]: the optional `resources/calibration.toml`.
//!
//! The FMI plumbing (C functions, state machine, FMU states, logging) is the
//! `fmi2` crate; [`fmi2::export_fmu!`] expands the `fmi2*` C symbols here, in
//! the crate that is built as `libmechanoreception.so`.
pub mod calibration_file;
pub mod model;
pub mod variables;

pub use model::Mechanoreception;

fmi2::export_fmu!(Mechanoreception);
// The fmi3* symbols of the same model beside the fmi2* ones: one binary
// serves the FMI 2.0 and the FMI 3.0 package.
fmi3::export_fmu3!(Mechanoreception);
// What fmu-build packages beside this library (the model descriptions, the
// documentation, the default resources), read from the library itself.
fmu_metadata::export_metadata!(fmi3::package_metadata::<Mechanoreception>);

/// The estimator's C API (`capi/include/mechanoreception.h`) in the same
/// library, so a C controller and an FMI importer can load one shared object.
/// Naming the crate is what links it: an unused dependency is left out.
pub use capi;

/// `modelDescription.xml` of this FMU (checked in as `fmu/modelDescription.xml`).
pub fn model_description_xml() -> String {
    fmi2::xml::model_description::<Mechanoreception>()
        .expect("the variable table is validated by the tests")
}

/// `documentation/index.html` of this FMU.
pub fn documentation_html() -> String {
    fmi2::docs::index_html::<Mechanoreception>().expect("the default parameters are valid")
}

/// The GUID written in the model description and checked by `fmi2Instantiate`.
pub fn guid() -> String {
    fmi2::xml::guid::<Mechanoreception>(
        &fmi2::default_model::<Mechanoreception>().expect("defaults"),
    )
}

/// The FMI 3.0 `modelDescription.xml` of this FMU (the `-fmi3` package),
/// from the same variable table.
pub fn model_description_fmi3_xml() -> String {
    fmi3::xml::model_description::<Mechanoreception>().expect("the variable table is validated by the tests")
}

/// The `instantiationToken` of the FMI 3.0 model description.
pub fn instantiation_token() -> String {
    fmi3::token::<Mechanoreception>(&fmi2::default_model::<Mechanoreception>().expect("defaults"))
}
