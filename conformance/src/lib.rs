//! # conformance: test support and one conformance suite for every FMU
//!
//! A development crate: the FMU crates list it under `[dev-dependencies]`
//! only, so nothing here ships in a library or an FMU.
//!
//! - [`fmi2`] and [`fmi3`]: a recording logger, the table of an FMU's
//!   exported functions and an instance harness per standard, so that tests
//!   call the very `extern "C"` functions an importer loads;
//! - [`fmi2::suite`] and [`fmi3::suite`]: the conformance suite, generated
//!   from the state tables of the layers (`fmi2::state`, `fmi3::state`:
//!   one mask of allowed states per function) and run for an FMU by one line,
//!   [`fmi2_conformance!`] or [`fmi3_conformance!`];
//! - [`machine`]: the state-machine checks both suites share, written once
//!   over the [`machine::Standard`] trait;
//! - [`fmi2::random`]: random call sequences with hostile arguments, for
//!   the property test and the fuzz target;
//! - [`blob`]: the damaged FMU-state blobs both suites feed the FMUs;
//! - [`alloc`]: a counting global allocator for the no-allocation tests;
//! - [`assert_generated_file_is_current`] and
//!   [`assert_threads_match_sequential`]: checks the FMU crates share.

pub mod alloc;
pub mod blob;
pub mod fmi2;
pub mod fmi3;
pub mod machine;

use std::path::Path;

/// Fails unless the file at `path` (a checked-in model description) is
/// exactly `generated`; with `UPDATE_MODEL_DESCRIPTION=1` in the environment
/// it is rewritten first. The failure says how to regenerate it, with the
/// package and test named in `regenerate_with` (e.g. `-p my-fmu --test model_description`).
pub fn assert_generated_file_is_current(path: &Path, generated: &str, regenerate_with: &str) {
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some_and(|v| v == "1") {
        std::fs::write(path, generated).unwrap();
    }
    let on_disk = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        on_disk == generated,
        "{} is out of date with the variable table; regenerate it with\n  \
         UPDATE_MODEL_DESCRIPTION=1 cargo test {regenerate_with}",
        path.display()
    );
}

/// Runs `instances` instances for `steps` steps each, first one after
/// another, then spread over `threads` threads that start together and
/// interleave their instances step by step, and asserts that every instance
/// gave the same results both times. Instances are made and dropped on the
/// thread that steps them, as an importer would. `make(k)` builds instance
/// `k`; `step(&instance, k, j)` runs step `j` and returns what is compared.
/// Returns the sequential results, for the caller's own checks (such as that
/// the instances differ at all, without which equality proves nothing).
pub fn assert_threads_match_sequential<I, R>(
    instances: usize,
    threads: usize,
    steps: usize,
    make: impl Fn(usize) -> I + Sync,
    step: impl Fn(&I, usize, usize) -> R + Sync,
) -> Vec<Vec<R>>
where
    R: PartialEq + Send,
{
    let sequential: Vec<Vec<R>> = (0..instances)
        .map(|k| {
            let inst = make(k);
            (0..steps).map(|j| step(&inst, k, j)).collect()
        })
        .collect();
    let barrier = std::sync::Barrier::new(threads);
    let (make, step) = (&make, &step);
    let mut threaded: Vec<(usize, Vec<R>)> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads)
            .map(|w| {
                let barrier = &barrier;
                s.spawn(move || {
                    barrier.wait();
                    let mine: Vec<usize> = (w..instances).step_by(threads).collect();
                    let handles: Vec<I> = mine.iter().map(|&k| make(k)).collect();
                    let mut outs: Vec<Vec<R>> =
                        mine.iter().map(|_| Vec::with_capacity(steps)).collect();
                    for j in 0..steps {
                        for (i, (&k, h)) in mine.iter().zip(&handles).enumerate() {
                            outs[i].push(step(h, k, j));
                        }
                    }
                    mine.into_iter().zip(outs).collect::<Vec<_>>()
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().expect("worker panicked"))
            .collect()
    });
    threaded.sort_by_key(|(k, _)| *k);
    assert_eq!(threaded.len(), instances);
    for (k, r) in threaded {
        assert!(
            r == sequential[k],
            "instance {k}: results differ from the sequential run"
        );
    }
    sequential
}
