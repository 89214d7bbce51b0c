//! # fmi3: an FMI 3.0 Co-Simulation export layer over the fmi2 crate's models
//!
//! The FMI 3.0 face of any [`fmi2::Model`], so that one model crate and one
//! shared library serve an FMI 2.0 and an FMI 3.0 package. Everything that
//! does not depend on the FMI version exists once, in `fmi2`: the [`Model`]
//! trait, the variable table with its set rules and range checks
//! (`fmi2::variables`), the value-reference index, the drift-free clock, the
//! FMU-state envelope (`fmi2::serialize`), the canonical text the GUID and
//! the instantiation token are hashed from, and the log filter. What this
//! crate adds is what FMI 3.0 changed:
//!
//! - [`types`]: the FMI 3.0 C types (`fmi3Boolean` is one byte, the log
//!   callback is not variadic, getters take a value count);
//! - [`state`]: the FMI 3.0 Co-Simulation state machine as one table;
//! - [`instance`]: the safe instance over the model;
//! - [`shims`] and [`export_fmu3!`]: the `extern "C"` functions, with panic
//!   containment;
//! - [`xml`]: the FMI 3.0 model description from the same table.
//!
//! Left out, and said so in the model description's capabilities: Event
//! Mode, clocks, intermediate update, early return, Configuration Mode,
//! directional/adjoint/output derivatives, Model Exchange and Scheduled
//! Execution. Their functions are exported (the standard requires every
//! function of the interface) and return `fmi3Error` with the reason.
//!
//! ```ignore
//! fmi2::export_fmu!(Plant);   // the fmi2* symbols
//! fmi3::export_fmu3!(Plant);  // the fmi3* symbols, in the same cdylib
//! ```

// `!(x >= min)` is used on purpose: NaN must fail every check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Every unsafe operation, even inside an `unsafe fn`, sits in its own
// `unsafe` block with the reason it is sound.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod instance;
pub mod package;
pub mod shims;
pub mod state;
pub mod types;
pub mod xml;

pub use fmi2::Model;
/// The FMI 2.0 crate, for the macros this one shares with it.
#[doc(hidden)]
pub use fmi2 as __fmi2;
pub use instance::{token, token_uuid, Instance};
pub use package::package_metadata;

/// Expands every FMI 3.0 function for `$model` as `#[no_mangle] pub unsafe
/// extern "C"` items in the invoking crate (the one built as the `cdylib`),
/// beside those of [`fmi2::export_fmu!`]: the names differ, so one binary
/// serves both packages. Invoke it once per binary.
///
/// The functions come in families, each written once as a helper macro and
/// listed here by name: the forwarders to a shim of the same arguments
/// (`fmi2::__fmi_forward!`, shared with `fmi2::export_fmu!`), the
/// getters and setters of the types no variable of this layer has, the
/// capabilities it refuses (with the reason in [`shims::why`]), and the
/// functions of the other two interfaces.
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        mod __fmi3_exports {
            use super::*;
            use $crate::libc::{c_char, size_t};
            use $crate::shims as s;
            use $crate::types::*;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
                s::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                s::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: fmi3String, token: fmi3String, res: fmi3String, visible: fmi3Boolean,
                logging_on: fmi3Boolean, event_mode_used: fmi3Boolean, early_return_allowed: fmi3Boolean,
                required: *const fmi3ValueReference, n_required: size_t, env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback, intermediate: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                s::instantiate_co_simulation::<M>(
                    name, token, res, visible, logging_on, event_mode_used, early_return_allowed,
                    required, n_required, env, log, intermediate,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                _name: fmi3String, _token: fmi3String, _res: fmi3String, _visible: fmi3Boolean,
                _logging_on: fmi3Boolean, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                s::instantiate_other::<M>("fmi3InstantiateModelExchange", env, log)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                _name: fmi3String, _token: fmi3String, _res: fmi3String, _visible: fmi3Boolean,
                _logging_on: fmi3Boolean, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback,
                _clock_update: fmi3ClockUpdateCallback, _lock: fmi3PreemptionCallback,
                _unlock: fmi3PreemptionCallback,
            ) -> fmi3Instance {
                s::instantiate_other::<M>("fmi3InstantiateScheduledExecution", env, log)
            }

            $crate::__fmi2::__fmi_forward! { s, M, fmi3Instance, fmi3Status;
                fmi3SetDebugLogging(on: fmi3Boolean, n: size_t, cats: *const fmi3String) => set_debug_logging;
                fmi3EnterInitializationMode(
                    tol_defined: fmi3Boolean, tol: fmi3Float64, start: fmi3Float64,
                    stop_defined: fmi3Boolean, stop: fmi3Float64
                ) => enter_initialization_mode;
                fmi3ExitInitializationMode() => exit_initialization_mode;
                fmi3Terminate() => terminate;
                fmi3Reset() => reset;
                fmi3GetFMUState(st: *mut fmi3FMUState) => get_fmu_state;
                fmi3SetFMUState(st: fmi3FMUState) => set_fmu_state;
                fmi3FreeFMUState(st: *mut fmi3FMUState) => free_fmu_state;
                fmi3SerializedFMUStateSize(st: fmi3FMUState, size: *mut size_t) => serialized_fmu_state_size;
                fmi3SerializeFMUState(st: fmi3FMUState, b: *mut fmi3Byte, size: size_t) => serialize_fmu_state;
                fmi3DeserializeFMUState(b: *const fmi3Byte, size: size_t, st: *mut fmi3FMUState) => deserialize_fmu_state;
                fmi3DoStep(
                    t: fmi3Float64, h: fmi3Float64, no_prior: fmi3Boolean, event_needed: *mut fmi3Boolean,
                    terminate: *mut fmi3Boolean, early: *mut fmi3Boolean, last: *mut fmi3Float64
                ) => do_step;
            }
            $crate::__fmi3_get_set! { M;
                fmi3GetFloat64 / fmi3SetFloat64: fmi3Float64 => get_float64 / set_float64;
                fmi3GetInt32 / fmi3SetInt32: fmi3Int32 => get_int32 / set_int32;
                fmi3GetBoolean / fmi3SetBoolean: fmi3Boolean => get_boolean / set_boolean;
                fmi3GetString / fmi3SetString: fmi3String => get_string / set_string;
            }
            $crate::__fmi3_no_such_type! { M;
                fmi3GetFloat32 / fmi3SetFloat32: fmi3Float32 = "Float32";
                fmi3GetInt8 / fmi3SetInt8: fmi3Int8 = "Int8";
                fmi3GetUInt8 / fmi3SetUInt8: fmi3UInt8 = "UInt8";
                fmi3GetInt16 / fmi3SetInt16: fmi3Int16 = "Int16";
                fmi3GetUInt16 / fmi3SetUInt16: fmi3UInt16 = "UInt16";
                fmi3GetUInt32 / fmi3SetUInt32: fmi3UInt32 = "UInt32";
                fmi3GetInt64 / fmi3SetInt64: fmi3Int64 = "Int64";
                fmi3GetUInt64 / fmi3SetUInt64: fmi3UInt64 = "UInt64";
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, _sizes: *mut size_t,
                _v: *mut fmi3Binary, nv: size_t,
            ) -> fmi3Status {
                s::no_such_type::<M>(c, "fmi3GetBinary", $crate::state::Function::GetVariables, "Binary", vr, n, Some(nv))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, _sizes: *const size_t,
                _v: *const fmi3Binary, nv: size_t,
            ) -> fmi3Status {
                s::no_such_type::<M>(c, "fmi3SetBinary", $crate::state::Function::SetVariables, "Binary", vr, n, Some(nv))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, _v: *mut fmi3Clock,
            ) -> fmi3Status {
                s::no_such_type::<M>(c, "fmi3GetClock", $crate::state::Function::GetClock, "Clock", vr, n, None)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, _v: *const fmi3Clock,
            ) -> fmi3Status {
                s::no_such_type::<M>(c, "fmi3SetClock", $crate::state::Function::SetClock, "Clock", vr, n, None)
            }

            $crate::__fmi3_refuse! { M;
                fmi3EnterEventMode() => EnterEventMode, EVENT_MODE;
                fmi3UpdateDiscreteStates(
                    _need_update: *mut fmi3Boolean, _terminate: *mut fmi3Boolean,
                    _nominals_changed: *mut fmi3Boolean, _values_changed: *mut fmi3Boolean,
                    _next_defined: *mut fmi3Boolean, _next: *mut fmi3Float64
                ) => UpdateDiscreteStates, EVENT_MODE;
                fmi3EnterStepMode() => EnterStepMode, EVENT_MODE;
                fmi3GetNumberOfVariableDependencies(_vr: fmi3ValueReference, _n: *mut size_t)
                    => GetVariableDependencies, DEPENDENCIES;
                fmi3GetVariableDependencies(
                    _dependent: fmi3ValueReference, _ei_dep: *mut size_t,
                    _independents: *mut fmi3ValueReference, _ei_ind: *mut size_t,
                    _kinds: *mut fmi3DependencyKind, _n: size_t
                ) => GetVariableDependencies, DEPENDENCIES;
                fmi3GetDirectionalDerivative(
                    _u: *const fmi3ValueReference, _nu: size_t, _k: *const fmi3ValueReference,
                    _nk: size_t, _seed: *const fmi3Float64, _ns: size_t, _sens: *mut fmi3Float64, _nsens: size_t
                ) => GetDirectionalDerivative, DIRECTIONAL;
                fmi3GetAdjointDerivative(
                    _u: *const fmi3ValueReference, _nu: size_t, _k: *const fmi3ValueReference,
                    _nk: size_t, _seed: *const fmi3Float64, _ns: size_t, _sens: *mut fmi3Float64, _nsens: size_t
                ) => GetAdjointDerivative, ADJOINT;
                fmi3EnterConfigurationMode() => EnterConfigurationMode, CONFIGURATION;
                fmi3ExitConfigurationMode() => ExitConfigurationMode, CONFIGURATION;
                fmi3GetIntervalDecimal(
                    _vr: *const fmi3ValueReference, _n: size_t, _i: *mut fmi3Float64, _q: *mut fmi3IntervalQualifier
                ) => GetIntervalShift, CLOCKS;
                fmi3GetIntervalFraction(
                    _vr: *const fmi3ValueReference, _n: size_t, _ct: *mut fmi3UInt64, _res: *mut fmi3UInt64,
                    _q: *mut fmi3IntervalQualifier
                ) => GetIntervalShift, CLOCKS;
                fmi3GetShiftDecimal(_vr: *const fmi3ValueReference, _n: size_t, _s: *mut fmi3Float64)
                    => GetIntervalShift, CLOCKS;
                fmi3GetShiftFraction(
                    _vr: *const fmi3ValueReference, _n: size_t, _ct: *mut fmi3UInt64, _res: *mut fmi3UInt64
                ) => GetIntervalShift, CLOCKS;
                fmi3SetIntervalDecimal(_vr: *const fmi3ValueReference, _n: size_t, _i: *const fmi3Float64)
                    => SetIntervalShift, CLOCKS;
                fmi3SetIntervalFraction(
                    _vr: *const fmi3ValueReference, _n: size_t, _ct: *const fmi3UInt64, _res: *const fmi3UInt64
                ) => SetIntervalShift, CLOCKS;
                fmi3SetShiftDecimal(_vr: *const fmi3ValueReference, _n: size_t, _s: *const fmi3Float64)
                    => SetIntervalShift, CLOCKS;
                fmi3SetShiftFraction(
                    _vr: *const fmi3ValueReference, _n: size_t, _ct: *const fmi3UInt64, _res: *const fmi3UInt64
                ) => SetIntervalShift, CLOCKS;
                fmi3EvaluateDiscreteStates() => EvaluateDiscreteStates, DISCRETE;
                fmi3GetOutputDerivatives(
                    _vr: *const fmi3ValueReference, _n: size_t, _orders: *const fmi3Int32,
                    _v: *mut fmi3Float64, _nv: size_t
                ) => GetOutputDerivatives, OUTPUT_DERIVATIVES;
            }

            $crate::__fmi3_other_interface! { M;
                fmi3EnterContinuousTimeMode();
                fmi3CompletedIntegratorStep(
                    _no_prior: fmi3Boolean, _enter_event: *mut fmi3Boolean, _terminate: *mut fmi3Boolean
                );
                fmi3SetTime(_t: fmi3Float64);
                fmi3SetContinuousStates(_x: *const fmi3Float64, _n: size_t);
                fmi3GetContinuousStateDerivatives(_dx: *mut fmi3Float64, _n: size_t);
                fmi3GetEventIndicators(_z: *mut fmi3Float64, _n: size_t);
                fmi3GetContinuousStates(_x: *mut fmi3Float64, _n: size_t);
                fmi3GetNominalsOfContinuousStates(_x: *mut fmi3Float64, _n: size_t);
                fmi3GetNumberOfEventIndicators(_n: *mut size_t);
                fmi3GetNumberOfContinuousStates(_n: *mut size_t);
                fmi3ActivateModelPartition(_clock: fmi3ValueReference, _t: fmi3Float64);
            }
        }
        pub use __fmi3_exports::*;
    };
}

/// The getter and the setter of one type this layer has variables of
/// (used by [`export_fmu3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_get_set {
    ($m:ty; $( $get:ident / $set:ident : $t:ty => $get_shim:ident / $set_shim:ident; )*) => {$(
        $crate::__fmi2::__fmi_forward! { s, $m, $crate::types::fmi3Instance, $crate::types::fmi3Status;
            $get(vr: *const $crate::types::fmi3ValueReference, n: $crate::libc::size_t, v: *mut $t, nv: $crate::libc::size_t) => $get_shim;
            $set(vr: *const $crate::types::fmi3ValueReference, n: $crate::libc::size_t, v: *const $t, nv: $crate::libc::size_t) => $set_shim;
        }
    )*};
}

/// The getter and the setter of a type without variables here (used by
/// [`export_fmu3!`]): any reference is an error naming it.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_such_type {
    ($m:ty; $( $get:ident / $set:ident : $t:ty = $tn:literal; )*) => {$(
        $crate::__fmi3_no_such_type!(@one $m, $get, GetVariables, *mut $t, $tn);
        $crate::__fmi3_no_such_type!(@one $m, $set, SetVariables, *const $t, $tn);
    )*};
    (@one $m:ty, $name:ident, $f:ident, $v:ty, $tn:literal) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: $crate::types::fmi3Instance,
            vr: *const $crate::types::fmi3ValueReference,
            n: $crate::libc::size_t,
            _v: $v,
            nv: $crate::libc::size_t,
        ) -> $crate::types::fmi3Status {
            $crate::shims::no_such_type::<$m>(
                c, stringify!($name), $crate::state::Function::$f, $tn, vr, n, Some(nv),
            )
        }
    };
}

/// Functions of a capability this layer does not have (used by
/// [`export_fmu3!`]): the state table decides first, then the reason
/// `shims::why::$why` is the error.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_refuse {
    ($m:ty; $( $name:ident ( $($arg:ident : $t:ty),* ) => $f:ident, $why:ident; )*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: $crate::types::fmi3Instance, $($arg: $t),*
        ) -> $crate::types::fmi3Status {
            $(let _ = $arg;)*
            $crate::shims::unsupported::<$m>(
                c, stringify!($name), $crate::state::Function::$f, $crate::shims::why::$why,
            )
        }
    )*};
}

/// Functions of an interface other than Co-Simulation (used by
/// [`export_fmu3!`]): refused in every state.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_other_interface {
    ($m:ty; $( $name:ident ( $($arg:ident : $t:ty),* ); )*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: $crate::types::fmi3Instance, $($arg: $t),*
        ) -> $crate::types::fmi3Status {
            $(let _ = $arg;)*
            $crate::shims::wrong_interface::<$m>(c, stringify!($name))
        }
    )*};
}

pub use libc;
