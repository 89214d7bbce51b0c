"""``observer.lag_match`` (L1–L3 in estimator/src/observer.rs and
docs/model.md): the observer's K_O part compares the momentum, which the
velocity filter delays, with the model's prediction given the same delay.

Eq. 32 as written compares the delayed momentum with the sample's own forces,
and a slider swinging freely on the sealed chambers then reads a force
against its own speed. The expectation is the theory's: with the lag
matched the error no longer follows the slider's speed. Scored against the
realistic plant's ground truth, in the free swings of Fig. 17 after the hand
lets go: off the end stops, nothing touching, outside the onset-latency
budget after each step of the hand's force (the steps themselves no causal
estimate follows)."""
from __future__ import annotations

import numpy as np
import pytest

import metrics as M
import suite
from cosim import PLANT_FMU, cosimulate

T = M.TRANSIENT_TARGETS


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    assert PLANT_FMU.is_file(), "run `cargo run --release -p fmu-build` first"
    return suite.calibrated_fmu(tmp_path_factory.mktemp("lag_match"), None)[0]


def free_swing_error(fmu, name: str, lag_match: bool):
    """(slope of the F_e error against the true slider speed in N s/m, RMS
    error in N) over the free swings of the run."""
    sc = suite.BY_NAME[name].make()
    sc.estimator_params = {**sc.estimator_params, "observer.lag_match": lag_match}
    r = cosimulate(sc, estimator_fmu=fmu)
    t = np.asarray(r.t)
    force = M.mean_finger_force(r)
    e = r["est.F_e"] - force
    speed = np.gradient(r["true_y"], t)
    free = (force == 0.0) & ~r["est.at_stop"].astype(bool) & (t >= sc.phases[0][1])
    for _, t0, t1 in sc.phases:
        for step in (t0, t1):
            free &= ~((t >= step) & (t < step + T["onset_latency"]))
    assert free.sum() > 1000, free.sum()
    slope = float(np.polyfit(speed[free], e[free], 1)[0])
    return slope, float(np.sqrt(np.mean(e[free] ** 2)))


@pytest.mark.parametrize("name", ["passive_y0", "passive_y6"])
def test_matched_lag_takes_the_speed_out_of_the_free_swing_error(fmu, name):
    """Without the matching the error follows the speed (about −τ_v k per
    m/s: −1.4 and −2.3 N s/m on the demo gripper, 2026-12-22); with it the
    slope is a quarter of that at most, and the free swing's RMS error is
    lower (0.102 → 0.086 and 0.123 → 0.093 N)."""
    plain, plain_rms = free_swing_error(fmu, name, False)
    matched, matched_rms = free_swing_error(fmu, name, True)
    assert plain < -1.0, plain
    assert abs(matched) <= 0.25 * abs(plain), (matched, plain)
    assert matched_rms < plain_rms, (matched_rms, plain_rms)
