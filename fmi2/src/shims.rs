#![allow(non_upper_case_globals)]
//! Layer 2: from C pointers to safe calls.
//!
//! Each function here is the body of one FMI function, generic over the
//! model. It checks the component pointer, turns `(pointer, length)` pairs
//! into slices (a NULL array with a non-zero length is an error naming the
//! argument), runs the safe [`Instance`] method inside `catch_unwind`, logs a
//! failure as "fmi2X: message" and returns the C status. A panic anywhere
//! below becomes `fmi2Fatal`, a log line, and state Fatal: unwinding into a C
//! importer would be undefined behaviour.
//!
//! [`export_fmu!`](crate::export_fmu) expands the `#[no_mangle] extern "C"`
//! functions that call these.
//!
//! ## Safety
//!
//! Every `pub unsafe fn` here has the contract of the FMI function it
//! implements (FMI 2.0.4 §2.1): each pointer argument is NULL or valid for the
//! length the call gives, strings are NUL-terminated, and the instance is
//! one this layer made and has not freed (checked by its magic, which
//! catches most violations but cannot make them sound). Under that contract
//! each shim's body is at most one `unsafe` block that only hands the pointers to
//! the helpers [`instance`], `slice`, `slice_mut`, `out_ptr` and `opt_str`;
//! they hold the unsafe operations, each with its reason. Below the shims
//! nothing sees a raw pointer: [`Instance`] is safe code, and an FMU state
//! travels as a checked `StateHandle` (`fmi2::fmu_state`).
#![allow(clippy::missing_safety_doc)]

use crate::instance::Instance;
use crate::ffi::{self, opt_str, out_ptr, panic_text, Dialect, StateShims};
use crate::state::Function;
use crate::status::{Fmi2Error, Fmi2Res, Fmi2Result};
use crate::types::*;
use crate::Model;
use libc::{c_char, c_int, size_t};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// How these shims word a bad array argument.
const D: Dialect = Dialect { length: "nvr =", values: "value" };

/// The instance behind an instance pointer ([`ffi::instance`]).
///
/// # Safety
/// As [`ffi::instance`].
pub unsafe fn instance<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    // SAFETY: the caller's contract.
    unsafe { ffi::instance(c) }
}

/// `fmi2FreeInstance` ([`ffi::free_raw`]).
///
/// # Safety
/// As [`ffi::free_raw`].
pub unsafe fn free_raw<M: Model>(c: fmi2Component) {
    // SAFETY: the caller's contract.
    unsafe { ffi::free_raw::<Instance<M>>(c) }
}

/// Runs `f` on the instance behind `c` with panic containment ([`ffi::call`]).
///
/// # Safety
/// As [`ffi::instance`].
unsafe fn call<M: Model>(
    c: fmi2Component,
    fname: &'static str,
    f: impl FnOnce(&mut Instance<M>) -> Fmi2Result,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { ffi::call(c, fname, f) }
}

pub unsafe fn get_types_platform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

pub unsafe fn get_version() -> *const c_char {
    VERSION.as_ptr()
}

pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: c_int,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    unsafe {
        catch_unwind(AssertUnwindSafe(|| {
        let Some(cb) = functions.as_ref() else {
            eprintln!("fmi2Instantiate: functions (fmi2CallbackFunctions*) is NULL; no logger to report through");
            return ptr::null_mut();
        };
        let Some(logger) = cb.logger else {
            eprintln!("fmi2Instantiate: functions->logger is NULL; an FMU needs a logger to report errors");
            return ptr::null_mut();
        };
        let report = |msg: &str| {
            let text = crate::logging::c_string(&format!("fmi2Instantiate: {msg}"));
            logger(cb.componentEnvironment, c"?".as_ptr(), fmi2Status::fmi2Error as c_int,
                c"logStatusError".as_ptr(), c"%s".as_ptr(), text.as_ptr());
        };
        let name = match opt_str(instance_name, "instanceName") {
            Ok(Some(n)) => n,
            Ok(None) => {
                report("instanceName is NULL");
                return ptr::null_mut();
            }
            Err(e) => {
                report(e.message());
                return ptr::null_mut();
            }
        };
        let (guid, res) = match (opt_str(guid, "fmuGUID"), opt_str(resource_location, "fmuResourceLocation")) {
            (Ok(g), Ok(r)) => (g, r),
            (Err(e), _) | (_, Err(e)) => {
                report(e.message());
                return ptr::null_mut();
            }
        };
        match Instance::<M>::instantiate(name, fmu_type, guid, res, cb, logging_on != fmi2False) {
            Some(b) => b.into_raw(),
            None => ptr::null_mut(),
        }
    }))
    .unwrap_or_else(|p| {
        eprintln!("fmi2Instantiate: the model panicked: {}", panic_text(&*p));
        ptr::null_mut()
    })
    }
}

pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    unsafe {
        let _ = catch_unwind(AssertUnwindSafe(|| free_raw::<M>(c)));
    }
}

pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: size_t,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetDebugLogging", |i| {
            let names = D.categories(categories, n)?;
            i.set_debug_logging(logging_on != fmi2False, &names)
        })
    }
}

pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetupExperiment", |i| {
            i.setup_experiment(
                start_time,
                (stop_time_defined != fmi2False).then_some(stop_time),
            )
        })
    }
}

pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2EnterInitializationMode", |i| {
            i.enter_initialization_mode()
        })
    }
}
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2ExitInitializationMode", |i| {
            i.exit_initialization_mode()
        })
    }
}
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { call::<M>(c, "fmi2Terminate", |i| i.terminate()) }
}
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { call::<M>(c, "fmi2Reset", |i| i.reset()) }
}

pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetReal", |i| {
            i.get_real(D.slice(vr, n, "vr[]")?, D.slice_mut(value, n, "value[]")?)
        })
    }
}
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetInteger", |i| {
            i.get_integer(D.slice(vr, n, "vr[]")?, D.slice_mut(value, n, "value[]")?)
        })
    }
}
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetBoolean", |i| {
            i.get_boolean(D.slice(vr, n, "vr[]")?, D.slice_mut(value, n, "value[]")?)
        })
    }
}
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetString", |i| {
            i.get_string(D.slice(vr, n, "vr[]")?, D.slice_mut(value, n, "value[]")?)
        })
    }
}

pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetReal", |i| {
            i.set(D.slice(vr, n, "vr[]")?, D.slice(value, n, "value[]")?)
        })
    }
}
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetInteger", |i| {
            i.set(D.slice(vr, n, "vr[]")?, D.slice(value, n, "value[]")?)
        })
    }
}
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetBoolean", |i| {
            let vals = D.slice(value, n, "value[]")?;
            i.set_mapped(D.slice(vr, n, "vr[]")?, vals, |b| Ok(b != fmi2False))
        })
    }
}
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: size_t,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetString", |i| {
            let vals = D.slice(value, n, "value[]")?;
            // Every string is checked before the references, as the message
            // order has always been; `set_mapped` then reads them again in place.
            for (k, p) in vals.iter().enumerate() {
                D.string_value(*p, k)?;
            }
            // (So the position in this closure's error text is never shown.)
            i.set_mapped(D.slice(vr, n, "vr[]")?, vals, |p| D.string_value(p, 0))
        })
    }
}

/// The names of the FMU-state functions, for [`ffi::fmu_states`].
const STATE_SHIMS: StateShims = StateShims {
    get: "fmi2GetFMUstate",
    set: "fmi2SetFMUstate",
    free: "fmi2FreeFMUstate",
    size: "fmi2SerializedFMUstateSize",
    serialize: "fmi2SerializeFMUstate",
    deserialize: "fmi2DeSerializeFMUstate",
    pointer: "FMUstate (fmi2FMUstate*)",
};

pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { ffi::fmu_states::get::<Instance<M>>(c, state, &STATE_SHIMS) }
}
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe { ffi::fmu_states::set::<Instance<M>>(c, state, &STATE_SHIMS) }
}
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { ffi::fmu_states::free::<Instance<M>>(c, state, &STATE_SHIMS) }
}
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut size_t,
) -> fmi2Status {
    unsafe { ffi::fmu_states::size::<Instance<M>>(c, state, size, &STATE_SHIMS) }
}
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: size_t,
) -> fmi2Status {
    let bytes = bytes as *mut u8;
    unsafe { ffi::fmu_states::serialize::<Instance<M>>(c, state, bytes, size, &STATE_SHIMS, &D) }
}
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: size_t,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let bytes = bytes as *const u8;
    unsafe { ffi::fmu_states::deserialize::<Instance<M>>(c, bytes, size, state, &STATE_SHIMS, &D) }
}

pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    _unknown: *const fmi2ValueReference,
    _n_unknown: size_t,
    _known: *const fmi2ValueReference,
    _n_known: size_t,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetDirectionalDerivative", |i| {
            i.unsupported(
            Function::GetDirectionalDerivative,
            "directional derivatives are not provided (providesDirectionalDerivative=\"false\")",
        )
        })
    }
}
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _n: size_t,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetRealInputDerivatives", |i| {
            i.unsupported(
            Function::SetRealInputDerivatives,
            "input derivatives are not used: inputs are held constant over a step (canInterpolateInputs=\"false\")",
        )
        })
    }
}
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _n: size_t,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetRealOutputDerivatives", |i| {
            i.unsupported(
                Function::GetRealOutputDerivatives,
                "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")",
            )
        })
    }
}

pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    unsafe { call::<M>(c, "fmi2DoStep", |i| i.do_step(t, h)) }
}
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2CancelStep", |i| {
            i.unsupported(Function::CancelStep, "fmi2DoStep runs synchronously (canRunAsynchronuously=\"false\"); there is no step to cancel")
        })
    }
}

fn kind_name(k: c_int) -> String {
    match k {
        fmi2DoStepStatus => "fmi2DoStepStatus".into(),
        fmi2PendingStatus => "fmi2PendingStatus".into(),
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".into(),
        fmi2Terminated => "fmi2Terminated".into(),
        other => format!("unknown fmi2StatusKind {other}"),
    }
}

/// A status this slave cannot deliver. FMI 2.0.5 §4.2.3: "If a status is
/// required which cannot be retrieved by the slave it returns fmi2Discard",
/// so the answer is `fmi2Discard`, which leaves the state as it was (an
/// `fmi2Error` here used to move the instance to Error, and a master that
/// polls after each step then could not step again). An unknown kind is a
/// status that cannot be retrieved either, so it is refused the same way.
/// Called in a state where no status query is allowed it is still an illegal
/// call sequence and `fmi2Error`, like every other call.
fn no_such_status(i: &Instance<impl Model>, getter: &str, k: c_int) -> Fmi2Result {
    i.check(Function::GetStatus)?;
    let extra = if matches!(k, fmi2DoStepStatus | fmi2PendingStatus) {
        " (only defined after fmi2DoStep returned fmi2Pending, which this layer's fmi2DoStep never does: it runs synchronously)"
    } else {
        ""
    };
    Err(Fmi2Error::Discard(format!(
        "{} is not available through {getter}{extra}",
        kind_name(k)
    )))
}

pub unsafe fn get_status<M: Model>(c: fmi2Component, k: c_int, value: *mut c_int) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetStatus", |i| {
            let _ = out_ptr(value, "value (fmi2Status*)")?;
            no_such_status(i, "fmi2GetStatus", k)
        })
    }
}
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    k: c_int,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetRealStatus", |i| {
            let out = out_ptr(value, "value (fmi2Real*)")?;
            if k == fmi2LastSuccessfulTime {
                *out = i.last_successful_time()?;
                Ok(Fmi2Res::Ok)
            } else {
                no_such_status(i, "fmi2GetRealStatus", k)
            }
        })
    }
}
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    k: c_int,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetIntegerStatus", |i| {
            let _ = out_ptr(value, "value (fmi2Integer*)")?;
            no_such_status(i, "fmi2GetIntegerStatus", k)
        })
    }
}
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    k: c_int,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetBooleanStatus", |i| {
            let out = out_ptr(value, "value (fmi2Boolean*)")?;
            if k == fmi2Terminated {
                *out = if i.wants_to_terminate()? {
                    fmi2True
                } else {
                    fmi2False
                };
                Ok(Fmi2Res::Ok)
            } else {
                no_such_status(i, "fmi2GetBooleanStatus", k)
            }
        })
    }
}
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    k: c_int,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetStringStatus", |i| {
            let _ = out_ptr(value, "value (fmi2String*)")?;
            no_such_status(i, "fmi2GetStringStatus", k)
        })
    }
}

/// Expands the 33 FMI 2.0 Co-Simulation functions for `$model` as
/// `#[no_mangle] pub unsafe extern "C"` items in the invoking crate. Invoke it
/// once, in the crate that is built as the `cdylib` (and not in two crates
/// linked into the same binary: the symbols would clash).
///
/// The functions are also ordinary Rust items, so tests can call
/// `my_crate::fmi2DoStep(...)` directly through the rlib. All but the four
/// without an instance argument are forwarders, listed by name and
/// signature for [`__fmi_forward!`](crate::__fmi_forward), which
/// `fmi3::export_fmu3!` uses as well.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        mod __fmi2_exports {
            use super::*;
            use $crate::libc::{c_char, c_int, size_t};
            use $crate::shims as s;
            use $crate::types::*;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                s::get_types_platform()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
                s::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: c_int,
                guid: fmi2String,
                res: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                s::instantiate::<M>(name, ty, guid, res, functions, visible, logging_on)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                s::free_instance::<M>(c)
            }

            $crate::__fmi_forward! { s, M, fmi2Component, fmi2Status;
                fmi2SetDebugLogging(on: fmi2Boolean, n: size_t, cats: *const fmi2String) => set_debug_logging;
                fmi2SetupExperiment(
                    tol_defined: fmi2Boolean, tol: fmi2Real, start: fmi2Real,
                    stop_defined: fmi2Boolean, stop: fmi2Real
                ) => setup_experiment;
                fmi2EnterInitializationMode() => enter_initialization_mode;
                fmi2ExitInitializationMode() => exit_initialization_mode;
                fmi2Terminate() => terminate;
                fmi2Reset() => reset;
                fmi2GetReal(vr: *const fmi2ValueReference, n: size_t, v: *mut fmi2Real) => get_real;
                fmi2GetInteger(vr: *const fmi2ValueReference, n: size_t, v: *mut fmi2Integer) => get_integer;
                fmi2GetBoolean(vr: *const fmi2ValueReference, n: size_t, v: *mut fmi2Boolean) => get_boolean;
                fmi2GetString(vr: *const fmi2ValueReference, n: size_t, v: *mut fmi2String) => get_string;
                fmi2SetReal(vr: *const fmi2ValueReference, n: size_t, v: *const fmi2Real) => set_real;
                fmi2SetInteger(vr: *const fmi2ValueReference, n: size_t, v: *const fmi2Integer) => set_integer;
                fmi2SetBoolean(vr: *const fmi2ValueReference, n: size_t, v: *const fmi2Boolean) => set_boolean;
                fmi2SetString(vr: *const fmi2ValueReference, n: size_t, v: *const fmi2String) => set_string;
                fmi2GetFMUstate(st: *mut fmi2FMUstate) => get_fmu_state;
                fmi2SetFMUstate(st: fmi2FMUstate) => set_fmu_state;
                fmi2FreeFMUstate(st: *mut fmi2FMUstate) => free_fmu_state;
                fmi2SerializedFMUstateSize(st: fmi2FMUstate, size: *mut size_t) => serialized_fmu_state_size;
                fmi2SerializeFMUstate(st: fmi2FMUstate, b: *mut fmi2Byte, size: size_t) => serialize_fmu_state;
                fmi2DeSerializeFMUstate(b: *const fmi2Byte, size: size_t, st: *mut fmi2FMUstate) => de_serialize_fmu_state;
                fmi2GetDirectionalDerivative(
                    u: *const fmi2ValueReference, nu: size_t, k: *const fmi2ValueReference, nk: size_t,
                    dk: *const fmi2Real, du: *mut fmi2Real
                ) => get_directional_derivative;
                fmi2SetRealInputDerivatives(
                    vr: *const fmi2ValueReference, n: size_t, order: *const fmi2Integer, v: *const fmi2Real
                ) => set_real_input_derivatives;
                fmi2GetRealOutputDerivatives(
                    vr: *const fmi2ValueReference, n: size_t, order: *const fmi2Integer, v: *mut fmi2Real
                ) => get_real_output_derivatives;
                fmi2DoStep(t: fmi2Real, h: fmi2Real, no_prior: fmi2Boolean) => do_step;
                fmi2CancelStep() => cancel_step;
                fmi2GetStatus(k: c_int, v: *mut c_int) => get_status;
                fmi2GetRealStatus(k: c_int, v: *mut fmi2Real) => get_real_status;
                fmi2GetIntegerStatus(k: c_int, v: *mut fmi2Integer) => get_integer_status;
                fmi2GetBooleanStatus(k: c_int, v: *mut fmi2Boolean) => get_boolean_status;
                fmi2GetStringStatus(k: c_int, v: *mut fmi2String) => get_string_status;
            }
        }
        pub use __fmi2_exports::*;
    };
}

/// Exported functions that hand their arguments, after the instance, to
/// the shim of the same arguments in the module `$s` (used by
/// [`export_fmu!`] and `fmi3::export_fmu3!`): `$inst` is the standard's
/// instance type, `$status` its status.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi_forward {
    ($s:ident, $m:ty, $inst:ty, $status:ty;
     $( $name:ident ( $($arg:ident : $t:ty),* ) => $shim:ident; )*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: $inst, $($arg: $t),*) -> $status {
            $s::$shim::<$m>(c, $($arg),*)
        }
    )*};
}
