"""Metrics of objectives and constraints, from real runs: sea states, winches, inertial swing."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cditm
from cditm.design import objectives as O
from cditm.design.evaluate import Evaluator
from cditm.design.spec import OptimizeSpec


def _spec(**over):
    data = {"base": {"law": "damping", "t_end": 8.0, "window_start": 2.0},
            "variables": [{"name": "F1s", "bounds": [30.0, 50.0]}],
            "scenarios": [{"roll": 8.0}], "objectives": [{"metric": "max_tension"}]}
    data.update(over)
    return OptimizeSpec.from_dict(data)


def test_metrics_match_the_run_they_come_from():
    spec = _spec(objectives=[{"metric": "psi_i_inertial_peak"}],
                 constraints=[{"metric": "psi_o_range", "max": 1.0},
                              {"metric": "rms_reduction", "min": 0.0}])
    ev = Evaluator(spec, workers=1)
    b = ev.evaluate(np.array([[40.0]]))
    r = cditm.simulate(cditm.Config(theta1y_amp=8.0), law="damping", t_end=8.0,
                       window_start=2.0)
    n = cditm.simulate(cditm.Config(theta1y_amp=8.0), law="none", t_end=8.0, window_start=2.0)
    m, mn = r.metrics(), n.metrics()
    q = {name: ev.metrics.index(name) for name in ev.metrics}
    assert b.objectives[0, 0] == m.swing["psi_i_inertial"].peak
    assert b.metrics[0, 0, q["max_tension"]] == max(m.tensions[t][1] for t in ("T1", "T2", "T3"))
    assert b.metrics[0, 0, q["rms_reduction"]] == pytest.approx(
        1 - m.swing["psi_i"].rms / mn.swing["psi_i"].rms, rel=1e-12)
    ratio = min(m.tensions[t][0] / f for t, f in zip(("T1", "T2", "T3"), r.statics.F_s,
                                                      strict=True))
    assert b.metrics[0, 0, q["min_tension_ratio"]] == pytest.approx(ratio, rel=1e-12)
    red = b.metrics[0, 0, q["rms_reduction"]]
    assert b.feasible[0] == (red >= 0.0)
    assert b.violation[0] == pytest.approx(max(0.0, -red) / 1e-3)


def test_winch_metrics_and_a_sea_state_scenario():
    spec = _spec(base={"law": "winch-tracking", "t_end": 6.0, "window_start": 1.0},
                 scenarios=[{"roll": 6.0, "weight": 2.0},
                            {"sea_state": 4, "seed": 3, "froude_scale": 30.0}],
                 objectives=[{"metric": "winch_torque_rms", "aggregate": "mean"}],
                 constraints=[{"metric": "winch_power_peak", "max": 1e3}, {"metric": "no_slack"}])
    ev = Evaluator(spec, workers=2)
    b = ev.evaluate(np.array([[35.0], [45.0]]))
    assert np.all(b.status == 0)
    q = ev.metrics.index("winch_torque_rms")
    per = b.metrics[:, :, q]
    assert np.all(per > 0) and np.all(np.isfinite(per))
    np.testing.assert_allclose(b.objectives[:, 0], (2 * per[:, 0] + per[:, 1]) / 3)


def test_winch_metric_needs_a_winch_law_and_unknown_metrics_are_named():
    with pytest.raises(cditm.errors.ConfigError, match="needs a law with winch dynamics"):
        _spec(objectives=[{"metric": "winch_power_rms"}])
    with pytest.raises(cditm.errors.ConfigError, match="did you mean 'max_tension'"):
        _spec(objectives=[{"metric": "max_tensoin"}])


def test_violation_and_aggregate():
    assert O.violation("peak_reduction", 0.8, 0.76, None) == 0.0
    assert O.violation("peak_reduction", 0.38, 0.76, None) == pytest.approx(0.5)
    assert O.violation("max_tension", math.nan, None, 10.0) == 1e6
    assert O.violation("no_slack", -2.0, None, None) > 2.0
    w = np.array([1.0, 3.0])
    assert O.aggregate(np.array([1.0, 2.0]), w, "min", "worst") == 2.0
    assert O.aggregate(np.array([1.0, 2.0]), w, "max", "worst") == 1.0
    assert O.aggregate(np.array([1.0, 2.0]), w, "min", "mean") == 1.75
