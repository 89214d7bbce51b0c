//! The FMI 3.0 face of Mechanoreception, through the exported `fmi3*`
//! functions of the rlib, on the recorded grasp of the C API example:
//! - a communication period (setters, `fmi3DoStep`, getters) allocates
//!   nothing, as with FMI 2.0 (`alloc.rs`);
//! - the FMI 2.0 and FMI 3.0 functions of the one library give bit-identical
//!   outputs on every period, also after each instance has been restored
//!   from its serialized state in the middle of the grasp.
#![allow(non_upper_case_globals)]

use conformance::alloc::allocations;
use fmi3::types::*;
use mechanoreception::*;

mod support;
use support::vrs::*;
use support::{grasp, Sample};

/// Every allocation of this test binary, the FMU's included, counted per thread.
#[global_allocator]
static ALLOCATOR: conformance::alloc::Counting = conformance::alloc::Counting;

static API3: conformance::fmi3::Api = conformance::fmi3_api!();
static API2: conformance::fmi2::Api = conformance::fmi2_api!();

/// Outputs of one period: the Float64 ones as bit patterns, then the Booleans.
type Outputs = ([u64; 6], [bool; 5]);

/// Inputs, one 1 ms step from `t`, outputs through the FMI 3.0 functions.
fn period3(c: fmi3Instance, s: &Sample, t: f64) -> ([fmi3Status; 5], Outputs) {
    let mut reals = [f64::NAN; 6];
    let mut bools = [7u8; 5];
    let valves = s.valves.map(u8::from);
    let (mut ev, mut term, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
    let statuses = unsafe {
        [
            fmi3SetFloat64(c, [P1, P2].as_ptr(), 2, s.p.as_ptr(), 2),
            fmi3SetBoolean(
                c,
                [VALVE_INFLATE, VALVE_EXHAUST].as_ptr(),
                2,
                valves.as_ptr(),
                2,
            ),
            fmi3DoStep(
                c, t, 1e-3, fmi3True, &mut ev, &mut term, &mut early, &mut last,
            ),
            fmi3GetFloat64(c, REAL_OUTPUTS.as_ptr(), 6, reals.as_mut_ptr(), 6),
            fmi3GetBoolean(c, BOOL_OUTPUTS.as_ptr(), 5, bools.as_mut_ptr(), 5),
        ]
    };
    (
        statuses,
        (reals.map(f64::to_bits), bools.map(|b| b == fmi3True)),
    )
}

/// The same period through the FMI 2.0 functions.
fn period2(c: fmi2::types::fmi2Component, s: &Sample, t: f64) -> Outputs {
    use fmi2::types::fmi2Status::fmi2OK;
    let mut reals = [f64::NAN; 6];
    let mut bools = [-1; 5];
    let valves = s.valves.map(i32::from);
    unsafe {
        assert_eq!(fmi2SetReal(c, [P1, P2].as_ptr(), 2, s.p.as_ptr()), fmi2OK);
        assert_eq!(
            fmi2SetBoolean(
                c,
                [VALVE_INFLATE, VALVE_EXHAUST].as_ptr(),
                2,
                valves.as_ptr()
            ),
            fmi2OK
        );
        assert_eq!(fmi2DoStep(c, t, 1e-3, 1), fmi2OK);
        assert_eq!(
            fmi2GetReal(c, REAL_OUTPUTS.as_ptr(), 6, reals.as_mut_ptr()),
            fmi2OK
        );
        assert_eq!(
            fmi2GetBoolean(c, BOOL_OUTPUTS.as_ptr(), 5, bools.as_mut_ptr()),
            fmi2OK
        );
    }
    (reals.map(f64::to_bits), bools.map(|b| b == 1))
}

fn ready3() -> conformance::fmi3::Harness {
    let f = conformance::fmi3::Harness::new(&API3, "fmi3", &instantiation_token(), None);
    f.init();
    f
}

#[test]
fn an_fmi3_communication_period_allocates_nothing() {
    let (b, n) = allocations(|| Box::new(7u64));
    assert_eq!(
        (*b, n),
        (7, 1),
        "the counter sees this thread's allocations"
    );
    let samples = grasp();
    let f = ready3();
    // An error allocates its message inside the FMU, and the counter sees that too.
    let (s, n) = allocations(|| unsafe { fmi3SetFloat64(f.c, &12345, 1, &1.0, 1) });
    assert!(
        s == fmi3Status::fmi3Error && n > 0,
        "{s:?}, {n} allocations"
    );
    unsafe { fmi3Reset(f.c) };
    f.init();
    f.rec.take();
    let mut contact = 0;
    for (k, s) in samples.iter().enumerate() {
        let ((statuses, out), n) = allocations(|| period3(f.c, s, k as f64 * 1e-3));
        assert_eq!(
            statuses,
            [fmi3Status::fmi3OK; 5],
            "period {k}: {:?}",
            f.rec.texts()
        );
        assert_eq!(n, 0, "period {k} made {n} heap allocations");
        contact += out.1[0] as usize;
    }
    assert!(
        contact > 100,
        "the grasp must reach contact ({contact} periods)"
    );
    assert!(f.rec.all().is_empty(), "{:?}", f.rec.texts());
}

/// Serializes the current state of an FMI 3.0 instance.
fn save3(c: fmi3Instance) -> Vec<u8> {
    unsafe {
        let mut st = std::ptr::null_mut();
        assert_eq!(fmi3GetFMUState(c, &mut st), fmi3Status::fmi3OK);
        let mut n = 0;
        assert_eq!(
            fmi3SerializedFMUStateSize(c, st, &mut n),
            fmi3Status::fmi3OK
        );
        let mut blob = vec![0u8; n];
        assert_eq!(
            fmi3SerializeFMUState(c, st, blob.as_mut_ptr(), n),
            fmi3Status::fmi3OK
        );
        assert_eq!(fmi3FreeFMUState(c, &mut st), fmi3Status::fmi3OK);
        blob
    }
}

fn restore3(c: fmi3Instance, blob: &[u8]) {
    unsafe {
        let mut st = std::ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(c, blob.as_ptr(), blob.len(), &mut st),
            fmi3Status::fmi3OK
        );
        assert_eq!(fmi3SetFMUState(c, st), fmi3Status::fmi3OK);
        assert_eq!(fmi3FreeFMUState(c, &mut st), fmi3Status::fmi3OK);
    }
}

fn save2(c: fmi2::types::fmi2Component) -> Vec<i8> {
    use fmi2::types::fmi2Status::fmi2OK;
    unsafe {
        let mut st = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut st), fmi2OK);
        let mut n = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, st, &mut n), fmi2OK);
        let mut blob = vec![0i8; n];
        assert_eq!(fmi2SerializeFMUstate(c, st, blob.as_mut_ptr(), n), fmi2OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut st), fmi2OK);
        blob
    }
}

fn restore2(c: fmi2::types::fmi2Component, blob: &[i8]) {
    use fmi2::types::fmi2Status::fmi2OK;
    unsafe {
        let mut st = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, blob.as_ptr(), blob.len(), &mut st),
            fmi2OK
        );
        assert_eq!(fmi2SetFMUstate(c, st), fmi2OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut st), fmi2OK);
    }
}

#[test]
fn fmi2_and_fmi3_agree_bit_for_bit_over_the_grasp_and_after_a_state_round_trip() {
    let samples = grasp();
    let f3 = ready3();
    let f2 = conformance::fmi2::Harness::new(&API2, "fmi2", &guid(), None);
    f2.init();
    let mid = 800;
    let mut distinct = std::collections::HashSet::new();
    let (mut blob2, mut blob3, mut tail) = (Vec::new(), Vec::new(), Vec::new());
    for (k, s) in samples.iter().enumerate() {
        if k == mid {
            (blob2, blob3) = (save2(f2.c), save3(f3.c));
        }
        let t = k as f64 * 1e-3;
        let (statuses, out3) = period3(f3.c, s, t);
        assert_eq!(
            statuses,
            [fmi3Status::fmi3OK; 5],
            "period {k}: {:?}",
            f3.rec.texts()
        );
        assert_eq!(out3, period2(f2.c, s, t), "period {k}");
        distinct.insert(out3);
        if k >= mid {
            tail.push(out3);
        }
    }
    assert!(
        distinct.len() > 1000,
        "the outputs must move for the comparison to mean anything"
    );
    // Back to period `mid` from the bytes, and the second half again on both.
    restore2(f2.c, &blob2);
    restore3(f3.c, &blob3);
    for (j, s) in samples[mid..].iter().enumerate() {
        let t = (mid + j) as f64 * 1e-3;
        let (_, out3) = period3(f3.c, s, t);
        assert_eq!(
            out3,
            tail[j],
            "period {} after the FMI 3.0 round trip",
            mid + j
        );
        assert_eq!(
            period2(f2.c, s, t),
            tail[j],
            "period {} after the FMI 2.0 round trip",
            mid + j
        );
    }
}

#[test]
fn the_fmi3_description_comes_from_the_same_table() {
    let xml = model_description_fmi3_xml();
    assert!(xml.contains(&format!("instantiationToken=\"{}\"", instantiation_token())));
    for (name, vr) in [
        ("P1", P1),
        ("P2", P2),
        ("y", Y),
        ("F_e", F_E),
        ("observer.K_O", K_O),
    ] {
        assert!(
            xml.contains(&format!("<Float64 name=\"{name}\" valueReference=\"{vr}\"")),
            "{name}"
        );
    }
    assert!(xml.contains(&format!(
        "<Boolean name=\"contact\" valueReference=\"{CONTACT}\""
    )));
    // The FMI 2.0 file (checked in) has the same variables in the same order.
    let names = |x: &str, tag: &str| -> Vec<String> {
        x.lines()
            .filter(|l| l.trim_start().starts_with(tag))
            .filter_map(|l| {
                l.split("name=\"")
                    .nth(1)
                    .map(|r| r[..r.find('"').unwrap()].to_owned())
            })
            .collect()
    };
    let v2 = names(&model_description_xml(), "<ScalarVariable");
    let v3: Vec<String> = ["<Float64", "<Int32", "<Boolean", "<String"]
        .iter()
        .flat_map(|t| {
            xml.lines()
                .enumerate()
                .filter(move |(_, l)| l.trim_start().starts_with(t))
                .map(|(i, l)| (i, l.to_owned()))
                .collect::<Vec<_>>()
        })
        .collect::<std::collections::BTreeMap<_, _>>()
        .into_values()
        .filter_map(|l| {
            l.split("name=\"")
                .nth(1)
                .map(|r| r[..r.find('"').unwrap()].to_owned())
        })
        .filter(|n| n != "time")
        .collect();
    assert_eq!(v2, v3);
    assert!(v2.len() > 40, "{} variables", v2.len());
}
