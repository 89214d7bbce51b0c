//! Random call sequences against the FMI 2.0 state machine, for any FMU:
//! the property test of an FMU crate (`fmu/tests/call_sequences.rs`) and
//! the libFuzzer target (`fuzz/fuzz_targets/call_sequence.rs`) run it.
//!
//! A byte string is decoded into a sequence of calls of the exported `fmi2*`
//! functions ([`Api`]), made the way a careless or hostile importer would
//! make them: random order, several instances, NULL pointers, unknown and
//! mistyped value references, NaN and infinite values, zero, negative, huge
//! and tiny step sizes, wrong GUIDs and instance names, stale and foreign
//! FMU states, damaged blobs. Every return code is compared with an
//! expectation computed from the layer's state table (`fmi2::state`) and
//! the per-variable rules of the model's variable table
//! (`Variable::settable`, `Variable::check_range`), the same single source
//! of the rules as [`super::suite`], which checks the table cell by cell.
//! Where the outcome depends on the model's own validation (a parameter set
//! to a new value, a step near the stop time), either `fmi2OK` or
//! `fmi2Error` is accepted and the model follows the answer.
//!
//! Checked after every call: the status is the expected one; `fmi2Fatal`
//! (what a contained panic becomes) never appears; an `fmi2Error` is
//! explained by an error message naming the function, and an `fmi2OK`
//! logs no error. At the end, every live instance is reset and run through
//! a fixed valid sequence, which must give bit-for-bit the outputs of a
//! fresh instance. Use-after-free of an instance is not generated (it is
//! undefined by the standard); stale *state* pointers are, because the layer
//! promises to refuse them.
// `!(x <= tol)` on purpose: NaN must fail the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::suite::{Fmu, Input};
use super::{Api, Recorder};
use ::fmi2::state::{is_allowed, Function, State};
use ::fmi2::types::*;
use ::fmi2::variables::{Causality, Value, VarType, Variable};
use ::fmi2::Model;
use std::ffi::{c_char, CStr, CString};
use std::marker::PhantomData;
use std::ptr;
use std::sync::OnceLock;

use fmi2Status::*;

/// Instances alive at once.
const SLOTS: usize = 3;
/// `TIME_REL_TOL` of the layer, for the comparison of time points.
const TIME_TOL: f64 = ::fmi2::instance::TIME_REL_TOL;

/// A model's limit on the internal periods of one step, where it has one:
/// a step over it is refused, so the harness can try huge steps.
#[derive(Clone, Copy, Debug)]
pub struct StepLimit {
    /// The internal period at its start value, s.
    pub period: f64,
    /// The parameter that sets the period (after a change the limit is unknown).
    pub parameter: &'static str,
    /// Internal periods allowed per step.
    pub max_ticks: f64,
}

/// Reads choices from the fuzz input; exhausted input reads as zeros.
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data, pos: 0 }
    }
    fn done(&self) -> bool {
        self.pos >= self.data.len()
    }
    fn byte(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    fn below(&mut self, n: usize) -> usize {
        self.byte() as usize % n
    }
    fn flag(&mut self) -> bool {
        self.byte() & 1 == 1
    }
    /// True for 1 in 16 random bytes, false for exhausted input.
    fn rare(&mut self) -> bool {
        self.byte() >= 240
    }
    fn raw_f64(&mut self) -> f64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.byte();
        }
        f64::from_le_bytes(b)
    }
}

/// What a call must return.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Expect {
    Ok,
    Err,
    /// Depends on the model's validation of a new parameter value.
    Either,
    /// `fmi2Discard`: a status the slave cannot deliver (FMI 2.0.5 §4.2.3);
    /// nothing changes, the state included.
    Discard,
}

/// The part of an instance an FMU state captures.
#[derive(Clone, Copy, Debug)]
struct Expected {
    /// The state of the table; StepFailed only for a model that may
    /// discard a step, Fatal never (it fails the check), and the layer
    /// never runs asynchronously.
    s: State,
    /// Communication time, summed naively (the FMU's compensated sum differs
    /// by rounding only, far below the comparison tolerance).
    t: f64,
    start: f64,
    stop: Option<f64>,
    /// A parameter was given a value other than its start value before
    /// initialization: whether `fmi2ExitInitializationMode` accepts it is
    /// the model's business.
    params_changed: bool,
    /// The parameter of the [`StepLimit`] was changed: the number of
    /// internal periods of a step, and so the limit, is no longer known.
    dt_changed: bool,
}

impl Expected {
    fn fresh() -> Self {
        Expected {
            s: State::Instantiated,
            t: 0.0,
            start: 0.0,
            stop: None,
            params_changed: false,
            dt_changed: false,
        }
    }
    fn may(&self, f: Function) -> bool {
        is_allowed(f, self.s)
    }
}

/// A serialized state and what it holds.
#[derive(Clone)]
struct Blob {
    bytes: Vec<u8>,
    holds: Expected,
}

struct Slot {
    c: fmi2Component,
    rec: Box<Recorder>,
    x: Expected,
    /// Live FMU states of this instance and what each holds.
    states: Vec<(fmi2FMUstate, Expected)>,
    /// States this instance freed (their addresses may be reused later).
    freed: Vec<fmi2FMUstate>,
}

/// Counters for the report of a long run.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stats {
    pub calls: u64,
    pub ok: u64,
    pub errors: u64,
    pub either: u64,
    pub steps: u64,
    /// Steps the model discarded (only with `Fuzzer::may_discard`).
    pub discards: u64,
    /// Successful calls that returned fmi2Warning (with a warning logged).
    pub warnings: u64,
    pub instances: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.calls += o.calls;
        self.ok += o.ok;
        self.errors += o.errors;
        self.either += o.either;
        self.steps += o.steps;
        self.discards += o.discards;
        self.warnings += o.warnings;
        self.instances += o.instances;
    }
}

/// The random-sequence checker of one FMU: its description, and the
/// outputs of the fixed valid run of a fresh instance, made once.
pub struct Fuzzer<M: Model> {
    fmu: Fmu,
    limit: Option<StepLimit>,
    /// The model may discard a step it cannot take (see [`Fuzzer::may_discard`]).
    may_discard: bool,
    /// Start value of every Real, Integer and Boolean variable, by reference.
    starts: Vec<(u32, f64)>,
    unknown_vrs: Vec<u32>,
    reference: OnceLock<Vec<u64>>,
    model: PhantomData<fn() -> M>,
}

impl<M: Model> Fuzzer<M> {
    /// The checker of model `M`, whose `fmi2*` functions are `api`.
    pub fn new(api: &'static Api, limit: Option<StepLimit>) -> Self {
        let fmu = Fmu::of::<M>(api, None, None);
        let defaults = ::fmi2::default_model::<M>().expect("the model's start values");
        let starts = M::variables()
            .iter()
            .filter_map(|v| match v.read(&defaults) {
                Value::Real(x) => Some((v.vr, x)),
                Value::Integer(i) => Some((v.vr, i as f64)),
                Value::Boolean(b) => Some((v.vr, b as i32 as f64)),
                Value::String(_) => None,
            })
            .collect();
        let top = M::variables().iter().map(|v| v.vr).max().unwrap_or(0);
        let unknown_vrs = [top + 1, top + 1000, u32::MAX - 1, u32::MAX]
            .into_iter()
            .filter(|vr| !M::variables().iter().any(|v| v.vr == *vr))
            .collect();
        Fuzzer {
            fmu,
            limit,
            may_discard: false,
            starts,
            unknown_vrs,
            reference: OnceLock::new(),
            model: PhantomData,
        }
    }

    /// For a model that may answer a step it cannot take with
    /// `fmi2Discard` (an integrator that gives up on wild inputs): such a
    /// step is accepted, with a message naming it, and leaves the instance
    /// in StepFailed. Without this a discarded step fails the check.
    pub fn may_discard(mut self) -> Self {
        self.may_discard = true;
        self
    }

    /// Runs the calls encoded in `data`, then the reset check, then frees everything.
    pub fn run(&self, data: &[u8]) -> Stats {
        let mut h = Harness::new(self);
        let mut b = Bytes::new(data);
        let mut n = 0;
        while !b.done() && n < 400 {
            h.one(&mut b);
            n += 1;
        }
        h.reset_check();
        h.finish();
        h.stats
    }

    fn vars_of(&self, ty: VarType) -> Vec<&'static Variable<M>> {
        M::variables()
            .iter()
            .filter(|v| v.var_type() == ty)
            .collect()
    }

    fn var(&self, vr: u32) -> Option<&'static Variable<M>> {
        M::variables().iter().find(|v| v.vr == vr)
    }

    /// The start value of a Real/Integer/Boolean variable as declared.
    fn start_value(&self, v: &Variable<M>) -> f64 {
        self.starts
            .iter()
            .find(|(vr, _)| *vr == v.vr)
            .map_or(f64::NAN, |(_, x)| *x)
    }

    /// A value reference: mostly real ones of the wanted type, sometimes
    /// another type's or an unknown one.
    fn pick_vr(&self, b: &mut Bytes, ty: VarType) -> u32 {
        let all = M::variables();
        match b.below(8) {
            0 => self.unknown_vrs[b.below(self.unknown_vrs.len())],
            1 => all[b.below(all.len())].vr,
            _ => {
                let vs = self.vars_of(ty);
                if vs.is_empty() {
                    all[b.below(all.len())].vr
                } else {
                    vs[b.below(vs.len())].vr
                }
            }
        }
    }

    /// A Real value for variable `vr`.
    fn pick_real(&self, b: &mut Bytes, vr: u32) -> f64 {
        let start = self.var(vr).map_or(1.0, |v| self.start_value(v));
        match b.below(12) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 0.0,
            4 => -1.0,
            5 => 1e300,
            6 => -0.0,
            7 => b.raw_f64(),
            8 => start * (1.0 + 0.01 * (b.byte() as f64 - 128.0) / 128.0),
            _ => start,
        }
    }

    /// A step size, mostly a few default steps, sometimes a broken one; a
    /// huge one only for a model with a [`StepLimit`] (which refuses it
    /// quickly; another model would integrate it).
    fn pick_step(&self, b: &mut Bytes) -> f64 {
        let h = self.fmu.step;
        match b.below(16) {
            0 => 0.0,
            1 => -h,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => self
                .limit
                .map_or(20.0 * h, |l| 10.0 * l.max_ticks * l.period),
            5 => 5e-324,
            6 => -0.0,
            7 => 50.0 * h,
            8 => 0.3 * h,
            9 => 2.5 * h,
            10 => 0.1 * h,
            _ => h,
        }
    }

    /// Values for the Real inputs near their start values (`u` in 0..=1
    /// sets how far), within their ranges.
    fn inputs_near_start(&self, u: &[f64]) -> (Vec<u32>, Vec<f64>) {
        let mut vrs = Vec::new();
        let mut vals = Vec::new();
        for (input, u) in self
            .fmu
            .inputs
            .iter()
            .filter_map(real_input)
            .zip(u.iter().cycle())
        {
            let (vr, start, min, max) = input;
            vrs.push(vr);
            vals.push((start * (1.0 + 0.1 * u)).clamp(min, max));
        }
        (vrs, vals)
    }
}

fn real_input(i: &Input) -> Option<(u32, f64, f64, f64)> {
    match *i {
        Input::Real {
            vr,
            start,
            min,
            max,
        } => Some((vr, start, min, max)),
        _ => None,
    }
}

fn pick_time(b: &mut Bytes) -> f64 {
    [0.0, 0.0, 0.0, 1.5, -2.0, 1e6, f64::NAN, f64::INFINITY, -0.0][b.below(9)]
}

/// The calls, in the order the decoder numbers them.
const N_OPS: usize = 24;

struct Harness<'f, M: Model> {
    f: &'f Fuzzer<M>,
    api: &'static Api,
    slots: Vec<Option<Slot>>,
    /// Serialized states of any instance (all of this FMU: transferable).
    blobs: Vec<Blob>,
    guid: CString,
    stats: Stats,
    /// The operation log, printed when a check fails.
    trace: Vec<String>,
}

impl<'f, M: Model> Harness<'f, M> {
    fn new(f: &'f Fuzzer<M>) -> Self {
        Harness {
            f,
            api: f.fmu.api,
            slots: (0..SLOTS).map(|_| None).collect(),
            blobs: Vec::new(),
            guid: CString::new(f.fmu.guid.clone()).unwrap(),
            stats: Stats::default(),
            trace: Vec::new(),
        }
    }

    fn fail(&self, what: String) -> ! {
        let tail: Vec<&String> = self.trace.iter().rev().take(40).collect();
        let mut lines: Vec<&str> = tail.iter().rev().map(|s| s.as_str()).collect();
        lines.push("^^^ last call");
        panic!("{what}\ncalls (last 40):\n  {}", lines.join("\n  "));
    }

    /// Compares a status with the expectation and the log with the status.
    /// Returns whether the call succeeded.
    fn check(&mut self, k: usize, fname: &str, got: fmi2Status, want: Expect) -> bool {
        self.stats.calls += 1;
        let msgs = self.slots[k]
            .as_ref()
            .map(|s| s.rec.take())
            .unwrap_or_default();
        self.trace
            .push(format!("[{k}] {fname} -> {got:?} (want {want:?})"));
        if got == fmi2Fatal || msgs.iter().any(|m| m.status == fmi2Fatal as i32) {
            self.fail(format!(
                "{fname} failed fatally (a contained panic?): {msgs:?}"
            ));
        }
        // A model that may refuse a step (`Fuzzer::may_discard`) returns
        // fmi2Discard where the step would otherwise succeed: StepFailed,
        // from which the table leads on.
        let step_ok = matches!(want, Expect::Ok | Expect::Either);
        if got == fmi2Discard && fname == "fmi2DoStep" && step_ok && self.f.may_discard {
            if !msgs.iter().any(|m| {
                m.status == fmi2Discard as i32 && m.text.starts_with(&format!("{fname}: "))
            }) {
                self.fail(format!(
                    "{fname} returned fmi2Discard without a message naming it: {msgs:?}"
                ));
            }
            self.stats.discards += 1;
            if let Some(s) = self.slots[k].as_mut() {
                s.x.s = State::StepFailed;
            }
            return false;
        }
        if want == Expect::Discard {
            if got != fmi2Discard {
                self.fail(format!(
                    "{fname} returned {got:?}, expected fmi2Discard; log: {msgs:?}"
                ));
            }
            if !msgs.iter().any(|m| {
                m.status == fmi2Discard as i32 && m.text.starts_with(&format!("{fname}: "))
            }) {
                self.fail(format!(
                    "{fname} returned fmi2Discard without a message naming it: {msgs:?}"
                ));
            }
            return false;
        }
        let ok = match (got, want) {
            (fmi2OK, Expect::Ok | Expect::Either) => true,
            // fmi2Warning is a success (FMI 2.0.4 §2.1.3: the computation
            // goes on) and must say why: a model may warn about odd input
            // values (Mechanoreception: a gauge-looking "absolute" pressure).
            (fmi2Warning, Expect::Ok | Expect::Either)
                if msgs.iter().any(|m| m.status == fmi2Warning as i32) =>
            {
                self.stats.warnings += 1;
                true
            }
            (fmi2Error, Expect::Err | Expect::Either) => false,
            _ => self.fail(format!(
                "{fname} returned {got:?}, expected {want:?}; log: {msgs:?}"
            )),
        };
        if want == Expect::Either {
            self.stats.either += 1;
        }
        let errors: Vec<_> = msgs
            .iter()
            .filter(|m| m.status == fmi2Error as i32)
            .collect();
        if ok {
            self.stats.ok += 1;
            if !errors.is_empty() {
                self.fail(format!(
                    "{fname} returned fmi2OK but logged errors: {errors:?}"
                ));
            }
        } else {
            self.stats.errors += 1;
            if !errors
                .iter()
                .any(|m| m.text.starts_with(&format!("{fname}: ")))
            {
                self.fail(format!(
                    "{fname} returned fmi2Error without a message naming it: {msgs:?}"
                ));
            }
            if let Some(s) = self.slots[k].as_mut() {
                s.x.s = State::Error;
            }
        }
        ok
    }

    fn slot(&self, k: usize) -> &Slot {
        self.slots[k].as_ref().expect("live slot")
    }
    fn x(&mut self, k: usize) -> &mut Expected {
        &mut self.slots[k].as_mut().expect("live slot").x
    }

    /// One call chosen by the input: about half of them the next step of a
    /// valid life cycle (otherwise random sequences sit in state Error and
    /// never get to stepping), the rest any call with any arguments.
    fn one(&mut self, b: &mut Bytes) {
        let op = b.byte() as usize;
        let k = b.below(SLOTS);
        if self.slots[k].is_none() {
            // Most calls need an instance: make one (the call itself is varied).
            self.instantiate(b, k);
            return;
        }
        if op >= 256 - 2 * N_OPS {
            self.any(b, k, op % N_OPS);
        } else {
            self.guided(b, k);
        }
    }

    /// The call a well-behaved importer would make next.
    fn guided(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let x = self.slot(k).x;
        match x.s {
            State::Instantiated => {
                if b.flag() {
                    self.simple(k, "fmi2EnterInitializationMode")
                } else {
                    let c = self.slot(k).c;
                    let stop = [None, Some(0.05), Some(10.0)][b.below(3)];
                    let got = unsafe {
                        (api.setup_experiment)(
                            c,
                            fmi2False,
                            0.0,
                            0.0,
                            stop.is_some() as i32,
                            stop.unwrap_or(0.0),
                        )
                    };
                    if self.check(k, "fmi2SetupExperiment", got, Expect::Ok) {
                        let x = self.x(k);
                        (x.start, x.t, x.stop) = (0.0, 0.0, stop);
                    }
                }
            }
            State::InitializationMode => self.simple(k, "fmi2ExitInitializationMode"),
            State::StepComplete => match b.below(8) {
                0 => self.get_state(b, k),
                1 => self.serialize(b, k),
                2 => self.set_state(b, k),
                3 => self.get(b, k, VarType::Real),
                _ => {
                    let c = self.slot(k).c;
                    self.fresh_inputs(b, k);
                    let h = self.f.fmu.step * [1.0, 0.3, 2.5, 10.0][b.below(4)];
                    let got = unsafe { (api.do_step)(c, x.t, h, fmi2True) };
                    let past_stop = x
                        .stop
                        .is_some_and(|s| x.t + h > s + 2.0 * TIME_TOL * s.abs().max(h));
                    let near_stop = x
                        .stop
                        .is_some_and(|s| x.t + h > s + 0.5 * TIME_TOL * s.abs().max(h));
                    let want = if past_stop {
                        Expect::Err
                    } else if near_stop || x.dt_changed {
                        Expect::Either
                    } else {
                        Expect::Ok
                    };
                    if self.check(k, "fmi2DoStep", got, want) {
                        self.stats.steps += 1;
                        self.x(k).t += h;
                    }
                }
            },
            State::StepFailed | State::Terminated | State::Error => {
                if b.flag() && !self.slot(k).states.is_empty() {
                    self.set_state(b, k)
                } else {
                    self.simple(k, "fmi2Reset")
                }
            }
            // Never entered: no step runs asynchronously, and a Fatal
            // status fails the check before.
            other => self.fail(format!("the model reached state {other:?}")),
        }
    }

    /// Any call, with arguments that are mostly wrong in some way.
    fn any(&mut self, b: &mut Bytes, k: usize, op: usize) {
        match op {
            0 => self.free(k),
            1 => self.set_debug_logging(b, k),
            2 => self.setup(b, k),
            3 => self.simple(k, "fmi2EnterInitializationMode"),
            4 => self.simple(k, "fmi2ExitInitializationMode"),
            5 => self.simple(k, "fmi2Terminate"),
            6 => self.simple(k, "fmi2Reset"),
            7 => self.get(b, k, VarType::Real),
            8 => self.get(b, k, VarType::Boolean),
            9 => self.get(b, k, VarType::Integer),
            10 => self.get(b, k, VarType::String),
            11 | 12 => self.set_real(b, k),
            13 => self.set_other(b, k),
            14..=16 => self.do_step(b, k),
            17 => self.get_state(b, k),
            18 => self.set_state(b, k),
            19 => self.free_state(b, k),
            20 => self.serialize(b, k),
            21 => self.deserialize(b, k),
            22 => self.status(b, k),
            _ => self.unsupported(b, k),
        }
    }

    fn instantiate(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let rec = Box::new(Recorder::default());
        let mut cb = rec.callbacks();
        let cb_kind = if b.rare() { 1 + b.below(2) } else { 0 };
        if cb_kind == 2 {
            cb.logger = None;
        }
        let guid_kind = if b.rare() { 1 + b.below(3) } else { 0 };
        let wrong_guid = c"{00000000-0000-0000-0000-000000000000}";
        let guid: *const c_char = match guid_kind {
            0 => self.guid.as_ptr(),
            1 => wrong_guid.as_ptr(),
            2 => c"".as_ptr(),
            _ => ptr::null(),
        };
        let name_kind = if b.rare() { 1 + b.below(2) } else { 0 };
        let bad_utf8: &CStr = c"\xff\xfeinstance";
        let name: *const c_char = match name_kind {
            0 => c"fuzzed instance".as_ptr(),
            1 => bad_utf8.as_ptr(),
            _ => ptr::null(),
        };
        let ty = if b.rare() {
            [fmi2ModelExchange, 7, -1][b.below(3)]
        } else {
            fmi2CoSimulation
        };
        let resources: *const c_char = match b.below(4) {
            0 => c"file:///nonexistent/resources".as_ptr(),
            1 => c"http://example.invalid/resources".as_ptr(),
            _ => ptr::null(),
        };
        let cbp: *const fmi2CallbackFunctions = if cb_kind == 1 { ptr::null() } else { &cb };
        let c = unsafe {
            (api.instantiate)(name, ty, guid, resources, cbp, fmi2False, b.flag() as i32)
        };
        let valid = cb_kind == 0 && guid_kind == 0 && name_kind == 0 && ty == fmi2CoSimulation;
        self.stats.calls += 1;
        self.trace.push(format!(
            "[{k}] (api.instantiate)(cb {cb_kind}, guid {guid_kind}, name {name_kind}, type {ty}) -> {c:p}"
        ));
        let msgs = rec.take();
        if valid == c.is_null() {
            self.fail(format!(
                "fmi2Instantiate: valid = {valid} but got {c:p}; log {msgs:?}"
            ));
        }
        if c.is_null() {
            self.stats.errors += 1;
            // With a logger, the refusal is explained through it.
            if cb_kind == 0 && !msgs.iter().any(|m| m.text.starts_with("fmi2Instantiate: ")) {
                self.fail(format!(
                    "fmi2Instantiate refused without a message: {msgs:?}"
                ));
            }
            return;
        }
        self.stats.ok += 1;
        self.stats.instances += 1;
        self.slots[k] = Some(Slot {
            c,
            rec,
            x: Expected::fresh(),
            states: Vec::new(),
            freed: Vec::new(),
        });
    }

    fn free(&mut self, k: usize) {
        let api = self.api;
        let slot = self.slots[k].take().expect("live slot");
        self.trace.push(format!(
            "[{k}] fmi2FreeInstance ({} states outstanding)",
            slot.states.len()
        ));
        self.stats.calls += 1;
        // Outstanding states go with the instance (§2.1.6).
        unsafe { (api.free_instance)(slot.c) };
    }

    fn set_debug_logging(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let names: [&CStr; 7] = [
            c"logEvents",
            c"logStatusWarning",
            c"logStatusError",
            c"logStatusFatal",
            c"logAll",
            c"logBogus",
            c"",
        ];
        let n = b.below(4);
        let mut cats: Vec<*const c_char> = Vec::new();
        let mut bad = false;
        for _ in 0..n {
            if b.rare() {
                cats.push(ptr::null());
                bad = true;
            } else {
                let i = b.below(names.len());
                bad |= i >= 5;
                cats.push(names[i].as_ptr());
            }
        }
        let null_array = n > 0 && b.rare();
        let p = if null_array {
            ptr::null()
        } else {
            cats.as_ptr()
        };
        let c = self.slot(k).c;
        let got = unsafe { (api.set_debug_logging)(c, b.flag() as i32, n, p) };
        let want = if bad || null_array {
            Expect::Err
        } else {
            Expect::Ok
        };
        self.check(k, "fmi2SetDebugLogging", got, want);
    }

    fn setup(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let start = pick_time(b);
        let stop = if b.flag() {
            Some(match b.below(5) {
                0 => start - 1.0,
                1 => f64::NAN,
                2 => start,
                _ => start + [0.01, 0.5, 2.0][b.below(3)],
            })
        } else {
            None
        };
        let x = self.slot(k).x;
        let c = self.slot(k).c;
        let got = unsafe {
            (api.setup_experiment)(
                c,
                b.flag() as i32,
                1e-6,
                start,
                stop.is_some() as i32,
                stop.unwrap_or(-7.0),
            )
        };
        let valid_times = start.is_finite() && stop.is_none_or(|s| s >= start);
        let want = if x.may(Function::SetupExperiment) && valid_times {
            Expect::Ok
        } else {
            Expect::Err
        };
        if self.check(k, "fmi2SetupExperiment", got, want) {
            let x = self.x(k);
            x.start = start;
            x.t = start;
            x.stop = stop;
        }
    }

    fn simple(&mut self, k: usize, fname: &'static str) {
        let api = self.api;
        let x = self.slot(k).x;
        let c = self.slot(k).c;
        let (got, want) = unsafe {
            match fname {
                "fmi2EnterInitializationMode" => (
                    (api.enter_initialization_mode)(c),
                    if x.s == State::Instantiated {
                        Expect::Ok
                    } else {
                        Expect::Err
                    },
                ),
                "fmi2ExitInitializationMode" => (
                    (api.exit_initialization_mode)(c),
                    match (x.s, x.params_changed) {
                        (State::InitializationMode, false) => Expect::Ok,
                        (State::InitializationMode, true) => Expect::Either,
                        _ => Expect::Err,
                    },
                ),
                "fmi2Terminate" => (
                    (api.terminate)(c),
                    if x.may(Function::Terminate) {
                        Expect::Ok
                    } else {
                        Expect::Err
                    },
                ),
                _ => (
                    (api.reset)(c),
                    if x.may(Function::Reset) {
                        Expect::Ok
                    } else {
                        Expect::Err
                    },
                ),
            }
        };
        if self.check(k, fname, got, want) {
            let x = self.x(k);
            match fname {
                "fmi2EnterInitializationMode" => {
                    x.s = State::InitializationMode;
                    x.t = x.start;
                }
                "fmi2ExitInitializationMode" => x.s = State::StepComplete,
                "fmi2Terminate" => x.s = State::Terminated,
                _ => *x = Expected::fresh(),
            }
        }
    }

    /// Arrays of value references with the NULL variants.
    fn vr_array(&self, b: &mut Bytes, ty: VarType) -> (Vec<u32>, bool, bool) {
        let n = b.below(5);
        let vrs: Vec<u32> = (0..n).map(|_| self.f.pick_vr(b, ty)).collect();
        let null_vr = n > 0 && b.rare();
        let null_val = n > 0 && b.rare();
        (vrs, null_vr, null_val)
    }

    /// Sets every Real input to a value near its start value (as a
    /// well-behaved importer would; one input byte each), which must succeed.
    fn fresh_inputs(&mut self, b: &mut Bytes, k: usize) {
        let n = self.f.fmu.inputs.iter().filter_map(real_input).count();
        let u: Vec<f64> = (0..n).map(|_| b.byte() as f64 / 255.0).collect();
        let (vrs, vals) = self.f.inputs_near_start(&u);
        if vrs.is_empty() {
            return;
        }
        let c = self.slot(k).c;
        let got = unsafe { (self.api.set_real)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) };
        self.check(k, "fmi2SetReal", got, Expect::Ok);
    }

    fn all_of_type(&self, vrs: &[u32], ty: VarType) -> bool {
        vrs.iter()
            .all(|vr| self.f.var(*vr).is_some_and(|v| v.var_type() == ty))
    }

    fn get(&mut self, b: &mut Bytes, k: usize, ty: VarType) {
        let api = self.api;
        /// The output array the call gets: `out`, or NULL when the case asks for it.
        fn out_ptr<T>(out: &mut [T], null: bool) -> *mut T {
            if null {
                ptr::null_mut()
            } else {
                out.as_mut_ptr()
            }
        }
        let (vrs, null_vr, null_val) = self.vr_array(b, ty);
        let n = vrs.len();
        let vp = if null_vr { ptr::null() } else { vrs.as_ptr() };
        let c = self.slot(k).c;
        let x = self.slot(k).x;
        let (fname, got) = unsafe {
            match ty {
                VarType::Real => {
                    let mut out = vec![0.0f64; n];
                    let op = out_ptr(&mut out, null_val);
                    ("fmi2GetReal", (api.get_real)(c, vp, n, op))
                }
                VarType::Integer => {
                    let mut out = vec![0i32; n];
                    let op = out_ptr(&mut out, null_val);
                    ("fmi2GetInteger", (api.get_integer)(c, vp, n, op))
                }
                VarType::Boolean => {
                    let mut out = vec![7i32; n];
                    let op = out_ptr(&mut out, null_val);
                    let s = (api.get_boolean)(c, vp, n, op);
                    if s == fmi2OK && !out.iter().all(|v| *v == fmi2True || *v == fmi2False) {
                        self.fail(format!("fmi2GetBoolean wrote non-boolean values {out:?}"));
                    }
                    ("fmi2GetBoolean", s)
                }
                VarType::String => {
                    let mut out = vec![ptr::null(); n];
                    let op = out_ptr(&mut out, null_val);
                    ("fmi2GetString", (api.get_string)(c, vp, n, op))
                }
            }
        };
        let want =
            if x.may(Function::GetVariables) && !null_vr && !null_val && self.all_of_type(&vrs, ty)
            {
                Expect::Ok
            } else {
                Expect::Err
            };
        self.check(k, fname, got, want);
    }

    /// The expectation of a set call given the targets and their values
    /// (`None`: no range for this type). Updates the parameter flags on success.
    fn set_expectation(
        &self,
        k: usize,
        vrs: &[u32],
        values: &[Option<f64>],
        ty: VarType,
    ) -> (Expect, bool, bool) {
        let x = self.slot(k).x;
        if !x.may(Function::SetVariables) || !self.all_of_type(vrs, ty) {
            return (Expect::Err, false, false);
        }
        let mut params = false;
        let mut changed = false;
        let mut dt = false;
        for (vr, val) in vrs.iter().zip(values) {
            let v = self.f.var(*vr).expect("checked above");
            if v.settable(x.s).is_err() {
                return (Expect::Err, false, false);
            }
            if let Some(val) = val {
                if v.check_range(*val).is_err() {
                    return (Expect::Err, false, false);
                }
                if v.causality == Causality::Parameter {
                    params = true;
                    let same = val.to_bits() == self.f.start_value(v).to_bits();
                    changed |= !same;
                    dt |= self.f.limit.is_some_and(|l| l.parameter == v.name) && !same;
                }
            } else if v.causality == Causality::Parameter {
                params = true;
                changed = true;
            }
        }
        let want = if x.s == State::StepComplete && params {
            Expect::Either
        } else {
            Expect::Ok
        };
        (want, changed, dt)
    }

    fn set_real(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let (vrs, null_vr, null_val) = self.vr_array(b, VarType::Real);
        let vals: Vec<f64> = vrs.iter().map(|vr| self.f.pick_real(b, *vr)).collect();
        let c = self.slot(k).c;
        let got = unsafe {
            (api.set_real)(
                c,
                if null_vr { ptr::null() } else { vrs.as_ptr() },
                vrs.len(),
                if null_val { ptr::null() } else { vals.as_ptr() },
            )
        };
        let opt: Vec<Option<f64>> = vals.iter().map(|v| Some(*v)).collect();
        let (mut want, changed, dt) = self.set_expectation(k, &vrs, &opt, VarType::Real);
        if null_vr || null_val {
            want = Expect::Err;
        }
        let before = self.slot(k).x.s;
        if self.check(k, "fmi2SetReal", got, want) && before != State::StepComplete {
            let x = self.x(k);
            x.params_changed |= changed;
            x.dt_changed |= dt;
        }
    }

    /// fmi2SetInteger / fmi2SetBoolean / fmi2SetString.
    fn set_other(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let c = self.slot(k).c;
        let which = b.below(3);
        let ty = [VarType::Integer, VarType::Boolean, VarType::String][which];
        let (vrs, null_vr, null_val) = self.vr_array(b, ty);
        let n = vrs.len();
        let vp = if null_vr { ptr::null() } else { vrs.as_ptr() };
        let (fname, got, values) = unsafe {
            match ty {
                VarType::Integer => {
                    let vals: Vec<i32> = (0..n)
                        .map(|_| [0, 1, 2, 3, -1, i32::MAX, i32::MIN][b.below(7)])
                        .collect();
                    let p = if null_val { ptr::null() } else { vals.as_ptr() };
                    let got = (api.set_integer)(c, vp, n, p);
                    (
                        "fmi2SetInteger",
                        got,
                        vals.iter().map(|v| Some(*v as f64)).collect::<Vec<_>>(),
                    )
                }
                VarType::Boolean => {
                    // Any non-zero fmi2Boolean is true.
                    let vals: Vec<i32> = (0..n).map(|_| [0, 1, 2, -1][b.below(4)]).collect();
                    let p = if null_val { ptr::null() } else { vals.as_ptr() };
                    let got = (api.set_boolean)(c, vp, n, p);
                    let as_num = vals.iter().map(|v| Some((*v != 0) as i32 as f64)).collect();
                    ("fmi2SetBoolean", got, as_num)
                }
                _ => {
                    let vals: Vec<*const c_char> = (0..n).map(|_| c"text".as_ptr()).collect();
                    let p = if null_val { ptr::null() } else { vals.as_ptr() };
                    (
                        "fmi2SetString",
                        (api.set_string)(c, vp, n, p),
                        vec![None; n],
                    )
                }
            }
        };
        let (mut want, changed, dt) = self.set_expectation(k, &vrs, &values, ty);
        if null_vr || null_val {
            want = Expect::Err;
        }
        let before = self.slot(k).x.s;
        if self.check(k, fname, got, want) && before != State::StepComplete {
            let x = self.x(k);
            x.params_changed |= changed;
            x.dt_changed |= dt;
        }
    }

    fn do_step(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let x = self.slot(k).x;
        let h = self.f.pick_step(b);
        let tc = match b.below(8) {
            0 => x.t + 1e-6 * x.t.abs().max(h.abs()).max(1.0),
            1 => x.t - 1e-6 * x.t.abs().max(h.abs()).max(1.0),
            2 => f64::NAN,
            _ => x.t,
        };
        // Fresh inputs now and then, so that the outputs move.
        if x.may(Function::SetVariables) && b.flag() {
            self.fresh_inputs(b, k);
        }
        let c = self.slot(k).c;
        let got = unsafe { (api.do_step)(c, tc, h, fmi2True) };
        let tol = TIME_TOL * x.t.abs().max(h);
        let mut want = Expect::Ok;
        if x.s != State::StepComplete || !(h > 0.0 && h.is_finite()) || !((tc - x.t).abs() <= tol) {
            want = Expect::Err;
        } else {
            let end = x.t + h;
            if let Some(stop) = x.stop {
                let scale = stop.abs().max(h);
                if end > stop + 2.0 * TIME_TOL * scale {
                    want = Expect::Err;
                } else if end > stop + 0.5 * TIME_TOL * scale {
                    want = Expect::Either;
                }
            }
            if let Some(limit) = self.f.limit.filter(|_| want != Expect::Err) {
                let ticks = h / limit.period;
                if x.dt_changed {
                    want = Expect::Either;
                } else if ticks > 1.01 * limit.max_ticks {
                    want = Expect::Err;
                } else if ticks > 0.99 * limit.max_ticks {
                    want = Expect::Either;
                }
            }
        }
        if self.check(k, "fmi2DoStep", got, want) {
            self.stats.steps += 1;
            self.x(k).t += h;
        }
    }

    /// A state pointer: NULL, one of this instance's live states, a freed
    /// one, or another instance's.
    fn pick_state(&self, b: &mut Bytes, k: usize) -> fmi2FMUstate {
        let slot = self.slot(k);
        match b.below(8) {
            0 => ptr::null_mut(),
            1 => slot.freed.last().copied().unwrap_or(ptr::null_mut()),
            2 => {
                let others: Vec<fmi2FMUstate> = self
                    .slots
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != k)
                    .flat_map(|(_, s)| s.iter().flat_map(|s| s.states.iter().map(|(p, _)| *p)))
                    .collect();
                if others.is_empty() {
                    ptr::null_mut()
                } else {
                    others[b.below(others.len())]
                }
            }
            _ => {
                if slot.states.is_empty() {
                    ptr::null_mut()
                } else {
                    slot.states[b.below(slot.states.len())].0
                }
            }
        }
    }

    fn live(&self, k: usize, p: fmi2FMUstate) -> Option<usize> {
        self.slot(k).states.iter().position(|(q, _)| *q == p)
    }

    fn get_state(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let reuse = if b.flag() {
            self.pick_state(b, k)
        } else {
            ptr::null_mut()
        };
        let null_slot = b.rare();
        let mut p = reuse;
        let c = self.slot(k).c;
        let got =
            unsafe { (api.get_fmu_state)(c, if null_slot { ptr::null_mut() } else { &mut p }) };
        let target = self.live(k, reuse);
        let want = if null_slot || (!reuse.is_null() && target.is_none()) {
            Expect::Err
        } else {
            Expect::Ok
        };
        let x = self.slot(k).x;
        if self.check(k, "fmi2GetFMUstate", got, want) {
            let slot = self.slots[k].as_mut().unwrap();
            match target {
                Some(i) => {
                    if p != reuse {
                        self.fail(format!(
                            "fmi2GetFMUstate did not reuse {reuse:p} (gave {p:p})"
                        ));
                    }
                    slot.states[i].1 = x;
                }
                None => {
                    slot.freed.retain(|q| *q != p);
                    slot.states.push((p, x));
                }
            }
        } else if p != reuse {
            self.fail(format!(
                "a failed fmi2GetFMUstate changed the importer's pointer to {p:p}"
            ));
        }
    }

    fn set_state(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let p = self.pick_state(b, k);
        let c = self.slot(k).c;
        let got = unsafe { (api.set_fmu_state)(c, p) };
        let target = self.live(k, p);
        let want = if target.is_some() {
            Expect::Ok
        } else {
            Expect::Err
        };
        if self.check(k, "fmi2SetFMUstate", got, want) {
            let held = self.slot(k).states[target.unwrap()].1;
            *self.x(k) = held;
        }
    }

    fn free_state(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let p0 = self.pick_state(b, k);
        let null_slot = b.rare();
        let mut p = p0;
        let c = self.slot(k).c;
        let got =
            unsafe { (api.free_fmu_state)(c, if null_slot { ptr::null_mut() } else { &mut p }) };
        let target = self.live(k, p0);
        // Freeing through a NULL fmi2FMUstate* or a NULL state is a no-op.
        let want = if null_slot || p0.is_null() || target.is_some() {
            Expect::Ok
        } else {
            Expect::Err
        };
        if self.check(k, "fmi2FreeFMUstate", got, want) {
            if let Some(i) = target.filter(|_| !null_slot) {
                if !p.is_null() {
                    self.fail(format!("fmi2FreeFMUstate left the pointer {p:p} set"));
                }
                let slot = self.slots[k].as_mut().unwrap();
                slot.states.remove(i);
                slot.freed.push(p0);
            }
        }
    }

    fn serialize(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let p = self.pick_state(b, k);
        let target = self.live(k, p);
        let c = self.slot(k).c;
        let mut size = 0usize;
        let got = unsafe {
            (api.serialized_fmu_state_size)(
                c,
                p,
                if b.rare() { ptr::null_mut() } else { &mut size },
            )
        };
        let want = if target.is_some() && size > 0 {
            Expect::Ok
        } else {
            Expect::Err
        };
        if !self.check(k, "fmi2SerializedFMUstateSize", got, want) {
            return;
        }
        let delta = if b.rare() {
            [-1isize, 1][b.below(2)]
        } else {
            0
        };
        let len = (size as isize + delta) as usize;
        let mut buf = vec![0u8; len];
        let null_buf = b.rare();
        let bp = if null_buf {
            ptr::null_mut()
        } else {
            buf.as_mut_ptr() as *mut fmi2Byte
        };
        let got = unsafe { (api.serialize_fmu_state)(c, p, bp, len) };
        let want = if delta == 0 && !null_buf {
            Expect::Ok
        } else {
            Expect::Err
        };
        if self.check(k, "fmi2SerializeFMUstate", got, want) {
            let holds = self.slot(k).states[target.unwrap()].1;
            if self.blobs.len() > 16 {
                self.blobs.remove(0);
            }
            self.blobs.push(Blob { bytes: buf, holds });
        }
    }

    /// A valid blob, or one damaged in a way the envelope must catch.
    fn damaged(&self, b: &mut Bytes, good: &[u8]) -> (Vec<u8>, bool) {
        let mut v = good.to_vec();
        match b.below(10) {
            0 => {
                let n = b.below(v.len());
                v.truncate(n);
            }
            1 => {
                let i = b.below(v.len().min(256));
                v[i] ^= 1 << b.below(8);
            }
            2 => v = (0..b.below(64)).map(|_| b.byte()).collect(),
            3..=6 => {
                // One of the damages the conformance suite tries, each of
                // which only one check of the envelope or payload catches.
                let mut all = crate::blob::damages(good);
                v = all.swap_remove(b.below(all.len())).bytes;
            }
            _ => return (v, true),
        }
        (v, false)
    }

    fn deserialize(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let (bytes, valid, holds) = if self.blobs.is_empty() || b.rare() {
            (vec![0u8; b.below(40)], false, None)
        } else {
            let blob = self.blobs[b.below(self.blobs.len())].clone();
            let (v, valid) = self.damaged(b, &blob.bytes);
            (v, valid, Some(blob.holds))
        };
        let existing = if b.flag() {
            self.pick_state(b, k)
        } else {
            ptr::null_mut()
        };
        let target = self.live(k, existing);
        let null_bytes = !bytes.is_empty() && b.rare();
        let mut p = existing;
        let c = self.slot(k).c;
        let got = unsafe {
            (api.de_serialize_fmu_state)(
                c,
                if null_bytes {
                    ptr::null()
                } else {
                    bytes.as_ptr() as *const fmi2Byte
                },
                bytes.len(),
                &mut p,
            )
        };
        let want = if valid && !null_bytes && (existing.is_null() || target.is_some()) {
            Expect::Ok
        } else {
            Expect::Err
        };
        if self.check(k, "fmi2DeSerializeFMUstate", got, want) {
            let holds = holds.expect("valid blob");
            let slot = self.slots[k].as_mut().unwrap();
            match target {
                Some(i) => slot.states[i].1 = holds,
                None => {
                    slot.freed.retain(|q| *q != p);
                    slot.states.push((p, holds));
                }
            }
        } else if p != existing {
            self.fail(format!(
                "a failed fmi2DeSerializeFMUstate changed the pointer to {p:p}"
            ));
        }
    }

    fn status(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let x = self.slot(k).x;
        let c = self.slot(k).c;
        let kind = [
            fmi2DoStepStatus,
            fmi2PendingStatus,
            fmi2LastSuccessfulTime,
            fmi2Terminated,
            9,
        ][b.below(5)];
        let null_out = b.rare();
        // Refused with fmi2Error when the call is broken (NULL out pointer)
        // or out of sequence; else delivered, or fmi2Discard if this slave
        // cannot deliver that kind through that getter.
        let want = |delivered: bool, null_out: bool| {
            if null_out || !x.may(Function::GetStatus) {
                Expect::Err
            } else if delivered {
                Expect::Ok
            } else {
                Expect::Discard
            }
        };
        match b.below(5) {
            0 => {
                let mut v = 0.0;
                let got = unsafe {
                    (api.get_real_status)(c, kind, if null_out { ptr::null_mut() } else { &mut v })
                };
                if self.check(
                    k,
                    "fmi2GetRealStatus",
                    got,
                    want(kind == fmi2LastSuccessfulTime, null_out),
                ) && !((v - x.t).abs() <= 1e-12 * x.t.abs().max(1.0))
                {
                    self.fail(format!("fmi2LastSuccessfulTime = {v}, expected {}", x.t));
                }
            }
            1 => {
                let mut v = 7;
                let got = unsafe {
                    (api.get_boolean_status)(
                        c,
                        kind,
                        if null_out { ptr::null_mut() } else { &mut v },
                    )
                };
                if self.check(
                    k,
                    "fmi2GetBooleanStatus",
                    got,
                    want(kind == fmi2Terminated, null_out),
                ) && v != fmi2False
                {
                    self.fail(format!(
                        "fmi2Terminated = {v}: the models checked here never ask to stop"
                    ));
                }
            }
            2 => {
                let mut v = 0;
                let got = unsafe { (api.get_status)(c, kind, &mut v) };
                self.check(k, "fmi2GetStatus", got, want(false, false));
            }
            3 => {
                let mut v = 0;
                let got = unsafe { (api.get_integer_status)(c, kind, &mut v) };
                self.check(k, "fmi2GetIntegerStatus", got, want(false, false));
            }
            _ => {
                let mut v = ptr::null();
                let got = unsafe { (api.get_string_status)(c, kind, &mut v) };
                self.check(k, "fmi2GetStringStatus", got, want(false, false));
            }
        }
    }

    /// Capabilities the FMU does not have, and calls on a NULL component.
    fn unsupported(&mut self, b: &mut Bytes, k: usize) {
        let api = self.api;
        let c = self.slot(k).c;
        let vr = [self.f.fmu.real_outputs[0]];
        let input = self.f.fmu.inputs.first().map_or(0, |i| match *i {
            Input::Real { vr, .. } | Input::Integer { vr, .. } | Input::Boolean { vr, .. } => vr,
        });
        let order = [1i32];
        let mut val = [0.0f64];
        unsafe {
            match b.below(5) {
                0 => {
                    let got = (api.get_directional_derivative)(
                        c,
                        vr.as_ptr(),
                        1,
                        [input].as_ptr(),
                        1,
                        val.as_ptr(),
                        val.as_mut_ptr(),
                    );
                    self.check(k, "fmi2GetDirectionalDerivative", got, Expect::Err);
                }
                1 => {
                    let got = (api.set_real_input_derivatives)(
                        c,
                        [input].as_ptr(),
                        1,
                        order.as_ptr(),
                        val.as_ptr(),
                    );
                    self.check(k, "fmi2SetRealInputDerivatives", got, Expect::Err);
                }
                2 => {
                    let got = (api.get_real_output_derivatives)(
                        c,
                        vr.as_ptr(),
                        1,
                        order.as_ptr(),
                        val.as_mut_ptr(),
                    );
                    self.check(k, "fmi2GetRealOutputDerivatives", got, Expect::Err);
                }
                3 => {
                    let got = (api.cancel_step)(c);
                    self.check(k, "fmi2CancelStep", got, Expect::Err);
                }
                _ => {
                    // No instance: an error, and no instance's state changes.
                    self.stats.calls += 1;
                    let got = (api.do_step)(ptr::null_mut(), 0.0, self.f.fmu.step, fmi2True);
                    self.trace.push(format!("fmi2DoStep(NULL) -> {got:?}"));
                    if got != fmi2Error {
                        self.fail(format!("fmi2DoStep(NULL component) returned {got:?}"));
                    }
                    self.stats.errors += 1;
                }
            }
        }
    }

    /// A fixed valid run: set-up (stop time 200 default steps),
    /// initialization, 60 steps of one to three default steps with changing
    /// inputs; all Real and Boolean outputs as bits after each step.
    fn valid_run(&mut self, k: usize) -> Vec<u64> {
        let api = self.api;
        let c = self.slot(k).c;
        let mut out = Vec::new();
        unsafe {
            let ok = |me: &mut Self, s: fmi2Status, f: &str| {
                if s != fmi2OK {
                    let msgs = me.slot(k).rec.all();
                    me.fail(format!("valid run: {f} returned {s:?}: {msgs:?}"));
                }
            };
            ok(
                self,
                (api.setup_experiment)(c, fmi2False, 0.0, 0.0, fmi2True, 200.0 * self.f.fmu.step),
                "fmi2SetupExperiment",
            );
            ok(
                self,
                (api.enter_initialization_mode)(c),
                "fmi2EnterInitializationMode",
            );
            ok(
                self,
                (api.exit_initialization_mode)(c),
                "fmi2ExitInitializationMode",
            );
            let reals: Vec<u32> = self
                .f
                .vars_of(VarType::Real)
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .map(|v| v.vr)
                .collect();
            let bools: Vec<u32> = self
                .f
                .vars_of(VarType::Boolean)
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .map(|v| v.vr)
                .collect();
            let first_bool = self.f.fmu.inputs.iter().find_map(|i| match *i {
                Input::Boolean { vr, .. } => Some(vr),
                _ => None,
            });
            let mut t = 0.0;
            for j in 0..60 {
                let u = [
                    (0.1 * j as f64).sin().abs(),
                    0.5 + 0.5 * (0.07 * j as f64).sin(),
                ];
                let (vrs, vals) = self.f.inputs_near_start(&u);
                ok(
                    self,
                    (api.set_real)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()),
                    "fmi2SetReal",
                );
                if let Some(vr) = first_bool {
                    ok(
                        self,
                        (api.set_boolean)(c, &vr, 1, &((j % 5 != 0) as fmi2Boolean)),
                        "fmi2SetBoolean",
                    );
                }
                let h = self.f.fmu.step * (1 + j % 3) as f64;
                ok(self, (api.do_step)(c, t, h, fmi2True), "fmi2DoStep");
                t += h;
                let mut r = vec![0.0; reals.len()];
                ok(
                    self,
                    (api.get_real)(c, reals.as_ptr(), reals.len(), r.as_mut_ptr()),
                    "fmi2GetReal",
                );
                let mut bo = vec![0; bools.len()];
                ok(
                    self,
                    (api.get_boolean)(c, bools.as_ptr(), bools.len(), bo.as_mut_ptr()),
                    "fmi2GetBoolean",
                );
                out.extend(r.iter().map(|x| x.to_bits()));
                out.extend(bo.iter().map(|x| *x as u64));
            }
        }
        out
    }

    /// After fmi2Reset, whatever happened before, a valid run gives the
    /// outputs of a fresh instance.
    fn reset_check(&mut self) {
        let api = self.api;
        // The fresh instance's run is the same for every input: made once.
        let f = self.f;
        let reference = f.reference.get_or_init(|| {
            let mut fresh = Harness::new(f);
            fresh.instantiate(&mut Bytes::new(&[]), 0);
            let r = fresh.valid_run(0);
            fresh.finish();
            r
        });
        for k in 0..SLOTS {
            if self.slots[k].is_none() {
                continue;
            }
            self.trace.push(format!("[{k}] reset check"));
            let c = self.slot(k).c;
            let got = unsafe { (api.reset)(c) };
            self.check(k, "fmi2Reset", got, Expect::Ok);
            // Debug logging may have been switched on by the sequence; events
            // then flow, but must not change any output.
            let run = self.valid_run(k);
            if run != *reference {
                let at = run.iter().zip(reference).position(|(a, b)| a != b);
                self.fail(format!("after fmi2Reset the valid run differs from a fresh instance's (first at word {at:?})"));
            }
        }
    }

    fn finish(&mut self) {
        let api = self.api;
        for k in 0..SLOTS {
            if let Some(slot) = self.slots[k].take() {
                unsafe { (api.free_instance)(slot.c) };
            }
        }
    }
}

impl<M: Model> Drop for Harness<'_, M> {
    fn drop(&mut self) {
        // Also on a failed check, so that a fuzzer's leak report points at
        // the FMU and not at the harness.
        self.finish();
    }
}
