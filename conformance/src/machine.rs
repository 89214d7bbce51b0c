//! The checks of the state machine that read the same for both standards,
//! written once over [`Standard`]: the table cell by cell, random walks
//! over the table, a NULL instance for every function, and reading an
//! instance's state back through the C interface. `fmi2::suite::Fmu` and
//! `fmi3::suite::Fmu` implement [`Standard`] with their state table, their
//! calls and their model description.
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

/// One standard's state machine and an FMU that follows it.
pub trait Standard {
    type State: Copy + PartialEq + Debug + 'static;
    type Function: Copy + PartialEq + Debug + 'static;
    type Harness;

    /// The states the layer can be in, with those the suite drives into.
    const REACHABLE: &'static [Self::State];
    /// Every state of the table, to read a state's name from a message.
    const ALL_STATES: &'static [Self::State];
    /// Every function of the table.
    const FUNCTIONS: &'static [Self::Function];
    /// The states valid calls lead to (a random walk must visit them all).
    const LIFE_CYCLE: &'static [Self::State];
    /// The calls that move the life cycle on: initialization in and out, a step.
    const FORWARD: [Self::Function; 3];
    const DO_STEP: Self::Function;
    const INSTANTIATED: Self::State;
    const ERROR: Self::State;
    const FATAL: Self::State;

    fn allowed(f: Self::Function) -> u16;
    fn bit(s: Self::State) -> u16;
    fn state_name(s: Self::State) -> &'static str;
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
