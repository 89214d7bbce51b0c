"""The demo report's fmi2DoStep row quotes the benchmark's own report
(bash scripts/bench.sh writes it, scripts/demo.sh runs it first), with the
run's mode, so a quick run is never read as a measurement; with no report it
says how to get one."""
from __future__ import annotations

from conftest import ROOT

import demo

ROW = ("| `fmi2DoStep` of one 1 ms period (inputs held) | 146.6 ns; median ratio to the held step 1.54 x "
       "(1.61 x the recorded step) | <= 1.5 x step: not met |")


def test_the_row_quotes_the_benchmark_with_its_mode(tmp_path):
    rep = tmp_path / "report.md"
    rep.write_text("# Estimator benchmark\n\nMode: full. Input: x.\n\n| figure | value | target |\n"
                   "| --- | --- | --- |\n" + ROW + "\n")
    got = demo.bench_figure(rep)
    assert got.startswith("146.6 ns; median ratio to the held step 1.54 x (1.61 x the recorded step)"), got
    assert "full" in got
    rep.write_text(rep.read_text().replace("Mode: full.", "Mode: quick (not for judging)."))
    assert "quick (not for judging)" in demo.bench_figure(rep)


def test_without_a_report_the_row_says_how_to_measure(tmp_path):
    assert "bash scripts/bench.sh" in demo.bench_figure(tmp_path / "missing.md")
    rep = tmp_path / "report.md"
    rep.write_text("# Estimator benchmark\n\nMode: full.\n")
    assert "not in report.md" in demo.bench_figure(rep)


def test_the_benchmark_writes_the_row_the_demo_reads():
    """The label is the benchmark's (a renamed row would leave the demo
    report saying it was not measured)."""
    src = (ROOT / "bench" / "src" / "main.rs").read_text()
    assert '"' + demo.BENCH_ROW + ' {:.1} ns;' in src
