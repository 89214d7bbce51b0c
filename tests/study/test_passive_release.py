"""Recorded cases of the tolerance study (seed 1): a hand squeezes the
sealed gripper's fingers with 3 N for a second and lets go (Fig. 17,
passive_y0 and passive_y6). Before the end-stop leaving rule (S7) and the
contact evidence while the fingers open (S8, docs/model.md, the end stops)
these units raised a contact with nothing touching, 30-40 ms after the
release, when F_e overshot to 1.0-1.3 N at the turn of the fingers' swing
open; and unit 13 kept the hand's held -2.4 N for 45 ms after it let go of
the fingers resting on the upper stop.

The thresholds are the issue's targets (metrics.TRANSIENT_TARGETS): no
false contact, and the F_e bound outside the onset-latency budget after the
hand's force steps (a step no causal estimator follows within a sample).
"""
from __future__ import annotations

import numpy as np
import pytest

import metrics as M
from study.pipeline import Config, run_unit

T = M.TRANSIENT_TARGETS
RELEASE, PUSH = 3.0, 4.0  # the squeeze ends, the push opening the fingers begins

#: (unit, scenario) of seed 1 that raised a false contact after the release
#: (results.csv of a 40-unit study before S7/S8).
FALSE_CONTACT_CASES = [(2, "passive_y0"), (8, "passive_y0"), (13, "passive_y0"), (29, "passive_y0"),
                       (7, "passive_y6"), (14, "passive_y6")]


@pytest.fixture(scope="module")
def traces():
    cache = {}

    def get(unit):
        if unit not in cache:
            res = run_unit(Config(seed=1, scenarios=("passive_y0", "passive_y6")), unit, traces=True)
            assert res.calibration == "ok", res.calibration
            cache[unit] = res
        return cache[unit]
    return get


@pytest.mark.parametrize("unit,scenario", FALSE_CONTACT_CASES)
def test_the_released_squeeze_raises_no_false_contact(traces, unit, scenario):
    res = traces(unit)
    r = res.traces[scenario]
    row = next(x for x in res.rows if x["scenario"] == scenario)
    assert row["false_contacts"] == 0, row
    # Nothing touches the fingers from the release until the push: no
    # contact is raised there at all (the whole-run count allows +-20 ms).
    w = (r.t >= RELEASE) & (r.t < PUSH)
    assert not r["est.contact"][w].any(), float(r.t[w][np.argmax(r["est.contact"][w])])


def test_the_force_held_at_the_stop_is_given_up_when_the_hand_lets_go(traces):
    """Unit 13, passive_y6: the squeeze drives the slider onto the upper
    stop, where it rests; after the release the estimate is within the F_e
    bound once the onset-latency budget has passed."""
    r = traces(13).traces["passive_y6"]
    stop = r["est.at_stop"].astype(bool)
    rest = (r.t >= RELEASE - 0.1) & (r.t < RELEASE)
    assert stop[rest].all() and (r["est.y"][rest] > 9.5e-3).all(), "the slider does not rest on the stop"
    e = np.abs(r["est.F_e"] - M.mean_finger_force(r))
    w = (r.t >= RELEASE + T["onset_latency"]) & (r.t < PUSH)
    assert e[w].max() <= T["F_max"], (float(e[w].max()), float(r.t[w][np.argmax(e[w])]))
