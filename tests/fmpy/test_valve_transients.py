"""Contact logic that valve and tube transients cannot fool (issue 12 across
the study population), on the realistic plant at the corner of the study's
tolerance band where the false contacts were: the fastest inflation valve
(valve.C_inflate +20 %) behind the most restrictive tube (tube.C_chamber
-20 %). The estimator is told only the tube's catalogue conductance
(scenarios.TUBE_CATALOGUE), as a real integrator would be.

Before this work the same corner gave, per run, 2-3 false contacts in the
free movement and in the grasp cycles, each 9-20 ms after the inflation
valve opened (unit 4 of the 40-unit study, seed 1). Every threshold below
is a target of the issue (metrics.TRANSIENT_TARGETS: no false contact,
onset <= 15 ms, loss <= 10 ms), not a fit to the present output."""
from __future__ import annotations

import numpy as np
import pytest

import metrics as M
import suite
from cosim import PLANT_FMU
from fmpy import read_model_description

T = M.TRANSIENT_TARGETS


def nominal(name: str) -> float:
    for v in read_model_description(str(PLANT_FMU)).modelVariables:
        if v.name == name:
            return float(v.start)
    raise KeyError(name)


@pytest.fixture(scope="module")
def corner(tmp_path_factory):
    assert PLANT_FMU.is_file(), "run `cargo run --release -p fmu-build` first"
    plant = {"valve.C_inflate": 1.2 * nominal("valve.C_inflate"),
             "tube.C_chamber": 0.8 * nominal("tube.C_chamber")}
    fmu = suite.calibrated_fmu(tmp_path_factory.mktemp("valve_corner"), plant)[0]
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = suite.run(suite.BY_NAME[name], fmu, plant)
        return cache[name]
    return get


def valve_openings(r) -> np.ndarray:
    return r.t[M.rising_edges(r["in.valve_inflate"])]


def test_free_movement_gives_no_false_contact(corner):
    """No object, the inflation valve opening again and again: no contact."""
    _, r, _ = corner("free_movement")
    assert len(valve_openings(r)) >= 10  # the valve transients are there
    assert not r["true_contact"].any()
    assert M.false_contacts(r) == 0, r.t[M.rising_edges(r["est.contact"])]


@pytest.mark.parametrize("name", ["grasp_cycles", "contact_loss"])
def test_grasps_give_no_false_contact_or_loss_and_a_fast_onset(corner, name):
    sc, r, m = corner(name)
    ev = M.contact_events(r)
    assert ev["false_contacts"] == 0, ev
    lat = ev["onset_latencies"]
    assert len(lat) == 3 and max(lat) <= T["onset_latency"], lat
    # One contact_lost per object taken away, none on a held grasp.
    assert m["alarms"] == len(sc.loss_times), m
    if sc.loss_times:
        assert max(m["latencies"]) <= T["loss_latency"], m["latencies"]
