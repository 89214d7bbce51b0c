"""The calibration experiments of the paper (Fig. 9-11) on the simulated
gripper, and the calibrated FMU they produce.

Like a bench in a lab, the rig only sees what instruments would show: the
two pressure sensors, the linear position sensor (the plant's ``true_y``) and
the load cell (``rig_force``). The CSV files it writes are what a user would
record, in the documented format of ``mechano calibrate``; the calibration is
then baked into a copy of Mechanoreception.fmu with ``fmu-build``.
"""
from __future__ import annotations

import pathlib
import subprocess

import numpy as np

from fmpy import read_model_description

from cosim import PLANT_FMU, ROOT, Fmu

MM = 1e-3
RELEASE = ROOT / "target" / "release"


def plant_start(name: str) -> float:
    """A plant parameter's default, from its model description."""
    for v in read_model_description(str(PLANT_FMU)).modelVariables:
        if v.name == name:
            return float(v.start)
    raise KeyError(f"GripperPlant has no variable '{name}'")


def run_plant(inputs, t_end: float, dt: float, params: dict | None = None,
              outputs=("P1", "P2", "true_y", "rig_force", "true_P2", "true_T2")) -> dict:
    """Steps the plant alone; ``inputs(t)`` gives its inputs."""
    plant = Fmu(PLANT_FMU).setup(params or {})
    try:
        n = int(round(t_end / dt))
        rec = {k: np.empty(n) for k in outputs}
        t = np.arange(1, n + 1) * dt
        for k in range(n):
            plant.set(inputs(k * dt))
            plant.step(dt)
            vals = plant.get(list(outputs))
            for name in outputs:
                rec[name][k] = vals[name]
        rec["t"] = t
        return rec
    finally:
        plant.close()


def sealed(rig_y: float) -> dict:
    return {"rig_enable": True, "rig_y": rig_y, "valve_inflate": False, "valve_exhaust": False,
            "object_present": False, "F_push": 0.0}


def displacement_experiment(params: dict | None, out: pathlib.Path, hold: float = 4.0,
                            levels_mm=tuple(range(-8, 10))) -> tuple[pathlib.Path, pathlib.Path]:
    """Fig. 11: a staircase of imposed displacements with both chambers
    sealed; the last second of each hold (the gas back at wall temperature)
    gives (P2, y) for S and P0 and (P1, y) for S1."""
    levels = [x * MM for x in levels_mm]
    dt = 0.01
    r = run_plant(lambda t: sealed(levels[min(int(t // hold), len(levels) - 1)]), hold * len(levels), dt, params)
    keep = (r["t"] % hold) > hold - 1.0
    p2 = out / "displacement_passive.csv"
    p1 = out / "displacement_active.csv"
    np.savetxt(p2, np.column_stack([r["P2"][keep] / 1e3, r["true_y"][keep] / MM]), delimiter=",",
               header="P2 [kPa_g],y [mm]", comments="", fmt="%.6f")
    np.savetxt(p1, np.column_stack([r["P1"][keep] / 1e3, r["true_y"][keep] / MM]), delimiter=",",
               header="P1 [kPa_g],y [mm]", comments="", fmt="%.6f")
    return p2, p1


def force_experiment(params: dict | None, out: pathlib.Path, amplitude: float = 9 * MM,
                     speed: float = 1 * MM) -> pathlib.Path:
    """Fig. 10: the rig sweeps the slider slowly over +-amplitude, active
    chamber vented. The bellows' own force is the load cell plus the measured
    pressure force, both taken relative to their readings at rest (which
    removes the sensors' offsets)."""
    rest = 1.0
    quarter = amplitude / speed

    def y_of(t):
        s = max(t - rest, 0.0) * speed
        period = 4 * amplitude
        s = s % period
        if s < amplitude:
            return s
        if s < 3 * amplitude:
            return 2 * amplitude - s
        return s - 4 * amplitude

    dt = 0.01
    u = lambda t: {**sealed(y_of(t)), "valve_exhaust": True}
    r = run_plant(u, rest + 4 * quarter, dt, params)
    at_rest = r["t"] < rest
    p1 = r["P1"] - r["P1"][at_rest][-50:].mean()
    p2 = r["P2"] - r["P2"][at_rest][-50:].mean()
    # The force area of the bellows under test: the one the plant runs with.
    a_eff = (params or {}).get("bellows.A_eff", plant_start("bellows.A_eff"))
    f = r["rig_force"] - r["rig_force"][at_rest][-50:].mean() + a_eff * (p1 - p2)
    path = out / "force_displacement.csv"
    moving = ~at_rest
    np.savetxt(path, np.column_stack([r["true_y"][moving] / MM, f[moving]]), delimiter=",",
               header="y [mm],F [N]", comments="", fmt="%.6f")
    return path


def thermal_experiment(params: dict | None, out: pathlib.Path, step: float = 8 * MM) -> pathlib.Path:
    """A fast stroke of the sealed chambers, then a hold: the passive
    chamber's pressure relaxes with tau_th as the gas cools."""
    dt = 0.005
    r = run_plant(lambda t: sealed(step if t >= 0.5 else 0.0), 6.5, dt, params)
    keep = r["t"] >= 0.45
    path = out / "thermal_step.csv"
    np.savetxt(path, np.column_stack([r["t"][keep], r["P2"][keep] / 1e3]), delimiter=",",
               header="t [s],P2 [kPa_g]", comments="", fmt="%.6f")
    return path


def tool(name: str) -> str:
    """Path of a release binary of this workspace (each is named after its
    package), or an error saying how to build it."""
    path = RELEASE / name
    if not path.exists():
        raise FileNotFoundError(f"{path} does not exist: build it with "
                                f"`cargo build --release -p {name}` (scripts/demo.sh does)")
    return str(path)


def calibrate(params: dict | None, out: pathlib.Path) -> tuple[pathlib.Path, str]:
    """Runs the three experiments and ``mechano calibrate``; returns the
    calibration file and the tool's report."""
    out.mkdir(parents=True, exist_ok=True)
    d2, d1 = displacement_experiment(params, out)
    f = force_experiment(params, out)
    th = thermal_experiment(params, out)
    cal = out / "calibration.toml"
    res = subprocess.run([tool("mechano"), "calibrate", "--displacement", str(d2),
                          "--displacement-active", str(d1), "--force", str(f), "--thermal", str(th),
                          "--tare-at-init", "false", "--out", str(cal), "--plot-dir", str(out)],
                         capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"mechano calibrate failed: {res.stderr}")
    return cal, res.stdout


def bake(calibration: pathlib.Path, out: pathlib.Path) -> pathlib.Path:
    """Packages Mechanoreception.fmu with ``calibration`` in its resources."""
    res = subprocess.run([tool("fmu-build"), "--no-cargo", "--calibration", str(calibration),
                          "--out", str(out)], capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"fmu-build failed: {res.stderr}")
    return out / "Mechanoreception.fmu"


def read_calibration(path: pathlib.Path) -> dict:
    import tomllib
    return tomllib.loads(path.read_text())["calib"]
