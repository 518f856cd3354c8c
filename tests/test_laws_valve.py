"""The dead-band valve (law winch-deadband) holds the eq. 24 band, and its snap loads converge.

The rig kept tagline II within 7.94-13.94 N (paper, Section V); with the valve's states
(spool lag, set points inside the band, hysteresis; cditm.laws.winch) the model does so at
Table 1 within 0.3 N, and the peak tension changes by less than 2 % when the step halves.
"""

from __future__ import annotations

import numpy as np
import pytest

import cditm
from cditm import Config

PAPER_BAND_II = (7.94, 13.94)  # [N] Section V


@pytest.fixture(scope="module")
def table1():
    return cditm.simulate(Config(), law="winch-deadband", t_end=30.0)


def test_tagline_II_stays_in_the_rig_band_within_0p3_N(table1):
    lo, hi = PAPER_BAND_II
    t2 = table1["T2"][table1.t >= table1.window[0]]
    assert t2.min() >= lo - 0.3 and t2.max() <= hi + 0.3
    band = table1.law_report["band"]["II"]
    assert band["worst_excursion_N"] < 0.3
    assert band["fraction_outside"] < 0.05  # was 0.89 with an instant valve at the edge
    assert table1.law_report["slack_events"] == []


def test_valve_is_a_state_with_its_output(table1):
    assert "valve_II" in table1.state_labels
    u = table1["valve2"]
    assert u.min() >= -1.0 - 1e-9 and u.max() <= 1.0 + 1e-9
    assert u.min() < -0.9 and u.max() > 0.9  # both sides open during the run
    assert np.mean(np.abs(u) < 0.05) > 0.005  # and closes at the turns (the rope is stiff)


def test_an_instant_valve_at_the_band_edge_chatters_outside():
    """The old model (no set-point margin, an almost instant spool) leaves the band often."""
    r = cditm.simulate(Config(winch_valve_margin=0.0, winch_valve_time=1e-3),
                       law="winch-deadband", t_end=20.0)
    assert r.law_report["band"]["II"]["fraction_outside"] > 0.2


@pytest.mark.parametrize("roll", [6.0, 8.0])
def test_snap_loads_converge_when_the_step_halves(roll):
    cfg = Config(theta1y_amp=roll)
    peaks = []
    for dt in (0.01 / 3, 0.01 / 6):
        m = cditm.simulate(cfg, law="winch-deadband", t_end=30.0, dt=dt).metrics()
        peaks.append(max(m.tensions[k][1] for k in ("T1", "T2", "T3")))
    assert abs(peaks[1] / peaks[0] - 1.0) < 0.02


def test_bad_valve_parameters_get_one_line_errors():
    for name, value in (("winch_valve_time", 0.0), ("winch_valve_margin", -1.0),
                        ("winch_valve_hyst", -0.1)):
        with pytest.raises(cditm.errors.ConfigError) as exc:
            Config(**{name: value})
        assert name in str(exc.value) and "\n" not in str(exc.value)
