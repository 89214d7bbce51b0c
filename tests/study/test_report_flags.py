"""The study report's false-flag figures on a hand-made result table: each
unit's false contacts and false contact losses per hour over all its runs,
the pooled rate, and the per-scenario counts."""
from __future__ import annotations

from types import SimpleNamespace

import pytest

from study import report as R


def rows():
    # Unit 0: one false loss in a 6 s passive run, none in a 30 s grasp run;
    # unit 1: two false contacts in the grasp run, no false loss.
    def row(unit, scen, dur, fc, fl):
        return {"unit": unit, "scenario": scen, "calibration": "ok", "duration": dur, "false_contacts": fc,
                "false_losses": fl, **{c: 0.0 for c, *_ in R.FIGURES if not c.startswith("false_")}}
    return [row(0, "passive", 6.0, 0, 1), row(0, "grasp", 30.0, 0, 0),
            row(1, "passive", 6.0, 0, 0), row(1, "grasp", 30.0, 2, 0)]


def test_false_losses_per_hour_are_pooled_over_each_units_runs():
    u = R.per_unit(rows())
    assert u[0]["false_losses_per_h"] == pytest.approx(1 * 3600 / 36.0)
    assert u[1]["false_losses_per_h"] == 0.0
    assert u[1]["false_contacts_per_h"] == pytest.approx(2 * 3600 / 36.0)


def test_the_report_shows_false_losses_by_unit_pooled_and_by_scenario():
    rs = rows()
    units = [SimpleNamespace(index=i, calibration="ok", params={}) for i in (0, 1)]
    res = SimpleNamespace(rows=rs, units=units, workers=1, wall=1.0)
    text = R.markdown(res, SimpleNamespace(seed=1, master="rust"), {}, None, {})
    # Population: median (nearest rank, higher) and worst of 0 and 100 per hour.
    assert "| false contact losses [1/h] | 100 | 100 | 100 | 0 |" in text
    # Pooled: 1 loss and 2 contacts in 72 s.
    assert "2 false contacts (100 per hour), 1 false contact losses (50 per hour)" in text
    # By scenario: per-run median / p95 / worst, then the sum over units.
    assert "| passive | 0 / 0 / 0 | 0 | 1 / 1 / 1 | 1 |" in text
    assert "| grasp | 2 / 2 / 2 | 2 | 0 / 0 / 0 | 0 |" in text


def test_the_report_says_what_the_study_changed_from_the_defaults():
    """--set and --estimator-set change what the figures mean: the report
    names each setting and its value, and says nothing when there is none."""
    from study.pipeline import Config
    units = [SimpleNamespace(index=i, calibration="ok", params={}) for i in (0, 1)]
    res = SimpleNamespace(rows=rows(), units=units, workers=1, wall=1.0)
    plain = R.markdown(res, Config(), {}, None, {})
    assert "Changed from the defaults" not in plain
    changed = R.markdown(res, Config(overrides=(("sensor.noise_std", 200.0),),
                                     estimator_overrides=(("detect.onset_sigmas", 0.0),)), {}, None, {})
    assert "`sensor.noise_std` = 200" in changed and "(`--set`)" in changed
    assert "`detect.onset_sigmas` = 0" in changed and "(`--estimator-set`)" in changed
