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
pub use instance::{token, token_uuid, Instance};
pub use package::package_metadata;

/// Expands every FMI 3.0 function for `$model` as `#[no_mangle] pub unsafe
/// extern "C"` items in the invoking crate (the one built as the `cdylib`),
/// beside those of [`fmi2::export_fmu!`]: the names differ, so one binary
/// serves both packages. Invoke it once per binary.
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        mod __fmi3_exports {
            use super::*;
            use $crate::libc::{c_char, size_t};
            use $crate::shims as s;
            use $crate::shims::why;
            use $crate::state::Function as F;
            use $crate::types::*;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
                s::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: fmi3Instance, on: fmi3Boolean, n: size_t, cats: *const fmi3String,
            ) -> fmi3Status {
                s::set_debug_logging::<M>(c, on, n, cats)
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
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                s::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: fmi3Instance, tol_defined: fmi3Boolean, tol: fmi3Float64, start: fmi3Float64,
                stop_defined: fmi3Boolean, stop: fmi3Float64,
            ) -> fmi3Status {
                s::enter_initialization_mode::<M>(c, tol_defined, tol, start, stop_defined, stop)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                s::exit_initialization_mode::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3EnterEventMode", F::EnterEventMode, why::EVENT_MODE)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                s::terminate::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                s::reset::<M>(c)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, v: *mut fmi3Float64, nv: size_t,
            ) -> fmi3Status {
                s::get_float64::<M>(c, vr, n, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, v: *mut fmi3Int32, nv: size_t,
            ) -> fmi3Status {
                s::get_int32::<M>(c, vr, n, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, v: *mut fmi3Boolean, nv: size_t,
            ) -> fmi3Status {
                s::get_boolean::<M>(c, vr, n, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, v: *mut fmi3String, nv: size_t,
            ) -> fmi3Status {
                s::get_string::<M>(c, vr, n, v, nv)
            }
            $crate::__fmi3_no_get!(M, fmi3GetFloat32, fmi3Float32, "Float32");
            $crate::__fmi3_no_get!(M, fmi3GetInt8, fmi3Int8, "Int8");
            $crate::__fmi3_no_get!(M, fmi3GetUInt8, fmi3UInt8, "UInt8");
            $crate::__fmi3_no_get!(M, fmi3GetInt16, fmi3Int16, "Int16");
            $crate::__fmi3_no_get!(M, fmi3GetUInt16, fmi3UInt16, "UInt16");
            $crate::__fmi3_no_get!(M, fmi3GetUInt32, fmi3UInt32, "UInt32");
            $crate::__fmi3_no_get!(M, fmi3GetInt64, fmi3Int64, "Int64");
            $crate::__fmi3_no_get!(M, fmi3GetUInt64, fmi3UInt64, "UInt64");
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, _sizes: *mut size_t,
                _v: *mut fmi3Binary, nv: size_t,
            ) -> fmi3Status {
                s::no_such_type::<M>(c, "fmi3GetBinary", F::GetVariables, "Binary", vr, n, Some(nv))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, _v: *mut fmi3Clock,
            ) -> fmi3Status {
                s::no_such_type::<M>(c, "fmi3GetClock", F::GetClock, "Clock", vr, n, None)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, v: *const fmi3Float64, nv: size_t,
            ) -> fmi3Status {
                s::set_float64::<M>(c, vr, n, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, v: *const fmi3Int32, nv: size_t,
            ) -> fmi3Status {
                s::set_int32::<M>(c, vr, n, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, v: *const fmi3Boolean, nv: size_t,
            ) -> fmi3Status {
                s::set_boolean::<M>(c, vr, n, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, v: *const fmi3String, nv: size_t,
            ) -> fmi3Status {
                s::set_string::<M>(c, vr, n, v, nv)
            }
            $crate::__fmi3_no_set!(M, fmi3SetFloat32, fmi3Float32, "Float32");
            $crate::__fmi3_no_set!(M, fmi3SetInt8, fmi3Int8, "Int8");
            $crate::__fmi3_no_set!(M, fmi3SetUInt8, fmi3UInt8, "UInt8");
            $crate::__fmi3_no_set!(M, fmi3SetInt16, fmi3Int16, "Int16");
            $crate::__fmi3_no_set!(M, fmi3SetUInt16, fmi3UInt16, "UInt16");
            $crate::__fmi3_no_set!(M, fmi3SetUInt32, fmi3UInt32, "UInt32");
            $crate::__fmi3_no_set!(M, fmi3SetInt64, fmi3Int64, "Int64");
            $crate::__fmi3_no_set!(M, fmi3SetUInt64, fmi3UInt64, "UInt64");
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, _sizes: *const size_t,
                _v: *const fmi3Binary, nv: size_t,
            ) -> fmi3Status {
                s::no_such_type::<M>(c, "fmi3SetBinary", F::SetVariables, "Binary", vr, n, Some(nv))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                c: fmi3Instance, vr: *const fmi3ValueReference, n: size_t, _v: *const fmi3Clock,
            ) -> fmi3Status {
                s::no_such_type::<M>(c, "fmi3SetClock", F::SetClock, "Clock", vr, n, None)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: fmi3Instance, _vr: fmi3ValueReference, _n: *mut size_t,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3GetNumberOfVariableDependencies", F::GetVariableDependencies, why::DEPENDENCIES)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: fmi3Instance, _dependent: fmi3ValueReference, _ei_dep: *mut size_t,
                _independents: *mut fmi3ValueReference, _ei_ind: *mut size_t,
                _kinds: *mut fmi3DependencyKind, _n: size_t,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3GetVariableDependencies", F::GetVariableDependencies, why::DEPENDENCIES)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: fmi3Instance, st: *mut fmi3FMUState) -> fmi3Status {
                s::get_fmu_state::<M>(c, st)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: fmi3Instance, st: fmi3FMUState) -> fmi3Status {
                s::set_fmu_state::<M>(c, st)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: fmi3Instance, st: *mut fmi3FMUState) -> fmi3Status {
                s::free_fmu_state::<M>(c, st)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: fmi3Instance, st: fmi3FMUState, size: *mut size_t,
            ) -> fmi3Status {
                s::serialized_fmu_state_size::<M>(c, st, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: fmi3Instance, st: fmi3FMUState, b: *mut fmi3Byte, size: size_t,
            ) -> fmi3Status {
                s::serialize_fmu_state::<M>(c, st, b, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: fmi3Instance, b: *const fmi3Byte, size: size_t, st: *mut fmi3FMUState,
            ) -> fmi3Status {
                s::deserialize_fmu_state::<M>(c, b, size, st)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: fmi3Instance, _u: *const fmi3ValueReference, _nu: size_t, _k: *const fmi3ValueReference,
                _nk: size_t, _seed: *const fmi3Float64, _ns: size_t, _sens: *mut fmi3Float64, _nsens: size_t,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3GetDirectionalDerivative", F::GetDirectionalDerivative, why::DIRECTIONAL)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: fmi3Instance, _u: *const fmi3ValueReference, _nu: size_t, _k: *const fmi3ValueReference,
                _nk: size_t, _seed: *const fmi3Float64, _ns: size_t, _sens: *mut fmi3Float64, _nsens: size_t,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3GetAdjointDerivative", F::GetAdjointDerivative, why::ADJOINT)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3EnterConfigurationMode", F::EnterConfigurationMode, why::CONFIGURATION)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3ExitConfigurationMode", F::ExitConfigurationMode, why::CONFIGURATION)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                c: fmi3Instance, _vr: *const fmi3ValueReference, _n: size_t, _i: *mut fmi3Float64,
                _q: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3GetIntervalDecimal", F::GetIntervalShift, why::CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                c: fmi3Instance, _vr: *const fmi3ValueReference, _n: size_t, _ct: *mut fmi3UInt64,
                _res: *mut fmi3UInt64, _q: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3GetIntervalFraction", F::GetIntervalShift, why::CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                c: fmi3Instance, _vr: *const fmi3ValueReference, _n: size_t, _s: *mut fmi3Float64,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3GetShiftDecimal", F::GetIntervalShift, why::CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                c: fmi3Instance, _vr: *const fmi3ValueReference, _n: size_t, _ct: *mut fmi3UInt64,
                _res: *mut fmi3UInt64,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3GetShiftFraction", F::GetIntervalShift, why::CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                c: fmi3Instance, _vr: *const fmi3ValueReference, _n: size_t, _i: *const fmi3Float64,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3SetIntervalDecimal", F::SetIntervalShift, why::CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                c: fmi3Instance, _vr: *const fmi3ValueReference, _n: size_t, _ct: *const fmi3UInt64,
                _res: *const fmi3UInt64,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3SetIntervalFraction", F::SetIntervalShift, why::CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                c: fmi3Instance, _vr: *const fmi3ValueReference, _n: size_t, _s: *const fmi3Float64,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3SetShiftDecimal", F::SetIntervalShift, why::CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                c: fmi3Instance, _vr: *const fmi3ValueReference, _n: size_t, _ct: *const fmi3UInt64,
                _res: *const fmi3UInt64,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3SetShiftFraction", F::SetIntervalShift, why::CLOCKS)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3EvaluateDiscreteStates", F::EvaluateDiscreteStates, why::DISCRETE)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: fmi3Instance, _need_update: *mut fmi3Boolean, _terminate: *mut fmi3Boolean,
                _nominals_changed: *mut fmi3Boolean, _values_changed: *mut fmi3Boolean,
                _next_defined: *mut fmi3Boolean, _next: *mut fmi3Float64,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3UpdateDiscreteStates", F::UpdateDiscreteStates, why::EVENT_MODE)
            }

            $crate::__fmi3_other_interface!(M, fmi3EnterContinuousTimeMode());
            $crate::__fmi3_other_interface!(M, fmi3CompletedIntegratorStep(
                _no_prior: fmi3Boolean, _enter_event: *mut fmi3Boolean, _terminate: *mut fmi3Boolean
            ));
            $crate::__fmi3_other_interface!(M, fmi3SetTime(_t: fmi3Float64));
            $crate::__fmi3_other_interface!(M, fmi3SetContinuousStates(_x: *const fmi3Float64, _n: size_t));
            $crate::__fmi3_other_interface!(M, fmi3GetContinuousStateDerivatives(_dx: *mut fmi3Float64, _n: size_t));
            $crate::__fmi3_other_interface!(M, fmi3GetEventIndicators(_z: *mut fmi3Float64, _n: size_t));
            $crate::__fmi3_other_interface!(M, fmi3GetContinuousStates(_x: *mut fmi3Float64, _n: size_t));
            $crate::__fmi3_other_interface!(M, fmi3GetNominalsOfContinuousStates(_x: *mut fmi3Float64, _n: size_t));
            $crate::__fmi3_other_interface!(M, fmi3GetNumberOfEventIndicators(_n: *mut size_t));
            $crate::__fmi3_other_interface!(M, fmi3GetNumberOfContinuousStates(_n: *mut size_t));
            $crate::__fmi3_other_interface!(M, fmi3ActivateModelPartition(_clock: fmi3ValueReference, _t: fmi3Float64));

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3EnterStepMode", F::EnterStepMode, why::EVENT_MODE)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: fmi3Instance, _vr: *const fmi3ValueReference, _n: size_t, _orders: *const fmi3Int32,
                _v: *mut fmi3Float64, _nv: size_t,
            ) -> fmi3Status {
                s::unsupported::<M>(c, "fmi3GetOutputDerivatives", F::GetOutputDerivatives, why::OUTPUT_DERIVATIVES)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance, t: fmi3Float64, h: fmi3Float64, no_prior: fmi3Boolean,
                event_needed: *mut fmi3Boolean, terminate: *mut fmi3Boolean, early: *mut fmi3Boolean,
                last: *mut fmi3Float64,
            ) -> fmi3Status {
                s::do_step::<M>(c, t, h, no_prior, event_needed, terminate, early, last)
            }
        }
        pub use __fmi3_exports::*;
    };
}

/// A getter of a type without variables here (used by [`export_fmu3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_get {
    ($m:ty, $name:ident, $t:ty, $tn:literal) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: $crate::types::fmi3Instance,
            vr: *const $crate::types::fmi3ValueReference,
            n: $crate::libc::size_t,
            _v: *mut $t,
            nv: $crate::libc::size_t,
        ) -> $crate::types::fmi3Status {
            $crate::shims::no_such_type::<$m>(
                c,
                stringify!($name),
                $crate::state::Function::GetVariables,
                $tn,
                vr,
                n,
                Some(nv),
            )
        }
    };
}

/// A setter of a type without variables here (used by [`export_fmu3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_set {
    ($m:ty, $name:ident, $t:ty, $tn:literal) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: $crate::types::fmi3Instance,
            vr: *const $crate::types::fmi3ValueReference,
            n: $crate::libc::size_t,
            _v: *const $t,
            nv: $crate::libc::size_t,
        ) -> $crate::types::fmi3Status {
            $crate::shims::no_such_type::<$m>(
                c,
                stringify!($name),
                $crate::state::Function::SetVariables,
                $tn,
                vr,
                n,
                Some(nv),
            )
        }
    };
}

/// A function of an interface other than Co-Simulation (used by [`export_fmu3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_other_interface {
    ($m:ty, $name:ident ( $($arg:ident : $t:ty),* )) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: $crate::types::fmi3Instance, $($arg: $t),*) -> $crate::types::fmi3Status {
            $(let _ = $arg;)*
            $crate::shims::wrong_interface::<$m>(c, stringify!($name))
        }
    };
}

pub use libc;
