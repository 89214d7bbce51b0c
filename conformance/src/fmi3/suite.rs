//! The FMI 3.0 conformance suite, generated from the layer's state table
//! (`fmi3::state`: one mask of allowed states per function) and run for an
//! FMU through its exported functions ([`Api`]); one line runs it:
//! [`fmi3_conformance!`](crate::fmi3_conformance). The checks are those of
//! [`crate::fmi2::suite`], with the FMI 3.0 rules: an illegal call leaves
//! the instance in Error (FMI 3.0 §4.3), the transitions are those of the
//! Co-Simulation state machine without Event Mode (`hasEventMode="false"`:
//! `fmi3ExitInitializationMode` leads straight to Step Mode), and the
//! capabilities are read from the FMI 3.0 model description.
use super::{Api, Harness};
use crate::fmi2::suite::declared_absent;
use crate::machine::{Logged, Outcome, Snapshots, Standard};
use ::fmi2::Model;
use ::fmi3::state::{is_allowed, Fmi3Table};
pub use ::fmi3::state::{Function, State};
use ::fmi3::types::*;
use std::ptr;

use fmi3Status::*;

pub use crate::fmi2::suite::Input;

/// What the suite knows of one FMU: its functions, and what it reads from
/// the model's variable table and FMI 3.0 model description.
pub struct Fmu {
    pub api: &'static Api,
    pub model: &'static str,
    pub token: String,
    pub model_description: String,
    /// The default experiment's step size, s.
    pub step: f64,
    /// The value reference of the independent variable `time`.
    pub time: u32,
    pub float64_outputs: Vec<u32>,
    pub int32_outputs: Vec<u32>,
    pub bool_outputs: Vec<u32>,
    pub inputs: Vec<Input>,
    /// Drives an instance from Step Mode into Step Discarded, if the model has a way.
    pub step_discarded: Option<fn(&Harness)>,
    /// Drives an instance from Step Mode into Fatal, if the model has a way.
    pub fatal: Option<fn(&Harness)>,
}

impl Fmu {
    /// The description of model `M`, whose `fmi3*` functions are `api`.
    pub fn of<M: Model>(
        api: &'static Api,
        step_discarded: Option<fn(&Harness)>,
        fatal: Option<fn(&Harness)>,
    ) -> Self {
        let two = crate::fmi2::suite::Table::of::<M>();
        let defaults = ::fmi2::default_model::<M>().expect("the model's start values");
        Fmu {
            api,
            model: two.model,
            token: ::fmi3::token::<M>(&defaults),
            model_description: ::fmi3::xml::model_description::<M>()
                .expect("the model description"),
            step: two.step,
            time: ::fmi3::xml::time_vr::<M>(),
            float64_outputs: two.real_outputs,
            int32_outputs: two.int_outputs,
            bool_outputs: two.bool_outputs,
            inputs: two.inputs,
            step_discarded,
            fatal,
        }
    }

    /// A fresh instance, Instantiated.
    pub fn instantiate(&self, name: &str) -> Harness {
        Harness::new(self.api, name, &self.token, None)
    }

    /// A fresh instance in Step Mode at t = 0.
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
            State::InitializationMode => h.ok(unsafe {
                (self.api.enter_initialization_mode)(h.c, fmi3False, 0.0, 0.0, fmi3False, 0.0)
            }),
            State::StepMode => h.init(),
            State::StepDiscarded => {
                h.init();
                (self.step_discarded?)(&h);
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
            _ => return None,
        }
        h.rec.take();
        Some(h)
    }

    /// Every output as bits, read through the getters (which must succeed).
    pub fn outputs(&self, h: &Harness) -> Vec<u64> {
        let mut out: Vec<u64> = self
            .float64_outputs
            .iter()
            .map(|&vr| h.float64(vr).to_bits())
            .collect();
        out.extend(self.int32_outputs.iter().map(|&vr| h.int32(vr) as u64));
        out.extend(self.bool_outputs.iter().map(|&vr| h.boolean(vr) as u64));
        out
    }

    /// Step `j` of the input trajectory of [`crate::fmi2::suite::Fmu::drive`].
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
                h.ok(h.set_float64(vr, x.clamp(min, max)));
            }
        }
        let (s, last) = h.step_at(t, self.step);
        h.ok(s);
        assert_eq!(
            last,
            h.float64(self.time),
            "lastSuccessfulTime is the FMU's time"
        );
        last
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
        let xml = &self.model_description;
        let attribute = match f {
            Function::EnterEventMode | Function::UpdateDiscreteStates | Function::EnterStepMode => {
                "hasEventMode"
            }
            Function::GetDirectionalDerivative => "providesDirectionalDerivatives",
            Function::GetAdjointDerivative => "providesAdjointDerivatives",
            Function::GetVariableDependencies => "providesPerElementDependencies",
            Function::GetOutputDerivatives => "maxOutputDerivativeOrder",
            Function::EvaluateDiscreteStates => "providesEvaluateDiscreteStates",
            Function::GetClock
            | Function::SetClock
            | Function::GetIntervalShift
            | Function::SetIntervalShift => return !xml.contains("<Clock"),
            Function::EnterConfigurationMode | Function::ExitConfigurationMode => {
                return !xml.contains("structuralParameter")
            }
            _ => return false,
        };
        declared_absent(xml, attribute)
    }
}

/// The concrete function the suite calls for table entry `f`.
pub fn name(f: Function) -> &'static str {
    match f {
        Function::SetDebugLogging => "fmi3SetDebugLogging",
        Function::EnterInitializationMode => "fmi3EnterInitializationMode",
        Function::ExitInitializationMode => "fmi3ExitInitializationMode",
        Function::EnterEventMode => "fmi3EnterEventMode",
        Function::Terminate => "fmi3Terminate",
        Function::Reset => "fmi3Reset",
        Function::GetVariables => "fmi3GetFloat64",
        Function::SetVariables => "fmi3Set",
        Function::GetClock => "fmi3GetClock",
        Function::SetClock => "fmi3SetClock",
        Function::GetVariableDependencies => "fmi3GetNumberOfVariableDependencies",
        Function::GetFMUState => "fmi3GetFMUState",
        Function::SetFMUState => "fmi3SetFMUState",
        Function::FreeFMUState => "fmi3FreeFMUState",
        Function::SerializedFMUStateSize => "fmi3SerializedFMUStateSize",
        Function::SerializeFMUState => "fmi3SerializeFMUState",
        Function::DeserializeFMUState => "fmi3DeserializeFMUState",
        Function::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
        Function::GetAdjointDerivative => "fmi3GetAdjointDerivative",
        Function::EnterConfigurationMode => "fmi3EnterConfigurationMode",
        Function::ExitConfigurationMode => "fmi3ExitConfigurationMode",
        Function::GetIntervalShift => "fmi3GetShiftDecimal",
        Function::SetIntervalShift => "fmi3SetShiftDecimal",
        Function::EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates",
        Function::UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
        Function::EnterStepMode => "fmi3EnterStepMode",
        Function::GetOutputDerivatives => "fmi3GetOutputDerivatives",
        Function::DoStep => "fmi3DoStep",
    }
}

/// The serialized bytes of state `st` of `h` (which must succeed).
fn serialize(h: &Harness, st: fmi3FMUState) -> Vec<u8> {
    let mut n = 0usize;
    h.ok(unsafe { (h.api.serialized_fmu_state_size)(h.c, st, &mut n) });
    let mut blob = vec![0u8; n];
    h.ok(unsafe { (h.api.serialize_fmu_state)(h.c, st, blob.as_mut_ptr(), n) });
    blob
}

/// A serialized state of a twin instance in Step Mode.
fn twin_blob(fmu: &Fmu) -> Vec<u8> {
    let t = fmu.ready("twin");
    let mut st: fmi3FMUState = ptr::null_mut();
    t.ok(unsafe { (fmu.api.get_fmu_state)(t.c, &mut st) });
    serialize(&t, st)
}

fn input_vr(i: &Input) -> u32 {
    match *i {
        Input::Real { vr, .. } | Input::Integer { vr, .. } | Input::Boolean { vr, .. } => vr,
    }
}

/// Calls the function of table entry `f` on `h.c` with valid arguments, as
/// an importer in a legal sequence would.
///
/// # Safety
/// `h.c` is NULL or a live instance of `fmu`.
pub unsafe fn call(fmu: &Fmu, h: &Harness, f: Function, in_state: Option<State>) -> fmi3Status {
    let (api, c) = (fmu.api, h.c);
    let out = fmu.float64_outputs[0];
    let input = fmu.inputs.first().map_or(0, input_vr);
    let (mut x, mut b, mut n) = (0.0f64, 0u8, 0usize);
    let mut st: fmi3FMUState = ptr::null_mut();
    let mut own_state = || {
        if in_state.is_some_and(|s| is_allowed(Function::GetFMUState, s)) {
            h.ok((api.get_fmu_state)(c, &mut st));
        }
        st
    };
    match f {
        Function::SetDebugLogging => (api.set_debug_logging)(c, fmi3True, 0, ptr::null()),
        Function::EnterInitializationMode => {
            (api.enter_initialization_mode)(c, fmi3False, 0.0, 0.0, fmi3False, 0.0)
        }
        Function::ExitInitializationMode => (api.exit_initialization_mode)(c),
        Function::EnterEventMode => (api.enter_event_mode)(c),
        Function::Terminate => (api.terminate)(c),
        Function::Reset => (api.reset)(c),
        Function::GetVariables => (api.get_float64)(c, &out, 1, &mut x, 1),
        Function::SetVariables => match fmu.inputs.first() {
            Some(Input::Real { vr, start, .. }) => (api.set_float64)(c, vr, 1, start, 1),
            Some(Input::Integer { vr, start }) => (api.set_int32)(c, vr, 1, start, 1),
            Some(Input::Boolean { vr, start }) => {
                (api.set_boolean)(c, vr, 1, &(*start as fmi3Boolean), 1)
            }
            None => panic!("{}: the suite needs an input", fmu.model),
        },
        Function::GetClock => (api.get_clock)(c, ptr::null(), 0, &mut b),
        Function::SetClock => (api.set_clock)(c, ptr::null(), 0, &b),
        Function::GetVariableDependencies => {
            (api.get_number_of_variable_dependencies)(c, out, &mut n)
        }
        Function::GetFMUState => {
            let s = (api.get_fmu_state)(c, &mut st);
            if s == fmi3OK {
                h.ok((api.free_fmu_state)(c, &mut st));
            }
            s
        }
        Function::SetFMUState => {
            let st = own_state();
            (api.set_fmu_state)(c, st)
        }
        Function::FreeFMUState => {
            let mut st = own_state();
            (api.free_fmu_state)(c, &mut st)
        }
        Function::SerializedFMUStateSize => {
            let st = own_state();
            (api.serialized_fmu_state_size)(c, st, &mut n)
        }
        Function::SerializeFMUState => {
            let st = own_state();
            let mut buf = vec![0u8; 1 << 16];
            let mut n = buf.len();
            if !st.is_null() {
                h.ok((api.serialized_fmu_state_size)(c, st, &mut n));
            }
            (api.serialize_fmu_state)(c, st, buf.as_mut_ptr(), n)
        }
        Function::DeserializeFMUState => {
            let blob = twin_blob(fmu);
            (api.deserialize_fmu_state)(c, blob.as_ptr(), blob.len(), &mut st)
        }
        Function::GetDirectionalDerivative => {
            (api.get_directional_derivative)(c, &out, 1, &input, 1, &1.0, 1, &mut x, 1)
        }
        Function::GetAdjointDerivative => {
            (api.get_adjoint_derivative)(c, &out, 1, &input, 1, &1.0, 1, &mut x, 1)
        }
        Function::EnterConfigurationMode => (api.enter_configuration_mode)(c),
        Function::ExitConfigurationMode => (api.exit_configuration_mode)(c),
        Function::GetIntervalShift => (api.get_shift_decimal)(c, ptr::null(), 0, &mut x),
        Function::SetIntervalShift => (api.set_shift_decimal)(c, ptr::null(), 0, &x),
        Function::EvaluateDiscreteStates => (api.evaluate_discrete_states)(c),
        Function::UpdateDiscreteStates => {
            let (mut a, mut b2, mut c2, mut d, mut e) = (0u8, 0u8, 0u8, 0u8, 0u8);
            (api.update_discrete_states)(c, &mut a, &mut b2, &mut c2, &mut d, &mut e, &mut x)
        }
        Function::EnterStepMode => (api.enter_step_mode)(c),
        Function::GetOutputDerivatives => (api.get_output_derivatives)(c, &out, 1, &1, &mut x, 1),
        Function::DoStep => {
            // From the FMU's current time where it can tell (a legal getter).
            let mut t = 0.0;
            if in_state.is_some_and(|s| is_allowed(Function::GetVariables, s)) {
                h.ok((api.get_float64)(c, &fmu.time, 1, &mut t, 1));
            }
            let (mut ev, mut term, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
            (api.do_step)(
                c, t, fmu.step, fmi3True, &mut ev, &mut term, &mut early, &mut last,
            )
        }
    }
}

/// The state machine of FMI 3.0 for the checks of [`crate::machine`].
impl Standard for Fmu {
    type State = State;
    type Function = Function;
    type Table = Fmi3Table;
    type Harness = Harness;

    const LIFE_CYCLE: &'static [State] = &[
        State::Instantiated,
        State::InitializationMode,
        State::StepMode,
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
    /// The diagram of FMI 3.0 §4.3, without Event Mode.
    fn after(f: Function, s: State) -> State {
        match f {
            Function::EnterInitializationMode => State::InitializationMode,
            Function::ExitInitializationMode | Function::DoStep => State::StepMode,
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
                error: m.status == fmi3Error && m.category == "logStatusError",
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

/// Every function refuses a NULL instance, and `fmi3FreeInstance(NULL)` is harmless.
pub fn every_function_refuses_a_null_instance(fmu: &Fmu) {
    crate::machine::every_function_refuses_a_null_instance(fmu);
    unsafe { (fmu.api.free_instance)(ptr::null_mut()) };
}

/// NULL argument pointers: refused with a message naming the argument, no
/// output changes, and a saved FMU state brings the instance back.
pub fn null_arguments_are_refused(fmu: &Fmu) {
    let api = fmu.api;
    let h = fmu.ready("nulls");
    let (t, _) = fmu.run(&h, 0.0, 0, 5);
    let before = fmu.outputs(&h);
    let out = fmu.float64_outputs[0];
    let mut st: fmi3FMUState = ptr::null_mut();
    h.ok(unsafe { (api.get_fmu_state)(h.c, &mut st) });
    let blob = serialize(&h, st);
    let c = h.c;
    let (mut x, mut n, mut other) = (0.0, 0usize, ptr::null_mut());
    let mut k = 0;
    loop {
        // SAFETY: `c` is live; every non-NULL pointer is valid.
        let (function, status) = unsafe {
            match k {
                0 => (
                    "fmi3GetFloat64",
                    (api.get_float64)(c, ptr::null(), 1, &mut x, 1),
                ),
                1 => (
                    "fmi3GetFloat64",
                    (api.get_float64)(c, &out, 1, ptr::null_mut(), 1),
                ),
                2 => (
                    "fmi3SetFloat64",
                    (api.set_float64)(c, ptr::null(), 1, &1.0, 1),
                ),
                3 => ("fmi3GetFMUState", (api.get_fmu_state)(c, ptr::null_mut())),
                4 => ("fmi3SetFMUState", (api.set_fmu_state)(c, ptr::null_mut())),
                5 => (
                    "fmi3SerializedFMUStateSize",
                    (api.serialized_fmu_state_size)(c, st, ptr::null_mut()),
                ),
                6 => (
                    "fmi3SerializedFMUStateSize",
                    (api.serialized_fmu_state_size)(c, ptr::null_mut(), &mut n),
                ),
                7 => (
                    "fmi3SerializeFMUState",
                    (api.serialize_fmu_state)(c, st, ptr::null_mut(), blob.len()),
                ),
                8 => (
                    "fmi3DeserializeFMUState",
                    (api.deserialize_fmu_state)(c, ptr::null(), blob.len(), &mut other),
                ),
                9 => (
                    "fmi3DeserializeFMUState",
                    (api.deserialize_fmu_state)(c, blob.as_ptr(), blob.len(), ptr::null_mut()),
                ),
                10 => (
                    "fmi3SetDebugLogging",
                    (api.set_debug_logging)(c, fmi3True, 1, ptr::null()),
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

fn outcome(s: fmi3Status) -> Outcome {
    match s {
        fmi3OK => Outcome::Ok,
        fmi3Error => Outcome::Error,
        _ => Outcome::Other,
    }
}

/// The FMU-state functions of FMI 3.0 for the checks of [`crate::machine`].
// The FMU states are opaque handles that the layer checks before use (it
// refuses stale and foreign ones, which is what these checks test), so any
// pointer may be passed.
#[allow(clippy::not_unsafe_ptr_arg_deref)]
impl Snapshots for Fmu {
    type FmuState = fmi3FMUState;
    const NO_STATE: fmi3FMUState = ptr::null_mut();
    const SET_STATE: Function = Function::SetFMUState;
    const SERIALIZE: Function = Function::SerializeFMUState;
    const DESERIALIZE: Function = Function::DeserializeFMUState;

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
        h.float64(self.time)
    }
    fn ok(h: &Harness, o: Outcome) {
        assert_eq!(o, Outcome::Ok, "messages: {:?}", h.rec.texts());
    }
    fn get_state(&self, h: &Harness, st: &mut fmi3FMUState) -> Outcome {
        outcome(unsafe { (self.api.get_fmu_state)(h.c, st) })
    }
    fn set_state(&self, h: &Harness, st: fmi3FMUState) -> Outcome {
        outcome(unsafe { (self.api.set_fmu_state)(h.c, st) })
    }
    fn free_state(&self, h: &Harness, st: &mut fmi3FMUState) -> Outcome {
        outcome(unsafe { (self.api.free_fmu_state)(h.c, st) })
    }
    fn serialize(&self, h: &Harness, st: fmi3FMUState) -> Vec<u8> {
        serialize(h, st)
    }
    fn serialize_into(&self, h: &Harness, st: fmi3FMUState, buf: &mut [u8]) -> Outcome {
        let n = buf.len();
        outcome(unsafe { (self.api.serialize_fmu_state)(h.c, st, buf.as_mut_ptr(), n) })
    }
    fn deserialize(&self, h: &Harness, bytes: &[u8], st: &mut fmi3FMUState) -> Outcome {
        let n = bytes.len();
        outcome(unsafe { (self.api.deserialize_fmu_state)(h.c, bytes.as_ptr(), n, st) })
    }
}

/// Runs the suite for `fmu` as one `#[test]` per part, in a module named
/// `conformance_fmi3`, where the `fmi3*` functions of the FMU are in scope:
///
/// ```ignore
/// conformance::fmi3_conformance!(MyModel);
/// conformance::fmi3_conformance!(Toy, step_discarded = discard, fatal = panic_now);
/// ```
#[macro_export]
macro_rules! fmi3_conformance {
    ($model:ty $(, step_discarded = $sd:expr)? $(, fatal = $fatal:expr)? $(,)?) => {
        #[allow(non_snake_case)]
        mod conformance_fmi3 {
            use super::*;
            static API: $crate::fmi3::Api = $crate::fmi3_api!();
            fn fmu() -> $crate::fmi3::suite::Fmu {
                #[allow(unused_mut, unused_assignments)]
                let mut step_discarded: Option<fn(&$crate::fmi3::Harness)> = None;
                $(step_discarded = Some($sd);)?
                #[allow(unused_mut, unused_assignments)]
                let mut fatal: Option<fn(&$crate::fmi3::Harness)> = None;
                $(fatal = Some($fatal);)?
                $crate::fmi3::suite::Fmu::of::<$model>(&API, step_discarded, fatal)
            }
            #[test]
            fn every_function_in_every_state_follows_the_table() {
                let fmu = fmu();
                let states = $crate::fmi3::suite::State::REACHABLE.len()
                    - fmu.step_discarded.is_none() as usize
                    - fmu.fatal.is_none() as usize;
                let n = $crate::machine::every_function_in_every_state_follows_the_table(&fmu);
                assert_eq!(n, states * $crate::fmi3::suite::Function::ALL.len());
            }
            #[test]
            fn random_walks_follow_the_table() {
                let n = $crate::machine::random_walks_follow_the_table(&fmu(), 40, 150);
                assert_eq!(n, 40 * 150);
            }
            #[test]
            fn every_function_refuses_a_null_instance() {
                $crate::fmi3::suite::every_function_refuses_a_null_instance(&fmu());
            }
            #[test]
            fn null_arguments_are_refused() {
                $crate::fmi3::suite::null_arguments_are_refused(&fmu());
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
