//! # toy-fmu: the smallest FMU crate of the workspace
//!
//! An integrator, x' = gain·u, exported as an FMI 2.0 and an FMI 3.0
//! Co-Simulation FMU from one library. It exists to show what wiring a new
//! model takes: this file and the `[package.metadata.fmu]` table in
//! `Cargo.toml`, and nothing in `build/`. `fmu-build --package toy-fmu`
//! finds the crate with `cargo metadata` and reads the model descriptions and
//! documentation from the library's metadata symbol.
//!
//! The step is exact for an input held over the step (the importer's
//! zero-order hold): x(t + h) = x(t) + gain·u·h.
//!
//! It also shows two declarations of the `Model` trait that the layer
//! reads: the model asks to end the simulation once x reaches `x_max`
//! (`wants_to_terminate`), and it declares that its states cannot be
//! serialized (`CAPABILITIES`), so both model descriptions say
//! `canSerializeFMUstate="false"` and the serialize functions refuse.
use fmi2::variables::units;
use fmi2::{
    Capabilities, DefaultExperiment, Fmi2Error, Fmi2Result, InstantiateContext, Log, Model, ModelInfo, Variability,
    Variable,
};
use serde::{Deserialize, Serialize};

#[derive(Clone, Serialize, Deserialize)]
pub struct Toy {
    /// Input, m/s.
    u: f64,
    /// Gain, 1 (x has the unit of u·s).
    gain: f64,
    /// Start value of x, m.
    x0: f64,
    /// State and output, m.
    x: f64,
    /// The model asks to stop once x reaches it, m.
    x_max: f64,
}

type V = Variable<Toy>;

static VARIABLES: &[V] = &[
    V::real_input("u", 0, |m| m.u, |m, v| m.u = v)
        .unit("m/s")
        .describe("Rate the output integrates"),
    V::real_param("gain", 1, Variability::Tunable, |m| m.gain, |m, v| m.gain = v)
        .min(0.0)
        .max(100.0)
        .describe("Gain of the integrator"),
    V::real_param("x0", 2, Variability::Fixed, |m| m.x0, |m, v| m.x0 = v)
        .unit("m")
        .describe("Output at the start time"),
    V::real_output("x", 3, |m| m.x)
        .unit("m")
        .describe("The integral of gain*u from the start time"),
    V::real_param("x_max", 4, Variability::Fixed, |m| m.x_max, |m, v| m.x_max = v)
        .unit("m")
        .describe("The model asks the importer to stop once x reaches it"),
];

impl Model for Toy {
    const INFO: ModelInfo = ModelInfo {
        model_name: "Toy",
        model_identifier: "Toy",
        description: "An integrator x' = gain*u: the example FMU crate",
        documentation: "Integrates gain*u over each step with the input held (exact for a \
zero-order-hold input), starting from x0.\n\nAn example of an FMU crate wired only by its \
[package.metadata.fmu] table; it is not shipped.",
        references: &[],
        author: "mechanoreception project",
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: concat!("toy-fmu ", env!("CARGO_PKG_VERSION"), " (Rust fmi2 layer)"),
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 1e-2,
            tolerance: None,
        },
        log_categories: &[],
        units: units::STANDARD,
    };

    const CAPABILITIES: Capabilities = Capabilities {
        serialize_fmu_state: false,
        ..Capabilities::ALL
    };

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(Toy {
            u: 0.0,
            gain: 1.0,
            x0: 0.0,
            x: 0.0,
            x_max: 1e3,
        })
    }

    fn exit_initialization(&mut self, _start_time: f64, _log: &Log) -> Fmi2Result<()> {
        if !self.x0.is_finite() {
            return Err(Fmi2Error::error(format!("x0 = {} m must be finite", self.x0)));
        }
        self.x = self.x0;
        Ok(())
    }

    fn do_step(&mut self, _t_end: f64, h: f64, _log: &Log) -> Fmi2Result<()> {
        self.x += self.gain * self.u * h;
        Ok(())
    }

    fn wants_to_terminate(&self) -> bool {
        self.x >= self.x_max
    }
}

fmi2::export_fmu!(Toy);
fmi3::export_fmu3!(Toy);
fmu_metadata::export_metadata!(fmi3::package_metadata::<Toy>);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_valid_and_the_descriptions_are_written() {
        let xml2 = fmi2::xml::model_description::<Toy>().unwrap();
        assert!(xml2.contains("modelIdentifier=\"Toy\""), "{xml2}");
        // The declared capabilities, in each standard's spelling.
        assert!(xml2.contains("canSerializeFMUstate=\"false\""), "{xml2}");
        assert!(xml2.contains("canGetAndSetFMUstate=\"true\""), "{xml2}");
        let xml3 = fmi3::xml::model_description::<Toy>().unwrap();
        assert!(xml3.contains("fmiVersion=\"3.0\""), "{xml3}");
        assert!(xml3.contains("canSerializeFMUState=\"false\""), "{xml3}");
        assert!(xml3.contains("canGetAndSetFMUState=\"true\""), "{xml3}");
    }
}
