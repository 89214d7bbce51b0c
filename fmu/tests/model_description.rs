//! The checked-in `fmu/modelDescription.xml` must be exactly what the
//! variable table generates, and the table must cover every estimator
//! parameter with the right wiring.
use mechanoreception::variables::VARIABLES;
use mechanoreception::Mechanoreception;
use std::collections::BTreeMap;

#[test]
fn checked_in_model_description_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription.xml");
    let generated = mechanoreception::model_description_xml();
    conformance::assert_generated_file_is_current(
        &path,
        &generated,
        "-p mechanoreception-fmu --test model_description",
    );
}

/// `Params` flattened to dotted keys (serde, independent of the table).
fn flatten(prefix: &str, v: &toml::Value, out: &mut BTreeMap<String, toml::Value>) {
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, v, out);
            }
        }
        other => {
            out.insert(prefix.to_owned(), other.clone());
        }
    }
}

fn params_of(m: &Mechanoreception) -> BTreeMap<String, toml::Value> {
    let mut out = BTreeMap::new();
    flatten("", &toml::Value::try_from(m.params).unwrap(), &mut out);
    out
}

#[test]
fn every_estimator_parameter_has_exactly_one_variable() {
    let defaults = fmi2::default_model::<Mechanoreception>().unwrap();
    let fields: Vec<String> = params_of(&defaults).into_keys().collect();
    let mut params: Vec<String> = VARIABLES
        .iter()
        .filter(|v| v.causality == fmi2::Causality::Parameter)
        .map(|v| v.name.to_owned())
        .collect();
    params.sort();
    assert_eq!(
        params, fields,
        "parameters in the table vs fields of estimator::Params"
    );
}

#[test]
fn every_parameter_setter_writes_its_own_field() {
    let defaults = fmi2::default_model::<Mechanoreception>().unwrap();
    let before = params_of(&defaults);
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == fmi2::Causality::Parameter)
    {
        let mut m = defaults.clone();
        let expected = match &v.access {
            fmi2::Access::Real {
                set: Some(set),
                get,
            } => {
                let x = 1234.5 + v.vr as f64;
                set(&mut m, x);
                assert_eq!(get(&m), x, "{}", v.name);
                toml::Value::Float(x)
            }
            fmi2::Access::Boolean {
                set: Some(set),
                get,
            } => {
                let x = !get(&m);
                set(&mut m, x);
                assert_eq!(get(&m), x, "{}", v.name);
                toml::Value::Boolean(x)
            }
            fmi2::Access::Integer {
                set: Some(set),
                get,
            } => {
                // calib.spring_model: 0 -> "Linear", 2 -> "OddPolynomial".
                set(&mut m, 2);
                assert_eq!(get(&m), 2, "{}", v.name);
                toml::Value::String("OddPolynomial".into())
            }
            _ => panic!("{} has no setter", v.name),
        };
        let after = params_of(&m);
        for (k, old) in &before {
            if k == v.name {
                assert_eq!(after[k], expected, "{} wrote the wrong value", v.name);
            } else {
                assert_eq!(&after[k], old, "setting {} changed {k}", v.name);
            }
        }
    }
}

#[test]
fn start_values_are_the_estimator_defaults() {
    let xml = mechanoreception::model_description_xml();
    let defaults = params_of(&fmi2::default_model::<Mechanoreception>().unwrap());
    for (k, v) in defaults {
        let start = match v {
            toml::Value::Float(x) => fmi2::variables::format_real(x),
            toml::Value::Boolean(b) => b.to_string(),
            toml::Value::String(s) => match s.as_str() {
                "Linear" => "0".into(),
                "Analytic" => "1".into(),
                _ => "2".into(),
            },
            other => panic!("{k} = {other:?}"),
        };
        let at = xml
            .find(&format!("name=\"{k}\""))
            .unwrap_or_else(|| panic!("{k} missing"));
        let element = &xml[at..at + xml[at..].find("</ScalarVariable>").unwrap()];
        assert!(
            element.contains(&format!("start=\"{start}\"")),
            "{k}: expected start {start} in {element}"
        );
    }
    // Inputs start at rest (atmosphere), pointing down.
    assert!(xml.contains("<Real unit=\"Pa\" displayUnit=\"kPa\" start=\"101325\"/>"));
    assert!(xml.contains("<Real min=\"-1\" max=\"1\" start=\"1\"/>"));
}

#[test]
fn documentation_page_covers_the_table() {
    let html = mechanoreception::documentation_html();
    for v in VARIABLES.iter() {
        assert!(
            html.contains(&format!("<code>{}</code>", v.name)),
            "{}",
            v.name
        );
    }
    assert!(html.contains("Mechanoreception for Soft Robots via Intuitive Body Cues"));
    assert!(html.contains(&mechanoreception::guid()));
    assert!(html.contains("momentum observer"));
}
