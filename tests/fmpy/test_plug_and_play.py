"""The shipped FMUs connected by name with their default parameters.

GripperPlant's sensors report gauge pressure by default (``sensor.gauge``),
Mechanoreception reads absolute pressure unless ``gauge_inputs`` is set. A
user who wires P1 → P1 and P2 → P2 and changes nothing must therefore be
told, through the importer's logger, which value is wrong and which
parameter fixes it; with either side switched the pair is consistent and
gives the same estimate. Every other variable the two FMUs name alike must
mean the same thing in both (type, unit, start value), so that no other
by-name connection or copied parameter is silently wrong.
"""
from __future__ import annotations

import numpy as np
from fmpy import read_model_description

from conftest import FMI2_WARNING, Instance, fmu_info, fmu_path
from cosim import PLANT_FMU, Fmu

DT = 1e-3
#: Same-named start values may differ by the rounding of a value derived in
#: another order (linkage.y_C = sqrt(L^2 - R^2) differs by one ulp, 3.5e-18 m);
#: a real disagreement is many orders of magnitude larger. The same bound as
#: fmu-build's (build/src/ssp.rs SAME_NAME_RTOL).
SAME_NAME_RTOL = 1e-12
#: The pressure the estimator calls implausible for an absolute input
#: (fmu/src/model.rs IMPLAUSIBLE_ABSOLUTE_PA): gauge readings of a gripper at
#: rest are near 0, absolute ones near 100 kPa.
THRESHOLD_KPA = 20


def run_by_name(plant_params: dict, est_params: dict, n: int = 300):
    """Plant and estimator connected by name: every estimator input takes the
    plant's output of that name (P1, P2) or the command the plant gets
    (valves, gravity_dir). The inflation valve opens for 30 ms from 0.1 s (a few mm of
    travel, short of the end stop)."""
    plant = Fmu(PLANT_FMU).setup(plant_params)
    # The estimator through conftest's logger proxy, as a C importer logs.
    est = Instance(fmu_info("Mechanoreception")).init(params=est_params)
    fault_vr = est.info.var("sensor_fault").valueReference
    rec = {"y": [], "F_e": [], "true_y": [], "sensor_fault": []}
    try:
        inputs = [v.name for v in est.info.md.modelVariables if v.causality == "input"]
        for k in range(n):
            u = {"valve_inflate": 0.1 <= k * DT < 0.13, "valve_exhaust": False, "gravity_dir": 1.0}
            plant.set(u)
            plant.step(DT)
            p = plant.get(["P1", "P2", "true_y"])
            for name in inputs:
                est.set(name, p[name] if name in p else u[name])
            est.step(DT)
            rec["y"].append(est.real("y"))
            rec["F_e"].append(est.real("F_e"))
            rec["sensor_fault"].append(est.slave.getBoolean([fault_vr])[0])
            rec["true_y"].append(p["true_y"])
        messages = [(m.status, m.category, m.text) for m in est.logs.messages]
    finally:
        est.slave.terminate()
        est.free()
        plant.close()
    return messages, {k: np.asarray(v) for k, v in rec.items()}


def gauge_warnings(messages):
    return [m for m in messages if "gauge_inputs" in m[2] and "plausible absolute" in m[2]]


def test_defaults_connected_by_name_log_one_warning_naming_the_value_and_the_parameter():
    messages, _ = run_by_name({}, {})
    warned = gauge_warnings(messages)
    assert len(warned) == 1, messages
    status, category, text = warned[0]
    assert status == FMI2_WARNING and category == "logStatusWarning", warned
    # It names the input, its value in Pa, the bound and the fix.
    name, value = text.split(" Pa ", 1)[0].split(" = ")
    assert name in ("P1", "P2"), text
    assert abs(float(value)) < THRESHOLD_KPA * 1e3, text
    assert f"below {THRESHOLD_KPA} kPa" in text and "gauge_inputs = true" in text, text
    assert "sensor.gauge" in text and "  " not in text, text


def test_either_consistent_setting_is_silent_and_gives_the_same_estimate():
    # Gauge sensors read as gauge, or absolute sensors read as absolute.
    m_gauge, gauge = run_by_name({}, {"gauge_inputs": True})
    m_abs, absolute = run_by_name({"sensor.gauge": False}, {})
    assert gauge_warnings(m_gauge) == [] and gauge_warnings(m_abs) == []
    assert not gauge["sensor_fault"].any() and not absolute["sensor_fault"].any()
    # The two differ only in where p_atm is added (in the plant's sensor or
    # in the estimator), one rounding of a 1e5 Pa sum (~1.5e-11 Pa) per
    # sample; the estimator is a contracting filter, so the estimates agree
    # to far better than the sensor's 12-bit step (~100 Pa, ~0.03 mm of y).
    assert np.allclose(gauge["y"], absolute["y"], rtol=0, atol=1e-9), \
        np.abs(gauge["y"] - absolute["y"]).max()
    assert np.allclose(gauge["F_e"], absolute["F_e"], rtol=0, atol=1e-6), \
        np.abs(gauge["F_e"] - absolute["F_e"]).max()
    # And they estimate the plant: the slider moved some millimetres and y
    # follows it. Only roughly: this estimator is uncalibrated (the paper's
    # constants on this plant; 6.3 mm peak for 4.5 mm true, the thermal
    # transient of an unfitted tau_th), which the suite's accuracy tests fix
    # by calibrating on the rig; wiring is what is checked here.
    y_peak, true_peak = gauge["y"].max(), gauge["true_y"].max()
    assert true_peak > 3e-3
    assert 0.5 * true_peak < y_peak < 2 * true_peak, (y_peak, true_peak)


def test_defaults_read_as_absolute_are_wrong_which_is_why_the_warning_exists():
    # The failure the warning is about: the gauge readings taken for absolute.
    _, wrong = run_by_name({}, {})
    _, right = run_by_name({}, {"gauge_inputs": True})
    assert np.abs(wrong["y"] - right["y"]).max() > 1e-3 or wrong["sensor_fault"].any()


def test_every_same_named_variable_means_the_same_in_both_fmus():
    plant = {v.name: v for v in read_model_description(str(fmu_path("GripperPlant"))).modelVariables}
    est = {v.name: v for v in read_model_description(str(fmu_path("Mechanoreception"))).modelVariables}
    shared = sorted(set(plant) & set(est))
    assert {"P1", "P2", "valve_inflate", "valve_exhaust", "gravity_dir"} <= set(shared)
    for name in shared:
        p, e = plant[name], est[name]
        assert p.type == e.type, f"{name}: {p.type} on the plant, {e.type} on the estimator"
        assert p.unit == e.unit, f"{name}: unit {p.unit} on the plant, {e.unit} on the estimator"
        kinds = (p.causality, e.causality)
        # A by-name connection only makes sense from an output to an input,
        # or as one command given to both.
        assert kinds in {("output", "input"), ("input", "input"), ("parameter", "parameter")}, (name, kinds)
        if kinds == ("output", "input"):
            continue  # the plant's output has no start value to compare
        if p.type == "Real":
            a, b = float(p.start), float(e.start)
            assert abs(a - b) <= SAME_NAME_RTOL * max(abs(a), abs(b)), f"{name}: {a} vs {b}"
        else:
            assert p.start == e.start, f"{name}: {p.start} vs {e.start}"
    # The facts the two name differently: the atmosphere the plant's gauge
    # sensors are referenced to is the one the estimator adds.
    assert float(plant["gas.p_atm"].start) == float(est["p_atm"].start)
