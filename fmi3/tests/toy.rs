//! Drives a toy model through the exported FMI 3.0 functions, as an
//! importer would: the state machine (every function in every state,
//! generated from the table in `fmi3::state` by the `conformance` suite),
//! instantiation refusals, value-reference and array errors, set rules,
//! stepping, FMU states and bad blobs, logging, panics. The toy also exports its FMI 2.0 face in the same
//! binary, as the real FMUs do, so the two versions are compared on it.
#![allow(non_upper_case_globals)]

use conformance::fmi3::{record, Api, Harness, Recorder};
use fmi2::clock::TickClock;
use fmi2::variables::units;
use fmi2::{
    DefaultExperiment, Fmi2Error, Fmi2Result, InstantiateContext, Log, Model, ModelInfo,
    Variability, Variable,
};
use fmi3::state::State;
use fmi3::types::*;
use fmi3Status::*;
use serde::{Deserialize, Serialize};
use std::ffi::{CStr, CString};
use std::ptr;

/// x' = gain·u while `enable`, integrated at a fixed internal period `dt`.
#[derive(Clone, Serialize, Deserialize)]
struct Toy {
    u: f64,
    enable: bool,
    panic_now: bool,
    gain: f64,
    offset: f64,
    mode: i32,
    label: String,
    dt: f64,
    x: f64,
    count: i32,
    clock: Option<TickClock>,
}

type V = Variable<Toy>;

static TOY_VARS: [Variable<Toy>; 11] = [
    V::real_input("u", 0, |m| m.u, |m, v| m.u = v).describe("rate input"),
    V::bool_input("enable", 1, |m| m.enable, |m, v| m.enable = v),
    V::bool_input("panic_now", 2, |m| m.panic_now, |m, v| m.panic_now = v),
    V::real_param(
        "gain",
        3,
        Variability::Tunable,
        |m| m.gain,
        |m, v| m.gain = v,
    )
    .unit("1/s")
    .min(0.0)
    .max(100.0),
    V::real_param(
        "offset",
        4,
        Variability::Fixed,
        |m| m.offset,
        |m, v| m.offset = v,
    )
    .units("m", "mm"),
    V::int_param(
        "mode",
        5,
        Variability::Tunable,
        |m| m.mode,
        |m, v| m.mode = v,
    )
    .min(0.0)
    .max(3.0),
    V::string_param(
        "label",
        6,
        Variability::Fixed,
        |m| &m.label,
        |m, v| m.label = v.to_owned(),
    ),
    V::real_param("dt", 7, Variability::Fixed, |m| m.dt, |m, v| m.dt = v)
        .unit("s")
        .min(0.0),
    V::real_output("x", 8, |m| m.x)
        .units("m", "mm")
        .describe("integral <of> u & more"),
    V::int_output("count", 9, |m| m.count),
    V::bool_output("positive", 10, |m| m.x > 0.0),
];

impl Model for Toy {
    const INFO: ModelInfo = ModelInfo {
        model_name: "Toy",
        model_identifier: "toy",
        description: "An integrator for testing the FMI 3.0 layer",
        documentation: "Integrates gain*u.",
        references: &[],
        author: "tests",
        version: "1",
        generation_tool: "fmi3 tests",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 1e-3,
            tolerance: None,
        },
        log_categories: &[("logToy", "toy internals")],
        units: units::STANDARD,
    };
    fn variables() -> &'static [Variable<Self>] {
        &TOY_VARS
    }
    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        if ctx.instance_name == "refuse" {
            return Err("instance name 'refuse' is refused by the toy".into());
        }
        let label = match &ctx.resource_dir {
            Some(d) => d.to_string_lossy().into_owned(),
            None => "start".into(),
        };
        Ok(Toy {
            u: 0.0,
            enable: true,
            panic_now: false,
            gain: 2.0,
            offset: 0.0,
            mode: 0,
            label,
            dt: 1e-3,
            x: 0.0,
            count: 0,
            clock: None,
        })
    }
    fn exit_initialization(&mut self, start_time: f64, _log: &Log) -> Fmi2Result<()> {
        if self.offset < -10.0 {
            return Err(Fmi2Error::error(format!(
                "offset ({} m) must be at least -10 m",
                self.offset
            )));
        }
        self.x = self.offset;
        self.clock = Some(TickClock::new(start_time, self.dt)?);
        Ok(())
    }
    fn parameters_changed(&mut self, _log: &Log) -> Fmi2Result<()> {
        if self.gain > 50.0 {
            return Err(Fmi2Error::error(format!(
                "gain ({} 1/s) must not exceed 50 1/s while stepping",
                self.gain
            )));
        }
        Ok(())
    }
    fn do_step(&mut self, t_end: f64, _h: f64, log: &Log) -> Fmi2Result<()> {
        if self.panic_now {
            panic!("toy panic on demand");
        }
        if self.mode == 3 {
            return Err(Fmi2Error::Discard("mode 3 refuses to step".into()));
        }
        let clock = self.clock.as_mut().expect("built at exit");
        for _ in 0..clock.due(t_end) {
            clock.ticks += 1;
            if self.enable {
                self.x += self.gain * self.u * self.dt;
            }
            self.count += 1;
            if self.count == 100 {
                log.event("100% of the first 100 ticks done");
            }
        }
        if self.x > 1e6 {
            log.warning("x is very large");
        }
        Ok(())
    }
}

fmi2::export_fmu!(Toy);
fmi3::export_fmu3!(Toy);

const U: u32 = 0;
const ENABLE: u32 = 1;
const PANIC: u32 = 2;
const GAIN: u32 = 3;
const OFFSET: u32 = 4;
const MODE: u32 = 5;
const LABEL: u32 = 6;
const X: u32 = 8;
const COUNT: u32 = 9;
const POSITIVE: u32 = 10;
/// `time`: one above the table's largest reference.
const TIME: u32 = 11;

fn token() -> String {
    fmi3::token::<Toy>(&fmi2::default_model::<Toy>().unwrap())
}

static API: Api = conformance::fmi3_api!();

// The generic conformance suite, with the toy's ways into Step Discarded
// (mode 3 discards every step) and Fatal (a panic on demand).
conformance::fmi3_conformance!(
    Toy,
    step_discarded = discard_next_step,
    fatal = panic_in_next_step
);

fn discard_next_step(f: &Harness) {
    f.ok(f.set_int32(MODE, 3));
    assert_eq!(f.step(0.0, 1e-3), fmi3Discard);
}

fn panic_in_next_step(f: &Harness) {
    f.ok(f.set_bool(PANIC, true));
    assert_eq!(f.step(0.0, 1e-3), fmi3Fatal);
}

fn new() -> Harness {
    Harness::new(&API, "toy3", &token(), None)
}
fn ready() -> Harness {
    let f = new();
    f.init();
    f
}

#[test]
fn version_and_time_variable() {
    assert_eq!(
        unsafe { CStr::from_ptr(fmi3GetVersion()) }
            .to_str()
            .unwrap(),
        "3.0"
    );
    assert_eq!(fmi3::xml::time_vr::<Toy>(), TIME);
    let f = ready();
    f.ok(f.set_float64(U, 1.0));
    let (s, last) = f.step_at(0.0, 0.25);
    f.ok(s);
    assert_eq!(last, 0.25);
    assert_eq!(f.float64(TIME), 0.25);
    // 250 ticks of 1 ms at gain 2 and u = 1: x = 0.5 m (bit pattern within rounding of the sum).
    assert!((f.float64(X) - 0.5).abs() < 1e-12, "{}", f.float64(X));
    assert_eq!(f.int32(COUNT), 250);
    assert!(f.boolean(POSITIVE));
}

/// The state of a harness's instance, read through the safe layer.
fn state_of(f: &Harness) -> State {
    unsafe { fmi3::Instance::<Toy>::from_raw(f.c) }
        .expect("live")
        .state()
}

// Every function in every state against the table: the generic suite
// (`conformance_fmi3::every_function_in_every_state_follows_the_table`
// above), which also checks that allowed calls succeed and make their
// transition.

/// The transitions of the state machine that the allowed calls make.
#[test]
fn transitions() {
    let f = new();
    assert_eq!(state_of(&f), State::Instantiated);
    f.ok(unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 0.0, 0, 0.0) });
    assert_eq!(state_of(&f), State::InitializationMode);
    f.ok(unsafe { fmi3ExitInitializationMode(f.c) });
    assert_eq!(
        state_of(&f),
        State::StepMode,
        "without Event Mode, straight to Step Mode"
    );
    f.ok(f.step(0.0, 1e-3));
    assert_eq!(state_of(&f), State::StepMode);
    f.ok(unsafe { fmi3Terminate(f.c) });
    assert_eq!(state_of(&f), State::Terminated);
    assert_eq!(
        f.int32(COUNT),
        1,
        "values stay readable after fmi3Terminate"
    );
    f.ok(unsafe { fmi3Reset(f.c) });
    assert_eq!(state_of(&f), State::Instantiated);
    // Discard: Step Discarded, from which an FMU state leads back.
    let f = ready();
    let mut st = ptr::null_mut();
    f.ok(unsafe { fmi3GetFMUState(f.c, &mut st) });
    f.ok(unsafe { fmi3SetInt32(f.c, &MODE, 1, &3, 1) });
    assert_eq!(f.step(0.0, 1e-3), fmi3Discard);
    assert!(f.rec.has(&["fmi3DoStep: mode 3 refuses to step"]));
    assert_eq!(state_of(&f), State::StepDiscarded);
    f.ok(unsafe { fmi3SetFMUState(f.c, st) });
    assert_eq!(state_of(&f), State::StepMode);
    f.ok(f.step(0.0, 1e-3));
    f.ok(unsafe { fmi3FreeFMUState(f.c, &mut st) });
    assert!(st.is_null(), "fmi3FreeFMUState sets the pointer to NULL");
}

#[test]
fn instantiate_rejections() {
    let tok = CString::new(token()).unwrap();
    let name = c"toy";
    let inst = |name: *const i8,
                tok: *const i8,
                ev: u8,
                nreq: usize,
                rec: &Recorder,
                log: fmi3LogMessageCallback| unsafe {
        let req = [0u32; 2];
        fmi3InstantiateCoSimulation(
            name,
            tok,
            ptr::null(),
            0,
            0,
            ev,
            0,
            req.as_ptr(),
            nreq,
            rec.env(),
            log,
            None,
        )
    };
    type Make<'a> = Box<dyn Fn(&Recorder) -> fmi3Instance + 'a>;
    let cases: &[(&str, Make)] = &[
        (
            "instanceName is NULL",
            Box::new(|r| inst(ptr::null(), tok.as_ptr(), 0, 0, r, Some(record))),
        ),
        (
            "instantiationToken is NULL",
            Box::new(|r| inst(name.as_ptr(), ptr::null(), 0, 0, r, Some(record))),
        ),
        (
            "does not match this FMU's token",
            Box::new(|r| inst(name.as_ptr(), c"{0}".as_ptr(), 0, 0, r, Some(record))),
        ),
        (
            "eventModeUsed = true",
            Box::new(|r| inst(name.as_ptr(), tok.as_ptr(), 1, 0, r, Some(record))),
        ),
        (
            "2 required intermediate variables",
            Box::new(|r| inst(name.as_ptr(), tok.as_ptr(), 0, 2, r, Some(record))),
        ),
        (
            "refused by the toy",
            Box::new(|r| inst(c"refuse".as_ptr(), tok.as_ptr(), 0, 0, r, Some(record))),
        ),
        (
            "instanceName is not valid UTF-8",
            Box::new(|r| inst(c"\xff".as_ptr(), tok.as_ptr(), 0, 0, r, Some(record))),
        ),
    ];
    for (why, make) in cases {
        let rec = Recorder::default();
        let c = make(&rec);
        assert!(c.is_null(), "{why}: instantiated anyway");
        let msgs = rec.all();
        assert!(
            msgs.iter().any(|m| m.status == fmi3Error
                && m.text.starts_with("fmi3InstantiateCoSimulation: ")
                && m.text.contains(why)),
            "{why}: {msgs:?}"
        );
    }
    // The FMI 2.0 GUID of the same model is recognised and named.
    let guid = CString::new(fmi2::xml::guid::<Toy>(
        &fmi2::default_model::<Toy>().unwrap(),
    ))
    .unwrap();
    let rec = Recorder::default();
    assert!(inst(name.as_ptr(), guid.as_ptr(), 0, 0, &rec, Some(record)).is_null());
    assert!(
        rec.has(&["GUID of the FMI 2.0 package"]),
        "{:?}",
        rec.texts()
    );
    // No logger: refused (and nothing to log through).
    let rec = Recorder::default();
    assert!(inst(name.as_ptr(), tok.as_ptr(), 0, 0, &rec, None).is_null());
    // Model Exchange and Scheduled Execution are not offered.
    let rec = Recorder::default();
    let c = unsafe {
        fmi3InstantiateModelExchange(
            name.as_ptr(),
            tok.as_ptr(),
            ptr::null(),
            0,
            0,
            rec.env(),
            Some(record),
        )
    };
    assert!(c.is_null() && rec.has(&["fmi3InstantiateModelExchange", "Co-Simulation FMU only"]));
    let rec = Recorder::default();
    let c = unsafe {
        fmi3InstantiateScheduledExecution(
            name.as_ptr(),
            tok.as_ptr(),
            ptr::null(),
            0,
            0,
            rec.env(),
            Some(record),
            None,
            None,
            None,
        )
    };
    assert!(
        c.is_null()
            && rec.has(&[
                "fmi3InstantiateScheduledExecution",
                "Co-Simulation FMU only"
            ])
    );
    // A native resource path (FMI 3.0) and a file: URI (FMI 2.0 habit) both reach the model.
    for (given, seen) in [
        ("/tmp/res/", "/tmp/res/"),
        ("file:///tmp/res%20x/", "/tmp/res x/"),
    ] {
        let f = Harness::new(&API, "toy", &token(), Some(given));
        f.init();
        let mut s: fmi3String = ptr::null();
        f.ok(unsafe { fmi3GetString(f.c, &LABEL, 1, &mut s, 1) });
        assert_eq!(unsafe { CStr::from_ptr(s) }.to_str().unwrap(), seen);
    }
}

#[test]
fn value_reference_and_array_errors() {
    let f = ready();
    let mut v = [0.0f64; 2];
    f.err(
        unsafe { fmi3GetFloat64(f.c, &99, 1, v.as_mut_ptr(), 1) },
        &["fmi3GetFloat64: unknown value reference 99"],
    );
    let f = ready();
    f.err(
        unsafe { fmi3GetFloat64(f.c, &COUNT, 1, v.as_mut_ptr(), 1) },
        &["value reference 9 is the Int32 variable 'count', not a Float64"],
    );
    let f = ready();
    f.err(
        unsafe { fmi3GetFloat64(f.c, [X, U].as_ptr(), 2, v.as_mut_ptr(), 1) },
        &["nValues = 1 but nValueReferences = 2"],
    );
    let f = ready();
    f.err(
        unsafe { fmi3GetFloat64(f.c, ptr::null(), 1, v.as_mut_ptr(), 1) },
        &["valueReferences[] is NULL but its length is 1"],
    );
    let f = ready();
    f.err(
        unsafe { fmi3SetFloat64(f.c, &U, 1, ptr::null(), 1) },
        &["values[] is NULL"],
    );
    let f = ready();
    let mut g = 0f32;
    f.err(
        unsafe { fmi3GetFloat32(f.c, &X, 1, &mut g, 1) },
        &["fmi3GetFloat32: value reference 8 is the Float64 variable 'x', not a Float32"],
    );
    let f = ready();
    let mut i8v = 0i8;
    f.err(
        unsafe { fmi3GetInt8(f.c, &77, 1, &mut i8v, 1) },
        &["unknown value reference 77"],
    );
    // An empty call of a type without variables is fine.
    let f = ready();
    f.ok(unsafe { fmi3GetUInt64(f.c, ptr::null(), 0, ptr::null_mut(), 0) });
    // A rejected batch writes nothing.
    let f = ready();
    let mut out = [-1.0f64, -1.0];
    assert_eq!(
        unsafe { fmi3GetFloat64(f.c, [X, 99].as_ptr(), 2, out.as_mut_ptr(), 2) },
        fmi3Error
    );
    assert_eq!(out, [-1.0, -1.0]);
    // Strings and booleans.
    let f = new();
    f.ok(unsafe { fmi3SetString(f.c, &LABEL, 1, &c"hello".as_ptr(), 1) });
    f.err(
        unsafe { fmi3SetString(f.c, &LABEL, 1, &ptr::null(), 1) },
        &["values[0] is NULL"],
    );
    let f = new();
    f.ok(unsafe { fmi3SetBoolean(f.c, &ENABLE, 1, &2u8, 1) });
    f.init();
    f.ok(f.set_float64(U, 1.0));
    f.ok(f.step(0.0, 0.01));
    assert!(f.float64(X) > 0.0, "any non-zero byte is true");
    // NULL and foreign instance pointers are refused without being read.
    assert_eq!(unsafe { fmi3Terminate(ptr::null_mut()) }, fmi3Error);
    let mut junk = [0u64; 16];
    assert_eq!(
        unsafe { fmi3Terminate(junk.as_mut_ptr() as fmi3Instance) },
        fmi3Error
    );
}

#[test]
fn set_rules() {
    let f = new();
    f.ok(f.set_float64(OFFSET, 0.5)); // fixed parameter, before initialization
    f.ok(f.set_float64(GAIN, 3.0));
    f.err(
        unsafe { fmi3SetFloat64(f.c, &X, 1, &1.0, 1) },
        &["variable 'x' (valueReference 8)", "cannot be set"],
    );
    let f = ready();
    f.err(
        f.set_float64(OFFSET, 0.5),
        &["variable 'offset'", "cannot be set after initialization"],
    );
    let f = ready();
    f.err(
        f.set_float64(GAIN, 101.0),
        &["gain = 101 1/s is above its maximum 100 1/s"],
    );
    let f = ready();
    f.err(
        f.set_float64(GAIN, f64::NAN),
        &["gain = NaN is not a valid parameter value"],
    );
    let f = ready();
    f.err(
        unsafe { fmi3SetInt32(f.c, &MODE, 1, &4, 1) },
        &["mode = 4 is above its maximum 3"],
    );
    // A tunable value the model refuses while stepping keeps the old one.
    let f = ready();
    f.err(
        f.set_float64(GAIN, 60.0),
        &["gain (60 1/s) must not exceed 50 1/s while stepping"],
    );
    unsafe { fmi3Reset(f.c) };
    f.init();
    f.ok(f.set_float64(GAIN, 40.0));
    assert_eq!(f.float64(GAIN), 40.0);
    // A rejected batch changes nothing.
    let f = ready();
    assert_eq!(
        unsafe { fmi3SetFloat64(f.c, [U, X].as_ptr(), 2, [5.0, 1.0].as_ptr(), 2) },
        fmi3Error
    );
    unsafe { fmi3Reset(f.c) };
    f.init();
    assert_eq!(f.float64(U), 0.0);
    // The independent variable is read, never set.
    let f = ready();
    f.err(f.set_float64(TIME, 1.0), &["independent variable 'time'"]);
}

#[test]
fn do_step_argument_errors() {
    for (t, h, parts) in [
        (
            0.0,
            0.0,
            &["communicationStepSize = 0 s must be a positive finite number"][..],
        ),
        (0.0, -1e-3, &["communicationStepSize = -0.001 s"][..]),
        (0.0, f64::NAN, &["communicationStepSize = NaN s"][..]),
        (
            0.5,
            1e-3,
            &["currentCommunicationPoint = 0.5 s does not match the FMU's time 0 s"][..],
        ),
    ] {
        let f = ready();
        f.err(f.step(t, h), parts);
    }
    let f = new();
    f.ok(unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 0.0, 1, 0.01) });
    f.ok(unsafe { fmi3ExitInitializationMode(f.c) });
    f.ok(f.step(0.0, 0.01));
    f.err(f.step(0.01, 1e-3), &["past stopTime = 0.01 s"]);
    let f = new();
    f.err(
        unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 1.0, 1, 0.5) },
        &["stopTime = 0.5 s is before startTime = 1 s"],
    );
    let f = ready();
    let mut b = 0u8;
    let mut t = 0.0;
    f.err(
        unsafe { fmi3DoStep(f.c, 0.0, 1e-3, 1, ptr::null_mut(), &mut b, &mut b, &mut t) },
        &["eventHandlingNeeded (fmi3Boolean*) is NULL"],
    );
    // A start time other than 0 counts from there.
    let f = new();
    f.ok(unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 2.0, 0, 0.0) });
    f.ok(unsafe { fmi3ExitInitializationMode(f.c) });
    assert_eq!(f.step_at(2.0, 0.5), (fmi3OK, 2.5));
}

#[test]
fn ten_thousand_steps_of_0_3_ms_end_at_3_s() {
    let f = ready();
    f.ok(f.set_float64(U, 1.0));
    let mut t = 0.0;
    for _ in 0..10_000 {
        let (s, last) = f.step_at(t, 0.3e-3);
        f.ok(s);
        t = last;
    }
    assert!((f.float64(TIME) - 3.0).abs() <= 4.5e-16);
    assert_eq!(
        f.int32(COUNT),
        3000,
        "whole internal periods from the absolute time"
    );
}

fn outputs(f: &Harness) -> [u64; 3] {
    [
        f.float64(X).to_bits(),
        f.int32(COUNT) as u64,
        f.float64(TIME).to_bits(),
    ]
}

fn run(f: &Harness, t0: f64, n: usize) -> Vec<[u64; 3]> {
    let mut t = t0;
    (0..n)
        .map(|k| {
            f.ok(f.set_float64(U, (k as f64 * 0.37).sin()));
            let h = [0.4e-3, 1e-3, 2.7e-3][k % 3];
            f.ok(f.step(t, h));
            t += h;
            outputs(f)
        })
        .collect()
}

fn serialize(f: &Harness, st: fmi3FMUState) -> Vec<u8> {
    let mut n = 0;
    f.ok(unsafe { fmi3SerializedFMUStateSize(f.c, st, &mut n) });
    let mut blob = vec![0u8; n];
    f.ok(unsafe { fmi3SerializeFMUState(f.c, st, blob.as_mut_ptr(), n) });
    blob
}

#[test]
fn fmu_state_round_trip_is_bit_identical() {
    let f = ready();
    run(&f, 0.0, 50);
    let t_mid = f.float64(TIME);
    let mut st = ptr::null_mut();
    f.ok(unsafe { fmi3GetFMUState(f.c, &mut st) });
    let blob = serialize(&f, st);
    let first = run(&f, t_mid, 80);
    // In place, from the live state.
    f.ok(unsafe { fmi3SetFMUState(f.c, st) });
    assert_eq!(run(&f, t_mid, 80), first);
    // In another instance, from the bytes.
    let g = ready();
    let mut st2 = ptr::null_mut();
    g.ok(unsafe { fmi3DeserializeFMUState(g.c, blob.as_ptr(), blob.len(), &mut st2) });
    g.ok(unsafe { fmi3SetFMUState(g.c, st2) });
    assert_eq!(run(&g, t_mid, 80), first);
    // Overwriting an existing state reuses the pointer.
    let before = st;
    f.ok(unsafe { fmi3GetFMUState(f.c, &mut st) });
    assert_eq!(st, before);
    f.ok(unsafe { fmi3FreeFMUState(f.c, &mut st) });
    // The FMI 2.0 face of the same model gives the same numbers.
    let rec2 = conformance::fmi2::Recorder::default();
    let cb = rec2.callbacks();
    let guid = CString::new(fmi2::xml::guid::<Toy>(
        &fmi2::default_model::<Toy>().unwrap(),
    ))
    .unwrap();
    unsafe {
        let c2 = fmi2Instantiate(c"two".as_ptr(), 1, guid.as_ptr(), ptr::null(), &cb, 0, 0);
        assert!(!c2.is_null());
        assert_eq!(fmi2SetupExperiment(c2, 0, 0.0, 0.0, 0, 0.0) as i32, 0);
        assert_eq!(fmi2EnterInitializationMode(c2) as i32, 0);
        assert_eq!(fmi2ExitInitializationMode(c2) as i32, 0);
        let h = ready();
        let mut t = 0.0;
        for k in 0..200 {
            let u = (k as f64 * 0.37).sin();
            let hh = [0.4e-3, 1e-3, 2.7e-3][k % 3];
            assert_eq!(fmi2SetReal(c2, &U, 1, &u) as i32, 0);
            assert_eq!(fmi2DoStep(c2, t, hh, 1) as i32, 0);
            h.ok(h.set_float64(U, u));
            h.ok(h.step(t, hh));
            t += hh;
            let mut x2 = 0.0;
            assert_eq!(fmi2GetReal(c2, &X, 1, &mut x2) as i32, 0);
            assert_eq!(x2.to_bits(), h.float64(X).to_bits(), "step {k}");
        }
        // An FMI 2.0 blob is refused by the FMI 3.0 face, and the other way round.
        let mut s2 = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c2, &mut s2) as i32, 0);
        let mut n = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c2, s2, &mut n) as i32, 0);
        let mut blob2 = vec![0i8; n];
        assert_eq!(
            fmi2SerializeFMUstate(c2, s2, blob2.as_mut_ptr(), n) as i32,
            0
        );
        let mut st3 = ptr::null_mut();
        h.err(
            fmi3DeserializeFMUState(h.c, blob2.as_ptr() as *const u8, n, &mut st3),
            &["fmi3DeserializeFMUState: serialized state belongs to another FMU"],
        );
        let mut s2b = ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c2, blob.as_ptr() as *const i8, blob.len(), &mut s2b) as i32,
            3,
            "an FMI 3.0 blob must be refused by the FMI 2.0 face"
        );
        assert!(rec2.has(&["belongs to another FMU"]));
        fmi2FreeInstance(c2);
    }
}

#[test]
fn fmu_state_restores_the_state_machine_too() {
    let f = ready();
    let mut st = ptr::null_mut();
    f.ok(unsafe { fmi3GetFMUState(f.c, &mut st) });
    f.ok(unsafe { fmi3Terminate(f.c) });
    f.ok(unsafe { fmi3SetFMUState(f.c, st) });
    assert_eq!(state_of(&f), State::StepMode);
    f.ok(f.step(0.0, 1e-3));
    // And from Error, as FMI 3.0 §2.2.3 allows.
    f.err(
        unsafe { fmi3EnterInitializationMode(f.c, 0, 0.0, 0.0, 0, 0.0) },
        &["illegal call sequence (state Step Mode)"],
    );
    assert_eq!(state_of(&f), State::Error);
    f.ok(unsafe { fmi3SetFMUState(f.c, st) });
    assert_eq!(state_of(&f), State::StepMode);
}

#[test]
fn bad_blobs_and_bad_state_pointers_are_refused_with_a_message() {
    let f = ready();
    let mut st = ptr::null_mut();
    f.ok(unsafe { fmi3GetFMUState(f.c, &mut st) });
    let blob = serialize(&f, st);
    let try_blob = |b: &[u8], parts: &[&str]| {
        let g = ready();
        let mut out = ptr::null_mut();
        g.err(
            unsafe { fmi3DeserializeFMUState(g.c, b.as_ptr(), b.len(), &mut out) },
            parts,
        );
        assert!(out.is_null(), "no state on failure");
    };
    try_blob(&blob[..10], &["truncated"]);
    try_blob(&blob[..blob.len() - 1], &["truncated or padded"]);
    let mut bad = blob.clone();
    bad[0] = b'X';
    try_blob(&bad, &["magic bytes"]);
    let mut bad = blob.clone();
    bad[8] = 9;
    try_blob(&bad, &["format version 9"]);
    let mut bad = blob.clone();
    bad[40] ^= 0x20;
    try_blob(&bad, &["CRC-32"]);
    // A well-formed envelope of another model, and one with a payload that
    // is not a Toy state.
    let other = fmi2::serialize::encode(
        &uuid_of("{00000000-0000-5000-8000-000000000000}"),
        &blob[34..blob.len() - 4],
    );
    try_blob(&other, &["belongs to another FMU"]);
    let tok = fmi3::token_uuid::<Toy>(&fmi2::default_model::<Toy>().unwrap());
    try_blob(
        &fmi2::serialize::encode(&tok, &[0xff; 3]),
        &["does not decode as a Toy state"],
    );
    let mut long = blob[34..blob.len() - 4].to_vec();
    long.push(0);
    try_blob(
        &fmi2::serialize::encode(&tok, &long),
        &["1 unread payload bytes"],
    );
    // A buffer of the wrong size.
    let mut small = vec![0u8; blob.len() - 1];
    f.err(
        unsafe { fmi3SerializeFMUState(f.c, st, small.as_mut_ptr(), small.len()) },
        &["this state takes"],
    );
    // Pointers: of another instance, freed, twice freed, NULL.
    let f = ready();
    let g = ready();
    let mut sg = ptr::null_mut();
    g.ok(unsafe { fmi3GetFMUState(g.c, &mut sg) });
    f.err(
        unsafe { fmi3SetFMUState(f.c, sg) },
        &["is not a live state of this instance"],
    );
    let f = ready();
    let mut s = ptr::null_mut();
    f.ok(unsafe { fmi3GetFMUState(f.c, &mut s) });
    let dangling = s;
    f.ok(unsafe { fmi3FreeFMUState(f.c, &mut s) });
    f.err(
        unsafe { fmi3SetFMUState(f.c, dangling) },
        &["already freed"],
    );
    let f = ready();
    let mut d = dangling;
    f.err(
        unsafe { fmi3FreeFMUState(f.c, &mut d) },
        &["not a live state"],
    );
    let f = ready();
    f.err(
        unsafe { fmi3SetFMUState(f.c, ptr::null_mut()) },
        &["FMUState is NULL"],
    );
    let f = ready();
    f.ok(unsafe { fmi3FreeFMUState(f.c, ptr::null_mut()) });
    let mut null_state: fmi3FMUState = ptr::null_mut();
    f.ok(unsafe { fmi3FreeFMUState(f.c, &mut null_state) });
}

fn uuid_of(s: &str) -> uuid::Uuid {
    uuid::Uuid::parse_str(s.trim_matches(|c| c == '{' || c == '}')).unwrap()
}

#[test]
fn a_panic_becomes_fatal_and_a_log_line() {
    let f = ready();
    f.ok(f.set_bool(PANIC, true));
    assert_eq!(f.step(0.0, 1e-3), fmi3Fatal);
    let last = f.rec.all().into_iter().last().unwrap();
    assert_eq!(
        (last.status, last.category.as_str()),
        (fmi3Fatal, "logStatusFatal")
    );
    assert!(
        last.text
            .contains("fmi3DoStep: the model panicked: toy panic on demand"),
        "{}",
        last.text
    );
    assert_eq!(state_of(&f), State::Fatal);
    f.err(
        unsafe { fmi3Reset(f.c) },
        &["illegal call sequence (state Fatal)"],
    );
}

#[test]
fn logging_rules() {
    // Off: no events, but errors are always logged.
    let f = ready();
    f.ok(f.set_float64(U, 1.0));
    f.ok(f.step(0.0, 0.2));
    assert!(!f.rec.has(&["100% of the first 100 ticks"]));
    // On for the category: the event arrives, as an fmi3OK message under logEvents.
    let f = Harness::try_new(&API, "toy", &token(), None, true);
    f.init();
    f.ok(f.step(0.0, 0.2));
    let ev = f
        .rec
        .all()
        .into_iter()
        .find(|m| m.text.contains("100% of the first 100 ticks"))
        .expect("event logged");
    assert_eq!((ev.status, ev.category.as_str()), (fmi3OK, "logEvents"));
    assert_eq!(
        ev.env, &*f.rec as *const Recorder as usize,
        "the instance environment is passed back"
    );
    // fmi3SetDebugLogging with a category list, and an unknown category.
    let f = ready();
    f.ok(unsafe { fmi3SetDebugLogging(f.c, 1, 1, &c"logToy".as_ptr()) });
    f.ok(f.step(0.0, 0.2));
    assert!(
        !f.rec.has(&["100%"]),
        "logEvents is not among the enabled categories"
    );
    f.err(
        unsafe { fmi3SetDebugLogging(f.c, 1, 1, &c"logBogus".as_ptr()) },
        &["unknown log category 'logBogus'"],
    );
    // Warnings are returned and logged.
    let f = ready();
    f.ok(f.set_float64(GAIN, 50.0));
    f.ok(f.set_float64(U, 1e9));
    assert_eq!(f.step(0.0, 0.1), fmi3Warning);
    let w = f.rec.all().into_iter().last().unwrap();
    assert_eq!(
        (w.status, w.category.as_str(), w.text.as_str()),
        (fmi3Warning, "logStatusWarning", "x is very large")
    );
}

#[test]
fn reset_returns_to_start_values() {
    let f = new();
    f.ok(f.set_float64(OFFSET, 1.5));
    f.init();
    f.ok(f.set_float64(U, 1.0));
    f.ok(f.step(0.0, 0.1));
    f.ok(unsafe { fmi3Reset(f.c) });
    f.init();
    assert_eq!(
        (
            f.float64(OFFSET),
            f.float64(X),
            f.int32(COUNT),
            f.float64(TIME)
        ),
        (0.0, 0.0, 0, 0.0)
    );
}

#[test]
fn unsupported_functions_say_why() {
    for (call, parts) in [
        (
            Box::new(|c| unsafe { fmi3EnterEventMode(c) })
                as Box<dyn Fn(fmi3Instance) -> fmi3Status>,
            "no Event Mode",
        ),
        (
            Box::new(|c| unsafe { fmi3EnterConfigurationMode(c) }),
            "no structural parameters",
        ),
        (
            Box::new(|c| unsafe { fmi3GetNumberOfVariableDependencies(c, X, &mut 0) }),
            "providesPerElementDependencies",
        ),
        (
            Box::new(|c| unsafe {
                fmi3GetDirectionalDerivative(c, &X, 1, &U, 1, &1.0, 1, &mut 0.0, 1)
            }),
            "providesDirectionalDerivatives",
        ),
        (
            Box::new(|c| unsafe { fmi3GetOutputDerivatives(c, &X, 1, &1, &mut 0.0, 1) }),
            "maxOutputDerivativeOrder",
        ),
        (
            Box::new(|c| unsafe { fmi3EvaluateDiscreteStates(c) }),
            "providesEvaluateDiscreteStates",
        ),
        (
            Box::new(|c| unsafe { fmi3SetTime(c, 1.0) }),
            "fmi3SetTime: not a Co-Simulation function",
        ),
        (
            Box::new(|c| unsafe { fmi3GetNumberOfContinuousStates(c, &mut 0) }),
            "implements Co-Simulation only",
        ),
        (
            Box::new(|c| unsafe { fmi3ActivateModelPartition(c, 0, 0.0) }),
            "implements Co-Simulation only",
        ),
    ] {
        let f = ready();
        f.err(call(f.c), &[parts]);
    }
}

#[test]
fn model_description() {
    let xml = fmi3::xml::model_description::<Toy>().unwrap();
    for part in [
        r#"fmiVersion="3.0""#,
        &format!(r#"instantiationToken="{}""#, token()),
        r#"<Float64 name="time" valueReference="11" description="Simulation time" causality="independent" variability="continuous" unit="s"/>"#,
        r#"<Float64 name="gain" valueReference="3" causality="parameter" variability="tunable" unit="1/s" min="0" max="100" start="2"/>"#,
        r#"<Int32 name="mode" valueReference="5" causality="parameter" variability="tunable" min="0" max="3" start="0"/>"#,
        r#"<Boolean name="enable" valueReference="1" causality="input" variability="discrete" start="true"/>"#,
        r#"<Start value="start"/>"#,
        r#"description="integral &lt;of&gt; u &amp; more""#,
        r#"<Output valueReference="8" dependencies=""/>"#,
        r#"<InitialUnknown valueReference="8"/>"#,
        r#"hasEventMode="false""#,
        r#"canHandleVariableCommunicationStepSize="true""#,
        r#"providesIntermediateUpdate="false""#,
        r#"description="Messages of calls that return fmi3Error (always logged)""#,
    ] {
        assert!(xml.contains(part), "missing {part}\n{xml}");
    }
    assert!(!xml.contains("ScalarVariable") && !xml.contains("guid="));
    assert_ne!(
        token(),
        fmi2::xml::guid::<Toy>(&fmi2::default_model::<Toy>().unwrap())
    );
}

/// A table that already has a `time` cannot get the FMI 3.0 one as well.
#[derive(Clone, Serialize, Deserialize)]
struct Clash {
    t: f64,
}
static CLASH_VARS: [Variable<Clash>; 1] = [Variable::real_output("time", 0, |m| m.t)];
impl Model for Clash {
    const INFO: ModelInfo = ModelInfo {
        model_name: "Clash",
        model_identifier: "clash",
        ..Toy::INFO
    };
    fn variables() -> &'static [Variable<Self>] {
        &CLASH_VARS
    }
    fn instantiate(_: &InstantiateContext) -> Result<Self, String> {
        Ok(Clash { t: 0.0 })
    }
    fn exit_initialization(&mut self, _: f64, _: &Log) -> Fmi2Result<()> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64, _: &Log) -> Fmi2Result<()> {
        Ok(())
    }
}

#[test]
fn a_variable_named_time_is_refused() {
    let e = fmi3::xml::model_description::<Clash>().unwrap_err();
    assert!(
        e.contains("variable 'time' (valueReference 0) clashes"),
        "{e}"
    );
}

#[test]
fn instances_are_independent() {
    let a = ready();
    let b = ready();
    a.ok(a.set_float64(U, 1.0));
    a.ok(a.step(0.0, 0.1));
    b.ok(b.step(0.0, 0.1));
    assert!(a.float64(X) > 0.0);
    assert_eq!(b.float64(X), 0.0);
}
