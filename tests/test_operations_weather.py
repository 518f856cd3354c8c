"""Criteria, the DNV-ST-N001 alpha factor, the North Atlantic scatter diagram, workability."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from cditm.cli import main
from cditm.errors import ConfigError
from cditm.operations import weather
from cditm.operations.criteria import Criteria, load_criteria
from cditm.operations.workability import read_scatter, tp_from_tz, tz_over_tp, workability

ROOT = Path(__file__).resolve().parents[1]

# printed row totals of DNV-RP-C205 Table C-2 (Hs 0.5 .. 16.5 m) and column totals (Tz)
ROW_TOTALS = [3050, 22575, 23810, 19128, 13289, 8328, 4806, 2586, 1309, 626, 285, 124, 51, 21,
              8, 3, 1]
COLUMN_TOTALS = [0, 0, 1, 165, 2091, 9280, 19922, 24879, 20870, 12898, 6245, 2479, 837, 247, 66,
                 16, 3, 1]


def test_north_atlantic_scatter_diagram_totals():
    sc = read_scatter("north-atlantic")
    assert sc.period_kind == "tz" and "Table C-2" in sc.source
    assert sc.total == pytest.approx(100000.0, abs=0.5)
    hs = np.arange(0.5, 17.0, 1.0)
    rows = [sc.weight[sc.hs == h].sum() for h in hs]
    assert np.allclose(rows, ROW_TOTALS, atol=0.6)  # cells rounded to 0.1
    tz = np.arange(1.5, 19.0, 1.0)
    cols = [sc.weight[sc.period == t].sum() for t in tz]
    assert np.allclose(cols, COLUMN_TOTALS, atol=0.6)


def test_tz_to_tp():
    assert tz_over_tp(1.0) == pytest.approx(0.7104, rel=2.5e-3)  # the fit at gamma = 1
    assert tp_from_tz(2.0, 7.104, "pm") == pytest.approx(10.0, rel=1e-3)
    tp = tp_from_tz(3.0, 6.5)
    from cditm.sea.spectra import dnv_gamma

    assert tp * tz_over_tp(dnv_gamma(3.0, tp)) == pytest.approx(6.5, rel=1e-10)


def test_workability_counts_the_operable_sea_states(tmp_path):
    path = tmp_path / "site.csv"
    path.write_text("# toy site\nhs_m,tp_s,occurrences\n1,8,50\n2,8,30\n3,8,10\n1,20,10\n")
    sc = read_scatter(path)
    limits = [{"variant": "damping/cditm", "law": "damping", "mechanism": "cditm",
               "heading": 90.0, "tp": tp, "hs_limit_interp": hs}
              for tp, hs in ((6.0, 1.5), (10.0, 2.5))]
    (w,) = workability(limits, sc)
    assert w["workability"] == pytest.approx(0.8)  # Hs 1 and 2 at Tp 8 (limit 2.0 there)
    assert w["outside"] == pytest.approx(0.1)      # Tp 20 is outside the grid
    bad = tmp_path / "bad.csv"
    bad.write_text("hs_m,tz_s,occurrences\n1,x,3\n")
    with pytest.raises(ConfigError, match="line 2"):
        read_scatter(bad)


def test_alpha_factor_tables_and_the_72_hour_limit():
    ww = weather.weather_window(10.0, 2.0, 2.0, "C")
    assert ww.reference_h == 12.0 and ww.alpha == 0.76
    assert ww.hs_forecast == pytest.approx(1.52)
    assert weather.weather_window(20.0, 10.0, 3.0, "C").alpha == pytest.approx(0.72)  # 36 h
    assert weather.weather_window(6.0, 0.0, 0.5, "B").alpha == 0.72  # below the first column
    assert weather.weather_window(6.0, 0.0, 12.0, "B").alpha == 0.89  # beyond the last
    long = weather.weather_window(60.0, 24.0, 2.0)
    assert not long.weather_restricted and long.alpha is None
    assert "72 h" in long.warning and "unrestricted" in long.warning
    with pytest.raises(ConfigError, match="forecast-level"):
        weather.weather_window(10.0, 0.0, 2.0, "Z")
    with pytest.raises(ConfigError, match="operation-hours"):
        weather.weather_window(-1.0, 0.0, 2.0)
    # each table falls with the period and rises with Hs
    for table in weather.TABLES.values():
        a = np.array(table.alpha)
        assert np.all(np.diff(a, axis=0) <= 0) and np.all(np.diff(a, axis=1) >= 0)


def test_weather_window_command(capsys):
    assert main(["weather-window", "--operation-hours", "8", "--contingency-hours", "4",
                 "--hs-limit", "2.5", "--json"]) == 0
    import json

    out = json.loads(capsys.readouterr().out)
    assert out["reference_h"] == 12.0 and out["alpha"] == pytest.approx(0.7675)
    assert main(["weather-window", "--operation-hours", "70", "--contingency-hours", "10",
                 "--hs-limit", "2"]) == 0
    assert "weather-unrestricted" in capsys.readouterr().err


def test_criteria_from_toml_and_options(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text("[criteria]\npsi_i = 8.0\nhoist_daf = 1.3\ncharacteristic = 'gumbel_p90'\n")
    c = load_criteria(cfg, ["psi_i=6", "excursion=0.05"])
    assert dict(c.limits) == {"psi_i": 6.0, "excursion": 0.05, "hoist_daf": 1.3}
    assert c.characteristic == "gumbel_p90"
    assert dict(load_criteria(None).limits) == {"psi_i": 10.0, "psi_o": 10.0,
                                                "tension_ratio_min": 0.1}
    with pytest.raises(ConfigError, match="unknown criterion 'psi_x'"):
        load_criteria(None, ["psi_x=3"])
    cfg.write_text("[criteria]\ntension_ratio_min = 1.5\n")
    with pytest.raises(ConfigError, match=r"tension_ratio_min=1.5 .*allowed: \(0, 1\]"):
        load_criteria(cfg)
    with pytest.raises(ConfigError, match="characteristic"):
        Criteria(characteristic="median")
    assert math.isclose(c.limit("excursion"), 0.05)
    example = load_criteria(ROOT / "examples" / "operability.toml")
    assert example.characteristic == "p90" and example.limit("tension_ratio_min") == 0.1
