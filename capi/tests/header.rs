//! The committed C header is what cbindgen generates from the current source.
//!
//! cbindgen runs here as a library (a dev-dependency) rather than as a build
//! script, so normal builds need neither cbindgen nor write access to the
//! source tree. When the API changes this test fails; regenerate with
//! `MECH_UPDATE_HEADER=1 cargo test -p mechanoreception-capi --test header`
//! and commit `capi/include/mechanoreception.h`.
//!
//! The parameter structs are generated from the estimator's schema by a
//! macro (`capi-core/src/params_c.rs`), which cbindgen cannot expand; it
//! reads their source text, `PARAMS_C_SOURCE`, from a file written here, and
//! `header_layout_is_the_compiled_layout` checks with gcc that the header
//! lays out every parameter where the compiled struct has it.
use std::path::{Path, PathBuf};
use std::process::Command;

/// A scratch directory of this test under target/.
fn scratch() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().unwrap().join("header-test");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn generate() -> String {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    // Each test thread writes its own copy (the tests run in parallel).
    let thread = format!("{:?}", std::thread::current().id());
    let name: String = thread.chars().filter(char::is_ascii_alphanumeric).collect();
    let params = scratch().join(format!("params_c_{name}.rs"));
    std::fs::write(&params, mechanoreception_capi::PARAMS_C_SOURCE).unwrap();
    // The functions live in capi-core (shared with mcu/); the header and its
    // configuration stay with the C library here.
    let bindings = cbindgen::Builder::new()
        .with_src(&params)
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
        "{} is out of date with capi-core (ffi.rs, params_c.rs); regenerate it with\n  \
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

/// What a C compiler makes of the committed header is the layout Rust
/// compiled: every parameter's field at the same offset with the same size,
/// and `mech_params` of the same size. Independent of how the header was
/// written; it fails for a parameter missing from the header, reordered, or
/// of another type.
#[test]
fn header_layout_is_the_compiled_layout() {
    let layout = mechanoreception_capi::param_layout();
    let names: Vec<&str> = layout.iter().map(|l| l.0).collect();
    let specs: Vec<&str> = estimator::params::SPECS.iter().map(|s| s.name).collect();
    assert_eq!(names, specs, "the C structs hold every schema row, in order");
    let mut c = String::from("#include <stddef.h>\n#include \"mechanoreception.h\"\n");
    for (name, offset, size) in layout {
        c.push_str(&format!(
            "_Static_assert(offsetof(mech_params, {name}) == {offset}, \"{name} offset\");\n\
             _Static_assert(sizeof(((mech_params *)0)->{name}) == {size}, \"{name} size\");\n"
        ));
    }
    c.push_str(&format!(
        "_Static_assert(sizeof(mech_params) == {}, \"mech_params size\");\n",
        std::mem::size_of::<mechanoreception_capi::mech_params>()
    ));
    let source = scratch().join("layout.c");
    std::fs::write(&source, c).unwrap();
    let include = Path::new(env!("CARGO_MANIFEST_DIR")).join("include");
    let out = Command::new("gcc")
        .args(["-std=c11", "-Wall", "-Werror", "-fsyntax-only", "-I"])
        .arg(&include)
        .arg(&source)
        .output()
        .expect("gcc must be installed to test the C API");
    assert!(
        out.status.success(),
        "the header's layout differs from the compiled one:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
