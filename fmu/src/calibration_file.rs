//! `resources/calibration.toml`: calibration constants measured on one
//! gripper (the fits of `estimator::calibration`), shipped inside the FMU so
//! that importers need not set them one by one.
//!
//! ```toml
//! [calibration]
//! date = "2026-12-15T12:00:00Z"        # when `mechano calibrate` wrote it (UTC)
//! experiments = ["displacement", "force", "area", "thermal"]
//! tool = "mechano 0.1.0 (git 0123abcd)"
//!
//! [calib]
//! S = 0.058658          # m
//! P0 = 101325.0         # Pa
//! spring_model = 2      # 0 linear, 1 analytic, 2 odd polynomial
//! k1 = 2316.7
//!
//! [actuator]
//! A_eff = 4.909e-4      # m^2 at y = 0, from the area experiment
//! dA_eff_dy = 0.0       # m^2/m, A_eff(y) = A_eff + dA_eff_dy y (0 unless the data shows a slope)
//! ```
//!
//! Keys of `[calib]` are the `calib.*` parameter names, those of
//! `[actuator]` the `actuator.*` ones ([`TABLES`]); any subset may be
//! given. The reader takes the keys, their types and their bounds from the
//! parameter schema (`estimator::params::SPECS`), so a parameter added to
//! one of these groups is read without an edit here. Each value
//! is checked against the variable table's bounds, then the whole parameter
//! set is validated by building an estimator. A file that is present but
//! wrong makes `fmi2Instantiate` fail with a message naming the field: a
//! silently ignored calibration would give plausible but wrong forces.
//!
//! `[calibration]` records where the numbers came from, so the FMU can say
//! at instantiate whether it is calibrated, when, and from which
//! experiments; an empty `experiments` list marks the built-in constants.
use crate::variables::{spring_kind, VARIABLES};
use estimator::params::{ParamKind, ParamValue, SPECS};
use estimator::{Estimator, Params};
use std::path::Path;
use toml::{Table, Value};

/// Name of the file in the resources folder.
pub const FILE_NAME: &str = "calibration.toml";

/// The parameter groups a calibration file holds, each as a TOML table
/// (`[calib]` is required, `[actuator]` and `[linkage]` optional; the
/// fingertip experiment measures linkage.R and linkage.y_C, the rest of
/// `[linkage]` is written with the drawing's values).
pub const TABLES: &[&str] = &["calib", "actuator", "linkage"];

/// The experiments a calibration may come from, as `mechano calibrate`
/// names them (its options without the dashes).
pub const EXPERIMENTS: &[&str] = &[
    "displacement",
    "displacement-active",
    "force",
    "area",
    "thermal",
    "fingertip",
];

/// The `[calibration]` record: when and from what the numbers were measured.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Provenance {
    /// RFC 3339 UTC time the calibration was written; None if not recorded.
    pub date: Option<String>,
    /// Experiments it was fitted from, in [`EXPERIMENTS`] order; empty for
    /// the built-in constants.
    pub experiments: Vec<String>,
    /// The program and version that wrote it.
    pub tool: Option<String>,
}

impl Provenance {
    /// "displacement, force, area and thermal data" (the active chamber is
    /// part of the displacement experiment, and named with it).
    pub fn describe(&self) -> String {
        let names: Vec<&str> = self
            .experiments
            .iter()
            .map(|e| {
                if e == "displacement-active" {
                    "active-chamber displacement"
                } else {
                    e.as_str()
                }
            })
            .collect();
        match names.as_slice() {
            [] => "no data".into(),
            [one] => format!("{one} data"),
            [head @ .., last] => format!("{} and {last} data", head.join(", ")),
        }
    }

    /// Of displacement, force, area and thermal (the experiments every
    /// calibration needs), those not in this record.
    pub fn missing(&self) -> Vec<&'static str> {
        ["displacement", "force", "area", "thermal"]
            .into_iter()
            .filter(|e| !self.experiments.iter().any(|x| x == e))
            .collect()
    }
}

/// What the file said about its origin.
#[derive(Clone, Debug, PartialEq)]
pub enum Origin {
    /// A `[calibration]` table.
    Recorded(Provenance),
    /// No `[calibration]` table: written by hand or by an older tool.
    Unrecorded,
}

/// Reads `path` into `params` if the file exists and says where it came
/// from; `Ok(None)` without change if it does not exist.
pub fn apply(path: &Path, params: &mut Params<f64>) -> Result<Option<Origin>, String> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("{}: cannot be read: {e}", path.display())),
    };
    parse(&text, params)
        .map(Some)
        .map_err(|e| format!("{}: {e}", path.display()))
}

fn number(name: &str, v: &Value) -> Result<f64, String> {
    match v {
        Value::Float(x) => Ok(*x),
        Value::Integer(i) => Ok(*i as f64),
        other => Err(format!("{name} = {other} must be a number")),
    }
}

fn checked(name: &str, x: f64) -> Result<f64, String> {
    let var = fmi2::variables::by_name(VARIABLES, name)
        .ok_or_else(|| format!("{name} is not a parameter"))?;
    var.check_range(x)?;
    Ok(x)
}

/// Applies the `[calib]` and `[actuator]` tables of `text` to `params` (all
/// or nothing).
pub fn parse_into(text: &str, params: &mut Params<f64>) -> Result<(), String> {
    parse(text, params).map(|_| ())
}

fn text_field(table: &str, key: &str, v: &Value) -> Result<String, String> {
    match v {
        Value::String(s) => Ok(s.clone()),
        other => Err(format!("{table}.{key} = {other} must be a string")),
    }
}

fn provenance(t: &Table) -> Result<Provenance, String> {
    let mut p = Provenance::default();
    for (key, v) in t {
        match key.as_str() {
            "date" => p.date = Some(text_field("calibration", key, v)?),
            "tool" => p.tool = Some(text_field("calibration", key, v)?),
            "experiments" => {
                let Value::Array(items) = v else {
                    return Err(format!(
                        "calibration.experiments = {v} must be a list of names"
                    ));
                };
                for item in items {
                    match item {
                        Value::String(s) if EXPERIMENTS.contains(&s.as_str()) => {
                            p.experiments.push(s.clone())
                        }
                        other => {
                            return Err(format!(
                                "calibration.experiments: {other} is not an experiment (known: {})",
                                EXPERIMENTS.join(", ")
                            ))
                        }
                    }
                }
            }
            _ => {
                return Err(format!(
                    "unknown field calibration.{key} (known: date, experiments, tool)"
                ))
            }
        }
    }
    Ok(p)
}

/// Applies the `[calib]` and `[actuator]` tables of `text` to `params` (all
/// or nothing) and returns what `[calibration]` says about their origin.
pub fn parse(text: &str, params: &mut Params<f64>) -> Result<Origin, String> {
    let doc: Table = toml::from_str(text).map_err(|e| format!("is not valid TOML: {e}"))?;
    if let Some(key) = doc
        .keys()
        .find(|k| k.as_str() != "calibration" && !TABLES.contains(&k.as_str()))
    {
        let mut read: Vec<String> = ["calibration"]
            .iter()
            .chain(TABLES)
            .map(|t| format!("[{t}]"))
            .collect();
        let last = read.pop().unwrap_or_default();
        return Err(format!(
            "unknown key or table '{key}' (the tables read are {} and {last})",
            read.join(", ")
        ));
    }
    let origin = match doc.get("calibration") {
        Some(Value::Table(t)) => Origin::Recorded(provenance(t)?),
        Some(other) => {
            return Err(format!(
                "calibration = {other} must be a table ([calibration])"
            ))
        }
        None => Origin::Unrecorded,
    };
    let mut p = *params;
    for &table in TABLES {
        match doc.get(table) {
            Some(Value::Table(t)) => read_table(table, t, &mut p)?,
            Some(other) => return Err(format!("{table} = {other} must be a table ([{table}])")),
            None if table == "calib" => return Err("has no [calib] table".into()),
            None => {}
        }
    }
    Estimator::new(p).map_err(|e| format!("the calibration is refused: {e}"))?;
    *params = p;
    Ok(origin)
}

/// Applies the keys of `[table]` to `params`: each must be a parameter of
/// group `table` in the schema, of its kind (number, flag or spring-model
/// code), and a number within the variable table's bounds.
fn read_table(table: &str, t: &Table, params: &mut Params<f64>) -> Result<(), String> {
    for (key, v) in t {
        let name = format!("{table}.{key}");
        let Some(spec) = SPECS.iter().find(|s| s.group == table && s.field == key) else {
            let known: Vec<&str> = SPECS
                .iter()
                .filter(|s| s.group == table)
                .map(|s| s.field)
                .collect();
            return Err(format!("unknown field {name} (known: {})", known.join(", ")));
        };
        let value = match spec.kind {
            ParamKind::Real => ParamValue::Real(checked(&name, number(&name, v)?)?),
            ParamKind::Bool => match v {
                Value::Boolean(b) => ParamValue::Bool(*b),
                other => return Err(format!("{name} = {other} must be true or false")),
            },
            ParamKind::Spring => match v {
                Value::Integer(i) => ParamValue::Spring(
                    i32::try_from(*i).ok().and_then(spring_kind).ok_or_else(|| {
                        format!("{name} = {i} must be 0 (linear), 1 (analytic) or 2 (odd polynomial)")
                    })?,
                ),
                other => return Err(format!("{name} = {other} must be the integer 0, 1 or 2")),
            },
        };
        // The name and the kind come from the same row, so `set` accepts them.
        let accepted = params.set(spec.name, value);
        debug_assert!(accepted, "{name}");
    }
    Ok(())
}

/// Writes the calibrated parameters of `params` in the format [`parse`]
/// reads (every field, SI units), after `comment` lines prefixed with `# `
/// and the `[calibration]` record `origin`. The calibration tool and the
/// packaging step's default file both come from here, so writer and reader
/// cannot disagree. The layout of the existing keys (aligned comments with
/// notes) is written out here; any other key of a [`TABLES`] group (a
/// parameter added to the schema since) follows from the schema, and
/// `every_schema_key_is_written_and_read_back` checks that none is missing.
pub fn to_toml(params: &Params<f64>, origin: &Provenance, comment: &[String]) -> String {
    use core::fmt::Write;
    let calib = &params.calib;
    let mut s = String::new();
    for line in comment {
        let _ = writeln!(s, "# {line}");
    }
    // Strings through the toml crate, which quotes and escapes them.
    let quoted = |t: &str| Value::String(t.to_owned()).to_string();
    let _ = writeln!(s, "[calibration]");
    if let Some(d) = &origin.date {
        let _ = writeln!(s, "date = {}   # UTC", quoted(d));
    }
    let list: Vec<String> = origin.experiments.iter().map(|e| quoted(e)).collect();
    let _ = writeln!(s, "experiments = [{}]", list.join(", "));
    if let Some(t) = &origin.tool {
        let _ = writeln!(s, "tool = {}", quoted(t));
    }
    let _ = writeln!(s);
    // `{:?}` prints the shortest representation that parses back to the same f64.
    let _ = writeln!(s, "[calib]");
    let _ = writeln!(s, "S = {:?}            # m", calib.S);
    let _ = writeln!(s, "P0 = {:?}           # Pa (absolute)", calib.P0);
    let _ = writeln!(s, "tare_at_init = {}", calib.tare_at_init);
    let _ = writeln!(s, "tau_th = {:?}       # s (0 = isothermal)", calib.tau_th);
    let _ = writeln!(s, "S1 = {:?}           # m", calib.S1);
    let _ = writeln!(
        s,
        "spring_model = {}   # 0 linear, 1 analytic, 2 odd polynomial",
        crate::variables::spring_code(calib.spring_model)
    );
    let _ = writeln!(s, "k_a = {:?}          # N/m", calib.k_a);
    let _ = writeln!(s, "k1 = {:?}           # N/m", calib.k1);
    let _ = writeln!(s, "k3 = {:?}           # N/m^3", calib.k3);
    let _ = writeln!(s, "k5 = {:?}           # N/m^5", calib.k5);
    rest_of_table(&mut s, "calib", params);
    let _ = writeln!(s);
    let _ = writeln!(s, "[actuator]");
    let _ = writeln!(s, "A_eff = {:?}        # m^2 at y = 0", params.actuator.A_eff);
    let _ = writeln!(s, "dA_eff_dy = {:?}    # m^2/m: A_eff(y) = A_eff + dA_eff_dy y", params.actuator.dA_eff_dy);
    rest_of_table(&mut s, "actuator", params);
    // A group added to TABLES since: all of it from the schema.
    for &table in TABLES.iter().filter(|t| !["calib", "actuator"].contains(t)) {
        let _ = writeln!(s);
        let _ = writeln!(s, "[{table}]");
        rest_of_table(&mut s, table, params);
    }
    s
}

/// Writes the parameters of group `table` that the lines above did not
/// (a parameter added to the schema after them), from the schema: the
/// value, then its unit and description as the comment.
fn rest_of_table(s: &mut String, table: &str, params: &Params<f64>) {
    use core::fmt::Write;
    let section = &s[s.rfind(&format!("[{table}]")).unwrap_or(0)..];
    let missing: Vec<_> = SPECS
        .iter()
        .filter(|p| p.group == table && !section.contains(&format!("\n{} = ", p.field)))
        .collect();
    for spec in missing {
        let value = match params.get(spec.name) {
            Some(ParamValue::Real(x)) => format!("{x:?}"),
            Some(ParamValue::Bool(b)) => b.to_string(),
            Some(ParamValue::Spring(k)) => crate::variables::spring_code(k).to_string(),
            None => continue,
        };
        let sep = if spec.unit.is_empty() { "" } else { ": " };
        let _ = writeln!(s, "{} = {value}   # {}{sep}{}", spec.field, spec.unit, spec.description);
    }
}

/// The file shipped when no calibration is given: the estimator's defaults.
pub fn default_toml() -> String {
    to_toml(
        &Params::<f64>::default(),
        &Provenance::default(),
        &[
            "Default calibration of Mechanoreception.fmu: the paper's S = 58.658 mm and".into(),
            "k_a = 2.3167 N/mm. Replace it with the output of `mechano calibrate` and".into(),
            "package with `fmu-build --calibration FILE`. The empty list of experiments".into(),
            "marks these as the built-in constants: the FMU warns when it runs on them.".into(),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_is_written_reads_back_with_its_origin() {
        let mut p = Params::<f64>::default();
        p.calib.S = 0.0703;
        p.actuator.A_eff = 5.1e-4;
        p.actuator.dA_eff_dy = -1.7e-3;
        let origin = Provenance {
            date: Some("2026-12-15T12:00:00Z".into()),
            experiments: vec![
                "displacement".into(),
                "force".into(),
                "area".into(),
                "thermal".into(),
            ],
            tool: Some("mechano 0.1.0 \"quoted\"".into()),
        };
        let text = to_toml(&p, &origin, &["a comment".into()]);
        let mut q = Params::<f64>::default();
        assert_eq!(
            parse(&text, &mut q).unwrap(),
            Origin::Recorded(origin.clone()),
            "{text}"
        );
        assert_eq!(
            (q.calib.S, q.actuator.A_eff, q.actuator.dA_eff_dy),
            (0.0703, 5.1e-4, -1.7e-3)
        );
        assert_eq!(
            origin.describe(),
            "displacement, force, area and thermal data"
        );
        assert!(origin.missing().is_empty());
    }

    /// Every parameter of the file's groups, changed from its default, goes
    /// through `to_toml` and `parse` unchanged (keys from the schema, not
    /// from the writer).
    #[test]
    fn every_schema_key_is_written_and_read_back() {
        let mut p = Params::<f64>::default();
        let specs: Vec<_> = SPECS.iter().filter(|s| TABLES.contains(&s.group)).collect();
        assert!(specs.len() >= 12, "{}", specs.len());
        for s in &specs {
            let changed = match p.get(s.name).unwrap() {
                ParamValue::Real(x) => ParamValue::Real(if x == 0.0 { 1e-9 } else { x * 1.0625 }),
                ParamValue::Bool(b) => ParamValue::Bool(!b),
                ParamValue::Spring(_) => ParamValue::Spring(estimator::estimator::SpringKind::OddPolynomial),
            };
            assert!(p.set(s.name, changed), "{}", s.name);
        }
        let text = to_toml(&p, &Provenance::default(), &[]);
        for s in &specs {
            let line = format!("\n{} = ", s.field);
            assert!(text.contains(&line), "{} is not written:\n{text}", s.name);
        }
        let mut q = Params::<f64>::default();
        parse(&text, &mut q).unwrap();
        assert_eq!(q, p, "{text}");
        assert_ne!(q, Params::<f64>::default());
    }

    #[test]
    fn the_default_file_says_it_holds_the_built_in_constants() {
        let mut p = Params::<f64>::default();
        match parse(&default_toml(), &mut p).unwrap() {
            Origin::Recorded(o) => {
                assert!(o.experiments.is_empty() && o.date.is_none());
                assert_eq!(o.missing(), ["displacement", "force", "area", "thermal"]);
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(p, Params::<f64>::default());
    }

    #[test]
    fn a_file_without_a_record_is_unrecorded() {
        let mut p = Params::<f64>::default();
        assert_eq!(
            parse("[calib]\nS = 0.06\n", &mut p).unwrap(),
            Origin::Unrecorded
        );
    }

    #[test]
    fn bad_records_and_areas_are_refused_naming_the_field() {
        let mut p = Params::<f64>::default();
        let cases = [
            (
                "[calibration]\nexperiments = [\"shaking\"]\n[calib]\n",
                "shaking",
            ),
            ("[calibration]\ndate = 2026\n[calib]\n", "calibration.date"),
            (
                "[calibration]\nwhen = \"now\"\n[calib]\n",
                "calibration.when",
            ),
            ("[calib]\n[actuator]\nA_eff = -1e-4\n", "actuator.A_eff"),
            // A_eff(y) = 4.9e-4 - 0.1 y is negative beyond y = 4.9 mm.
            ("[calib]\n[actuator]\ndA_eff_dy = -0.1\n", "actuator.dA_eff_dy"),
            ("[calib]\n[actuator]\ndA_eff_dy = \"steep\"\n", "actuator.dA_eff_dy"),
            ("[calib]\n[actuator]\nd = 0.02\n", "actuator.d"),
        ];
        for (text, field) in cases {
            let e = parse(text, &mut p).unwrap_err();
            assert!(e.contains(field), "{text}: {e}");
        }
        assert_eq!(p, Params::<f64>::default(), "nothing applied");
    }
}
