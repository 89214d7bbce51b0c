//! libFuzzer target: the fuzz input is decoded into a sequence of FMI calls
//! on the Mechanoreception FMU and checked against the state table by
//! `conformance::fmi2::random` (the same checker the property test
//! `fmu/tests/call_sequences.rs` uses). A failed check panics, which
//! libFuzzer reports as a crash; a contained panic in the FMU shows up as
//! `fmi2Fatal` and fails a check too.
//!
//! `cargo +nightly fuzz run call_sequence -- -max_total_time=600`
#![no_main]
#![allow(non_upper_case_globals)]

use conformance::fmi2::random::{Fuzzer, StepLimit};
use conformance::fmi2::Api;
use mechanoreception::*;
use std::sync::OnceLock;

static API: Api = conformance::fmi2_api!();

fn fuzzer() -> &'static Fuzzer<Mechanoreception> {
    static FUZZER: OnceLock<Fuzzer<Mechanoreception>> = OnceLock::new();
    FUZZER.get_or_init(|| {
        Fuzzer::new(
            &API,
            Some(StepLimit {
                period: 1e-3,
                parameter: "observer.dt",
                max_ticks: mechanoreception::model::MAX_TICKS_PER_STEP as f64,
            }),
        )
    })
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    fuzzer().run(data);
});
