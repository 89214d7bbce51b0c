//! Driving an FMI 2.0 FMU through its exported C functions the way an
//! importer does: a logger callback that records every message
//! ([`Recorder`]), the table of the FMU's `fmi2*` functions ([`Api`],
//! gathered by [`fmi2_api!`](crate::fmi2_api)), and an instance with the
//! checks every such test makes ([`Harness`]). [`suite`] is the conformance
//! suite built on them.
//!
//! Stable Rust cannot *define* a C-variadic function, so the recorder is an
//! ordinary `extern "C"` function with the one extra argument the layer
//! always passes (the message for the `"%s"` format), cast to the variadic
//! pointer type. On the System V x86-64 and AArch64 Linux ABIs a variadic
//! call passes these six pointer/int arguments exactly as a plain call does,
//! so the callee reads them correctly. This is for tests on those platforms
//! only; a real importer's logger is a genuine C variadic.
use ::fmi2::types::*;
use libc::{c_char, c_int, c_void, size_t};
use std::ffi::{CStr, CString};
use std::ptr;
use std::sync::Mutex;

pub mod random;
pub mod suite;

/// One logger call.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// The `componentEnvironment` the FMU passed back.
    pub env: usize,
    pub instance: String,
    pub status: c_int,
    pub category: String,
    /// The format argument (the layer always passes `"%s"`).
    pub format: String,
    /// The text, read from the first variadic argument.
    pub text: String,
}

/// Collects the messages of one or more instances.
#[derive(Default)]
pub struct Recorder {
    pub messages: Mutex<Vec<Message>>,
}

/// # Safety
/// `p` is NULL or NUL-terminated.
pub(crate) unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".into()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: c_int,
    category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    let rec = &*(env as *const Recorder);
    let m = Message {
        env: env as usize,
        instance: text(instance),
        status,
        category: text(category),
        format: text(format),
        text: text(arg),
    };
    rec.messages.lock().unwrap().push(m);
}

impl Recorder {
    /// Callbacks whose logger records into `self` (which must outlive the instance).
    pub fn callbacks(&self) -> fmi2CallbackFunctions {
        type Plain = unsafe extern "C" fn(
            fmi2ComponentEnvironment,
            fmi2String,
            c_int,
            fmi2String,
            fmi2String,
            *const c_char,
        );
        // SAFETY: see the module documentation (same registers for this call).
        let logger: fmi2CallbackLogger =
            unsafe { std::mem::transmute::<Plain, fmi2CallbackLogger>(record) };
        fmi2CallbackFunctions {
            logger: Some(logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: self as *const Recorder as *mut c_void,
        }
    }
    /// All messages so far.
    pub fn all(&self) -> Vec<Message> {
        self.messages.lock().unwrap().clone()
    }
    /// Removes and returns all messages.
    pub fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }
    /// The texts of all messages.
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

type C = fmi2Component;
type S = fmi2Status;
type Vr = *const fmi2ValueReference;
type Get<T> = unsafe extern "C" fn(C, Vr, size_t, *mut T) -> S;
type Set<T> = unsafe extern "C" fn(C, Vr, size_t, *const T) -> S;
type StatusOf<T> = unsafe extern "C" fn(C, c_int, *mut T) -> S;

/// Every exported `fmi2*` function of the FMU under test, gathered by
/// [`fmi2_api!`](crate::fmi2_api) where the crate's `fmi2*` items are in
/// scope, so that tests go through the very `extern "C"` functions an
/// importer loads.
pub struct Api {
    pub get_types_platform: unsafe extern "C" fn() -> *const c_char,
    pub get_version: unsafe extern "C" fn() -> *const c_char,
    pub set_debug_logging: unsafe extern "C" fn(C, fmi2Boolean, size_t, *const fmi2String) -> S,
    pub instantiate: unsafe extern "C" fn(
        fmi2String,
        c_int,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> C,
    pub free_instance: unsafe extern "C" fn(C),
    pub setup_experiment:
        unsafe extern "C" fn(C, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> S,
    pub enter_initialization_mode: unsafe extern "C" fn(C) -> S,
    pub exit_initialization_mode: unsafe extern "C" fn(C) -> S,
    pub terminate: unsafe extern "C" fn(C) -> S,
    pub reset: unsafe extern "C" fn(C) -> S,
    pub get_real: Get<fmi2Real>,
    pub get_integer: Get<fmi2Integer>,
    pub get_boolean: Get<fmi2Boolean>,
    pub get_string: Get<fmi2String>,
    pub set_real: Set<fmi2Real>,
    pub set_integer: Set<fmi2Integer>,
    pub set_boolean: Set<fmi2Boolean>,
    pub set_string: Set<fmi2String>,
    pub get_fmu_state: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> S,
    pub set_fmu_state: unsafe extern "C" fn(C, fmi2FMUstate) -> S,
    pub free_fmu_state: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> S,
    pub serialized_fmu_state_size: unsafe extern "C" fn(C, fmi2FMUstate, *mut size_t) -> S,
    pub serialize_fmu_state: unsafe extern "C" fn(C, fmi2FMUstate, *mut fmi2Byte, size_t) -> S,
    pub de_serialize_fmu_state:
        unsafe extern "C" fn(C, *const fmi2Byte, size_t, *mut fmi2FMUstate) -> S,
    pub get_directional_derivative:
        unsafe extern "C" fn(C, Vr, size_t, Vr, size_t, *const fmi2Real, *mut fmi2Real) -> S,
    pub set_real_input_derivatives:
        unsafe extern "C" fn(C, Vr, size_t, *const fmi2Integer, *const fmi2Real) -> S,
    pub get_real_output_derivatives:
        unsafe extern "C" fn(C, Vr, size_t, *const fmi2Integer, *mut fmi2Real) -> S,
    pub do_step: unsafe extern "C" fn(C, fmi2Real, fmi2Real, fmi2Boolean) -> S,
    pub cancel_step: unsafe extern "C" fn(C) -> S,
    pub get_status: StatusOf<c_int>,
    pub get_real_status: StatusOf<fmi2Real>,
    pub get_integer_status: StatusOf<fmi2Integer>,
    pub get_boolean_status: StatusOf<fmi2Boolean>,
    pub get_string_status: StatusOf<fmi2String>,
}

/// The [`Api`](crate::fmi2::Api) of the `fmi2*` functions in scope (those
/// of `fmi2::export_fmu!`, after `use my_fmu::*;` or in the crate that
/// invokes it): `static API: conformance::fmi2::Api = conformance::fmi2_api!();`.
#[macro_export]
macro_rules! fmi2_api {
    () => {
        $crate::fmi2::Api {
            get_types_platform: fmi2GetTypesPlatform,
            get_version: fmi2GetVersion,
            set_debug_logging: fmi2SetDebugLogging,
            instantiate: fmi2Instantiate,
            free_instance: fmi2FreeInstance,
            setup_experiment: fmi2SetupExperiment,
            enter_initialization_mode: fmi2EnterInitializationMode,
            exit_initialization_mode: fmi2ExitInitializationMode,
            terminate: fmi2Terminate,
            reset: fmi2Reset,
            get_real: fmi2GetReal,
            get_integer: fmi2GetInteger,
            get_boolean: fmi2GetBoolean,
            get_string: fmi2GetString,
            set_real: fmi2SetReal,
            set_integer: fmi2SetInteger,
            set_boolean: fmi2SetBoolean,
            set_string: fmi2SetString,
            get_fmu_state: fmi2GetFMUstate,
            set_fmu_state: fmi2SetFMUstate,
            free_fmu_state: fmi2FreeFMUstate,
            serialized_fmu_state_size: fmi2SerializedFMUstateSize,
            serialize_fmu_state: fmi2SerializeFMUstate,
            de_serialize_fmu_state: fmi2DeSerializeFMUstate,
            get_directional_derivative: fmi2GetDirectionalDerivative,
            set_real_input_derivatives: fmi2SetRealInputDerivatives,
            get_real_output_derivatives: fmi2GetRealOutputDerivatives,
            do_step: fmi2DoStep,
            cancel_step: fmi2CancelStep,
            get_status: fmi2GetStatus,
            get_real_status: fmi2GetRealStatus,
            get_integer_status: fmi2GetIntegerStatus,
            get_boolean_status: fmi2GetBooleanStatus,
            get_string_status: fmi2GetStringStatus,
        }
    };
}

/// One instance with its own [`Recorder`] (boxed, so its address, which the
/// FMU keeps as `componentEnvironment`, is stable), freed on drop. Its
/// helpers fail the test with every logged message when a call does not
/// return what they expect.
pub struct Harness {
    /// The instance; NULL if `fmi2Instantiate` refused.
    pub c: fmi2Component,
    pub rec: Box<Recorder>,
    /// The functions of the FMU, for the calls the helpers do not cover.
    pub api: &'static Api,
}

impl Harness {
    /// `fmi2Instantiate` as a Co-Simulation instance, not visible; `c` is
    /// NULL if the FMU refused (the reason is in `rec`).
    pub fn try_new(
        api: &'static Api,
        name: &str,
        guid: &str,
        resource_location: Option<&str>,
        logging_on: bool,
    ) -> Self {
        let rec = Box::new(Recorder::default());
        let cb = rec.callbacks();
        let (n, g) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
        let r = resource_location.map(|r| CString::new(r).unwrap());
        // SAFETY: every pointer is valid for the call; `rec` outlives the instance.
        let c = unsafe {
            (api.instantiate)(
                n.as_ptr(),
                fmi2CoSimulation,
                g.as_ptr(),
                r.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
                &cb,
                fmi2False,
                logging_on as fmi2Boolean,
            )
        };
        Harness { c, rec, api }
    }
    /// As [`Harness::try_new`], failing the test if the FMU refused.
    pub fn new(api: &'static Api, name: &str, guid: &str, resource_location: Option<&str>) -> Self {
        let h = Self::try_new(api, name, guid, resource_location, false);
        assert!(
            !h.c.is_null(),
            "fmi2Instantiate refused: {:?}",
            h.rec.texts()
        );
        h
    }
    /// Setup (start 0 s, no stop time), initialization mode in and out:
    /// ready to step at t = 0.
    pub fn init(&self) {
        // SAFETY (here and below): `c` is this harness's live instance.
        self.ok(unsafe {
            (self.api.setup_experiment)(self.c, fmi2False, 0.0, 0.0, fmi2False, 0.0)
        });
        self.ok(unsafe { (self.api.enter_initialization_mode)(self.c) });
        self.ok(unsafe { (self.api.exit_initialization_mode)(self.c) });
    }
    /// Asserts `fmi2OK`.
    pub fn ok(&self, s: fmi2Status) {
        assert_eq!(s, fmi2Status::fmi2OK, "messages: {:?}", self.rec.texts());
    }
    /// Asserts `fmi2Error`, and that the last message logged is an error
    /// (status and category) whose text contains all `parts`.
    pub fn err(&self, s: fmi2Status, parts: &[&str]) {
        assert_eq!(s, fmi2Status::fmi2Error, "messages: {:?}", self.rec.texts());
        let last = self
            .rec
            .all()
            .into_iter()
            .last()
            .expect("an error must be logged");
        assert_eq!(last.status, fmi2Status::fmi2Error as c_int);
        assert_eq!(last.category, "logStatusError");
        assert!(
            parts.iter().all(|p| last.text.contains(p)),
            "{:?} does not contain {parts:?}",
            last.text
        );
    }
    /// `fmi2GetReal` of one variable, which must succeed.
    pub fn real(&self, vr: u32) -> f64 {
        let mut v = f64::NAN;
        self.ok(unsafe { (self.api.get_real)(self.c, &vr, 1, &mut v) });
        v
    }
    /// `fmi2GetInteger` of one variable, which must succeed.
    pub fn int(&self, vr: u32) -> i32 {
        let mut v = -1;
        self.ok(unsafe { (self.api.get_integer)(self.c, &vr, 1, &mut v) });
        v
    }
    /// `fmi2GetBoolean` of one variable, which must succeed and write
    /// exactly `fmi2True` or `fmi2False`.
    pub fn boolean(&self, vr: u32) -> bool {
        let mut v = -1;
        self.ok(unsafe { (self.api.get_boolean)(self.c, &vr, 1, &mut v) });
        assert!(v == fmi2True || v == fmi2False, "fmi2GetBoolean wrote {v}");
        v == fmi2True
    }
    /// `fmi2SetReal` of one variable.
    pub fn set_real(&self, vr: u32, x: f64) -> fmi2Status {
        unsafe { (self.api.set_real)(self.c, &vr, 1, &x) }
    }
    /// `fmi2SetInteger` of one variable.
    pub fn set_int(&self, vr: u32, x: i32) -> fmi2Status {
        unsafe { (self.api.set_integer)(self.c, &vr, 1, &x) }
    }
    /// `fmi2SetBoolean` of one variable.
    pub fn set_bool(&self, vr: u32, b: bool) -> fmi2Status {
        unsafe { (self.api.set_boolean)(self.c, &vr, 1, &(b as fmi2Boolean)) }
    }
    /// `fmi2DoStep(t, h)` with `noSetFMUStatePriorToCurrentPoint` true.
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { (self.api.do_step)(self.c, t, h, fmi2True) }
    }
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`, which must succeed, s.
    pub fn time(&self) -> f64 {
        let mut t = f64::NAN;
        self.ok(unsafe { (self.api.get_real_status)(self.c, fmi2LastSuccessfulTime, &mut t) });
        t
    }
}

impl Drop for Harness {
    fn drop(&mut self) {
        // SAFETY: `c` is NULL (a no-op) or this harness's instance, freed once.
        unsafe { (self.api.free_instance)(self.c) };
    }
}
