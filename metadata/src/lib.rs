//! # fmu-metadata: what an FMU's shared library tells its packager
//!
//! `fmu-build` packages every crate whose `Cargo.toml` has a
//! `[package.metadata.fmu]` table. It does not keep a list of models and does
//! not run a helper binary per model: it builds the crate's shared library for
//! the host, loads it, and asks the one symbol [`SYMBOL`] for everything that
//! goes beside the binary in the archive (the model descriptions of both
//! standards, the documentation, the default resources) and to check a
//! replacement resource such as a calibration file. The answers come from the
//! same code as the binary, so the package cannot disagree with it. Cross
//! builds take their answers from the host build of the same source: loading
//! a Windows DLL on Linux is not possible, and the text does not depend on
//! the platform.
//!
//! This crate is that protocol, both sides of it: [`serve`] for the library
//! (through [`export_metadata!`]) and [`ask`] for the packager. It has no
//! dependencies, so linking it into the FMU libraries adds nothing else.
//!
//! ## The call
//!
//! `SYMBOL` is an [`Entry`]: the query (UTF-8 text, see [`Query`]) and an
//! input (bytes; the contents to check for [`Query::CheckResource`], empty
//! otherwise) go in, and the answer goes out through a [`Sink`] callback the
//! caller passes, so no memory changes hands across the boundary (the library
//! and the packager may have different allocators). The return value is
//! [`OK`], [`ERROR`] (the sink received the message) or [`UNKNOWN`] (a query
//! this library does not know: a newer packager asking an older library).
//! A panic in the library becomes `ERROR` with its message, never an unwind
//! into the caller.
#![deny(unsafe_op_in_unsafe_fn)]

use std::ffi::c_void;

/// The exported symbol, NUL-terminated for `dlsym`.
pub const SYMBOL: &[u8] = b"fmu_build_metadata\0";

/// The answer is in the sink.
pub const OK: i32 = 0;
/// The query failed; the sink received the message (UTF-8).
pub const ERROR: i32 = 1;
/// The query is not one this library knows; the sink received nothing.
pub const UNKNOWN: i32 = 2;

/// Receives the answer's bytes (possibly in several calls, appended in order).
pub type Sink = unsafe extern "C" fn(ctx: *mut c_void, data: *const u8, len: usize);

/// The signature of [`SYMBOL`].
pub type Entry = unsafe extern "C" fn(
    query: *const u8,
    query_len: usize,
    input: *const u8,
    input_len: usize,
    sink: Sink,
    ctx: *mut c_void,
) -> i32;

/// The FMI standard a model description is written for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

/// What the packager asks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Query<'a> {
    /// The `modelIdentifier`: the name of the binary inside the archive.
    ModelIdentifier,
    /// `modelDescription.xml` for one standard.
    ModelDescription(Standard),
    /// `documentation/index.html`.
    Documentation,
    /// The names of the default files in `resources/`, one per line, in the
    /// order they are written to the archive.
    Resources,
    /// The default contents of `resources/<name>`.
    Resource(&'a str),
    /// Whether the input is acceptable as `resources/<name>`, checked as the
    /// model reads it at instantiation; the answer is empty, the error says why.
    CheckResource(&'a str),
}

const MODEL_IDENTIFIER: &str = "model-identifier";
const FMI2_MODEL_DESCRIPTION: &str = "fmi2-model-description";
const FMI3_MODEL_DESCRIPTION: &str = "fmi3-model-description";
const DOCUMENTATION: &str = "documentation";
const RESOURCES: &str = "resources";
const RESOURCE: &str = "resource/";
const CHECK_RESOURCE: &str = "check-resource/";

impl<'a> Query<'a> {
    /// The query's text on the wire.
    pub fn text(&self) -> String {
        match self {
            Query::ModelIdentifier => MODEL_IDENTIFIER.into(),
            Query::ModelDescription(Standard::Fmi2) => FMI2_MODEL_DESCRIPTION.into(),
            Query::ModelDescription(Standard::Fmi3) => FMI3_MODEL_DESCRIPTION.into(),
            Query::Documentation => DOCUMENTATION.into(),
            Query::Resources => RESOURCES.into(),
            Query::Resource(name) => format!("{RESOURCE}{name}"),
            Query::CheckResource(name) => format!("{CHECK_RESOURCE}{name}"),
        }
    }

    /// The query a text names, `None` for one this version does not know.
    pub fn parse(text: &'a str) -> Option<Query<'a>> {
        Some(match text {
            MODEL_IDENTIFIER => Query::ModelIdentifier,
            FMI2_MODEL_DESCRIPTION => Query::ModelDescription(Standard::Fmi2),
            FMI3_MODEL_DESCRIPTION => Query::ModelDescription(Standard::Fmi3),
            DOCUMENTATION => Query::Documentation,
            RESOURCES => Query::Resources,
            _ => {
                if let Some(name) = text.strip_prefix(RESOURCE) {
                    Query::Resource(name)
                } else if let Some(name) = text.strip_prefix(CHECK_RESOURCE) {
                    Query::CheckResource(name)
                } else {
                    return None;
                }
            }
        })
    }
}

/// A byte slice from a pointer and a length; NULL or zero length is empty.
///
/// # Safety
/// Unless NULL, `ptr` points to `len` readable bytes that outlive `'a`.
unsafe fn bytes<'a>(ptr: *const u8, len: usize) -> &'a [u8] {
    if ptr.is_null() || len == 0 {
        &[]
    } else {
        // SAFETY: the caller's contract.
        unsafe { std::slice::from_raw_parts(ptr, len) }
    }
}

/// The library side of [`SYMBOL`]: decodes the call, asks `answer`, and
/// hands its result to the sink. `answer` returns `None` for a query it does
/// not serve. Panics are contained.
///
/// # Safety
/// `query`/`input` point to `query_len`/`input_len` readable bytes (or are
/// NULL), and `sink` may be called with `ctx`: the contract of [`Entry`].
pub unsafe fn serve(
    query: *const u8,
    query_len: usize,
    input: *const u8,
    input_len: usize,
    sink: Sink,
    ctx: *mut c_void,
    answer: impl FnOnce(Query, &[u8]) -> Option<Result<Vec<u8>, String>>,
) -> i32 {
    // SAFETY: the caller's contract.
    let (query, input) = unsafe { (bytes(query, query_len), bytes(input, input_len)) };
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let text = std::str::from_utf8(query).ok()?;
        answer(Query::parse(text)?, input)
    }));
    let (code, data) = match outcome {
        Ok(None) => return UNKNOWN,
        Ok(Some(Ok(data))) => (OK, data),
        Ok(Some(Err(message))) => (ERROR, message.into_bytes()),
        Err(payload) => {
            let why = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "(no message)".into());
            (ERROR, format!("the model panicked: {why}").into_bytes())
        }
    };
    // SAFETY: `sink` accepts `ctx` and a pointer to `data.len()` bytes that
    // live for the call.
    unsafe { sink(ctx, data.as_ptr(), data.len()) };
    code
}

unsafe extern "C" fn collect(ctx: *mut c_void, data: *const u8, len: usize) {
    // SAFETY: `ask` passes a `&mut Vec<u8>` as `ctx`, and `serve` passes
    // `len` readable bytes.
    let (out, data) = unsafe { (&mut *(ctx as *mut Vec<u8>), bytes(data, len)) };
    out.extend_from_slice(data);
}

/// The packager side: asks `entry` one query. `Ok(None)` when the library
/// does not know the query.
///
/// # Safety
/// `entry` is a function with the [`Entry`] contract (in practice:
/// [`SYMBOL`] of a library built with [`export_metadata!`], still loaded).
pub unsafe fn ask(entry: Entry, query: &Query, input: &[u8]) -> Result<Option<Vec<u8>>, String> {
    let text = query.text();
    let mut out = Vec::new();
    // SAFETY: the pointers and lengths describe live slices; `collect`
    // receives the `Vec` it expects.
    let code = unsafe {
        entry(
            text.as_ptr(),
            text.len(),
            input.as_ptr(),
            input.len(),
            collect,
            &mut out as *mut Vec<u8> as *mut c_void,
        )
    };
    match code {
        OK => Ok(Some(out)),
        UNKNOWN => Ok(None),
        ERROR => Err(String::from_utf8_lossy(&out).into_owned()),
        other => Err(format!("{}: returned {other}, which is not a status of the protocol", text)),
    }
}

/// Exports [`SYMBOL`] from the invoking crate (the one built as the `cdylib`;
/// a `#[no_mangle]` function in an rlib dependency is not reliably exported),
/// answering with `$answer`, a `fn(Query, &[u8]) -> Option<Result<Vec<u8>,
/// String>>` (e.g. `fmi3::package_metadata::<Model>`). Once per binary.
///
/// Only the host build has it: `fmu-build` compiles the shipped platforms
/// with `--cfg fmu_shipped` (build/src/platform.rs), which leaves the symbol
/// and the model-description writers behind it out, so the shipped binaries
/// export exactly the FMI (and C API) functions and stay as small as before.
#[macro_export]
macro_rules! export_metadata {
    ($answer:expr) => {
        // The module carries the allow: `fmu_shipped` is a cfg of the
        // packager, unknown to cargo's list of the crate's cfgs.
        #[allow(unexpected_cfgs)]
        mod __fmu_metadata {
            #[allow(unused_imports)]
            use super::*;

            /// The packaging metadata `fmu-build` reads (crate `fmu-metadata`).
            ///
            /// # Safety
            /// The contract of `fmu_metadata::Entry`.
            #[cfg(not(fmu_shipped))]
            #[no_mangle]
            pub unsafe extern "C" fn fmu_build_metadata(
                query: *const u8,
                query_len: usize,
                input: *const u8,
                input_len: usize,
                sink: $crate::Sink,
                ctx: *mut ::std::ffi::c_void,
            ) -> i32 {
                // SAFETY: the caller's contract is `serve`'s.
                unsafe { $crate::serve(query, query_len, input, input_len, sink, ctx, $answer) }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    fn answer(q: Query, input: &[u8]) -> Option<Result<Vec<u8>, String>> {
        match q {
            Query::ModelIdentifier => Some(Ok(b"Toy".to_vec())),
            Query::CheckResource("a.toml") if input == b"ok" => Some(Ok(Vec::new())),
            Query::CheckResource(name) => Some(Err(format!("{name}: not ok"))),
            Query::Documentation => panic!("no docs today"),
            _ => None,
        }
    }

    export_metadata!(answer);

    #[test]
    fn every_query_survives_its_text() {
        for q in [
            Query::ModelIdentifier,
            Query::ModelDescription(Standard::Fmi2),
            Query::ModelDescription(Standard::Fmi3),
            Query::Documentation,
            Query::Resources,
            Query::Resource("calibration.toml"),
            Query::CheckResource("sub/dir/x.bin"),
        ] {
            let text = q.text();
            assert_eq!(Query::parse(&text), Some(q), "{text}");
        }
        assert_eq!(Query::parse("model-identifiers"), None);
        assert_eq!(Query::parse(""), None);
    }

    #[test]
    fn answers_errors_unknown_queries_and_panics_cross_the_call() {
        let entry: Entry = __fmu_metadata::fmu_build_metadata;
        let ask = |q: Query, input: &[u8]| unsafe { ask(entry, &q, input) };
        assert_eq!(ask(Query::ModelIdentifier, b""), Ok(Some(b"Toy".to_vec())));
        assert_eq!(ask(Query::CheckResource("a.toml"), b"ok"), Ok(Some(Vec::new())));
        assert_eq!(
            ask(Query::CheckResource("a.toml"), b"bad"),
            Err("a.toml: not ok".into())
        );
        assert_eq!(ask(Query::Resources, b""), Ok(None));
        let e = ask(Query::Documentation, b"").unwrap_err();
        assert_eq!(e, "the model panicked: no docs today");
    }

    #[test]
    fn a_query_that_is_not_utf8_is_unknown() {
        let mut out = Vec::new();
        let q = [0xff_u8, 0xfe];
        let code = unsafe {
            __fmu_metadata::fmu_build_metadata(
                q.as_ptr(),
                q.len(),
                std::ptr::null(),
                0,
                collect,
                &mut out as *mut Vec<u8> as *mut c_void,
            )
        };
        assert_eq!(code, UNKNOWN);
        assert!(out.is_empty());
    }
}
