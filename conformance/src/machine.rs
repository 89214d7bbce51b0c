//! The checks of the state machine that read the same for both standards,
//! written once over [`Standard`]: the table cell by cell, random walks
//! over the table, a NULL instance for every function, and reading an
//! instance's state back through the C interface. `fmi2::suite::Fmu` and
//! `fmi3::suite::Fmu` implement [`Standard`] with their state table, their
//! calls and their model description.
use fmi2::table::StateTable;
use std::fmt::Debug;

/// The outcome of one call, as far as these checks need it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    Ok,
    Error,
    /// Any other status (Warning, Discard, Pending, Fatal).
    Other,
}

/// One logged message, as far as these checks need it.
#[derive(Clone, Debug)]
pub struct Logged {
    /// Logged with the error status and the `logStatusError` category.
    pub error: bool,
    pub text: String,
}

/// One standard's state machine and an FMU that follows it. The table is
/// the layer's own (`fmi2::table::StateTable`), read here, not restated.
pub trait Standard {
    type State: Copy + PartialEq + Debug + 'static;
    type Function: Copy + PartialEq + Debug + 'static;
    type Table: StateTable<State = Self::State, Function = Self::Function>;
    type Harness;

    /// The states the layer can be in, with those the suite drives into.
    const REACHABLE: &'static [Self::State] = <Self::Table as StateTable>::REACHABLE;
    /// Every state of the table, to read a state's name from a message.
    const ALL_STATES: &'static [Self::State] = <Self::Table as StateTable>::STATES;
    /// Every function of the table.
    const FUNCTIONS: &'static [Self::Function] = <Self::Table as StateTable>::FUNCTIONS;
    /// The states valid calls lead to (a random walk must visit them all).
    const LIFE_CYCLE: &'static [Self::State];
    /// The calls that move the life cycle on: initialization in and out, a step.
    const FORWARD: [Self::Function; 3];
    const DO_STEP: Self::Function;
    const INSTANTIATED: Self::State = <Self::Table as StateTable>::INSTANTIATED;
    const ERROR: Self::State = <Self::Table as StateTable>::ERROR;
    const FATAL: Self::State = <Self::Table as StateTable>::FATAL;

    fn allowed(f: Self::Function) -> u16 {
        <Self::Table as StateTable>::allowed(f)
    }
    fn bit(s: Self::State) -> u16 {
        <Self::Table as StateTable>::bit(s)
    }
    fn state_name(s: Self::State) -> &'static str {
        <Self::Table as StateTable>::state_name(s)
    }
    /// The concrete function called for a table entry.
    fn name(f: Self::Function) -> &'static str;
    /// Where a successful `f` in `s` leads, by the standard's diagram.
    fn after(f: Self::Function, s: Self::State) -> Self::State;

    fn model(&self) -> &str;
    /// Is the capability behind `f` declared absent in the model description?
    fn lacks(&self, f: Self::Function) -> bool;
    fn new_instance(&self) -> Self::Harness;
    /// A harness whose instance is NULL.
    fn null_instance(&self) -> Self::Harness;
    /// A fresh instance driven into `s`; `None` if the FMU cannot get there.
    fn in_state(&self, s: Self::State) -> Option<Self::Harness>;
    /// Calls the function of `f` with valid arguments, as an importer in a
    /// legal sequence would (`in_state`: the caller's idea of the state).
    ///
    /// # Safety
    /// The harness's instance is NULL or a live instance of this FMU.
    unsafe fn call(
        &self,
        h: &Self::Harness,
        f: Self::Function,
        in_state: Option<Self::State>,
    ) -> Outcome;
    /// Removes and returns the messages logged so far.
    fn take(h: &Self::Harness) -> Vec<Logged>;
    /// Reset, initialise, one step: all must succeed.
    fn recovers(&self, h: &Self::Harness);

    fn is_allowed(f: Self::Function, s: Self::State) -> bool {
        Self::allowed(f) & Self::bit(s) != 0
    }
    /// Where a refused call leaves an instance in `s`: Error (an error
    /// status moves the instance there), except from Fatal, which nothing leaves.
    fn refused_state(s: Self::State) -> Self::State {
        if s == Self::FATAL {
            Self::FATAL
        } else {
            Self::ERROR
        }
    }
}

/// The table entry that no state the layer enters allows: calling it makes
/// the instance name its state in the refusal.
fn probe<S: Standard>() -> S::Function {
    let entered = S::REACHABLE.iter().fold(0, |m, &s| m | S::bit(s));
    *S::FUNCTIONS
        .iter()
        .find(|&&f| S::allowed(f) & entered == 0)
        .expect("a function that no entered state allows")
}

/// The state of `h`'s instance as the FMU reports it through the C
/// interface. The probe call is illegal, so the instance is in Error
/// afterwards (unless it was Fatal).
pub fn state_via_abi<S: Standard>(fmu: &S, h: &S::Harness) -> S::State {
    S::take(h);
    let p = probe::<S>();
    let status = unsafe { fmu.call(h, p, None) };
    assert_eq!(status, Outcome::Error, "{} is allowed nowhere", S::name(p));
    let texts: Vec<String> = S::take(h).into_iter().map(|m| m.text).collect();
    let found: Vec<S::State> = S::ALL_STATES
        .iter()
        .filter(|&&s| {
            let named = format!("illegal call sequence (state {})", S::state_name(s));
            texts.iter().any(|t| t.contains(&named))
        })
        .copied()
        .collect();
    assert_eq!(found.len(), 1, "no state in {texts:?}");
    found[0]
}

/// Every function of the table in every state this FMU can be driven into:
/// a call the table forbids is refused with an error naming the call and
/// the state, and leaves the instance in Error, from which a reset
/// recovers; a call it allows succeeds without an error and makes the
/// diagram's transition, unless the model description declares its
/// capability absent: then it is refused with an error naming it, never as
/// an illegal sequence. Returns the number of (state, function) pairs checked.
pub fn every_function_in_every_state_follows_the_table<S: Standard>(fmu: &S) -> usize {
    let mut checked = 0;
    for &s in S::REACHABLE {
        for &f in S::FUNCTIONS {
            let Some(h) = fmu.in_state(s) else { continue };
            let status = unsafe { fmu.call(&h, f, Some(s)) };
            let msgs = S::take(&h);
            let texts: Vec<&str> = msgs.iter().map(|m| m.text.as_str()).collect();
            let what = format!("{} {} in {s:?}", fmu.model(), S::name(f));
            let errors: Vec<&str> = msgs
                .iter()
                .filter(|m| m.error)
                .map(|m| m.text.as_str())
                .collect();
            let names_it = errors.iter().any(|t| t.starts_with(S::name(f)));
            if !S::is_allowed(f, s) {
                assert_eq!(status, Outcome::Error, "{what}: {texts:?}");
                let illegal = format!("illegal call sequence (state {})", S::state_name(s));
                assert!(
                    errors
                        .iter()
                        .any(|t| t.starts_with(S::name(f)) && t.contains(&illegal)),
                    "{what}: no error naming the call and the state: {texts:?}"
                );
                assert_eq!(state_via_abi(fmu, &h), S::refused_state(s), "{what}");
                if s != S::FATAL {
                    fmu.recovers(&h);
                }
            } else if fmu.lacks(f) {
                assert_eq!(
                    status,
                    Outcome::Error,
                    "{what}: declared absent, yet {texts:?}"
                );
                assert!(names_it, "{what}: no error naming the call: {texts:?}");
                assert!(
                    !texts.iter().any(|t| t.contains("illegal call sequence")),
                    "{what} is allowed by the table but was refused as illegal: {texts:?}"
                );
                let after = state_via_abi(fmu, &h);
                assert_eq!(after, S::refused_state(s), "{what}: after the refusal");
            } else {
                assert_eq!(status, Outcome::Ok, "{what}: {texts:?}");
                assert!(errors.is_empty(), "{what} succeeded but logged {errors:?}");
                let after = state_via_abi(fmu, &h);
                assert_eq!(after, S::after(f, s), "{what}: transition");
            }
            checked += 1;
        }
    }
    checked
}

/// A fixed xorshift generator, so that a failing walk replays.
pub fn xorshift(seed: u64) -> impl FnMut() -> usize {
    let mut x = seed | 1;
    move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x as usize
    }
}

/// Random walks over the table: `walks` instances of `calls` calls each:
/// half the time the call that moves the life cycle on where it is legal,
/// else three in four among the functions the current state allows, the
/// rest among all. Every status is checked against the table, the
/// capabilities and the diagram, and at the end of each walk the state the
/// FMU reports through the C interface against the walk's. The walks must
/// visit the whole life cycle and step. Returns the number of calls made.
pub fn random_walks_follow_the_table<S: Standard>(fmu: &S, walks: usize, calls: usize) -> usize {
    let mut next = xorshift(0x2545_f491_4f6c_dd1d);
    let (mut made, mut visited, mut steps) = (0, 0u16, 0);
    let model = fmu.model();
    for w in 0..walks {
        let h = fmu.new_instance();
        let mut s = S::INSTANTIATED;
        let mut trace = Vec::new();
        for _ in 0..calls {
            let legal: Vec<S::Function> = S::FUNCTIONS
                .iter()
                .copied()
                .filter(|&f| S::is_allowed(f, s) && !fmu.lacks(f))
                .collect();
            let forward = S::FORWARD.into_iter().find(|f| legal.contains(f));
            let f = if let Some(f) = forward.filter(|_| next().is_multiple_of(2)) {
                f
            } else if !next().is_multiple_of(4) && !legal.is_empty() {
                legal[next() % legal.len()]
            } else {
                S::FUNCTIONS[next() % S::FUNCTIONS.len()]
            };
            trace.push(format!("{} in {s:?}", S::name(f)));
            // The last calls, for the messages.
            let tail = &trace[trace.len().saturating_sub(20)..];
            let status = unsafe { fmu.call(&h, f, Some(s)) };
            let msgs = S::take(&h);
            let errors: Vec<&Logged> = msgs.iter().filter(|m| m.error).collect();
            if legal.contains(&f) {
                assert_eq!(status, Outcome::Ok, "{model} walk {w}: {tail:?}: {msgs:?}");
                assert!(errors.is_empty(), "{model} walk {w}: {tail:?}: {errors:?}");
                steps += (f == S::DO_STEP) as usize;
                s = S::after(f, s);
            } else {
                assert_eq!(
                    status,
                    Outcome::Error,
                    "{model} walk {w}: {tail:?}: {msgs:?}"
                );
                assert!(
                    errors.iter().any(|m| m.text.starts_with(S::name(f))),
                    "{model} walk {w}: {tail:?}: {msgs:?}"
                );
                s = S::refused_state(s);
            }
            made += 1;
            visited |= S::bit(s);
        }
        let tail = &trace[trace.len().saturating_sub(20)..];
        assert_eq!(state_via_abi(fmu, &h), s, "{model} walk {w}: {tail:?}");
    }
    // The walks must get everywhere valid calls lead, or they prove little.
    for &s in S::LIFE_CYCLE {
        assert!(visited & S::bit(s) != 0, "{model}: no walk reached {s:?}");
    }
    assert!(
        steps >= walks,
        "{model}: only {steps} steps in {walks} walks"
    );
    made
}

/// Every function refuses a NULL instance.
pub fn every_function_refuses_a_null_instance<S: Standard>(fmu: &S) {
    let h = fmu.null_instance();
    for &f in S::FUNCTIONS {
        let status = unsafe { fmu.call(&h, f, None) };
        assert_eq!(
            status,
            Outcome::Error,
            "{} {}(NULL)",
            fmu.model(),
            S::name(f)
        );
    }
}

/// The FMU-state functions of one standard, for the checks of bad states
/// and round trips, which read the same for both.
pub trait Snapshots: Standard {
    /// The opaque `fmi2FMUstate` / `fmi3FMUState` pointer.
    type FmuState: Copy + PartialEq + Debug;
    const NO_STATE: Self::FmuState;
    const SET_STATE: Self::Function;
    const SERIALIZE: Self::Function;
    const DESERIALIZE: Self::Function;

    /// A fresh instance, initialised, at t = 0.
    fn ready(&self, name: &str) -> Self::Harness;
    /// `n` steps of the suite's input trajectory from `t` (step `j0` on),
    /// with every output as bits after each; the FMU's time at the end.
    fn run(&self, h: &Self::Harness, t: f64, j0: usize, n: usize) -> (f64, Vec<Vec<u64>>);
    /// Every output as bits.
    fn outputs(&self, h: &Self::Harness) -> Vec<u64>;
    /// The FMU's communication time, s.
    fn time(&self, h: &Self::Harness) -> f64;
    /// Asserts `Outcome::Ok`, with the log in the message.
    fn ok(h: &Self::Harness, o: Outcome);
    fn get_state(&self, h: &Self::Harness, st: &mut Self::FmuState) -> Outcome;
    fn set_state(&self, h: &Self::Harness, st: Self::FmuState) -> Outcome;
    fn free_state(&self, h: &Self::Harness, st: &mut Self::FmuState) -> Outcome;
    /// The serialized bytes of `st` (which must succeed).
    fn serialize(&self, h: &Self::Harness, st: Self::FmuState) -> Vec<u8>;
    /// Serializes `st` into a buffer of the caller's size.
    fn serialize_into(&self, h: &Self::Harness, st: Self::FmuState, buf: &mut [u8]) -> Outcome;
    fn deserialize(&self, h: &Self::Harness, bytes: &[u8], st: &mut Self::FmuState) -> Outcome;
}

/// Asserts that `status` is an error whose last logged message is an error
/// naming `function` and containing `parts`, and that the outputs of `h`
/// are still `before`, bit for bit (a refused call changes nothing).
pub fn refused<S: Snapshots>(
    fmu: &S,
    h: &S::Harness,
    status: Outcome,
    function: &str,
    parts: &[&str],
    before: &[u64],
) {
    let msgs = S::take(h);
    assert_eq!(
        status,
        Outcome::Error,
        "{} {function}: {msgs:?}",
        fmu.model()
    );
    let last = msgs.last().expect("an error must be logged");
    assert!(
        last.error,
        "{function}: the last message is not an error: {msgs:?}"
    );
    assert!(
        last.text.starts_with(function) && parts.iter().all(|p| last.text.contains(p)),
        "{:?} does not name {function} and contain {parts:?}",
        last.text
    );
    assert_eq!(
        fmu.outputs(h),
        before,
        "{function}: a refused call changed an output"
    );
}

/// Damaged blobs ([`crate::blob::damages`]), a buffer of the wrong size,
/// and stale or foreign state pointers are refused with a message naming
/// the defect; no state is handed out and no output changes; the good blob
/// is still accepted and restores the source's outputs.
pub fn bad_states_are_refused<S: Snapshots>(fmu: &S) {
    let model = fmu.model();
    let f = fmu.ready("source");
    fmu.run(&f, 0.0, 0, 10);
    let mut s = S::NO_STATE;
    S::ok(&f, fmu.get_state(&f, &mut s));
    let good = fmu.serialize(&f, s);
    let mut small = vec![0u8; good.len() - 1];
    let before = fmu.outputs(&f);
    let status = fmu.serialize_into(&f, s, &mut small);
    let serialize = S::name(S::SERIALIZE);
    refused(fmu, &f, status, serialize, &["this state takes"], &before);
    S::ok(&f, fmu.set_state(&f, s));

    let g = fmu.ready("target");
    fmu.run(&g, 0.0, 3, 4);
    let mut saved = S::NO_STATE;
    S::ok(&g, fmu.get_state(&g, &mut saved));
    let before = fmu.outputs(&g);
    let (deserialize, set) = (S::name(S::DESERIALIZE), S::name(S::SET_STATE));
    for d in crate::blob::damages(&good) {
        let mut out = S::NO_STATE;
        let status = fmu.deserialize(&g, &d.bytes, &mut out);
        assert_eq!(
            out,
            S::NO_STATE,
            "{model}: a state was returned for a blob {}",
            d.what
        );
        refused(fmu, &g, status, deserialize, d.message, &before);
        S::ok(&g, fmu.set_state(&g, saved));
    }
    // A state of another instance, and a freed one.
    let live = ["is not a live state of this instance"];
    let status = fmu.set_state(&g, s);
    refused(fmu, &g, status, set, &live, &before);
    let mut gone = S::NO_STATE;
    S::ok(&g, fmu.get_state(&g, &mut gone));
    let stale = gone;
    S::ok(&g, fmu.free_state(&g, &mut gone));
    assert_eq!(
        gone,
        S::NO_STATE,
        "{model}: freeing a state sets the pointer to NULL"
    );
    let status = fmu.set_state(&g, stale);
    refused(fmu, &g, status, set, &live, &before);
    // Freeing a NULL state is harmless.
    S::ok(&g, fmu.free_state(&g, &mut gone));
    // The good blob is still accepted.
    let mut back = S::NO_STATE;
    S::ok(&g, fmu.deserialize(&g, &good, &mut back));
    S::ok(&g, fmu.set_state(&g, back));
    S::ok(&f, fmu.set_state(&f, s));
    assert_eq!(
        fmu.outputs(&g),
        fmu.outputs(&f),
        "{model}: the good blob restores the source's outputs"
    );
    S::ok(&g, fmu.free_state(&g, &mut back));
    S::ok(&g, fmu.free_state(&g, &mut saved));
    S::ok(&f, fmu.free_state(&f, &mut s));
}

/// An FMU state, restored in the same instance or serialized into another,
/// continues bit for bit, with its time; serializing the restored state
/// gives the same bytes again.
pub fn fmu_states_round_trip_bit_identically<S: Snapshots>(fmu: &S) {
    let model = fmu.model();
    let a = fmu.ready("a");
    let (t1, _) = fmu.run(&a, 0.0, 0, 20);
    let mut s = S::NO_STATE;
    S::ok(&a, fmu.get_state(&a, &mut s));
    let (_, first) = fmu.run(&a, t1, 20, 30);
    S::ok(&a, fmu.set_state(&a, s));
    assert_eq!(fmu.time(&a), t1, "{model}: the state's time comes back");
    let (_, again) = fmu.run(&a, t1, 20, 30);
    assert_eq!(
        first, again,
        "{model}: the continuation after restoring the state differs"
    );

    let blob = fmu.serialize(&a, s);
    let b = fmu.ready("b");
    let mut s2 = S::NO_STATE;
    S::ok(&b, fmu.deserialize(&b, &blob, &mut s2));
    assert_eq!(
        fmu.serialize(&b, s2),
        blob,
        "{model}: re-serialized bytes differ"
    );
    S::ok(&b, fmu.set_state(&b, s2));
    assert_eq!(fmu.time(&b), t1, "{model}: the state's time comes back");
    let (_, moved) = fmu.run(&b, t1, 20, 30);
    assert_eq!(
        first, moved,
        "{model}: the continuation in another instance differs"
    );
    S::ok(&a, fmu.free_state(&a, &mut s));
    S::ok(&b, fmu.free_state(&b, &mut s2));
    assert!(
        s == S::NO_STATE && s2 == S::NO_STATE,
        "{model}: freed states are NULL"
    );
}
