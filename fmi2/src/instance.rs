//! The safe instance: one struct per `fmi2Component`, holding the model, the
//! time, the state of the state machine and the logger. Every method returns
//! [`Fmi2Result`]; the shims add the function name to the message, log it and
//! update the state (`fmi2Error` → Error, `fmi2Fatal` → Fatal, FMI 2.0.4 §2.1.3).
use crate::clock::SimTime;
use crate::fmu_state::{FmuStates, Snapshot, StateFunctions, StateRegistry, FMI2_NAMES};
use crate::ffi::CallTarget;
use crate::table::StateTable;
use crate::logging::{c_string, Log, LogFilter, Logger, LOG_STATUS_FATAL};
use crate::state::{Fmi2Table, Function, State};
use crate::status::{Fmi2Error, Fmi2Res, Fmi2Result};
use crate::types::{fmi2CallbackFunctions, fmi2CoSimulation, fmi2ModelExchange, fmi2Status};
use crate::variables::{Access, Causality, VarType, Variable};
use crate::{xml, InstantiateContext, Model};
use std::ffi::CString;
use std::path::PathBuf;
use uuid::Uuid;

/// Written into every live instance; a pointer that does not carry it was
/// not made by this layer (or was freed) and is refused.
const INSTANCE_MAGIC: u64 = 0x464d_4932_494e_5354; // "FMI2INST"

pub use crate::run::TIME_REL_TOL;

/// One FMU instance. `repr(C)` keeps `magic` first for every `M`.
#[repr(C)]
pub struct Instance<M: Model> {
    magic: u64,
    pub(crate) logger: Logger,
    /// The model, the time, the experiment and the state-machine state:
    /// what an FMU state copies.
    pub(crate) run: Snapshot<M, State>,
    ctx: InstantiateContext,
    guid: Uuid,
    index: VrIndex,
    /// Keeps the strings of the last `fmi2GetString` alive, as §2.1.7 requires
    /// until the next call.
    strings: Vec<CString>,
    /// The live FMU states this instance made (see [`crate::fmu_state`]);
    /// those the importer did not free go with the instance.
    states: StateRegistry<Snapshot<M, State>>,
}

/// Turns `fmuResourceLocation` into a folder when it is a `file:` URI
/// (`file:///abs/path`, `file://localhost/abs/path`, `file:/abs/path`),
/// decoding `%xx` escapes. Other schemes give `None`.
pub fn resource_dir_from_uri(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(r) = rest.strip_prefix("//") {
        // An authority follows: empty or "localhost".
        let slash = r.find('/')?;
        let host = &r[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        &r[slash..]
    } else {
        rest
    };
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok();
            if let Some(b) = hex.and_then(|h| u8::from_str_radix(h, 16).ok()) {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    let path = String::from_utf8(out).ok()?;
    Some(PathBuf::from(without_slash_before_drive(&path, cfg!(windows))))
}

/// On Windows `file:///C:/dir` names `C:/dir`: the slash before the drive
/// letter belongs to the URI (RFC 8089 §E.2), and `/C:/dir` is no path
/// there, so a resources folder given that way (fmpy, Dymola, OpenModelica
/// all do) would not be found.
fn without_slash_before_drive(path: &str, windows: bool) -> &str {
    let b = path.as_bytes();
    if windows && b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':' {
        &path[1..]
    } else {
        path
    }
}

/// Value reference → row of the variable table, looked up by every get and
/// set of every step. A dense table indexed by the value reference itself
/// costs one bounds check and one load; it is used whenever the references
/// are compact enough (at most [`DENSE_ROWS`] slots, or 8 per variable), and a
/// sorted array with binary search otherwise, so that a table with a
/// reference like 4_000_000_000 does not cost gigabytes.
#[derive(Debug)]
pub enum VrIndex {
    /// `rows[vr]` is the row, or [`VrIndex::NONE`].
    Dense(Box<[u32]>),
    /// `(vr, row)` sorted by `vr`.
    Sorted(Box<[(u32, u32)]>),
}

/// Slots a dense index may always use (16 KiB of `u32`).
pub(crate) const DENSE_ROWS: usize = 4096;

impl VrIndex {
    const NONE: u32 = u32::MAX;

    /// The index of a table whose value references are unique (checked by
    /// [`crate::variables::validate`] before any instance exists).
    pub fn new<M>(vars: &[Variable<M>]) -> Self {
        let slots = vars.iter().map(|v| v.vr as usize + 1).max().unwrap_or(0);
        if slots <= DENSE_ROWS.max(8 * vars.len()) {
            let mut rows = vec![Self::NONE; slots].into_boxed_slice();
            for (i, v) in vars.iter().enumerate() {
                rows[v.vr as usize] = i as u32;
            }
            VrIndex::Dense(rows)
        } else {
            let mut pairs: Vec<(u32, u32)> = vars
                .iter()
                .enumerate()
                .map(|(i, v)| (v.vr, i as u32))
                .collect();
            pairs.sort_unstable();
            VrIndex::Sorted(pairs.into_boxed_slice())
        }
    }

    /// The row of `vr`, if the table has it.
    pub fn row(&self, vr: u32) -> Option<usize> {
        match self {
            VrIndex::Dense(rows) => match rows.get(vr as usize) {
                Some(&r) if r != Self::NONE => Some(r as usize),
                _ => None,
            },
            VrIndex::Sorted(pairs) => pairs
                .binary_search_by_key(&vr, |&(v, _)| v)
                .ok()
                .map(|k| pairs[k].1 as usize),
        }
    }

    /// The variable behind `vr`, which must be of type `ty`; the error names
    /// the reference (and the variable, when only the type is wrong).
    fn find<M>(
        &self,
        vars: &'static [Variable<M>],
        vr: u32,
        ty: VarType,
    ) -> Fmi2Result<&'static Variable<M>> {
        let Some(v) = self.row(vr).and_then(|i| vars.get(i)) else {
            return Err(Fmi2Error::error(format!("unknown value reference {vr}")));
        };
        if v.var_type() != ty {
            return Err(Fmi2Error::error(format!(
                "value reference {vr} is the {} variable '{}', not a {}",
                v.var_type().as_str(),
                v.name,
                ty.as_str()
            )));
        }
        Ok(v)
    }
}

/// Scalars the getters return, so that one routine serves Real, Integer and Boolean.
pub trait GetValue: Sized {
    const TYPE: VarType;
    /// Reads it through the variable's getter (`None` only for another type,
    /// which the lookup has ruled out).
    fn read<M>(access: &Access<M>, model: &M) -> Option<Self>;
}

/// Scalars the setters accept, so that one routine serves all four types.
pub trait SetValue: Copy {
    const TYPE: VarType;
    /// The value as a number for the range check (`None`: no range).
    fn number(self) -> Option<f64>;
    /// Writes it through the variable's setter (the type was checked before).
    fn apply<M>(self, access: &Access<M>, model: &mut M);
}

/// `SetValue` (and with `get`, `GetValue`) for the Rust type of one `Access` variant.
macro_rules! scalar {
    ($t:ty, $variant:ident, $number:expr) => {
        impl SetValue for $t {
            const TYPE: VarType = VarType::$variant;
            fn number(self) -> Option<f64> {
                $number(self)
            }
            fn apply<M>(self, access: &Access<M>, model: &mut M) {
                if let Access::$variant { set: Some(set), .. } = access {
                    set(model, self)
                }
            }
        }
    };
    ($t:ty, $variant:ident, $number:expr, get) => {
        scalar!($t, $variant, $number);
        impl GetValue for $t {
            const TYPE: VarType = VarType::$variant;
            fn read<M>(access: &Access<M>, model: &M) -> Option<Self> {
                match access {
                    Access::$variant { get, .. } => Some(get(model)),
                    _ => None,
                }
            }
        }
    };
}
scalar!(f64, Real, Some, get);
scalar!(i32, Integer, |x| Some(x as f64), get);
scalar!(bool, Boolean, |_| None, get);
scalar!(&str, String, |_| None);

impl<M: Model> Instance<M> {
    /// `fmi2Instantiate` after the shim has checked the callback pointers.
    /// On failure the reason has been logged through `callbacks.logger`.
    pub fn instantiate(
        instance_name: &str,
        fmu_type: i32,
        guid: Option<&str>,
        resource_location: Option<&str>,
        callbacks: &fmi2CallbackFunctions,
        logging_on: bool,
    ) -> Option<Box<Self>> {
        let logger = Logger {
            callback: callbacks.logger?,
            env: callbacks.componentEnvironment,
            instance_name: c_string(instance_name),
            filter: LogFilter::new(M::INFO.log_categories, logging_on),
        };
        let fail = |msg: String| {
            logger.log_status(fmi2Status::fmi2Error, &format!("fmi2Instantiate: {msg}"));
        };
        if fmu_type != fmi2CoSimulation {
            let kind = if fmu_type == fmi2ModelExchange {
                " (ModelExchange)"
            } else {
                ""
            };
            fail(format!(
                "fmuType {fmu_type}{kind} is not supported: {} is a Co-Simulation FMU",
                M::INFO.model_name
            ));
            return None;
        }
        let defaults = match crate::default_model::<M>() {
            Ok(d) => d,
            Err(e) => {
                fail(format!("the model's default values are invalid: {e}"));
                return None;
            }
        };
        let ours = xml::guid_uuid::<M>(&defaults);
        let ours_s = format!("{{{ours}}}");
        match guid {
            None => {
                fail(format!("fmuGUID is NULL; this FMU is {ours_s}"));
                return None;
            }
            Some(g) if g != ours_s => {
                fail(format!("fmuGUID '{g}' does not match this FMU's GUID {ours_s} (modelDescription.xml from another build?)"));
                return None;
            }
            _ => {}
        }
        let ctx = InstantiateContext {
            instance_name: instance_name.to_owned(),
            resource_uri: resource_location.map(str::to_owned),
            resource_dir: resource_location.and_then(resource_dir_from_uri),
        };
        let model = match M::instantiate_logged(&ctx, &Log::new(&logger)) {
            Ok(m) => m,
            Err(e) => {
                fail(e);
                return None;
            }
        };
        let index = VrIndex::new(M::variables());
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
            guid: ours,
            index,
            strings: Vec::new(),
            states: StateRegistry::new(&FMI2_NAMES),
        }))
    }

    /// The instance behind a component pointer: [`crate::shims::instance`],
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
    /// The logger.
    pub fn logger(&self) -> &Logger {
        &self.logger
    }

    /// Records the outcome of a call: logs a failure as "fmi2X: message" and
    /// moves to Error or Fatal.
    #[inline]
    pub(crate) fn finish(&mut self, fname: &str, r: Fmi2Result) -> fmi2Status {
        match r {
            Ok(res) => res.status(),
            Err(e) => self.failed(fname, e),
        }
    }

    /// The cold half of [`Instance::finish`], kept out of line so that the
    /// successful path of every call stays a few instructions.
    #[cold]
    #[inline(never)]
    fn failed(&mut self, fname: &str, e: Fmi2Error) -> fmi2Status {
        self.logger
            .log_status(e.status(), &format!("{fname}: {}", e.message()));
        self.run.state = Fmi2Table::after_failure(&e, self.run.state);
        e.status()
    }

    /// The state-table check of [`crate::state`].
    #[inline]
    pub fn check(&self, f: Function) -> Fmi2Result<()> {
        Fmi2Table::check(f, self.run.state)
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Fmi2Result {
        self.check(Function::SetDebugLogging)?;
        self.logger.filter.set(on, categories)?;
        Ok(Fmi2Res::Ok)
    }

    /// `fmi2SetupExperiment` (the tolerance is not used: fixed-step model).
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Fmi2Result {
        self.check(Function::SetupExperiment)?;
        self.run.set_experiment(start, stop)?;
        Ok(Fmi2Res::Ok)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Fmi2Result {
        self.check(Function::EnterInitializationMode)?;
        self.run.time = SimTime::new(self.run.start_time);
        self.run.state = State::InitializationMode;
        Ok(Fmi2Res::Ok)
    }

    /// `fmi2ExitInitializationMode`: the model validates and builds itself.
    pub fn exit_initialization_mode(&mut self) -> Fmi2Result {
        self.check(Function::ExitInitializationMode)?;
        let t0 = self.run.start_time;
        let ((), res) = self.run.logged(&self.logger, |m, log| m.exit_initialization(t0, log))?;
        self.run.state = State::StepComplete;
        Ok(res)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Fmi2Result {
        self.check(Function::Terminate)?;
        let ((), res) = self.run.logged(&self.logger, |m, log| m.terminate(log))?;
        self.run.state = State::Terminated;
        Ok(res)
    }

    /// `fmi2Reset`: back to Instantiated with the start values (resources are read again).
    pub fn reset(&mut self) -> Fmi2Result {
        self.check(Function::Reset)?;
        self.run.reset(&self.ctx, State::Instantiated)?;
        Ok(Fmi2Res::Ok)
    }

    /// The three scalar getters: every reference is checked before any value
    /// is written, so a rejected call leaves `out` as it was.
    pub fn get<T: GetValue, O: From<T>>(&mut self, vrs: &[u32], out: &mut [O]) -> Fmi2Result {
        self.check(Function::GetVariables)?;
        let vars = M::variables();
        for vr in vrs {
            self.index.find(vars, *vr, T::TYPE)?;
        }
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let v = self.index.find(vars, *vr, T::TYPE)?;
            if let Some(x) = T::read(&v.access, &self.run.model) {
                *o = x.into();
            }
        }
        Ok(Fmi2Res::Ok)
    }
    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Fmi2Result {
        self.get::<f64, f64>(vrs, out)
    }
    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Fmi2Result {
        self.get::<i32, i32>(vrs, out)
    }
    /// `fmi2GetBoolean`, into `bool` or straight into `fmi2Boolean` (an `i32`,
    /// whose `From<bool>` gives exactly `fmi2True` = 1 and `fmi2False` = 0).
    pub fn get_boolean<O: From<bool>>(&mut self, vrs: &[u32], out: &mut [O]) -> Fmi2Result {
        self.get::<bool, O>(vrs, out)
    }
    /// `fmi2GetString`: the pointers written to `out` stay valid until the
    /// next call. The one getter that allocates: each text is copied into a
    /// NUL-terminated `CString` the instance keeps (§2.1.7).
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [*const libc::c_char]) -> Fmi2Result {
        self.check(Function::GetVariables)?;
        let vars = M::variables();
        for vr in vrs {
            self.index.find(vars, *vr, VarType::String)?;
        }
        self.strings.clear();
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Access::String { get, .. } = self.index.find(vars, *vr, VarType::String)?.access
            {
                let s = c_string(get(&self.run.model));
                *o = s.as_ptr();
                self.strings.push(s);
            }
        }
        Ok(Fmi2Res::Ok)
    }

    /// All four setters with the values as given: see [`Instance::set_mapped`].
    pub fn set<T: SetValue>(&mut self, vrs: &[u32], values: &[T]) -> Fmi2Result {
        self.set_mapped(vrs, values, |x| Ok(x))
    }

    /// All four setters: every value is checked (known reference, type,
    /// settable in this state, within min/max) before any is written, so a
    /// rejected call changes nothing. Tunable parameters set while stepping
    /// are applied to a copy that the model validates first.
    ///
    /// `to` turns the caller's representation (an `fmi2Boolean`, a C string)
    /// into the value, so no converted copy of the batch is needed: the batch
    /// is walked twice (check, then apply), and with the dense index a second
    /// lookup is cheaper than any allocation. `to` must give the same answer
    /// on both walks.
    pub fn set_mapped<S: Copy, T: SetValue>(
        &mut self,
        vrs: &[u32],
        values: &[S],
        to: impl Fn(S) -> Fmi2Result<T>,
    ) -> Fmi2Result {
        self.check(Function::SetVariables)?;
        let vars = M::variables();
        let mut any_parameter = false;
        for (vr, x) in vrs.iter().zip(values) {
            let v = self.index.find(vars, *vr, T::TYPE)?;
            v.settable(self.run.state).map_err(Fmi2Error::Error)?;
            if let Some(n) = to(*x)?.number() {
                v.check_range(n).map_err(Fmi2Error::Error)?;
            }
            any_parameter |= v.causality == Causality::Parameter;
        }
        let apply = |index: &VrIndex, model: &mut M| -> Fmi2Result<()> {
            for (vr, x) in vrs.iter().zip(values) {
                let v = index.find(vars, *vr, T::TYPE)?;
                to(*x)?.apply(&v.access, model);
            }
            Ok(())
        };
        let through_copy = self.run.state == State::StepComplete && any_parameter;
        let index = &self.index;
        self.run
            .apply_checked(through_copy, &self.logger, |model| apply(index, model))
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, tc: f64, h: f64) -> Fmi2Result {
        self.check(Function::DoStep)?;
        self.run.step(tc, h, &self.logger, State::StepFailed)
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&self) -> Fmi2Result<f64> {
        self.check(Function::GetStatus)?;
        Ok(self.run.time.get())
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: whether the model asks to
    /// stop ([`Model::wants_to_terminate`]).
    pub fn wants_to_terminate(&self) -> Fmi2Result<bool> {
        self.check(Function::GetStatus)?;
        Ok(self.run.model.wants_to_terminate())
    }

    /// Refuses a capability this layer does not have, saying why.
    pub fn unsupported(&self, f: Function, why: &str) -> Fmi2Result {
        self.check(f)?;
        Err(Fmi2Error::error(why.to_owned()))
    }
}

/// The FMU-state calls of [`crate::fmu_state::FmuStates`], with the FMI 2.0 names.
impl<M: Model> FmuStates for Instance<M> {
    type Model = M;
    type State = State;
    type Function = Function;
    const FUNCTIONS: StateFunctions<Function> = StateFunctions {
        get: Function::GetFMUstate,
        set: Function::SetFMUstate,
        free: Function::FreeFMUstate,
        size: Function::SerializedFMUstateSize,
        serialize: Function::SerializeFMUstate,
        deserialize: Function::DeSerializeFMUstate,
        get_and_set_flag: "canGetAndSetFMUstate",
        serialize_flag: "canSerializeFMUstate",
        size_name: "fmi2SerializedFMUstateSize",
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
        &self.guid
    }
}

/// What the shared shim core ([`crate::ffi`]) needs of an FMI 2.0 instance.
impl<M: Model> CallTarget for Instance<M> {
    type Status = fmi2Status;
    const HANDLE: &'static str = "fmi2Component";
    const ERROR: fmi2Status = fmi2Status::fmi2Error;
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
    fn finish(&mut self, fname: &str, r: Fmi2Result) -> fmi2Status {
        Instance::finish(self, fname, r)
    }
    fn panicked(&mut self, message: &str) -> fmi2Status {
        self.run.state = State::Fatal;
        self.logger
            .log(fmi2Status::fmi2Fatal, LOG_STATUS_FATAL, message);
        fmi2Status::fmi2Fatal
    }
}


#[cfg(test)]
mod tests {
    use super::*;

    fn table(vrs: &[u32]) -> Vec<Variable<()>> {
        vrs.iter()
            .map(|&vr| Variable::real_output("y", vr, |_| 0.0))
            .collect()
    }

    /// The row a linear scan finds: what the index must agree with.
    fn scan(vars: &[Variable<()>], vr: u32) -> Option<usize> {
        vars.iter().position(|v| v.vr == vr)
    }

    fn probes(vrs: &[u32]) -> Vec<u32> {
        let mut p: Vec<u32> = vrs
            .iter()
            .flat_map(|&v| [v.saturating_sub(1), v, v.saturating_add(1)])
            .collect();
        p.extend([0, 1, 4095, 4096, 4097, 1 << 20, u32::MAX - 1, u32::MAX]);
        p
    }

    #[test]
    fn compact_references_get_a_dense_index_that_agrees_with_a_scan() {
        // The Mechanoreception layout: groups of references up to the 900s.
        let vrs = [0, 1, 2, 10, 11, 100, 200, 201, 300, 905, 3];
        let vars = table(&vrs);
        let index = VrIndex::new(&vars);
        let VrIndex::Dense(rows) = &index else {
            panic!("expected a dense index, got {index:?}");
        };
        assert_eq!(rows.len(), 906, "one slot per reference up to the largest");
        for vr in probes(&vrs) {
            assert_eq!(index.row(vr), scan(&vars, vr), "valueReference {vr}");
        }
    }

    #[test]
    fn sparse_references_get_a_sorted_index_that_agrees_with_a_scan() {
        let vrs = [7, 4_000_000_000, 12, u32::MAX, 5000];
        let vars = table(&vrs);
        let index = VrIndex::new(&vars);
        let VrIndex::Sorted(pairs) = &index else {
            panic!("a reference of 4e9 must not get a dense index");
        };
        assert_eq!(pairs.len(), vrs.len());
        for vr in probes(&vrs) {
            assert_eq!(index.row(vr), scan(&vars, vr), "valueReference {vr}");
        }
    }

    #[test]
    fn a_drive_letter_loses_the_uri_slash_on_windows_only() {
        assert_eq!(without_slash_before_drive("/C:/fmu/resources", true), "C:/fmu/resources");
        assert_eq!(without_slash_before_drive("/z:/tmp", true), "z:/tmp");
        assert_eq!(without_slash_before_drive("/C:/fmu/resources", false), "/C:/fmu/resources");
        assert_eq!(without_slash_before_drive("/tmp/C:", true), "/tmp/C:");
        assert_eq!(without_slash_before_drive("/", true), "/");
    }

    #[test]
    fn an_empty_table_finds_nothing() {
        let index = VrIndex::new::<()>(&[]);
        assert_eq!(index.row(0), None);
        assert_eq!(index.row(u32::MAX), None);
    }

    #[test]
    fn dense_up_to_eight_slots_per_variable_beyond_the_fixed_limit() {
        // 1000 variables whose largest reference is 7999: 8000 slots, dense.
        let mut spread: Vec<u32> = (0..999).collect();
        spread.push(7999);
        assert!(matches!(VrIndex::new(&table(&spread)), VrIndex::Dense(_)));
        // Largest 8000: one slot past both limits, sorted.
        let mut sparse: Vec<u32> = (0..999).collect();
        sparse.push(8000);
        assert!(matches!(VrIndex::new(&table(&sparse)), VrIndex::Sorted(_)));
    }
}
