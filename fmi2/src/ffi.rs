//! The standard-neutral half of the shims: what the FMI 2.0 shims
//! ([`crate::shims`]) and the FMI 3.0 ones (`fmi3::shims`) do the same way,
//! written once.
//!
//! - [`CallTarget`]: what a shim needs of an instance (its liveness magic,
//!   how it records an outcome, how it goes Fatal after a panic), so that
//!   [`instance`], [`free_raw`] and [`call`] serve both standards' instances;
//! - [`Dialect`]: the few words in which the two standards' shims name a
//!   bad argument (FMI 2.0 says `nvr = 3`, FMI 3.0 `its length is 3`), with
//!   the pointer-to-slice conversions that use them;
//! - [`out_ptr`], [`opt_str`], [`panic_text`].
//!
//! These hold every unsafe operation of the shims, each with its reason;
//! the contract is that of the FMI function being implemented (FMI 2.0.4
//! §2.1, FMI 3.0 §2.2): each pointer is NULL or valid for the length the
//! call gives, strings are NUL-terminated, and an instance pointer is one
//! this layer made and has not freed.
use crate::status::{Fmi2Error, Fmi2Result};
use libc::c_char;
use std::any::Any;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// An instance type the shims hand to C: `fmi2::Instance<M>` or
/// `fmi3::Instance<M>`. It must be `repr(C)` with the magic that
/// [`CallTarget::is_live`] checks as its first field.
pub trait CallTarget {
    /// The standard's C status (`fmi2Status`, `fmi3Status`).
    type Status: Copy;
    /// What the standard calls an instance pointer, for the message about a
    /// bad one (`fmi2Component`, `fmi3Instance`).
    const HANDLE: &'static str;
    /// The status of a call on a bad instance pointer.
    const ERROR: Self::Status;
    /// The model's name, for the message about a bad instance pointer.
    fn model_name() -> &'static str;
    /// Whether the magic of a live instance is there.
    fn is_live(&self) -> bool;
    /// Wipes the magic before the instance is freed, so that a stale pointer
    /// to the (possibly still mapped) memory is refused by the check.
    fn kill(&mut self);
    /// Records the outcome of a call: logs a failure as "fname: message" and
    /// moves to Error or Fatal.
    fn finish(&mut self, fname: &str, r: Fmi2Result) -> Self::Status;
    /// After a panic below the shim: state Fatal, `message` logged, the
    /// Fatal status returned.
    fn panicked(&mut self, message: &str) -> Self::Status;
}

/// The text of a panic payload.
pub fn panic_text(p: &(dyn Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".to_owned()
    }
}

/// The instance behind an instance pointer, if it is one of ours and alive.
///
/// # Safety
/// `c` must be NULL or a pointer that `into_raw` of this `I` returned and
/// that has not been freed; the magic check catches most violations but
/// cannot make them sound.
#[inline]
pub unsafe fn instance<'a, I: CallTarget>(c: *mut libc::c_void) -> Option<&'a mut I> {
    // SAFETY: the caller's contract: NULL or a live `I`, whose first field
    // (`repr(C)`) is the magic.
    let inst = unsafe { (c as *mut I).as_mut()? };
    inst.is_live().then_some(inst)
}

/// `fmi2FreeInstance` / `fmi3FreeInstance`: frees the instance behind `c`
/// (all its FMU states with it); anything else is ignored.
///
/// # Safety
/// As [`instance`]; `c` must not be used afterwards.
pub unsafe fn free_raw<I: CallTarget>(c: *mut libc::c_void) {
    // SAFETY: the caller's contract.
    if let Some(inst) = unsafe { instance::<I>(c) } {
        inst.kill();
        // SAFETY: a live instance came from `Box::into_raw` in `into_raw`,
        // and is freed once: its magic is gone now.
        drop(unsafe { Box::from_raw(c as *mut I) });
    }
}

/// Runs `f` on the instance behind `c` with panic containment: a panic
/// below becomes the Fatal status and a log line, never an unwind into the
/// importer (which would be undefined behaviour).
///
/// # Safety
/// As [`instance`].
#[inline]
pub unsafe fn call<I: CallTarget>(
    c: *mut libc::c_void,
    fname: &'static str,
    f: impl FnOnce(&mut I) -> Fmi2Result,
) -> I::Status {
    // SAFETY: the caller's contract.
    let Some(inst) = (unsafe { instance::<I>(c) }) else {
        // No instance, hence no logger to report through.
        eprintln!(
            "{fname}: invalid {} {c:p} (NULL, freed, or not a {} instance)",
            I::HANDLE,
            I::model_name()
        );
        return I::ERROR;
    };
    // The closure borrows the instance only while it runs, so the panic
    // branch below can reach it again.
    match catch_unwind(AssertUnwindSafe(|| {
        let r = f(&mut *inst);
        inst.finish(fname, r)
    })) {
        Ok(status) => status,
        Err(payload) => {
            inst.panicked(&format!("{fname}: the model panicked: {}", panic_text(&*payload)))
        }
    }
}

/// How one standard's shims word a bad array argument.
pub struct Dialect {
    /// Between "is NULL but" and the length: `nvr =` (FMI 2.0, whose arrays
    /// all have the length `nvr`) or `its length is` (FMI 3.0).
    pub length: &'static str,
    /// The name of the values array of the string setter: `value` or `values`.
    pub values: &'static str,
}

impl Dialect {
    /// `(p, n)` as a slice; a NULL `p` with `n > 0` is an error naming `what`.
    ///
    /// # Safety
    /// A non-NULL `p` points to `n` valid elements that outlive `'a`.
    #[inline]
    pub unsafe fn slice<'a, T>(&self, p: *const T, n: usize, what: &str) -> Fmi2Result<&'a [T]> {
        if n == 0 {
            Ok(&[])
        } else if p.is_null() {
            Err(self.null_array(what, n))
        } else {
            // SAFETY: the caller's contract.
            Ok(unsafe { std::slice::from_raw_parts(p, n) })
        }
    }

    /// As [`Dialect::slice`], writable.
    ///
    /// # Safety
    /// A non-NULL `p` points to `n` valid, writable elements that outlive `'a`.
    #[inline]
    pub unsafe fn slice_mut<'a, T>(
        &self,
        p: *mut T,
        n: usize,
        what: &str,
    ) -> Fmi2Result<&'a mut [T]> {
        if n == 0 {
            Ok(&mut [])
        } else if p.is_null() {
            Err(self.null_array(what, n))
        } else {
            // SAFETY: the caller's contract.
            Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
        }
    }

    #[cold]
    fn null_array(&self, what: &str, n: usize) -> Fmi2Error {
        Fmi2Error::error(format!("{what} is NULL but {} {n}", self.length))
    }

    /// Element `k` of a string setter's values as text: NULL and invalid
    /// UTF-8 are errors.
    ///
    /// # Safety
    /// As [`opt_str`].
    pub unsafe fn string_value<'a>(&self, p: *const c_char, k: usize) -> Fmi2Result<&'a str> {
        // SAFETY: the caller's contract, which is `opt_str`'s.
        match unsafe { opt_str(p, "a string value") }? {
            Some(s) => Ok(s),
            None => Err(Fmi2Error::error(format!("{}[{k}] is NULL", self.values))),
        }
    }
}

/// An output pointer as a reference; NULL is an error naming `what`.
///
/// # Safety
/// `p` is NULL or points to a writable `T` that outlives `'a`.
#[inline]
pub unsafe fn out_ptr<'a, T>(p: *mut T, what: &str) -> Fmi2Result<&'a mut T> {
    // SAFETY: the caller's contract.
    unsafe { p.as_mut() }.ok_or_else(|| Fmi2Error::error(format!("{what} is NULL")))
}

/// A C string as `&str`; `None` for NULL, an error naming `what` for
/// invalid UTF-8.
///
/// # Safety
/// A non-NULL `s` is a NUL-terminated string that outlives `'a`.
pub unsafe fn opt_str<'a>(s: *const c_char, what: &str) -> Fmi2Result<Option<&'a str>> {
    if s.is_null() {
        return Ok(None);
    }
    // SAFETY: the caller's contract.
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map(Some)
        .map_err(|_| Fmi2Error::error(format!("{what} is not valid UTF-8")))
}

impl Dialect {
    /// The `categories` array of `SetDebugLogging` as text; a NULL entry is
    /// an error naming its position.
    ///
    /// # Safety
    /// As [`Dialect::slice`], and each non-NULL entry as [`opt_str`].
    pub unsafe fn categories<'a>(
        &self,
        p: *const *const c_char,
        n: usize,
    ) -> Fmi2Result<Vec<&'a str>> {
        // SAFETY: the caller's contract.
        let ptrs = unsafe { self.slice(p, n, "categories[]") }?;
        let mut names = Vec::with_capacity(n);
        for (k, p) in ptrs.iter().enumerate() {
            // SAFETY: the caller's contract.
            match unsafe { opt_str(*p, "a category") }? {
                Some(s) => names.push(s),
                None => return Err(Fmi2Error::error(format!("categories[{k}] is NULL"))),
            }
        }
        Ok(names)
    }
}

/// The C names of one standard's FMU-state functions, and how its messages
/// name the state pointer (`FMUstate (fmi2FMUstate*)`).
pub struct StateShims {
    pub get: &'static str,
    pub set: &'static str,
    pub free: &'static str,
    pub size: &'static str,
    pub serialize: &'static str,
    pub deserialize: &'static str,
    pub pointer: &'static str,
}

/// The shims of the six FMU-state functions, for both standards: the
/// importer's pointers become [`StateHandle`](crate::fmu_state::StateHandle)s (nothing is read through
/// them) and the calls of [`FmuStates`](crate::fmu_state::FmuStates) run under [`call`].
///
/// # Safety
/// For every function: `c` as [`instance`]; each pointer argument NULL or
/// valid as the standard says (`state` a writable slot, `bytes` `size`
/// bytes, `size` a writable `size_t`).
pub mod fmu_states {
    // The contract is the module's, above.
    #![allow(clippy::missing_safety_doc)]
    use super::{call, out_ptr, CallTarget, Dialect, StateShims};
    use crate::fmu_state::{FmuStates, StateHandle};
    use crate::status::Fmi2Res;
    use libc::c_void;
    use std::ptr;

    pub unsafe fn get<I: CallTarget + FmuStates>(
        c: *mut c_void,
        state: *mut *mut c_void,
        n: &'static StateShims,
    ) -> I::Status {
        // SAFETY: the caller's contract.
        unsafe {
            call::<I>(c, n.get, |i| {
                let slot = out_ptr(state, n.pointer)?;
                *slot = i.get_fmu_state(StateHandle::from_ptr(*slot))?.as_ptr();
                Ok(Fmi2Res::Ok)
            })
        }
    }

    pub unsafe fn set<I: CallTarget + FmuStates>(
        c: *mut c_void,
        state: *mut c_void,
        n: &'static StateShims,
    ) -> I::Status {
        // SAFETY: the caller's contract.
        unsafe { call::<I>(c, n.set, |i| i.set_fmu_state(StateHandle::from_ptr(state))) }
    }

    /// A NULL slot is a no-op; a freed state's slot is set to NULL.
    pub unsafe fn free<I: CallTarget + FmuStates>(
        c: *mut c_void,
        state: *mut *mut c_void,
        n: &'static StateShims,
    ) -> I::Status {
        // SAFETY: the caller's contract.
        unsafe {
            call::<I>(c, n.free, |i| {
                let Some(slot) = state.as_mut() else {
                    return Ok(Fmi2Res::Ok);
                };
                let r = i.free_fmu_state(StateHandle::from_ptr(*slot))?;
                *slot = ptr::null_mut();
                Ok(r)
            })
        }
    }

    pub unsafe fn size<I: CallTarget + FmuStates>(
        c: *mut c_void,
        state: *mut c_void,
        size: *mut libc::size_t,
        n: &'static StateShims,
    ) -> I::Status {
        // SAFETY: the caller's contract.
        unsafe {
            call::<I>(c, n.size, |i| {
                let out = out_ptr(size, "size (size_t*)")?;
                *out = i.serialized_size(StateHandle::from_ptr(state))?;
                Ok(Fmi2Res::Ok)
            })
        }
    }

    pub unsafe fn serialize<I: CallTarget + FmuStates>(
        c: *mut c_void,
        state: *mut c_void,
        bytes: *mut u8,
        size: usize,
        n: &'static StateShims,
        d: &'static Dialect,
    ) -> I::Status {
        // SAFETY: the caller's contract.
        unsafe {
            call::<I>(c, n.serialize, |i| {
                let out = d.slice_mut(bytes, size, "serializedState[]")?;
                i.serialize_fmu_state(StateHandle::from_ptr(state), out)
            })
        }
    }

    pub unsafe fn deserialize<I: CallTarget + FmuStates>(
        c: *mut c_void,
        bytes: *const u8,
        size: usize,
        state: *mut *mut c_void,
        n: &'static StateShims,
        d: &'static Dialect,
    ) -> I::Status {
        // SAFETY: the caller's contract.
        unsafe {
            call::<I>(c, n.deserialize, |i| {
                let blob = d.slice(bytes, size, "serializedState[]")?;
                let slot = out_ptr(state, n.pointer)?;
                *slot = i
                    .deserialize_fmu_state(blob, StateHandle::from_ptr(*slot))?
                    .as_ptr();
                Ok(Fmi2Res::Ok)
            })
        }
    }
}
