//! The safe FMI 3.0 instance: one struct per `fmi3Instance`, holding the
//! model, the time, the state of the state machine and the logger. It
//! serves any [`fmi2::Model`]: the model, its variable table, the
//! value-reference index, the set rules, the range checks, the drift-free
//! clock and the FMU-state envelope are the `fmi2` crate's, so both FMI
//! versions run the same code on the same data. Only the state machine, the
//! logger and the C types differ.
//!
//! Every method returns `fmi2::Fmi2Result`; the FMI 3.0 statuses are the
//! FMI 2.0 ones without `fmi2Pending`, and the shims turn them into
//! `fmi3Status`.
use crate::state::{Fmi3Table, Function, State};
use crate::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status};
use fmi2::clock::SimTime;
use fmi2::ffi::CallTarget;
use fmi2::table::StateTable;
use fmi2::instance::{resource_dir_from_uri, GetValue, SetValue, VrIndex};
use fmi2::logging::{
    c_string, LogFilter, LogSink, LOG_STATUS_ERROR, LOG_STATUS_FATAL, LOG_STATUS_WARNING,
};
use fmi2::types::fmi2Status;
use fmi2::variables::{Access, Causality, VarType, Variable};
use fmi2::{Fmi2Error, Fmi2Res, Fmi2Result, InstantiateContext, Model};
use fmi2::fmu_state::{FmuStates, Snapshot, StateFunctions, StateNames, StateRegistry};
use std::ffi::CString;
use std::path::PathBuf;
use uuid::Uuid;

/// Written into every live instance; a pointer that does not carry it was
/// not made by this layer (or was freed) and is refused.
const INSTANCE_MAGIC: u64 = 0x464d_4933_494e_5354; // "FMI3INST"

/// The FMI 3.0 type name of a table type, for messages (FMI 3.0 renamed
/// Real to Float64 and Integer to Int32).
pub fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// The importer's `logMessage` callback with the instance's environment and
/// debug filter (FMI 3.0 §2.3.1). The policy is that of the FMI 2.0 layer:
/// warnings, errors and fatal errors are always sent; other messages only
/// when logging is on and their category enabled.
pub struct Logger {
    callback: unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Status,
        *const libc::c_char,
        *const libc::c_char,
    ),
    env: fmi3InstanceEnvironment,
    pub(crate) filter: LogFilter,
}

impl Logger {
    /// Logs `message` with `status` under the category of that status.
    pub fn log_status(&self, status: fmi3Status, message: &str) {
        let category = match status {
            fmi3Status::fmi3Warning | fmi3Status::fmi3Discard => LOG_STATUS_WARNING,
            fmi3Status::fmi3Fatal => LOG_STATUS_FATAL,
            _ => LOG_STATUS_ERROR,
        };
        self.send(status, category, message);
    }

    /// Sends `message` if the policy allows it.
    pub fn send(&self, status: fmi3Status, category: &str, message: &str) {
        if status == fmi3Status::fmi3OK && !self.filter.is_enabled(category) {
            return;
        }
        let category = c_string(category);
        let message = c_string(message);
        // SAFETY: the callback was non-NULL at instantiation and both strings
        // are NUL-terminated and outlive the call.
        unsafe { (self.callback)(self.env, status, category.as_ptr(), message.as_ptr()) }
    }
}

impl LogSink for Logger {
    fn log(&self, status: fmi2Status, category: &str, message: &str) {
        self.send(fmi3Status::from_fmi2(status), category, message);
    }
    fn is_enabled(&self, category: &str) -> bool {
        self.filter.is_enabled(category)
    }
}

/// How FMI 3.0 names the FMU state and its transfer functions, for the
/// messages of the shared registry (`fmi2::fmu_state`).
pub const FMI3_NAMES: StateNames = StateNames {
    state: "FMUState",
    serialize: "fmi3SerializeFMUState",
    deserialize: "fmi3DeserializeFMUState",
};

/// What `fmi3InstantiateCoSimulation` passes, after the shim checked it.
pub struct InstantiateArgs<'a> {
    pub instance_name: &'a str,
    pub token: Option<&'a str>,
    pub resource_path: Option<&'a str>,
    pub logging_on: bool,
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
    pub n_required_intermediate: usize,
}

/// One FMU instance. `repr(C)` keeps `magic` first for every `M`.
#[repr(C)]
pub struct Instance<M: Model> {
    magic: u64,
    pub(crate) logger: Logger,
    /// The model, the time, the experiment and the state-machine state:
    /// what an FMU state copies.
    pub(crate) run: Snapshot<M, State>,
    ctx: InstantiateContext,
    token: Uuid,
    index: VrIndex,
    /// Value reference of the independent variable `time`.
    time_vr: u32,
    /// Keeps the strings of the last `fmi3GetString` alive until the next call.
    strings: Vec<CString>,
    /// The live FMU states this instance made (`fmi2::fmu_state`, shared
    /// with the FMI 2.0 layer); freed with it.
    states: StateRegistry<Snapshot<M, State>>,
}

/// The model's instantiation token: derived from the same canonical text
/// of the variable table as the FMI 2.0 GUID, in a namespace of its own, so
/// the two packages cannot be mistaken for each other (and an FMI 2.0 state
/// blob is refused by the FMI 3.0 instance with a message, not misread).
pub fn token_uuid<M: Model>(defaults: &M) -> Uuid {
    Uuid::new_v5(
        &crate::xml::TOKEN_NAMESPACE,
        fmi2::xml::canonical_table::<M>(defaults).as_bytes(),
    )
}

/// The token string of the model description: `{xxxxxxxx-…}`.
pub fn token<M: Model>(defaults: &M) -> String {
    format!("{{{}}}", token_uuid::<M>(defaults).hyphenated())
}

/// `resourcePath` of FMI 3.0 is a native path (with a trailing separator),
/// not a URI as in FMI 2.0. A `file:` URI is still accepted, since some
/// importers carried their FMI 2.0 habit over.
fn resource_dir(path: &str) -> Option<PathBuf> {
    if path.starts_with("file:") {
        return resource_dir_from_uri(path);
    }
    (!path.is_empty()).then(|| PathBuf::from(path))
}

impl<M: Model> Instance<M> {
    /// `fmi3InstantiateCoSimulation` after the shim has checked the strings.
    /// On failure the reason has been logged through `log_message`.
    pub fn instantiate(
        args: &InstantiateArgs,
        env: fmi3InstanceEnvironment,
        log_message: fmi3LogMessageCallback,
    ) -> Option<Box<Self>> {
        let logger = Logger {
            callback: log_message?,
            env,
            filter: LogFilter::new(M::INFO.log_categories, args.logging_on),
        };
        let fail = |msg: String| {
            logger.log_status(
                fmi3Status::fmi3Error,
                &format!("fmi3InstantiateCoSimulation: {msg}"),
            );
        };
        if args.event_mode_used {
            fail(format!(
                "eventModeUsed = true, but {} has no Event Mode (hasEventMode=\"false\")",
                M::INFO.model_name
            ));
            return None;
        }
        if args.n_required_intermediate != 0 {
            fail(format!(
                "{} required intermediate variables were given, but this FMU provides no intermediate update \
                 (providesIntermediateUpdate=\"false\")",
                args.n_required_intermediate
            ));
            return None;
        }
        // earlyReturnAllowed only permits the FMU to return early; it never does.
        let _ = args.early_return_allowed;
        let defaults = match fmi2::default_model::<M>() {
            Ok(d) => d,
            Err(e) => {
                fail(format!("the model's default values are invalid: {e}"));
                return None;
            }
        };
        let ours = token_uuid::<M>(&defaults);
        let ours_s = format!("{{{ours}}}");
        match args.token {
            None => {
                fail(format!("instantiationToken is NULL; this FMU is {ours_s}"));
                return None;
            }
            Some(t) if t != ours_s => {
                let hint = if t == fmi2::xml::guid::<M>(&defaults) {
                    " (that is the GUID of the FMI 2.0 package of this model: load the -fmi3 package's modelDescription.xml)"
                } else {
                    " (modelDescription.xml from another build?)"
                };
                fail(format!(
                    "instantiationToken '{t}' does not match this FMU's token {ours_s}{hint}"
                ));
                return None;
            }
            _ => {}
        }
        let ctx = InstantiateContext {
            instance_name: args.instance_name.to_owned(),
            resource_uri: args.resource_path.map(str::to_owned),
            resource_dir: args.resource_path.and_then(resource_dir),
        };
        let model = match M::instantiate(&ctx) {
            Ok(m) => m,
            Err(e) => {
                fail(e);
                return None;
            }
        };
        Some(Box::new(Instance {
            magic: INSTANCE_MAGIC,
            logger,
            run: Snapshot {
                model,
                time: SimTime::new(0.0),
                start_time: 0.0,
                stop_time: None,
                state: State::Instantiated,
            },
            ctx,
            token: ours,
            index: VrIndex::new(M::variables()),
            time_vr: crate::xml::time_vr::<M>(),
            strings: Vec::new(),
            states: StateRegistry::new(&FMI3_NAMES),
        }))
    }

    /// The instance behind an instance pointer: [`crate::shims::instance`],
    /// where the conversion lives (the shims are the only layer that holds
    /// raw pointers). Kept here for the tests that reach an instance from
    /// its pointer.
    ///
    /// # Safety
    /// As [`crate::shims::instance`].
    #[doc(hidden)]
    pub unsafe fn from_raw<'a>(c: *mut libc::c_void) -> Option<&'a mut Self> {
        // SAFETY: the caller's contract is the shim's.
        unsafe { crate::shims::instance(c) }
    }

    /// Hands the instance to C.
    pub fn into_raw(self: Box<Self>) -> *mut libc::c_void {
        Box::into_raw(self) as *mut libc::c_void
    }

    /// The model (for tests and tools).
    pub fn model(&self) -> &M {
        &self.run.model
    }
    /// Current state.
    pub fn state(&self) -> State {
        self.run.state
    }
    /// Current communication time, s.
    pub fn time(&self) -> f64 {
        self.run.time.get()
    }

    /// Records the outcome of a call: logs a failure as "fmi3X: message" and
    /// moves to Error or Fatal (FMI 3.0 §2.2.3).
    #[inline]
    pub(crate) fn finish(&mut self, fname: &str, r: Fmi2Result) -> fmi3Status {
        match r {
            Ok(res) => fmi3Status::from_fmi2(res.status()),
            Err(e) => self.failed(fname, e),
        }
    }

    #[cold]
    #[inline(never)]
    fn failed(&mut self, fname: &str, e: Fmi2Error) -> fmi3Status {
        let status = fmi3Status::from_fmi2(e.status());
        self.logger
            .log_status(status, &format!("{fname}: {}", e.message()));
        self.run.state = Fmi3Table::after_failure(&e, self.run.state);
        status
    }

    /// The state-table check of [`crate::state`].
    #[inline]
    pub fn check(&self, f: Function) -> Fmi2Result<()> {
        Fmi3Table::check(f, self.run.state)
    }

    /// `fmi3SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Fmi2Result {
        self.check(Function::SetDebugLogging)?;
        self.logger.filter.set(on, categories)?;
        Ok(Fmi2Res::Ok)
    }

    /// `fmi3EnterInitializationMode`: FMI 3.0 passes the experiment here
    /// (FMI 2.0 had `fmi2SetupExperiment`); the tolerance is not used, the
    /// models run at a fixed internal period.
    pub fn enter_initialization_mode(&mut self, start: f64, stop: Option<f64>) -> Fmi2Result {
        self.check(Function::EnterInitializationMode)?;
        self.run.set_experiment(start, stop)?;
        self.run.state = State::InitializationMode;
        Ok(Fmi2Res::Ok)
    }

    /// `fmi3ExitInitializationMode`: the model validates and builds itself;
    /// without Event Mode the instance goes straight to Step Mode.
    pub fn exit_initialization_mode(&mut self) -> Fmi2Result {
        self.check(Function::ExitInitializationMode)?;
        let t0 = self.run.start_time;
        let ((), res) = self.run.logged(&self.logger, |m, log| m.exit_initialization(t0, log))?;
        self.run.state = State::StepMode;
        Ok(res)
    }

    /// `fmi3Terminate`.
    pub fn terminate(&mut self) -> Fmi2Result {
        self.check(Function::Terminate)?;
        let ((), res) = self.run.logged(&self.logger, |m, log| m.terminate(log))?;
        self.run.state = State::Terminated;
        Ok(res)
    }

    /// `fmi3Reset`: back to Instantiated with the start values.
    pub fn reset(&mut self) -> Fmi2Result {
        self.check(Function::Reset)?;
        self.run.reset(&self.ctx, State::Instantiated)?;
        Ok(Fmi2Res::Ok)
    }

    /// The variable behind `vr`, which must be of the FMI 3.0 type `want`
    /// (see [`lookup`]).
    fn find(
        &self,
        vr: u32,
        want: Option<VarType>,
        want_name: &str,
    ) -> Fmi2Result<&'static Variable<M>> {
        lookup(&self.index, vr, want, want_name)
    }

    /// FMI 3.0 passes the number of values beside the number of references
    /// (for arrays); every variable here is a scalar, so they must agree.
    fn scalars(n_vr: usize, n_values: usize) -> Fmi2Result<()> {
        if n_vr != n_values {
            return Err(Fmi2Error::error(format!(
                "nValues = {n_values} but nValueReferences = {n_vr}; every variable of this FMU is a scalar"
            )));
        }
        Ok(())
    }

    /// `fmi3GetFloat64`, `fmi3GetInt32`, `fmi3GetBoolean`: every reference
    /// is checked before any value is written.
    pub fn get<T: GetValue, O: From<T>>(&mut self, vrs: &[u32], out: &mut [O]) -> Fmi2Result {
        self.check(Function::GetVariables)?;
        Self::scalars(vrs.len(), out.len())?;
        let name = type_name(T::TYPE);
        for vr in vrs {
            self.find(*vr, Some(T::TYPE), name)?;
        }
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let v = self.find(*vr, Some(T::TYPE), name)?;
            if let Some(x) = T::read(&v.access, &self.run.model) {
                *o = x.into();
            }
        }
        Ok(Fmi2Res::Ok)
    }

    /// `fmi3GetFloat64`: as [`Instance::get`], and the value reference of
    /// `time` ([`crate::xml::time_vr`]) reads the instance time.
    pub fn get_float64(&mut self, vrs: &[u32], out: &mut [f64]) -> Fmi2Result {
        self.check(Function::GetVariables)?;
        Self::scalars(vrs.len(), out.len())?;
        let tvr = self.time_vr;
        for vr in vrs.iter().filter(|vr| **vr != tvr) {
            self.find(*vr, Some(VarType::Real), "Float64")?;
        }
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = if *vr == tvr {
                self.run.time.get()
            } else {
                let v = self.find(*vr, Some(VarType::Real), "Float64")?;
                f64::read(&v.access, &self.run.model).unwrap_or(f64::NAN)
            };
        }
        Ok(Fmi2Res::Ok)
    }

    /// `fmi3GetString`: the pointers stay valid until the next call.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [*const libc::c_char]) -> Fmi2Result {
        self.check(Function::GetVariables)?;
        Self::scalars(vrs.len(), out.len())?;
        for vr in vrs {
            self.find(*vr, Some(VarType::String), "String")?;
        }
        self.strings.clear();
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Access::String { get, .. } =
                self.find(*vr, Some(VarType::String), "String")?.access
            {
                let s = c_string(get(&self.run.model));
                *o = s.as_ptr();
                self.strings.push(s);
            }
        }
        Ok(Fmi2Res::Ok)
    }

    /// A getter or setter of a type no variable of this FMU has
    /// (Float32, Int8 … UInt64, Binary, Clock): any reference is an error
    /// naming it; an empty call succeeds.
    pub fn no_such_type(
        &mut self,
        f: Function,
        vrs: &[u32],
        n_values: Option<usize>,
        type_name: &str,
    ) -> Fmi2Result {
        self.check(f)?;
        if let Some(n) = n_values {
            Self::scalars(vrs.len(), n)?;
        }
        if let Some(vr) = vrs.first() {
            self.find(*vr, None, type_name)?;
        }
        Ok(Fmi2Res::Ok)
    }

    /// All four setters; see [`fmi2::instance::Instance::set_mapped`], whose
    /// rules these are: every value is checked (reference, type, settable in
    /// this state, range) before any is written, and tunable parameters set
    /// while stepping go to a copy that the model validates first.
    pub fn set_mapped<S: Copy, T: SetValue>(
        &mut self,
        vrs: &[u32],
        values: &[S],
        to: impl Fn(S) -> Fmi2Result<T>,
    ) -> Fmi2Result {
        self.check(Function::SetVariables)?;
        Self::scalars(vrs.len(), values.len())?;
        let name = type_name(T::TYPE);
        let rules = self.run.state.fmi2_equivalent();
        let mut any_parameter = false;
        for (vr, x) in vrs.iter().zip(values) {
            let v = self.find(*vr, Some(T::TYPE), name)?;
            v.settable(rules).map_err(Fmi2Error::Error)?;
            if let Some(n) = to(*x)?.number() {
                v.check_range(n).map_err(Fmi2Error::Error)?;
            }
            any_parameter |= v.causality == Causality::Parameter;
        }
        let apply = |index: &VrIndex, model: &mut M| -> Fmi2Result<()> {
            for (vr, x) in vrs.iter().zip(values) {
                let v = lookup::<M>(index, *vr, Some(T::TYPE), name)?;
                to(*x)?.apply(&v.access, model);
            }
            Ok(())
        };
        let through_copy = self.run.state == State::StepMode && any_parameter;
        let index = &self.index;
        self.run
            .apply_checked(through_copy, &self.logger, |model| apply(index, model))
    }

    /// Setters whose values arrive as the Rust type.
    pub fn set<T: SetValue>(&mut self, vrs: &[u32], values: &[T]) -> Fmi2Result {
        self.set_mapped(vrs, values, |x| Ok(x))
    }

    /// `fmi3DoStep`. Returns `lastSuccessfulTime`; this FMU never asks for
    /// event handling, never terminates the simulation and never returns early.
    pub fn do_step(&mut self, tc: f64, h: f64) -> Fmi2Result<(f64, Fmi2Res)> {
        self.check(Function::DoStep)?;
        let res = self.run.step(tc, h, &self.logger, State::StepDiscarded)?;
        Ok((self.run.time.get(), res))
    }

    /// Refuses a capability this layer does not have, saying why (after the
    /// state check, so an illegal call is still reported as one).
    pub fn unsupported(&self, f: Function, why: &str) -> Fmi2Result {
        self.check(f)?;
        Err(Fmi2Error::error(why.to_owned()))
    }
}

/// The variable behind `vr` in the table of `M`, which must be of the
/// FMI 3.0 type `want` (`None`: a type no variable of this layer has, such
/// as Float32); the error names the reference and, for a wrong type, the
/// variable.
fn lookup<M: Model>(
    index: &VrIndex,
    vr: u32,
    want: Option<VarType>,
    want_name: &str,
) -> Fmi2Result<&'static Variable<M>> {
    let vars = M::variables();
    let Some(v) = index.row(vr).and_then(|i| vars.get(i)) else {
        if vr == crate::xml::time_vr::<M>() {
            return Err(Fmi2Error::error(format!(
                "value reference {vr} is the independent variable '{}', which is read with \
                 fmi3GetFloat64 and never set (the time advances with fmi3DoStep)",
                crate::xml::TIME_NAME
            )));
        }
        return Err(Fmi2Error::error(format!("unknown value reference {vr}")));
    };
    if Some(v.var_type()) != want {
        return Err(Fmi2Error::error(format!(
            "value reference {vr} is the {} variable '{}', not a {want_name}",
            type_name(v.var_type()),
            v.name
        )));
    }
    Ok(v)
}

/// The FMU-state calls of [`fmi2::fmu_state::FmuStates`], with the FMI 3.0 names.
impl<M: Model> FmuStates for Instance<M> {
    type Model = M;
    type State = State;
    type Function = Function;
    const FUNCTIONS: StateFunctions<Function> = StateFunctions {
        get: Function::GetFMUState,
        set: Function::SetFMUState,
        free: Function::FreeFMUState,
        size: Function::SerializedFMUStateSize,
        serialize: Function::SerializeFMUState,
        deserialize: Function::DeserializeFMUState,
        get_and_set_flag: "canGetAndSetFMUState",
        serialize_flag: "canSerializeFMUState",
        size_name: "fmi3SerializedFMUStateSize",
    };
    #[inline]
    fn check_call(&self, f: Function) -> Fmi2Result<()> {
        self.check(f)
    }
    fn run(&self) -> &Snapshot<M, State> {
        &self.run
    }
    fn run_mut(&mut self) -> &mut Snapshot<M, State> {
        &mut self.run
    }
    fn registry(&self) -> &StateRegistry<Snapshot<M, State>> {
        &self.states
    }
    fn registry_mut(&mut self) -> &mut StateRegistry<Snapshot<M, State>> {
        &mut self.states
    }
    fn envelope_id(&self) -> &Uuid {
        &self.token
    }
}

/// What the shared shim core (`fmi2::ffi`) needs of an FMI 3.0 instance.
impl<M: Model> CallTarget for Instance<M> {
    type Status = fmi3Status;
    const HANDLE: &'static str = "fmi3Instance";
    const ERROR: fmi3Status = fmi3Status::fmi3Error;
    fn model_name() -> &'static str {
        M::INFO.model_name
    }
    fn is_live(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }
    fn kill(&mut self) {
        self.magic = 0;
    }
    #[inline]
    fn finish(&mut self, fname: &str, r: Fmi2Result) -> fmi3Status {
        Instance::finish(self, fname, r)
    }
    fn panicked(&mut self, message: &str) -> fmi3Status {
        self.run.state = State::Fatal;
        self.logger
            .send(fmi3Status::fmi3Fatal, LOG_STATUS_FATAL, message);
        fmi3Status::fmi3Fatal
    }
}

