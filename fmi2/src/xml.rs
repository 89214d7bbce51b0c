//! `modelDescription.xml` (FMI 2.0.4 §2.2) and the GUID, both generated from
//! the variable table and the start values of a default model.
use crate::variables::{validate, Causality, Dependencies, Initial, Unit, Value, Variable};
use crate::{default_model, logging::STANDARD_CATEGORIES, variables::format_real, xml_bool, Model};
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use std::io;
use uuid::Uuid;

/// The canonical text the GUID is hashed from: model name, identifier and,
/// per variable, every attribute including the start value (as exact bits).
/// Any change that could make an old importer configuration wrong changes it.
pub fn canonical_table<M: Model>(defaults: &M) -> String {
    let info = &M::INFO;
    let mut s = format!(
        "fmi2-rs model v1\nmodelName={}\nmodelIdentifier={}\n",
        info.model_name, info.model_identifier
    );
    let opt = |x: Option<f64>| {
        x.map(|v| format!("{:016x}", v.to_bits()))
            .unwrap_or_default()
    };
    for v in M::variables() {
        let start = if v.has_start() {
            match v.read(defaults) {
                Value::Real(x) => format!("{:016x}", x.to_bits()),
                other => other.to_xml(),
            }
        } else {
            String::new()
        };
        s.push_str(&format!(
            "{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}\n",
            v.name,
            v.vr,
            v.var_type().as_str(),
            v.causality.as_str(),
            v.variability.as_str(),
            v.initial.map(|i| i.as_str()).unwrap_or(""),
            start,
            v.unit.unwrap_or(""),
            v.display_unit.unwrap_or(""),
            opt(v.min),
            opt(v.max),
            v.description
        ));
    }
    s
}

/// Namespace of the name-based (v5) GUIDs of this layer.
const GUID_NAMESPACE: Uuid = Uuid::from_u128(0x6d0c_4a1e_9b7f_4c2a_8e53_1f0a_2b3c_4d5e);

/// The model's GUID as a UUID.
pub fn guid_uuid<M: Model>(defaults: &M) -> Uuid {
    Uuid::new_v5(&GUID_NAMESPACE, canonical_table::<M>(defaults).as_bytes())
}

/// The GUID string of the model description: `{xxxxxxxx-…}`.
pub fn guid<M: Model>(defaults: &M) -> String {
    format!("{{{}}}", guid_uuid::<M>(defaults).hyphenated())
}

/// Generates `modelDescription.xml`. `Err` if the table is inconsistent
/// (see [`validate`]) or the default model cannot be built.
pub fn model_description<M: Model>() -> Result<String, String> {
    let defaults: M = default_model()?;
    validate(M::variables(), M::INFO.units, &defaults)?;
    write_description(&defaults).map_err(|e| format!("writing the model description failed: {e}"))
}

fn write_description<M: Model>(defaults: &M) -> io::Result<String> {
    let info = &M::INFO;
    let vars = M::variables();
    let guid = guid::<M>(defaults);
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let n_ev = "0".to_string();
    let caps = M::CAPABILITIES;
    w.create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", "2.0"))
        .with_attribute(("modelName", info.model_name))
        .with_attribute(("guid", guid.as_str()))
        .with_attribute(("description", info.description))
        .with_attribute(("author", info.author))
        .with_attribute(("version", info.version))
        .with_attribute(("generationTool", info.generation_tool))
        .with_attribute(("variableNamingConvention", "structured"))
        .with_attribute(("numberOfEventIndicators", n_ev.as_str()))
        .write_inner_content(|w| {
            w.create_element("CoSimulation")
                .with_attribute(("modelIdentifier", info.model_identifier))
                .with_attribute(("needsExecutionTool", xml_bool(caps.needs_execution_tool)))
                .with_attribute(("canHandleVariableCommunicationStepSize", xml_bool(caps.variable_step_size)))
                .with_attribute(("canInterpolateInputs", "false"))
                .with_attribute(("maxOutputDerivativeOrder", "0"))
                .with_attribute(("canRunAsynchronuously", "false"))
                .with_attribute(("canBeInstantiatedOnlyOncePerProcess", xml_bool(caps.only_once_per_process)))
                .with_attribute(("canNotUseMemoryManagementFunctions", "true"))
                .with_attribute(("canGetAndSetFMUstate", xml_bool(caps.get_and_set_fmu_state)))
                .with_attribute(("canSerializeFMUstate", xml_bool(caps.serialize_fmu_state)))
                .with_attribute(("providesDirectionalDerivative", "false"))
                .write_empty()?;
            write_unit_definitions(w, info.units)?;
            write_log_categories(w, info.log_categories, "fmi2")?;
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
                .with_attribute(("stopTime", t1.as_str()))
                .with_attribute(("stepSize", h.as_str()));
            if let Some(tol) = &tol {
                el = el.with_attribute(("tolerance", tol.as_str()));
            }
            el.write_empty()?;
            w.create_element("ModelVariables")
                .write_inner_content(|w| {
                    for v in vars {
                        write_variable(w, v, defaults)?;
                    }
                    Ok(())
                })?;
            w.create_element("ModelStructure")
                .write_inner_content(|w| {
                    let index_of = |vr: u32| vars.iter().position(|v| v.vr == vr).map(|i| i + 1);
                    let outputs: Vec<(usize, &Variable<M>)> = vars
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| v.causality == Causality::Output)
                        .map(|(i, v)| (i + 1, v))
                        .collect();
                    if !outputs.is_empty() {
                        w.create_element("Outputs").write_inner_content(|w| {
                            for (i, v) in &outputs {
                                let idx = i.to_string();
                                let mut el = w
                                    .create_element("Unknown")
                                    .with_attribute(("index", idx.as_str()));
                                let deps = dependency_list(v, |vr| {
                                    index_of(vr)
                                        .map(|i| i.to_string())
                                        .unwrap_or_else(|| "?".into())
                                });
                                if let Some(d) = &deps {
                                    el = el.with_attribute(("dependencies", d.as_str()));
                                }
                                el.write_empty()?;
                            }
                            Ok(())
                        })?;
                    }
                    // InitialUnknowns (§2.2.8): outputs with initial approx/calculated and
                    // calculated parameters. No dependency list is given, which states
                    // the conservative "depends on all knowns".
                    let initial: Vec<usize> = vars
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| is_initial_unknown(v))
                        .map(|(i, _)| i + 1)
                        .collect();
                    if !initial.is_empty() {
                        w.create_element("InitialUnknowns")
                            .write_inner_content(|w| {
                                for i in &initial {
                                    let idx = i.to_string();
                                    w.create_element("Unknown")
                                        .with_attribute(("index", idx.as_str()))
                                        .write_empty()?;
                                }
                                Ok(())
                            })?;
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
        .create_element("ScalarVariable")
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
    el.write_inner_content(|w| {
        let start = v.has_start().then(|| v.read(defaults).to_xml());
        let mut t = w.create_element(v.var_type().as_str());
        if let Some(u) = v.unit {
            t = t.with_attribute(("unit", u));
        }
        if let Some(d) = v.display_unit {
            t = t.with_attribute(("displayUnit", d));
        }
        let (min, max) = bounds(v);
        if let Some(m) = &min {
            t = t.with_attribute(("min", m.as_str()));
        }
        if let Some(m) = &max {
            t = t.with_attribute(("max", m.as_str()));
        }
        if let Some(s) = &start {
            t = t.with_attribute(("start", s.as_str()));
        }
        t.write_empty()?;
        Ok(())
    })?;
    Ok(())
}

// The pieces of the model description that FMI 2.0 and FMI 3.0 write the
// same way; `fmi3::xml` writes its file with these and its own element
// vocabulary around them.

/// `<UnitDefinitions>` (FMI 2.0.4 §2.2.2, FMI 3.0 §2.4.3, the same element):
/// each unit with the SI exponents that are not zero and its display units.
pub fn write_unit_definitions<W: io::Write>(w: &mut Writer<W>, units: &[Unit]) -> io::Result<()> {
    w.create_element("UnitDefinitions")
        .write_inner_content(|w| {
            for u in units {
                w.create_element("Unit")
                    .with_attribute(("name", u.name))
                    .write_inner_content(|w| {
                        let b = &u.base;
                        let exps: Vec<(&str, String)> = [
                            ("kg", b.kg),
                            ("m", b.m),
                            ("s", b.s),
                            ("A", b.a),
                            ("K", b.k),
                            ("mol", b.mol),
                            ("cd", b.cd),
                            ("rad", b.rad),
                        ]
                        .into_iter()
                        .filter(|(_, e)| *e != 0)
                        .map(|(n, e)| (n, e.to_string()))
                        .collect();
                        let mut el = w.create_element("BaseUnit");
                        for (n, e) in &exps {
                            el = el.with_attribute((*n, e.as_str()));
                        }
                        el.write_empty()?;
                        for d in u.display {
                            let f = format_real(d.factor);
                            let mut el = w
                                .create_element("DisplayUnit")
                                .with_attribute(("name", d.name))
                                .with_attribute(("factor", f.as_str()));
                            let off = format_real(d.offset);
                            if d.offset != 0.0 {
                                el = el.with_attribute(("offset", off.as_str()));
                            }
                            el.write_empty()?;
                        }
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

/// `<LogCategories>`: the standard categories and the model's. The standard
/// ones describe the statuses in FMI 2.0 words (`fmi2Warning`); `prefix`
/// is the standard's (`fmi2`, `fmi3`).
pub fn write_log_categories<W: io::Write>(
    w: &mut Writer<W>,
    model_categories: &[(&str, &str)],
    prefix: &str,
) -> io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for (name, desc) in STANDARD_CATEGORIES.iter().chain(model_categories) {
            let desc = desc.replace("fmi2", prefix);
            w.create_element("Category")
                .with_attribute(("name", *name))
                .with_attribute(("description", desc.as_str()))
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

/// The `dependencies` attribute of an output: `None` for "depends on all"
/// (no attribute), the empty list for none, otherwise the known variables
/// each as `name_of` writes it (an index in FMI 2.0, a value reference in
/// FMI 3.0).
pub fn dependency_list<M>(v: &Variable<M>, name_of: impl Fn(u32) -> String) -> Option<String> {
    match v.dependencies {
        Dependencies::All => None,
        Dependencies::None => Some(String::new()),
        Dependencies::On(vrs) => Some(
            vrs.iter()
                .map(|vr| name_of(*vr))
                .collect::<Vec<_>>()
                .join(" "),
        ),
    }
}

/// Whether a variable is an initial unknown (FMI 2.0.4 §2.2.8, FMI 3.0
/// §2.4.8): an output with initial approx or calculated, or a calculated
/// parameter. No dependency list is given for them, which states the
/// conservative "depends on all knowns".
pub fn is_initial_unknown<M>(v: &Variable<M>) -> bool {
    (v.causality == Causality::Output
        && matches!(
            v.effective_initial(),
            Some(Initial::Approx | Initial::Calculated)
        ))
        || v.causality == Causality::CalculatedParameter
}

/// The `min` and `max` attributes: whole numbers for an Integer variable,
/// the shortest exact decimal otherwise.
pub fn bounds<M>(v: &Variable<M>) -> (Option<String>, Option<String>) {
    if matches!(v.access, crate::Access::Integer { .. }) {
        (
            v.min.map(|x| (x as i64).to_string()),
            v.max.map(|x| (x as i64).to_string()),
        )
    } else {
        (v.min.map(format_real), v.max.map(format_real))
    }
}
