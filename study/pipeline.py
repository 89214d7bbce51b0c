"""One unit of the batch, end to end, as a technician and a test cell would
do it: the rig's calibration experiments, ``mechano calibrate``,
``fmu-build --calibration``, then every scenario of the suite, scored over
the whole run. ``run_unit`` is the task dask runs; it returns plain data
(rows of the result table), never FMU handles.
"""
from __future__ import annotations

import os
import pathlib
import shutil
import tempfile
import time
from dataclasses import dataclass, field

from fmpy import read_model_description

import metrics as M  # tests/fmpy/metrics.py
import rig  # tests/fmpy/rig.py

from study import ROOT
from study import scenarios as SC
from study.master import master_for, unit_resources
from study.tolerances import sample_unit, unit_seed  # noqa: F401 (unit_seed used by run.py too)

#: The calibration values reported per unit (from calibration.toml's [calib]).
CALIB_FIELDS = ("S", "P0", "S1", "tau_th", "k_a", "spring_model")

@dataclass(frozen=True)
class Config:
    """Everything a worker needs, by value (paths must exist on the workers)."""

    seed: int = 1
    plant_fmu: str = str(ROOT / "target" / "fmu" / "GripperPlant.fmu")
    estimator_fmu: str = str(ROOT / "target" / "fmu" / "Mechanoreception.fmu")
    work: str = ""               # per-unit files (calibration CSVs, baked FMU); "" = a temp dir, removed
    master: str = "rust"
    scenarios: tuple = ()        # names to run (empty: the whole suite)
    overrides: tuple = ()        # (name, value) set on every unit after its draw (a profile, a what-if)
    estimator_overrides: tuple = ()  # (name, value) set on the estimator in every scenario, after the scenario's own

def plant_nominal(plant_fmu: str) -> dict:
    """Start values of the plant's parameters, by name."""
    out = {}
    for v in read_model_description(plant_fmu).modelVariables:
        if v.causality == "parameter" and v.start is not None:
            out[v.name] = int(v.start) if v.type == "Integer" else (
                v.start in ("true", True) if v.type == "Boolean" else float(v.start))
    return out

def unit_params(cfg: Config, index: int) -> dict:
    nominal = plant_nominal(cfg.plant_fmu)
    unit = sample_unit(unit_seed(cfg.seed, index), nominal)
    for name, value in cfg.overrides:
        if name not in nominal:
            raise ValueError(f"--set {name}: GripperPlant.fmu has no parameter '{name}'")
        unit[name] = value
    return unit

def estimator_parameters(estimator_fmu: str) -> set:
    """Names of the estimator FMU's parameters (what ``--estimator-set`` may set)."""
    return {v.name for v in read_model_description(estimator_fmu).modelVariables if v.causality == "parameter"}

def specs(cfg: Config) -> list:
    names = {v.name for v in read_model_description(cfg.plant_fmu).modelVariables}
    suite = SC.suite(names)
    if cfg.estimator_overrides:
        known = estimator_parameters(cfg.estimator_fmu)
        for name, _ in cfg.estimator_overrides:
            if name not in known:
                raise ValueError(f"--estimator-set {name}: Mechanoreception.fmu has no parameter '{name}'")
        for spec in suite:
            spec.estimator_params = {**spec.estimator_params, **dict(cfg.estimator_overrides)}
    if cfg.scenarios:
        known = {s.name for s in suite}
        bad = [n for n in cfg.scenarios if n not in known]
        if bad:
            raise ValueError(f"unknown scenario {bad[0]!r} (known: {', '.join(sorted(known))})")
        suite = [s for s in suite if s.name in cfg.scenarios]
    return suite

@dataclass
class UnitResult:
    index: int
    rows: list
    params: dict
    calibration: str              # "ok" or the refusal message
    timing: dict = field(default_factory=dict)
    traces: dict = field(default_factory=dict)   # scenario -> Result, only if asked for

def _cpu() -> float:
    """CPU seconds of this process and its finished children (mechano, fmu-build)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def run_unit(cfg: Config, index: int, traces: bool = False) -> UnitResult:
    """Calibrates and scores unit ``index`` of the study ``cfg``."""
    t0 = time.perf_counter()
    c0 = _cpu()
    params = unit_params(cfg, index)
    own = not cfg.work
    work = pathlib.Path(tempfile.mkdtemp(prefix=f"unit{index}-")) if own else pathlib.Path(cfg.work) / f"unit_{index:04d}"
    work.mkdir(parents=True, exist_ok=True)
    base = {"unit": index, "seed": unit_seed(cfg.seed, index)}
    try:
        try:
            cal_file, _ = rig.calibrate(params, work / "calibration")
        except RuntimeError as e:
            # The unit's folder is a temporary one: name files relative to it,
            # so that the table is the same on every run.
            msg = " ".join(str(e).replace(str(work) + "/", "").split())
            rows = [{**base, "scenario": s.name, "calibration": msg} for s in specs(cfg)]
            return UnitResult(index, rows, params, msg, {"calibrate": time.perf_counter() - t0})
        t_cal = time.perf_counter()
        cal = rig.read_calibration(cal_file)
        baked = rig.bake(cal_file, work / "fmu")
        res = unit_resources(baked, work / "baked")
        t_bake = time.perf_counter()
        master = master_for(cfg.master, pathlib.Path(cfg.plant_fmu), pathlib.Path(cfg.estimator_fmu),
                            pathlib.Path(tempfile.gettempdir()) / "mechano-study-fmus")
        baked_guid = read_model_description(str(work / "baked" / "modelDescription.xml")).guid
        if baked_guid != master.est.md.guid:
            raise RuntimeError(f"the baked FMU's GUID {baked_guid} is not that of {cfg.estimator_fmu}; "
                               "rebuild both with fmu-build")
        rows, kept, sim = [], {}, 0.0
        calib = {f"cal_{k}": float(cal[k]) for k in CALIB_FIELDS if k in cal}
        for spec in specs(cfg):
            # The unit under test: its drawn parameters, then what the
            # scenario sets (the object), which no tolerance touches.
            spec.plant_params = {**params, **spec.plant_params}
            r = master.run(spec, res)
            sim += spec.t_end
            fig = M.whole_run(r, spec.loss_times, spec.half_width)
            rows.append({**base, "scenario": spec.name, "calibration": "ok", **calib, **fig})
            if traces:
                kept[spec.name] = r
        t_end = time.perf_counter()
        timing = {"calibrate": t_cal - t0, "bake": t_bake - t_cal, "scenarios": t_end - t_bake,
                  "sim_seconds": sim, "total": t_end - t0, "cpu": _cpu() - c0}
        return UnitResult(index, rows, params, "ok", timing, kept)
    finally:
        if own:
            shutil.rmtree(work, ignore_errors=True)
