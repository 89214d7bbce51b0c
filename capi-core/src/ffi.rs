//! The C-visible types and the `extern "C"` shims.
//!
//! One crate on purpose: the host C library (`capi/`) and the no_std MCU
//! library (`mcu/`) both link it, so the firmware and the host share one
//! header and one behaviour. Everything that C can see is prefixed `mech_`.
//!
//! Layering (as in rust-fmi): the shims only check pointers and contain panics;
//! [`init`], [`handle`] and the estimator do the work and never see a raw pointer
//! they have not checked.
#![allow(non_camel_case_types, non_snake_case, clippy::missing_safety_doc)]

use core::ffi::{c_char, c_int, c_void};
use core::fmt::{self, Write};
use core::mem::{align_of, size_of};
use core::ptr;

use estimator::{Estimator, Input, Output, ParamError, Params, Real};

pub use crate::params_c::*;

/// Status returned by every `mech_*` function that can fail (as `int`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum mech_status {
    /// Success.
    MECH_OK = 0,
    /// A required pointer argument is NULL.
    MECH_ERR_NULL = 1,
    /// The memory handed to an init function is smaller than mech_estimator_size().
    MECH_ERR_BUFFER_TOO_SMALL = 2,
    /// The memory is not aligned to mech_estimator_align().
    MECH_ERR_MISALIGNED = 3,
    /// The parameters were refused; mech_params_check() gives the offending value.
    MECH_ERR_INVALID_PARAMS = 4,
    /// The memory does not hold an estimator of this scalar type (never
    /// initialised, a failed init, or an f32 estimator passed to an f64 function).
    MECH_ERR_NOT_INITIALIZED = 5,
    /// A scalar argument is out of range (e.g. a tare pressure outside [p_min, p_max]).
    MECH_ERR_INVALID_ARGUMENT = 6,
    /// An internal error was contained; the estimator state is unchanged.
    MECH_ERR_PANIC = 7,
}
use mech_status::*;

/// calib.spring_model: the paper's linear restoring force k_a y (Eq. 24).
pub const MECH_SPRING_LINEAR: i32 = 0;
/// calib.spring_model: the analytic antagonistic force of Eq. 16 (ERRATA 2-3).
pub const MECH_SPRING_ANALYTIC: i32 = 1;
/// calib.spring_model: the calibrated odd polynomial k1 y + k3 y^3 + k5 y^5.
pub const MECH_SPRING_ODD_POLYNOMIAL: i32 = 2;

/// Words (8 bytes each) of mech_estimator_storage: room for either estimator with headroom.
///
/// 304 words (2432 B) since the f64 estimator grew to 2184 B with the
/// tube's constants, the contact logic's hold point (D1) and the stop's
/// rest timer (S7): a compile-time check below refuses a build that
/// outgrows it, and the headroom keeps the next few fields from changing
/// the C ABI again.
pub const MECH_ESTIMATOR_STORAGE_WORDS: usize = 304;

/// Static storage for one estimator (f64 or f32), so that a controller can
/// write `static mech_estimator_storage est;` and call
/// `mech_estimator_init(&est, sizeof est, &p)` without malloc.
#[repr(C)]
pub struct mech_estimator_storage {
    /// Opaque; only the mech_estimator_* functions read or write it.
    pub words: [u64; MECH_ESTIMATOR_STORAGE_WORDS],
}

/// One sample for the f64 estimator.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct mech_input {
    /// Active-chamber pressure, Pa (absolute, or gauge if gauge_inputs).
    pub p1: f64,
    /// Passive-chamber pressure, Pa (absolute, or gauge if gauge_inputs).
    pub p2: f64,
    /// Inflation valve open.
    pub valve_inflate: bool,
    /// Exhaust valve open (both closed: passive mode).
    pub valve_exhaust: bool,
    /// -Y_G.Z_U: 1 when the gripper points down, 0 horizontal (A23).
    pub gravity_dir: f64,
    /// Time since the previous sample, s.
    pub dt: f64,
}

/// The f64 estimator's outputs after a sample.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct mech_output {
    /// Actuator displacement y, m (> 0 closes the fingers).
    pub y: f64,
    /// Actuator velocity, m/s.
    pub y_dot: f64,
    /// Crank angle theta, rad.
    pub theta: f64,
    /// Right fingertip position x_f, m.
    pub x_f: f64,
    /// Per-finger contact force F_e, N (Eq. 34, ERRATA 10); at an end stop the
    /// stop's force is left out (see at_stop).
    pub F_e: f64,
    /// 1-sigma uncertainty of F_e, N.
    pub F_e_sigma: f64,
    /// Object stiffness since contact onset, N/m per finger.
    pub stiffness: f64,
    /// Contact established.
    pub contact: bool,
    /// Contact loss latched.
    pub contact_lost: bool,
    /// The compression since onset reached detect.min_travel.
    pub stiffness_valid: bool,
    /// The two passive-mode displacement estimates disagree persistently.
    pub leak_suspected: bool,
    /// The sample was rejected (last output repeated) or y was beyond the linkage's reach.
    pub sensor_fault: bool,
    /// The slider is at (or bouncing on) an end stop: F_e is the external
    /// force alone, estimated from the force before arrival and the one-sided
    /// bound the stop leaves (at most 0 at the upper stop, at least 0 at the
    /// lower), F_e_sigma grows with the time spent there; no contact is declared.
    pub at_stop: bool,
}

/// One sample for the f32 estimator (fields as mech_input).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct mech_input_f32 {
    pub p1: f32,
    pub p2: f32,
    pub valve_inflate: bool,
    pub valve_exhaust: bool,
    pub gravity_dir: f32,
    pub dt: f32,
}

/// The f32 estimator's outputs (fields as mech_output).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct mech_output_f32 {
    pub y: f32,
    pub y_dot: f32,
    pub theta: f32,
    pub x_f: f32,
    pub F_e: f32,
    pub F_e_sigma: f32,
    pub stiffness: f32,
    pub contact: bool,
    pub contact_lost: bool,
    pub stiffness_valid: bool,
    pub leak_suspected: bool,
    pub sensor_fault: bool,
    pub at_stop: bool,
}

/// Both directions between a C sample struct and the estimator's `Input`, and
/// the output struct of `Output`, from one list of the fields each: the C
/// structs only mirror the Rust ones, field by field, in the same scalar.
macro_rules! io_conversions {
    (
        $t:ty,
        $input:ident { $($i:ident),* $(,)? },
        $output:ident { $($o:ident),* $(,)? } $(,)?
    ) => {
        impl From<&$input> for Input<$t> {
            fn from(i: &$input) -> Self {
                Input { $($i: i.$i,)* }
            }
        }
        /// The sample as a C caller would fill it (what the benchmark and tests replay).
        impl From<&Input<$t>> for $input {
            fn from(i: &Input<$t>) -> Self {
                $input { $($i: i.$i,)* }
            }
        }
        impl From<Output<$t>> for $output {
            fn from(o: Output<$t>) -> Self {
                $output { $($o: o.$o,)* }
            }
        }
    };
}
io_conversions! {
    f64,
    mech_input { p1, p2, valve_inflate, valve_exhaust, gravity_dir, dt },
    mech_output {
        y, y_dot, theta, x_f, F_e, F_e_sigma, stiffness,
        contact, contact_lost, stiffness_valid, leak_suspected, sensor_fault, at_stop,
    },
}
io_conversions! {
    f32,
    mech_input_f32 { p1, p2, valve_inflate, valve_exhaust, gravity_dir, dt },
    mech_output_f32 {
        y, y_dot, theta, x_f, F_e, F_e_sigma, stiffness,
        contact, contact_lost, stiffness_valid, leak_suspected, sensor_fault, at_stop,
    },
}

/// A scalar the C API instantiates the estimator in. The tag sits in front
/// of the estimator in the caller's memory, so that memory that was never
/// initialised, or holds the other precision, is refused instead of misread.
pub trait Scalar: Real {
    const TAG: u64;
}
impl Scalar for f64 {
    /// "MECH" "F64" and a layout version.
    const TAG: u64 = 0x4d45_4348_4636_3401;
}
impl Scalar for f32 {
    /// "MECH" "F32" and a layout version.
    const TAG: u64 = 0x4d45_4348_4633_3201;
}

/// What the caller's memory holds after a successful init.
#[repr(C)]
pub struct Slot<T> {
    tag: u64,
    est: Estimator<T>,
}

const _: () = {
    let room = MECH_ESTIMATOR_STORAGE_WORDS * 8;
    assert!(size_of::<Slot<f64>>() <= room && align_of::<Slot<f64>>() <= 8);
    assert!(size_of::<Slot<f32>>() <= room && align_of::<Slot<f32>>() <= 8);
};

/// Validated parameters in the working scalar: the C struct, then `cast`, then `Estimator::new`.
pub fn estimator_from_c<T: Scalar>(p: &mech_params) -> Result<Estimator<T>, ParamError> {
    Estimator::new(params_from_c(p)?.cast::<T>())
}

/// Builds an estimator into `mem`.
///
/// # Safety
/// `mem` must be NULL or valid for writes of `len` bytes; `p` NULL or a valid `mech_params`.
pub unsafe fn init<T: Scalar>(mem: *mut c_void, len: usize, p: *const mech_params) -> mech_status {
    if mem.is_null() || p.is_null() {
        return MECH_ERR_NULL;
    }
    if len < size_of::<Slot<T>>() {
        return MECH_ERR_BUFFER_TOO_SMALL;
    }
    if !(mem as usize).is_multiple_of(align_of::<Slot<T>>()) {
        return MECH_ERR_MISALIGNED;
    }
    let slot = mem as *mut Slot<T>;
    // Until the new estimator is complete the memory holds none: a refused init
    // must not leave a previous estimator usable under new-looking parameters.
    ptr::addr_of_mut!((*slot).tag).write(0);
    match estimator_from_c::<T>(&*p) {
        Ok(est) => {
            slot.write(Slot { tag: T::TAG, est });
            MECH_OK
        }
        Err(_) => MECH_ERR_INVALID_PARAMS,
    }
}

/// The estimator in `est`, after checking pointer, alignment and tag.
///
/// # Safety
/// `est` must be NULL or valid for reads of 8 bytes, and for the whole `Slot`
/// if it carries the tag of `T` (which only [`init`] writes).
pub unsafe fn handle<'a, T: Scalar>(est: *mut c_void) -> Result<&'a mut Estimator<T>, mech_status> {
    if est.is_null() {
        return Err(MECH_ERR_NULL);
    }
    if !(est as usize).is_multiple_of(align_of::<Slot<T>>()) {
        return Err(MECH_ERR_MISALIGNED);
    }
    let slot = est as *mut Slot<T>;
    if ptr::addr_of!((*slot).tag).read() != T::TAG {
        return Err(MECH_ERR_NOT_INITIALIZED);
    }
    Ok(&mut (*slot).est)
}

/// Runs a shim body; with `std` a panic becomes MECH_ERR_PANIC instead of
/// unwinding into C (undefined behaviour). The estimator commits its state
/// only at the end of a step, so a contained panic leaves it unchanged.
#[cfg(feature = "std")]
fn guard(body: impl FnOnce() -> mech_status) -> c_int {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(body)) {
        Ok(s) => s as c_int,
        Err(_) => MECH_ERR_PANIC as c_int,
    }
}

/// Without `std` (the MCU build, panic = abort) a panic reaches the firmware's handler.
#[cfg(not(feature = "std"))]
fn guard(body: impl FnOnce() -> mech_status) -> c_int {
    body() as c_int
}

/// `fmt::Write` into a C buffer: always NUL-terminated, cut at a UTF-8 boundary, never allocating.
struct CBuf<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl Write for CBuf<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = self.buf.len().saturating_sub(1 + self.len);
        let mut take = s.len().min(room);
        while !s.is_char_boundary(take) {
            take -= 1;
        }
        self.buf[self.len..self.len + take].copy_from_slice(&s.as_bytes()[..take]);
        self.len += take;
        if let Some(end) = self.buf.get_mut(self.len) {
            *end = 0;
        }
        Ok(())
    }
}

/// Writes `msg` into `buf` (NULL or `len` == 0: nothing is written).
unsafe fn write_message(buf: *mut c_char, len: usize, msg: fmt::Arguments<'_>) {
    if buf.is_null() || len == 0 {
        return;
    }
    let mut w = CBuf {
        buf: core::slice::from_raw_parts_mut(buf as *mut u8, len),
        len: 0,
    };
    w.buf[0] = 0;
    let _ = w.write_fmt(msg);
}

unsafe fn check<T: Scalar>(p: *const mech_params, buf: *mut c_char, len: usize) -> mech_status {
    if p.is_null() {
        write_message(buf, len, format_args!("params pointer is NULL"));
        return MECH_ERR_NULL;
    }
    match estimator_from_c::<T>(&*p) {
        Ok(_) => {
            write_message(buf, len, format_args!(""));
            MECH_OK
        }
        Err(e) => {
            write_message(buf, len, format_args!("{e}"));
            MECH_ERR_INVALID_PARAMS
        }
    }
}

unsafe fn step<T: Scalar, I, O>(est: *mut c_void, input: *const I, out: *mut O) -> mech_status
where
    for<'a> &'a I: Into<Input<T>>,
    Output<T>: Into<O>,
{
    let e = match handle::<T>(est) {
        Ok(e) => e,
        Err(s) => return s,
    };
    if input.is_null() || out.is_null() {
        return MECH_ERR_NULL;
    }
    let o = e.step(&(&*input).into());
    out.write(o.into());
    MECH_OK
}

unsafe fn tare<T: Scalar>(est: *mut c_void, p2: T) -> mech_status {
    match handle::<T>(est) {
        Ok(e) => match e.tare(p2) {
            Ok(()) => MECH_OK,
            Err(_) => MECH_ERR_INVALID_ARGUMENT,
        },
        Err(s) => s,
    }
}

unsafe fn reset<T: Scalar>(est: *mut c_void) -> mech_status {
    match handle::<T>(est) {
        Ok(e) => {
            e.reset();
            MECH_OK
        }
        Err(s) => s,
    }
}

/// A static, NUL-terminated description of a status code ("unknown status code" for others).
#[no_mangle]
pub extern "C" fn mech_error_message(code: c_int) -> *const c_char {
    let s: &'static core::ffi::CStr = match code {
        0 => c"ok",
        1 => c"a required pointer argument is NULL",
        2 => c"memory smaller than mech_estimator_size() / mech_estimator_f32_size()",
        3 => c"memory not aligned to mech_estimator_align() / mech_estimator_f32_align()",
        4 => c"invalid parameters (mech_params_check names the offending value)",
        5 => c"memory does not hold an initialised estimator of this precision",
        6 => c"argument out of range",
        7 => c"internal error contained (state unchanged)",
        _ => c"unknown status code",
    };
    s.as_ptr()
}

/// Writes the default parameters (the paper's gripper, see the estimator's
/// `Params::default`) into `*out`.
#[no_mangle]
pub unsafe extern "C" fn mech_params_default(out: *mut mech_params) -> c_int {
    guard(|| {
        if out.is_null() {
            return MECH_ERR_NULL;
        }
        out.write(params_to_c(&Params::default()));
        MECH_OK
    })
}

/// Validates `*p` for the f64 estimator. On MECH_ERR_INVALID_PARAMS the reason,
/// e.g. "linkage.L (0.02 m) must exceed linkage.R (0.03 m)", is written to
/// `buf` (NUL-terminated, cut to `len` - 1 bytes; `buf` may be NULL). On
/// MECH_OK `buf` receives "".
#[no_mangle]
pub unsafe extern "C" fn mech_params_check(
    p: *const mech_params,
    buf: *mut c_char,
    len: usize,
) -> c_int {
    guard(|| check::<f64>(p, buf, len))
}

/// As mech_params_check, for the f32 estimator (the values after rounding to f32).
#[no_mangle]
pub unsafe extern "C" fn mech_params_check_f32(
    p: *const mech_params,
    buf: *mut c_char,
    len: usize,
) -> c_int {
    guard(|| check::<f32>(p, buf, len))
}

/// Bytes an f64 estimator needs (at most sizeof(mech_estimator_storage)).
#[no_mangle]
pub extern "C" fn mech_estimator_size() -> usize {
    size_of::<Slot<f64>>()
}

/// Alignment, in bytes, an f64 estimator needs (at most 8).
#[no_mangle]
pub extern "C" fn mech_estimator_align() -> usize {
    align_of::<Slot<f64>>()
}

/// Builds an f64 estimator at rest into the caller's memory `mem` of `mem_len`
/// bytes. Nothing is allocated; there is nothing to free. Returns MECH_OK,
/// MECH_ERR_NULL, MECH_ERR_BUFFER_TOO_SMALL, MECH_ERR_MISALIGNED or
/// MECH_ERR_INVALID_PARAMS (then `mem` holds no estimator).
#[no_mangle]
pub unsafe extern "C" fn mech_estimator_init(
    mem: *mut c_void,
    mem_len: usize,
    p: *const mech_params,
) -> c_int {
    guard(|| init::<f64>(mem, mem_len, p))
}

/// Processes one sample. A bad sample (non-finite or implausible pressure,
/// dt <= 0) is not an error: `out` repeats the last valid output with
/// sensor_fault set, and the state is left as it was.
#[no_mangle]
pub unsafe extern "C" fn mech_estimator_step(
    est: *mut c_void,
    input: *const mech_input,
    out: *mut mech_output,
) -> c_int {
    guard(|| step::<f64, mech_input, mech_output>(est, input, out))
}

/// Declares the present position y = 0 by taking `p2` (Pa, in the input's
/// units) as the rest pressure P0,2. MECH_ERR_INVALID_ARGUMENT if `p2` is not
/// a finite pressure within [p_min, p_max].
#[no_mangle]
pub unsafe extern "C" fn mech_estimator_tare(est: *mut c_void, p2: f64) -> c_int {
    guard(|| tare::<f64>(est, p2))
}

/// Back to the state right after init (same parameters).
#[no_mangle]
pub unsafe extern "C" fn mech_estimator_reset(est: *mut c_void) -> c_int {
    guard(|| reset::<f64>(est))
}

/// Bytes an f32 estimator needs (at most sizeof(mech_estimator_storage)).
#[no_mangle]
pub extern "C" fn mech_estimator_f32_size() -> usize {
    size_of::<Slot<f32>>()
}

/// Alignment, in bytes, an f32 estimator needs (at most 8).
#[no_mangle]
pub extern "C" fn mech_estimator_f32_align() -> usize {
    align_of::<Slot<f32>>()
}

/// As mech_estimator_init, for the f32 estimator (parameters rounded to f32).
#[no_mangle]
pub unsafe extern "C" fn mech_estimator_f32_init(
    mem: *mut c_void,
    mem_len: usize,
    p: *const mech_params,
) -> c_int {
    guard(|| init::<f32>(mem, mem_len, p))
}

/// As mech_estimator_step, in f32.
#[no_mangle]
pub unsafe extern "C" fn mech_estimator_f32_step(
    est: *mut c_void,
    input: *const mech_input_f32,
    out: *mut mech_output_f32,
) -> c_int {
    guard(|| step::<f32, mech_input_f32, mech_output_f32>(est, input, out))
}

/// As mech_estimator_tare, in f32.
#[no_mangle]
pub unsafe extern "C" fn mech_estimator_f32_tare(est: *mut c_void, p2: f32) -> c_int {
    guard(|| tare::<f32>(est, p2))
}

/// As mech_estimator_reset, for an f32 estimator.
#[no_mangle]
pub unsafe extern "C" fn mech_estimator_f32_reset(est: *mut c_void) -> c_int {
    guard(|| reset::<f32>(est))
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;
    use estimator::params::SpringKind;

    #[test]
    fn params_round_trip_through_c_for_every_spring_model() {
        for kind in [
            SpringKind::Linear,
            SpringKind::Analytic,
            SpringKind::OddPolynomial,
        ] {
            let mut p = Params::default();
            p.calib.spring_model = kind;
            p.linkage.m3 = 0.0123; // a non-default value survives too
            assert_eq!(params_from_c(&params_to_c(&p)).unwrap(), p);
        }
    }

    #[test]
    fn bad_spring_model_names_the_value() {
        let mut c = params_to_c(&Params::default());
        c.calib.spring_model = -1;
        let e = params_from_c(&c).unwrap_err();
        assert_eq!(e.name, "calib.spring_model");
        assert_eq!(e.value, -1.0);
    }

    #[test]
    fn a_panic_becomes_a_status() {
        let code = guard(|| panic!("contained"));
        assert_eq!(code, MECH_ERR_PANIC as c_int);
        assert_eq!(guard(|| MECH_OK), 0);
    }

    #[test]
    fn messages_are_cut_on_a_character_boundary() {
        // "∂" is three bytes: a 5-byte buffer has room for "a∂" (4 bytes) and the NUL,
        // a 4-byte buffer only for "a".
        let mut buf = [0x55u8; 8];
        unsafe { write_message(buf.as_mut_ptr() as *mut c_char, 5, format_args!("a∂b")) };
        assert_eq!(&buf[..5], "a∂\0".as_bytes());
        assert_eq!(buf[5], 0x55);
        unsafe { write_message(buf.as_mut_ptr() as *mut c_char, 4, format_args!("a∂b")) };
        assert_eq!(&buf[..2], b"a\0");
    }

    #[test]
    fn storage_is_aligned_for_both_precisions() {
        assert_eq!(align_of::<mech_estimator_storage>(), 8);
        assert!(mech_estimator_align() <= 8 && mech_estimator_f32_align() <= 8);
        let mut s = mech_estimator_storage {
            words: [0; MECH_ESTIMATOR_STORAGE_WORDS],
        };
        let p = params_to_c(&Params::default());
        let mem = &mut s as *mut _ as *mut c_void;
        unsafe {
            assert_eq!(
                mech_estimator_init(mem, size_of::<mech_estimator_storage>(), &p),
                0
            );
            assert!(handle::<f64>(mem).is_ok());
            assert_eq!(handle::<f32>(mem).err(), Some(MECH_ERR_NOT_INITIALIZED));
        }
    }
}
