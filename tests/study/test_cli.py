"""The study's command line (issue 17): --help names every option,
--version names the version, and the exit codes are the documented ones."""
from __future__ import annotations

import os
import subprocess
import sys

from conftest import ROOT

import study
from study.cli import parser


def study_cmd(*args, timeout=120):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "study", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=timeout)


def test_help_mentions_every_option():
    out = study_cmd("--help")
    assert out.returncode == 0, out.stderr
    for action in parser()._actions:
        for flag in action.option_strings:
            assert flag in out.stdout, flag
    assert "exit codes" in out.stdout


def test_version():
    out = study_cmd("--version")
    assert out.returncode == 0
    assert out.stdout.startswith(f"study {study.__version__}")


def test_bad_usage_exits_2_naming_the_problem(tmp_path):
    out = study_cmd("--units", "zero")
    assert out.returncode == 2 and "--units" in out.stderr
    out = study_cmd("--units", "0")
    assert out.returncode == 2 and "--units must be at least 1 (got 0)" in out.stderr
    out = study_cmd("--unist", "3")
    assert out.returncode == 2 and "--units" in out.stderr   # argparse suggests the flag
    out = study_cmd("--units", "1", "--scenario", "no_such", "--out", str(tmp_path))
    assert out.returncode == 2 and "'no_such'" in out.stderr
    out = study_cmd("--units", "1", "--estimator-set", "detect.no_such=1", "--out", str(tmp_path))
    assert out.returncode == 2 and "Mechanoreception.fmu has no parameter 'detect.no_such'" in out.stderr
    out = study_cmd("--units", "1", "--estimator-set", "detect.onset_sigmas", "--out", str(tmp_path))
    assert out.returncode == 2 and "expected NAME=VALUE" in out.stderr
    out = study_cmd("--units", "1", "--estimator-set", "observer.lag_match=maybe", "--out", str(tmp_path))
    assert out.returncode == 2 and "observer.lag_match: 'maybe' is neither a number nor true/false" in out.stderr


def test_a_switch_is_set_by_name_as_true_or_false():
    args = parser().parse_args(["--estimator-set", "observer.lag_match=true",
                                "--estimator-set", "observer.lag_match=False",
                                "--estimator-set", "observer.lag_match=1"])
    assert args.estimator_set == [("observer.lag_match", 1.0), ("observer.lag_match", 0.0),
                                  ("observer.lag_match", 1.0)]


def test_a_failed_run_exits_1_with_the_reason(tmp_path):
    out = study_cmd("--units", "1", "--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path), timeout=120)
    assert out.returncode == 1, out.stderr
    assert "study:" in out.stderr and "127.0.0.1:9" in out.stderr


def test_a_unit_that_fails_on_a_worker_is_reported_and_the_rest_is_written(tmp_path):
    # A value the FMU refuses fails the unit inside a LocalCluster worker:
    # the parameter and its value reach the user's terminal though the
    # workers log only at CRITICAL (the FMU's own reason, "below its minimum",
    # goes to the worker's stdout), the table is still written, the exit
    # status is 1, and no Python traceback is printed.
    out = study_cmd("--units", "1", "--scenario", "free_movement", "--set", "gas.S1=-5", "--no-plots",
                    "--out", str(tmp_path), timeout=300)
    assert out.returncode == 1, out.stderr
    assert "study: unit 0 failed:" in out.stderr and "refused gas.S1 = -5.0" in out.stderr
    assert "Traceback" not in out.stderr, out.stderr
    rows = (tmp_path / "results.csv").read_text()
    assert "refused gas.S1 = -5.0" in rows
