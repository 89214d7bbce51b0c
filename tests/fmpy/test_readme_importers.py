"""The README's "Opening the packages in fmpy and libcosim" section: each
example runs as written and prints what the README shows after it, and the
table of what each importer accepts quotes each refusal verbatim.

Each refusal is produced again here, in a child process (libcosim aborts the
process if a refused FMU is added to an execution, so nothing is added), and
must appear in the README's table cell for that package and importer.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest

from cosim import ROOT

SECTION = "## Opening the packages in fmpy and libcosim"
PACKAGES = ["Mechanoreception.fmu", "Mechanoreception-fmi3.fmu", "GripperPlant.fmu",
            "GripperPlant-fmi3.fmu", "GraspCell.ssp"]


def section() -> str:
    text = (ROOT / "README.md").read_text()
    start = text.index(SECTION)
    end = text.find("\n## ", start + len(SECTION))
    return text[start:end if end >= 0 else len(text)]


def examples() -> list[tuple[str, str]]:
    """(code, printed) for each python block and the text block after it."""
    pairs = re.findall(r"```python\n(.*?)```\s*\n\s*prints\s*\n\s*```text\n(.*?)```", section(), re.S)
    assert len(pairs) == 4, "the section should have its four examples, each followed by what it prints"
    return pairs


def run(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                          env={**os.environ, "PYTHONWARNINGS": "error"}, timeout=300)


@pytest.mark.parametrize("index", range(4))
def test_the_readme_example_prints_what_the_readme_shows(index):
    code, printed = examples()[index]
    out = run(code)
    assert out.returncode == 0, out.stderr[-3000:]
    # The FMU in target/fmu is uncalibrated and says so (through fmpy's or
    # libcosim's logger); everything else is what the README shows.
    lines = [ln for ln in out.stdout.splitlines() if "uncalibrated:" not in ln]
    assert lines == printed.strip().splitlines(), out.stdout


PROBE = r'''
import sys
kind, path = sys.argv[1], sys.argv[2]
try:
    if kind == "validate_fmu":
        from fmpy.validation import validate_fmu
        print("RESULT", repr(validate_fmu(path)))
    elif kind == "simulate_fmu":
        from fmpy import simulate_fmu
        simulate_fmu(path, stop_time=0.01, output_interval=1e-3)
        print("RESULT runs")
    elif kind == "libcosim":
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        log_output_level(CosimLogLevel.ERROR)
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimSlave import CosimLocalSlave
        from libcosimpy._internal import get_last_error_message
        if path.endswith(".ssp"):
            ex = CosimExecution.from_ssp_file(path)
            names = sorted(s.name.decode() for s in ex.slave_infos())
            assert names == ["estimator", "plant"] and ex.step(10), names
            print("RESULT loads both components and steps")
        else:
            slave = CosimLocalSlave(fmu_path=path, instance_name="probe")
            message = get_last_error_message()
            if message.startswith("Unsupported"):
                print("RESULT", message)
            else:
                ex = CosimExecution.from_step_size(1_000_000)
                assert ex.add_local_slave(slave) >= 0 and ex.step(10)
                print("RESULT loads and steps")
    elif kind == "simulate_ssp":
        from fmpy.ssp.simulation import simulate_ssp
        simulate_ssp(path, stop_time=0.01, step_size=1e-3)
        print("RESULT runs")
except Exception as e:
    print("RESULT", type(e).__name__ + ":", e)
'''

IMPORTERS = ["validate_fmu", "simulate_fmu", "libcosim", "simulate_ssp"]


def table() -> dict[str, list[str]]:
    rows = {}
    for line in section().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 5 and cells[0].strip("`") in PACKAGES:
            rows[cells[0].strip("`")] = cells[1:]
    assert sorted(rows) == sorted(PACKAGES), rows
    return rows


@pytest.mark.parametrize("package", PACKAGES)
def test_the_readme_quotes_each_importers_answer(package):
    row = table()[package]
    for importer, cell in zip(IMPORTERS, row):
        out = subprocess.run([sys.executable, "-c", PROBE, importer, f"target/fmu/{package}"], cwd=ROOT,
                             capture_output=True, text=True, timeout=300)
        results = [ln[len("RESULT "):] for ln in out.stdout.splitlines() if ln.startswith("RESULT ")]
        assert len(results) == 1, (importer, out.stdout[-2000:], out.stderr[-2000:])
        answer = results[0]
        if answer == "runs":
            assert cell.startswith("runs"), (package, importer, cell)
        elif answer in ("loads and steps", "loads both components and steps"):
            assert answer in cell, (package, importer, cell)
        else:
            # A refusal (or validate_fmu's list of problems): quoted verbatim.
            assert f"`{answer}`" == cell, (package, importer, answer, cell)
