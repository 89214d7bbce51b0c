//! From C pointers to safe calls, for FMI 3.0.
//!
//! Each function here is the body of one FMI 3.0 function, generic over the
//! model: it checks the instance pointer, turns `(pointer, length)` pairs
//! into slices (a NULL array with a non-zero length is an error naming the
//! argument), runs the safe [`Instance`] method inside `catch_unwind`, logs a
//! failure as "fmi3X: message" and returns the C status. A panic anywhere
//! below becomes `fmi3Fatal`, a log line and state Fatal, never an unwind
//! into the importer. [`export_fmu3!`](crate::export_fmu3) expands the
//! `#[no_mangle] extern "C"` functions that call these.
//!
//! ## Safety
//!
//! Every `pub unsafe fn` here has the contract of the FMI function it
//! implements (FMI 3.0 §2.2): each pointer argument is NULL or valid for the
//! length the call gives, strings are NUL-terminated, and the instance is
//! one this layer made and has not freed (checked by its magic, which
//! catches most violations but cannot make them sound). Under that contract
//! each shim's body is at most one `unsafe` block that only hands the pointers to
//! the helpers [`instance`], `slice`, `slice_mut`, `out_ptr` and `opt_str`;
//! they hold the unsafe operations, each with its reason. Below the shims
//! nothing sees a raw pointer: [`Instance`] is safe code, and an FMU state
//! travels as a checked `StateHandle` (`fmi2::fmu_state`).
#![allow(clippy::missing_safety_doc, clippy::too_many_arguments)]

use crate::instance::{Instance, InstantiateArgs};
use crate::state::Function;
use crate::types::*;
use fmi2::ffi::{self, opt_str, out_ptr, panic_text, Dialect, StateShims};
use fmi2::{Fmi2Error, Fmi2Result, Model};
use libc::{c_char, size_t};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// How these shims word a bad array argument.
const D: Dialect = Dialect { length: "its length is", values: "values" };

/// The instance behind an instance pointer ([`ffi::instance`]).
///
/// # Safety
/// As [`ffi::instance`].
pub unsafe fn instance<'a, M: Model>(c: fmi3Instance) -> Option<&'a mut Instance<M>> {
    // SAFETY: the caller's contract.
    unsafe { ffi::instance(c) }
}

/// `fmi3FreeInstance` ([`ffi::free_raw`]).
///
/// # Safety
/// As [`ffi::free_raw`].
pub unsafe fn free_raw<M: Model>(c: fmi3Instance) {
    // SAFETY: the caller's contract.
    unsafe { ffi::free_raw::<Instance<M>>(c) }
}

/// Runs `f` on the instance behind `c` with panic containment ([`ffi::call`]).
///
/// # Safety
/// As [`ffi::instance`].
pub unsafe fn call<M: Model>(
    c: fmi3Instance,
    fname: &'static str,
    f: impl FnOnce(&mut Instance<M>) -> Fmi2Result,
) -> fmi3Status {
    // SAFETY: the caller's contract.
    unsafe { ffi::call(c, fname, f) }
}

pub unsafe fn get_version() -> *const c_char {
    VERSION.as_ptr()
}

/// Logs through a bare callback, before any instance exists.
unsafe fn report(
    log_message: fmi3LogMessageCallback,
    env: fmi3InstanceEnvironment,
    fname: &str,
    msg: &str,
) {
    unsafe {
        let text = fmi2::logging::c_string(&format!("{fname}: {msg}"));
        match log_message {
            Some(cb) => cb(
                env,
                fmi3Status::fmi3Error,
                c"logStatusError".as_ptr(),
                text.as_ptr(),
            ),
            None => eprintln!("{}", text.to_string_lossy()),
        }
    }
}

pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    _required: *const fmi3ValueReference,
    n_required: size_t,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    unsafe {
        const F: &str = "fmi3InstantiateCoSimulation";
        catch_unwind(AssertUnwindSafe(|| {
            if log_message.is_none() {
                report(
                    None,
                    env,
                    F,
                    "logMessage is NULL; an FMU needs a logger to report errors",
                );
                return ptr::null_mut();
            }
            let strings = (|| -> Fmi2Result<_> {
                let name = opt_str(instance_name, "instanceName")?
                    .ok_or_else(|| Fmi2Error::error("instanceName is NULL"))?;
                Ok((
                    name,
                    opt_str(token, "instantiationToken")?,
                    opt_str(resource_path, "resourcePath")?,
                ))
            })();
            let (name, token, resources) = match strings {
                Ok(s) => s,
                Err(e) => {
                    report(log_message, env, F, e.message());
                    return ptr::null_mut();
                }
            };
            let args = InstantiateArgs {
                instance_name: name,
                token,
                resource_path: resources,
                logging_on: logging_on != fmi3False,
                event_mode_used: event_mode_used != fmi3False,
                early_return_allowed: early_return_allowed != fmi3False,
                n_required_intermediate: n_required,
            };
            match Instance::<M>::instantiate(&args, env, log_message) {
                Some(b) => b.into_raw(),
                None => ptr::null_mut(),
            }
        }))
        .unwrap_or_else(|p| {
            eprintln!("{F}: the model panicked: {}", panic_text(&*p));
            ptr::null_mut()
        })
    }
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`:
/// this layer has only the Co-Simulation interface.
pub unsafe fn instantiate_other<M: Model>(
    fname: &str,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    unsafe {
        let msg = format!(
        "{} is a Co-Simulation FMU only (the model description has no <ModelExchange> or <ScheduledExecution> element)",
        M::INFO.model_name
    );
        let _ = catch_unwind(AssertUnwindSafe(|| report(log_message, env, fname, &msg)));
        ptr::null_mut()
    }
}

pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    unsafe {
        let _ = catch_unwind(AssertUnwindSafe(|| free_raw::<M>(c)));
    }
}

pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: size_t,
    categories: *const fmi3String,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3SetDebugLogging", |i| {
            let names = D.categories(categories, n)?;
            i.set_debug_logging(logging_on != fmi3False, &names)
        })
    }
}

pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3EnterInitializationMode", |i| {
            i.enter_initialization_mode(
                start_time,
                (stop_time_defined != fmi3False).then_some(stop_time),
            )
        })
    }
}

pub unsafe fn exit_initialization_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3ExitInitializationMode", |i| {
            i.exit_initialization_mode()
        })
    }
}
pub unsafe fn terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe { call::<M>(c, "fmi3Terminate", |i| i.terminate()) }
}
pub unsafe fn reset<M: Model>(c: fmi3Instance) -> fmi3Status {
    unsafe { call::<M>(c, "fmi3Reset", |i| i.reset()) }
}

pub unsafe fn get_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: size_t,
    values: *mut fmi3Float64,
    n_values: size_t,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3GetFloat64", |i| {
            i.get_float64(
                D.slice(vr, n, "valueReferences[]")?,
                D.slice_mut(values, n_values, "values[]")?,
            )
        })
    }
}
pub unsafe fn get_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: size_t,
    values: *mut fmi3Int32,
    n_values: size_t,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3GetInt32", |i| {
            i.get::<i32, i32>(
                D.slice(vr, n, "valueReferences[]")?,
                D.slice_mut(values, n_values, "values[]")?,
            )
        })
    }
}
pub unsafe fn get_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: size_t,
    values: *mut fmi3Boolean,
    n_values: size_t,
) -> fmi3Status {
    unsafe {
        // `u8::from(bool)` gives exactly 1 and 0, the C `true` and `false`.
        call::<M>(c, "fmi3GetBoolean", |i| {
            i.get::<bool, u8>(
                D.slice(vr, n, "valueReferences[]")?,
                D.slice_mut(values, n_values, "values[]")?,
            )
        })
    }
}
pub unsafe fn get_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: size_t,
    values: *mut fmi3String,
    n_values: size_t,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3GetString", |i| {
            i.get_string(
                D.slice(vr, n, "valueReferences[]")?,
                D.slice_mut(values, n_values, "values[]")?,
            )
        })
    }
}

pub unsafe fn set_float64<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: size_t,
    values: *const fmi3Float64,
    n_values: size_t,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3SetFloat64", |i| {
            i.set(
                D.slice(vr, n, "valueReferences[]")?,
                D.slice(values, n_values, "values[]")?,
            )
        })
    }
}
pub unsafe fn set_int32<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: size_t,
    values: *const fmi3Int32,
    n_values: size_t,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3SetInt32", |i| {
            i.set(
                D.slice(vr, n, "valueReferences[]")?,
                D.slice(values, n_values, "values[]")?,
            )
        })
    }
}
pub unsafe fn set_boolean<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: size_t,
    values: *const fmi3Boolean,
    n_values: size_t,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3SetBoolean", |i| {
            let vals = D.slice(values, n_values, "values[]")?;
            i.set_mapped(D.slice(vr, n, "valueReferences[]")?, vals, |b| {
                Ok(b != fmi3False)
            })
        })
    }
}
pub unsafe fn set_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n: size_t,
    values: *const fmi3String,
    n_values: size_t,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3SetString", |i| {
            let vals = D.slice(values, n_values, "values[]")?;
            for (k, p) in vals.iter().enumerate() {
                D.string_value(*p, k)?;
            }
            i.set_mapped(D.slice(vr, n, "valueReferences[]")?, vals, |p| {
                D.string_value(p, 0)
            })
        })
    }
}

/// A getter or setter of a type this FMU has no variables of.
pub unsafe fn no_such_type<M: Model>(
    c: fmi3Instance,
    fname: &'static str,
    f: Function,
    type_name: &'static str,
    vr: *const fmi3ValueReference,
    n: size_t,
    n_values: Option<size_t>,
) -> fmi3Status {
    unsafe {
        call::<M>(c, fname, |i| {
            let vrs = D.slice(vr, n, "valueReferences[]")?;
            i.no_such_type(f, vrs, n_values, type_name)
        })
    }
}

/// The names of the FMU-state functions, for [`ffi::fmu_states`].
const STATE_SHIMS: StateShims = StateShims {
    get: "fmi3GetFMUState",
    set: "fmi3SetFMUState",
    free: "fmi3FreeFMUState",
    size: "fmi3SerializedFMUStateSize",
    serialize: "fmi3SerializeFMUState",
    deserialize: "fmi3DeserializeFMUState",
    pointer: "FMUState (fmi3FMUState*)",
};

pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    unsafe { ffi::fmu_states::get::<Instance<M>>(c, state, &STATE_SHIMS) }
}
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    unsafe { ffi::fmu_states::set::<Instance<M>>(c, state, &STATE_SHIMS) }
}
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    unsafe { ffi::fmu_states::free::<Instance<M>>(c, state, &STATE_SHIMS) }
}
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut size_t,
) -> fmi3Status {
    unsafe { ffi::fmu_states::size::<Instance<M>>(c, state, size, &STATE_SHIMS) }
}
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: size_t,
) -> fmi3Status {
    unsafe { ffi::fmu_states::serialize::<Instance<M>>(c, state, bytes, size, &STATE_SHIMS, &D) }
}
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: size_t,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe { ffi::fmu_states::deserialize::<Instance<M>>(c, bytes, size, state, &STATE_SHIMS, &D) }
}

pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    _no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3DoStep", |i| {
            let ev = out_ptr(event_handling_needed, "eventHandlingNeeded (fmi3Boolean*)")?;
            let term = out_ptr(terminate_simulation, "terminateSimulation (fmi3Boolean*)")?;
            let early = out_ptr(early_return, "earlyReturn (fmi3Boolean*)")?;
            let last = out_ptr(last_successful_time, "lastSuccessfulTime (fmi3Float64*)")?;
            (*ev, *term, *early) = (fmi3False, fmi3False, fmi3False);
            *last = i.time();
            let (t_end, res) = i.do_step(t, h)?;
            *last = t_end;
            // The model's request to end the simulation (FMI 3.0 §4.2.1).
            if i.model().wants_to_terminate() {
                *term = fmi3True;
            }
            Ok(res)
        })
    }
}

/// Any function of a capability this layer does not have: the state table
/// decides first (an illegal call is reported as one), then `why`.
pub unsafe fn unsupported<M: Model>(
    c: fmi3Instance,
    fname: &'static str,
    f: Function,
    why: &'static str,
) -> fmi3Status {
    unsafe { call::<M>(c, fname, |i| i.unsupported(f, why)) }
}

/// A Model Exchange or Scheduled Execution function called on this
/// Co-Simulation instance: refused in every state.
pub unsafe fn wrong_interface<M: Model>(c: fmi3Instance, fname: &'static str) -> fmi3Status {
    unsafe {
        call::<M>(c, fname, |_| {
            Err(Fmi2Error::error(format!(
                "not a Co-Simulation function; {} implements Co-Simulation only",
                M::INFO.model_name
            )))
        })
    }
}

/// Why each unsupported capability is refused (the model description says the same).
pub mod why {
    pub const EVENT_MODE: &str =
        "this FMU has no Event Mode (hasEventMode=\"false\"; it was instantiated with eventModeUsed = false)";
    pub const CLOCKS: &str = "this FMU has no clocks";
    pub const DEPENDENCIES: &str =
        "per-element dependencies are not provided (providesPerElementDependencies=\"false\"); see <ModelStructure>";
    pub const DIRECTIONAL: &str =
        "directional derivatives are not provided (providesDirectionalDerivatives=\"false\")";
    pub const ADJOINT: &str =
        "adjoint derivatives are not provided (providesAdjointDerivatives=\"false\")";
    pub const CONFIGURATION: &str =
        "this FMU has no structural parameters, so no Configuration Mode";
    pub const DISCRETE: &str =
        "discrete states are updated inside fmi3DoStep (providesEvaluateDiscreteStates=\"false\", no Event Mode)";
    pub const OUTPUT_DERIVATIVES: &str =
        "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")";
}
