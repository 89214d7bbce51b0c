"""A small co-simulation master for the two FMUs, built on fmpy.

The master steps GripperPlant.fmu and Mechanoreception.fmu at a fixed
communication step (1 ms by default). At each step it
1. asks the scenario for the plant's inputs (valves, object, push, rig),
   given the estimator's last outputs and the plant's last sensor readings;
2. steps the plant;
3. feeds the plant's sensor outputs P1, P2 and the valve states to the
   estimator and steps it;
4. records every output of both, so tests can compare the estimate with the
   plant's ground truth (the plant's ``true_*`` outputs).
"""
from __future__ import annotations

import pathlib
import shutil
import tempfile
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target" / "fmu"
ESTIMATOR_FMU = FMU_DIR / "Mechanoreception.fmu"
PLANT_FMU = FMU_DIR / "GripperPlant.fmu"


class Fmu:
    """One FMU instance, addressed by variable name instead of value reference."""

    def __init__(self, path: pathlib.Path | str, instance_name: str | None = None,
                 unzip_dir: str | None = None, logger: Callable | None = None):
        self.path = pathlib.Path(path)
        self.md = read_model_description(str(self.path))
        self._own_dir = unzip_dir is None
        self.unzip_dir = unzip_dir or extract(str(self.path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name or self.md.coSimulation.modelIdentifier,
        )
        self.time = 0.0
        self._fmi_logger = logger

    # -- life cycle -------------------------------------------------------
    def setup(self, params: dict | None = None, start_time: float = 0.0,
              stop_time: float | None = None, logging: bool = False):
        if self._fmi_logger is not None:
            from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, \
                fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, calloc, free
            cb = fmi2CallbackFunctions()
            cb.logger = fmi2CallbackLoggerTYPE(self._fmi_logger)
            cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            self.slave.instantiate(callbacks=cb, loggingOn=logging)
        else:
            self.slave.instantiate(loggingOn=logging)
        self.slave.setupExperiment(startTime=start_time, stopTime=stop_time)
        self.slave.enterInitializationMode()
        if params:
            self.set(params)
        self.slave.exitInitializationMode()
        self.time = start_time
        return self

    def step(self, h: float):
        self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def close(self):
        try:
            self.slave.terminate()
        finally:
            self.slave.freeInstance()
            if self._own_dir:
                shutil.rmtree(self.unzip_dir, ignore_errors=True)

    # -- variables --------------------------------------------------------
    def vr(self, name: str) -> int:
        try:
            return self.vars[name].valueReference
        except KeyError:
            raise KeyError(f"{self.path.name} has no variable '{name}'") from None

    def set(self, values: dict):
        for name, value in values.items():
            try:
                self._set_one(name, value)
            except FMICallException as e:
                # fmpy's message gives the call and the status only; the
                # FMU logs why, but to its logger, which may be another
                # process's stdout (a study worker's).
                raise ValueError(f"{self.path.name} refused {name} = {value!r} ({e})") from None

    def _set_one(self, name: str, value):
        v = self.vars.get(name)
        if v is None:
            raise KeyError(f"{self.path.name} has no variable '{name}'")
        if v.type == "Real":
            self.slave.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.slave.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.slave.setBoolean([v.valueReference], [bool(value)])
        else:
            self.slave.setString([v.valueReference], [str(value).encode()])


    def get(self, names: list[str]) -> dict:
        out = {}
        by_type: dict[str, list] = {}
        for n in names:
            v = self.vars.get(n)
            if v is None:
                raise KeyError(f"{self.path.name} has no variable '{n}'")
            by_type.setdefault(v.type, []).append(v)
        for t, vs in by_type.items():
            vrs = [v.valueReference for v in vs]
            if t == "Real":
                vals = self.slave.getReal(vrs)
            elif t in ("Integer", "Enumeration"):
                vals = self.slave.getInteger(vrs)
            elif t == "Boolean":
                vals = self.slave.getBoolean(vrs)
            else:
                vals = self.slave.getString(vrs)
            for v, x in zip(vs, vals):
                out[v.name] = x
        return out

    def outputs(self) -> list[str]:
        return [v.name for v in self.md.modelVariables if v.causality == "output"]

    def start(self, name: str):
        v = self.vars[name]
        s = v.start
        if v.type == "Real":
            return float(s)
        if v.type == "Boolean":
            return s in (True, "true", "1", 1)
        if v.type in ("Integer", "Enumeration"):
            return int(s)
        return s


ESTIMATOR_INPUTS = ("P1", "P2", "valve_inflate", "valve_exhaust", "gravity_dir")


@dataclass
class Result:
    """Recorded signals, one numpy array per name (plant outputs, estimator
    outputs prefixed with ``est.``, plant inputs prefixed with ``in.``)."""

    t: np.ndarray
    signals: dict[str, np.ndarray] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]

    def window(self, t0: float, t1: float) -> np.ndarray:
        return (self.t >= t0) & (self.t < t1)

    def to_csv(self, path: pathlib.Path):
        names = list(self.signals)
        data = np.column_stack([self.t] + [self.signals[n].astype(float) for n in names])
        np.savetxt(path, data, delimiter=",", header=",".join(["t"] + names), comments="", fmt="%.9g")


class Scenario:
    """Override ``inputs`` to drive the plant; ``t_end`` sets the duration."""

    t_end: float = 1.0
    plant_params: dict = {}
    estimator_params: dict = {}

    def inputs(self, t: float, est: dict, plant: dict) -> dict:  # pragma: no cover - interface
        raise NotImplementedError


def cosimulate(scenario: Scenario, dt: float = 1e-3, plant_params: dict | None = None,
               estimator_params: dict | None = None, progress: Callable[[float], None] | None = None,
               estimator_fmu: pathlib.Path = ESTIMATOR_FMU, plant_fmu: pathlib.Path = PLANT_FMU,
               input_filter: Callable[[float, dict], dict] | None = None) -> Result:
    """Runs one scenario and returns everything that was recorded.

    ``input_filter(t, estimator_inputs)`` may alter what the estimator sees
    (a fault-injecting master uses it)."""
    pp = dict(scenario.plant_params)
    pp.update(plant_params or {})
    ep = dict(scenario.estimator_params)
    # A gripper built without that tube or line (the P1 sensor on the
    # chamber, the legacy profile): its estimator is told so.
    if pp.get("tube.C_chamber") == 0.0 and "actuator.C_tube" in ep:
        ep["actuator.C_tube"] = 0.0
    if pp.get("tube.tau_line1") == 0.0 and "actuator.tau_line" in ep:
        ep["actuator.tau_line"] = 0.0
    ep.update(estimator_params or {})
    plant = Fmu(plant_fmu).setup(pp)
    est = Fmu(estimator_fmu).setup(ep)
    try:
        plant_out_names = plant.outputs()
        est_out_names = est.outputs()
        n = int(round(scenario.t_end / dt))
        t = np.arange(1, n + 1) * dt
        rec: dict[str, list] = {}
        plant_last = plant.get(plant_out_names)
        est_last = est.get(est_out_names)
        for k in range(n):
            tk = k * dt
            u = scenario.inputs(tk, est_last, plant_last)
            plant.set(u)
            plant.step(dt)
            plant_last = plant.get(plant_out_names)
            ein = {
                "P1": plant_last["P1"],
                "P2": plant_last["P2"],
                "valve_inflate": bool(u.get("valve_inflate", False)),
                "valve_exhaust": bool(u.get("valve_exhaust", False)),
                "gravity_dir": float(u.get("gravity_dir", 1.0)),
            }
            if input_filter is not None:
                ein = input_filter(tk + dt, ein)
            est.set(ein)
            est.step(dt)
            est_last = est.get(est_out_names)
            for name, val in plant_last.items():
                rec.setdefault(name, []).append(val)
            for name, val in est_last.items():
                rec.setdefault("est." + name, []).append(val)
            for name, val in u.items():
                rec.setdefault("in." + name, []).append(val)
            for name, val in ein.items():
                rec.setdefault("ein." + name, []).append(val)
            if progress is not None and (k % 500 == 0 or k == n - 1):
                progress((k + 1) / n)
        return Result(t=t, signals={k: np.asarray(v) for k, v in rec.items()})
    finally:
        est.close()
        plant.close()
