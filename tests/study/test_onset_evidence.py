"""Recorded cases of the tolerance study (seed 1) where the estimate
crossed `detect.mu_cd` with nothing touching the fingers: unit 119 in
free_movement (at 6.09 s, 1.48 N for one sample while F_e_sigma was 1.63 N)
and unit 66 in thermal_steps. Both were the only false contacts of the
200-unit study before the onset rule (D2, estimator/src/detection.rs):
a contact onset needs F_e `detect.onset_sigmas` times F_e_sigma above zero.

The threshold is the issue's target: no false contact. Ground truth is the
plant's (nothing touches the fingers in either scenario). The same units
with the rule switched off (`detect.onset_sigmas` = 0) still raise the
contact, so the passing runs are the rule's doing, not a change of the
plant or of the draw.
"""
from __future__ import annotations

import pytest

from study.pipeline import Config, run_unit

CASES = [(119, "free_movement"), (66, "thermal_steps")]


def run(unit: int, scenario: str, *estimator: tuple):
    res = run_unit(Config(seed=1, scenarios=(scenario,), estimator_overrides=estimator), unit, traces=True)
    assert res.calibration == "ok", res.calibration
    return res.rows[0], res.traces[scenario]


@pytest.mark.parametrize("unit,scenario", CASES)
def test_an_estimate_within_its_uncertainty_of_zero_starts_no_contact(unit, scenario):
    row, r = run(unit, scenario)
    assert row["false_contacts"] == 0, row
    # Nothing touches the fingers in these scenarios: no contact at all.
    assert not r["true_contact"].any()
    assert not r["est.contact"].any(), float(r.t[r["est.contact"].astype(bool)][0])


@pytest.mark.parametrize("unit,scenario", CASES)
def test_without_the_rule_the_same_unit_raises_a_false_contact(unit, scenario):
    row, _ = run(unit, scenario, ("detect.onset_sigmas", 0.0))
    assert row["false_contacts"] >= 1, row
