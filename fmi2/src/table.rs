//! What every FMI state table provides, so that the code that reads a table
//! is written once for both standards: the state check of the instances
//! and the conformance suite (`conformance::machine`). `fmi2::state` and
//! `fmi3::state` each implement [`StateTable`] for their own states and
//! functions; the tables themselves stay with the standards, since their
//! states and rules differ (FMI 3.0 §4.3 against FMI 2.0.4 §4.2.4).
use crate::status::{Fmi2Error, Fmi2Result};
use std::fmt::Debug;

/// One standard's state machine as a table of allowed states per function.
pub trait StateTable: 'static {
    /// One state of an instance; its [`StateTable::bit`] is one bit of a `u16`.
    type State: Copy + PartialEq + Debug + 'static;
    /// One function (or family of functions) with a state rule.
    type Function: Copy + PartialEq + Debug + 'static;
    /// Every state of the standard's diagram, in declaration order.
    const STATES: &'static [Self::State];
    /// The states this layer can be in (the others are never entered).
    const REACHABLE: &'static [Self::State];
    /// Every function of the table, in declaration order.
    const FUNCTIONS: &'static [Self::Function];
    /// Where instantiation and a reset lead.
    const INSTANTIATED: Self::State;
    /// Where an error status leads.
    const ERROR: Self::State;
    /// Where a fatal status leads, and which nothing leaves.
    const FATAL: Self::State;

    /// The mask of the states that allow `f`.
    fn allowed(f: Self::Function) -> u16;
    /// The bit of `s`.
    fn bit(s: Self::State) -> u16;
    /// The state's name as the standard writes it, for messages.
    fn state_name(s: Self::State) -> &'static str;

    /// Is `f` allowed in `s`? A constant mask and one AND once inlined, on
    /// every call of every shim.
    #[inline]
    fn is_allowed(f: Self::Function, s: Self::State) -> bool {
        Self::allowed(f) & Self::bit(s) != 0
    }

    /// The state check of a call: an illegal call sequence is an error
    /// naming the state.
    #[inline]
    fn check(f: Self::Function, s: Self::State) -> Fmi2Result<()> {
        if Self::is_allowed(f, s) {
            Ok(())
        } else {
            Err(illegal_sequence(Self::state_name(s)))
        }
    }

    /// Where a failed call leaves an instance in `s`: Fatal after a fatal
    /// error, Error after an error (except from Fatal, which nothing
    /// leaves), `s` after a Discard (the caller enters a discard state
    /// itself where the standard has one).
    fn after_failure(e: &Fmi2Error, s: Self::State) -> Self::State {
        match e {
            Fmi2Error::Fatal(_) => Self::FATAL,
            Fmi2Error::Error(_) if s != Self::FATAL => Self::ERROR,
            _ => s,
        }
    }
}

#[cold]
#[inline(never)]
fn illegal_sequence(state: &str) -> Fmi2Error {
    Fmi2Error::error(format!("illegal call sequence (state {state})"))
}
