//! 64 instances stepped on 8 threads at once give bit-for-bit the results of
//! the same instances run one after another: instances share no state
//! (no globals in the fmi2 layer or the model), so the interleaving of
//! threads cannot matter. The FMU declares
//! `canBeInstantiatedOnlyOncePerProcess = false`, which promises this.
use conformance::fmi2::Recorder;
use fmi2::types::*;
use mechanoreception::*;
use std::ffi::CString;
use std::ptr;

#[path = "support/vrs.rs"]
mod vrs;
use vrs::{BOOL_OUTPUTS, K_O, P1, P2, REAL_OUTPUTS, VALVE_EXHAUST, VALVE_INFLATE};

use fmi2Status::*;

const INSTANCES: usize = 64;
const THREADS: usize = 8;
const STEPS: usize = 400;

/// An instance with its message recorder, freed when dropped (on the thread
/// that made and stepped it).
struct Handle {
    c: fmi2Component,
    rec: Box<Recorder>,
}
impl Drop for Handle {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

fn ok(s: fmi2Status, h: &Handle, what: &str) {
    assert_eq!(s, fmi2OK, "{what}: {:?}", h.rec.texts());
}

fn make(k: usize) -> Handle {
    let rec = Box::new(Recorder::default());
    let cb = rec.callbacks();
    let guid = CString::new(guid()).unwrap();
    let name = CString::new(format!("instance {k}")).unwrap();
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &cb,
            fmi2False,
            fmi2False,
        )
    };
    let h = Handle { c, rec };
    assert!(!h.c.is_null(), "{:?}", h.rec.texts());
    unsafe {
        ok(
            fmi2SetupExperiment(h.c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            &h,
            "setup",
        );
        ok(fmi2EnterInitializationMode(h.c), &h, "enter");
        // Each instance gets its own observer gain, so the runs differ.
        let k_o = 20.0 + k as f64;
        ok(fmi2SetReal(h.c, &K_O, 1, &k_o), &h, "K_O");
        ok(fmi2ExitInitializationMode(h.c), &h, "exit");
    }
    h
}

/// One step of instance `k`, with inputs that depend on `k` and the step.
fn step(h: &Handle, k: usize, j: usize, t: f64) -> Vec<u64> {
    let x = (j + 31 * k) as f64;
    let p = [
        101_325.0 + 30_000.0 * (0.02 * x).sin().abs(),
        101_325.0 + 4_000.0 * (0.013 * x).sin() + 1_000.0,
    ];
    let valves = [!j.is_multiple_of(9) as i32, j.is_multiple_of(50) as i32];
    let mut r = [0.0; REAL_OUTPUTS.len()];
    let mut b = [0; BOOL_OUTPUTS.len()];
    unsafe {
        ok(
            fmi2SetReal(h.c, [P1, P2].as_ptr(), 2, p.as_ptr()),
            h,
            "inputs",
        );
        ok(
            fmi2SetBoolean(
                h.c,
                [VALVE_INFLATE, VALVE_EXHAUST].as_ptr(),
                2,
                valves.as_ptr(),
            ),
            h,
            "valves",
        );
        ok(fmi2DoStep(h.c, t, 1e-3, fmi2True), h, "step");
        ok(
            fmi2GetReal(h.c, REAL_OUTPUTS.as_ptr(), r.len(), r.as_mut_ptr()),
            h,
            "outputs",
        );
        ok(
            fmi2GetBoolean(h.c, BOOL_OUTPUTS.as_ptr(), b.len(), b.as_mut_ptr()),
            h,
            "flags",
        );
    }
    r.iter()
        .map(|x| x.to_bits())
        .chain(b.iter().map(|x| *x as u64))
        .collect()
}

/// The instance's current FMU state, serialized (so that state handling
/// runs concurrently too).
fn serialized(h: &Handle) -> Vec<u8> {
    unsafe {
        let mut s: fmi2FMUstate = ptr::null_mut();
        ok(fmi2GetFMUstate(h.c, &mut s), h, "get state");
        let mut size = 0;
        ok(fmi2SerializedFMUstateSize(h.c, s, &mut size), h, "size");
        let mut blob = vec![0u8; size];
        ok(
            fmi2SerializeFMUstate(h.c, s, blob.as_mut_ptr() as *mut fmi2Byte, size),
            h,
            "serialize",
        );
        ok(fmi2FreeFMUstate(h.c, &mut s), h, "free state");
        blob
    }
}

#[test]
fn threads_give_the_sequential_results_bit_for_bit() {
    // Instantiation, stepping, state serialisation (half-way) and freeing all
    // happen concurrently.
    let sequential =
        conformance::assert_threads_match_sequential(INSTANCES, THREADS, STEPS, make, |h, k, j| {
            let out = step(h, k, j, j as f64 * 1e-3);
            (out, (j == STEPS / 2).then(|| serialized(h)))
        });
    // The instances must differ, or equality would prove nothing.
    assert_ne!(sequential[0], sequential[1]);
}
