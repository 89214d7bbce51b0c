//! The packaging metadata of a model (protocol: the `fmu-metadata` crate):
//! what `fmu-build` puts beside the shared library, answered by the library
//! itself. It lives here because this crate knows both standards' model
//! descriptions.
use fmi2::Model;
use fmu_metadata::{Query, Standard};

/// The answer to one packaging query for `M`; `None` for a query this
/// version does not serve. Hand it to [`fmu_metadata::export_metadata!`]:
///
/// ```ignore
/// fmu_metadata::export_metadata!(fmi3::package_metadata::<Plant>);
/// ```
pub fn package_metadata<M: Model>(query: Query, input: &[u8]) -> Option<Result<Vec<u8>, String>> {
    let text = |r: Result<String, String>| r.map(String::into_bytes);
    Some(match query {
        Query::ModelIdentifier => Ok(M::INFO.model_identifier.as_bytes().to_vec()),
        Query::ModelDescription(Standard::Fmi2) => text(fmi2::xml::model_description::<M>()),
        Query::ModelDescription(Standard::Fmi3) => text(crate::xml::model_description::<M>()),
        Query::Documentation => text(fmi2::docs::index_html::<M>()),
        Query::Resources => {
            let names: Vec<&str> = M::default_resources().iter().map(|(n, _)| *n).collect();
            Ok(names.join("\n").into_bytes())
        }
        Query::Resource(name) => M::default_resources()
            .into_iter()
            .find(|(n, _)| *n == name)
            .map(|(_, data)| data)
            .ok_or_else(|| format!("resources/{name} is not a default resource of {}", M::INFO.model_identifier)),
        Query::CheckResource(name) => M::check_resource(name, input).map(|()| Vec::new()),
    })
}
