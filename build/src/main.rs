//! Packaging step: builds the FMU shared libraries for every platform they
//! ship for and writes `target/fmu/<modelIdentifier>.fmu` (FMI 2.0) and its
//! FMI 3.0 sibling `<modelIdentifier>-fmi3.fmu`, each holding one binary per
//! platform; today Mechanoreception and GripperPlant.
//! The gripper cell is packaged beside them as an SSP system,
//! `target/fmu/GraspCell.ssp` (see `ssp.rs`).
//!
//! Which crates are FMUs, and the model descriptions, documentation and
//! resources, come from the crates themselves ([`discover`]): a
//! `[package.metadata.fmu]` table, and a metadata symbol in the host build
//! of each library, so the package cannot disagree with the binary inside
//! it and a new FMU crate needs no change here. Zip entries use forward
//! slashes and a fixed timestamp, so the same sources give the same archive.
//!
//! Exit codes: 0 success, 1 bad data or a failed build (a calibration file
//! that does not parse, a missing binary, cargo failing), 2 bad usage (an
//! unknown option or target; clap's own code for usage errors).
use clap::Parser;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

mod discover;
mod platform;
mod ssp;

use platform::Platform;

/// One FMU to package.
pub struct Package {
    model_identifier: String,
    /// The library's crate name (`[lib] name`): cargo writes
    /// `lib<name>.so` or `<name>.dll` from it.
    lib_name: String,
    /// modelDescription.xml of the FMI 2.0 and of the FMI 3.0 package.
    model_description: String,
    model_description_fmi3: String,
    documentation: String,
    /// (path inside resources/, contents)
    resources: Vec<(String, Vec<u8>)>,
}

/// The version line: the crate version, and the git commit the tool was
/// built from when build.rs could ask git for one.
const VERSION: &str = env!("FMU_BUILD_VERSION");

/// Packages the Mechanoreception and GripperPlant FMUs as Co-Simulation
/// units for FMI 2.0 (`<Model>.fmu`) and FMI 3.0 (`<Model>-fmi3.fmu`), one
/// binary per platform in each (the same library serves both standards).
/// The FMUs are the workspace crates with a `[package.metadata.fmu]` table.
///
/// By default it cross-builds every shipped platform: linux64 and
/// aarch64-linux (linked by zig against glibc 2.17) and win64 (mingw-w64),
/// all stripped and free of build-machine paths. `--host-only` packages just
/// this machine's ordinary release build, which is fast.
///
/// Exit status: 0 success; 1 bad data or a failed build; 2 bad usage.
#[derive(Parser, Debug)]
#[command(name = "fmu-build", version = VERSION, about, long_about)]
struct Cli {
    /// Calibration file (TOML, as written by `mechano calibrate`) to bake into
    /// Mechanoreception.fmu as resources/calibration.toml (into every model
    /// packaged that ships that file). It is checked with the FMU's own
    /// parser first. Default: the paper's constants.
    #[arg(long, value_name = "FILE")]
    calibration: Option<PathBuf>,

    /// Directory the .fmu files are written to. Default: target/fmu in the
    /// workspace (or under $CARGO_TARGET_DIR).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,

    /// Rust target triple to build and package; repeat it (or separate with
    /// commas) for several. Each goes to the FMI platform folder its triple
    /// names (x86_64 Linux: linux64, x86_64 Windows: win64, aarch64 Linux:
    /// aarch64-linux; in the FMI 3.0 packages the platform tuples
    /// x86_64-linux, x86_64-windows, aarch64-linux). Default: x86_64-unknown-linux-gnu,
    /// x86_64-pc-windows-gnu, aarch64-unknown-linux-gnu.
    #[arg(long = "target", value_name = "TRIPLE", value_delimiter = ',', value_parser = Platform::from_triple_arg,
          conflicts_with = "host_only")]
    targets: Vec<Platform>,

    /// Package only this machine's platform, from the ordinary
    /// `cargo build --release` (debug info and the host's glibc kept):
    /// a fast build for development, not for shipping. Default: off.
    #[arg(long)]
    host_only: bool,

    /// Do not build; package the binaries that are already built (cargo
    /// metadata still lists the FMU crates). Default: off (cargo builds
    /// whatever is out of date).
    #[arg(long)]
    no_cargo: bool,

    /// Package only this FMU crate (the cargo package name, e.g.
    /// gripper-plant); repeat it for several. It may name an example that a
    /// plain run leaves out (`ship = false` in its [package.metadata.fmu]).
    /// Default: every crate with [package.metadata.fmu] that ships.
    #[arg(long = "package", short = 'p', value_name = "NAME")]
    packages: Vec<String>,
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("build/ lives in the workspace")
        .to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

fn cargo() -> Command {
    let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    cmd.current_dir(workspace_root());
    cmd
}

fn run_cargo(mut cmd: Command, what: &str) -> Result<(), String> {
    let status = cmd
        .status()
        .map_err(|e| format!("could not run cargo: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("cargo build of {what} failed ({status})"))
    }
}

/// The host's ordinary release build: the libraries this tool asks for the
/// packages' metadata, and that `--host-only` packages.
fn cargo_build_host(packages: &[&str]) -> Result<(), String> {
    let mut cmd = cargo();
    cmd.args(["build", "--release", "--quiet", "--lib"]);
    for p in packages {
        cmd.args(["-p", p]);
    }
    run_cargo(cmd, &format!("{packages:?}"))
}

/// One shipped platform: the libraries only, lean (see [`Platform::config`]).
fn cargo_build_target(p: &Platform, packages: &[&str]) -> Result<(), String> {
    let mut cmd = cargo();
    cmd.args([
        "build",
        "--release",
        "--quiet",
        "--lib",
        "--target",
        &p.triple,
    ]);
    for pkg in packages {
        cmd.args(["-p", pkg]);
    }
    for c in p.config(&workspace_root()) {
        cmd.args(["--config", &c]);
    }
    if let Some(zig) = p.zig_target() {
        cmd.env("ZIG_TARGET", zig)
            .env("ZIG_GLIBC", platform::GLIBC_BASELINE);
    }
    run_cargo(cmd, &format!("{packages:?} for {}", p.triple)).map_err(|e| {
        format!(
            "{e}; the cross toolchains come from scripts/setup.sh (rustup target add {}, its linker), \
             or package only this machine's platform with --host-only",
            p.triple
        )
    })
}

/// Where cargo wrote `pkg`'s library for `p` (`host`: the ordinary host build).
fn library_path(pkg: &Package, p: &Platform, host: bool) -> PathBuf {
    let dir = if host {
        target_dir().join("release")
    } else {
        target_dir().join(&p.triple).join("release")
    };
    dir.join(p.library_file(&pkg.lib_name))
}

/// The standard a package is written for. Both packages of a model hold the
/// same libraries (each exports the `fmi2*` and the `fmi3*` functions); they
/// differ in the model description, the platform folders and the file name
/// (`-fmi3` tells the FMI 3.0 one apart; the `modelIdentifier`, hence the
/// library's file name inside, is the same).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Standard {
    Fmi2,
    Fmi3,
}

impl Standard {
    fn folder(self, p: &Platform) -> &'static str {
        match self {
            Standard::Fmi2 => p.folder,
            Standard::Fmi3 => p.fmi3_tuple,
        }
    }

    fn file_name(self, model_identifier: &str) -> String {
        match self {
            Standard::Fmi2 => format!("{model_identifier}.fmu"),
            Standard::Fmi3 => format!("{model_identifier}-fmi3.fmu"),
        }
    }

    fn model_description(self, pkg: &Package) -> &str {
        match self {
            Standard::Fmi2 => &pkg.model_description,
            Standard::Fmi3 => &pkg.model_description_fmi3,
        }
    }
}

fn write_fmu(
    pkg: &Package,
    standard: Standard,
    platforms: &[Platform],
    host: bool,
    out_dir: &Path,
) -> Result<PathBuf, String> {
    use zip::write::SimpleFileOptions;
    let mut binaries = Vec::new();
    for p in platforms {
        let lib = library_path(pkg, p, host);
        let data =
            std::fs::read(&lib).map_err(|e| format!("{}: {e} (was it built?)", lib.display()))?;
        binaries.push((
            format!(
                "binaries/{}/{}.{}",
                standard.folder(p),
                pkg.model_identifier,
                p.extension()
            ),
            data,
        ));
    }
    std::fs::create_dir_all(out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let path = out_dir.join(standard.file_name(&pkg.model_identifier));
    let file = std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let mut entries: Vec<(String, &[u8], u32)> = vec![(
        "modelDescription.xml".into(),
        standard.model_description(pkg).as_bytes(),
        0o644,
    )];
    for (name, data) in &binaries {
        entries.push((name.clone(), data, 0o755));
    }
    entries.push((
        "documentation/index.html".into(),
        pkg.documentation.as_bytes(),
        0o644,
    ));
    for (name, data) in &pkg.resources {
        entries.push((format!("resources/{name}"), data, 0o644));
    }
    let zip_err = |e: zip::result::ZipError| format!("{}: {e}", path.display());
    for (name, data, mode) in entries {
        debug_assert!(!name.contains('\\'));
        zip.start_file(name, opts.unix_permissions(mode))
            .map_err(zip_err)?;
        zip.write_all(data)
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    zip.finish().map_err(zip_err)?;
    Ok(path)
}

fn run(cli: Cli) -> Result<(), String> {
    let host = cli.host_only;
    let platforms = if host {
        vec![Platform::from_triple(env!("FMU_BUILD_HOST")).map_err(|e| {
            format!("--host-only: this machine's platform is not one an FMU names: {e}")
        })?]
    } else if cli.targets.is_empty() {
        Platform::shipped()
    } else {
        cli.targets
    };
    let calibration = match &cli.calibration {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
            Some((p, text))
        }
        None => None,
    };
    let models = discover::select(discover::model_crates()?, &cli.packages)?;
    let names: Vec<&str> = models.iter().map(|m| m.package.as_str()).collect();
    if !cli.no_cargo {
        cargo_build_host(&names)?;
        if !host {
            for p in &platforms {
                cargo_build_target(p, &names)?;
            }
        }
    }
    let mut packages = Vec::new();
    for m in &models {
        let lib = discover::Loaded::open(m)?;
        let pkg = lib.package(m)?;
        packages.push((lib, pkg));
    }
    if let Some((file, text)) = &calibration {
        discover::replace_resource(&mut packages, "calibration.toml", file, text.as_bytes())?;
    }
    let out = cli.out.unwrap_or_else(|| target_dir().join("fmu"));
    for (_, pkg) in &packages {
        for standard in [Standard::Fmi2, Standard::Fmi3] {
            let path = write_fmu(pkg, standard, &platforms, host, &out)?;
            let folders: Vec<&str> = platforms.iter().map(|p| standard.folder(p)).collect();
            println!("wrote {} ({})", path.display(), folders.join(", "));
        }
    }
    // The gripper cell as an SSP system, from the FMI 2.0 packages just
    // written; only when both of its FMUs were (`--package` may pick others).
    let built = |id: &str| packages.iter().any(|(_, p)| p.model_identifier == id);
    let components = [ssp::PLANT.1, ssp::ESTIMATOR.1].map(|f| f.trim_end_matches(".fmu"));
    if components.iter().all(|id| built(id)) {
        println!("wrote {}", ssp::write_grasp_cell(&out)?.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    // clap exits with 2 on bad usage and 0 for --help/--version.
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}
