#!/usr/bin/env bash
# The main job: build both FMUs (every platform; pass --host-only for a fast
# development build), co-simulate the demo scenarios, and write
# target/demo/<scenario>.csv, one PNG per scenario and target/demo/report.md,
# the benchmark's target/bench/report.md, and the FMI cross-check tree of
# the FMUs in target/crosscheck.
source "$(dirname "$0")/setup.sh"
build_fmus "$@"
step "writing the FMI cross-check tree (target/crosscheck)"; "$PY" scripts/crosscheck.py
# Before the co-simulation, whose report quotes its fmi2DoStep figure, and
# on a machine the demo does not load yet.
step "benchmark (scripts/bench.sh: target/bench/report.md)"; bash scripts/bench.sh
step "running the demo co-simulation"
"$PY" tests/fmpy/demo.py --out target/demo
