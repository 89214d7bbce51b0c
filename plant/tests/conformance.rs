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
