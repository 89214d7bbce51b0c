"""Figures of merit for each scenario, computed against the plant's ground
truth. The test suite asserts on them and the demo report prints them."""
from __future__ import annotations

import numpy as np

from cosim import Result

#: Accuracy bars of the co-simulation issue, with the paper's hardware figures.
BARS = {
    "y_max": (0.5e-3, 0.95e-3),
    "y_mean": (0.12e-3, 0.238e-3),
    "F_std": (0.6, 1.233),
    "F_max": (1.1, 2.181),
    "loss_latency": (0.020, None),
    "stiffness_rel": (0.15, None),
}


def error_stats(e: np.ndarray) -> dict:
    """max |e|, mean |e| (the paper's "mean" of Fig. 12), mean and std of e."""
    return {"max": float(np.max(np.abs(e))), "mean_abs": float(np.mean(np.abs(e))),
            "mean": float(np.mean(e)), "std": float(np.std(e))}


def free_movement(r: Result) -> dict:
    return {"y": error_stats(r["est.y"] - r["true_y"]),
            "y_range": (float(r["true_y"].min()), float(r["true_y"].max()))}


def first_contact(r: Result) -> float:
    c = r["true_contact"].astype(bool)
    return float(r.t[np.argmax(c)]) if c.any() else float("nan")


def spring_force(r: Result, settle: float = 1.0) -> dict:
    w = r.t > first_contact(r) + settle
    return {"F": error_stats((r["est.F_e"] - r["true_F_e"])[w]),
            "y": error_stats((r["est.y"] - r["true_y"])[w]),
            "F_range": (float(r["true_F_e"][w].min()), float(r["true_F_e"][w].max())),
            "in_contact": float(r["true_contact"][w].mean())}


def _slope(x: np.ndarray, f: np.ndarray) -> float:
    a = np.column_stack([x, np.ones_like(x)])
    return float(np.linalg.lstsq(a, f, rcond=None)[0][0])


def stiffness(r: Result, half_width: float) -> dict:
    """The estimator's stiffness at the end of the grasp, against the true
    per-finger stiffness over the same contact phase: the least-squares slope
    of the true force against the true penetration (the estimator fits
    dF = k dx + b too)."""
    c = r["est.contact"].astype(bool)
    valid = r["est.stiffness_valid"].astype(bool)
    est = float(r["est.stiffness"][-1])
    if c.any():
        onset = int(np.argmax(c))
        w = np.zeros_like(c)
        w[onset:] = c[onset:]
        true = _slope(half_width - r["true_x_f"][w], r["true_F_e"][w])
        travel = float(r["true_x_f"][onset] - r["true_x_f"][w].min())
    else:
        true, travel = float("nan"), 0.0
    return {"estimated": est, "true": true, "rel_error": abs(est - true) / true if true else float("nan"),
            "valid": bool(valid[-1]), "travel": travel, "F_end": float(r["true_F_e"][-1])}


def passive_deltas(r: Result, t_ref: float, phases) -> dict:
    """Sign of each change during each phase, relative to just before it
    (the quantities of Fig. 17)."""
    out = {}
    for name, t0, t1 in phases:
        before = (r.t > t0 - 0.2) & (r.t < t0)
        during = (r.t > t1 - 0.3) & (r.t < t1)
        d = {}
        for key, sig in (("P1", "P1"), ("P2", "P2"), ("y", "est.y"), ("x_f", "est.x_f"), ("F_e", "est.F_e"),
                         ("true_F_e", "true_F_e")):
            d[key] = float(r[sig][during].mean() - r[sig][before].mean())
        d["F_error"] = float(np.max(np.abs((r["est.F_e"] - r["true_F_e"])[during])))
        out[name] = d
    return out


def rising_edges(flag: np.ndarray) -> np.ndarray:
    f = flag.astype(bool)
    return np.flatnonzero(f & ~np.concatenate([[False], f[:-1]]))


def contact_loss(r: Result, loss_times) -> dict:
    edges = r.t[rising_edges(r["est.contact_lost"])]
    latencies = []
    for tl in loss_times:
        after = edges[(edges >= tl) & (edges < tl + 0.5)]
        latencies.append(float(after[0] - tl) if len(after) else float("inf"))
    expected = [e for e in edges if any(tl <= e < tl + 0.5 for tl in loss_times)]
    return {"latencies": latencies, "alarms": len(edges), "false_alarms": len(edges) - len(expected),
            "contacts": len(rising_edges(r["est.contact"]))}


def contour(r: Result, surface, t0: float) -> dict:
    w = r.t >= t0
    s = np.array([surface(t) for t in r.t[w]])
    e = r["est.x_f"][w] - s
    return {"x_f": error_stats(e), "true_x_f": error_stats(r["true_x_f"][w] - s),
            "span": float(s.max() - s.min())}


def leak(r: Result, t_seal: float) -> dict:
    e = rising_edges(r["est.leak_suspected"])
    return {"flagged": bool(len(e)), "time": float(r.t[e[0]] - t_seal) if len(e) else float("nan"),
            "P2_drop": float(r["true_P2"][r.t > t_seal][0] - r["true_P2"][-1])}


def force_control(r: Result, target: float, t0: float) -> dict:
    w = r.t >= t0
    e = r["true_F_e"][w] - target
    return {"true_F": error_stats(e), "est_F": error_stats(r["est.F_e"][w] - target)}


# ---------------------------------------------------------------------------
# Whole-run figures of the transients issue (impacts, end stops, ringing,
# F_e_sigma). Every figure is taken over the whole run from the first true
# contact on, with no settle window; "onset" is the first ONSET_WINDOW
# seconds after each true contact begins, "steady" everything else.
# ---------------------------------------------------------------------------

#: Targets of the transients issue: F_e error max / p99 / std in N, the ±2σ
#: coverage band, the onset latency (true per-finger force crossing
#: detect.mu_cd → contact) and the contact-loss latency in s.
TRANSIENT_TARGETS = {"F_max": 1.5, "F_p99": 0.6, "F_std": 0.3, "coverage": (0.90, 0.98),
                     "onset_latency": 0.015, "loss_latency": 0.010}

#: Length of the onset part of a contact, s.
ONSET_WINDOW = 0.2


def _episodes(flag: np.ndarray) -> list[tuple[int, int]]:
    """(start, end) index pairs of the runs of True, end exclusive."""
    f = np.concatenate([[False], flag.astype(bool), [False]])
    d = np.diff(f.astype(int))
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)))


def force_whole_run(r: Result) -> dict:
    """F_e error statistics from the first true contact on (max, p99 and
    mean of |e|, mean and std of e), for the whole run, its onset parts and
    its steady part; the ±2 F_e_sigma coverage over the same samples."""
    tc = r["true_contact"].astype(bool)
    if not tc.any():
        return {}
    start = int(np.argmax(tc))
    e = (r["est.F_e"] - r["true_F_e"])[start:]
    onset = np.zeros(len(r.t), dtype=bool)
    for a, _ in _episodes(tc):
        onset[a:a + int(round(ONSET_WINDOW / (r.t[1] - r.t[0])))] = True
    onset = onset[start:]

    def stats(x):
        if len(x) == 0:
            return {"max": float("nan"), "p99": float("nan"), "mean_abs": float("nan"), "mean": float("nan"),
                    "std": float("nan")}
        a = np.abs(x)
        return {"max": float(a.max()), "p99": float(np.percentile(a, 99)), "mean_abs": float(a.mean()),
                "mean": float(x.mean()), "std": float(x.std())}

    out = {"all": stats(e), "onset": stats(e[onset]), "steady": stats(e[~onset]), "t0": float(r.t[start])}
    if "est.F_e_sigma" in r.signals:
        s = r["est.F_e_sigma"][start:]
        out["coverage"] = float(np.mean(np.abs(e) <= 2.0 * s))
        out["sigma_median"] = float(np.median(s))
    return out


def contact_events(r: Result, mu_cd: float = 1.0) -> dict:
    """Contact flags against the truth over the whole run, by the whole-run
    definitions below (one definition for the demo, the tests and the study):
    false contacts by :func:`false_contacts` (a rise of ``est.contact`` with
    no true contact within +-20 ms), onset latencies by
    :func:`onset_latencies` from the true force crossing ``mu_cd``."""
    stop = r["est.at_stop"].astype(bool) if "est.at_stop" in r.signals else np.zeros(len(r.t), bool)
    return {"false_contacts": false_contacts(r), "onset_latencies": onset_latencies(r, min_force=mu_cd),
            "true_contacts": len(_episodes(r["true_contact"].astype(bool))),
            "at_stop_episodes": len(_episodes(stop))}


# -- Whole-run figures (the tolerance study and the demo score alike) -------
#
# Every figure below is taken over the whole run: no settle window, no phase
# skipped. Transients after a valve switch, an impact or an end-stop hit
# count like the rest, since a controller using the estimate sees them too.

#: An estimated contact that rises with no true contact within this time on
#: either side is a false contact event (issue 11).
FALSE_CONTACT_WINDOW = 0.020
#: A true event that the estimator has not answered within this time counts
#: as missed (latency = inf).
LATENCY_LIMIT = 0.5


def falling_edges(flag: np.ndarray) -> np.ndarray:
    f = flag.astype(bool)
    return np.flatnonzero(~f & np.concatenate([[False], f[:-1]]))


def mean_finger_force(r: Result) -> np.ndarray:
    """The true force the estimator's per-finger F_e is scored against: the
    mean of the two fingers' forces where the plant reports them
    (``true_F_left``/``true_F_right``), else its symmetric ``true_F_e``."""
    if "true_F_left" in r.signals and "true_F_right" in r.signals:
        return 0.5 * (r["true_F_left"] + r["true_F_right"])
    return r["true_F_e"]


def finger_spread(r: Result) -> float:
    """max |F_left - F_right| over the run (0 for a plant with one force)."""
    if "true_F_left" in r.signals and "true_F_right" in r.signals:
        return float(np.max(np.abs(r["true_F_left"] - r["true_F_right"])))
    return 0.0


def false_contacts(r: Result, window: float = FALSE_CONTACT_WINDOW) -> int:
    """Rising edges of the estimated ``contact`` with nothing true touching
    the fingers anywhere within +-window of the edge.

    Touching is the plant's object contact (``true_contact``) or an external
    force of at least DETECTABLE_FORCE on the fingers of any other origin:
    ``contact`` is defined as F_e above ``detect.mu_cd`` (README, outputs),
    and the plant's true finger forces include the hand's ``F_push``, which
    ``true_contact`` leaves out. A hand forcing the fingers open with 3 N
    (Fig. 17) is touch the estimator should report, not a false alarm."""
    true_c = r["true_contact"].astype(bool) | (np.abs(mean_finger_force(r)) >= DETECTABLE_FORCE)
    # Cumulative count of true-contact samples: any true contact in [a, b)
    # is a difference of two entries.
    cum = np.concatenate([[0], np.cumsum(true_c)])
    n = 0
    for i in rising_edges(r["est.contact"]):
        a = int(np.searchsorted(r.t, r.t[i] - window, side="left"))
        b = int(np.searchsorted(r.t, r.t[i] + window, side="right"))
        if cum[b] - cum[a] == 0:
            n += 1
    return n


#: A true contact whose force never reaches this is below the estimator's
#: detection threshold (its default ``detect.mu_cd``) and has no onset latency.
DETECTABLE_FORCE = 1.0


def _onsets(r: Result, limit: float, min_force: float):
    """For each true contact whose mean finger force reaches ``min_force``:
    the index where it crosses it, and the index of the first estimated
    contact since the touch began (None if not within limit after the
    crossing)."""
    est = r["est.contact"].astype(bool)
    force = mean_finger_force(r)
    ends = falling_edges(r["true_contact"])
    for i in rising_edges(r["true_contact"]):
        later_ends = ends[ends > i]
        j = int(later_ends[0]) if len(later_ends) else len(r.t)
        above = np.flatnonzero(force[i:j] >= min_force)
        if not len(above):
            continue
        c = i + int(above[0])
        stop = int(np.searchsorted(r.t, r.t[c] + limit, side="left"))
        seen = np.flatnonzero(est[i:stop])
        yield c, (i + int(seen[0]) if len(seen) else None)


def onset_latencies(r: Result, limit: float = LATENCY_LIMIT, min_force: float = DETECTABLE_FORCE) -> list[float]:
    """For each true contact whose mean finger force reaches ``min_force``,
    the time from that crossing to the first estimated contact since the
    touch began (negative if the estimate saw it first; inf if not within
    limit after the crossing). Timing from the crossing, not the first
    touch, keeps a slow squeeze's rise time out of the detector's latency."""
    return [float("inf") if k is None else float(r.t[k] - r.t[c]) for c, k in _onsets(r, limit, min_force)]


def onset_force_rises(r: Result, limit: float = LATENCY_LIMIT, min_force: float = DETECTABLE_FORCE) -> list[float]:
    """For each true contact of :func:`onset_latencies`, how much the true
    mean finger force rose from its crossing of ``min_force`` to the sample
    where ``contact`` was first raised [N] (0 if the estimate saw it first;
    inf if not within limit after the crossing).

    What an onset latency cost in force. The latency of a slow squeeze is
    the estimate's force error over the force's rate of rise (at 2 N/s a
    0.03 N error is 15 ms), so a long latency there costs little force; a
    short one at an impact that rises 3 N in 5 ms costs much."""
    force = mean_finger_force(r)
    return [float("inf") if k is None else float(force[max(k, c)] - force[c])
            for c, k in _onsets(r, limit, min_force)]


def loss_latencies(r: Result, loss_times, limit: float = LATENCY_LIMIT) -> list[float]:
    """For each time the object was taken away, the time to the first rising
    edge of ``contact_lost`` (inf if none within limit)."""
    edges = r.t[rising_edges(r["est.contact_lost"])]
    out = []
    for tl in loss_times:
        after = edges[(edges >= tl) & (edges < tl + limit)]
        out.append(float(after[0] - tl) if len(after) else float("inf"))
    return out


#: A rising edge of ``contact_lost`` with no true touch ending within this
#: time on either side is a false contact loss. Twice the loss-latency target
#: (TRANSIENT_TARGETS["loss_latency"], 10 ms): a loss reported up to the
#: target after the touch ended is on time, and one reported up to the target
#: again later is still the answer to that loss (late, which the loss latency
#: scores against its target), not a loss of its own. Before the true end, the
#: same margin admits an estimate whose fall is detected while the true force
#: is still on its way below DETECTABLE_FORCE (an object sliding out). It is
#: also FALSE_CONTACT_WINDOW, so both flags are judged alike.
FALSE_LOSS_WINDOW = 2.0 * TRANSIENT_TARGETS["loss_latency"]


def touch_ends(r: Result) -> np.ndarray:
    """Indices where a true touch of the fingers ends: the plant's object
    contact (``true_contact``) falling, or the mean finger force's magnitude
    falling below DETECTABLE_FORCE (a hand letting go: its push is in the
    true finger forces, not in ``true_contact``)."""
    pushed = np.abs(mean_finger_force(r)) >= DETECTABLE_FORCE
    return np.union1d(falling_edges(r["true_contact"]), falling_edges(pushed))


def false_losses(r: Result, window: float = FALSE_LOSS_WINDOW) -> int:
    """Rising edges of the estimated ``contact_lost`` at which no true touch
    ended (:func:`touch_ends`) within +-window of the edge.

    ``contact_lost`` tells a controller that the object it held is gone; one
    raised while the object or a hand still presses the fingers (the ringing
    after a push's onset) is a dropped object that was never dropped."""
    ends = r.t[touch_ends(r)]
    n = 0
    for i in rising_edges(r["est.contact_lost"]):
        if not np.any(np.abs(ends - r.t[i]) <= window + 1e-9):
            n += 1
    return n


def _worst(xs) -> float:
    return float(max(xs)) if len(xs) else float("nan")


def whole_run(r: Result, loss_times=(), half_width: float | None = None) -> dict:
    """The study's figures of one run, flat (one table row):

    - ``y_max``, ``y_mean``: max and mean |y - true_y| [m];
    - ``x_f_max``: max |x_f - true_x_f| [m];
    - ``F_std``, ``F_max``, ``F_p99``: std, max and 99th percentile of
      |F_e - mean finger force| [N] (std of the signed error);
    - ``F_bias``: mean signed F_e error while the mean finger force is at
      least DETECTABLE_FORCE, i.e. held (nan: never) [N] (issue 16's bias);
    - ``F_spread``: max difference of the two fingers' true forces [N];
    - ``false_contacts`` and ``false_contacts_per_h``;
    - ``false_losses`` and ``false_losses_per_h`` (:func:`false_losses`);
    - ``onset_latency``: worst contact onset latency [s], from the true force
      reaching DETECTABLE_FORCE to the estimated contact (nan: no such
      contact; inf: one was missed);
    - ``onset_force_rise``: the largest rise of the true force during an
      onset latency (:func:`onset_force_rises`) [N] (nan, inf as above);
    - ``loss_latency``: worst contact-loss latency over ``loss_times`` [s];
    - ``stiffness_rel``: relative stiffness error at the end of a grasp,
      for runs given the object's ``half_width`` (nan otherwise);
    - ``sensor_faults``: samples the estimator rejected.
    """
    dur = float(r.t[-1] - r.t[0] + (r.t[1] - r.t[0])) if len(r.t) > 1 else float("nan")
    ey = np.abs(r["est.y"] - r["true_y"])
    force = mean_finger_force(r)
    ef = r["est.F_e"] - force
    held = force >= DETECTABLE_FORCE
    fc = false_contacts(r)
    fl = false_losses(r)
    out = {
        "duration": dur,
        "y_max": float(ey.max()), "y_mean": float(ey.mean()),
        "x_f_max": float(np.max(np.abs(r["est.x_f"] - r["true_x_f"]))),
        "F_std": float(np.std(ef)), "F_max": float(np.max(np.abs(ef))),
        "F_p99": float(np.percentile(np.abs(ef), 99)),
        "F_bias": float(ef[held].mean()) if held.any() else float("nan"),
        "F_spread": finger_spread(r),
        "false_contacts": fc, "false_contacts_per_h": fc * 3600.0 / dur,
        "false_losses": fl, "false_losses_per_h": fl * 3600.0 / dur,
        "onset_latency": _worst(onset_latencies(r)),
        "onset_force_rise": _worst(onset_force_rises(r)),
        "loss_latency": _worst(loss_latencies(r, loss_times)),
        "stiffness_rel": float("nan"),
        "sensor_faults": int(np.count_nonzero(r["est.sensor_fault"])),
    }
    if half_width is not None:
        out["stiffness_rel"] = float(stiffness(r, half_width)["rel_error"])
    return out
