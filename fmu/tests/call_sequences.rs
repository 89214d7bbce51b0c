//! Random call sequences against the FMI state machine (see
//! `conformance::fmi2::random` for what is generated and checked). CI runs
//! the default number of cases; a long run by hand:
//! `PROPTEST_CASES=200000 cargo test --release -p mechanoreception-fmu --test call_sequences`.
#![allow(non_upper_case_globals)]

use conformance::fmi2::random::{Fuzzer, Stats, StepLimit};
use conformance::fmi2::Api;
use mechanoreception::*;
use proptest::prelude::*;
use std::sync::OnceLock;

static API: Api = conformance::fmi2_api!();

/// The checker of this FMU: the estimator refuses a step of more than
/// `MAX_TICKS_PER_STEP` internal periods of observer.dt (1 ms at its start
/// value), so the harness also tries steps beyond that limit.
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

/// Cases per run: `PROPTEST_CASES` or 3000.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3000)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn random_call_sequences_follow_the_state_machine(data in proptest::collection::vec(any::<u8>(), 0..2000)) {
        fuzzer().run(&data);
    }
}

/// The harness itself must be able to fail: a sequence whose expectation is
/// known is decoded as intended and the statistics count what it did.
#[test]
fn harness_counts_a_known_sequence() {
    let seq = [
        0u8, 0, 0, 0, 0, 0, 0, 0, // any op on empty slot 0 instantiates it (all defaults)
        0, 0, 1, // guided: fmi2EnterInitializationMode
        0, 0, // guided: fmi2ExitInitializationMode
        // guided: fmi2SetReal of the three Real inputs (P1, P2, gravity_dir;
        // one byte each), fmi2DoStep(t, 1 ms)
        0, 0, 4, 0, 0, 0, 0, 208, 0, 1, 3, 0, // any call: fmi2DoStep(t, -1 ms), an error
        0, 0, 0, // guided in state Error: fmi2Reset
    ];
    let stats = fuzzer().run(&seq);
    assert_eq!(stats.instances, 1, "{stats:?}");
    assert_eq!((stats.steps, stats.errors), (1, 1), "{stats:?}");
    // 7 calls above, then the reset check: fmi2Reset and the valid run
    // (3 + 60 × 5 calls, not counted: they are asserted directly).
    assert_eq!(stats.calls, 8, "{stats:?}");
}

/// What random inputs of the property test's shape exercise, for the record:
/// `cargo test --release -p mechanoreception-fmu --test call_sequences -- --ignored --nocapture`.
#[test]
#[ignore = "prints statistics only"]
fn statistics_of_random_inputs() {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let mut total = Stats::default();
    let cases = 3000;
    for _ in 0..cases {
        let len = (next() % 2000) as usize;
        let data: Vec<u8> = (0..len).map(|_| next() as u8).collect();
        total += fuzzer().run(&data);
    }
    eprintln!("{cases} cases: {total:?}");
}
