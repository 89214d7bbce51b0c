#!/usr/bin/env bash
# Every test: Rust unit and integration tests, the no_std Cortex-M build, the
# packaged FMUs under fmpy (validation, error paths, co-simulation), and each
# platform's binary in them (win64 under wine, aarch64-linux under qemu).
source "$(dirname "$0")/setup.sh"
step "Rust tests"
cargo test --workspace --release
step "no_std build for thumbv7em-none-eabihf"
cargo build --release -p mechanoreception-estimator --target thumbv7em-none-eabihf
build_fmus
step "every binary in the FMUs: exports, imports / GLIBC version, size (scripts/check_binaries.sh)"
bash scripts/check_binaries.sh
step "fmpy tests"
"$PY" -m pytest -q tests/fmpy
step "FMI cross-check: fmpy's validation of the tree, the references as regression bar (tests/crosscheck)"; "$PY" -m pytest -q tests/crosscheck
step "win64 under wine, aarch64-linux under qemu-user, against linux64 (tests/cross)"
"$PY" -m pytest -q tests/cross
step "panic containment on win64: the fmi2 toy tests under wine"
CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUNNER="$ROOT/scripts/wine-run.sh" \
    cargo test --release -p fmi2 --target x86_64-pc-windows-gnu --test toy
step "tolerance study: pipeline on real dask clusters, CLI, metrics (tests/study)"
"$PY" -m pytest -q tests/study
step "valgrind memcheck of both FMUs (tests/valgrind/harness.c)"
bash scripts/valgrind.sh
step "benchmark machinery and the library exports (scripts/bench.sh --quick: judges no threshold)"
bash scripts/check_exports.sh
bash scripts/bench.sh --quick
step "documentation: self-contained, citations and links resolve (tests/docs)"
"$PY" -m pytest -q tests/docs
