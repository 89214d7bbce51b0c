//! fmu-build's command line as a user meets it: the help names and explains
//! every option, --version says what was built, a misspelled flag gets a
//! suggestion, and the exit codes are the documented ones (0 success, 1 bad
//! data, 2 bad usage).
use std::process::{Command, Output};

fn fmu_build(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fmu-build"))
        .args(args)
        .output()
        .expect("fmu-build runs")
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn help_explains_every_option() {
    let o = fmu_build(&["--help"]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}");
    // clap's long help: one block per option, separated by blank lines.
    let block = |option: &str| -> String {
        out.split("\n\n")
            .map(|b| b.strip_prefix("Options:\n").unwrap_or(b))
            .find(|b| {
                b.trim_start()
                    .lines()
                    .next()
                    .is_some_and(|l| l.starts_with('-') && l.contains(option))
            })
            .unwrap_or_else(|| panic!("--help does not mention {option}:\n{out}"))
            .to_owned()
    };
    for (option, says) in [
        ("--calibration <FILE>", "resources/calibration.toml"),
        ("--out <DIR>", "target/fmu"),
        ("--target <TRIPLE>", "x86_64-pc-windows-gnu"),
        ("--host-only", "development"),
        ("--no-cargo", "already built"),
        ("--package <NAME>", "ship = false"),
        ("--version", "version"),
        ("--help", "help"),
    ] {
        let b = block(option);
        assert!(
            b.contains(says),
            "the help of {option} does not say {says:?}:\n{b}"
        );
    }
    // Every option's help gives its default.
    for option in [
        "--calibration",
        "--out",
        "--target",
        "--host-only",
        "--no-cargo",
        "--package",
    ] {
        assert!(
            block(option).contains("Default:"),
            "{option} has no default in its help"
        );
    }
    assert!(
        out.contains("Exit status: 0 success; 1 bad data or a failed build; 2 bad usage"),
        "{out}"
    );
}

#[test]
fn version_names_the_crate_version() {
    let o = fmu_build(&["--version"]);
    let (out, _) = text(&o);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        out.starts_with(&format!("fmu-build {}", env!("CARGO_PKG_VERSION"))),
        "{out}"
    );
    // Built inside the git checkout, so the commit is known.
    if std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.git")).exists() {
        assert!(out.contains(" (git "), "{out}");
    }
}

#[test]
fn a_misspelled_flag_gets_a_suggestion_and_exit_code_2() {
    let o = fmu_build(&["--calibraton", "x.toml"]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("'--calibraton'") && err.contains("similar argument exists: '--calibration'"),
        "{err}"
    );
    let o = fmu_build(&["--host-onyl"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("'--host-only'"));
}

#[test]
fn an_unknown_target_is_bad_usage_naming_it() {
    let o = fmu_build(&["--target", "riscv64gc-unknown-linux-gnu", "--no-cargo"]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("'riscv64gc-unknown-linux-gnu'"), "{err}");
    let o = fmu_build(&["--host-only", "--target", "x86_64-pc-windows-gnu"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "--host-only and --target exclude each other"
    );
}

#[test]
fn a_missing_calibration_file_is_bad_data_naming_it() {
    let dir = std::env::temp_dir().join(format!("fmu-build-cli-{}", std::process::id()));
    let missing = dir.join("no-such-calibration.toml");
    let o = fmu_build(&[
        "--no-cargo",
        "--calibration",
        missing.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.starts_with("fmu-build: ") && err.contains("no-such-calibration.toml"),
        "{err}"
    );
    assert!(
        !dir.join("Mechanoreception.fmu").exists(),
        "nothing is written on bad data"
    );
}

#[test]
fn a_package_that_is_not_an_fmu_crate_is_bad_data_listing_the_fmu_crates() {
    let dir = std::env::temp_dir().join(format!("fmu-build-cli-pkg-{}", std::process::id()));
    let o = fmu_build(&[
        "--no-cargo",
        "--host-only",
        "--package",
        "mechanoreception-estimator",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    // The estimator is a workspace crate without [package.metadata.fmu]; the
    // message lists the crates that have one, found by cargo metadata.
    assert!(
        err.starts_with("fmu-build: --package mechanoreception-estimator: not a crate with [package.metadata.fmu]")
            && err.contains("mechanoreception-fmu")
            && err.contains("gripper-plant"),
        "{err}"
    );
    assert!(!dir.exists(), "nothing is written on bad data");
}
