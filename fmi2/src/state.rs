//! The Co-Simulation state machine (FMI 2.0.4 §4.2.4, figure "Calling
//! sequence of Co-Simulation") as one table of allowed states per function,
//! read top to bottom like the one in the Reference FMUs.
//!
//! `StepInProgress` exists in the table for completeness but is never
//! entered: `fmi2DoStep` is synchronous (`canRunAsynchronuously = false`).
//!
//! # fmi2Error or fmi2Discard
//!
//! `fmi2Error` moves an instance to Error, from which only the getters,
//! the FMU-state calls, `fmi2SetDebugLogging`, `fmi2Reset` and
//! `fmi2FreeInstance` lead on, so it is
//! kept for calls that are broken. Reviewed call by call (FMI 2.0.5):
//!
//! - **Status getters** (§4.2.3): a status the slave cannot deliver
//!   (`fmi2DoStepStatus`, `fmi2PendingStatus`, any integer status, any kind
//!   the getter does not carry, an unknown kind) is `fmi2Discard` and leaves
//!   the state as it was; see `shims::no_such_status`. Only a NULL value
//!   pointer or a call out of sequence is `fmi2Error`.
//! - **`fmi2DoStep`**: a step the model refuses is `fmi2Discard` and enters
//!   StepFailed, as the table says; bad arguments (h ≤ 0, a time that is not
//!   the FMU's) are `fmi2Error`.
//! - **`fmi2CancelStep`**, **`fmi2GetDirectionalDerivative`**,
//!   **`fmi2SetRealInputDerivatives`**, **`fmi2GetRealOutputDerivatives`**:
//!   the model description declares each capability absent
//!   (`canRunAsynchronuously`, `providesDirectionalDerivative`,
//!   `canInterpolateInputs`, `maxOutputDerivativeOrder`), so a master that
//!   calls them broke the contract it read; `fmi2Error`, as the Reference
//!   FMUs do. The standard gives these calls no Discard.
//! - **Every other call in a state the table below forbids**: an illegal
//!   call sequence, `fmi2Error`.
//! - **A value outside its min/max** (§2.2.7): `fmi2Error`, not the
//!   non-normative `fmi2Discard`. The rejected call changes nothing (every
//!   value is checked before any is written), but a master that treats
//!   Discard as "go on" would then simulate with the old parameter and never
//!   notice; an out-of-range parameter is a mistake in the experiment set-up
//!   that must stop the run, with a message naming the value and its range.
use crate::table::StateTable;
use serde::{Deserialize, Serialize};

/// One state of an instance. The discriminants are bits so that the allowed
/// states of a function are one `u16` mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[repr(u16)]
pub enum State {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated = 1 << 0,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode = 1 << 1,
    /// slaveInitialized, ready for `fmi2DoStep`.
    StepComplete = 1 << 2,
    /// An asynchronous step is running (never entered here).
    StepInProgress = 1 << 3,
    /// `fmi2DoStep` returned `fmi2Discard`.
    StepFailed = 1 << 4,
    /// `fmi2CancelStep` was accepted (never entered here).
    StepCanceled = 1 << 5,
    /// After `fmi2Terminate`.
    Terminated = 1 << 6,
    /// A function returned `fmi2Error`.
    Error = 1 << 7,
    /// A function returned `fmi2Fatal`.
    Fatal = 1 << 8,
}

impl State {
    /// The bit of this state.
    pub const fn bit(self) -> u16 {
        self as u16
    }
    /// The state's name in FMI's vocabulary, for messages.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }
}

use State::*;

const fn m(states: &[State]) -> u16 {
    let mut mask = 0;
    let mut i = 0;
    while i < states.len() {
        mask |= states[i].bit();
        i += 1;
    }
    mask
}

/// Every state in which an instance exists and is not broken beyond repair.
const ALIVE: u16 = m(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// States with meaningful variable values (initialised or later).
const HAS_VALUES: u16 = m(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);

/// Declares [`Function`] and its list of every variant from one list of names.
macro_rules! functions {
    ($($f:ident),* $(,)?) => {
        /// The functions whose calls depend on the state.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Function {
            $($f),*
        }
        impl Function {
            /// Every function, in declaration order.
            pub const ALL: &'static [Function] = &[$(Function::$f),*];
        }
    };
}

functions!(
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetVariables,
    SetVariables,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
);

/// The allowed states of each function: the whole state machine in one place.
///
/// Stricter than the Reference FMUs where the specification allows it: the
/// per-variable rules of §4.2.4 (which variables may be set in which state)
/// are enforced separately in `variables::settable`.
// Inline: called on every call of every shim with a constant function, so
// once inlined the whole match folds to one constant mask. Not inlined (a
// non-generic function of another crate), it was a call through the GOT on
// each fmi2DoStep.
#[inline]
pub const fn allowed(f: Function) -> u16 {
    match f {
        Function::SetDebugLogging => ALIVE | StepInProgress.bit(),
        Function::SetupExperiment => Instantiated.bit(),
        Function::EnterInitializationMode => Instantiated.bit(),
        Function::ExitInitializationMode => InitializationMode.bit(),
        Function::Terminate => m(&[StepComplete, StepFailed]),
        Function::Reset => ALIVE,
        Function::GetVariables => HAS_VALUES,
        Function::SetVariables => m(&[Instantiated, InitializationMode, StepComplete]),
        Function::GetFMUstate => ALIVE,
        Function::SetFMUstate => ALIVE,
        Function::FreeFMUstate => ALIVE,
        Function::SerializedFMUstateSize => ALIVE,
        Function::SerializeFMUstate => ALIVE,
        Function::DeSerializeFMUstate => ALIVE,
        Function::GetDirectionalDerivative => HAS_VALUES,
        Function::SetRealInputDerivatives => m(&[Instantiated, InitializationMode, StepComplete]),
        Function::GetRealOutputDerivatives => {
            m(&[StepComplete, StepFailed, StepCanceled, Terminated, Error])
        }
        Function::DoStep => StepComplete.bit(),
        Function::CancelStep => StepInProgress.bit(),
        Function::GetStatus => m(&[
            StepComplete,
            StepInProgress,
            StepFailed,
            StepCanceled,
            Terminated,
        ]),
    }
}

/// Is `f` allowed in `s`?
#[inline]
pub fn is_allowed(f: Function, s: State) -> bool {
    Fmi2Table::is_allowed(f, s)
}

/// The FMI 2.0 table for the code that reads any standard's table.
pub struct Fmi2Table;

impl StateTable for Fmi2Table {
    type State = State;
    type Function = Function;
    const STATES: &'static [State] = &[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepInProgress,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
        Fatal,
    ];
    /// `StepInProgress` and `StepCanceled` are never entered (`fmi2DoStep`
    /// is synchronous).
    const REACHABLE: &'static [State] = &[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
        Fatal,
    ];
    const FUNCTIONS: &'static [Function] = Function::ALL;
    const INSTANTIATED: State = Instantiated;
    const ERROR: State = Error;
    const FATAL: State = Fatal;
    #[inline]
    fn allowed(f: Function) -> u16 {
        allowed(f)
    }
    #[inline]
    fn bit(s: State) -> u16 {
        s.bit()
    }
    fn state_name(s: State) -> &'static str {
        s.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_only_after_initialization() {
        for s in [
            Instantiated,
            InitializationMode,
            StepFailed,
            Terminated,
            Error,
            Fatal,
        ] {
            assert!(!is_allowed(Function::DoStep, s), "{s:?}");
        }
        assert!(is_allowed(Function::DoStep, StepComplete));
    }

    #[test]
    fn fatal_allows_nothing() {
        assert_eq!(
            Function::ALL.len(),
            20,
            "the FMI functions with a state rule"
        );
        for &f in Function::ALL {
            assert!(!is_allowed(f, Fatal), "{f:?} allowed in Fatal");
        }
    }
}
