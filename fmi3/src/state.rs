//! The FMI 3.0 Co-Simulation state machine (FMI 3.0 §4.3 "Co-Simulation
//! State Machine") as one table of allowed states per function, like the
//! FMI 2.0 one in `fmi2::state`.
//!
//! This layer instantiates without Event Mode (`hasEventMode="false"`, so
//! `eventModeUsed = true` is refused), without intermediate update and
//! without structural parameters. Event Mode, Configuration Mode,
//! Reconfiguration Mode and Intermediate Update Mode are therefore listed for
//! completeness but never entered: their functions are illegal in every
//! state this FMU can be in. `StepDiscarded` is where `fmi3DoStep`
//! returning `fmi3Discard` leaves the instance: it can be read, reset,
//! restored from an FMU state or terminated, but not stepped.
use fmi2::table::StateTable;
use serde::{Deserialize, Serialize};

/// One state of an instance; the discriminants are bits so that the allowed
/// states of a function are one `u16` mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[repr(u16)]
pub enum State {
    /// After `fmi3InstantiateCoSimulation` or `fmi3Reset`.
    Instantiated = 1 << 0,
    /// Between `fmi3EnterInitializationMode` and `fmi3ExitInitializationMode`.
    InitializationMode = 1 << 1,
    /// Ready for `fmi3DoStep`.
    StepMode = 1 << 2,
    /// `fmi3DoStep` returned `fmi3Discard`.
    StepDiscarded = 1 << 3,
    /// Event Mode (never entered: no event mode).
    EventMode = 1 << 4,
    /// Configuration Mode (never entered: no structural parameters).
    ConfigurationMode = 1 << 5,
    /// Reconfiguration Mode (never entered: no structural parameters).
    ReconfigurationMode = 1 << 6,
    /// Intermediate Update Mode (never entered: no intermediate update).
    IntermediateUpdateMode = 1 << 7,
    /// After `fmi3Terminate`.
    Terminated = 1 << 8,
    /// A function returned `fmi3Error`.
    Error = 1 << 9,
    /// A function returned `fmi3Fatal`.
    Fatal = 1 << 10,
}

impl State {
    /// The bit of this state.
    pub const fn bit(self) -> u16 {
        self as u16
    }
    /// The state's name as the FMI 3.0 specification writes it, for messages.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "Initialization Mode",
            State::StepMode => "Step Mode",
            State::StepDiscarded => "Step Discarded",
            State::EventMode => "Event Mode",
            State::ConfigurationMode => "Configuration Mode",
            State::ReconfigurationMode => "Reconfiguration Mode",
            State::IntermediateUpdateMode => "Intermediate Update Mode",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }
    /// Every state, in declaration order.
    pub const ALL: &'static [State] = &[
        State::Instantiated,
        State::InitializationMode,
        State::StepMode,
        State::StepDiscarded,
        State::EventMode,
        State::ConfigurationMode,
        State::ReconfigurationMode,
        State::IntermediateUpdateMode,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
    /// The states this layer can actually be in (the others are never entered).
    pub const REACHABLE: &'static [State] = &[
        State::Instantiated,
        State::InitializationMode,
        State::StepMode,
        State::StepDiscarded,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    /// The FMI 2.0 state whose per-variable set rules
    /// (`fmi2::Variable::settable`) are the FMI 3.0 ones of this state:
    /// FMI 3.0 §2.2.4 keeps FMI 2.0's rules (exact/approx start values and
    /// inputs before initialization, exact ones and inputs during it, inputs
    /// and tunable parameters while stepping).
    pub fn fmi2_equivalent(self) -> fmi2::state::State {
        use fmi2::state::State as S2;
        match self {
            State::Instantiated => S2::Instantiated,
            State::InitializationMode => S2::InitializationMode,
            State::StepMode => S2::StepComplete,
            State::StepDiscarded => S2::StepFailed,
            State::Terminated => S2::Terminated,
            State::Fatal => S2::Fatal,
            _ => S2::Error,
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
const ALIVE: u16 = m(State::ALL) & !Fatal.bit();
/// States with meaningful variable values (initialised or later).
const HAS_VALUES: u16 = m(&[
    InitializationMode,
    StepMode,
    StepDiscarded,
    EventMode,
    ConfigurationMode,
    ReconfigurationMode,
    IntermediateUpdateMode,
    Terminated,
    Error,
]);

/// Declares [`Function`] and its list of every variant from one list of names.
macro_rules! functions {
    ($($f:ident),* $(,)?) => {
        /// The functions whose calls depend on the state. Typed getters and
        /// setters share one entry each, as their rules are the same.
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
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    GetVariables,
    SetVariables,
    GetClock,
    SetClock,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    GetIntervalShift,
    SetIntervalShift,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
);

/// The allowed states of each function: the whole state machine in one place.
///
/// The per-variable rules (which variable may be set in which state) are
/// checked separately, by `fmi2::Variable::settable`.
// Inline: called on every call of every shim with a constant function, so
// once inlined the whole match folds to one constant mask. Not inlined (a
// non-generic function of another crate), it was a call through the GOT on
// each fmi3DoStep.
#[inline]
pub const fn allowed(f: Function) -> u16 {
    match f {
        Function::SetDebugLogging => ALIVE,
        Function::EnterInitializationMode => Instantiated.bit(),
        Function::ExitInitializationMode => InitializationMode.bit(),
        Function::EnterEventMode => StepMode.bit(),
        Function::Terminate => m(&[StepMode, StepDiscarded, EventMode]),
        Function::Reset => ALIVE,
        Function::GetVariables => HAS_VALUES,
        Function::SetVariables => m(&[
            Instantiated,
            InitializationMode,
            StepMode,
            EventMode,
            ConfigurationMode,
            ReconfigurationMode,
            IntermediateUpdateMode,
        ]),
        Function::GetClock | Function::SetClock => m(&[EventMode, IntermediateUpdateMode]),
        Function::GetVariableDependencies => HAS_VALUES | Instantiated.bit(),
        Function::GetFMUState
        | Function::SetFMUState
        | Function::FreeFMUState
        | Function::SerializedFMUStateSize
        | Function::SerializeFMUState
        | Function::DeserializeFMUState => ALIVE,
        Function::GetDirectionalDerivative | Function::GetAdjointDerivative => m(&[
            InitializationMode,
            StepMode,
            StepDiscarded,
            EventMode,
            IntermediateUpdateMode,
            Terminated,
        ]),
        Function::EnterConfigurationMode => m(&[Instantiated, StepMode, EventMode]),
        Function::ExitConfigurationMode => m(&[ConfigurationMode, ReconfigurationMode]),
        Function::GetIntervalShift => m(&[InitializationMode, EventMode, StepMode]),
        Function::SetIntervalShift => m(&[Instantiated, InitializationMode, EventMode]),
        Function::EvaluateDiscreteStates => m(&[InitializationMode, EventMode, StepMode]),
        Function::UpdateDiscreteStates => EventMode.bit(),
        Function::EnterStepMode => EventMode.bit(),
        Function::GetOutputDerivatives => m(&[StepMode, StepDiscarded, Terminated, Error]),
        Function::DoStep => StepMode.bit(),
    }
}

/// Is `f` allowed in `s`?
#[inline]
pub fn is_allowed(f: Function, s: State) -> bool {
    Fmi3Table::is_allowed(f, s)
}

/// The FMI 3.0 table for the code that reads any standard's table
/// (`fmi2::table`).
pub struct Fmi3Table;

impl StateTable for Fmi3Table {
    type State = State;
    type Function = Function;
    const STATES: &'static [State] = State::ALL;
    const REACHABLE: &'static [State] = State::REACHABLE;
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
    fn fatal_allows_nothing_and_every_function_has_a_state() {
        assert_eq!(Function::ALL.len(), 28);
        for &f in Function::ALL {
            assert!(!is_allowed(f, Fatal), "{f:?} allowed in Fatal");
            assert_ne!(allowed(f), 0, "{f:?} is never allowed");
        }
    }

    #[test]
    fn stepping_only_in_step_mode() {
        for &s in State::ALL {
            assert_eq!(is_allowed(Function::DoStep, s), s == StepMode, "{s:?}");
        }
    }

    #[test]
    fn bits_are_distinct() {
        let all = m(State::ALL);
        assert_eq!(all.count_ones() as usize, State::ALL.len());
    }
}
