//! No heap allocation per communication step at the FMU level: a master's
//! `fmi2SetReal` + `fmi2SetBoolean` of the inputs, `fmi2DoStep`, and the
//! `fmi2GetReal`/`fmi2GetBoolean` of the outputs, called through the exported
//! C functions of the rlib, over the recorded grasp of the C API example
//! (inflation, contact, exhaust). A counting global allocator sees every
//! allocation of this test binary, the FMU's included (unlike the benchmark,
//! whose dlopened shared object has its own allocator).
#![allow(non_upper_case_globals)]

use conformance::alloc::allocations;
use conformance::fmi2::{Api, Harness};
use fmi2::types::*;
use mechanoreception::*;

use fmi2Status::*;

mod support;
use support::vrs::*;
use support::{grasp, Sample};

/// Every allocation of this test binary, the FMU's included, counted per thread.
#[global_allocator]
static ALLOCATOR: conformance::alloc::Counting = conformance::alloc::Counting;

/// Where `contact` is in [`BOOL_OUTPUTS`].
const CONTACT_AT: usize = 0;

static API: Api = conformance::fmi2_api!();

/// An initialised instance at t = 0 with logging off, as a master runs it.
fn ready() -> Harness {
    let f = Harness::new(&API, "alloc", &guid(), None);
    f.init();
    f
}

/// What one communication step of the grasp did.
struct Period {
    statuses: [fmi2Status; 5],
    contact: bool,
}

/// Inputs, one 1 ms step from `t`, outputs: everything a master calls per period.
fn period(c: fmi2Component, s: &Sample, t: f64) -> Period {
    let mut reals = [f64::NAN; 6];
    let mut bools = [-1; 5];
    let valves = s.valves.map(fmi2Boolean::from);
    let statuses = unsafe {
        [
            fmi2SetReal(c, [P1, P2].as_ptr(), 2, s.p.as_ptr()),
            fmi2SetBoolean(
                c,
                [VALVE_INFLATE, VALVE_EXHAUST].as_ptr(),
                2,
                valves.as_ptr(),
            ),
            fmi2DoStep(c, t, 1e-3, fmi2True),
            fmi2GetReal(c, REAL_OUTPUTS.as_ptr(), 6, reals.as_mut_ptr()),
            fmi2GetBoolean(c, BOOL_OUTPUTS.as_ptr(), 5, bools.as_mut_ptr()),
        ]
    };
    Period {
        statuses,
        contact: bools[CONTACT_AT] == fmi2True,
    }
}

#[test]
fn the_counter_sees_allocations_in_this_thread_and_inside_the_fmu() {
    let (b, n) = allocations(|| Box::new(7u64));
    assert_eq!((*b, n), (7, 1), "one Box is one allocation");
    let f = ready();
    let (c, rec) = (f.c, &f.rec);
    // An error builds its message and logs it: the FMU's allocations count.
    let (s, n) = allocations(|| unsafe { fmi2SetReal(c, &12345, 1, &1.0) });
    assert_eq!(s, fmi2Error);
    assert!(
        n > 0,
        "a logged error must allocate its message, counted {n}"
    );
    assert!(
        rec.has(&["fmi2SetReal", "unknown value reference 12345"]),
        "{:?}",
        rec.texts()
    );
}

#[test]
fn a_communication_step_allocates_nothing() {
    let samples = grasp();
    assert_eq!(samples.len(), 1701, "the recording is 1.7 s at 1 kHz");
    let f = ready();
    let (c, rec) = (f.c, &f.rec);
    // Instantiated without resources, the FMU warns once that it runs on
    // built-in constants; that is instantiate's, not the steps'.
    let at_instantiate = rec.take();
    assert!(
        at_instantiate.len() == 1 && at_instantiate[0].text.contains("uncalibrated"),
        "{at_instantiate:?}"
    );
    let mut contact_steps = 0;
    let mut releases = 0;
    let mut was_in_contact = false;
    for (k, s) in samples.iter().enumerate() {
        // fmi2DoStep checks t against its own time, so k·1 ms must be the
        // sum the FMU keeps; it is (drift-free clock, fmi2::clock).
        let (p, n) = allocations(|| period(c, s, k as f64 * 1e-3));
        assert_eq!(p.statuses, [fmi2OK; 5], "period {k}: {:?}", rec.texts());
        assert_eq!(n, 0, "period {k} made {n} heap allocations");
        contact_steps += p.contact as usize;
        releases += (was_in_contact && !p.contact) as usize;
        was_in_contact = p.contact;
    }
    // The replay crossed the event branches of fmi2DoStep (contact onset and
    // release), where a message is built only when logEvents is on.
    assert!(
        contact_steps > 100,
        "contact in {contact_steps} periods only"
    );
    assert!(releases >= 1, "contact never ended");
    assert!(
        rec.all().is_empty(),
        "nothing was logged: {:?}",
        rec.texts()
    );
}

#[test]
fn retuning_a_parameter_while_stepping_allocates_nothing() {
    let f = ready();
    let (c, rec) = (f.c, &f.rec);
    let samples = grasp();
    for (k, s) in samples.iter().take(200).enumerate() {
        assert_eq!(period(c, s, k as f64 * 1e-3).statuses, [fmi2OK; 5]);
    }
    // A tunable parameter is applied to a copy of the model, validated by
    // rebuilding the estimator (a stack value), and swapped in.
    for (j, k_o) in [120.0, 80.0, 100.0].iter().enumerate() {
        let (s, n) = allocations(|| unsafe { fmi2SetReal(c, &K_O, 1, k_o) });
        assert_eq!(s, fmi2OK, "{:?}", rec.texts());
        assert_eq!(
            n, 0,
            "setting observer.K_O = {k_o} 1/s made {n} heap allocations"
        );
        let mut got = f64::NAN;
        assert_eq!(unsafe { fmi2GetReal(c, &K_O, 1, &mut got) }, fmi2OK);
        assert_eq!(got, *k_o);
        let t = (200 + j) as f64 * 1e-3;
        assert_eq!(period(c, &samples[200 + j], t).statuses, [fmi2OK; 5]);
    }
}
