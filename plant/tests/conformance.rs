//! The generic conformance suite of both standards (the `conformance`
//! crate, generated from the state tables), run for GripperPlant through
//! the `fmi2*` and `fmi3*` functions of the library. The plant has no way to
//! discard a step or panic on demand, so StepFailed / Step Discarded and
//! Fatal are left out here; the toy models of `fmi2/tests` and `fmi3/tests`
//! cover them.
#![allow(non_upper_case_globals)]

use gripper_plant::*;

conformance::fmi2_conformance!(GripperPlant);
conformance::fmi3_conformance!(GripperPlant);

/// Random call sequences (`conformance::fmi2::random`), 150 of them from a
/// fixed generator so that a failure replays. The plant has no limit on the
/// internal periods of a step, so no huge steps are tried; its integrator
/// may give up on wild inputs (NaN, 1e300) with `fmi2Discard`, which the
/// harness then accepts and follows into StepFailed.
#[test]
fn random_call_sequences_follow_the_state_machine() {
    static API: conformance::fmi2::Api = conformance::fmi2_api!();
    let fuzzer = conformance::fmi2::random::Fuzzer::<GripperPlant>::new(&API, None).may_discard();
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let mut total = conformance::fmi2::random::Stats::default();
    for _ in 0..150 {
        let len = (next() % 2000) as usize;
        let data: Vec<u8> = (0..len).map(|_| next() as u8).collect();
        total += fuzzer.run(&data);
    }
    eprintln!("{total:?}");
    assert!(total.steps > 1000 && total.errors > 1000, "{total:?}");
}
