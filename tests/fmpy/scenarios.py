"""The paper's experiments (Fig. 12-19) and three more, as co-simulation
scenarios for :mod:`cosim`. (The calibration experiments of Fig. 10-11 are
in :mod:`rig`.)

Every scenario drives only the plant's physical inputs (valves, object,
push); the estimator sees nothing but the two pressure sensors and the valve
states, as on the real gripper. Controllers read the plant's sensor P1
(gauge, as the XGZP6847 reports it), or the estimator's outputs.
"""
from __future__ import annotations

import numpy as np

from cosim import Scenario

KPA = 1e3
MM = 1e-3

#: The tube between the valve manifold, where the P1 sensor sits, and the
#: active chamber, as a catalogue gives it (0.5 m of 4 mm bore tube and two
#: push-in fittings: 1 dm3/(s bar) = 1e-8 m3/(s Pa)); the estimator takes
#: F_a from the chamber's pressure behind it (actuator.C_tube,
#: estimator/src/tube.rs). A unit's real tube differs from the catalogue
#: (the tolerance study draws it within +-20 %), which the estimator does not know.
TUBE_CATALOGUE = 1e-8
#: The line from the chamber to the P1 sensor lags it by about its transit
#: time: 0.5 m at 343 m/s (actuator.tau_line).
LINE_TRANSIT = 0.5 / 343.0

#: The estimator reads the plant's gauge sensors and knows the tube's
#: catalogue conductance; everything else is the FMU's defaults plus the
#: calibration baked into it.
ESTIMATOR = {"gauge_inputs": True, "actuator.C_tube": TUBE_CATALOGUE, "actuator.tau_line": LINE_TRANSIT}


class OnOff:
    """The paper's on/off controller with two solenoid valves: inflate below
    the band, exhaust above it, both closed inside it (the chambers sealed)."""

    def __init__(self, band: float):
        self.band = band

    def __call__(self, value: float, target: float) -> dict:
        if value < target - self.band:
            return {"valve_inflate": True, "valve_exhaust": False}
        if value > target + self.band:
            return {"valve_inflate": False, "valve_exhaust": True}
        return {"valve_inflate": False, "valve_exhaust": False}


CLOSED = {"valve_inflate": False, "valve_exhaust": False}
RELEASE = {"valve_inflate": False, "valve_exhaust": True}


def base(**kw) -> dict:
    u = {"object_present": False, "object_half_width": 0.1, "F_push": 0.0,
         "rig_enable": False, "rig_y": 0.0, "gravity_dir": 1.0}
    u.update(kw)
    return u


def hold(t: float, times, values):
    """values[i] from times[i] on (values[0] before times[0])."""
    i = int(np.searchsorted(times, t, side="right")) - 1
    return values[max(i, 0)]


class FreeMovement(Scenario):
    """Fig. 12: arbitrary inflation and deflation across the stroke, no contact."""

    title = "Fig. 12: free movement"
    t_end = 12.0
    estimator_params = ESTIMATOR

    def __init__(self, seed: int = 12):
        rng = np.random.default_rng(seed)
        self.times = np.arange(0.0, self.t_end, 0.75)
        self.targets = rng.uniform(2 * KPA, 75 * KPA, len(self.times))
        self.ctrl = OnOff(1.5 * KPA)

    def inputs(self, t, est, plant):
        return base(**self.ctrl(plant["P1"], hold(t, self.times, self.targets)))


class SpringForce(Scenario):
    """Fig. 13: pinching a steel spring with arbitrary gripping pressures; a
    load cell (the plant's true_F_e) reads the per-finger force. As in the
    paper the spring stays between the fingers (attached to one of them):
    every target pressure keeps it loaded, and the errors are taken from 1 s
    after the first contact on."""

    title = "Fig. 13: force against a spring"
    t_end = 12.0
    estimator_params = ESTIMATOR
    plant_params = {"object.kind": 1, "object.k_spring": 2000.0}
    half_width = 30 * MM

    def __init__(self, seed: int = 13):
        rng = np.random.default_rng(seed)
        self.times = np.arange(0.0, self.t_end, 1.0)
        self.targets = rng.uniform(60 * KPA, 160 * KPA, len(self.times))
        self.targets[0] = 0.0
        self.ctrl = OnOff(2 * KPA)

    def inputs(self, t, est, plant):
        return base(object_present=True, object_half_width=self.half_width,
                    **self.ctrl(plant["P1"], hold(t, self.times, self.targets)))


#: Fig. 16's six objects: plant object law and its parameters.
OBJECTS = {
    "rigid cube": {"object.kind": 3, "object.k_rigid": 1e5},
    "steel spring": {"object.kind": 1, "object.k_spring": 2000.0},
    "bellows": {"object.kind": 1, "object.k_spring": 700.0},
    "low-density sponge": {"object.kind": 2, "object.k_foam": 150.0, "object.delta_d": 0.008, "object.n_foam": 2.0},
    "medium-density sponge": {"object.kind": 2, "object.k_foam": 300.0, "object.delta_d": 0.006, "object.n_foam": 2.0},
    "high-density sponge": {"object.kind": 2, "object.k_foam": 550.0, "object.delta_d": 0.005, "object.n_foam": 2.0},
}


class Stiffness(Scenario):
    """Fig. 15-16: one slow grasp of an object; the estimator's stiffness is
    its fit of dF_e against dx_f after contact."""

    t_end = 4.0
    estimator_params = ESTIMATOR
    half_width = 25 * MM

    def __init__(self, name: str, ramp: float = 40 * KPA):
        self.name = name
        self.title = f"Fig. 16: stiffness of the {name}"
        self.plant_params = OBJECTS[name]
        self.ramp = ramp  # pressure target rate, Pa/s
        self.ctrl = OnOff(1.0 * KPA)

    def inputs(self, t, est, plant):
        target = min(self.ramp * t, 140 * KPA)
        return base(object_present=True, object_half_width=self.half_width, **self.ctrl(plant["P1"], target))


class PassiveSqueeze(Scenario):
    """Fig. 17: both valves closed at an equilibrium (y = 0, or y = 6 mm after
    an inflation); the fingers are squeezed by hand (F_push < 0), released,
    then forced open (F_push > 0)."""

    estimator_params = ESTIMATOR
    push = 3.0
    t_settle = 2.0
    phases = [("squeeze", 2.0, 3.0), ("open", 4.0, 5.0)]
    t_end = 6.0

    def __init__(self, y_mm: float):
        self.y_mm = y_mm
        self.title = f"Fig. 17: passive squeeze and open at y = {y_mm:g} mm"
        self.ctrl = OnOff(0.2 * MM)

    def inputs(self, t, est, plant):
        push = 0.0
        for name, t0, t1 in self.phases:
            if t0 <= t < t1:
                push = -self.push if name == "squeeze" else self.push
        if self.y_mm > 0 and t < 1.2:
            valves = self.ctrl(est["y"], self.y_mm * MM)
            if valves["valve_exhaust"]:
                valves = CLOSED
        else:
            valves = CLOSED
        return base(F_push=push, **valves)


class ContactLoss(Scenario):
    """Fig. 18: grasp a sponge at a fixed pressure, hold with both valves
    closed, and tug the object out (the falling edge of object_present). With
    ``loss=False`` the same grasp/hold/release cycles run without a loss, for
    false alarms."""

    estimator_params = ESTIMATOR
    plant_params = OBJECTS["medium-density sponge"]
    half_width = 22 * MM
    pressure = 120 * KPA
    cycle = 3.0

    def __init__(self, loss: bool = True, cycles: int = 3):
        self.loss = loss
        self.cycles = cycles
        self.title = "Fig. 18: contact loss" if loss else "Fig. 18: grasp/hold/release without loss"
        self.t_end = self.cycle * cycles
        self.ctrl = OnOff(2 * KPA)
        self.loss_times = [k * self.cycle + 2.0 for k in range(cycles)] if loss else []

    def inputs(self, t, est, plant):
        k, tc = divmod(t, self.cycle)
        present = True
        if self.loss and tc >= 2.0:
            present = False
        if tc < 1.0:
            valves = self.ctrl(plant["P1"], self.pressure)
        elif tc < 2.4:
            valves = CLOSED
        else:
            valves = RELEASE
        return base(object_present=present, object_half_width=self.half_width, **valves)


class Contour(Scenario):
    """Fig. 19: clamp a near-rigid surface with enough force, seal the
    chambers, and let the fingertips follow the surface as the arm moves the
    gripper along it; x_f traces the contour (the surface's half-width)."""

    estimator_params = ESTIMATOR
    plant_params = {"object.kind": 3, "object.k_rigid": 2e4}
    t_clamp = 1.0
    t_end = 7.0

    def __init__(self, shape: str):
        self.shape = shape
        self.title = f"Fig. 19: contour scanning, {shape} surface"
        self.ctrl = OnOff(2 * KPA)

    def surface(self, t: float) -> float:
        s = max(t - self.t_clamp - 0.5, 0.0)
        if self.shape == "tapered":
            return 18 * MM + min(s, 5.0) * 2.0 * MM
        return 22 * MM + 3 * MM * np.sin(2 * np.pi * s / 2.5)

    def inputs(self, t, est, plant):
        valves = self.ctrl(plant["P1"], 90 * KPA) if t < self.t_clamp else CLOSED
        return base(object_present=True, object_half_width=self.surface(t), **valves)


class Leak(Scenario):
    """Beyond the paper: the passive chamber leaks slowly while the gripper
    holds with both valves closed; P1 and P2 stop agreeing on y."""

    estimator_params = ESTIMATOR
    t_end = 25.0

    def __init__(self, leak: bool = True):
        self.title = "Leak of the passive chamber" if leak else "Sealed hold without leak"
        self.plant_params = {"valve.C_leak": 1e-12} if leak else {}
        self.ctrl = OnOff(2 * KPA)

    def inputs(self, t, est, plant):
        valves = self.ctrl(plant["P1"], 50 * KPA) if t < 1.0 else CLOSED
        return base(**valves)


class ForceControl(Scenario):
    """Beyond the paper: a force-regulated grasp on a sponge; the controller
    opens the valves on the estimator's F_e alone to reach and hold a target
    grip force."""

    estimator_params = ESTIMATOR
    plant_params = OBJECTS["medium-density sponge"]
    half_width = 25 * MM
    t_end = 6.0

    def __init__(self, target: float = 4.0):
        self.target = target
        self.title = f"Closed-loop grasp at F_e = {target:g} N"
        self.ctrl = OnOff(0.25)

    def inputs(self, t, est, plant):
        if not est.get("contact", False) and est.get("F_e", 0.0) < self.target:
            valves = {"valve_inflate": True, "valve_exhaust": False}
        else:
            valves = self.ctrl(est["F_e"], self.target)
        return base(object_present=True, object_half_width=self.half_width, **valves)
