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


#: The dial indicator on the fingertip: 0.01 mm divisions, read to the
#: nearest one.
INDICATOR_DIVISION = 0.01 * MM


def displacement_experiment(params: dict | None, out: pathlib.Path, hold: float = 4.0,
                            levels_mm=tuple(range(-8, 10))) -> tuple[pathlib.Path, pathlib.Path, pathlib.Path]:
    """Fig. 11: a staircase of imposed displacements with both chambers
    sealed; the last second of each hold (the gas back at wall temperature)
    gives (P2, y) for S and P0 and (P1, y) for S1. A dial indicator on the
    right fingertip, zeroed at rest before the staircase, is read once at
    the end of each hold: (y, x_f) for the linkage's R and y_C."""
    levels = [x * MM for x in levels_mm]
    dt = 0.01
    r = run_plant(lambda t: sealed(levels[min(int(t // hold), len(levels) - 1)]), hold * len(levels), dt, params,
                  outputs=("P1", "P2", "true_y", "true_x_f"))
    keep = (r["t"] % hold) > hold - 1.0
    p2 = out / "displacement_passive.csv"
    p1 = out / "displacement_active.csv"
    np.savetxt(p2, np.column_stack([r["P2"][keep] / 1e3, r["true_y"][keep] / MM]), delimiter=",",
               header="P2 [kPa_g],y [mm]", comments="", fmt="%.6f")
    np.savetxt(p1, np.column_stack([r["P1"][keep] / 1e3, r["true_y"][keep] / MM]), delimiter=",",
               header="P1 [kPa_g],y [mm]", comments="", fmt="%.6f")
    # One reading per hold, at its end; the indicator's zero is the
    # fingertip at rest before the first step (any zero would do).
    ends = np.searchsorted(r["t"], hold * np.arange(1, len(levels) + 1) - dt / 2)
    zero = r["true_x_f"][0]
    reading = np.round((r["true_x_f"][ends] - zero) / INDICATOR_DIVISION) * INDICATOR_DIVISION
    tip = out / "fingertip.csv"
    np.savetxt(tip, np.column_stack([r["true_y"][ends] / MM, reading / MM]), delimiter=",",
               header="y [mm],x_f [mm]", comments="", fmt="%.6f")
    return p2, p1, tip


def force_experiment(params: dict | None, out: pathlib.Path, amplitude: float = 9 * MM,
                     speed: float = 1 * MM) -> pathlib.Path:
    """Fig. 10: the rig sweeps the slider slowly over +-amplitude, active
    chamber vented. The file holds what the instruments read, the load cell
    and both pressures, from a second at rest on: ``mechano calibrate``
    forms the bellows' own force, load cell + A_eff (P1 - P2) relative to
    the rest, with the A_eff of the area experiment."""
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
    # The last half second of the rest (the rig settled), then the sweep.
    keep = r["t"] >= rest - 0.5
    path = out / "force_displacement.csv"
    np.savetxt(path, np.column_stack([r["true_y"][keep] / MM, r["rig_force"][keep], r["P1"][keep] / 1e3,
                                      r["P2"][keep] / 1e3]), delimiter=",",
               header="y [mm],F [N],P1 [kPa_g],P2 [kPa_g]", comments="", fmt="%.6f")
    return path


#: The area experiment's schedule, as a technician runs it on the rig.
AREA_POSITIONS_MM = (-8.0, -4.0, 0.0, 4.0, 8.0)
AREA_PULSES = 4          # inflation pulses per position
AREA_PULSE = 0.012       # s the inflation valve is open per pulse
AREA_SETTLE = 1.0        # s with the exhaust open after moving the stage
AREA_HOLD = 1.5          # s both valves closed after each pulse
AREA_KEEP = 0.5          # s at the end of each hold that are recorded


def area_schedule():
    """[(t_start, t_end, inputs, recorded)] of the area experiment: at each
    position the stage moves with the active chamber vented, then both valves
    close; the first hold is the level P1 = atmospheric, and each brief
    inflation adds a level (a few kPa to some tens of kPa). Pressure only
    rises at a position, so the slider's give under load always goes the
    same way."""
    rows, t = [], 0.0
    for y in AREA_POSITIONS_MM:
        seg = [(AREA_SETTLE, {"valve_exhaust": True}, False), (AREA_HOLD, {}, True)]
        for _ in range(AREA_PULSES):
            seg += [(AREA_PULSE, {"valve_inflate": True}, False), (AREA_HOLD, {}, True)]
        for length, valves, recorded in seg:
            rows.append((t, t + length, {**sealed(y * MM), **valves}, recorded))
            t += length
    return rows


def area_experiment(params: dict | None, out: pathlib.Path) -> pathlib.Path:
    """The piston area A_eff: the stage holds the slider at each of
    AREA_POSITIONS_MM while P1 is stepped up by brief inflations with both
    valves otherwise closed. The last AREA_KEEP s of each hold give (y, P1,
    P2, load cell); the slider is at rest there, so load = F_b(y) -
    A_eff (P1 - P2) + const at each position."""
    sched = area_schedule()
    starts = np.array([s[0] for s in sched])

    def inputs(t):
        return sched[max(int(np.searchsorted(starts, t, side="right")) - 1, 0)][2]

    # 1 ms steps: the pulses are a dozen of them.
    dt = 0.001
    r = run_plant(inputs, sched[-1][1], dt, params)
    keep = np.zeros(len(r["t"]), dtype=bool)
    for t0, t1, _, recorded in sched:
        if recorded:
            keep |= (r["t"] > t1 - AREA_KEEP) & (r["t"] <= t1)
    # A data logger at 100 Hz is plenty for held levels.
    keep &= (np.arange(len(r["t"])) % 10) == 0
    path = out / "area.csv"
    np.savetxt(path, np.column_stack([r["true_y"][keep] / MM, r["P1"][keep] / 1e3, r["P2"][keep] / 1e3,
                                      r["rig_force"][keep]]), delimiter=",",
               header="y [mm],P1 [kPa_g],P2 [kPa_g],F [N]", comments="", fmt="%.6f")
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


def record(params: dict | None, out: pathlib.Path) -> dict:
    """Every experiment of the README's calibration table on the plant,
    written into ``out`` under the README's file names."""
    out.mkdir(parents=True, exist_ok=True)
    d2, d1, tip = displacement_experiment(params, out)
    made = {"passive.csv": d2, "active.csv": d1, "fingertip.csv": tip, "force.csv": force_experiment(params, out),
            "area.csv": area_experiment(params, out), "step.csv": thermal_experiment(params, out)}
    files = {}
    for name, path in made.items():
        files[name] = path.rename(out / name)
    return files


def tool(name: str) -> str:
    """Path of a release binary of this workspace (each is named after its
    package), or an error saying how to build it."""
    path = RELEASE / name
    if not path.exists():
        raise FileNotFoundError(f"{path} does not exist: build it with "
                                f"`cargo build --release -p {name}` (scripts/demo.sh does)")
    return str(path)


def calibrate(params: dict | None, out: pathlib.Path, area: bool = True,
              files: dict | None = None, fingertip: bool = True) -> tuple[pathlib.Path, str]:
    """Runs the four experiments (or takes ``files`` of :func:`record`) and
    ``mechano calibrate``; returns the calibration file and the tool's
    report. ``area=False`` leaves the area experiment out, as the
    calibration did before it existed."""
    out.mkdir(parents=True, exist_ok=True)
    files = files or record(params, out)
    cal = out / "calibration.toml"
    res = subprocess.run([tool("mechano"), "calibrate", "--displacement", str(files["passive.csv"]),
                          "--displacement-active", str(files["active.csv"]), "--force", str(files["force.csv"]),
                          *(["--area", str(files["area.csv"])] if area else []), "--thermal", str(files["step.csv"]),
                          *(["--fingertip", str(files["fingertip.csv"])] if fingertip and "fingertip.csv" in files else []),
                          "--tare-at-init", "false", "--out", str(cal), "--plot-dir", str(out)],
                         capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"mechano calibrate failed: {res.stderr}")
    return cal, res.stdout


def bake(calibration: pathlib.Path, out: pathlib.Path) -> pathlib.Path:
    """Packages Mechanoreception.fmu with ``calibration`` in its resources,
    for this machine only (``--host-only``): the rig's FMUs run here."""
    res = subprocess.run([tool("fmu-build"), "--no-cargo", "--host-only", "--calibration", str(calibration),
                          "--out", str(out)], capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"fmu-build failed: {res.stderr}")
    return out / "Mechanoreception.fmu"


def read_linkage(path: pathlib.Path) -> dict:
    """The [linkage] table (the fingertip experiment's R and y_C)."""
    import tomllib
    return tomllib.loads(path.read_text()).get("linkage", {})


def read_calibration(path: pathlib.Path) -> dict:
    """The [calib] table, with the area experiment's A_eff (the [actuator]
    table) and the [calibration] record under ``"origin"``."""
    import tomllib
    doc = tomllib.loads(path.read_text())
    return {**doc["calib"], **doc.get("actuator", {}), "origin": doc.get("calibration", {})}
