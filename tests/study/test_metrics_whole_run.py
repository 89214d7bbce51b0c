"""The whole-run figures of tests/fmpy/metrics.py on hand-made signals
whose answers are known."""
from __future__ import annotations

import numpy as np
import pytest

import metrics as M
from cosim import Result


def run(n=2000, dt=1e-3) -> Result:
    t = (np.arange(n) + 1) * dt
    z = np.zeros(n)
    f = np.zeros(n, bool)
    return Result(t=t, signals={
        "true_y": z.copy(), "est.y": z.copy(), "true_x_f": z.copy(), "est.x_f": z.copy(),
        "true_F_e": z.copy(), "est.F_e": z.copy(), "true_contact": f.copy(), "est.contact": f.copy(),
        "est.contact_lost": f.copy(), "est.sensor_fault": f.copy()})


def test_errors_over_the_whole_run():
    r = run()
    r.signals["est.y"][:] = 1e-4
    r.signals["est.y"][1500] = 2e-3          # one spike counts: no settle window
    r.signals["est.F_e"][:1000] = 1.0        # 1 N error half of the time
    m = M.whole_run(r)
    assert m["y_max"] == pytest.approx(2e-3)
    assert m["y_mean"] == pytest.approx((1999 * 1e-4 + 2e-3) / 2000)
    assert m["F_max"] == 1.0 and m["F_std"] == pytest.approx(0.5)
    assert m["F_p99"] == 1.0
    assert m["duration"] == pytest.approx(2.0)


def test_the_bias_is_taken_only_while_the_object_is_held():
    r = run()
    assert np.isnan(M.whole_run(r)["F_bias"])       # never held: no bias to speak of
    r.signals["true_F_e"][500:1500] = 3.0            # held for 1 s at 3 N ...
    r.signals["est.F_e"][500:1500] = 3.2             # ... read 0.2 N high
    r.signals["est.F_e"][1500:] = -1.0               # off by 1 N after release, not held
    assert M.whole_run(r)["F_bias"] == pytest.approx(0.2)


def test_false_contacts_and_latencies():
    r = run()
    tc, ec = r.signals["true_contact"], r.signals["est.contact"]
    f = r.signals["true_F_e"]
    tc[500:900] = True          # true contact from t = 0.501 s,
    f[500:900] = np.linspace(0.0, 4.0, 400)  # its force reaching 1 N at t = 0.601 s
    ec[630:900] = True          # seen at 0.631 s: 30 ms latency, not a false contact
    ec[1200:1250] = True        # nothing true near: false
    ec[1400:1450] = True        # true contact starts 15 ms after: within ±20 ms, not false
    tc[1415:1500] = True
    f[1415:1500] = 2.0          # at 2 N at once; the estimate is already on: latency 0
    r.signals["est.contact_lost"][950:] = True
    m = M.whole_run(r, loss_times=[0.9])
    assert m["false_contacts"] == 1
    assert m["false_contacts_per_h"] == pytest.approx(1 * 3600 / 2.0)
    assert M.onset_latencies(r) == pytest.approx([0.030, 0.0])
    assert m["onset_latency"] == pytest.approx(0.030)
    assert m["loss_latency"] == pytest.approx(0.951 - 0.9)


def test_what_an_onset_latency_costs_in_force():
    """A squeeze rising at 2 N/s declared 30 ms after it crossed 1 N rose
    0.06 N meanwhile; a step to 3 N seen 2 ms late rose 0 N (it was at 3 N
    at the crossing already), one seen 2 samples early counts 0; a missed
    one is infinite; the run's figure is the worst."""
    r = run()
    tc, ec, f = r.signals["true_contact"], r.signals["est.contact"], r.signals["true_F_e"]
    tc[100:1000] = True
    f[100:1000] = 2.0 * (r.t[100:1000] - r.t[99])     # 2 N/s from t = 0.100 s: 1 N at 0.600 s
    ec[629:1000] = True                               # raised at 0.630 s
    tc[1200:1300] = True
    f[1200:1300] = 3.0
    ec[1202:1300] = True
    tc[1500:1600] = True
    f[1500:1600] = 1.5
    ec[1498:1600] = True
    assert M.onset_force_rises(r) == pytest.approx([0.060, 0.0, 0.0])
    assert M.whole_run(r)["onset_force_rise"] == pytest.approx(0.060)
    ec[629:1000] = False
    assert M.onset_force_rises(r)[0] == float("inf")


def test_a_hand_pushing_the_fingers_is_touch_not_a_false_contact():
    """The plant's true_contact is object contact only; a hand's push shows
    in the true finger forces alone. A contact raised while the hand pushes
    with 3 N is not false, one raised while it pushes below
    DETECTABLE_FORCE is (the push alone is no touch the estimator must see)."""
    r = run()
    f, ec = r.signals["true_F_e"], r.signals["est.contact"]
    f[200:400] = 3.0            # hand forcing the fingers open, no object
    ec[220:380] = True
    f[1000:1200] = 0.5          # a push too weak to be a contact
    ec[1050:1100] = True
    assert M.false_contacts(r) == 1
    f[1000:1200] = -3.0         # squeezing shut is touch too
    assert M.false_contacts(r) == 0


def test_a_missed_event_is_infinite_latency():
    r = run()
    r.signals["true_contact"][100:200] = True
    r.signals["true_F_e"][100:200] = np.linspace(0, 3, 100)
    m = M.whole_run(r, loss_times=[0.5])
    assert m["onset_latency"] == float("inf") and m["loss_latency"] == float("inf")


def test_a_touch_below_the_detection_threshold_has_no_latency():
    r = run()
    r.signals["true_contact"][100:200] = True
    r.signals["true_F_e"][100:200] = 0.9 * M.DETECTABLE_FORCE
    assert np.isnan(M.whole_run(r)["onset_latency"])


def test_per_finger_forces_are_scored_against_their_mean():
    r = run()
    r.signals["true_F_left"] = np.full(2000, 3.0)
    r.signals["true_F_right"] = np.full(2000, 1.0)
    r.signals["est.F_e"][:] = 2.0
    m = M.whole_run(r)
    assert m["F_max"] == 0.0 and m["F_spread"] == 2.0


def test_a_loss_after_a_true_release_is_not_false_one_during_a_held_push_is():
    """contact_lost raised 8 ms after the object left (true_contact falls)
    answers that loss; one raised 70 ms into a hand's held 3 N push, with
    the push going on for another 900 ms, answers nothing: a false loss."""
    r = run()
    tc, f, lost = r.signals["true_contact"], r.signals["true_F_e"], r.signals["est.contact_lost"]
    tc[100:500] = True
    f[100:500] = 3.0
    lost[508:520] = True          # 8 ms after the object left at index 500
    f[1000:1900] = 3.0            # a hand pushes the fingers open, no object
    lost[1070:1900] = True        # latched 70 ms into the push
    m = M.whole_run(r, loss_times=[0.501])
    assert M.false_losses(r) == 1
    assert m["false_losses"] == 1
    assert m["false_losses_per_h"] == pytest.approx(1 * 3600 / 2.0)
    assert m["loss_latency"] == pytest.approx(0.008)
    # The hand letting go is the end of a touch too: a loss raised 5 ms
    # after it is not false.
    lost[1070:1900] = False
    lost[1905:1950] = True
    assert M.false_losses(r) == 0
    # A loss in a run where nothing ever touched is false.
    r2 = run()
    r2.signals["est.contact_lost"][300:] = True
    assert M.false_losses(r2) == 1


def test_the_false_loss_window_edge():
    """The window is twice the 10 ms loss-latency target, on both sides of
    the true end: a loss at exactly 20 ms before or after it is not false,
    one a sample further away is."""
    assert M.FALSE_LOSS_WINDOW == pytest.approx(2 * M.TRANSIENT_TARGETS["loss_latency"])
    w = int(round(M.FALSE_LOSS_WINDOW / 1e-3))
    for shift, false in ((w, 0), (w + 1, 1), (-w, 0), (-w - 1, 1)):
        r = run()
        r.signals["true_contact"][100:1000] = True
        r.signals["true_F_e"][100:1000] = 3.0
        r.signals["est.contact_lost"][1000 + shift:1000 + shift + 5] = True
        assert M.false_losses(r) == false, shift
    # Per-finger forces: the touch ends when their mean falls below
    # DETECTABLE_FORCE, however the two differ.
    r = run()
    r.signals["true_F_left"] = np.zeros(2000)
    r.signals["true_F_right"] = np.zeros(2000)
    r.signals["true_F_left"][100:1000] = 3.0
    r.signals["true_F_right"][100:1200] = 0.5   # the mean falls below 1 N at 1000
    r.signals["est.contact_lost"][1010:1020] = True
    assert M.false_losses(r) == 0
    r.signals["true_F_right"][100:1200] = 2.5   # mean 1.25 N until 1200: the touch ends 190 ms after the edge
    assert M.false_losses(r) == 1
