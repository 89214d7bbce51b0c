//! `GraspCell.ssp`: the gripper cell as an SSP 1.0 system (System Structure
//! and Parameterization 1.0, §2 archive layout, §5 SystemStructureDescription).
//!
//! The archive holds `SystemStructure.ssd` and the two FMI 2.0 FMUs that
//! were just packaged (`resources/GripperPlant.fmu`,
//! `resources/Mechanoreception.fmu`). Nothing about the wiring is kept by
//! hand: the connectors and connections are read off the two model
//! descriptions inside those FMUs, so a variable that is renamed or added
//! changes the system file with it, or stops the build with a message.
//!
//! The rules, in order:
//! - an estimator input with a plant **output** of the same name is
//!   connected to it (the sensors: P1, P2); type and unit must agree;
//! - an estimator input with a plant **input** of the same name is a command
//!   that both take (the valves, gravity_dir). SSP expresses that as a system
//!   input connector fanned out to both components, but libcosim (the
//!   importer this file is for; `libcosimpy` 0.0.6) refuses any connection
//!   without a `startElement` ("No such node (<xmlattr>.startElement)"), so
//!   the system leaves these inputs open (no connector) and the SSD's
//!   description says that a master must drive each of them with the same
//!   value on both components;
//! - an estimator input with neither is an error: it would be left open;
//! - parameters that make the pair consistent are bound on the estimator
//!   (`PAIRED`): the plant's sensors report gauge pressure (`sensor.gauge`),
//!   so the estimator gets `gauge_inputs = true` and the plant's
//!   atmospheric pressure;
//! - every other variable both FMUs name alike (the linkage and bellows
//!   geometry, the end stops) must have the same start value, to the last
//!   few ulps (`SAME_NAME_RTOL`), or packaging stops naming both values.
use std::fmt::Write as _;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use quick_xml::events::{BytesDecl, BytesStart, Event};
use quick_xml::{Reader, Writer};

/// File name of the system archive, beside the FMUs.
pub const FILE_NAME: &str = "GraspCell.ssp";

/// The component names inside the system and the FMU each one runs.
pub const PLANT: (&str, &str) = ("plant", "GripperPlant.fmu");
pub const ESTIMATOR: (&str, &str) = ("estimator", "Mechanoreception.fmu");

/// SSP 1.0 namespaces (SSP 1.0 §1.5).
const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// libcosim's annotation type for the co-simulation algorithm.
const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// (estimator parameter, plant variable it must equal): the facts the two
/// FMUs name differently. `gauge_inputs` must say what `sensor.gauge` does,
/// and gauge readings are converted with the estimator's `p_atm`, which must
/// be the atmosphere the plant's sensors are referenced to.
pub const PAIRED: &[(&str, &str)] = &[("gauge_inputs", "sensor.gauge"), ("p_atm", "gas.p_atm")];

/// Relative tolerance for same-named start values: values derived from the
/// same geometry in a different order of operations (`linkage.y_C`,
/// `linkage.y_E` = sqrt(L² − R²)) differ by an ulp or so; a real
/// disagreement is many orders larger.
pub const SAME_NAME_RTOL: f64 = 1e-12;

/// One scalar variable of a model description (FMI 2.0 §2.2.7), as far as a
/// system file needs it.
#[derive(Clone, Debug, PartialEq)]
pub struct Var {
    pub name: String,
    pub causality: String,
    /// Real, Integer, Boolean, String or Enumeration.
    pub kind: String,
    pub start: Option<String>,
}

/// What the system file needs from one FMU's model description.
#[derive(Clone, Debug, Default)]
pub struct Description {
    pub model_name: String,
    pub variables: Vec<Var>,
    pub stop_time: Option<String>,
    pub step_size: Option<String>,
}

impl Description {
    fn var(&self, name: &str) -> Option<&Var> {
        self.variables.iter().find(|v| v.name == name)
    }

    fn with_causality<'a>(&'a self, c: &'a str) -> impl Iterator<Item = &'a Var> + 'a {
        self.variables.iter().filter(move |v| v.causality == c)
    }
}

fn attr(e: &BytesStart, name: &str) -> Result<Option<String>, String> {
    e.try_get_attribute(name)
        .map_err(|err| format!("attribute {name}: {err}"))?
        .map(|a| {
            a.normalized_value(quick_xml::XmlVersion::Implicit1_0)
                .map(|v| v.into_owned())
                .map_err(|err| format!("attribute {name}: {err}"))
        })
        .transpose()
}

/// Reads a `modelDescription.xml` (FMI 2.0). Causality defaults to `local`
/// (FMI 2.0 §2.2.7) when the attribute is absent.
pub fn parse_model_description(xml: &str) -> Result<Description, String> {
    let mut reader = Reader::from_str(xml);
    let mut d = Description::default();
    let mut current: Option<Var> = None;
    loop {
        let event = reader
            .read_event()
            .map_err(|e| format!("modelDescription.xml: {e}"))?;
        match event {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let tag = e.name().as_ref().to_string();
                match tag.as_str() {
                    "fmiModelDescription" => {
                        d.model_name = attr(&e, "modelName")?.unwrap_or_default();
                    }
                    "DefaultExperiment" => {
                        d.stop_time = attr(&e, "stopTime")?;
                        d.step_size = attr(&e, "stepSize")?;
                    }
                    "ScalarVariable" => {
                        let name = attr(&e, "name")?
                            .ok_or("modelDescription.xml: a ScalarVariable has no name")?;
                        current = Some(Var {
                            name,
                            causality: attr(&e, "causality")?.unwrap_or_else(|| "local".into()),
                            kind: String::new(),
                            start: None,
                        });
                    }
                    "Real" | "Integer" | "Boolean" | "String" | "Enumeration" => {
                        if let Some(v) = current.as_mut() {
                            v.kind = tag.clone();
                            v.start = attr(&e, "start")?;
                        }
                    }
                    _ => {}
                }
            }
            Event::End(e) if e.name().as_ref() == "ScalarVariable" => {
                if let Some(v) = current.take() {
                    d.variables.push(v);
                }
            }
            _ => {}
        }
    }
    if d.variables.is_empty() {
        return Err("modelDescription.xml declares no ScalarVariable".into());
    }
    Ok(d)
}

/// One connection of the system: plant output → estimator input.
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    pub from: Var,
    pub to: Var,
}

/// The wiring and parameterisation derived from the two model descriptions.
#[derive(Clone, Debug)]
pub struct Cell {
    pub connections: Vec<Connection>,
    /// Inputs both components take (the commands a master drives on both).
    pub shared_inputs: Vec<String>,
    /// (estimator parameter, kind, value) bound in the SSD.
    pub estimator_parameters: Vec<(String, String, String)>,
}

fn same_start(a: &str, b: &str) -> bool {
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => x == y || (x - y).abs() <= SAME_NAME_RTOL * x.abs().max(y.abs()),
        _ => a == b,
    }
}

/// Derives the system from the plant's and the estimator's descriptions.
pub fn derive(plant: &Description, est: &Description) -> Result<Cell, String> {
    let mut connections = Vec::new();
    let mut shared_inputs = Vec::new();
    for input in est.with_causality("input") {
        match plant.var(&input.name) {
            Some(src) if src.causality == "output" => {
                if src.kind != input.kind {
                    return Err(format!(
                        "{} output {} is {} but {} input {} is {}: they cannot be connected",
                        PLANT.1, src.name, src.kind, ESTIMATOR.1, input.name, input.kind
                    ));
                }
                connections.push(Connection {
                    from: src.clone(),
                    to: input.clone(),
                });
            }
            Some(other) if other.causality == "input" => {
                if other.kind != input.kind {
                    return Err(format!(
                        "input {} is {} on {} but {} on {}: one command cannot drive both",
                        input.name, other.kind, PLANT.1, input.kind, ESTIMATOR.1
                    ));
                }
                shared_inputs.push(input.name.clone());
            }
            _ => {
                return Err(format!(
                    "{} input {} has no output or input of that name on {}, so GraspCell.ssp would \
                     leave it open; rename it or extend build/src/ssp.rs",
                    ESTIMATOR.1, input.name, PLANT.1
                ))
            }
        }
    }
    let mut estimator_parameters = Vec::new();
    for (e_name, p_name) in PAIRED {
        let e = est
            .var(e_name)
            .ok_or_else(|| format!("{} has no parameter {e_name}", ESTIMATOR.1))?;
        let p = plant
            .var(p_name)
            .ok_or_else(|| format!("{} has no variable {p_name}", PLANT.1))?;
        let value = p
            .start
            .clone()
            .ok_or_else(|| format!("{} {p_name} has no start value", PLANT.1))?;
        if e.kind != p.kind {
            return Err(format!(
                "{} {e_name} is {} but {} {p_name} is {}",
                ESTIMATOR.1, e.kind, PLANT.1, p.kind
            ));
        }
        estimator_parameters.push((e_name.to_string(), e.kind.clone(), value));
    }
    for e in est.with_causality("parameter") {
        if let Some(p) = plant.var(&e.name) {
            if let (Some(a), Some(b)) = (&p.start, &e.start) {
                if !same_start(a, b) {
                    return Err(format!(
                        "{} starts at {b} on {} but at {a} on {}: the pair would disagree with its defaults",
                        e.name, ESTIMATOR.1, PLANT.1
                    ));
                }
            }
        }
    }
    Ok(Cell {
        connections,
        shared_inputs,
        estimator_parameters,
    })
}

type XmlWriter = Writer<Vec<u8>>;

/// `<ssd:Connector name kind><ssc:Type/></ssd:Connector>` (SSP 1.0 §5.3.4).
fn connector(w: &mut XmlWriter, v: &Var) -> std::io::Result<()> {
    w.create_element("ssd:Connector")
        .with_attribute(("name", v.name.as_str()))
        .with_attribute(("kind", v.causality.as_str()))
        .write_inner_content(|w| {
            w.create_element(format!("ssc:{}", v.kind)).write_empty()?;
            Ok::<(), std::io::Error>(())
        })?;
    Ok(())
}

/// The connectors a component shows: every output (so an importer can
/// record it), the inputs that are connected, and the parameters the system
/// binds. An open input gets no connector: fmpy's SSP master (0.3.32) traces
/// every input connector to a connection and fails on one that has none
/// (`UnboundLocalError: cannot access local variable 'start_p'`), and an
/// input without a connector keeps the value the master sets on the FMU.
fn component(
    w: &mut XmlWriter,
    (name, fmu): (&str, &str),
    d: &Description,
    connected: &[&str],
    bound: &[(String, String, String)],
) -> std::io::Result<()> {
    let source = format!("resources/{fmu}");
    w.create_element("ssd:Component")
        .with_attribute(("name", name))
        .with_attribute(("type", "application/x-fmu-sharedlibrary"))
        .with_attribute(("source", source.as_str()))
        .write_inner_content(|w| {
            w.create_element("ssd:Connectors")
                .write_inner_content(|w| {
                    for v in &d.variables {
                        let is_bound = bound.iter().any(|(n, _, _)| *n == v.name);
                        let shown = match v.causality.as_str() {
                            "output" => true,
                            "input" => connected.contains(&v.name.as_str()),
                            _ => is_bound,
                        };
                        if shown {
                            connector(w, v)?;
                        }
                    }
                    Ok::<(), std::io::Error>(())
                })?;
            if !bound.is_empty() {
                parameter_bindings(w, bound)?;
            }
            Ok::<(), std::io::Error>(())
        })?;
    Ok(())
}

/// Inline parameter values (SSP 1.0 §5.3.6 ParameterBindings with
/// ParameterValues, §7 SystemStructureParameterValues).
fn parameter_bindings(
    w: &mut XmlWriter,
    bound: &[(String, String, String)],
) -> std::io::Result<()> {
    w.create_element("ssd:ParameterBindings")
        .write_inner_content(|w| {
            w.create_element("ssd:ParameterBinding")
                .write_inner_content(|w| {
                    w.create_element("ssd:ParameterValues")
                        .write_inner_content(|w| {
                            w.create_element("ssv:ParameterSet")
                                .with_attribute(("version", "1.0"))
                                .with_attribute(("name", "consistent-with-plant"))
                                .write_inner_content(|w| {
                                    w.create_element("ssv:Parameters").write_inner_content(
                                        |w| {
                                            for (name, kind, value) in bound {
                                                w.create_element("ssv:Parameter")
                                                    .with_attribute(("name", name.as_str()))
                                                    .write_inner_content(|w| {
                                                        w.create_element(format!("ssv:{kind}"))
                                                            .with_attribute((
                                                                "value",
                                                                value.as_str(),
                                                            ))
                                                            .write_empty()?;
                                                        Ok::<(), std::io::Error>(())
                                                    })?;
                                            }
                                            Ok::<(), std::io::Error>(())
                                        },
                                    )?;
                                    Ok::<(), std::io::Error>(())
                                })?;
                            Ok::<(), std::io::Error>(())
                        })?;
                    Ok::<(), std::io::Error>(())
                })?;
            Ok::<(), std::io::Error>(())
        })?;
    Ok(())
}

/// `SystemStructure.ssd` for the cell.
pub fn system_structure(plant: &Description, est: &Description) -> Result<String, String> {
    let cell = derive(plant, est)?;
    let step = est
        .step_size
        .clone()
        .ok_or_else(|| format!("{} declares no DefaultExperiment stepSize", ESTIMATOR.1))?;
    let mut description = String::from(
        "The gripper cell: GripperPlant's sensor outputs feed Mechanoreception's inputs of the same name, \
         and the estimator is told that they are gauge pressures referenced to the plant's atmosphere.",
    );
    if !cell.shared_inputs.is_empty() {
        let _ = write!(
            description,
            " Left open for the master to drive with the same value on both components: {} \
             (the valve commands and the orientation; libcosim accepts no system-level connection).",
            cell.shared_inputs.join(", ")
        );
    }
    let write = |w: &mut XmlWriter| -> std::io::Result<()> {
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        w.create_element("ssd:SystemStructureDescription")
            .with_attribute(("xmlns:ssd", NS_SSD))
            .with_attribute(("xmlns:ssc", NS_SSC))
            .with_attribute(("xmlns:ssv", NS_SSV))
            .with_attribute(("xmlns:osp", NS_OSP))
            .with_attribute(("version", "1.0"))
            .with_attribute(("name", "GraspCell"))
            .with_attribute((
                "generationTool",
                concat!("fmu-build ", env!("CARGO_PKG_VERSION")),
            ))
            .write_inner_content(|w| {
                w.create_element("ssd:System")
                    .with_attribute(("name", "GraspCell"))
                    .with_attribute(("description", description.as_str()))
                    .write_inner_content(|w| {
                        w.create_element("ssd:Elements").write_inner_content(|w| {
                            let inputs: Vec<&str> = cell
                                .connections
                                .iter()
                                .map(|c| c.to.name.as_str())
                                .collect();
                            component(w, PLANT, plant, &[], &[])?;
                            component(w, ESTIMATOR, est, &inputs, &cell.estimator_parameters)?;
                            Ok::<(), std::io::Error>(())
                        })?;
                        w.create_element("ssd:Connections")
                            .write_inner_content(|w| {
                                for c in &cell.connections {
                                    w.create_element("ssd:Connection")
                                        .with_attribute(("startElement", PLANT.0))
                                        .with_attribute(("startConnector", c.from.name.as_str()))
                                        .with_attribute(("endElement", ESTIMATOR.0))
                                        .with_attribute(("endConnector", c.to.name.as_str()))
                                        .write_empty()?;
                                }
                                Ok::<(), std::io::Error>(())
                            })?;
                        Ok::<(), std::io::Error>(())
                    })?;
                let mut exp = w
                    .create_element("ssd:DefaultExperiment")
                    .with_attribute(("startTime", "0"));
                if let Some(stop) = &plant.stop_time {
                    exp = exp.with_attribute(("stopTime", stop.as_str()));
                }
                // libcosim's fixed-step algorithm at the estimator's own
                // period, so both FMUs are stepped as in the scripted master.
                exp.write_inner_content(|w| {
                    w.create_element("ssd:Annotations")
                        .write_inner_content(|w| {
                            w.create_element("ssc:Annotation")
                                .with_attribute(("type", "com.opensimulationplatform"))
                                .write_inner_content(|w| {
                                    w.create_element("osp:Algorithm").write_inner_content(|w| {
                                        w.create_element("osp:FixedStepAlgorithm")
                                            .with_attribute(("baseStepSize", step.as_str()))
                                            .write_empty()?;
                                        Ok::<(), std::io::Error>(())
                                    })?;
                                    Ok::<(), std::io::Error>(())
                                })?;
                            Ok::<(), std::io::Error>(())
                        })?;
                    Ok::<(), std::io::Error>(())
                })?;
                Ok::<(), std::io::Error>(())
            })?;
        Ok(())
    };
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    write(&mut w).map_err(|e| format!("writing SystemStructure.ssd failed: {e}"))?;
    String::from_utf8(w.into_inner()).map_err(|e| format!("SystemStructure.ssd: {e}"))
}

/// The model description inside a packaged FMU.
fn read_description(fmu: &Path) -> Result<Description, String> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?
        .read_to_string(&mut xml)
        .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?;
    parse_model_description(&xml).map_err(|e| format!("{}: {e}", fmu.display()))
}

/// Writes `<dir>/GraspCell.ssp` from the FMI 2.0 FMUs already in `dir`.
/// The FMUs are stored, not deflated again (they are zip archives already);
/// entries have the zip crate's fixed timestamp, so the same FMUs give the
/// same archive.
pub fn write_grasp_cell(dir: &Path) -> Result<PathBuf, String> {
    let plant_fmu = dir.join(PLANT.1);
    let est_fmu = dir.join(ESTIMATOR.1);
    let ssd = system_structure(&read_description(&plant_fmu)?, &read_description(&est_fmu)?)?;
    let path = dir.join(FILE_NAME);
    let file = std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let zip_err = |e: zip::result::ZipError| format!("{}: {e}", path.display());
    let io_err = |e: std::io::Error| format!("{}: {e}", path.display());
    use zip::write::SimpleFileOptions;
    let deflated = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    zip.start_file("SystemStructure.ssd", deflated)
        .map_err(zip_err)?;
    zip.write_all(ssd.as_bytes()).map_err(io_err)?;
    let stored = deflated.compression_method(zip::CompressionMethod::Stored);
    for (_, fmu) in [PLANT, ESTIMATOR] {
        let data = std::fs::read(dir.join(fmu)).map_err(|e| format!("{fmu}: {e}"))?;
        zip.start_file(format!("resources/{fmu}"), stored)
            .map_err(zip_err)?;
        zip.write_all(&data).map_err(io_err)?;
    }
    zip.finish().map_err(zip_err)?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(name: &str, causality: &str, kind: &str, start: Option<&str>) -> Var {
        Var {
            name: name.into(),
            causality: causality.into(),
            kind: kind.into(),
            start: start.map(Into::into),
        }
    }

    fn plant() -> Description {
        Description {
            model_name: "GripperPlant".into(),
            variables: vec![
                var("valve_inflate", "input", "Boolean", Some("false")),
                var("P1", "output", "Real", None),
                var("true_y", "output", "Real", None),
                var("sensor.gauge", "parameter", "Boolean", Some("true")),
                var("gas.p_atm", "parameter", "Real", Some("101325")),
                var("linkage.L", "parameter", "Real", Some("0.03")),
                var(
                    "linkage.y_C",
                    "parameter",
                    "Real",
                    Some("0.022360679774997897"),
                ),
            ],
            stop_time: Some("10".into()),
            step_size: Some("0.001".into()),
        }
    }

    fn est() -> Description {
        Description {
            model_name: "Mechanoreception".into(),
            variables: vec![
                var("P1", "input", "Real", Some("101325")),
                var("valve_inflate", "input", "Boolean", Some("false")),
                var("F_e", "output", "Real", None),
                var("p_atm", "parameter", "Real", Some("101325")),
                var("gauge_inputs", "parameter", "Boolean", Some("false")),
                var("linkage.L", "parameter", "Real", Some("0.03")),
                var(
                    "linkage.y_C",
                    "parameter",
                    "Real",
                    Some("0.022360679774997894"),
                ),
            ],
            stop_time: Some("10".into()),
            step_size: Some("0.001".into()),
        }
    }

    /// A model description as the describe binaries print it, for `d`.
    fn xml(d: &Description) -> String {
        let mut s = format!(
            "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\">\n\
             <DefaultExperiment startTime=\"0\" stopTime=\"10\" stepSize=\"0.001\"/>\n<ModelVariables>\n",
            d.model_name
        );
        for v in &d.variables {
            let start = v
                .start
                .as_ref()
                .map(|x| format!(" start=\"{x}\""))
                .unwrap_or_default();
            s += &format!(
                "<ScalarVariable name=\"{}\" causality=\"{}\"><{}{start}/></ScalarVariable>\n",
                v.name, v.causality, v.kind
            );
        }
        s + "</ModelVariables>\n</fmiModelDescription>\n"
    }

    #[test]
    fn model_descriptions_are_read_back_as_written() {
        for d in [plant(), est()] {
            let back = parse_model_description(&xml(&d)).unwrap();
            assert_eq!(back.variables, d.variables);
            assert_eq!(back.model_name, d.model_name);
            assert_eq!(back.step_size.as_deref(), Some("0.001"));
        }
        assert!(parse_model_description("<fmiModelDescription/>").is_err());
    }

    #[test]
    fn the_archive_holds_the_ssd_and_the_fmus_unchanged() {
        use zip::write::SimpleFileOptions;
        let dir = std::env::temp_dir().join(format!("fmu-build-ssp-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut originals = Vec::new();
        for ((_, file), d) in [(PLANT, plant()), (ESTIMATOR, est())] {
            let mut buf = std::io::Cursor::new(Vec::new());
            let mut z = zip::ZipWriter::new(&mut buf);
            z.start_file("modelDescription.xml", SimpleFileOptions::default())
                .unwrap();
            z.write_all(xml(&d).as_bytes()).unwrap();
            z.finish().unwrap();
            std::fs::write(dir.join(file), buf.get_ref()).unwrap();
            originals.push((file, buf.into_inner()));
        }
        let path = write_grasp_cell(&dir).unwrap();
        assert_eq!(path, dir.join(FILE_NAME));
        let mut z = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        let names: Vec<String> = (0..z.len())
            .map(|i| z.by_index(i).unwrap().name().unwrap().to_string())
            .collect();
        assert_eq!(
            names,
            [
                "SystemStructure.ssd",
                "resources/GripperPlant.fmu",
                "resources/Mechanoreception.fmu"
            ]
        );
        for (file, bytes) in originals {
            let mut inner = Vec::new();
            z.by_name(&format!("resources/{file}"))
                .unwrap()
                .read_to_end(&mut inner)
                .unwrap();
            assert_eq!(inner, bytes, "{file}");
        }
        let mut ssd = String::new();
        z.by_name("SystemStructure.ssd")
            .unwrap()
            .read_to_string(&mut ssd)
            .unwrap();
        assert_eq!(ssd, system_structure(&plant(), &est()).unwrap());
        // A missing FMU is named.
        std::fs::remove_file(dir.join(PLANT.1)).unwrap();
        let err = write_grasp_cell(&dir).unwrap_err();
        assert!(err.contains("GripperPlant.fmu"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn sensors_are_connected_by_name_and_commands_are_shared() {
        let cell = derive(&plant(), &est()).unwrap();
        let names: Vec<_> = cell
            .connections
            .iter()
            .map(|c| (c.from.name.as_str(), c.to.name.as_str()))
            .collect();
        assert_eq!(names, [("P1", "P1")]);
        assert_eq!(cell.shared_inputs, ["valve_inflate"]);
        // The plant's gauge flag and atmosphere go to the estimator.
        assert_eq!(
            cell.estimator_parameters,
            [
                (
                    "gauge_inputs".to_string(),
                    "Boolean".to_string(),
                    "true".to_string()
                ),
                (
                    "p_atm".to_string(),
                    "Real".to_string(),
                    "101325".to_string()
                )
            ]
        );
    }

    #[test]
    fn an_input_without_a_source_is_refused_by_name() {
        let mut e = est();
        e.variables.push(var("P3", "input", "Real", None));
        let err = derive(&plant(), &e).unwrap_err();
        assert!(err.contains("input P3") && err.contains("open"), "{err}");
    }

    #[test]
    fn a_type_mismatch_is_refused() {
        let mut p = plant();
        p.variables[1].kind = "Integer".into();
        let err = derive(&p, &est()).unwrap_err();
        assert!(
            err.contains("P1 is Integer") && err.contains("Real"),
            "{err}"
        );
    }

    #[test]
    fn same_named_parameters_must_agree_beyond_an_ulp() {
        // One ulp apart (y_C above) passes; a millimetre does not.
        let mut e = est();
        e.variables[5].start = Some("0.031".into());
        let err = derive(&plant(), &e).unwrap_err();
        assert!(
            err.contains("linkage.L") && err.contains("0.031") && err.contains("0.03"),
            "{err}"
        );
    }

    #[test]
    fn the_ssd_follows_the_ssp_1_0_structure() {
        let ssd = system_structure(&plant(), &est()).unwrap();
        // Parsed back with the same reader: the element order of SSP 1.0
        // §5.3 (System: Connectors?, Elements, Connections; then
        // DefaultExperiment), every connection between declared connectors.
        let mut reader = Reader::from_str(&ssd);
        let mut path: Vec<String> = Vec::new();
        let mut seen: Vec<String> = Vec::new();
        let mut connectors: Vec<(String, String, String)> = Vec::new();
        let mut component = String::new();
        let mut connections = Vec::new();
        loop {
            let ev = reader.read_event().unwrap();
            let (e, empty) = match ev {
                Event::Eof => break,
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => {
                    path.pop();
                    continue;
                }
                _ => continue,
            };
            let tag = e.name().as_ref().to_string();
            let full = path
                .iter()
                .chain([&tag])
                .cloned()
                .collect::<Vec<_>>()
                .join("/");
            if !seen.contains(&full) {
                seen.push(full.clone());
            }
            match tag.as_str() {
                "ssd:SystemStructureDescription" => {
                    assert_eq!(attr(&e, "version").unwrap().as_deref(), Some("1.0"));
                    assert_eq!(attr(&e, "xmlns:ssd").unwrap().as_deref(), Some(NS_SSD));
                    assert!(attr(&e, "name").unwrap().is_some());
                }
                "ssd:Component" => {
                    component = attr(&e, "name").unwrap().unwrap();
                    let src = attr(&e, "source").unwrap().unwrap();
                    assert!(
                        src.starts_with("resources/") && src.ends_with(".fmu"),
                        "{src}"
                    );
                }
                "ssd:Connector" => {
                    let kind = attr(&e, "kind").unwrap().unwrap();
                    assert!(
                        ["input", "output", "parameter"].contains(&kind.as_str()),
                        "{kind}"
                    );
                    connectors.push((component.clone(), attr(&e, "name").unwrap().unwrap(), kind));
                }
                "ssd:Connection" => connections.push((
                    attr(&e, "startElement").unwrap().unwrap(),
                    attr(&e, "startConnector").unwrap().unwrap(),
                    attr(&e, "endElement").unwrap().unwrap(),
                    attr(&e, "endConnector").unwrap().unwrap(),
                )),
                _ => {}
            }
            if !empty {
                path.push(tag);
            }
        }
        let order: Vec<&str> = seen
            .iter()
            .filter(|p| {
                p.starts_with("ssd:SystemStructureDescription/ssd:System/")
                    && p.matches('/').count() == 2
            })
            .map(String::as_str)
            .collect();
        assert_eq!(
            order,
            [
                "ssd:SystemStructureDescription/ssd:System/ssd:Elements",
                "ssd:SystemStructureDescription/ssd:System/ssd:Connections",
            ]
        );
        assert!(seen.contains(&"ssd:SystemStructureDescription/ssd:DefaultExperiment".to_string()));
        assert_eq!(
            connections,
            [("plant".into(), "P1".into(), "estimator".into(), "P1".into())]
        );
        for (se, sc, ee, ec) in &connections {
            let kind = |c: &str, n: &str| {
                connectors
                    .iter()
                    .find(|(cc, nn, _)| cc == c && nn == n)
                    .map(|(_, _, k)| k.clone())
            };
            assert_eq!(kind(se, sc).as_deref(), Some("output"));
            assert_eq!(kind(ee, ec).as_deref(), Some("input"));
        }
        // Open inputs (the shared valve command) have no connector on either side.
        assert!(
            connectors.iter().all(|(_, n, _)| n != "valve_inflate"),
            "{connectors:?}"
        );
        assert!(connectors.contains(&("plant".into(), "true_y".into(), "output".into())));
        assert!(connectors.contains(&(
            "estimator".into(),
            "gauge_inputs".into(),
            "parameter".into()
        )));
        assert!(
            ssd.contains(r#"<ssv:Parameter name="gauge_inputs">"#),
            "{ssd}"
        );
        assert!(ssd.contains(r#"<ssv:Boolean value="true"/>"#), "{ssd}");
        assert!(
            ssd.contains(r#"<osp:FixedStepAlgorithm baseStepSize="0.001"/>"#),
            "{ssd}"
        );
    }
}
