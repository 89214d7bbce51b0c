//! The command line itself: help at every level that names every option with
//! its unit or default, --version, suggestions for misspelled flags, the
//! documented exit codes (0 success, 1 bad data, 2 bad usage), completions,
//! and the README's `mechano` command lines, read from the README.
use std::path::{Path, PathBuf};
use std::process::Command;

fn run(args: &[&str], cwd: &Path) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mechano")).args(args).current_dir(cwd).output().unwrap();
    (
        out.status.code().expect("exited, not killed"),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// A fresh folder for one test, removed when the test ends (pass or fail):
/// each run used to leave seven folders in the system's temp dir.
struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn tmp(name: &str) -> Scratch {
    let p = std::env::temp_dir().join(format!("mechano-clitest-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    Scratch(p)
}

/// Every option of `mechano calibrate`, with a word its help must contain
/// (its unit, its default or its values).
const CALIBRATE_OPTIONS: &[(&str, &str)] = &[
    ("--displacement", "P2 [kPa_g], y [mm]"),
    ("--displacement-active", "P1 [kPa_g], y [mm]"),
    ("--force", "y [mm], F [N]"),
    ("--area", "y [mm], P1 [kPa_g], P2 [kPa_g], F [N]"),
    ("--thermal", "t [s], P2 [kPa_g]"),
    ("--fingertip", "y [mm], x_f [mm]"),
    ("--out", "[default: calibration.toml]"),
    ("--plot-dir", "Default: the folder of --out"),
    ("--p-atm", "[default: 101325]"),
    ("--stroke", "mm"),
    ("--order", "[default: 5]"),
    ("--tare-at-init", "Default: true"),
];

#[test]
fn help_at_every_level_names_every_option() {
    let d = tmp("help");
    for args in [&["--help"][..], &["help"], &["-h"]] {
        let (code, out, _) = run(args, &d);
        assert_eq!(code, 0, "{args:?}");
        for word in ["calibrate", "completions", "--version", "Exit codes", "2  bad usage"] {
            assert!(out.contains(word), "{args:?} lacks {word}: {out}");
        }
    }
    for args in [&["calibrate", "--help"][..], &["help", "calibrate"]] {
        let (code, out, _) = run(args, &d);
        assert_eq!(code, 0, "{args:?}");
        // clap wraps long help lines; compare with single spaces.
        let flat = out.split_whitespace().collect::<Vec<_>>().join(" ");
        let flat = &flat[flat.find("Options:").expect("an Options section")..];
        for (opt, word) in CALIBRATE_OPTIONS {
            let at = flat.find(&format!("{opt} <")).unwrap_or_else(|| panic!("{opt} missing: {out}"));
            // The option's section ends where the next option is introduced ("--name <").
            let next = flat[at + 2..]
                .match_indices(" --")
                .map(|(n, _)| at + 2 + n)
                .find(|&n| flat[n + 1..].split(' ').nth(1).is_some_and(|w| w.starts_with('<')))
                .unwrap_or(flat.len());
            assert!(flat[at..next].contains(word), "{opt}'s help lacks '{word}': {}", &flat[at..next]);
        }
        assert!(flat.contains("1 bad data"), "{out}");
    }
    let (code, out, _) = run(&["completions", "--help"], &d);
    assert_eq!(code, 0);
    assert!(out.contains("<SHELL>") && out.contains("bash"), "{out}");
}

#[test]
fn version_gives_the_crate_version_and_the_commit() {
    let (code, out, _) = run(&["--version"], &tmp("version"));
    assert_eq!(code, 0);
    assert!(out.starts_with(&format!("mechano {}", env!("CARGO_PKG_VERSION"))), "{out}");
    let git = Command::new("git").args(["rev-parse", "--short=12", "HEAD"]).current_dir(env!("CARGO_MANIFEST_DIR")).output();
    if let Some(g) = git.ok().filter(|g| g.status.success()) {
        let commit = String::from_utf8_lossy(&g.stdout).trim().to_string();
        assert!(out.contains(&format!("(git {commit})")), "{out} should name {commit}");
    }
    let (code, sub, _) = run(&["calibrate", "--version"], &tmp("version"));
    // The subcommand is named "mechano-calibrate", with the same version.
    assert_eq!(code, 0);
    assert_eq!(sub.trim().strip_prefix("mechano-calibrate"), out.trim().strip_prefix("mechano"), "{sub}");
}

#[test]
fn a_misspelled_flag_gets_a_suggestion_and_exit_code_2() {
    let d = tmp("typo");
    for (typo, right) in [("--forc", "--force"), ("--plotdir", "--plot-dir"), ("--displacment", "--displacement")] {
        let (code, _, err) = run(&["calibrate", typo, "x.csv"], &d);
        assert_eq!(code, 2, "{typo}: {err}");
        assert!(err.contains(&format!("'{right}'")), "{typo}: no suggestion of {right}: {err}");
    }
    let (code, _, err) = run(&["calibrat"], &d);
    assert_eq!(code, 2);
    assert!(err.contains("'calibrate'"), "{err}");
}

#[test]
fn exit_codes_are_the_documented_ones() {
    let d = tmp("codes");
    std::fs::write(d.join("bad.csv"), "y [mm],F [N]\n1,2\n2,abc\n").unwrap();
    std::fs::write(d.join("file"), "").unwrap();
    let usage: &[&[&str]] = &[
        &[],                                                 // no command
        &["calibrate"],                                      // no experiment
        &["calibrate", "--force"],                           // missing value
        &["calibrate", "--force", "missing.csv"],            // unreadable input
        &["calibrate", "--force", "."],                      // a folder for a file
        &["calibrate", "--force", "bad.csv", "--order", "4"], // a value not allowed
        &["calibrate", "--force", "bad.csv", "--p-atm", "-1"],
        &["calibrate", "--force", "bad.csv", "--tare-at-init", "yes"],
        &["calibrate", "--force", "bad.csv", "--out", "."],  // a folder for --out
        &["calibrate", "--force", "bad.csv", "--plot-dir", "file"], // a file for a folder
        &["calibrate", "--force", "bad.csv", "--plot-dir", "file/plots"],
        &["completions", "tcsh-ish"],
    ];
    for args in usage {
        let (code, _, err) = run(args, &d);
        assert_eq!(code, 2, "{args:?}: {err}");
    }
    // The path that is wrong is named.
    let (_, _, err) = run(&["calibrate", "--force", "missing.csv"], &d);
    assert!(err.contains("missing.csv"), "{err}");
    let (_, _, err) = run(&["calibrate", "--force", "bad.csv", "--plot-dir", "file/plots"], &d);
    assert!(err.contains("'file' is not a folder"), "{err}");
    // Bad data: 1, with file, line and column.
    let (code, _, err) = run(&["calibrate", "--force", "bad.csv"], &d);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("bad.csv: line 3, column 2: 'abc' is not a number"), "{err}");
    assert!(!d.join("calibration.toml").exists());
}

#[test]
fn completions_cover_the_options() {
    let (code, out, _) = run(&["completions", "bash"], &tmp("compl"));
    assert_eq!(code, 0);
    for (opt, _) in CALIBRATE_OPTIONS {
        assert!(out.contains(opt), "{opt} not completed");
    }
}

/// The `mechano` command lines of the README's code blocks, continuation
/// lines joined, as argument vectors after the program name.
fn readme_mechano_commands() -> Vec<Vec<String>> {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md")).unwrap();
    let mut cmds = Vec::new();
    let mut in_block = false;
    let mut joined = String::new();
    for line in readme.lines() {
        if line.trim_start().starts_with("```") {
            in_block = !in_block;
            continue;
        }
        if !in_block {
            continue;
        }
        let line = line.split(" # ").next().unwrap_or("").trim();
        if let Some(head) = line.strip_suffix('\\') {
            joined += head;
            joined.push(' ');
            continue;
        }
        joined += line;
        let words: Vec<String> = joined.split_whitespace().map(str::to_string).collect();
        joined.clear();
        let start = if words.starts_with(&["cargo".into(), "run".into()]) && words.iter().any(|w| w == "mechano") {
            words.iter().position(|w| w == "--").map(|i| i + 1)
        } else if words.first().map(String::as_str) == Some("mechano") {
            Some(1)
        } else {
            None
        };
        if let Some(i) = start {
            cmds.push(words[i..].to_vec());
        }
    }
    cmds
}

#[test]
fn the_readmes_command_lines_parse() {
    let cmds = readme_mechano_commands();
    assert!(cmds.iter().any(|c| c.first().map(String::as_str) == Some("calibrate")), "{cmds:?}");
    for args in cmds {
        let d = tmp("readme");
        // Every file the command reads exists (empty: bad data, not bad usage).
        for w in args.windows(2) {
            if ["--displacement", "--displacement-active", "--force", "--area", "--thermal", "--fingertip"].contains(&w[0].as_str()) {
                std::fs::write(d.join(&w[1]), "").unwrap();
            }
        }
        let argv: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, _, err) = run(&argv, &d);
        assert_ne!(code, 2, "the README's `mechano {}` does not parse: {err}", args.join(" "));
    }
}

/// The linkage's x_f(y) of the drawing with R and y_C changed, from the
/// estimator's own A7 (the fit's model): the tool must give them back.
fn fingertip_csv(r_scale: f64, yc_scale: f64, zero: f64) -> String {
    let nominal = estimator::Params::<f64>::default().linkage;
    let l = estimator::kinematics::Linkage { R: nominal.R * r_scale, y_C: nominal.y_C * yc_scale, ..nominal };
    let fixed = l.fixed_angles();
    let mut s = String::from("y [mm],x_f [mm]\n");
    for k in -8..=9 {
        let y = k as f64 * 1e-3;
        let x = l.point_of_y(&fixed, y).unwrap().x_f(&l) - zero;
        s += &format!("{},{:.6}\n", y * 1e3, x * 1e3);
    }
    s
}

#[test]
fn the_fingertip_file_gives_the_linkage_in_the_calibration() {
    let d = tmp("fingertip");
    std::fs::write(d.join("fingertip.csv"), fingertip_csv(1.005, 0.996, 0.0123)).unwrap();
    let (code, out, err) = run(&["calibrate", "--fingertip", "fingertip.csv", "--out", "cal.toml"], &d);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("fingertip: R = 20.1000") && out.contains("(+0.50 %)"), "{out}");
    assert!(d.join("calibration_fingertip.png").exists());
    let text = std::fs::read_to_string(d.join("cal.toml")).unwrap();
    let mut p = estimator::Params::<f64>::default();
    mechanoreception::calibration_file::parse(&text, &mut p).unwrap();
    assert!((p.linkage.R / 0.0201 - 1.0).abs() < 1e-6, "{text}");
    assert!((p.linkage.y_C / (0.022360679774997897 * 0.996) - 1.0).abs() < 1e-6, "{text}");
    assert!(text.contains("experiments = [\"fingertip\"]"), "{text}");

    // A file in the wrong units (metres written as millimetres) is refused,
    // naming what to check, and nothing is written.
    let bad = fingertip_csv(1.0, 1.0, 0.0).replace("x_f [mm]", "x_f [m]");
    std::fs::write(d.join("bad.csv"), bad).unwrap();
    let (code, _, err) = run(&["calibrate", "--fingertip", "bad.csv", "--out", "bad.toml"], &d);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("bad.csv") && (err.contains("from the drawing") || err.contains("beyond the reach")), "{err}");
    assert!(!d.join("bad.toml").exists());
}
