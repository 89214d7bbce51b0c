//! The generic conformance suite of both standards (the `conformance`
//! crate, generated from the state tables), run for Mechanoreception through
//! the `fmi2*` and `fmi3*` functions of the library. The estimator never
//! discards a step and has no way to panic on demand, so StepFailed / Step
//! Discarded and Fatal are left out here; the toy models of `fmi2/tests` and
//! `fmi3/tests` cover them.
#![allow(non_upper_case_globals)]

use mechanoreception::*;

conformance::fmi2_conformance!(Mechanoreception);
conformance::fmi3_conformance!(Mechanoreception);
