"""Every physical parameter has a finite, physical range: absurd values get one line, exit 2."""

from __future__ import annotations

import json
import math
import re

import pytest

from cditm import PARAMS, Config, ConfigError
from cditm.cli import main

# values a user review found passing validation and then crashing, hanging or giving inf/NaN
ABSURD = [
    ("Lx", "1e20"), ("Lz", "1e20"), ("m_P", "1e308"), ("dpsi_i0", "1e308"), ("L_PD", "1e30"),
    ("c_damp", "1e30"), ("k_tagline", "1e30"), ("winch_r", "1e12"), ("winch_c", "1e12"),
    ("winch_speed_bw", "1e12"), ("winch_tension_bw", "1e12"), ("winch_J", "1e-12"),
    ("dpsi_o0", "-1e5"), ("g", "1e6"), ("period", "1e-9"), ("F1s", "1e300"),
]


@pytest.mark.parametrize(("name", "text"), ABSURD)
def test_absurd_value_is_one_line_error_naming_parameter_value_and_range(capsys, name, text):
    rc = main(["simulate", "--t-end", "1", "--set", f"{name}={text}"])
    out, err = capsys.readouterr()
    assert rc == 2, err
    assert out == ""
    assert err.startswith("cditm: error:") and err.count("\n") == 1, err
    shown = f"{float(text):g}"
    assert f"{name}={shown}" in err and "allowed:" in err
    allowed = re.search(r"allowed: ([\[(][^\])]*[\])])", err)
    assert allowed and "inf" not in allowed.group(1), err


def test_every_parameter_has_a_finite_documented_range():
    for spec in PARAMS:
        assert math.isfinite(spec.lo) and math.isfinite(spec.hi), spec.name
        assert spec.lo < spec.hi, spec.name
        assert "inf" not in spec.allowed(), spec.name


def test_defaults_lie_inside_their_ranges():
    config = Config()
    for spec in PARAMS:
        value = getattr(config, spec.name)
        assert value is None or spec.contains(value), spec.name


def test_params_lists_every_range(capsys):
    assert main(["params", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert {r["name"] for r in rows} == {p.name for p in PARAMS}
    for r in rows:
        assert "inf" not in r["allowed"] and r["allowed"].endswith(r["unit"]), r


@pytest.mark.parametrize(("name", "value"), [
    ("L_PD", 1000.0), ("Lx", -1000.0), ("m_P", 1e7), ("g", 1.62), ("g", 24.79),
    ("dpsi_i0", 3600.0), ("c_damp", 1e6), ("k_tagline", 1e9), ("winch_J", 1e-6),
    ("period", 0.1), ("F1s", 1e9),
])
def test_range_ends_are_accepted(name, value):
    assert getattr(Config(**{name: value}), name) == value


@pytest.mark.parametrize(("name", "value"), [
    ("L_PD", 1000.001), ("m_P", 1.0001e7), ("g", 0.99), ("dpsi_i0", -3600.1),
    ("winch_J", 9.9e-7), ("k_tagline", 0.5),
])
def test_just_outside_the_range_is_refused(name, value):
    with pytest.raises(ConfigError, match=f"{name}="):
        Config(**{name: value})
