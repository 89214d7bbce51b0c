//! # mechanoreception-capi-core
//!
//! The estimator's C ABI: every `mech_*` type and `extern "C"` function
//! (`ffi`), compiled once and linked by both libraries that ship it: the host
//! library `mechanoreception-capi` (staticlib and rlib, re-exported by the
//! FMU's shared library) and the Cortex-M library `mechanoreception-mcu`
//! (staticlib, `no_std`, without the `std` feature). One source, so the
//! firmware and the host share one header (`capi/include/mechanoreception.h`)
//! and one behaviour.
#![cfg_attr(not(feature = "std"), no_std)]

mod ffi;
mod params_c;
pub use ffi::*;
