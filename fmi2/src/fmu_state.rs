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
use crate::clock::SimTime;
use crate::serialize;
use crate::status::{Fmi2Error, Fmi2Res, Fmi2Result};
use crate::{Capabilities, Model};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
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

/// Everything an FMU state holds: the model and the instance's time, its
/// experiment and `state`, the state-machine state of the standard (`S`).
/// Both standards' instances keep their live values in one of these, so a
/// new FMU state is one clone of it and restoring one is one assignment;
/// its fields, in this order, are the payload of a serialized state.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model, S: Serialize + DeserializeOwned")]
pub struct Snapshot<M, S> {
    pub model: M,
    pub time: SimTime,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub state: S,
}

/// The FMU-state functions of one standard, as its state table names them,
/// and the words of its messages.
#[derive(Debug)]
pub struct StateFunctions<F> {
    pub get: F,
    pub set: F,
    pub free: F,
    pub size: F,
    pub serialize: F,
    pub deserialize: F,
    /// The capability flags of the model description
    /// (`canGetAndSetFMUstate` / `canGetAndSetFMUState`, and the serialize one).
    pub get_and_set_flag: &'static str,
    pub serialize_flag: &'static str,
    /// The function that announces a serialized state's size, named when a
    /// buffer has another one.
    pub size_name: &'static str,
}

/// The six FMU-state calls (FMI 2.0.4 §2.1.8, FMI 3.0 §2.2.6.5), written
/// once for both standards' instances: each checks the state table, then
/// the model's capability, then works on the instance's
/// [`StateRegistry`] through checked [`StateHandle`]s.
pub trait FmuStates {
    type Model: Model;
    /// The standard's state-machine state.
    type State: Copy + Serialize + DeserializeOwned;
    /// The standard's function names in its state table.
    type Function: Copy;
    const FUNCTIONS: StateFunctions<Self::Function>;

    /// The state-table check of function `f`.
    fn check_call(&self, f: Self::Function) -> Fmi2Result<()>;
    /// The instance's live values.
    fn run(&self) -> &Snapshot<Self::Model, Self::State>;
    fn run_mut(&mut self) -> &mut Snapshot<Self::Model, Self::State>;
    /// The states this instance handed out.
    fn registry(&self) -> &StateRegistry<Snapshot<Self::Model, Self::State>>;
    fn registry_mut(&mut self) -> &mut StateRegistry<Snapshot<Self::Model, Self::State>>;
    /// The id a serialized state carries: the GUID or instantiation token.
    fn envelope_id(&self) -> &Uuid;

    /// The state check, then the capability `declared` under the flag `flag`.
    fn gate(&self, f: Self::Function, declared: bool, flag: &str) -> Fmi2Result<()> {
        self.check_call(f)?;
        Capabilities::require(declared, <Self::Model as Model>::INFO.model_name, flag)
    }
    /// The check of the get/set/free calls.
    fn gate_get_set(&self, f: Self::Function) -> Fmi2Result<()> {
        let declared = <Self::Model as Model>::CAPABILITIES.get_and_set_fmu_state;
        self.gate(f, declared, Self::FUNCTIONS.get_and_set_flag)
    }
    /// The check of the serialization calls.
    fn gate_serialize(&self, f: Self::Function) -> Fmi2Result<()> {
        let declared = <Self::Model as Model>::CAPABILITIES.serialize_fmu_state;
        self.gate(f, declared, Self::FUNCTIONS.serialize_flag)
    }

    /// `GetFMUstate`: a new state, or an overwrite of `existing` (which the
    /// importer may pass back for reuse).
    fn get_fmu_state(&mut self, existing: Option<StateHandle>) -> Fmi2Result<StateHandle> {
        self.gate_get_set(Self::FUNCTIONS.get)?;
        let snap = self.run().clone();
        self.registry_mut().store(existing, snap)
    }

    /// `SetFMUstate`.
    fn set_fmu_state(&mut self, h: Option<StateHandle>) -> Fmi2Result {
        self.gate_get_set(Self::FUNCTIONS.set)?;
        let snap = self.registry().get(h)?.clone();
        *self.run_mut() = snap;
        Ok(Fmi2Res::Ok)
    }

    /// `FreeFMUstate` (NULL is a no-op).
    fn free_fmu_state(&mut self, h: Option<StateHandle>) -> Fmi2Result {
        self.gate_get_set(Self::FUNCTIONS.free)?;
        if let Some(h) = h {
            self.registry_mut().remove(h)?;
        }
        Ok(Fmi2Res::Ok)
    }

    /// `SerializedFMUstateSize`.
    fn serialized_size(&mut self, h: Option<StateHandle>) -> Fmi2Result<usize> {
        self.gate_serialize(Self::FUNCTIONS.size)?;
        let snap = self.registry().get(h)?;
        Ok(encode(self.envelope_id(), snap)?.len())
    }

    /// `SerializeFMUstate` into a buffer of exactly the announced size.
    fn serialize_fmu_state(&mut self, h: Option<StateHandle>, out: &mut [u8]) -> Fmi2Result {
        self.gate_serialize(Self::FUNCTIONS.serialize)?;
        let snap = self.registry().get(h)?;
        let blob = encode(self.envelope_id(), snap)?;
        copy_out(&blob, out, Self::FUNCTIONS.size_name)
    }

    /// `DeSerializeFMUstate`: checks the envelope, decodes the payload and
    /// returns a new state (or overwrites `existing`).
    fn deserialize_fmu_state(
        &mut self,
        blob: &[u8],
        existing: Option<StateHandle>,
    ) -> Fmi2Result<StateHandle> {
        self.gate_serialize(Self::FUNCTIONS.deserialize)?;
        let name = <Self::Model as Model>::INFO.model_name;
        let snap = decode(self.envelope_id(), blob, name)?;
        self.registry_mut().store(existing, snap)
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
