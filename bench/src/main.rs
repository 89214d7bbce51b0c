//! `mechano-bench`: what one estimator step costs, measured several ways in one run.
//!
//! ```text
//! cargo run --release -p mechanoreception-bench -- [--quick] [--out PATH]
//! ```
//! (or `scripts/bench.sh [--quick]`). It replays the recorded grasp
//! `capi/examples/data/grasp.csv` (1701 samples at 1 kHz) and measures:
//! - ns per `Estimator::step`, f64 and f32: the median over batches of one
//!   full replay each (reset in between, not timed);
//! - ns per step through the C API (`mech_estimator_step`);
//! - ns per `fmi2DoStep` of one internal period (1 ms) through the C ABI of
//!   `target/release/libmechanoreception.so` (dlopen), with and without the
//!   `fmi2SetReal`/`fmi2SetBoolean` of the inputs; skipped with a message if the
//!   shared object is missing;
//! - heap allocations per step (this binary's global allocator counts them);
//! - instructions per step under `valgrind --tool=callgrind`: this binary runs
//!   its own step loop with N and with 0 steps; the difference over N removes
//!   the set-up;
//! - the NumPy peer (`bench/numpy_peer.py`, run with `$PYTHON` or `python3`):
//!   its ns per step, and the largest difference of its y and F_e from the
//!   Rust step on the whole recording (it must be the same computation: ≤ 1e-9).
//!
//! It writes `target/bench/report.md`. `--quick` runs a few batches of each
//! only to prove the machinery works; its numbers are not meant to be judged.
//! This is a measurement, not a test: it fails only when something cannot be
//! measured correctly (the NumPy peer disagreeing, a library refusing to load).
use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use estimator::{Estimator, Input, Params};
use mechanoreception_bench::{load_recording, recording_path};

/// Counts every allocation of this process (the dlopened FMU has its own allocator).
struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.realloc(ptr, layout, new)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Median ns per sample over `batches` replays; `replay` runs one and returns the samples done.
fn time_per_step(
    batches: usize,
    mut prepare: impl FnMut(),
    mut replay: impl FnMut() -> usize,
) -> f64 {
    prepare();
    replay(); // warm caches and branch predictors
    let mut per = Vec::with_capacity(batches);
    for _ in 0..batches {
        prepare();
        let t0 = Instant::now();
        let n = replay();
        per.push(t0.elapsed().as_nanos() as f64 / n as f64);
    }
    median(per)
}

/// Medians of two figures timed in alternating batches, and the median of
/// their per-batch ratio b/a: on a shared machine a load that comes and goes
/// then falls on both, where two runs one after the other can differ by half.
struct Pair {
    a: f64,
    b: f64,
    ratio: f64,
}

fn time_pair(
    batches: usize,
    mut a: impl FnMut() -> std::time::Duration,
    mut b: impl FnMut() -> std::time::Duration,
    n: usize,
) -> Pair {
    let ns = |d: std::time::Duration| d.as_nanos() as f64 / n as f64;
    a();
    b(); // warm caches and branch predictors
    let (mut va, mut vb, mut vr) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..batches {
        // Alternate the order too, so neither always runs on a warmer cache.
        let (x, y) = if k % 2 == 0 {
            let x = ns(a());
            (x, ns(b()))
        } else {
            let y = ns(b());
            (ns(a()), y)
        };
        va.push(x);
        vb.push(y);
        vr.push(y / x);
    }
    Pair {
        a: median(va),
        b: median(vb),
        ratio: median(vr),
    }
}

// ---------------------------------------------------------------------------
// The FMU through its C ABI.

/// fmi2CallbackLogger is C-variadic; stable Rust cannot define one. The FMI
/// layer calls it as (env, name, status, category, "%s", text), which on the
/// System V x86-64 and AArch64 Linux ABIs arrives exactly as this six-argument
/// function expects (the same trick as the `conformance` crate's FMI 2.0 recorder).
unsafe extern "C" fn logger(
    _env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    _category: *const c_char,
    _format: *const c_char,
    text: *const c_char,
) {
    if status >= 2 && !text.is_null() {
        eprintln!(
            "FMU (status {status}): {}",
            CStr::from_ptr(text).to_string_lossy()
        );
    }
}

type VariadicLogger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

#[repr(C)]
struct Callbacks {
    logger: Option<VariadicLogger>,
    allocate: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    env: *mut c_void,
}

type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const Callbacks,
    c_int,
    c_int,
) -> *mut c_void;
type Setup = unsafe extern "C" fn(*mut c_void, c_int, f64, f64, c_int, f64) -> c_int;
type Simple = unsafe extern "C" fn(*mut c_void) -> c_int;
type SetReal = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> c_int;
type SetBool = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const c_int) -> c_int;
type DoStep = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;
type Free = unsafe extern "C" fn(*mut c_void);

/// One instance of the FMU, initialised, at t = 0.
struct Fmu {
    _lib: *mut c_void,
    comp: *mut c_void,
    set_real: SetReal,
    set_bool: SetBool,
    do_step: DoStep,
    free: Free,
    reset: Simple,
    setup: Setup,
    enter: Simple,
    exit: Simple,
    t: f64,
    _callbacks: Box<Callbacks>,
}

/// Value references of the model description: P1, P2 (Real), the valves (Boolean).
const VR_P: [u32; 2] = [0, 1];
const VR_VALVES: [u32; 2] = [2, 3];

unsafe fn sym<T: Copy>(lib: *mut c_void, name: &str) -> Result<T, String> {
    let c = CString::new(name).unwrap();
    let p = libc::dlsym(lib, c.as_ptr());
    if p.is_null() {
        return Err(format!("symbol {name} missing"));
    }
    Ok(std::mem::transmute_copy::<*mut c_void, T>(&p))
}

/// The GUID the FMU checks, from its model description.
fn guid() -> Result<String, String> {
    let md = std::fs::read_to_string(root().join("fmu/modelDescription.xml"))
        .map_err(|e| format!("fmu/modelDescription.xml: {e}"))?;
    let start = md
        .find("guid=\"")
        .ok_or("no guid in modelDescription.xml")?
        + 6;
    let end = md[start..].find('"').ok_or("unterminated guid")? + start;
    Ok(md[start..end].to_string())
}

impl Fmu {
    fn open(so: &Path) -> Result<Fmu, String> {
        unsafe {
            let path = CString::new(so.to_str().unwrap()).unwrap();
            let lib = libc::dlopen(path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL);
            if lib.is_null() {
                let e = CStr::from_ptr(libc::dlerror())
                    .to_string_lossy()
                    .into_owned();
                return Err(format!("dlopen {}: {e}", so.display()));
            }
            let instantiate: Instantiate = sym(lib, "fmi2Instantiate")?;
            let callbacks = Box::new(Callbacks {
                logger: Some(std::mem::transmute::<
                    unsafe extern "C" fn(
                        *mut c_void,
                        *const c_char,
                        c_int,
                        *const c_char,
                        *const c_char,
                        *const c_char,
                    ),
                    VariadicLogger,
                >(logger)),
                allocate: None,
                free: None,
                step_finished: None,
                env: std::ptr::null_mut(),
            });
            let res_dir = std::env::temp_dir().join("mechano-bench-resources");
            std::fs::create_dir_all(&res_dir).map_err(|e| e.to_string())?;
            let res = CString::new(format!("file://{}", res_dir.display())).unwrap();
            let g = CString::new(guid()?).unwrap();
            let name = c"bench";
            // fmi2CoSimulation = 1, visible = false, loggingOn = false.
            let comp = instantiate(
                name.as_ptr(),
                1,
                g.as_ptr(),
                res.as_ptr(),
                &*callbacks,
                0,
                0,
            );
            if comp.is_null() {
                return Err("fmi2Instantiate returned NULL".into());
            }
            let mut f = Fmu {
                _lib: lib,
                comp,
                set_real: sym(lib, "fmi2SetReal")?,
                set_bool: sym(lib, "fmi2SetBoolean")?,
                do_step: sym(lib, "fmi2DoStep")?,
                free: sym(lib, "fmi2FreeInstance")?,
                reset: sym(lib, "fmi2Reset")?,
                setup: sym(lib, "fmi2SetupExperiment")?,
                enter: sym(lib, "fmi2EnterInitializationMode")?,
                exit: sym(lib, "fmi2ExitInitializationMode")?,
                t: 0.0,
                _callbacks: callbacks,
            };
            f.initialise()?;
            Ok(f)
        }
    }

    fn initialise(&mut self) -> Result<(), String> {
        unsafe {
            let ok = (self.setup)(self.comp, 0, 0.0, 0.0, 0, 0.0) == 0
                && (self.enter)(self.comp) == 0
                && (self.exit)(self.comp) == 0;
            self.t = 0.0;
            if ok {
                Ok(())
            } else {
                Err("FMU initialisation failed".into())
            }
        }
    }

    /// Back to t = 0 (fmi2Reset and initialisation again).
    fn restart(&mut self) {
        unsafe {
            assert_eq!((self.reset)(self.comp), 0, "fmi2Reset");
        }
        self.initialise().unwrap();
    }

    #[inline]
    fn set_inputs(&mut self, i: &Input<f64>) {
        unsafe {
            let p = [i.p1, i.p2];
            let v = [i.valve_inflate as c_int, i.valve_exhaust as c_int];
            let a = (self.set_real)(self.comp, VR_P.as_ptr(), 2, p.as_ptr());
            let b = (self.set_bool)(self.comp, VR_VALVES.as_ptr(), 2, v.as_ptr());
            debug_assert!(a == 0 && b == 0);
            black_box((a, b));
        }
    }

    #[inline]
    fn do_step(&mut self, h: f64) {
        unsafe {
            let s = (self.do_step)(self.comp, self.t, h, 1);
            debug_assert_eq!(s, 0);
            black_box(s);
        }
        self.t += h;
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { (self.free)(self.comp) };
    }
}

fn fmu_path() -> PathBuf {
    target_dir().join("release/libmechanoreception.so")
}

// ---------------------------------------------------------------------------
// callgrind

/// The loop callgrind counts: set-up, then `n` steps of `which` over the recording.
fn callgrind_loop(which: &str, n: usize) {
    let data = load_recording();
    match which {
        "f64" => {
            let mut e = Estimator::new(Params::default()).unwrap();
            for k in 0..n {
                black_box(e.step(black_box(&data[k % data.len()])));
            }
        }
        "f64-held" => {
            // The estimator's share of "fmi-step": the last sample, held.
            let mut e = Estimator::new(Params::default()).unwrap();
            let last = *data.last().unwrap();
            for _ in 0..n {
                black_box(e.step(black_box(&last)));
            }
        }
        "f32" => {
            let d32: Vec<Input<f32>> = data.iter().map(Input::cast).collect();
            let mut e = Estimator::new(Params::default().cast::<f32>()).unwrap();
            for k in 0..n {
                black_box(e.step(black_box(&d32[k % d32.len()])));
            }
        }
        "fmi" => {
            let mut f = Fmu::open(&fmu_path()).unwrap();
            for k in 0..n {
                f.set_inputs(&data[k % data.len()]);
                f.do_step(1e-3);
            }
        }
        "fmi-step" => {
            // As the timed "inputs held" figure: the last sample, then steps only.
            let mut f = Fmu::open(&fmu_path()).unwrap();
            f.set_inputs(data.last().unwrap());
            for _ in 0..n {
                f.do_step(1e-3);
            }
        }
        other => panic!("unknown loop {other}"),
    }
}

/// Total instructions (Ir) of this binary's loop under callgrind.
fn callgrind_ir(which: &str, n: usize) -> Result<u64, String> {
    let out = std::env::temp_dir().join(format!("mechano-callgrind-{which}-{n}.out"));
    let exe = std::env::current_exe().unwrap();
    let status = Command::new("valgrind")
        .args(["--tool=callgrind", "--quiet"])
        .arg(format!("--callgrind-out-file={}", out.display()))
        .arg(exe)
        .args(["--callgrind-loop", which, &n.to_string()])
        .status()
        .map_err(|e| {
            format!("valgrind not runnable ({e}); install it (apt-get install valgrind)")
        })?;
    if !status.success() {
        return Err(format!("valgrind exited with {status}"));
    }
    let text = std::fs::read_to_string(&out).map_err(|e| e.to_string())?;
    let _ = std::fs::remove_file(&out);
    text.lines()
        .find_map(|l| {
            l.strip_prefix("summary: ")
                .or_else(|| l.strip_prefix("totals: "))
        })
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .ok_or_else(|| "no summary line in the callgrind output".into())
}

fn instructions_per_step(which: &str, n: usize) -> Result<f64, String> {
    let base = callgrind_ir(which, 0)?;
    let full = callgrind_ir(which, n)?;
    Ok((full as f64 - base as f64) / n as f64)
}

// ---------------------------------------------------------------------------
// NumPy peer

/// The parameters the peer needs, as JSON (written by hand: no serde_json for one object).
fn peer_params(p: &Params<f64>) -> String {
    let l = &p.linkage;
    let k = &p.calib;
    let fields: Vec<(&str, f64)> = vec![
        ("S", k.S),
        ("P0", k.P0),
        ("tau_th", k.tau_th),
        ("S1", k.S1),
        ("k_a", k.k_a),
        ("A_eff", p.actuator.A_eff),
        ("K_O", p.observer.K_O),
        ("omega_v", p.observer.omega_v),
        ("omega_max", p.observer.omega_max),
        ("K_max", p.observer.K_max),
        ("n_sigma", p.observer.n_sigma),
        ("stop_y_min", p.stop.y_min),
        ("stop_y_max", p.stop.y_max),
        ("stop_band", p.stop.band),
        ("stop_hold", p.stop.hold),
        ("settle_time", p.passive.settle_time),
        ("noise_p1", p.passive.noise_p1),
        ("noise_p2", p.passive.noise_p2),
        ("L", l.L),
        ("R", l.R),
        ("l", l.l),
        ("y_C", l.y_C),
        ("theta_0", l.theta_0),
        ("beta_0", l.beta_0),
        ("r_c2", l.r_c2),
        ("r_c3", l.r_c3),
        ("r_c4", l.r_c4),
        ("m1", l.m1),
        ("m2", l.m2),
        ("m3", l.m3),
        ("m4", l.m4),
        ("m5", l.m5),
        ("I2", l.I2),
        ("I3", l.I3),
        ("I4", l.I4),
    ];
    let mut s = String::from("{");
    for (name, v) in fields {
        // {:?} prints the shortest string that parses back to the same f64.
        s.push_str(&format!("\"{name}\": {v:?}, "));
    }
    let spring = match k.spring_model {
        estimator::estimator::SpringKind::Linear => 0,
        estimator::estimator::SpringKind::Analytic => 1,
        estimator::estimator::SpringKind::OddPolynomial => 2,
    };
    s.push_str(&format!(
        "\"tare_at_init\": {}, \"gauge_inputs\": {}, \"spring_model\": {spring}}}",
        k.tare_at_init, p.gauge_inputs
    ));
    s
}

struct PeerResult {
    ns: f64,
    max_dy: f64,
    max_df: f64,
}

fn python() -> String {
    if let Ok(p) = std::env::var("PYTHON") {
        return p;
    }
    let venv = root().join(".venv/bin/python");
    if venv.exists() {
        return venv.display().to_string();
    }
    "python3".into()
}

fn run_peer(batches: usize, rust: &[(f64, f64)]) -> Result<PeerResult, String> {
    let dir = target_dir().join("bench");
    let params = dir.join("peer_params.json");
    let trace = dir.join("peer_trace.txt");
    std::fs::write(&params, peer_params(&Params::default())).map_err(|e| e.to_string())?;
    let py = python();
    let out = Command::new(&py)
        .arg(root().join("bench/numpy_peer.py"))
        .arg(&params)
        .arg(recording_path())
        .args(["--batches", &batches.to_string(), "--out"])
        .arg(&trace)
        .output()
        .map_err(|e| format!("{py} not runnable: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{py} bench/numpy_peer.py failed (is numpy installed?):\n{}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let ns: f64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("ns_per_step="))
        .and_then(|v| v.trim().parse().ok())
        .ok_or("the peer printed no ns_per_step")?;
    let text = std::fs::read_to_string(&trace).map_err(|e| e.to_string())?;
    let peer: Vec<(f64, f64)> = text
        .lines()
        .map(|l| {
            let mut it = l.split_whitespace().map(|x| x.parse::<f64>().unwrap());
            (it.next().unwrap(), it.next().unwrap())
        })
        .collect();
    if peer.len() != rust.len() {
        return Err(format!(
            "peer gave {} samples, Rust {}",
            peer.len(),
            rust.len()
        ));
    }
    let (mut max_dy, mut max_df) = (0.0f64, 0.0f64);
    for (a, b) in peer.iter().zip(rust) {
        max_dy = max_dy.max((a.0 - b.0).abs());
        max_df = max_df.max((a.1 - b.1).abs());
    }
    Ok(PeerResult { ns, max_dy, max_df })
}

// ---------------------------------------------------------------------------

/// The 1-minute load average from /proc/loadavg, or "unknown" where there is
/// none: timings on a shared machine mean little without it (a quiet machine
/// and a loaded one gave 1.54 x and 1.2-1.8 x for the same build).
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|t| t.split_whitespace().next().map(str::to_owned))
        .unwrap_or_else(|| "unknown".into())
}

/// The processor's model name from /proc/cpuinfo, or "unknown": the same
/// build's fmi2DoStep ratio was 1.54 x on one machine of this workplace and
/// 1.11 x on another (an AMD EPYC), so a figure needs the processor beside it.
fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown".into())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--callgrind-loop") {
        callgrind_loop(&args[i + 1], args[i + 2].parse().unwrap());
        return;
    }
    let quick = args.iter().any(|a| a == "--quick");
    let out_path = args
        .iter()
        .position(|a| a == "--out")
        .map(|i| PathBuf::from(&args[i + 1]))
        .unwrap_or_else(|| target_dir().join("bench/report.md"));
    std::fs::create_dir_all(target_dir().join("bench")).unwrap();
    if cfg!(debug_assertions) {
        eprintln!("warning: a debug build; run with --release for meaningful numbers");
    }
    let batches = if quick { 5 } else { 400 };
    let cg_steps = if quick { 1_000 } else { 10_000 };
    let load_before = load_average();

    let data = load_recording();
    let d32: Vec<Input<f32>> = data.iter().map(Input::cast).collect();
    let n = data.len();
    println!("recording: {} samples; {} batches per figure", n, batches);

    // f64 step, allocations counted over the timed replays.
    let mut e64 = Estimator::new(Params::default()).unwrap();
    let rust_trace: Vec<(f64, f64)> = data
        .iter()
        .map(|i| {
            let o = e64.step(i);
            (o.y, o.F_e)
        })
        .collect();
    let e64 = std::cell::RefCell::new(e64);
    let mut allocs = 0u64;
    let mut timed_steps = 0u64;
    let ns64 = time_per_step(
        batches,
        || e64.borrow_mut().reset(),
        || {
            let mut e = e64.borrow_mut();
            let before = ALLOCATIONS.load(Ordering::Relaxed);
            for i in &data {
                black_box(e.step(black_box(i)));
            }
            allocs += ALLOCATIONS.load(Ordering::Relaxed) - before;
            timed_steps += n as u64;
            n
        },
    );
    let allocs_per_step = allocs as f64 / timed_steps as f64;
    println!("f64 step: {ns64:.1} ns (median), {allocs} allocations in {timed_steps} steps");

    let e32 = std::cell::RefCell::new(Estimator::new(Params::default().cast::<f32>()).unwrap());
    let ns32 = time_per_step(
        batches,
        || e32.borrow_mut().reset(),
        || {
            let mut e = e32.borrow_mut();
            for i in &d32 {
                black_box(e.step(black_box(i)));
            }
            n
        },
    );
    println!("f32 step: {ns32:.1} ns (median)");

    // The C API shim (same library the C example links, here as an rlib).
    let mut storage = capi::mech_estimator_storage {
        words: [0; capi::MECH_ESTIMATOR_STORAGE_WORDS],
    };
    let mem = &mut storage as *mut _ as *mut c_void;
    let mut cp = std::mem::MaybeUninit::uninit();
    let cin: Vec<capi::mech_input> = data
        .iter()
        .map(capi::mech_input::from)
        .collect();
    let ns_capi = unsafe {
        assert_eq!(capi::mech_params_default(cp.as_mut_ptr()), 0);
        let cp = cp.assume_init();
        assert_eq!(
            capi::mech_estimator_init(mem, std::mem::size_of_val(&storage), &cp),
            0
        );
        let mut out = capi::mech_output::default();
        time_per_step(
            batches,
            || {
                capi::mech_estimator_reset(mem);
            },
            || {
                for i in &cin {
                    black_box(capi::mech_estimator_step(mem, black_box(i), &mut out));
                }
                n
            },
        )
    };
    println!("C API step: {ns_capi:.1} ns (median)");

    // The FMU.
    let so = fmu_path();
    let fmu = if so.exists() {
        match Fmu::open(&so) {
            Ok(f) => Some(f),
            Err(e) => {
                eprintln!("FMU skipped: {e}");
                None
            }
        }
    } else {
        eprintln!(
            "FMU skipped: {} does not exist (cargo build --release -p mechanoreception-fmu)",
            so.display()
        );
        None
    };
    let fmu_figures = fmu.map(|f| {
        let f = std::cell::RefCell::new(f);
        let with_inputs = time_per_step(
            batches,
            || f.borrow_mut().restart(),
            || {
                let mut f = f.borrow_mut();
                for i in &data {
                    f.set_inputs(i);
                    f.do_step(1e-3);
                }
                n
            },
        );
        let inputs_only = time_per_step(
            batches,
            || {},
            || {
                let mut f = f.borrow_mut();
                for i in &data {
                    f.set_inputs(i);
                }
                n
            },
        );
        // Inputs held at the last sample's values: fmi2DoStep alone, timed in
        // alternation with the estimator stepping that same sample, so the
        // ratio compares like with like under the same load.
        let last = *data.last().unwrap();
        let pair = time_pair(
            batches,
            || {
                let mut e = e64.borrow_mut();
                e.reset();
                let t0 = Instant::now();
                for _ in 0..n {
                    black_box(e.step(black_box(&last)));
                }
                t0.elapsed()
            },
            || {
                let mut f = f.borrow_mut();
                let t0 = Instant::now();
                for _ in 0..n {
                    f.do_step(1e-3);
                }
                t0.elapsed()
            },
            n,
        );
        println!(
            "fmi2DoStep (1 ms) alone: {:.1} ns against {:.1} ns for the held step (median ratio {:.2}); \
             with setting the inputs: {with_inputs:.1} ns; setting inputs alone: {inputs_only:.1} ns",
            pair.b, pair.a, pair.ratio
        );
        (pair, with_inputs, inputs_only)
    });

    // Instructions under callgrind.
    let mut cg = Vec::new();
    for which in ["f64", "f64-held", "f32", "fmi-step", "fmi"] {
        if which.starts_with("fmi") && fmu_figures.is_none() {
            continue;
        }
        match instructions_per_step(which, cg_steps) {
            Ok(ir) => {
                println!("instructions per step ({which}): {ir:.0}");
                cg.push((which, Some(ir), String::new()));
            }
            Err(e) => {
                eprintln!("callgrind ({which}) skipped: {e}");
                cg.push((which, None, e));
            }
        }
    }

    // The NumPy peer.
    let peer = run_peer(if quick { 1 } else { 7 }, &rust_trace);
    let mut failed = false;
    match &peer {
        Ok(p) => {
            println!(
                "NumPy peer: {:.0} ns per step; max |Δy| {:.2e} m, max |ΔF_e| {:.2e} N",
                p.ns, p.max_dy, p.max_df
            );
            if !(p.max_dy <= 1e-9 && p.max_df <= 1e-9) {
                eprintln!(
                    "the NumPy peer disagrees with the Rust step: it is not the same computation"
                );
                failed = true;
            }
        }
        Err(e) => eprintln!("NumPy peer skipped: {e}"),
    }

    // Report.
    let mut r = String::new();
    let mode = if quick {
        "quick (not for judging)"
    } else {
        "full"
    };
    r.push_str("# Estimator benchmark\n\n");
    r.push_str(&format!(
        "Mode: {mode}. Input: `capi/examples/data/grasp.csv`, {n} samples at 1 kHz, replayed {batches} times per figure; \
         figures are medians over the replays of ns per sample. Machine: {} cores visible ({}), shared; \
         load average (1 min) {load_before} at the start, {} at the end.\n\n",
        std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0),
        cpu_model(),
        load_average()
    ));
    r.push_str("| figure | value | target |\n| --- | --- | --- |\n");
    r.push_str(&format!(
        "| f64 `Estimator::step` | {ns64:.1} ns | <= 300 ns: {} |\n",
        verdict(ns64 <= 300.0)
    ));
    r.push_str(&format!("| f32 `Estimator::step` | {ns32:.1} ns | |\n"));
    r.push_str(&format!(
        "| f64 `mech_estimator_step` (C API) | {ns_capi:.1} ns | |\n"
    ));
    match fmu_figures {
        Some((pair, with, only)) => {
            r.push_str(&format!(
                "| f64 `Estimator::step`, last sample held | {:.1} ns | |\n",
                pair.a
            ));
            // Judged like for like: against the step of the same held sample.
            r.push_str(&format!(
                "| `fmi2DoStep` of one 1 ms period (inputs held) | {:.1} ns; median ratio to the held step {:.2} x ({:.2} x the recorded step) | <= 1.5 x step: {} |\n",
                pair.b,
                pair.ratio,
                pair.b / ns64,
                verdict(pair.ratio <= 1.5)
            ));
            r.push_str(&format!(
                "| `fmi2SetReal` (P1, P2) + `fmi2SetBoolean` (valves) + `fmi2DoStep` | {with:.1} ns = {:.2} x step | |\n",
                with / ns64
            ));
            r.push_str(&format!(
                "| of which `fmi2SetReal` + `fmi2SetBoolean` alone | {only:.1} ns | |\n"
            ));
        }
        None => r.push_str(&format!(
            "| `fmi2DoStep` | skipped: {} missing | |\n",
            so.display()
        )),
    }
    r.push_str(&format!(
        "| heap allocations per step | {allocs_per_step} ({allocs} in {timed_steps} steps) | 0: {} |\n",
        verdict(allocs == 0)
    ));
    match &peer {
        Ok(p) => {
            r.push_str(&format!(
                "| NumPy peer step | {:.0} ns; Rust f64 is {:.0} x faster | >= 100 x: {} |\n",
                p.ns,
                p.ns / ns64,
                verdict(p.ns / ns64 >= 100.0)
            ));
            r.push_str(&format!(
                "| NumPy peer vs Rust over the recording | max abs diff y {:.2e} m, F_e {:.2e} N | <= 1e-9: {} |\n",
                p.max_dy,
                p.max_df,
                verdict(p.max_dy <= 1e-9 && p.max_df <= 1e-9)
            ));
        }
        Err(e) => r.push_str(&format!(
            "| NumPy peer | skipped: {} | |\n",
            e.lines().next().unwrap_or("")
        )),
    }
    let ir64 = cg.iter().find(|c| c.0 == "f64-held").and_then(|c| c.1);
    for (which, ir, err) in &cg {
        // The machine-independent view of the 1.5 x target.
        let ratio = match (*which, ir, ir64) {
            ("fmi-step", Some(ir), Some(held)) => format!(" = {:.2} x the held step", ir / held),
            _ => String::new(),
        };
        let which = match *which {
            "f64" => "f64 `Estimator::step`",
            "f64-held" => "f64 `Estimator::step`, last sample held",
            "f32" => "f32 `Estimator::step`",
            "fmi-step" => "FMU: `fmi2DoStep` of one 1 ms period (inputs held)",
            _ => "FMU: `fmi2SetReal` + `fmi2SetBoolean` + `fmi2DoStep`",
        };
        match ir {
            Some(ir) => r.push_str(&format!(
                "| instructions per step, {which} (callgrind, {cg_steps} steps minus set-up) | {ir:.0}{ratio} | |\n"
            )),
            None => r.push_str(&format!("| instructions per step, {which} | skipped: {err} | |\n")),
        }
    }
    r.push_str(
        "\nNotes: the FMU figure includes one `fmi2SetReal` (P1, P2) and one `fmi2SetBoolean` \
         (valves) per period, as a master sets inputs before each step; its allocations are not \
         counted here (the shared object has its own allocator). The NumPy peer leaves out the \
         contact detection, which does not feed back into y or F_e, so the ratio is conservative.\n",
    );
    std::fs::write(&out_path, &r).unwrap();
    println!("report written to {}", out_path.display());
    if failed {
        std::process::exit(1);
    }
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "NOT met"
    }
}
