//! # fmi2: an FMI 2.0 Co-Simulation export layer
//!
//! One FMI layer for many models, built in the four layers of rust-fmi
//! (`fmi-export`), with only the outermost `unsafe`:
//!
//! 1. [`export_fmu!`]: thin `extern "C"` shims with the FMI names, expanded
//!    *inside the cdylib crate* (a `#[no_mangle]` function in an rlib
//!    dependency is not reliably exported from a cdylib);
//! 2. [`shims`]: pointer-to-slice conversion, NULL checks, C strings, and
//!    panic containment (`catch_unwind`: a panic becomes `fmi2Fatal` plus a
//!    log line, never an unwind into the importer);
//! 3. [`instance::Instance`]: the safe instance. It owns one state struct (no
//!    globals, so any number of instances live in one process), checks the
//!    state machine ([`state`]) and the per-variable set rules, and returns
//!    [`Fmi2Result`];
//! 4. the [`Model`] trait, implemented by the model crate.
//!
//! The model declares its variables once ([`variables::Variable`] table);
//! the model description ([`xml`]), the GUID, the documentation ([`docs`])
//! and the get/set dispatch all come from that table.
//!
//! FMU states ([`fmu_state`], shared with the FMI 3.0 layer) are boxed
//! copies of the instance state that the instance owns; the importer's
//! pointer is only looked up among them, never dereferenced. Serialized
//! ([`serialize`]) they carry magic bytes, a format version, the model's
//! GUID, the payload length and a CRC-32, so foreign or damaged blobs are
//! refused with a message.
//!
//! The standard-neutral core that the FMI 3.0 layer (`fmi3`) sits on as
//! well lives here: [`ffi`] (the shims' pointer checks, panic containment
//! and FMU-state shims, over the `CallTarget` trait both instances
//! implement), [`table`] (the `StateTable` trait both state tables
//! implement), [`run`] (experiment, reset, step and parameter changes on
//! the [`fmu_state::Snapshot`] both instances keep), [`fmu_state`] (the
//! FMU-state calls, `FmuStates`) and the pieces of [`xml`] both model
//! descriptions share.
//!
//! What a model can do ([`Capabilities`]), whether it asks to stop
//! ([`Model::wants_to_terminate`]) and what it ships in `resources/`
//! ([`Model::default_resources`]) are declared by the model; the XML, the
//! instance and the packager read them.
//!
//! ## Using it
//!
//! ```ignore
//! use fmi2::{Variability::*, Variable};
//!
//! #[derive(Clone, serde::Serialize, serde::Deserialize)]
//! pub struct Plant { force: f64, stiffness: f64, y: f64 /* … */ }
//!
//! // A type alias lets the closures infer `&Plant` / `&mut Plant`.
//! type V = Variable<Plant>;
//! static VARS: &[V] = &[
//!     V::real_input("force", 0, |m| m.force, |m, v| m.force = v).unit("N"),
//!     V::real_param("stiffness", 100, Tunable, |m| m.stiffness, |m, v| m.stiffness = v)
//!         .units("N/m", "N/mm").min(0.0).describe("Object stiffness"),
//!     V::real_output("y", 10, |m| m.y).units("m", "mm"),
//! ];
//!
//! impl fmi2::Model for Plant {
//!     const INFO: fmi2::ModelInfo = fmi2::ModelInfo { /* names, units: fmi2::variables::units::STANDARD, … */ };
//!     fn variables() -> &'static [V] { VARS }
//!     fn instantiate(ctx: &fmi2::InstantiateContext) -> Result<Self, String> { /* start values */ }
//!     fn exit_initialization(&mut self, t0: f64, log: &fmi2::Log) -> fmi2::Fmi2Result<()> { /* validate, build */ }
//!     fn do_step(&mut self, t_end: f64, h: f64, log: &fmi2::Log) -> fmi2::Fmi2Result<()> { /* advance */ }
//! }
//!
//! fmi2::export_fmu!(Plant); // in the cdylib crate, once per binary
//! pub fn model_description_xml() -> String { fmi2::xml::model_description::<Plant>().unwrap() }
//! ```
//!
//! Tests drive the exported functions with the recording logger, the
//! instance harness and the conformance suite of the workspace's
//! `conformance` crate (a dev-dependency, not part of this library).

// `!(x >= min)` is used on purpose: NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Every unsafe operation, even inside an `unsafe fn`, sits in its own
// `unsafe` block with the reason it is sound.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod clock;
pub mod docs;
pub mod ffi;
pub mod fmu_state;
pub mod instance;
pub mod logging;
pub mod run;
pub mod serialize;
pub mod shims;
pub mod state;
pub mod status;
pub mod table;
pub mod types;
pub mod variables;
pub mod xml;

pub use libc;
pub use logging::Log;
pub use status::{Fmi2Error, Fmi2Res, Fmi2Result};
pub use variables::{Access, Causality, Dependencies, Initial, Unit, Variability, Variable};

use serde::{de::DeserializeOwned, Serialize};
use std::path::PathBuf;

/// `<DefaultExperiment>`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: Option<f64>,
}

/// Static facts about a model, for the model description and the documentation.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier`: the shared-library name without `lib`/extension.
    pub model_identifier: &'static str,
    /// One-line `description` attribute.
    pub description: &'static str,
    /// What the FMU does, for `documentation/index.html` (plain text;
    /// paragraphs separated by a blank line).
    pub documentation: &'static str,
    /// Literature the model implements (one citation per entry).
    pub references: &'static [&'static str],
    pub author: &'static str,
    pub version: &'static str,
    /// `generationTool`.
    pub generation_tool: &'static str,
    pub default_experiment: DefaultExperiment,
    /// Model-specific log categories (name, description), after the standard ones.
    pub log_categories: &'static [(&'static str, &'static str)],
    /// `UnitDefinitions`: every unit a variable uses must be here.
    pub units: &'static [Unit],
}

/// What a model can do, declared once by the model ([`Model::CAPABILITIES`])
/// and read by the model descriptions of both standards and by the
/// instances, which refuse what the model does not declare. What the layer
/// itself never does (asynchronous steps, input interpolation, directional
/// derivatives, event mode) is not a model's choice and is not here.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// `canHandleVariableCommunicationStepSize`: the model accepts a
    /// different step size at every `DoStep`.
    pub variable_step_size: bool,
    /// `canGetAndSetFMUstate` (FMI 3.0: `canGetAndSetFMUState`): its state
    /// may be copied and restored (the get, set and free functions).
    pub get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate` (`canSerializeFMUState`): a copied state may be
    /// serialized and deserialized.
    pub serialize_fmu_state: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub only_once_per_process: bool,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
}

impl Capabilities {
    /// Everything the layer offers: what a model that is one plain value
    /// (the [`Model`] bounds) can always do.
    pub const ALL: Capabilities = Capabilities {
        variable_step_size: true,
        get_and_set_fmu_state: true,
        serialize_fmu_state: true,
        only_once_per_process: false,
        needs_execution_tool: false,
    };

    /// `Ok` when `declared`, else the refusal of a function the model
    /// description says is not available (`attribute` as written there).
    pub fn require(declared: bool, model_name: &str, attribute: &str) -> Fmi2Result<()> {
        if declared {
            Ok(())
        } else {
            Err(Fmi2Error::error(format!(
                "{model_name} declares {attribute}=\"false\" in its model description"
            )))
        }
    }
}

/// The text of a boolean attribute.
pub fn xml_bool(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

/// What `fmi2Instantiate` tells the model.
#[derive(Clone, Debug, Default)]
pub struct InstantiateContext {
    /// `instanceName`.
    pub instance_name: String,
    /// `fmuResourceLocation` as given (a URI), if any.
    pub resource_uri: Option<String>,
    /// The resources folder when the URI is a `file:` URI.
    pub resource_dir: Option<PathBuf>,
}

/// A model served by this layer.
///
/// The model is one plain value (`Clone` + serde): `fmi2GetFMUstate` clones
/// it, serialization writes it with postcard. It holds parameters, inputs,
/// internal state and outputs; the [`Variable`] table reaches into it with
/// function pointers.
pub trait Model: Clone + Serialize + DeserializeOwned + 'static {
    /// Model name, identifier, units, default experiment, documentation.
    const INFO: ModelInfo;

    /// What the model can do; the default is everything the layer offers.
    const CAPABILITIES: Capabilities = Capabilities::ALL;

    /// The variable table.
    fn variables() -> &'static [Variable<Self>];

    /// Builds a model with its start values (`fmi2Instantiate`, and again at
    /// `fmi2Reset`). `Err` makes `fmi2Instantiate` log the message and return NULL.
    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String>;

    /// `fmi2Instantiate` itself: [`Model::instantiate`] with a log, so the
    /// model can say once how the instance was set up (e.g. that it runs on
    /// built-in constants). `fmi2Reset` and the model description use the
    /// silent `instantiate`. The default logs nothing.
    fn instantiate_logged(ctx: &InstantiateContext, log: &Log) -> Result<Self, String> {
        let _ = log;
        Self::instantiate(ctx)
    }

    /// `fmi2ExitInitializationMode`: validate parameters and build the
    /// computation. `start_time` is the `startTime` of `fmi2SetupExperiment`.
    fn exit_initialization(&mut self, start_time: f64, log: &Log) -> Fmi2Result<()>;

    /// Called after tunable parameters were set in StepComplete, on a copy of
    /// the model: `Err` discards the copy, so the old values stay.
    fn parameters_changed(&mut self, log: &Log) -> Fmi2Result<()> {
        let _ = log;
        Ok(())
    }

    /// `fmi2DoStep` from `t_end - h` to `t_end` (the layer's drift-free time).
    /// `Err(Fmi2Error::Discard)` leaves the instance in StepFailed.
    fn do_step(&mut self, t_end: f64, h: f64, log: &Log) -> Fmi2Result<()>;

    /// Whether the model asks the importer to end the simulation, read after
    /// each step: `fmi2GetBooleanStatus(fmi2Terminated)` and the
    /// `terminateSimulation` output of `fmi3DoStep`. The default never asks.
    fn wants_to_terminate(&self) -> bool {
        false
    }

    /// `fmi2Terminate`.
    fn terminate(&mut self, log: &Log) -> Fmi2Result<()> {
        let _ = log;
        Ok(())
    }

    /// The files the package ships in `resources/` unless the packager is
    /// given others: (path inside `resources/`, contents). The default is
    /// none.
    fn default_resources() -> Vec<(&'static str, Vec<u8>)> {
        Vec::new()
    }

    /// Checks `contents` as `resources/<name>` the way instantiation will
    /// read it, so that the packager refuses a bad file instead of the
    /// user's simulator. The default refuses every name: a model that reads
    /// no resources has none to replace.
    fn check_resource(name: &str, contents: &[u8]) -> Result<(), String> {
        let _ = contents;
        Err(format!(
            "resources/{name} is not a file {} reads",
            Self::INFO.model_identifier
        ))
    }
}

/// The model with its start values and no resources: the source of the
/// start values in the model description, the documentation and the GUID.
pub fn default_model<M: Model>() -> Result<M, String> {
    M::instantiate(&InstantiateContext {
        instance_name: "modelDescription".into(),
        ..Default::default()
    })
}
