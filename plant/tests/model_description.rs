//! The checked-in `plant/modelDescription.xml` must be exactly what the
//! variable table generates, and the table must cover every parameter.
use gripper_plant::fmu::VARIABLES;

#[test]
fn checked_in_model_description_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription.xml");
    let generated = gripper_plant::model_description_xml();
    conformance::assert_generated_file_is_current(
        &path,
        &generated,
        "-p gripper-plant --test model_description",
    );
    assert!(generated.contains(r#"modelIdentifier="GripperPlant""#));
}

/// Every field of `PlantParams` appears once in the table: the table's
/// parameter names are exactly the field paths (with the bellows geometry
/// flattened into `bellows.*`).
#[test]
fn every_parameter_has_one_row() {
    fn paths(v: &serde_json::Value, prefix: &str, out: &mut Vec<String>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    let name = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    paths(x, &name, out);
                }
            }
            _ => out.push(prefix.replace("bellows.geometry.", "bellows.")),
        }
    }
    let mut fields = Vec::new();
    paths(
        &serde_json::to_value(gripper_plant::PlantParams::default()).unwrap(),
        "",
        &mut fields,
    );
    fields.sort();
    let mut rows: Vec<String> = VARIABLES
        .iter()
        .filter(|v| v.causality == fmi2::Causality::Parameter)
        .map(|v| v.name.to_string())
        .collect();
    rows.sort();
    assert_eq!(rows, fields);
}
