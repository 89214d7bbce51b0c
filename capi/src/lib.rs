//! # mechanoreception-capi
//!
//! The estimator for a controller written in C: parameters in a flat
//! `#[repr(C)]` struct, the estimator built into memory the caller owns (a
//! `static mech_estimator_storage` or any buffer of `mech_estimator_size()`
//! bytes), one call per sample, integer status codes. Nothing allocates, nothing
//! needs freeing, and no panic crosses into C.
//!
//! The header is `include/mechanoreception.h`, generated from this crate by
//! cbindgen; `tests/header.rs` fails when the committed header drifts (run it
//! with `MECH_UPDATE_HEADER=1` to rewrite it). `examples/controller.c` is a
//! complete controller loop over recorded pressures.
//!
//! Every symbol is `mech_*`, so the FMU library (`fmi2*`) can re-export this API
//! from the same shared object: depend on this crate and `use mechanoreception_capi as _;`
//! (an unused dependency is not linked, and its symbols would be missing).
//!
//! Precision: the `mech_estimator_*` functions run the f64 estimator, the
//! `mech_estimator_f32_*` functions the f32 one (what `mcu/` ships); both take the
//! same f64 `mech_params`, rounded to f32 by the latter.
//!
//! The functions themselves are the crate `mechanoreception-capi-core`
//! (`capi-core/`), shared with the Cortex-M library `mcu/`; this crate is
//! the host's C library around them.
#![cfg_attr(not(feature = "std"), no_std)]

pub use capi_core::*;
