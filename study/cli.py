"""Command line of the tolerance study (issue 11 and 17).

Exit codes: 0 the study ran (calibrations refused by ``mechano calibrate``
are findings, reported, not failures); 1 bad data or a failed run (an FMU or
tool missing, a tolerance the plant lacks, a worker error, an unreachable
scheduler); 2 bad usage (argparse).
"""
from __future__ import annotations

import argparse
import pathlib
import subprocess
import sys

from study import ROOT, __version__

EPILOG = """\
examples:
  python -m study --units 20                       # LocalCluster with 2 worker processes
  python -m study --units 200 --workers 2 --out target/study200
  python -m study --units 50 --scheduler tcp://scheduler.example:8786   # an existing dask cluster

With --scheduler the workers must see this checkout at the same path (the
FMUs in target/fmu, the release tools in target/release) and import
`study` (scripts/setup.sh makes the venv do so).

exit codes: 0 done (refused calibrations are reported in report.md),
            1 bad data or a failed run, 2 bad usage
"""


def _commit() -> str:
    try:
        out = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, timeout=5)
        return out.stdout.strip() if out.returncode == 0 else ""
    except (OSError, subprocess.SubprocessError):
        return ""


def version_string() -> str:
    c = _commit()
    return f"study {__version__}" + (f" (mechanoreception, commit {c})" if c else "")


#: Words for a switch (a Boolean parameter such as observer.lag_match), as
#: the FMU's own start values spell them; 1 and 0 work too.
SWITCH_WORDS = {"true": 1.0, "false": 0.0}


def _assignment(text: str) -> tuple:
    name, sep, value = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
    word = SWITCH_WORDS.get(value.strip().lower())
    if word is not None:
        return name.strip(), word
    try:
        return name.strip(), float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{name}: {value!r} is neither a number nor true/false") from None


def parser() -> argparse.ArgumentParser:
    from study.scenarios import suite
    ap = argparse.ArgumentParser(
        prog="study",
        description="Tolerance study of a production batch of grippers: per unit, calibrate on the "
                    "simulated rig, bake, co-simulate the scenario suite and score whole runs; "
                    "writes results.csv, units.csv, report.md and PNGs.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action="version", version=version_string())
    ap.add_argument("--units", type=int, default=10, metavar="N",
                    help="number of units in the batch (default: 10)")
    ap.add_argument("--seed", type=int, default=1,
                    help="study seed; the same seed gives the same table whatever the workers (default: 1)")
    ap.add_argument("--workers", type=int, default=2, metavar="W",
                    help="worker processes of the LocalCluster (default: 2); ignored with --scheduler")
    ap.add_argument("--scheduler", metavar="ADDRESS",
                    help="address of a running dask scheduler (e.g. tcp://127.0.0.1:8786) instead of a LocalCluster")
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "target" / "study", metavar="DIR",
                    help="output folder (default: target/study)")
    ap.add_argument("--master", choices=("auto", "rust", "fmpy"), default="auto",
                    help="co-simulation master: the master/ crate (rust) or fmpy's API; auto: rust if "
                         "target/release/libmechano_master.so exists (default: auto)")
    ap.add_argument("--scenario", action="append", default=[], metavar="NAME",
                    help="run only this scenario (repeatable; default: the whole suite: "
                         + ", ".join(s.name for s in suite(set())) + ")")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", type=_assignment,
                    help="set a plant parameter on every unit after its draw, e.g. sensor.noise_std=200 "
                         "(repeatable; SI units)")
    ap.add_argument("--estimator-set", action="append", default=[], metavar="NAME=VALUE", type=_assignment,
                    help="set an estimator parameter in every scenario of every unit, e.g. "
                         "detect.onset_sigmas=0 or observer.lag_match=true (repeatable; SI units, "
                         "true/false for a switch; after the scenario's own settings)")
    ap.add_argument("--keep-unit-files", action="store_true",
                    help="keep each unit's calibration CSVs, plots and baked FMU under OUT/units")
    ap.add_argument("--no-plots", action="store_true", help="skip the PNGs and the worst unit's re-run")
    ap.add_argument("--quiet", action="store_true", help="no progress display")
    return ap


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    if args.units < 1:
        parser().error(f"--units must be at least 1 (got {args.units})")
    if args.workers < 1:
        parser().error(f"--workers must be at least 1 (got {args.workers})")
    try:
        return _run(args)
    except Exception as e:  # noqa: BLE001 - every failure is reported, exit 1
        print(f"study: {type(e).__name__}: {e}", file=sys.stderr)
        return 1


def _run(args) -> int:
    from study import report as R
    from study.master import rust_library
    from study.pipeline import Config, plant_nominal, run_unit, specs, unit_params
    from study.run import run_study
    from study.tolerances import ToleranceError, check_table

    master = args.master
    if master == "auto":
        master = "rust" if rust_library().exists() else "fmpy"
    out = args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    cfg = Config(seed=args.seed, master=master, scenarios=tuple(args.scenario), overrides=tuple(args.set),
                 estimator_overrides=tuple(args.estimator_set),
                 work=str(out / "units") if args.keep_unit_files else "")
    for f in (cfg.plant_fmu, cfg.estimator_fmu):
        if not pathlib.Path(f).is_file():
            raise FileNotFoundError(f"{f} is missing: run `cargo run --release -p fmu-build` (scripts/demo.sh does)")
    nominal = plant_nominal(cfg.plant_fmu)
    check_table(nominal)
    try:
        specs(cfg)  # unknown names fail here, before any work
        unit_params(cfg, 0)
    except ToleranceError:
        raise
    except ValueError as e:
        print(f"study: error: {e}", file=sys.stderr)
        return 2
    if not args.quiet:
        where = args.scheduler or f"a LocalCluster of {args.workers} worker process(es)"
        print(f"study: {args.units} units, seed {args.seed}, master {master}, on {where}", file=sys.stderr)
    res = run_study(cfg, args.units, args.workers, args.scheduler, progress=not args.quiet)
    R.write_csv(out / "results.csv", res.rows)
    R.write_csv(out / "units.csv", [{"unit": u.index, "calibration": u.calibration, **u.params} for u in res.units])
    R.write_csv(out / "timing.csv", [{"unit": u.index, **u.timing} for u in res.units])
    sim = sum(u.timing.get("sim_seconds", 0.0) for u in res.units)
    busy = sum(u.timing.get("scenarios", 0.0) for u in res.units)
    tot = sorted(u.timing["total"] for u in res.units if "total" in u.timing)
    cpu = [u.timing["cpu"] for u in res.units if "cpu" in u.timing]
    import os
    timing = {"wall time of the study": f"{res.wall:.1f} s for {len(res.units)} units on {res.workers} worker(s) "
                                        f"(load average at the end {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)",
              "median wall time of one unit's pipeline": f"{tot[len(tot) // 2]:.2f} s" if tot else "—",
              "median CPU time of one unit (with mechano and fmu-build)":
                  f"{sorted(cpu)[len(cpu) // 2]:.2f} s" if cpu else "—",
              "co-simulated seconds per wall second per worker (scenarios only)":
                  f"{sim / busy:.1f}" if busy else "—"}
    worst = None
    units = R.per_unit(res.rows)
    if units and not args.no_plots:
        R.figure_pngs(res.rows, out)
        wi = max(units, key=lambda u: units[u]["F_max"])
        if not args.quiet:
            print(f"study: re-running unit {wi} (largest F_e error) for its traces", file=sys.stderr)
        import demo  # tests/fmpy/demo.py: the demo's plot layout
        wr = run_unit(cfg, wi, traces=True)
        for name, r in wr.traces.items():
            demo.plot(r, f"unit {wi}: {name}", out / f"worst_unit_{name}.png")
        scen = max((r for r in wr.rows), key=lambda r: r["F_max"])
        why = (f"Unit {wi} has the largest F_e error of the batch, {scen['F_max']:.2f} N in "
               f"{scen['scenario']} (p99 {scen['F_p99']:.2f} N); its draws, as a position in each band "
               "(±1 = the tolerance limit), are below.")
        worst = (wi, wr.params, why)
    (out / "report.md").write_text(R.markdown(res, cfg, nominal, worst, timing))
    if not args.quiet:
        print(f"study: wrote {out}/results.csv, report.md and figures ({res.wall:.1f} s)", file=sys.stderr)
    failed = [u for u in res.units if u.calibration.startswith("error: ")]
    for u in failed:
        print(f"study: unit {u.index} failed: {u.calibration[7:]}", file=sys.stderr)
    return 1 if failed else 0
