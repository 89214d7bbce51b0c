//! Drives a toy model through the exported C functions, as an importer
//! would: every error path, the state machine, FMU states, timing, several
//! instances, and panic containment.
#![allow(non_upper_case_globals)]

use conformance::fmi2::{Api, Harness, Recorder};
use fmi2::clock::TickClock;
use fmi2::types::*;
use fmi2::variables::units;
use fmi2::{
    DefaultExperiment, Fmi2Error, Fmi2Result, InstantiateContext, Log, Model, ModelInfo,
    Variability, Variable,
};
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
    V::bool_input("panic_now", 2, |m| m.panic_now, |m, v| m.panic_now = v)
        .describe("panic in the next step"),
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
        description: "An integrator for testing the FMI layer",
        documentation: "Integrates gain*u.\n\nSecond paragraph.",
        references: &["Nobody, A toy (2024)."],
        author: "tests",
        version: "1",
        generation_tool: "fmi2 tests",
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
        Ok(Toy {
            u: 0.0,
            enable: true,
            panic_now: false,
            gain: 2.0,
            offset: 0.0,
            mode: 0,
            label: "start".into(),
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

/// A second model, to make states and blobs of another FMU.
#[derive(Clone, Serialize, Deserialize)]
struct Other {
    y: f64,
}
static OTHER_VARS: [Variable<Other>; 1] = [Variable::real_output("y", 0, |m| m.y)];
impl Model for Other {
    const INFO: ModelInfo = ModelInfo {
        model_name: "Other",
        model_identifier: "other",
        ..Toy::INFO
    };
    fn variables() -> &'static [Variable<Self>] {
        &OTHER_VARS
    }
    fn instantiate(_: &InstantiateContext) -> Result<Self, String> {
        Ok(Other { y: 1.0 })
    }
    fn exit_initialization(&mut self, _: f64, _: &Log) -> Fmi2Result<()> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64, _: &Log) -> Fmi2Result<()> {
        Ok(())
    }
}

fmi2::export_fmu!(Toy);

use fmi2Status::*;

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

fn toy_guid() -> String {
    fmi2::xml::guid::<Toy>(&fmi2::default_model::<Toy>().unwrap())
}

static API: Api = conformance::fmi2_api!();

// The generic conformance suite, with the toy's ways into StepFailed (mode 3
// discards every step) and Fatal (a panic on demand).
conformance::fmi2_conformance!(
    Toy,
    step_failed = discard_next_step,
    fatal = panic_in_next_step
);

fn discard_next_step(f: &Harness) {
    f.ok(f.set_int(MODE, 3));
    assert_eq!(f.step(0.0, 1e-3), fmi2Discard);
}

fn panic_in_next_step(f: &Harness) {
    f.ok(f.set_bool(PANIC, true));
    assert_eq!(f.step(0.0, 1e-3), fmi2Fatal);
}

/// One toy instance (the shared [`Harness`] with this FMU's defaults).
struct Fmu(Harness);

impl std::ops::Deref for Fmu {
    type Target = Harness;
    fn deref(&self) -> &Harness {
        &self.0
    }
}

impl Fmu {
    fn try_new(name: &str, guid: &str, logging_on: bool) -> Self {
        Fmu(Harness::try_new(&API, name, guid, None, logging_on))
    }
    fn new() -> Self {
        Fmu(Harness::new(&API, "toy1", &toy_guid(), None))
    }
    /// Instantiated, initialised, ready to step at t = 0.
    fn ready() -> Self {
        let f = Self::new();
        f.init();
        f
    }
}

#[test]
fn version_and_platform() {
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(),
            "default"
        );
    }
}

#[test]
fn integrates_at_the_internal_period() {
    let f = Fmu::ready();
    f.ok(f.set_real(U, 1.5));
    // 10 ms at dt = 1 ms: 10 ticks of 2 * 1.5 * 1e-3.
    f.ok(f.step(0.0, 0.01));
    assert_eq!(f.int(COUNT), 10);
    assert!((f.real(X) - 0.03).abs() < 1e-15, "{}", f.real(X));
    assert!(f.boolean(POSITIVE));
}

#[test]
fn instantiate_rejections() {
    let rec = Recorder::default();
    let cb = rec.callbacks();
    let guid = CString::new(toy_guid()).unwrap();
    let name = c"i";
    unsafe {
        // NULL callbacks and NULL logger: nothing to log through, NULL returned.
        assert!(fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            ptr::null(),
            0,
            0
        )
        .is_null());
        let mut no_logger = cb;
        no_logger.logger = None;
        assert!(fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &no_logger,
            0,
            0
        )
        .is_null());

        let wrong = c"{00000000-0000-0000-0000-000000000000}";
        assert!(fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            wrong.as_ptr(),
            ptr::null(),
            &cb,
            0,
            0
        )
        .is_null());
        assert!(
            rec.has(&[
                "fmi2Instantiate",
                "{00000000-0000-0000-0000-000000000000}",
                &toy_guid()
            ]),
            "{:?}",
            rec.texts()
        );

        assert!(fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            ptr::null(),
            ptr::null(),
            &cb,
            0,
            0
        )
        .is_null());
        assert!(rec.has(&["fmuGUID is NULL"]));

        assert!(fmi2Instantiate(
            name.as_ptr(),
            fmi2ModelExchange,
            guid.as_ptr(),
            ptr::null(),
            &cb,
            0,
            0
        )
        .is_null());
        assert!(rec.has(&["fmuType 0 (ModelExchange) is not supported"]));

        assert!(fmi2Instantiate(
            ptr::null(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &cb,
            0,
            0
        )
        .is_null());
        assert!(rec.has(&["instanceName is NULL"]));

        assert!(fmi2Instantiate(
            c"refuse".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &cb,
            0,
            0
        )
        .is_null());
        assert!(rec.has(&["refused by the toy"]));

        // Every one of these was logged as an error, always through "%s".
        let msgs = rec.all();
        assert_eq!(msgs.len(), 5);
        assert!(msgs
            .iter()
            .all(|m| m.status == fmi2Error as i32 && m.format == "%s"));
    }
}

#[test]
fn illegal_call_sequences() {
    let f = Fmu::new();
    f.err(
        f.step(0.0, 0.1),
        &["fmi2DoStep: illegal call sequence (state Instantiated)"],
    );
    // After an error the instance is in Error: doStep stays illegal, reset recovers.
    f.err(
        f.step(0.0, 0.1),
        &["fmi2DoStep: illegal call sequence (state Error)"],
    );
    f.ok(unsafe { fmi2Reset(f.c) });
    f.err(
        unsafe { fmi2ExitInitializationMode(f.c) },
        &["fmi2ExitInitializationMode: illegal call sequence (state Instantiated)"],
    );
    f.ok(unsafe { fmi2Reset(f.c) });
    f.err(
        unsafe { fmi2Terminate(f.c) },
        &["fmi2Terminate: illegal call sequence (state Instantiated)"],
    );
    f.ok(unsafe { fmi2Reset(f.c) });
    // GetReal is not allowed before initialization mode.
    let mut v = 0.0;
    f.err(
        unsafe { fmi2GetReal(f.c, &X, 1, &mut v) },
        &["fmi2GetReal: illegal call sequence (state Instantiated)"],
    );

    let f = Fmu::ready();
    f.err(
        unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) },
        &["fmi2SetupExperiment: illegal call sequence (state StepComplete)"],
    );
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2EnterInitializationMode(f.c) },
        &["illegal call sequence (state StepComplete)"],
    );

    let f = Fmu::ready();
    f.ok(unsafe { fmi2Terminate(f.c) });
    f.err(
        f.step(0.0, 0.1),
        &["fmi2DoStep: illegal call sequence (state Terminated)"],
    );
    let f = Fmu::ready();
    f.ok(unsafe { fmi2Terminate(f.c) });
    f.err(
        f.set_real(U, 1.0),
        &["fmi2SetReal: illegal call sequence (state Terminated)"],
    );
    // Values stay readable after terminate.
    let f = Fmu::ready();
    f.ok(unsafe { fmi2Terminate(f.c) });
    assert_eq!(f.int(COUNT), 0);

    // A NULL or foreign component is refused without touching memory behind NULL.
    assert_eq!(
        unsafe { fmi2DoStep(ptr::null_mut(), 0.0, 0.1, 0) },
        fmi2Error
    );
}

#[test]
fn value_reference_and_array_errors() {
    let f = Fmu::ready();
    let mut v = 0.0;
    f.err(
        unsafe { fmi2GetReal(f.c, &999, 1, &mut v) },
        &["fmi2GetReal", "unknown value reference 999"],
    );
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2GetReal(f.c, &COUNT, 1, &mut v) },
        &["value reference 9 is the Integer variable 'count', not a Real"],
    );
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2GetReal(f.c, ptr::null(), 2, &mut v) },
        &["vr[] is NULL but nvr = 2"],
    );
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2GetReal(f.c, &X, 1, ptr::null_mut()) },
        &["value[] is NULL but nvr = 1"],
    );
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2SetReal(f.c, &U, 1, ptr::null()) },
        &["fmi2SetReal", "value[] is NULL"],
    );
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2GetBoolean(f.c, ptr::null(), 1, ptr::null_mut()) },
        &["fmi2GetBoolean", "NULL"],
    );
    let f = Fmu::ready();
    let mut s: fmi2String = ptr::null();
    f.err(
        unsafe { fmi2GetString(f.c, ptr::null(), 1, &mut s) },
        &["fmi2GetString", "vr[] is NULL"],
    );
    // NULL arrays with nvr = 0 are fine.
    let f = Fmu::ready();
    f.ok(unsafe { fmi2GetReal(f.c, ptr::null(), 0, ptr::null_mut()) });
    f.ok(unsafe { fmi2SetInteger(f.c, ptr::null(), 0, ptr::null()) });
}

#[test]
fn set_rules() {
    // Outputs can never be set.
    let f = Fmu::new();
    f.err(
        f.set_real(X, 1.0),
        &["fmi2SetReal", "'x'", "causality output", "cannot be set"],
    );

    // A fixed parameter can be set before initialization, not after.
    let f = Fmu::new();
    f.ok(f.set_real(OFFSET, 0.25));
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.ok(f.set_real(OFFSET, 0.5));
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    assert_eq!(
        f.real(X),
        0.5,
        "offset set in initialization mode must be used"
    );
    f.err(
        f.set_real(OFFSET, 1.0),
        &[
            "'offset'",
            "fixed parameter",
            "cannot be set after initialization",
        ],
    );

    // Range: below min, above max, NaN parameter — the message names the value.
    let f = Fmu::new();
    f.err(
        f.set_real(GAIN, -1.0),
        &["gain = -1 1/s is below its minimum 0 1/s"],
    );
    let f = Fmu::new();
    f.err(
        f.set_real(GAIN, 101.0),
        &["gain = 101 1/s is above its maximum 100 1/s"],
    );
    let f = Fmu::new();
    f.err(f.set_real(GAIN, f64::NAN), &["gain = NaN"]);
    let f = Fmu::new();
    f.err(
        unsafe { fmi2SetInteger(f.c, &MODE, 1, &7) },
        &["mode = 7 is above its maximum 3"],
    );

    // A rejected batch changes nothing, even the valid values in it.
    let f = Fmu::new();
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    let vrs = [U, GAIN];
    f.err(
        unsafe { fmi2SetReal(f.c, vrs.as_ptr(), 2, [7.0, -3.0].as_ptr()) },
        &["gain = -3"],
    );
    assert_eq!(f.real(U), 0.0);
    assert_eq!(f.real(GAIN), 2.0);

    // An invalid fixed parameter is reported at exit of initialization.
    let f = Fmu::new();
    f.ok(f.set_real(OFFSET, -20.0));
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.err(
        unsafe { fmi2ExitInitializationMode(f.c) },
        &[
            "fmi2ExitInitializationMode",
            "offset (-20 m) must be at least -10 m",
        ],
    );
}

#[test]
fn tunable_parameters_take_effect_or_keep_the_old_value() {
    let f = Fmu::ready();
    f.ok(f.set_real(U, 1.0));
    f.ok(f.step(0.0, 0.01));
    f.ok(f.set_real(GAIN, 10.0));
    f.ok(f.step(0.01, 0.01));
    // 10 ticks at gain 2, then 10 at gain 10.
    assert!((f.real(X) - (0.02 + 0.1)).abs() < 1e-14, "{}", f.real(X));
    // The model refuses gain 60 (within min/max): error, and gain stays 10.
    f.err(
        f.set_real(GAIN, 60.0),
        &["fmi2SetReal", "gain (60 1/s) must not exceed 50"],
    );
    assert_eq!(f.real(GAIN), 10.0);
    // Tunable Integer and the read-back of the fixed String.
    let f = Fmu::ready();
    f.ok(unsafe { fmi2SetInteger(f.c, &MODE, 1, &2) });
    assert_eq!(f.int(MODE), 2);
    let mut s: fmi2String = ptr::null();
    f.ok(unsafe { fmi2GetString(f.c, &LABEL, 1, &mut s) });
    assert_eq!(unsafe { CStr::from_ptr(s) }.to_str().unwrap(), "start");
    let v = c"changed";
    f.err(
        unsafe { fmi2SetString(f.c, &LABEL, 1, &v.as_ptr()) },
        &["'label'", "cannot be set after initialization"],
    );
    let f = Fmu::new();
    f.ok(unsafe { fmi2SetString(f.c, &LABEL, 1, &v.as_ptr()) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.ok(unsafe { fmi2GetString(f.c, &LABEL, 1, &mut s) });
    assert_eq!(unsafe { CStr::from_ptr(s) }.to_str().unwrap(), "changed");
    f.err(
        unsafe { fmi2SetString(f.c, &LABEL, 1, &ptr::null()) },
        &["value[0] is NULL"],
    );
}

#[test]
fn do_step_argument_errors() {
    for (t, h, parts) in [
        (
            0.0,
            0.0,
            vec!["communicationStepSize = 0 s must be a positive"],
        ),
        (0.0, -0.1, vec!["communicationStepSize = -0.1 s"]),
        (0.0, f64::NAN, vec!["communicationStepSize = NaN s"]),
        (
            0.5,
            0.1,
            vec!["currentCommunicationPoint = 0.5 s does not match the FMU's time 0 s"],
        ),
        (f64::NAN, 0.1, vec!["currentCommunicationPoint = NaN s"]),
    ] {
        let f = Fmu::ready();
        f.err(
            f.step(t, h),
            &parts.iter().map(|s| &**s).collect::<Vec<_>>(),
        );
    }
    // stopTime: stepping to it is fine, past it is not.
    let f = Fmu::new();
    f.ok(unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, fmi2True, 0.02) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    f.ok(f.step(0.0, 0.02));
    f.err(f.step(0.02, 0.001), &["past stopTime = 0.02 s"]);
    // stopTime before startTime.
    let f = Fmu::new();
    f.err(
        unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 1.0, fmi2True, 0.5) },
        &["stopTime = 0.5 s is before startTime = 1 s"],
    );
    // A time within the relative tolerance is accepted.
    let f = Fmu::ready();
    f.ok(f.step(0.0, 0.1));
    f.ok(f.step(0.1 + 1e-15, 0.1));
}

#[test]
fn discard_leaves_step_failed() {
    let f = Fmu::ready();
    f.ok(unsafe { fmi2SetInteger(f.c, &MODE, 1, &3) });
    assert_eq!(f.step(0.0, 0.01), fmi2Discard);
    assert!(f.rec.has(&["fmi2DoStep: mode 3 refuses to step"]));
    // StepFailed: doStep illegal, terminate and status queries allowed, time not advanced.
    assert_eq!(f.time(), 0.0);
    f.err(
        f.step(0.0, 0.01),
        &["illegal call sequence (state StepFailed)"],
    );
}

#[test]
fn ten_thousand_steps_of_0_3_ms_end_at_3_s() {
    let f = Fmu::ready();
    f.ok(f.set_real(U, 1.0));
    let mut t = 0.0;
    let mut counts = Vec::new();
    for _ in 0..10_000 {
        f.ok(f.step(t, 0.3e-3));
        t += 0.3e-3; // the importer's naive sum
        counts.push(f.int(COUNT));
    }
    // Exactly 3000 periods of 1 ms: none lost to rounding, none gained.
    assert_eq!(f.int(COUNT), 3000);
    assert!(
        (f.time() - 3.0).abs() <= 4.5e-16,
        "time {} differs from 3 s by {}",
        f.time(),
        f.time() - 3.0
    );
    // The first tick falls in the step that reaches 1.2 ms (the 4th).
    assert_eq!(&counts[..4], &[0, 0, 0, 1]);
    // x = gain * u * 3000 * dt.
    assert!((f.real(X) - 6.0).abs() < 1e-11, "{}", f.real(X));
}

#[test]
fn logging_rules() {
    // Logging off: events are not logged, errors are.
    let f = Fmu::ready();
    f.ok(f.set_real(U, 1.0));
    f.ok(f.step(0.0, 0.2));
    assert!(f.rec.all().is_empty(), "{:?}", f.rec.texts());
    f.err(f.step(0.0, 0.1), &["does not match"]);

    // All categories on (nCategories = 0): the event arrives, '%' intact, env passed back.
    let f = Fmu::try_new("loud", &toy_guid(), true);
    assert!(!f.c.is_null(), "{:?}", f.rec.texts());
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    f.ok(f.set_real(U, 1.0));
    f.ok(f.step(0.0, 0.2));
    let msgs = f.rec.all();
    assert_eq!(msgs.len(), 1, "{msgs:?}");
    assert_eq!(
        msgs[0].text,
        "fmi2DoStep: 100% of the first 100 ticks done".replace("fmi2DoStep: ", "")
    );
    assert_eq!(msgs[0].category, "logEvents");
    assert_eq!(msgs[0].format, "%s");
    assert_eq!(msgs[0].instance, "loud");
    assert_eq!(msgs[0].env, &*f.rec as *const Recorder as usize);

    // Only a model category: events are filtered out again.
    let f = Fmu::ready();
    let cats = [c"logToy".as_ptr()];
    f.ok(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, cats.as_ptr()) });
    f.ok(f.set_real(U, 1.0));
    f.ok(f.step(0.0, 0.2));
    assert!(f.rec.all().is_empty());
    let cats = [c"logEvents".as_ptr()];
    f.ok(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, cats.as_ptr()) });
    f.ok(unsafe { fmi2SetInteger(f.c, &COUNT, 0, ptr::null()) });
    let f2 = Fmu::ready();
    let all = [c"logAll".as_ptr()];
    f2.ok(unsafe { fmi2SetDebugLogging(f2.c, fmi2True, 1, all.as_ptr()) });
    f2.ok(f2.set_real(U, 1.0));
    f2.ok(f2.step(0.0, 0.2));
    assert!(f2.rec.has(&["100% of the first 100 ticks"]));
    // loggingOn = false switches it off.
    let f3 = Fmu::ready();
    f3.ok(unsafe { fmi2SetDebugLogging(f3.c, fmi2True, 0, ptr::null()) });
    f3.ok(unsafe { fmi2SetDebugLogging(f3.c, fmi2False, 0, ptr::null()) });
    f3.ok(f3.set_real(U, 1.0));
    f3.ok(f3.step(0.0, 0.2));
    assert!(f3.rec.all().is_empty());

    // Unknown category: an error that names it.
    let f = Fmu::ready();
    let bad = [c"logEvents".as_ptr(), c"logNope".as_ptr()];
    f.err(
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 2, bad.as_ptr()) },
        &["fmi2SetDebugLogging", "unknown log category 'logNope'"],
    );
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, ptr::null()) },
        &["categories[] is NULL"],
    );
}

#[test]
fn warnings_are_returned_and_logged() {
    let f = Fmu::ready();
    f.ok(f.set_real(GAIN, 50.0));
    f.ok(f.set_real(U, 1e9));
    assert_eq!(f.step(0.0, 0.1), fmi2Warning);
    let m = f.rec.all();
    assert_eq!(m.len(), 1);
    assert_eq!(
        (m[0].status, m[0].category.as_str()),
        (fmi2Warning as i32, "logStatusWarning")
    );
}

fn outputs(f: &Fmu) -> [u64; 2] {
    [f.real(X).to_bits(), f.int(COUNT) as u64]
}

/// Steps with a varying input and step size, returning the output bits after each step.
fn run(f: &Fmu, t0: f64, n: usize) -> Vec<[u64; 2]> {
    let mut t = t0;
    let mut out = Vec::new();
    for k in 0..n {
        f.ok(f.set_real(U, (k as f64 * 0.7).sin()));
        let h = 0.37e-3 * (1 + k % 3) as f64;
        f.ok(f.step(t, h));
        t += h;
        out.push(outputs(f));
    }
    out
}

fn now(f: &Fmu) -> f64 {
    f.time()
}

#[test]
fn fmu_state_round_trip_is_bit_identical() {
    let f = Fmu::ready();
    run(&f, 0.0, 50);
    let t1 = now(&f);
    let mut s: fmi2FMUstate = ptr::null_mut();
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut s) });
    assert!(!s.is_null());
    let first = run(&f, t1, 80);
    // Back to t1: the same continuation, bit for bit.
    f.ok(unsafe { fmi2SetFMUstate(f.c, s) });
    assert_eq!(now(&f), t1);
    let again = run(&f, t1, 80);
    assert_eq!(first, again);
    // Reusing the state slot overwrites it in place.
    let before = s;
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut s) });
    assert_eq!(s, before);

    // Serialize, deserialize into a second instance, continue there.
    f.ok(unsafe { fmi2SetFMUstate(f.c, s) });
    let mut size = 0usize;
    f.ok(unsafe { fmi2SerializedFMUstateSize(f.c, s, &mut size) });
    let mut blob = vec![0u8; size];
    f.ok(unsafe { fmi2SerializeFMUstate(f.c, s, blob.as_mut_ptr() as *mut fmi2Byte, size) });
    let g = Fmu::ready();
    let mut s2: fmi2FMUstate = ptr::null_mut();
    g.ok(unsafe { fmi2DeSerializeFMUstate(g.c, blob.as_ptr() as *const fmi2Byte, size, &mut s2) });
    g.ok(unsafe { fmi2SetFMUstate(g.c, s2) });
    let t_state = now(&g);
    let from_blob = run(&g, t_state, 80);
    let reference = run(&f, now(&f), 80);
    assert_eq!(from_blob, reference);

    // Free both; the slots are NULLed and a second free of NULL is harmless.
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
    assert!(s.is_null());
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
    g.ok(unsafe { fmi2FreeFMUstate(g.c, &mut s2) });
}

#[test]
fn fmu_state_restores_the_state_machine_too() {
    let f = Fmu::ready();
    let mut s: fmi2FMUstate = ptr::null_mut();
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut s) });
    f.err(f.step(5.0, 0.1), &["does not match"]);
    // Error state: restoring the saved state brings back StepComplete.
    f.ok(unsafe { fmi2SetFMUstate(f.c, s) });
    f.ok(f.step(0.0, 0.1));
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
}

#[test]
fn bad_blobs_are_refused_with_a_message() {
    let f = Fmu::ready();
    run(&f, 0.0, 10);
    let mut s: fmi2FMUstate = ptr::null_mut();
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut s) });
    let mut size = 0usize;
    f.ok(unsafe { fmi2SerializedFMUstateSize(f.c, s, &mut size) });
    let mut blob = vec![0u8; size];
    f.ok(unsafe { fmi2SerializeFMUstate(f.c, s, blob.as_mut_ptr() as *mut fmi2Byte, size) });
    // Wrong buffer size.
    let mut small = vec![0u8; size - 1];
    f.err(
        unsafe { fmi2SerializeFMUstate(f.c, s, small.as_mut_ptr() as *mut fmi2Byte, size - 1) },
        &["this state takes"],
    );

    let de = |f: &Fmu, bytes: &[u8]| {
        let mut out: fmi2FMUstate = ptr::null_mut();
        let st = unsafe {
            fmi2DeSerializeFMUstate(
                f.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut out,
            )
        };
        assert!(out.is_null(), "no state may be returned for a bad blob");
        st
    };
    let g = Fmu::ready();
    g.err(
        de(&g, &blob[..size / 2]),
        &["fmi2DeSerializeFMUstate", "truncated"],
    );
    let g = Fmu::ready();
    g.err(de(&g, &blob[..5]), &["truncated"]);
    let g = Fmu::ready();
    let mut bad = blob.clone();
    bad[40] ^= 0x01;
    g.err(de(&g, &bad), &["corrupted", "CRC-32"]);
    let g = Fmu::ready();
    g.err(de(&g, &[]), &["truncated"]);
    let g = Fmu::ready();
    let mut padded = blob.clone();
    padded.push(0);
    g.err(de(&g, &padded), &["truncated or padded"]);

    // A blob and a state of another FMU.
    let rec = Recorder::default();
    let cb = rec.callbacks();
    let og = CString::new(fmi2::xml::guid::<Other>(
        &fmi2::default_model::<Other>().unwrap(),
    ))
    .unwrap();
    unsafe {
        let o = fmi2::shims::instantiate::<Other>(
            c"o".as_ptr(),
            fmi2CoSimulation,
            og.as_ptr(),
            ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!o.is_null());
        let mut os: fmi2FMUstate = ptr::null_mut();
        assert_eq!(fmi2::shims::get_fmu_state::<Other>(o, &mut os), fmi2OK);
        let mut osize = 0;
        assert_eq!(
            fmi2::shims::serialized_fmu_state_size::<Other>(o, os, &mut osize),
            fmi2OK
        );
        let mut oblob = vec![0u8; osize];
        assert_eq!(
            fmi2::shims::serialize_fmu_state::<Other>(
                o,
                os,
                oblob.as_mut_ptr() as *mut fmi2Byte,
                osize
            ),
            fmi2OK
        );
        let g = Fmu::ready();
        g.err(de(&g, &oblob), &["belongs to another FMU"]);
        let g = Fmu::ready();
        g.err(
            fmi2SetFMUstate(g.c, os),
            &["fmi2SetFMUstate", "is not a live state of this instance"],
        );
        let g = Fmu::ready();
        g.err(fmi2SetFMUstate(g.c, ptr::null_mut()), &["FMUstate is NULL"]);
        fmi2::shims::free_fmu_state::<Other>(o, &mut os);
        fmi2::shims::free_instance::<Other>(o);
    }
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
}

#[test]
fn instances_are_independent() {
    let a = Fmu::ready();
    let b = Fmu::ready();
    a.ok(a.set_real(GAIN, 3.0));
    let (mut ta, mut tb) = (0.0, 0.0);
    for k in 0..100 {
        a.ok(a.set_real(U, 1.0));
        b.ok(b.set_real(U, -1.0));
        a.ok(a.step(ta, 1e-3));
        ta += 1e-3;
        if k % 2 == 0 {
            b.ok(b.step(tb, 2e-3));
            tb += 2e-3;
        }
    }
    // a: 100 ticks of 3 * 1 * 1e-3; b: 100 ticks of 2 * -1 * 1e-3.
    assert!((a.real(X) - 0.3).abs() < 1e-13, "{}", a.real(X));
    assert!((b.real(X) + 0.2).abs() < 1e-13, "{}", b.real(X));
    assert_eq!(a.real(GAIN), 3.0);
    assert_eq!(b.real(GAIN), 2.0);
}

#[test]
fn a_panic_becomes_fatal_and_a_log_line() {
    let f = Fmu::ready();
    f.ok(unsafe { fmi2SetBoolean(f.c, &PANIC, 1, &fmi2True) });
    assert_eq!(f.step(0.0, 0.1), fmi2Fatal);
    let m = f.rec.all().into_iter().last().unwrap();
    assert_eq!(m.status, fmi2Fatal as i32);
    assert_eq!(m.category, "logStatusFatal");
    assert!(
        m.text
            .contains("fmi2DoStep: the model panicked: toy panic on demand"),
        "{}",
        m.text
    );
    // Fatal: nothing but free is possible.
    let mut v = 0.0;
    assert_eq!(unsafe { fmi2GetReal(f.c, &X, 1, &mut v) }, fmi2Error);
    assert!(f.rec.has(&["illegal call sequence (state Fatal)"]));
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2Error);
    // Other instances are unaffected.
    let g = Fmu::ready();
    g.ok(g.step(0.0, 0.1));
}

#[test]
fn reset_returns_to_start_values() {
    let f = Fmu::ready();
    f.ok(f.set_real(U, 1.0));
    f.ok(f.set_real(GAIN, 7.0));
    f.ok(f.step(0.0, 0.05));
    assert!(f.real(X) > 0.0);
    f.ok(unsafe { fmi2Reset(f.c) });
    // Instantiated again: setupExperiment allowed, start values back.
    f.ok(unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    assert_eq!(f.real(GAIN), 2.0);
    assert_eq!(f.real(U), 0.0);
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    assert_eq!(f.int(COUNT), 0);
    assert_eq!(f.time(), 0.0);
}

#[test]
fn unsupported_capabilities_say_why() {
    let f = Fmu::ready();
    let mut d = 0.0;
    f.err(
        unsafe { fmi2GetDirectionalDerivative(f.c, &X, 1, &U, 1, &1.0, &mut d) },
        &["fmi2GetDirectionalDerivative", "not provided"],
    );
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2SetRealInputDerivatives(f.c, &U, 1, &1, &1.0) },
        &["fmi2SetRealInputDerivatives", "canInterpolateInputs"],
    );
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2GetRealOutputDerivatives(f.c, &X, 1, &1, &mut d) },
        &["maxOutputDerivativeOrder"],
    );
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2CancelStep(f.c) },
        &[
            "fmi2CancelStep",
            "illegal call sequence (state StepComplete)",
        ],
    );
}

/// Asserts `fmi2Discard` and that the last message logged is a Discard
/// (category `logStatusWarning`) containing all `parts`.
fn discarded(f: &Fmu, s: fmi2Status, parts: &[&str]) {
    assert_eq!(s, fmi2Discard, "messages: {:?}", f.rec.texts());
    let last = f
        .rec
        .all()
        .into_iter()
        .last()
        .expect("a discard must be logged");
    assert_eq!(last.status, fmi2Discard as i32);
    assert_eq!(last.category, "logStatusWarning");
    assert!(
        parts.iter().all(|p| last.text.contains(p)),
        "{:?} does not contain {parts:?}",
        last.text
    );
}

/// Every status getter and every kind (FMI 2.0.5 §4.2.3): a status the slave
/// delivers is `fmi2OK`; one it cannot deliver is `fmi2Discard`, the value
/// is left alone, and the instance stays in its state: the next step, from
/// StepComplete, still succeeds (before, `fmi2Error` moved it to Error and
/// the next `fmi2DoStep` failed).
#[test]
fn status_queries() {
    // (getter, kind) pairs this slave cannot deliver, as each getter writes
    // its own type; each is called through the exported C function.
    type Query = (&'static str, fn(fmi2Component, i32) -> fmi2Status);
    let queries: [Query; 5] = [
        ("fmi2GetStatus", |c, k| {
            let mut v = 12345;
            let s = unsafe { fmi2GetStatus(c, k, &mut v) };
            assert_eq!(v, 12345, "fmi2GetStatus wrote its value on a refusal");
            s
        }),
        ("fmi2GetRealStatus", |c, k| {
            let mut v = -7.5;
            let s = unsafe { fmi2GetRealStatus(c, k, &mut v) };
            if s != fmi2OK {
                assert_eq!(v, -7.5, "fmi2GetRealStatus wrote its value on a refusal");
            }
            s
        }),
        ("fmi2GetIntegerStatus", |c, k| {
            let mut v = 12345;
            let s = unsafe { fmi2GetIntegerStatus(c, k, &mut v) };
            assert_eq!(
                v, 12345,
                "fmi2GetIntegerStatus wrote its value on a refusal"
            );
            s
        }),
        ("fmi2GetBooleanStatus", |c, k| {
            let mut v = 77;
            let s = unsafe { fmi2GetBooleanStatus(c, k, &mut v) };
            if s != fmi2OK {
                assert_eq!(v, 77, "fmi2GetBooleanStatus wrote its value on a refusal");
            }
            s
        }),
        ("fmi2GetStringStatus", |c, k| {
            let sentinel = c"untouched".as_ptr();
            let mut v: fmi2String = sentinel;
            let s = unsafe { fmi2GetStringStatus(c, k, &mut v) };
            assert_eq!(
                v, sentinel,
                "fmi2GetStringStatus wrote its value on a refusal"
            );
            s
        }),
    ];
    let kinds = [
        fmi2DoStepStatus,
        fmi2PendingStatus,
        fmi2LastSuccessfulTime,
        fmi2Terminated,
        77,
    ];
    let names = [
        "fmi2DoStepStatus",
        "fmi2PendingStatus",
        "fmi2LastSuccessfulTime",
        "fmi2Terminated",
        "unknown fmi2StatusKind 77",
    ];
    let mut delivered = Vec::new();
    for (getter, query) in queries {
        for (k, name) in kinds.iter().zip(names) {
            let f = Fmu::ready();
            f.ok(f.step(0.0, 0.25));
            let s = query(f.c, *k);
            if s == fmi2OK {
                delivered.push((getter, name));
            } else {
                discarded(&f, s, &[getter, name, "is not available through"]);
                if matches!(*k, fmi2DoStepStatus | fmi2PendingStatus) {
                    assert!(
                        f.rec.has(&["fmi2Pending"]),
                        "{getter}({name}) should say why"
                    );
                }
            }
            // The state did not change: still StepComplete, so stepping goes on.
            f.ok(f.step(0.25, 0.25));
            assert_eq!(f.time(), 0.5, "{getter}({name})");
        }
    }
    // Exactly the two statuses the standard gives these getters are delivered.
    assert_eq!(
        delivered,
        [
            ("fmi2GetRealStatus", "fmi2LastSuccessfulTime"),
            ("fmi2GetBooleanStatus", "fmi2Terminated")
        ]
    );

    // The delivered values: the time reached, and no wish to terminate.
    let f = Fmu::ready();
    f.ok(f.step(0.0, 0.25));
    assert_eq!(f.time(), 0.25);
    let mut b = -1;
    f.ok(unsafe { fmi2GetBooleanStatus(f.c, fmi2Terminated, &mut b) });
    assert_eq!(b, fmi2False);

    // After a discarded step (StepFailed) and after fmi2Terminate, a refused
    // query leaves the instance there too: Terminate, resp. Reset, still work.
    let f = Fmu::ready();
    f.ok(unsafe { fmi2SetInteger(f.c, &MODE, 1, &3) });
    assert_eq!(f.step(0.0, 0.01), fmi2Discard);
    let mut st = 0;
    discarded(
        &f,
        unsafe { fmi2GetStatus(f.c, fmi2DoStepStatus, &mut st) },
        &["fmi2DoStepStatus"],
    );
    f.ok(unsafe { fmi2Terminate(f.c) });
    discarded(
        &f,
        unsafe { fmi2GetStatus(f.c, fmi2PendingStatus, &mut st) },
        &["fmi2PendingStatus"],
    );
    f.err(
        f.step(0.0, 0.01),
        &["illegal call sequence (state Terminated)"],
    );

    // A NULL value pointer is a broken call, not a missing status: fmi2Error.
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2GetStatus(f.c, fmi2DoStepStatus, ptr::null_mut()) },
        &["value (fmi2Status*) is NULL"],
    );
    // Not before initialization: an illegal call sequence, fmi2Error.
    let f = Fmu::new();
    let mut r = 0.0;
    f.err(
        unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut r) },
        &["illegal call sequence (state Instantiated)"],
    );
    let f = Fmu::new();
    f.err(
        unsafe { fmi2GetIntegerStatus(f.c, fmi2DoStepStatus, &mut 0) },
        &["illegal call sequence (state Instantiated)"],
    );
}

#[test]
fn model_description_comes_from_the_table() {
    let xml = fmi2::xml::model_description::<Toy>().unwrap();
    let guid = toy_guid();
    assert!(xml.contains(&format!("guid=\"{guid}\"")));
    assert!(guid.starts_with('{') && guid.ends_with('}') && guid.len() == 38);
    for attr in [
        "fmiVersion=\"2.0\"",
        "modelIdentifier=\"toy\"",
        "canHandleVariableCommunicationStepSize=\"true\"",
        "canGetAndSetFMUstate=\"true\"",
        "canSerializeFMUstate=\"true\"",
        "canNotUseMemoryManagementFunctions=\"true\"",
        "canBeInstantiatedOnlyOncePerProcess=\"false\"",
        "<Unit name=\"Pa\">",
        "<BaseUnit kg=\"1\" m=\"-1\" s=\"-2\"/>",
        "<DisplayUnit name=\"kPa\" factor=\"0.001\"/>",
        "<DisplayUnit name=\"deg\" factor=\"57.29577951308232\"/>",
        "<Category name=\"logToy\"",
        "<DefaultExperiment startTime=\"0\" stopTime=\"1\" stepSize=\"0.001\"/>",
        // Escaped description, start of a tunable Real, no start on an output.
        "description=\"integral &lt;of&gt; u &amp; more\"",
        "<Real unit=\"1/s\" min=\"0\" max=\"100\" start=\"2\"/>",
        "<Real unit=\"m\" displayUnit=\"mm\"/>",
        "<Integer min=\"0\" max=\"3\" start=\"0\"/>",
        "<String start=\"start\"/>",
    ] {
        assert!(xml.contains(attr), "missing {attr} in\n{xml}");
    }
    // Parse it back: one ScalarVariable per row, Outputs index the outputs (1-based).
    let mut reader = quick_xml::Reader::from_str(&xml);
    let (mut names, mut outputs, mut initial, mut in_outputs, mut in_initial) =
        (vec![], vec![], vec![], false, false);
    loop {
        match reader.read_event().unwrap() {
            quick_xml::events::Event::Eof => break,
            quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e) => {
                let attr = |n: &str| {
                    e.try_get_attribute(n).unwrap().map(|a| {
                        a.normalized_value(quick_xml::XmlVersion::Implicit1_0)
                            .unwrap()
                            .into_owned()
                    })
                };
                match e.name().as_ref() {
                    "ScalarVariable" => names.push(attr("name").unwrap()),
                    "Outputs" => in_outputs = true,
                    "InitialUnknowns" => {
                        in_outputs = false;
                        in_initial = true
                    }
                    "Unknown" if in_outputs => {
                        outputs.push((attr("index").unwrap(), attr("dependencies")))
                    }
                    "Unknown" if in_initial => initial.push(attr("index").unwrap()),
                    _ => {}
                }
            }
            _ => {}
        }
    }
    let table: Vec<&str> = TOY_VARS.iter().map(|v| v.name).collect();
    assert_eq!(names, table);
    let expect: Vec<(String, Option<String>)> = vec![
        ("9".into(), Some("".into())),
        ("10".into(), Some("".into())),
        ("11".into(), Some("".into())),
    ];
    assert_eq!(outputs, expect);
    assert_eq!(initial, vec!["9", "10", "11"]);
}

#[test]
fn guid_changes_with_the_table() {
    let d = fmi2::default_model::<Toy>().unwrap();
    let a = fmi2::xml::canonical_table::<Toy>(&d);
    let mut d2 = d.clone();
    d2.gain = 2.5;
    let b = fmi2::xml::canonical_table::<Toy>(&d2);
    assert_ne!(
        a, b,
        "a different start value must change the canonical table (and so the GUID)"
    );
    assert_ne!(fmi2::xml::guid::<Toy>(&d), fmi2::xml::guid::<Toy>(&d2));
    assert_ne!(
        fmi2::xml::guid::<Toy>(&d),
        fmi2::xml::guid::<Other>(&Other { y: 1.0 })
    );
}

#[test]
fn table_validation_catches_mistakes() {
    let d = fmi2::default_model::<Toy>().unwrap();
    assert!(fmi2::variables::validate(&TOY_VARS, units::STANDARD, &d).is_ok());
    let dup = [
        Variable::<Toy>::real_output("a", 1, |m| m.x),
        Variable::real_output("b", 1, |m| m.x),
    ];
    assert!(fmi2::variables::validate(&dup, units::STANDARD, &d)
        .unwrap_err()
        .contains("valueReference 1 is used twice"));
    let bad_unit = [Variable::<Toy>::real_output("a", 1, |m| m.x).unit("furlong")];
    assert!(fmi2::variables::validate(&bad_unit, units::STANDARD, &d)
        .unwrap_err()
        .contains("'furlong'"));
    let bad_du = [Variable::<Toy>::real_output("a", 1, |m| m.x).units("m", "kPa")];
    assert!(fmi2::variables::validate(&bad_du, units::STANDARD, &d)
        .unwrap_err()
        .contains("displayUnit 'kPa'"));
    let bad_start =
        [
            Variable::<Toy>::real_param("g", 1, Variability::Fixed, |m| m.gain, |m, v| m.gain = v)
                .max(1.0),
        ];
    assert!(fmi2::variables::validate(&bad_start, units::STANDARD, &d)
        .unwrap_err()
        .contains("start value: g = 2"));
}

#[test]
fn documentation_lists_every_variable() {
    let html = fmi2::docs::index_html::<Toy>().unwrap();
    for v in TOY_VARS.iter() {
        assert!(
            html.contains(&format!("<code>{}</code>", v.name)),
            "{}",
            v.name
        );
    }
    assert!(html.contains("<p>Second paragraph.</p>"));
    assert!(html.contains("Nobody, A toy (2024)."));
    assert!(html.contains("integral &lt;of&gt; u &amp; more"));
    assert!(html.contains(&toy_guid()));
}

#[test]
fn resource_uris() {
    use fmi2::instance::resource_dir_from_uri as r;
    use std::path::PathBuf;
    assert_eq!(
        r("file:///tmp/a%20b/resources"),
        Some(PathBuf::from("/tmp/a b/resources"))
    );
    assert_eq!(
        r("file://localhost/x/resources/"),
        Some(PathBuf::from("/x/resources/"))
    );
    assert_eq!(r("file:/x/resources"), Some(PathBuf::from("/x/resources")));
    assert_eq!(r("file://otherhost/x"), None);
    assert_eq!(r("http://example.com/x"), None);
    assert_eq!(r("file:///x%2"), Some(PathBuf::from("/x%2")));
}

#[test]
fn set_boolean_input_and_read_back() {
    let f = Fmu::ready();
    f.ok(unsafe { fmi2SetBoolean(f.c, &ENABLE, 1, &fmi2False) });
    assert!(!f.boolean(ENABLE));
    f.ok(f.set_real(U, 1.0));
    f.ok(f.step(0.0, 0.01));
    assert_eq!(f.real(X), 0.0, "disabled integrator must not move");
    assert_eq!(f.int(COUNT), 10);
    assert!(!f.boolean(POSITIVE));
}

/// Regression: a state freed twice (or used after fmi2FreeFMUstate) used to
/// be recognised by reading a magic number from the freed box, which is
/// itself a read of freed memory. States are now looked up in the
/// instance's own set before they are touched. Found when the
/// call-sequence property test was written.
#[test]
fn freed_and_foreign_states_are_refused_without_touching_them() {
    let f = Fmu::ready();
    let mut s: fmi2FMUstate = ptr::null_mut();
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut s) });
    let stale = s;
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
    let mut again = stale;
    f.err(
        unsafe { fmi2FreeFMUstate(f.c, &mut again) },
        &["fmi2FreeFMUstate", "not a live state", "already freed"],
    );
    let f = Fmu::ready();
    f.err(
        unsafe { fmi2SetFMUstate(f.c, stale) },
        &["fmi2SetFMUstate", "not a live state"],
    );

    // A state of another instance of the same FMU: refused, and the way to
    // move a state between instances (serialization) named.
    let a = Fmu::ready();
    let b = Fmu::ready();
    let mut sa: fmi2FMUstate = ptr::null_mut();
    a.ok(unsafe { fmi2GetFMUstate(a.c, &mut sa) });
    b.err(
        unsafe { fmi2SetFMUstate(b.c, sa) },
        &["another instance", "fmi2DeSerializeFMUstate"],
    );
    // Reusing a foreign state as the target of fmi2GetFMUstate is refused too,
    // and the importer's pointer is left as it was.
    let b = Fmu::ready();
    let mut slot = sa;
    b.err(
        unsafe { fmi2GetFMUstate(b.c, &mut slot) },
        &["not a live state"],
    );
    assert_eq!(slot, sa);
    a.ok(unsafe { fmi2FreeFMUstate(a.c, &mut sa) });
}

/// Regression: states the importer did not free leaked at fmi2FreeInstance
/// (§2.1.6: it frees all the memory the FMU allocated). valgrind's leak check
/// (scripts/valgrind.sh) proves the memory is returned; here the instance is
/// freed with several states outstanding, which must neither crash nor free
/// anything twice.
#[test]
fn free_instance_frees_outstanding_states() {
    let f = Fmu::ready();
    let mut states = [ptr::null_mut(); 4];
    for s in &mut states {
        f.ok(unsafe { fmi2GetFMUstate(f.c, s) });
    }
    let mut one = states[0];
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut one) });
    drop(f); // fmi2FreeInstance with three states still alive
}
