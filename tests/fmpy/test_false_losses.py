"""False contact losses (issue 12): ``contact_lost`` must mean that the touch
the fingers felt is gone. Co-simulated on the default (realistic) plant with
the estimator calibrated on the simulated rig, scored over whole runs.

The ringing after a hand's push begins used to latch a loss 70-110 ms into
the push (the demo's passive_y6 run on this plant did, at 4.099 s, while the
hand still pushed with 3 N until 5 s). The bars are the issue's: no false
loss (``metrics.false_losses``, 0 in the target table's spirit of "contact
logic that ringing cannot fool"), and a real loss still flagged within the
10 ms contact-loss latency target (``metrics.TRANSIENT_TARGETS``)."""
from __future__ import annotations

import numpy as np
import pytest

import metrics as M
import suite
from cosim import PLANT_FMU

T = M.TRANSIENT_TARGETS


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    assert PLANT_FMU.is_file(), "run `cargo run --release -p fmu-build` first"
    fmu = suite.calibrated_fmu(tmp_path_factory.mktemp("false_losses"))[0]
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = suite.run(suite.BY_NAME[name], fmu)
        return cache[name]
    return get


@pytest.mark.parametrize("case", ["passive_y0", "passive_y6"])
def test_a_held_3_N_push_raises_no_contact_loss(runs, case):
    sc, r, _ = runs(case)
    (_, t0, t1), = [p for p in sc.phases if p[0] == "open"]
    push = (r.t >= t0) & (r.t < t1)
    # The scenario really pushes the fingers open with 3 N for the whole
    # phase, and the estimator reports it as contact: the loss the test is
    # about could happen.
    assert np.all(np.abs(M.mean_finger_force(r)[push][5:] - sc.push) < 0.05)
    c = r["est.contact"].astype(bool)
    assert c[push].any(), "the push was never reported as contact"
    onset = int(np.flatnonzero(push & c)[0])
    lost = r["est.contact_lost"].astype(bool)
    assert not lost[onset:np.flatnonzero(push)[-1] + 1].any(), \
        f"contact_lost raised at {r.t[onset + np.argmax(lost[onset:])]:.3f} s, the push holds until {t1} s"
    assert M.false_losses(r) == 0, r.t[M.rising_edges(lost)]


def test_real_losses_are_still_flagged_within_the_target(runs):
    sc, r, m = runs("contact_loss")
    assert len(m["latencies"]) == len(sc.loss_times) == 3
    assert max(m["latencies"]) <= T["loss_latency"], m["latencies"]
    assert M.false_losses(r) == 0, r.t[M.rising_edges(r["est.contact_lost"])]


def test_grasps_held_and_released_raise_no_contact_loss(runs):
    """The grasp cycles without a loss: the impacts' ringing and the
    exhaust's release must not raise contact_lost at all."""
    _, r, m = runs("grasp_cycles")
    assert m["contacts"] >= 3, m
    assert m["alarms"] == 0 and M.false_losses(r) == 0, r.t[M.rising_edges(r["est.contact_lost"])]
