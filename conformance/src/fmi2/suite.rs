//! The FMI 2.0 conformance suite, generated from the layer's state table
//! (`fmi2::state`: one mask of allowed states per function) and run for an
//! FMU through its exported functions ([`Api`]). One line runs it for an
//! FMU: [`fmi2_conformance!`](crate::fmi2_conformance).
//!
//! What is checked, for every function of the table in every state the FMU
//! can be driven into:
//! - a call the table forbids returns `fmi2Error`, logs an error naming the
//!   function and the state ("illegal call sequence (state …)"), and leaves
//!   the instance in Error (FMI 2.0.4 §4.2.4: an `fmi2Error` return moves the
//!   slave to Error), from which `fmi2Reset` leads to a working instance again;
//! - a call the table allows, with valid arguments, returns `fmi2OK` without
//!   an error message and makes the transition of the standard's state
//!   diagram, unless the model description declares its capability absent:
//!   then it is refused with a message naming the function, never as an
//!   illegal sequence;
//! - the state is read back through the C interface only (the message of a
//!   call that no reachable state allows names the state), so the suite
//!   sees what an importer sees;
//! - seeded random walks over the table keep to it call after call.
//!
//! These checks read the same for both standards and live in
//! [`crate::machine`], over this module's [`Standard`] implementation.
//! Besides the table: every function refuses a NULL instance; NULL argument
//! pointers are refused with a message and change no value; damaged
//! FMU-state blobs ([`crate::blob`]) and stale or foreign state pointers are
//! refused with a message naming the defect; and FMU states, in memory and
//! serialized into another instance, continue bit for bit.
use super::{Api, Harness};
use crate::machine::{Logged, Outcome, Snapshots, Standard};
use ::fmi2::state::{is_allowed, Fmi2Table};
use ::fmi2::table::StateTable;
pub use ::fmi2::state::{Function, State};
use ::fmi2::types::*;
use ::fmi2::variables::{Causality, Value};
use ::fmi2::Model;
use std::ptr;

use fmi2Status::*;

/// The states the suite drives instances into: every state of the table
/// but `StepInProgress` and `StepCanceled`, which this layer never enters
/// (`fmi2DoStep` is synchronous).
pub const REACHABLE: &[State] = Fmi2Table::REACHABLE;

/// An input the suite may set: its value reference and start value.
#[derive(Clone, Copy, Debug)]
pub enum Input {
    Real {
        vr: u32,
        start: f64,
        min: f64,
        max: f64,
    },
    Integer {
        vr: u32,
        start: i32,
    },
    Boolean {
        vr: u32,
        start: bool,
    },
}

/// What the suite knows of one FMU: its functions, and what it reads from
/// the model's variable table and model description.
pub struct Fmu {
    pub api: &'static Api,
    pub model: &'static str,
    pub guid: String,
    pub model_description: String,
    /// The default experiment's step size, s.
    pub step: f64,
    pub real_outputs: Vec<u32>,
    pub int_outputs: Vec<u32>,
    pub bool_outputs: Vec<u32>,
    pub inputs: Vec<Input>,
    /// Drives an instance from StepComplete into StepFailed (a step the
    /// model discards), if the model has a way.
    pub step_failed: Option<fn(&Harness)>,
    /// Drives an instance from StepComplete into Fatal (a contained panic),
    /// if the model has a way.
    pub fatal: Option<fn(&Harness)>,
}

/// What the suites read from a model's variable table, the same for both
/// standards (FMI 3.0 keeps the value references of the table).
pub struct Table {
    pub model: &'static str,
    /// The default experiment's step size, s.
    pub step: f64,
    pub real_outputs: Vec<u32>,
    pub int_outputs: Vec<u32>,
    pub bool_outputs: Vec<u32>,
    pub inputs: Vec<Input>,
}

impl Table {
    pub fn of<M: Model>() -> Self {
        let defaults = ::fmi2::default_model::<M>().expect("the model's start values");
        let outputs = |t: fn(&Value) -> bool| -> Vec<u32> {
            M::variables()
                .iter()
                .filter(|v| v.causality == Causality::Output && t(&v.read(&defaults)))
                .map(|v| v.vr)
                .collect()
        };
        let inputs = M::variables()
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .filter_map(|v| match v.read(&defaults) {
                Value::Real(start) => Some(Input::Real {
                    vr: v.vr,
                    start,
                    min: v.min.unwrap_or(f64::NEG_INFINITY),
                    max: v.max.unwrap_or(f64::INFINITY),
                }),
                Value::Integer(start) => Some(Input::Integer { vr: v.vr, start }),
                Value::Boolean(start) => Some(Input::Boolean { vr: v.vr, start }),
                Value::String(_) => None,
            })
            .collect();
        Table {
            model: M::INFO.model_identifier,
            step: M::INFO.default_experiment.step_size,
            real_outputs: outputs(|v| matches!(v, Value::Real(_))),
            int_outputs: outputs(|v| matches!(v, Value::Integer(_))),
            bool_outputs: outputs(|v| matches!(v, Value::Boolean(_))),
            inputs,
        }
    }
}

impl Fmu {
    /// The description of model `M`, whose `fmi2*` functions are `api`.
    pub fn of<M: Model>(
        api: &'static Api,
        step_failed: Option<fn(&Harness)>,
        fatal: Option<fn(&Harness)>,
    ) -> Self {
        let defaults = ::fmi2::default_model::<M>().expect("the model's start values");
        let t = Table::of::<M>();
        Fmu {
            api,
            model: t.model,
            guid: ::fmi2::xml::guid::<M>(&defaults),
            model_description: ::fmi2::xml::model_description::<M>()
                .expect("the model description"),
            step: t.step,
            real_outputs: t.real_outputs,
            int_outputs: t.int_outputs,
            bool_outputs: t.bool_outputs,
            inputs: t.inputs,
            step_failed,
            fatal,
        }
    }

    /// A fresh instance, Instantiated.
    pub fn instantiate(&self, name: &str) -> Harness {
        Harness::new(self.api, name, &self.guid, None)
    }

    /// A fresh instance in Step Complete at t = 0.
    pub fn ready(&self, name: &str) -> Harness {
        let h = self.instantiate(name);
        h.init();
        h
    }

    /// Drives a fresh instance into `s`; `None` if this FMU cannot get there.
    pub fn in_state(&self, s: State) -> Option<Harness> {
        let h = self.instantiate("conformance");
        match s {
            State::Instantiated => {}
            State::InitializationMode => unsafe {
                h.ok((self.api.setup_experiment)(
                    h.c, fmi2False, 0.0, 0.0, fmi2False, 0.0,
                ));
                h.ok((self.api.enter_initialization_mode)(h.c));
            },
            State::StepComplete => h.init(),
            State::StepFailed => {
                h.init();
                (self.step_failed?)(&h);
            }
            State::Terminated => {
                h.init();
                h.ok(unsafe { (self.api.terminate)(h.c) });
            }
            State::Error => h.err(h.step(0.0, self.step), &["illegal call sequence"]),
            State::Fatal => {
                h.init();
                (self.fatal?)(&h);
            }
            State::StepInProgress | State::StepCanceled => return None,
        }
        h.rec.take();
        Some(h)
    }

    /// Every output as bits, read through the getters (which must succeed).
    pub fn outputs(&self, h: &Harness) -> Vec<u64> {
        let mut out: Vec<u64> = self
            .real_outputs
            .iter()
            .map(|&vr| h.real(vr).to_bits())
            .collect();
        out.extend(self.int_outputs.iter().map(|&vr| h.int(vr) as u64));
        out.extend(self.bool_outputs.iter().map(|&vr| h.boolean(vr) as u64));
        out
    }

    /// Step `j` of a fixed input trajectory from `t`: every Real input a
    /// little off its start value (within its range), then one step of the
    /// default size. Returns the FMU's time after the step.
    pub fn drive(&self, h: &Harness, t: f64, j: usize) -> f64 {
        for input in &self.inputs {
            if let Input::Real {
                vr,
                start,
                min,
                max,
            } = *input
            {
                let x = start * (1.0 + 0.01 * (0.3 * j as f64).sin());
                h.ok(h.set_real(vr, x.clamp(min, max)));
            }
        }
        h.ok(h.step(t, self.step));
        // The FMU's own sum of the steps (compensated, so not `t + step`).
        h.time()
    }

    /// `n` steps of [`Fmu::drive`] from `t`, with the outputs after each.
    pub fn run(&self, h: &Harness, t: f64, j0: usize, n: usize) -> (f64, Vec<Vec<u64>>) {
        let mut t = t;
        let mut outs = Vec::with_capacity(n);
        for j in j0..j0 + n {
            t = self.drive(h, t, j);
            outs.push(self.outputs(h));
        }
        (t, outs)
    }

    /// Is the capability behind `f` declared absent in the model
    /// description? Such a call is refused even where the table allows it.
    pub fn lacks(&self, f: Function) -> bool {
        let attribute = match f {
            Function::GetDirectionalDerivative => "providesDirectionalDerivative",
            Function::SetRealInputDerivatives => "canInterpolateInputs",
            Function::GetRealOutputDerivatives => "maxOutputDerivativeOrder",
            Function::CancelStep => "canRunAsynchronuously",
            _ => return false,
        };
        declared_absent(&self.model_description, attribute)
    }
}

/// A boolean capability attribute absent or `false`, an order absent or `0`.
pub(crate) fn declared_absent(xml: &str, attribute: &str) -> bool {
    match xml.split(&format!(" {attribute}=\"")).nth(1) {
        None => true,
        Some(rest) => {
            let value = rest.split('"').next().unwrap_or("");
            value == "false" || value == "0"
        }
    }
}

/// The concrete function the suite calls for table entry `f`.
pub fn name(f: Function) -> &'static str {
    match f {
        Function::SetDebugLogging => "fmi2SetDebugLogging",
        Function::SetupExperiment => "fmi2SetupExperiment",
        Function::EnterInitializationMode => "fmi2EnterInitializationMode",
        Function::ExitInitializationMode => "fmi2ExitInitializationMode",
        Function::Terminate => "fmi2Terminate",
        Function::Reset => "fmi2Reset",
        Function::GetVariables => "fmi2GetReal",
        Function::SetVariables => "fmi2Set",
        Function::GetFMUstate => "fmi2GetFMUstate",
        Function::SetFMUstate => "fmi2SetFMUstate",
        Function::FreeFMUstate => "fmi2FreeFMUstate",
        Function::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
        Function::SerializeFMUstate => "fmi2SerializeFMUstate",
        Function::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
        Function::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
        Function::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
        Function::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
        Function::DoStep => "fmi2DoStep",
        Function::CancelStep => "fmi2CancelStep",
        Function::GetStatus => "fmi2GetRealStatus",
    }
}

/// A serialized state of a twin instance in Step Complete.
fn twin_blob(fmu: &Fmu) -> Vec<u8> {
    let t = fmu.ready("twin");
    let mut st: fmi2FMUstate = ptr::null_mut();
    t.ok(unsafe { (fmu.api.get_fmu_state)(t.c, &mut st) });
    serialize(&t, st)
}

/// The serialized bytes of state `st` of `h` (which must succeed).
fn serialize(h: &Harness, st: fmi2FMUstate) -> Vec<u8> {
    let mut n = 0usize;
    h.ok(unsafe { (h.api.serialized_fmu_state_size)(h.c, st, &mut n) });
    let mut blob = vec![0u8; n];
    h.ok(unsafe { (h.api.serialize_fmu_state)(h.c, st, blob.as_mut_ptr() as *mut fmi2Byte, n) });
    blob
}

/// Calls the function of table entry `f` on `h.c` with valid arguments, as
/// an importer in a legal sequence would.
///
/// # Safety
/// `h.c` is NULL or a live instance of `fmu`.
pub unsafe fn call(fmu: &Fmu, h: &Harness, f: Function, in_state: Option<State>) -> fmi2Status {
    let (api, c) = (fmu.api, h.c);
    let out = fmu.real_outputs[0];
    let (mut x, mut st) = (0.0f64, ptr::null_mut());
    // The FMU-state functions need a state of this very instance: one is
    // taken where the table allows it, else NULL is passed (the state check
    // comes first).
    let mut own_state = || {
        if in_state.is_some_and(|s| is_allowed(Function::GetFMUstate, s)) {
            h.ok((api.get_fmu_state)(c, &mut st));
        }
        st
    };
    match f {
        Function::SetDebugLogging => (api.set_debug_logging)(c, fmi2True, 0, ptr::null()),
        Function::SetupExperiment => (api.setup_experiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
        Function::EnterInitializationMode => (api.enter_initialization_mode)(c),
        Function::ExitInitializationMode => (api.exit_initialization_mode)(c),
        Function::Terminate => (api.terminate)(c),
        Function::Reset => (api.reset)(c),
        Function::GetVariables => (api.get_real)(c, &out, 1, &mut x),
        Function::SetVariables => match fmu.inputs.first() {
            Some(Input::Real { vr, start, .. }) => (api.set_real)(c, vr, 1, start),
            Some(Input::Integer { vr, start }) => (api.set_integer)(c, vr, 1, start),
            Some(Input::Boolean { vr, start }) => {
                (api.set_boolean)(c, vr, 1, &(*start as fmi2Boolean))
            }
            None => panic!("{}: the suite needs an input", fmu.model),
        },
        Function::GetFMUstate => {
            let s = (api.get_fmu_state)(c, &mut st);
            if s == fmi2OK {
                h.ok((api.free_fmu_state)(c, &mut st));
            }
            s
        }
        Function::SetFMUstate => {
            let st = own_state();
            (api.set_fmu_state)(c, st)
        }
        Function::FreeFMUstate => {
            let mut st = own_state();
            (api.free_fmu_state)(c, &mut st)
        }
        Function::SerializedFMUstateSize => {
            let st = own_state();
            let mut n = 0;
            (api.serialized_fmu_state_size)(c, st, &mut n)
        }
        Function::SerializeFMUstate => {
            let st = own_state();
            let mut buf = vec![0u8; 1 << 16];
            let mut n = buf.len();
            if !st.is_null() {
                h.ok((api.serialized_fmu_state_size)(c, st, &mut n));
            }
            (api.serialize_fmu_state)(c, st, buf.as_mut_ptr() as *mut fmi2Byte, n)
        }
        Function::DeSerializeFMUstate => {
            let blob = twin_blob(fmu);
            let mut st = ptr::null_mut();
            (api.de_serialize_fmu_state)(c, blob.as_ptr() as *const fmi2Byte, blob.len(), &mut st)
        }
        Function::GetDirectionalDerivative => {
            let input = fmu.inputs.first().map_or(0, input_vr);
            (api.get_directional_derivative)(c, &out, 1, &input, 1, &1.0, &mut x)
        }
        Function::SetRealInputDerivatives => {
            let input = fmu.inputs.first().map_or(0, input_vr);
            (api.set_real_input_derivatives)(c, &input, 1, &1, &0.0)
        }
        Function::GetRealOutputDerivatives => {
            (api.get_real_output_derivatives)(c, &out, 1, &1, &mut x)
        }
        Function::DoStep => {
            // From the FMU's current time where it can tell (a legal getter).
            let mut t = 0.0;
            if in_state.is_some_and(|s| is_allowed(Function::GetStatus, s)) {
                h.ok((api.get_real_status)(c, fmi2LastSuccessfulTime, &mut t));
            }
            (api.do_step)(c, t, fmu.step, fmi2True)
        }
        Function::CancelStep => (api.cancel_step)(c),
        Function::GetStatus => (api.get_real_status)(c, fmi2LastSuccessfulTime, &mut x),
    }
}

fn input_vr(i: &Input) -> u32 {
    match *i {
        Input::Real { vr, .. } | Input::Integer { vr, .. } | Input::Boolean { vr, .. } => vr,
    }
}

/// The state machine of FMI 2.0 for the checks of [`crate::machine`].
impl Standard for Fmu {
    type State = State;
    type Function = Function;
    type Table = Fmi2Table;
    type Harness = Harness;

    const LIFE_CYCLE: &'static [State] = &[
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::Terminated,
        State::Error,
    ];
    const FORWARD: [Function; 3] = [
        Function::EnterInitializationMode,
        Function::ExitInitializationMode,
        Function::DoStep,
    ];
    const DO_STEP: Function = Function::DoStep;

    fn name(f: Function) -> &'static str {
        name(f)
    }
    /// The diagram of FMI 2.0.4 §4.2.4.
    fn after(f: Function, s: State) -> State {
        match f {
            Function::EnterInitializationMode => State::InitializationMode,
            Function::ExitInitializationMode | Function::DoStep => State::StepComplete,
            Function::Terminate => State::Terminated,
            Function::Reset => State::Instantiated,
            _ => s,
        }
    }
    fn model(&self) -> &str {
        self.model
    }
    fn lacks(&self, f: Function) -> bool {
        Fmu::lacks(self, f)
    }
    fn new_instance(&self) -> Harness {
        self.instantiate("walk")
    }
    fn null_instance(&self) -> Harness {
        Harness {
            c: ptr::null_mut(),
            rec: Box::default(),
            api: self.api,
        }
    }
    fn in_state(&self, s: State) -> Option<Harness> {
        Fmu::in_state(self, s)
    }
    unsafe fn call(&self, h: &Harness, f: Function, in_state: Option<State>) -> Outcome {
        outcome(call(self, h, f, in_state))
    }
    fn take(h: &Harness) -> Vec<Logged> {
        h.rec
            .take()
            .into_iter()
            .map(|m| Logged {
                error: m.status == fmi2Error as libc::c_int && m.category == "logStatusError",
                text: m.text,
            })
            .collect()
    }
    fn recovers(&self, h: &Harness) {
        h.ok(unsafe { (self.api.reset)(h.c) });
        h.init();
        h.ok(h.step(0.0, self.step));
    }
}

/// Every function refuses a NULL instance, and `fmi2FreeInstance(NULL)` is harmless.
pub fn every_function_refuses_a_null_instance(fmu: &Fmu) {
    crate::machine::every_function_refuses_a_null_instance(fmu);
    unsafe { (fmu.api.free_instance)(ptr::null_mut()) };
}

/// NULL argument pointers: refused with a message naming the argument,
/// no output changes, and a saved FMU state brings the instance back.
pub fn null_arguments_are_refused(fmu: &Fmu) {
    let api = fmu.api;
    let h = fmu.ready("nulls");
    let (t, _) = fmu.run(&h, 0.0, 0, 5);
    let before = fmu.outputs(&h);
    let out = fmu.real_outputs[0];
    let mut st: fmi2FMUstate = ptr::null_mut();
    h.ok(unsafe { (api.get_fmu_state)(h.c, &mut st) });
    let blob = serialize(&h, st);
    let c = h.c;
    let (mut x, mut n, mut other) = (0.0, 0usize, ptr::null_mut());
    let mut k = 0;
    loop {
        // SAFETY: `c` is live; every non-NULL pointer is valid.
        let (function, status) = unsafe {
            match k {
                0 => ("fmi2GetReal", (api.get_real)(c, ptr::null(), 1, &mut x)),
                1 => ("fmi2GetReal", (api.get_real)(c, &out, 1, ptr::null_mut())),
                2 => ("fmi2SetReal", (api.set_real)(c, ptr::null(), 1, &1.0)),
                3 => ("fmi2GetFMUstate", (api.get_fmu_state)(c, ptr::null_mut())),
                4 => ("fmi2SetFMUstate", (api.set_fmu_state)(c, ptr::null_mut())),
                5 => (
                    "fmi2SerializedFMUstateSize",
                    (api.serialized_fmu_state_size)(c, st, ptr::null_mut()),
                ),
                6 => (
                    "fmi2SerializedFMUstateSize",
                    (api.serialized_fmu_state_size)(c, ptr::null_mut(), &mut n),
                ),
                7 => (
                    "fmi2SerializeFMUstate",
                    (api.serialize_fmu_state)(c, st, ptr::null_mut(), blob.len()),
                ),
                8 => (
                    "fmi2DeSerializeFMUstate",
                    (api.de_serialize_fmu_state)(c, ptr::null(), blob.len(), &mut other),
                ),
                9 => (
                    "fmi2DeSerializeFMUstate",
                    (api.de_serialize_fmu_state)(
                        c,
                        blob.as_ptr() as *const fmi2Byte,
                        blob.len(),
                        ptr::null_mut(),
                    ),
                ),
                10 => (
                    "fmi2GetRealStatus",
                    (api.get_real_status)(c, fmi2LastSuccessfulTime, ptr::null_mut()),
                ),
                11 => (
                    "fmi2SetDebugLogging",
                    (api.set_debug_logging)(c, fmi2True, 1, ptr::null()),
                ),
                _ => break,
            }
        };
        crate::machine::refused(fmu, &h, outcome(status), function, &["NULL"], &before);
        assert!(other.is_null(), "{function}: a state was handed out");
        h.ok(unsafe { (api.set_fmu_state)(c, st) });
        k += 1;
    }
    fmu.drive(&h, t, 5);
    h.ok(unsafe { (api.free_fmu_state)(c, &mut st) });
}

fn outcome(s: fmi2Status) -> Outcome {
    match s {
        fmi2OK => Outcome::Ok,
        fmi2Error => Outcome::Error,
        _ => Outcome::Other,
    }
}

/// The FMU-state functions of FMI 2.0 for the checks of [`crate::machine`].
// The FMU states are opaque handles that the layer checks before use (it
// refuses stale and foreign ones, which is what these checks test), so any
// pointer may be passed.
#[allow(clippy::not_unsafe_ptr_arg_deref)]
impl Snapshots for Fmu {
    type FmuState = fmi2FMUstate;
    const NO_STATE: fmi2FMUstate = ptr::null_mut();
    const SET_STATE: Function = Function::SetFMUstate;
    const SERIALIZE: Function = Function::SerializeFMUstate;
    const DESERIALIZE: Function = Function::DeSerializeFMUstate;

    fn ready(&self, name: &str) -> Harness {
        Fmu::ready(self, name)
    }
    fn run(&self, h: &Harness, t: f64, j0: usize, n: usize) -> (f64, Vec<Vec<u64>>) {
        Fmu::run(self, h, t, j0, n)
    }
    fn outputs(&self, h: &Harness) -> Vec<u64> {
        Fmu::outputs(self, h)
    }
    fn time(&self, h: &Harness) -> f64 {
        h.time()
    }
    fn ok(h: &Harness, o: Outcome) {
        assert_eq!(o, Outcome::Ok, "messages: {:?}", h.rec.texts());
    }
    fn get_state(&self, h: &Harness, st: &mut fmi2FMUstate) -> Outcome {
        outcome(unsafe { (self.api.get_fmu_state)(h.c, st) })
    }
    fn set_state(&self, h: &Harness, st: fmi2FMUstate) -> Outcome {
        outcome(unsafe { (self.api.set_fmu_state)(h.c, st) })
    }
    fn free_state(&self, h: &Harness, st: &mut fmi2FMUstate) -> Outcome {
        outcome(unsafe { (self.api.free_fmu_state)(h.c, st) })
    }
    fn serialize(&self, h: &Harness, st: fmi2FMUstate) -> Vec<u8> {
        serialize(h, st)
    }
    fn serialize_into(&self, h: &Harness, st: fmi2FMUstate, buf: &mut [u8]) -> Outcome {
        let n = buf.len();
        outcome(unsafe {
            (self.api.serialize_fmu_state)(h.c, st, buf.as_mut_ptr() as *mut fmi2Byte, n)
        })
    }
    fn deserialize(&self, h: &Harness, bytes: &[u8], st: &mut fmi2FMUstate) -> Outcome {
        let n = bytes.len();
        outcome(unsafe {
            (self.api.de_serialize_fmu_state)(h.c, bytes.as_ptr() as *const fmi2Byte, n, st)
        })
    }
}

/// Runs the suite for `fmu` as one `#[test]` per part, in a module named
/// `conformance_fmi2`; where the `fmi2*` functions of the FMU are in scope
/// (`use my_fmu::*;`, or the crate that invokes `fmi2::export_fmu!`):
///
/// ```ignore
/// conformance::fmi2_conformance!(MyModel);
/// conformance::fmi2_conformance!(Toy, step_failed = discard, fatal = panic_now);
/// ```
///
/// `step_failed` and `fatal` (`fn(&conformance::fmi2::Harness)`) drive an
/// instance from Step Complete into StepFailed and Fatal, for models that
/// have a way; without them those states are left out.
#[macro_export]
macro_rules! fmi2_conformance {
    ($model:ty $(, step_failed = $sf:expr)? $(, fatal = $fatal:expr)? $(,)?) => {
        #[allow(non_snake_case)]
        mod conformance_fmi2 {
            use super::*;
            static API: $crate::fmi2::Api = $crate::fmi2_api!();
            fn fmu() -> $crate::fmi2::suite::Fmu {
                #[allow(unused_mut, unused_assignments)]
                let mut step_failed: Option<fn(&$crate::fmi2::Harness)> = None;
                $(step_failed = Some($sf);)?
                #[allow(unused_mut, unused_assignments)]
                let mut fatal: Option<fn(&$crate::fmi2::Harness)> = None;
                $(fatal = Some($fatal);)?
                $crate::fmi2::suite::Fmu::of::<$model>(&API, step_failed, fatal)
            }
            #[test]
            fn every_function_in_every_state_follows_the_table() {
                let fmu = fmu();
                let states = $crate::fmi2::suite::REACHABLE.len()
                    - fmu.step_failed.is_none() as usize
                    - fmu.fatal.is_none() as usize;
                let n = $crate::machine::every_function_in_every_state_follows_the_table(&fmu);
                assert_eq!(n, states * $crate::fmi2::suite::Function::ALL.len());
            }
            #[test]
            fn random_walks_follow_the_table() {
                let n = $crate::machine::random_walks_follow_the_table(&fmu(), 40, 150);
                assert_eq!(n, 40 * 150);
            }
            #[test]
            fn every_function_refuses_a_null_instance() {
                $crate::fmi2::suite::every_function_refuses_a_null_instance(&fmu());
            }
            #[test]
            fn null_arguments_are_refused() {
                $crate::fmi2::suite::null_arguments_are_refused(&fmu());
            }
            #[test]
            fn bad_states_are_refused() {
                $crate::machine::bad_states_are_refused(&fmu());
            }
            #[test]
            fn fmu_states_round_trip_bit_identically() {
                $crate::machine::fmu_states_round_trip_bit_identically(&fmu());
            }
        }
    };
}
