//! The committed C header is what cbindgen generates from the current source.
//!
//! cbindgen runs here as a library (a dev-dependency) rather than as a build
//! script, so normal builds need neither cbindgen nor write access to the
//! source tree. When the API changes this test fails; regenerate with
//! `MECH_UPDATE_HEADER=1 cargo test -p mechanoreception-capi --test header`
//! and commit `capi/include/mechanoreception.h`.
use std::path::Path;

fn generate() -> String {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    // The functions live in capi-core (shared with mcu/); the header and its
    // configuration stay with the C library here.
    let bindings = cbindgen::Builder::new()
        .with_crate(dir.join("../capi-core"))
        .with_config(config)
        .generate()
        .expect("cbindgen could not parse the crate");
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("header is UTF-8")
}

#[test]
fn committed_header_matches_the_source() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/mechanoreception.h");
    let fresh = generate();
    if std::env::var_os("MECH_UPDATE_HEADER").is_some() {
        std::fs::write(&path, &fresh).expect("write header");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "{} is out of date with capi-core/src/ffi.rs; regenerate it with\n  \
         MECH_UPDATE_HEADER=1 cargo test -p mechanoreception-capi --test header\n\
         and commit the result",
        path.display()
    );
}

#[test]
fn header_declares_the_whole_api() {
    // Independent of cbindgen's choices: what a C caller relies on must be there.
    let h = generate();
    for name in [
        "mech_params_default",
        "mech_params_check",
        "mech_params_check_f32",
        "mech_error_message",
        "mech_estimator_size",
        "mech_estimator_align",
        "mech_estimator_init",
        "mech_estimator_step",
        "mech_estimator_tare",
        "mech_estimator_reset",
        "mech_estimator_f32_size",
        "mech_estimator_f32_align",
        "mech_estimator_f32_init",
        "mech_estimator_f32_step",
        "mech_estimator_f32_tare",
        "mech_estimator_f32_reset",
        "mech_estimator_storage",
        "MECH_ERR_INVALID_PARAMS",
        "MECH_SPRING_ODD_POLYNOMIAL",
    ] {
        assert!(h.contains(name), "header lacks {name}");
    }
    assert!(
        !h.contains("Slot"),
        "internal types must stay out of the header"
    );
}
