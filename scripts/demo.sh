#!/usr/bin/env bash
# The main job: build both FMUs (every platform; pass --host-only for a fast
# development build), co-simulate the demo scenarios, and write
# target/demo/<scenario>.csv, one PNG per scenario and target/demo/report.md,
# and the FMI cross-check tree of the FMUs in target/crosscheck.
source "$(dirname "$0")/setup.sh"
build_fmus "$@"
step "writing the FMI cross-check tree (target/crosscheck)"; "$PY" scripts/crosscheck.py
step "running the demo co-simulation"
"$PY" tests/fmpy/demo.py --out target/demo
