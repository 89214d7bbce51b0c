//! Driving an FMI 3.0 FMU through its exported C functions the way an
//! importer does: a `logMessage` callback that records every message
//! ([`Recorder`]), the table of the FMU's `fmi3*` functions ([`Api`],
//! gathered by [`fmi3_api!`](crate::fmi3_api)), and an instance with the
//! checks every such test makes ([`Harness`]). [`suite`] is the conformance
//! suite built on them. The FMI 3.0 log callback is an ordinary C function
//! (FMI 2.0's was variadic), so no ABI assumption is needed here.
use ::fmi3::types::*;
use libc::{c_char, c_void, size_t};
use std::ffi::CString;
use std::ptr;
use std::sync::Mutex;

pub mod suite;

/// One `logMessage` call.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// The `instanceEnvironment` the FMU passed back.
    pub env: usize,
    pub status: fmi3Status,
    pub category: String,
    pub text: String,
}

/// Collects the messages of one or more instances.
#[derive(Default)]
pub struct Recorder {
    pub messages: Mutex<Vec<Message>>,
}

/// The `fmi3LogMessageCallback` of a [`Recorder`] passed as the environment.
///
/// # Safety
/// `env` must point to a live [`Recorder`]; the strings are NULL or NUL-terminated.
pub unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    let rec = &*(env as *const Recorder);
    let m = Message {
        env: env as usize,
        status,
        category: crate::fmi2::text(category),
        text: crate::fmi2::text(message),
    };
    rec.messages.lock().unwrap().push(m);
}

impl Recorder {
    /// The environment pointer to pass with [`record`] (`self` must outlive the instance).
    pub fn env(&self) -> fmi3InstanceEnvironment {
        self as *const Recorder as *mut c_void
    }
    pub fn all(&self) -> Vec<Message> {
        self.messages.lock().unwrap().clone()
    }
    pub fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }
    pub fn texts(&self) -> Vec<String> {
        self.all().into_iter().map(|m| m.text).collect()
    }
    /// Does any message contain all of `parts`?
    pub fn has(&self, parts: &[&str]) -> bool {
        self.all()
            .iter()
            .any(|m| parts.iter().all(|p| m.text.contains(p)))
    }
}

type I = fmi3Instance;
type S = fmi3Status;
type Vr = *const fmi3ValueReference;
type Get<T> = unsafe extern "C" fn(I, Vr, size_t, *mut T, size_t) -> S;
type Set<T> = unsafe extern "C" fn(I, Vr, size_t, *const T, size_t) -> S;
type Derivative =
    unsafe extern "C" fn(I, Vr, size_t, Vr, size_t, *const f64, size_t, *mut f64, size_t) -> S;

/// The exported `fmi3*` functions of the FMU under test that the tests and
/// the suite call (one at least for every entry of the state table),
/// gathered by [`fmi3_api!`](crate::fmi3_api) where they are in scope.
pub struct Api {
    pub get_version: unsafe extern "C" fn() -> *const c_char,
    pub set_debug_logging: unsafe extern "C" fn(I, fmi3Boolean, size_t, *const fmi3String) -> S,
    pub instantiate: unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *const fmi3ValueReference,
        size_t,
        fmi3InstanceEnvironment,
        fmi3LogMessageCallback,
        fmi3IntermediateUpdateCallback,
    ) -> I,
    pub free_instance: unsafe extern "C" fn(I),
    pub enter_initialization_mode:
        unsafe extern "C" fn(I, fmi3Boolean, f64, f64, fmi3Boolean, f64) -> S,
    pub exit_initialization_mode: unsafe extern "C" fn(I) -> S,
    pub enter_event_mode: unsafe extern "C" fn(I) -> S,
    pub terminate: unsafe extern "C" fn(I) -> S,
    pub reset: unsafe extern "C" fn(I) -> S,
    pub get_float64: Get<fmi3Float64>,
    pub get_int32: Get<fmi3Int32>,
    pub get_boolean: Get<fmi3Boolean>,
    pub get_string: Get<fmi3String>,
    pub set_float64: Set<fmi3Float64>,
    pub set_int32: Set<fmi3Int32>,
    pub set_boolean: Set<fmi3Boolean>,
    pub set_string: Set<fmi3String>,
    pub get_clock: unsafe extern "C" fn(I, Vr, size_t, *mut fmi3Clock) -> S,
    pub set_clock: unsafe extern "C" fn(I, Vr, size_t, *const fmi3Clock) -> S,
    pub get_number_of_variable_dependencies:
        unsafe extern "C" fn(I, fmi3ValueReference, *mut size_t) -> S,
    pub get_fmu_state: unsafe extern "C" fn(I, *mut fmi3FMUState) -> S,
    pub set_fmu_state: unsafe extern "C" fn(I, fmi3FMUState) -> S,
    pub free_fmu_state: unsafe extern "C" fn(I, *mut fmi3FMUState) -> S,
    pub serialized_fmu_state_size: unsafe extern "C" fn(I, fmi3FMUState, *mut size_t) -> S,
    pub serialize_fmu_state: unsafe extern "C" fn(I, fmi3FMUState, *mut fmi3Byte, size_t) -> S,
    pub deserialize_fmu_state:
        unsafe extern "C" fn(I, *const fmi3Byte, size_t, *mut fmi3FMUState) -> S,
    pub get_directional_derivative: Derivative,
    pub get_adjoint_derivative: Derivative,
    pub enter_configuration_mode: unsafe extern "C" fn(I) -> S,
    pub exit_configuration_mode: unsafe extern "C" fn(I) -> S,
    pub get_shift_decimal: unsafe extern "C" fn(I, Vr, size_t, *mut f64) -> S,
    pub set_shift_decimal: unsafe extern "C" fn(I, Vr, size_t, *const f64) -> S,
    pub evaluate_discrete_states: unsafe extern "C" fn(I) -> S,
    pub update_discrete_states: unsafe extern "C" fn(
        I,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut f64,
    ) -> S,
    pub enter_step_mode: unsafe extern "C" fn(I) -> S,
    pub get_output_derivatives:
        unsafe extern "C" fn(I, Vr, size_t, *const fmi3Int32, *mut f64, size_t) -> S,
    pub do_step: unsafe extern "C" fn(
        I,
        f64,
        f64,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut f64,
    ) -> S,
}

/// The [`Api`](crate::fmi3::Api) of the `fmi3*` functions in scope:
/// `static API: conformance::fmi3::Api = conformance::fmi3_api!();`.
#[macro_export]
macro_rules! fmi3_api {
    () => {
        $crate::fmi3::Api {
            get_version: fmi3GetVersion,
            set_debug_logging: fmi3SetDebugLogging,
            instantiate: fmi3InstantiateCoSimulation,
            free_instance: fmi3FreeInstance,
            enter_initialization_mode: fmi3EnterInitializationMode,
            exit_initialization_mode: fmi3ExitInitializationMode,
            enter_event_mode: fmi3EnterEventMode,
            terminate: fmi3Terminate,
            reset: fmi3Reset,
            get_float64: fmi3GetFloat64,
            get_int32: fmi3GetInt32,
            get_boolean: fmi3GetBoolean,
            get_string: fmi3GetString,
            set_float64: fmi3SetFloat64,
            set_int32: fmi3SetInt32,
            set_boolean: fmi3SetBoolean,
            set_string: fmi3SetString,
            get_clock: fmi3GetClock,
            set_clock: fmi3SetClock,
            get_number_of_variable_dependencies: fmi3GetNumberOfVariableDependencies,
            get_fmu_state: fmi3GetFMUState,
            set_fmu_state: fmi3SetFMUState,
            free_fmu_state: fmi3FreeFMUState,
            serialized_fmu_state_size: fmi3SerializedFMUStateSize,
            serialize_fmu_state: fmi3SerializeFMUState,
            deserialize_fmu_state: fmi3DeserializeFMUState,
            get_directional_derivative: fmi3GetDirectionalDerivative,
            get_adjoint_derivative: fmi3GetAdjointDerivative,
            enter_configuration_mode: fmi3EnterConfigurationMode,
            exit_configuration_mode: fmi3ExitConfigurationMode,
            get_shift_decimal: fmi3GetShiftDecimal,
            set_shift_decimal: fmi3SetShiftDecimal,
            evaluate_discrete_states: fmi3EvaluateDiscreteStates,
            update_discrete_states: fmi3UpdateDiscreteStates,
            enter_step_mode: fmi3EnterStepMode,
            get_output_derivatives: fmi3GetOutputDerivatives,
            do_step: fmi3DoStep,
        }
    };
}

/// One instance with its own boxed [`Recorder`], freed on drop.
pub struct Harness {
    /// The instance; NULL if the FMU refused.
    pub c: fmi3Instance,
    pub rec: Box<Recorder>,
    /// The functions of the FMU, for the calls the helpers do not cover.
    pub api: &'static Api,
}

impl Harness {
    /// `fmi3InstantiateCoSimulation` without Event Mode; `c` is NULL if the
    /// FMU refused (the reason is in `rec`).
    pub fn try_new(
        api: &'static Api,
        name: &str,
        token: &str,
        resource_path: Option<&str>,
        logging_on: bool,
    ) -> Self {
        let rec = Box::new(Recorder::default());
        let (n, t) = (CString::new(name).unwrap(), CString::new(token).unwrap());
        let r = resource_path.map(|r| CString::new(r).unwrap());
        // SAFETY: every pointer is valid for the call; `rec` outlives the instance.
        let c = unsafe {
            (api.instantiate)(
                n.as_ptr(),
                t.as_ptr(),
                r.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
                fmi3False,
                logging_on as fmi3Boolean,
                fmi3False,
                fmi3False,
                ptr::null(),
                0,
                rec.env(),
                Some(record),
                None,
            )
        };
        Harness { c, rec, api }
    }
    /// As [`Harness::try_new`], failing the test if the FMU refused.
    pub fn new(api: &'static Api, name: &str, token: &str, resource_path: Option<&str>) -> Self {
        let h = Self::try_new(api, name, token, resource_path, false);
        assert!(
            !h.c.is_null(),
            "fmi3InstantiateCoSimulation refused: {:?}",
            h.rec.texts()
        );
        h
    }
    /// Initialization Mode in (start 0 s, no stop time) and out: in Step Mode at t = 0.
    pub fn init(&self) {
        // SAFETY (here and below): `c` is this harness's live instance.
        self.ok(unsafe {
            (self.api.enter_initialization_mode)(self.c, fmi3False, 0.0, 0.0, fmi3False, 0.0)
        });
        self.ok(unsafe { (self.api.exit_initialization_mode)(self.c) });
    }
    /// Asserts `fmi3OK`.
    pub fn ok(&self, s: fmi3Status) {
        assert_eq!(s, fmi3Status::fmi3OK, "messages: {:?}", self.rec.texts());
    }
    /// Asserts `fmi3Error`, and that the last message logged is an error
    /// (status and category) containing all `parts`.
    pub fn err(&self, s: fmi3Status, parts: &[&str]) {
        assert_eq!(s, fmi3Status::fmi3Error, "messages: {:?}", self.rec.texts());
        let last = self
            .rec
            .all()
            .into_iter()
            .last()
            .expect("an error must be logged");
        assert_eq!(last.status, fmi3Status::fmi3Error);
        assert_eq!(last.category, "logStatusError");
        assert!(
            parts.iter().all(|p| last.text.contains(p)),
            "{:?} does not contain {parts:?}",
            last.text
        );
    }
    /// `fmi3GetFloat64` of one variable, which must succeed.
    pub fn float64(&self, vr: u32) -> f64 {
        let mut v = f64::NAN;
        self.ok(unsafe { (self.api.get_float64)(self.c, &vr, 1, &mut v, 1) });
        v
    }
    /// `fmi3GetInt32` of one variable, which must succeed.
    pub fn int32(&self, vr: u32) -> i32 {
        let mut v = -1;
        self.ok(unsafe { (self.api.get_int32)(self.c, &vr, 1, &mut v, 1) });
        v
    }
    /// `fmi3GetBoolean` of one variable, which must succeed and write exactly 1 or 0.
    pub fn boolean(&self, vr: u32) -> bool {
        let mut v = 7u8;
        self.ok(unsafe { (self.api.get_boolean)(self.c, &vr, 1, &mut v, 1) });
        assert!(v == fmi3True || v == fmi3False, "fmi3GetBoolean wrote {v}");
        v == fmi3True
    }
    pub fn set_float64(&self, vr: u32, x: f64) -> fmi3Status {
        unsafe { (self.api.set_float64)(self.c, &vr, 1, &x, 1) }
    }
    pub fn set_int32(&self, vr: u32, x: i32) -> fmi3Status {
        unsafe { (self.api.set_int32)(self.c, &vr, 1, &x, 1) }
    }
    pub fn set_bool(&self, vr: u32, b: bool) -> fmi3Status {
        unsafe { (self.api.set_boolean)(self.c, &vr, 1, &(b as fmi3Boolean), 1) }
    }
    /// `fmi3DoStep(t, h)`; also returns `lastSuccessfulTime` and checks the
    /// three flags this layer never raises.
    pub fn step_at(&self, t: f64, h: f64) -> (fmi3Status, f64) {
        let (mut ev, mut term, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
        let s = unsafe {
            (self.api.do_step)(
                self.c, t, h, fmi3True, &mut ev, &mut term, &mut early, &mut last,
            )
        };
        if s != fmi3Status::fmi3Fatal {
            assert_eq!(
                (ev, term, early),
                (fmi3False, fmi3False, fmi3False),
                "flags after {s:?}"
            );
        }
        (s, last)
    }
    /// `fmi3DoStep(t, h)`.
    pub fn step(&self, t: f64, h: f64) -> fmi3Status {
        self.step_at(t, h).0
    }
}

impl Drop for Harness {
    fn drop(&mut self) {
        // SAFETY: `c` is NULL (a no-op) or this harness's instance, freed once.
        unsafe { (self.api.free_instance)(self.c) };
    }
}
