#!/usr/bin/env python3
"""Assembles the FMI cross-check tree of the four packaged FMUs, and (with
--update) regenerates the recorded references it is built from.

The committed files live in ``crosscheck/<Model>/``: ``<Model>_in.csv`` (the
input trajectory), ``<Model>_ref.csv`` (the reference outputs),
``<Model>_ref.opt`` (StartTime, StopTime, StepSize, RelTol) and ``README.md``.
One set per model serves both FMI versions, because the FMI 2.0 and 3.0
packages wrap one library and must give the same outputs bit for bit
(``tests/crosscheck`` asserts it). The tree is written in the layout of the
FMI cross-check repository (its rules, version 4.1, sections 9.1.4-9.2.4)::

    fmus/<FMI version>/cs/<platform>/<tool>/<tool version>/<Model>/
        <Model>.fmu  <Model>_in.csv  <Model>_ref.csv  <Model>_ref.opt  README.md
    results/<FMI version>/cs/<platform>/FMPy/<fmpy version>/<tool>/<tool version>/<Model>/
        passed | failed  <Model>_out.csv  README.md

with one ``fmus`` directory per platform binary in the package (FMI 2.0:
linux64, win64, aarch64-linux; FMI 3.0: x86_64-linux, x86_64-windows,
aarch64-linux) and ``results`` for the platform this machine runs, where fmpy
simulates each FMU with its ``_in.csv`` as the cross-check's importers do.

The grasp: GripperPlant (its default, realistic profile; gauge sensors)
closes on a 2000 N/m spring 22 mm off centre-line under an on/off pressure
controller, holds it with both valves sealed, loses it (the object is
pulled out) and releases. The recorded valve commands and object are
GripperPlant's inputs. Mechanoreception's inputs are the plant's recorded
sensor readings made absolute (gauge + 101325 Pa, both FMUs' default
atmosphere) and the same valve states, because a cross-check importer runs
the FMU with its default parameters, and ``gauge_inputs`` defaults to false.

Regenerating (--update) is legitimate only when an output is meant to
change: a model or calibration change, a corrected equation, a new grasp.
Say why in the commit and look at the new ``_ref.csv`` against the old one
first. It is never the fix for a failing ``tests/crosscheck``, whose job is
to catch changes nobody meant.
"""
from __future__ import annotations

import argparse
import pathlib
import re
import shutil
import sys
import zipfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
REF_DIR = ROOT / "crosscheck"
FMU_DIR = ROOT / "target" / "fmu"
OUT_DIR = ROOT / "target" / "crosscheck"

MODELS = ("GripperPlant", "Mechanoreception")
TOOL = "mechanoreception"

#: FMI version -> (package file name, the FMU's binary folder -> platform
#: directory name of the cross-check tree). FMI 2.0 has standard names only
#: for linux64 and win64; the aarch64 folder keeps the package's name.
VERSIONS = {
    "2.0": ("{model}.fmu", {"linux64": "linux64", "win64": "win64", "aarch64-linux": "aarch64-linux"}),
    "3.0": ("{model}-fmi3.fmu", {"x86_64-linux": "x86_64-linux", "x86_64-windows": "x86_64-windows",
                                 "aarch64-linux": "aarch64-linux"}),
}
#: The platform this machine simulates on, per FMI version.
HOST = {"2.0": "linux64", "3.0": "x86_64-linux"}

#: The experiment: 999 steps of the FMUs' default 1 ms communication step,
#: 1000 samples. Not longer: fmpy's importer ignores StepSize for
#: Co-Simulation and steps at the FMU's default step doubled until at most
#: 1000 steps remain, so only up to 1000 steps of 1 ms keep its communication
#: points those of the reference; and fmpy's cross-check report marks a CSV
#: of more than 1000 rows with a warning.
START_TIME, STOP_TIME, STEP_SIZE = 0.0, 0.999, 1e-3
#: GripperPlant's Dormand-Prince tolerance (solver.rtol). Mechanoreception
#: steps a fixed-period observer and has no tolerance of its own; the value
#: is the same so that one RelTol describes the pair.
REL_TOL = 1e-9
#: Both FMUs' default atmosphere (plant gas.p_atm, estimator p_atm).
P_ATM = 101325.0

#: The columns of each _ref.csv: at most ten, as the rules recommend, the
#: ones that show the behaviour.
REF_OUTPUTS = {
    "GripperPlant": ("P1", "P2", "true_y", "true_theta", "true_x_f", "true_F_e", "true_contact",
                     "true_P1", "true_T1", "true_F_right"),
    "Mechanoreception": ("y", "y_dot", "theta", "x_f", "F_e", "F_e_sigma", "contact", "contact_lost",
                         "stiffness_valid", "at_stop"),
}
PLANT_INPUTS = ("valve_inflate", "valve_exhaust", "object_present", "object_half_width", "F_push",
                "gravity_dir", "rig_y", "rig_enable")
ESTIMATOR_INPUTS = ("P1", "P2", "valve_inflate", "valve_exhaust", "gravity_dir")
BOOLEAN = {"valve_inflate", "valve_exhaust", "object_present", "rig_enable", "true_contact", "contact",
           "contact_lost", "stiffness_valid", "at_stop"}

#: The grasp's phases (s): the controller runs from T_GRASP, the valves seal
#: at T_HOLD, the object is pulled out at T_PULL, the exhaust opens at
#: T_RELEASE. The controller's target and band are gauge pressures (Pa).
T_GRASP, T_HOLD, T_PULL, T_RELEASE = 0.05, 0.45, 0.65, 0.8
P_TARGET, P_BAND = 120e3, 2e3
HALF_WIDTH = 0.022


def tool_version() -> str:
    """The workspace version (Cargo.toml), which the FMUs' generationTool names."""
    text = (ROOT / "Cargo.toml").read_text()
    m = re.search(r"\[workspace\.package\][^\[]*?^version\s*=\s*\"([^\"]+)\"", text, re.M | re.S)
    if not m:
        raise SystemExit("Cargo.toml: no version in [workspace.package]")
    return m.group(1)


def fmu_file(fmu_dir: pathlib.Path, version: str, model: str) -> pathlib.Path:
    path = fmu_dir / VERSIONS[version][0].format(model=model)
    if not path.is_file():
        raise SystemExit(f"{path} is missing: build the FMUs first (source scripts/setup.sh && build_fmus)")
    return path


def platforms(fmu: pathlib.Path, version: str) -> list[str]:
    """The cross-check platform directories for the binaries the package holds."""
    names = VERSIONS[version][1]
    with zipfile.ZipFile(fmu) as z:
        folders = {n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") >= 2}
    unknown = folders - set(names)
    if unknown:
        raise SystemExit(f"{fmu.name}: binary folder(s) {sorted(unknown)} have no cross-check platform name")
    return [names[f] for f in sorted(folders)]


# --- CSV in the cross-check's rules (Appendix B) --------------------------------------


def write_csv(path: pathlib.Path, table: np.ndarray):
    """Quoted names on line 1, then unquoted C literals: repr() of a float
    round-trips exactly, so the file is the simulation bit for bit;
    Booleans as 0 and 1."""
    names = table.dtype.names
    lines = [",".join(f'"{n}"' for n in names)]
    for row in table:
        cells = []
        for n, x in zip(names, row):
            cells.append(str(int(bool(x))) if n in BOOLEAN else repr(float(x)))
        lines.append(",".join(cells))
    path.write_text("\n".join(lines) + "\n")


def read_csv(path: pathlib.Path) -> np.ndarray:
    """A cross-check CSV as fmpy's importer reads it (every column float64)."""
    from fmpy.util import read_csv as fmpy_read_csv
    return fmpy_read_csv(str(path))


def write_opt(path: pathlib.Path):
    path.write_text(f"StartTime, {START_TIME!r}\nStopTime, {STOP_TIME!r}\nStepSize, {STEP_SIZE!r}\n"
                    f"RelTol, {REL_TOL!r}\n")


# --- simulation, the way fmpy's cross-check runs an FMU -------------------------------


def simulate(fmu: pathlib.Path, inputs: np.ndarray | None, outputs, opt: dict | None = None) -> np.ndarray:
    """``fmpy.simulate_fmu`` with the options of ``python -m fmpy.cross_check
    --simulate``: default parameters, the _ref.opt step and stop time, the
    _in.csv as input, the _ref.csv columns as outputs."""
    import fmpy
    opt = opt or {"StepSize": STEP_SIZE, "StopTime": STOP_TIME}
    return fmpy.simulate_fmu(str(fmu), validate=False, step_size=opt["StepSize"], stop_time=opt["StopTime"],
                             output_interval=opt["StepSize"], input=inputs, output=list(outputs))


def record_grasp(plant_fmu: pathlib.Path) -> np.ndarray:
    """Runs the grasp's controller on GripperPlant step by step and returns
    the valve commands and object it produced, as an input table, and the
    P1 readings the controller acted on."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(plant_fmu))
    unzip = extract(str(plant_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName="grasp")
    n = int(round((STOP_TIME - START_TIME) / STEP_SIZE))
    table = np.zeros(n + 1, dtype=[("time", float)] + [(k, bool if k in BOOLEAN else float) for k in PLANT_INPUTS])
    try:
        slave.instantiate()
        slave.setupExperiment(startTime=START_TIME)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        p1 = slave.getReal([vr["P1"]])[0]
        seen = [p1]
        for k in range(n + 1):
            t = START_TIME + k * STEP_SIZE
            inflate = exhaust = False
            if T_GRASP <= t < T_HOLD:
                inflate, exhaust = p1 < P_TARGET - P_BAND, p1 > P_TARGET + P_BAND
            elif t >= T_RELEASE:
                exhaust = True
            row = {"valve_inflate": inflate, "valve_exhaust": exhaust, "object_present": t < T_PULL,
                   "object_half_width": HALF_WIDTH, "F_push": 0.0, "gravity_dir": 1.0, "rig_y": 0.0,
                   "rig_enable": False}
            table[k]["time"] = t
            for name, value in row.items():
                table[k][name] = value
            if k == n:
                break
            slave.setBoolean([vr[b] for b in ("valve_inflate", "valve_exhaust", "object_present")],
                             [inflate, exhaust, row["object_present"]])
            slave.setReal([vr["object_half_width"]], [HALF_WIDTH])
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=STEP_SIZE)
            p1 = slave.getReal([vr["P1"]])[0]
            seen.append(p1)
        slave.terminate()
    finally:
        slave.freeInstance()
        shutil.rmtree(unzip, ignore_errors=True)
    return table, np.asarray(seen)


def estimator_inputs(plant_in: np.ndarray, plant_ref: np.ndarray) -> np.ndarray:
    """Mechanoreception's input table: the plant's sensors made absolute and
    its valve states, sample for sample."""
    table = np.zeros(len(plant_ref), dtype=[("time", float), ("P1", float), ("P2", float),
                                            ("valve_inflate", bool), ("valve_exhaust", bool),
                                            ("gravity_dir", float)])
    if not np.array_equal(plant_ref["time"], plant_in["time"]):
        raise SystemExit("GripperPlant's reference is not sampled at its input's times")
    table["time"] = plant_ref["time"]
    table["P1"] = plant_ref["P1"] + P_ATM
    table["P2"] = plant_ref["P2"] + P_ATM
    for name in ("valve_inflate", "valve_exhaust", "gravity_dir"):
        table[name] = plant_in[name]
    return table


def as_table(result: np.ndarray, names) -> np.ndarray:
    """The reference columns of an fmpy result, time first."""
    return result[["time", *names]]


def update(fmu_dir: pathlib.Path, ref_dir: pathlib.Path = REF_DIR):
    """Regenerates crosscheck/<Model>/*_in.csv, *_ref.csv and *_ref.opt from
    the FMI 2.0 packages (the tests prove the FMI 3.0 ones identical)."""
    plant = fmu_file(fmu_dir, "2.0", "GripperPlant")
    est = fmu_file(fmu_dir, "2.0", "Mechanoreception")
    plant_in, p1_seen = record_grasp(plant)
    plant_ref = simulate(plant, plant_in, REF_OUTPUTS["GripperPlant"])
    # fmpy replaying the recorded commands must be the run they came from,
    # or the valve states would not be the controller's answer to P1.
    if not np.array_equal(plant_ref["P1"], p1_seen):
        raise SystemExit("GripperPlant replayed from its input table differs from the recorded grasp")
    est_in = estimator_inputs(plant_in, plant_ref)
    est_ref = simulate(est, est_in, REF_OUTPUTS["Mechanoreception"])
    for model, inp, ref in (("GripperPlant", plant_in, plant_ref), ("Mechanoreception", est_in, est_ref)):
        d = ref_dir / model
        d.mkdir(parents=True, exist_ok=True)
        write_csv(d / f"{model}_in.csv", inp)
        write_csv(d / f"{model}_ref.csv", as_table(ref, REF_OUTPUTS[model]))
        write_opt(d / f"{model}_ref.opt")
        print(f"wrote {d.relative_to(ROOT) if d.is_relative_to(ROOT) else d}/{model}_{{in.csv,ref.csv,ref.opt}}")


# --- the tree ----------------------------------------------------------------------------


def result_readme(version: str, model: str, status: str, detail: str) -> str:
    import fmpy
    return (f"# {model} (FMI {version} Co-Simulation), imported by FMPy {fmpy.__version__}\n\n"
            f"Result: {status}.\n\n"
            f"Simulated by `scripts/crosscheck.py` with `fmpy.simulate_fmu` as `python -m fmpy.cross_check "
            f"--simulate` does (default parameters, the _ref.opt step and stop time, the _in.csv as input) "
            f"and judged by `fmpy.cross_check.validate_result` against {model}_ref.csv: {detail}\n"
            f"\nPython {sys.version.split()[0]}.\n")


def assemble(fmu_dir: pathlib.Path = FMU_DIR, out: pathlib.Path = OUT_DIR, ref_dir: pathlib.Path = REF_DIR,
             results: bool = True) -> list[pathlib.Path]:
    """Writes out/fmus/... for every platform in every package and, with
    ``results``, out/results/... for this machine's. Returns the fmus
    model directories."""
    import fmpy
    from fmpy.cross_check import validate_result
    from fmpy.util import read_ref_opt_file

    version = tool_version()
    if out.exists():
        # Replace a tree this script wrote, never some other directory given by mistake.
        if any(out.iterdir()) and not (out / "fmus").is_dir():
            raise SystemExit(f"{out} exists and is no cross-check tree (no fmus/): not replacing it")
        shutil.rmtree(out)
    model_dirs = []
    for fmi in VERSIONS:
        for model in MODELS:
            src = fmu_file(fmu_dir, fmi, model)
            ref = ref_dir / model
            for platform in platforms(src, fmi):
                d = out / "fmus" / fmi / "cs" / platform / TOOL / version / model
                d.mkdir(parents=True)
                shutil.copyfile(src, d / f"{model}.fmu")
                for name in (f"{model}_in.csv", f"{model}_ref.csv", f"{model}_ref.opt", "README.md"):
                    shutil.copyfile(ref / name, d / name)
                model_dirs.append(d)
                if not results or platform != HOST[fmi]:
                    continue
                opt = read_ref_opt_file(str(d / f"{model}_ref.opt"))
                reference = read_csv(d / f"{model}_ref.csv")
                res = simulate(d / f"{model}.fmu", read_csv(d / f"{model}_in.csv"), reference.dtype.names[1:], opt)
                problem = validate_result(result=res, reference=reference, t_start=opt["StartTime"],
                                          t_stop=opt["StopTime"])
                status = "passed" if problem is None else "failed"
                r = out / "results" / fmi / "cs" / platform / "FMPy" / fmpy.__version__ / TOOL / version / model
                r.mkdir(parents=True)
                (r / status).touch()
                write_csv(r / f"{model}_out.csv", as_table(res, reference.dtype.names[1:]))
                detail = problem or "every signal inside the epsilon band."
                (r / "README.md").write_text(result_readme(fmi, model, status, detail))
                print(f"{r.relative_to(out)}: {status}" + (f" ({problem})" if problem else ""))
    return model_dirs


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="Write the FMI cross-check tree (fmus/ and results/) of the packaged FMUs, "
                    "or with --update regenerate the recorded references in crosscheck/.",
        epilog="Regenerate only when an output is meant to change (model, calibration or grasp); "
               "never to make tests/crosscheck pass. See crosscheck/README.md.")
    ap.add_argument("--fmu-dir", type=pathlib.Path, default=FMU_DIR,
                    help="where the packaged FMUs are (default: target/fmu)")
    ap.add_argument("--out", type=pathlib.Path, default=OUT_DIR,
                    help="where to write the tree; replaced if it exists (default: target/crosscheck)")
    ap.add_argument("--update", action="store_true",
                    help="first regenerate crosscheck/<Model>/*_in.csv, *_ref.csv, *_ref.opt from the FMI 2.0 FMUs")
    ap.add_argument("--no-results", action="store_true",
                    help="write fmus/ only, without simulating this platform's FMUs into results/")
    args = ap.parse_args(argv)
    if args.update:
        update(args.fmu_dir)
    dirs = assemble(args.fmu_dir, args.out, results=not args.no_results)
    print(f"{len(dirs)} test FMU directories under {args.out}")


if __name__ == "__main__":
    main()
