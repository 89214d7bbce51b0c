//! Which crates are FMUs and what goes into each package, found from the
//! crates themselves: this tool keeps no list of models.
//!
//! - A workspace crate is an FMU when its `Cargo.toml` has a
//!   `[package.metadata.fmu]` table (read with `cargo metadata`). The table
//!   may say `ship = false`: an example that is packaged only when named with
//!   `--package`, so that a plain `fmu-build` writes what users get.
//! - The library's file name comes from the crate's `cdylib` target (`[lib]
//!   name`).
//! - Everything else (the model identifier, both model descriptions, the
//!   documentation, the default resources, the check of a replacement
//!   resource) is asked from the host build of that library through its
//!   `fmu_build_metadata` symbol (crate `fmu-metadata`), so it comes from the
//!   same source as every binary in the package. Cross-built binaries are
//!   never loaded.
use crate::{target_dir, workspace_root, Package};
use cargo_metadata::{MetadataCommand, TargetKind};
use fmu_metadata::{Query, Standard};
use std::path::{Path, PathBuf};

/// A crate that builds an FMU library.
#[derive(Clone, Debug)]
pub struct ModelCrate {
    /// The cargo package name (what `--package` and `cargo -p` take).
    pub package: String,
    /// The library's crate name: cargo writes `lib<name>.so` or `<name>.dll`.
    pub lib_name: String,
    /// Whether a plain `fmu-build` packages it (`ship`, default true).
    pub ship: bool,
}

/// Every FMU crate of the workspace, in the workspace's member order.
pub fn model_crates() -> Result<Vec<ModelCrate>, String> {
    let mut cmd = MetadataCommand::new();
    cmd.manifest_path(workspace_root().join("Cargo.toml")).no_deps();
    if let Ok(cargo) = std::env::var("CARGO") {
        cmd.cargo_path(cargo);
    }
    let meta = cmd
        .exec()
        .map_err(|e| format!("cargo metadata (to find the FMU crates): {e}"))?;
    let mut found = Vec::new();
    for pkg in meta.workspace_packages() {
        let Some(table) = pkg.metadata.get("fmu") else {
            continue;
        };
        let ship = match table.get("ship") {
            None => true,
            Some(v) => v.as_bool().ok_or_else(|| {
                format!(
                    "{}: package.metadata.fmu.ship = {v} must be true or false",
                    pkg.manifest_path
                )
            })?,
        };
        let lib = pkg
            .targets
            .iter()
            .find(|t| t.kind.contains(&TargetKind::CDyLib))
            .ok_or_else(|| {
                format!(
                    "{}: has [package.metadata.fmu] but no cdylib target (crate-type = [\"cdylib\", …] in [lib])",
                    pkg.manifest_path
                )
            })?;
        found.push(ModelCrate {
            package: pkg.name.to_string(),
            // The target name keeps a default name's hyphens; the file does not.
            lib_name: lib.name.replace('-', "_"),
            ship,
        });
    }
    Ok(found)
}

/// The crates to package: those named, or every shipped one.
pub fn select(all: Vec<ModelCrate>, names: &[String]) -> Result<Vec<ModelCrate>, String> {
    if names.is_empty() {
        return Ok(all.into_iter().filter(|m| m.ship).collect());
    }
    let known = || {
        all.iter()
            .map(|m| m.package.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut chosen: Vec<ModelCrate> = Vec::new();
    for name in names {
        let m = all.iter().find(|m| &m.package == name).ok_or_else(|| {
            format!(
                "--package {name}: not a crate with [package.metadata.fmu] (the FMU crates: {})",
                known()
            )
        })?;
        if !chosen.iter().any(|c| c.package == m.package) {
            chosen.push(m.clone());
        }
    }
    Ok(chosen)
}

/// Where the host's ordinary release build writes `lib_name`'s library.
fn host_library(lib_name: &str) -> PathBuf {
    target_dir().join("release").join(format!(
        "{}{lib_name}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ))
}

/// The host library of one model crate, loaded, with its metadata entry.
pub struct Loaded {
    path: PathBuf,
    // Never unloaded: `entry` points into it, and a Rust library that has
    // registered thread-local destructors must not be unmapped under them.
    _lib: std::mem::ManuallyDrop<libloading::Library>,
    entry: fmu_metadata::Entry,
}

impl Loaded {
    pub fn open(m: &ModelCrate) -> Result<Loaded, String> {
        let path = host_library(&m.lib_name);
        if !path.is_file() {
            return Err(format!("{}: no such library (was it built?)", path.display()));
        }
        // SAFETY: loading runs the library's initialisers; it is the
        // workspace's own FMU library, built by the cargo run just before,
        // whose only initialisers are Rust's.
        let lib = unsafe { libloading::Library::new(&path) }
            .map_err(|e| format!("{}: cannot be loaded: {e}", path.display()))?;
        // SAFETY: the symbol's type is the one `export_metadata!` defines.
        let entry: fmu_metadata::Entry = unsafe { lib.get::<fmu_metadata::Entry>(fmu_metadata::SYMBOL) }
            .map(|s| *s)
            .map_err(|e| {
                format!(
                    "{}: does not export fmu_build_metadata ({e}); add fmu_metadata::export_metadata!(…) to the crate {}",
                    path.display(),
                    m.package
                )
            })?;
        Ok(Loaded {
            path,
            _lib: std::mem::ManuallyDrop::new(lib),
            entry,
        })
    }

    fn ask(&self, query: Query, input: &[u8]) -> Result<Vec<u8>, String> {
        // SAFETY: `entry` came from `SYMBOL` of the library `self` keeps loaded.
        match unsafe { fmu_metadata::ask(self.entry, &query, input) } {
            Ok(Some(data)) => Ok(data),
            Ok(None) => Err(format!(
                "{}: does not answer {} (built from an older fmu-metadata?)",
                self.path.display(),
                query.text()
            )),
            Err(e) => Err(format!("{}: {}: {e}", self.path.display(), query.text())),
        }
    }

    fn ask_text(&self, query: Query) -> Result<String, String> {
        String::from_utf8(self.ask(query, &[])?)
            .map_err(|e| format!("{}: {}: not UTF-8: {e}", self.path.display(), query.text()))
    }

    /// Checks `contents` as `resources/<name>` with the model's own reader.
    pub fn check_resource(&self, name: &str, contents: &[u8]) -> Result<(), String> {
        // SAFETY: as in `ask`.
        match unsafe { fmu_metadata::ask(self.entry, &Query::CheckResource(name), contents) } {
            Ok(_) => Ok(()),
            Err(e) => Err(e),
        }
    }

    /// What goes beside the binaries of this model's packages.
    pub fn package(&self, m: &ModelCrate) -> Result<Package, String> {
        let names = self.ask_text(Query::Resources)?;
        let mut resources = Vec::new();
        for name in names.lines().filter(|n| !n.is_empty()) {
            resources.push((name.to_owned(), self.ask(Query::Resource(name), &[])?));
        }
        Ok(Package {
            model_identifier: self.ask_text(Query::ModelIdentifier)?,
            lib_name: m.lib_name.clone(),
            model_description: self.ask_text(Query::ModelDescription(Standard::Fmi2))?,
            model_description_fmi3: self.ask_text(Query::ModelDescription(Standard::Fmi3))?,
            documentation: self.ask_text(Query::Documentation)?,
            resources,
        })
    }
}

/// Replaces `resources/<name>` of every package that ships one by default
/// with `contents`, after each model's own check; an error when none does.
pub fn replace_resource(
    packages: &mut [(Loaded, Package)],
    name: &str,
    file: &Path,
    contents: &[u8],
) -> Result<(), String> {
    let mut taken = false;
    for (lib, pkg) in packages.iter_mut() {
        if let Some(slot) = pkg.resources.iter_mut().find(|(n, _)| n == name) {
            lib.check_resource(name, contents)
                .map_err(|e| format!("{}: {e}", file.display()))?;
            slot.1 = contents.to_vec();
            taken = true;
        }
    }
    if taken {
        Ok(())
    } else {
        let ids: Vec<&str> = packages.iter().map(|(_, p)| p.model_identifier.as_str()).collect();
        Err(format!(
            "{}: none of the models packaged ({}) ships resources/{name}",
            file.display(),
            ids.join(", ")
        ))
    }
}
