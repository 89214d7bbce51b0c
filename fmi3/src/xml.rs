//! `modelDescription.xml` of FMI 3.0 (FMI 3.0 §2.4), generated from the same
//! variable table and default model as the FMI 2.0 one (`fmi2::xml`).
//!
//! What changes against FMI 2.0:
//! - one element per variable named after its type (`<Float64>`, `<Int32>`,
//!   `<Boolean>`, `<String>`) instead of `<ScalarVariable>` with a child;
//! - an `instantiationToken` instead of the `guid` ([`crate::token`]);
//! - the independent variable `time` is declared, as FMI 3.0 requires exactly
//!   one variable of causality `independent`; it takes the first value
//!   reference above the table's ([`time_vr`]) and reads the instance time;
//! - `<ModelStructure>` lists `<Output>` and `<InitialUnknown>` by value
//!   reference (FMI 2.0 used indices), dependencies too;
//! - the capabilities say what this layer leaves out: no Event Mode, no
//!   intermediate update, no early return, no derivatives.
use fmi2::xml_bool;
use crate::instance::token;
use fmi2::variables::{validate, Causality, Value, Variable};
use fmi2::{default_model, variables::format_real, Model};
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use std::io;
use uuid::Uuid;

/// Namespace of the name-based (v5) instantiation tokens of this layer
/// (the FMI 2.0 GUIDs use another one, so token and GUID always differ).
pub const TOKEN_NAMESPACE: Uuid = Uuid::from_u128(0x3f1b_9d52_7c0e_4e6a_b1d4_58a2_0c9e_7f31);

/// Name of the independent variable FMI 3.0 requires.
pub const TIME_NAME: &str = "time";

/// Value reference of `time`: one above the largest of the table, so it
/// never collides with a model variable.
pub fn time_vr<M: Model>() -> u32 {
    M::variables()
        .iter()
        .map(|v| v.vr)
        .max()
        .map_or(0, |m| m.saturating_add(1))
}

/// The FMI 3.0 element name of a variable's type.
fn element<M>(v: &Variable<M>) -> &'static str {
    crate::instance::type_name(v.var_type())
}

/// Generates the FMI 3.0 `modelDescription.xml`. `Err` if the table is
/// inconsistent (the checks of `fmi2::variables::validate`), if it already
/// has a variable named `time`, or the default model cannot be built.
pub fn model_description<M: Model>() -> Result<String, String> {
    let defaults: M = default_model()?;
    validate(M::variables(), M::INFO.units, &defaults)?;
    if let Some(v) = M::variables()
        .iter()
        .find(|v| v.name == TIME_NAME || v.causality == Causality::Independent)
    {
        return Err(format!(
            "variable '{}' (valueReference {}) clashes with the independent variable '{TIME_NAME}' the FMI 3.0 layer declares",
            v.name, v.vr
        ));
    }
    write_description(&defaults).map_err(|e| format!("writing the model description failed: {e}"))
}

fn write_description<M: Model>(defaults: &M) -> io::Result<String> {
    let info = &M::INFO;
    let vars = M::variables();
    let token = token::<M>(defaults);
    let caps = M::CAPABILITIES;
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    w.create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", "3.0"))
        .with_attribute(("modelName", info.model_name))
        .with_attribute(("instantiationToken", token.as_str()))
        .with_attribute(("description", info.description))
        .with_attribute(("author", info.author))
        .with_attribute(("version", info.version))
        .with_attribute(("generationTool", info.generation_tool))
        .with_attribute(("variableNamingConvention", "structured"))
        .write_inner_content(|w| {
            w.create_element("CoSimulation")
                .with_attribute(("modelIdentifier", info.model_identifier))
                .with_attribute(("needsExecutionTool", xml_bool(caps.needs_execution_tool)))
                .with_attribute(("canBeInstantiatedOnlyOncePerProcess", xml_bool(caps.only_once_per_process)))
                .with_attribute(("canGetAndSetFMUState", xml_bool(caps.get_and_set_fmu_state)))
                .with_attribute(("canSerializeFMUState", xml_bool(caps.serialize_fmu_state)))
                .with_attribute(("providesDirectionalDerivatives", "false"))
                .with_attribute(("providesAdjointDerivatives", "false"))
                .with_attribute(("providesPerElementDependencies", "false"))
                .with_attribute(("canHandleVariableCommunicationStepSize", xml_bool(caps.variable_step_size)))
                .with_attribute(("maxOutputDerivativeOrder", "0"))
                .with_attribute(("providesIntermediateUpdate", "false"))
                .with_attribute(("mightReturnEarlyFromDoStep", "false"))
                .with_attribute(("canReturnEarlyAfterIntermediateUpdate", "false"))
                .with_attribute(("hasEventMode", "false"))
                .with_attribute(("providesEvaluateDiscreteStates", "false"))
                .write_empty()?;
            fmi2::xml::write_unit_definitions(w, info.units)?;
            // The standard descriptions name the FMI 2.0 statuses.
            fmi2::xml::write_log_categories(w, info.log_categories, "fmi3")?;
            let e = &info.default_experiment;
            let (t0, t1, h) = (
                format_real(e.start_time),
                format_real(e.stop_time),
                format_real(e.step_size),
            );
            let tol = e.tolerance.map(format_real);
            let mut el = w
                .create_element("DefaultExperiment")
                .with_attribute(("startTime", t0.as_str()))
                .with_attribute(("stopTime", t1.as_str()));
            if let Some(tol) = &tol {
                el = el.with_attribute(("tolerance", tol.as_str()));
            }
            el.with_attribute(("stepSize", h.as_str())).write_empty()?;
            w.create_element("ModelVariables")
                .write_inner_content(|w| {
                    let tvr = time_vr::<M>().to_string();
                    w.create_element("Float64")
                        .with_attribute(("name", TIME_NAME))
                        .with_attribute(("valueReference", tvr.as_str()))
                        .with_attribute(("description", "Simulation time"))
                        .with_attribute(("causality", "independent"))
                        .with_attribute(("variability", "continuous"))
                        .with_attribute(("unit", "s"))
                        .write_empty()?;
                    for v in vars {
                        write_variable(w, v, defaults)?;
                    }
                    Ok(())
                })?;
            w.create_element("ModelStructure")
                .write_inner_content(|w| {
                    for v in vars.iter().filter(|v| v.causality == Causality::Output) {
                        let vr = v.vr.to_string();
                        let mut el = w
                            .create_element("Output")
                            .with_attribute(("valueReference", vr.as_str()));
                        let deps = fmi2::xml::dependency_list(v, |vr| vr.to_string());
                        if let Some(d) = &deps {
                            el = el.with_attribute(("dependencies", d.as_str()));
                        }
                        el.write_empty()?;
                    }
                    // Initial unknowns (§2.4.8): outputs with initial approx or
                    // calculated and calculated parameters, with no dependency
                    // list, i.e. "depends on all knowns", as in the FMI 2.0 file.
                    for v in vars.iter().filter(|v| fmi2::xml::is_initial_unknown(v)) {
                        let vr = v.vr.to_string();
                        w.create_element("InitialUnknown")
                            .with_attribute(("valueReference", vr.as_str()))
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
    let mut out = String::from_utf8(w.into_inner()).map_err(io::Error::other)?;
    out.push('\n');
    Ok(out)
}

fn write_variable<M, W: io::Write>(
    w: &mut Writer<W>,
    v: &Variable<M>,
    defaults: &M,
) -> io::Result<()> {
    let vr = v.vr.to_string();
    let mut el = w
        .create_element(element(v))
        .with_attribute(("name", v.name))
        .with_attribute(("valueReference", vr.as_str()));
    if !v.description.is_empty() {
        el = el.with_attribute(("description", v.description));
    }
    el = el
        .with_attribute(("causality", v.causality.as_str()))
        .with_attribute(("variability", v.variability.as_str()));
    if let Some(i) = v.initial {
        el = el.with_attribute(("initial", i.as_str()));
    }
    if let Some(u) = v.unit {
        el = el.with_attribute(("unit", u));
    }
    if let Some(d) = v.display_unit {
        el = el.with_attribute(("displayUnit", d));
    }
    let (min, max) = fmi2::xml::bounds(v);
    if let Some(m) = &min {
        el = el.with_attribute(("min", m.as_str()));
    }
    if let Some(m) = &max {
        el = el.with_attribute(("max", m.as_str()));
    }
    let start = v.has_start().then(|| v.read(defaults));
    match start {
        // A String's start value is a child element in FMI 3.0 (strings may be arrays).
        Some(Value::String(s)) => el.write_inner_content(|w| {
            w.create_element("Start")
                .with_attribute(("value", s.as_str()))
                .write_empty()?;
            Ok(())
        })?,
        Some(other) => {
            let s = other.to_xml();
            el.with_attribute(("start", s.as_str())).write_empty()?
        }
        None => el.write_empty()?,
    };
    Ok(())
}
