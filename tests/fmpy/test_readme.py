"""The README's examples run as written and do what the README says: the
fmpy example prints what the README claims, and the calibration commands
work in a fresh folder of rig data."""
from __future__ import annotations

import os
import re
import subprocess
import sys
import tomllib

import rig
from cosim import ROOT


def readme() -> str:
    return (ROOT / "README.md").read_text()


def test_readme_fmpy_example_prints_what_the_readme_claims():
    text = readme()
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    claimed = re.search(r"this prints\s+`([^`]*)`", text, re.I).group(1)
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         env={**os.environ, "PYTHONWARNINGS": "error"}, timeout=120)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.strip().splitlines()
    # The packaged FMU is uncalibrated and says so once, as the README says.
    assert [ln for ln in lines if ln.startswith("[WARNING]")] == lines[:1], out.stdout
    assert lines[0].startswith("[WARNING] uncalibrated:"), out.stdout
    assert lines[-1] == claimed, (out.stdout, claimed)
    assert "Warning" not in out.stdout + out.stderr, "the example should not need fmpy's defaults"


def calibration_blocks(text: str) -> tuple[str, str]:
    """The calibration section's two shell blocks: building the tools (run in
    the repository) and calibrating (run in the folder of CSV files)."""
    section = text[text.index("## Calibrating a real gripper"):]
    section = section[:section.index("\n## ", 3)]
    blocks = re.findall(r"```sh\n(.*?)```", section, re.S)
    assert len(blocks) == 2, blocks
    return blocks[0], blocks[1]


def test_the_readmes_calibration_commands_run_as_written(tmp_path):
    setup, commands = calibration_blocks(readme())
    # A fresh folder holding what the rig records, under the README's names.
    data = tmp_path / "rig-data"
    files = rig.record(None, data)
    for name in files:
        assert f"{name}" in commands, f"the README's command does not read {name}"
    assert sorted(p.name for p in data.iterdir()) == sorted(files), "only the rig's files"
    script = f"set -euo pipefail\ncd {ROOT}\n{setup}\ncd {data}\n{commands}"
    out = subprocess.run(["bash", "-c", script], capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stdout + out.stderr
    cal = tomllib.loads((data / "calibration.toml").read_text())
    assert cal["calibration"]["experiments"] == ["displacement", "displacement-active", "force", "area", "thermal",
                                                 "fingertip"]
    pngs = sorted(p.name for p in (data / "calib_plots").glob("*.png"))
    assert pngs == sorted(f"calibration_{k}.png" for k in
                          ("displacement", "displacement_active", "force", "area", "thermal", "fingertip")), pngs
    assert (data / "fmu" / "Mechanoreception.fmu").is_file(), out.stdout
    # Every fit's quality is reported as the README describes it.
    for what in ("displacement:", "force:", "area: A_eff", "thermal:", "fingertip: R = ", "force: P1 zero offset"):
        assert what in out.stdout and "R = " in out.stdout, out.stdout
