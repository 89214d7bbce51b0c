//! The FMU states an instance has handed out, for both standards: safe
//! code, with the raw pointer kept at the shims.
//!
//! An importer holds an FMU state as an opaque pointer (`fmi2FMUstate`,
//! `fmi3FMUState`). The instance owns every state it made, boxed, in a map
//! keyed by the box's address; that address is the pointer the importer
//! gets. A pointer coming back is turned into a [`StateHandle`] (a number,
//! nothing is read through it) and looked up: a state freed twice, used after
//! it was freed, or made by another instance or FMU is simply not in the map
//! and is refused with a message, never dereferenced. The states the importer
//! did not free go with the instance, since freeing an instance frees "all
//! the allocated memory" (FMI 2.0.4 §2.1.6).
use crate::serialize;
use crate::status::{Fmi2Error, Fmi2Res, Fmi2Result};
use serde::{de::DeserializeOwned, Serialize};
use std::collections::HashMap;
use uuid::Uuid;

/// An FMU-state pointer as a value: what the shims make of the importer's
/// pointer, and what they hand back.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct StateHandle(usize);

impl StateHandle {
    /// The handle a pointer names; `None` for NULL. Reads nothing.
    pub fn from_ptr(p: *mut libc::c_void) -> Option<StateHandle> {
        (!p.is_null()).then_some(StateHandle(p as usize))
    }

    /// The pointer to hand to the importer.
    pub fn as_ptr(self) -> *mut libc::c_void {
        self.0 as *mut libc::c_void
    }
}

/// How one standard names the FMU state and its transfer functions, for the
/// messages.
#[derive(Debug)]
pub struct StateNames {
    /// `FMUstate` (FMI 2.0) or `FMUState` (FMI 3.0).
    pub state: &'static str,
    /// The serialize and deserialize functions, which move a state between
    /// instances.
    pub serialize: &'static str,
    pub deserialize: &'static str,
}

/// The FMI 2.0 names.
pub const FMI2_NAMES: StateNames = StateNames {
    state: "FMUstate",
    serialize: "fmi2SerializeFMUstate",
    deserialize: "fmi2DeSerializeFMUstate",
};

/// The live FMU states of one instance.
#[derive(Debug)]
pub struct StateRegistry<T> {
    live: HashMap<StateHandle, Box<T>>,
    names: &'static StateNames,
}

impl<T> StateRegistry<T> {
    pub fn new(names: &'static StateNames) -> Self {
        StateRegistry {
            live: HashMap::new(),
            names,
        }
    }

    /// How many states are live.
    pub fn len(&self) -> usize {
        self.live.len()
    }

    pub fn is_empty(&self) -> bool {
        self.live.is_empty()
    }

    fn refuse(&self, h: Option<StateHandle>) -> Fmi2Error {
        let n = self.names;
        match h {
            None => Fmi2Error::error(format!("{} is NULL", n.state)),
            Some(h) => Fmi2Error::error(format!(
                "{} {:p} is not a live state of this instance: already freed, \
                 or made by another instance or another FMU (pass states between instances \
                 with {} / {})",
                n.state,
                h.as_ptr(),
                n.serialize,
                n.deserialize
            )),
        }
    }

    /// The state behind `h`, if it is one of this instance's live states.
    pub fn get(&self, h: Option<StateHandle>) -> Fmi2Result<&T> {
        match h.and_then(|h| self.live.get(&h)) {
            Some(b) => Ok(b),
            None => Err(self.refuse(h)),
        }
    }

    /// As [`StateRegistry::get`], to overwrite it.
    pub fn get_mut(&mut self, h: Option<StateHandle>) -> Fmi2Result<&mut T> {
        if h.is_some_and(|h| self.live.contains_key(&h)) {
            Ok(self.live.get_mut(&h.expect("checked")).expect("checked"))
        } else {
            Err(self.refuse(h))
        }
    }

    /// Stores `value` in the live state `existing` (which the importer may
    /// pass back for reuse, FMI 2.0.4 §2.1.8), or in a new one.
    pub fn store(&mut self, existing: Option<StateHandle>, value: T) -> Fmi2Result<StateHandle> {
        match existing {
            Some(h) => {
                *self.get_mut(Some(h))? = value;
                Ok(h)
            }
            None => {
                let b = Box::new(value);
                // The box's address names it while it lives: no two live
                // boxes share one (T is not zero-sized: see the assertion).
                const { assert!(std::mem::size_of::<T>() > 0, "a state must not be zero-sized") };
                let h = StateHandle(&*b as *const T as usize);
                self.live.insert(h, b);
                Ok(h)
            }
        }
    }

    /// Frees the live state `h`.
    pub fn remove(&mut self, h: StateHandle) -> Fmi2Result<()> {
        match self.live.remove(&h) {
            Some(_) => Ok(()),
            None => Err(self.refuse(Some(h))),
        }
    }
}

/// The serialized form of a state: the envelope of [`crate::serialize`]
/// (magic, format version, `id`, length, CRC-32) around its postcard
/// payload. `id` is the model's GUID (FMI 2.0) or instantiation token
/// (FMI 3.0), so a blob is only accepted by the FMU that wrote it.
pub fn encode<S: Serialize>(id: &Uuid, state: &S) -> Fmi2Result<Vec<u8>> {
    let payload = postcard::to_stdvec(state)
        .map_err(|e| Fmi2Error::error(format!("the model state cannot be serialized: {e}")))?;
    Ok(serialize::encode(id, &payload))
}

/// The state a blob of [`encode`] holds, after its envelope is checked and
/// its payload read to the last byte.
pub fn decode<S: DeserializeOwned>(id: &Uuid, blob: &[u8], model_name: &str) -> Fmi2Result<S> {
    let payload = serialize::decode(id, blob).map_err(Fmi2Error::Error)?;
    let (state, rest): (S, &[u8]) = postcard::take_from_bytes(payload).map_err(|e| {
        Fmi2Error::error(format!("serialized state does not decode as a {model_name} state: {e}"))
    })?;
    if !rest.is_empty() {
        return Err(Fmi2Error::error(format!(
            "serialized state has {} unread payload bytes",
            rest.len()
        )));
    }
    Ok(state)
}

/// Copies a blob into the importer's buffer, which must have exactly the
/// size announced by `size_function` (the standard's
/// `SerializedFMUstateSize`).
pub fn copy_out(blob: &[u8], out: &mut [u8], size_function: &str) -> Fmi2Result {
    if out.len() != blob.len() {
        return Err(Fmi2Error::error(format!(
            "size = {} bytes, but this state takes {} bytes (see {size_function})",
            out.len(),
            blob.len()
        )));
    }
    out.copy_from_slice(blob);
    Ok(Fmi2Res::Ok)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_state_is_found_overwritten_and_freed_once() {
        let mut r = StateRegistry::new(&FMI2_NAMES);
        let a = r.store(None, 1.0_f64).unwrap();
        let b = r.store(None, 2.0_f64).unwrap();
        assert_ne!(a, b);
        assert_eq!(r.get(Some(a)), Ok(&1.0));
        assert_eq!(r.store(Some(a), 3.0), Ok(a), "reuse keeps the handle");
        assert_eq!(r.get(Some(a)), Ok(&3.0));
        assert_eq!(r.len(), 2);
        r.remove(a).unwrap();
        let e = r.remove(a).unwrap_err();
        assert!(e.message().contains("is not a live state of this instance"), "{e:?}");
        assert!(e.message().contains("fmi2SerializeFMUstate / fmi2DeSerializeFMUstate"), "{e:?}");
        assert!(r.get(Some(a)).is_err(), "used after free");
        assert!(r.store(Some(a), 4.0).is_err(), "a freed state cannot be reused");
        assert_eq!(r.get(Some(b)), Ok(&2.0));
    }

    #[test]
    fn null_and_foreign_pointers_are_refused_without_being_read() {
        let mut r = StateRegistry::<u64>::new(&FMI2_NAMES);
        assert_eq!(StateHandle::from_ptr(std::ptr::null_mut()), None);
        assert_eq!(r.get(None).unwrap_err().message(), "FMUstate is NULL");
        // An address no state of this registry has (here: a stack variable,
        // but any number would do: it is only looked up).
        let mut x = 0u64;
        let foreign = StateHandle::from_ptr(&mut x as *mut u64 as *mut libc::c_void);
        assert!(r.get_mut(foreign).is_err());
        assert_eq!(foreign.unwrap().as_ptr(), &mut x as *mut u64 as *mut libc::c_void);
    }
}
