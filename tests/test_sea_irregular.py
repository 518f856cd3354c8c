"""Irregular motion: random-phase records, RAOs (table and parametric), Froude scaling."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import cditm
from cditm.errors import ConfigError
from cditm.sea.irregular import IrregularMotion, SeaSpec
from cditm.sea.vessel import ParametricVessel, RAOCurve, RAOTable, read_rao_csv, write_rao_csv


def unit_heave_table(heading=90.0):
    """RAO of amplitude 1 and phase 0 for heave at all frequencies of any spectrum here."""
    w = np.array([1e-3, 100.0])
    return RAOTable({(heading, "heave"): RAOCurve(w, np.ones(2), np.zeros(2))}, source="unit")


def test_unit_rao_reproduces_the_wave_elevation():
    m = IrregularMotion.from_sea(SeaSpec(seed=3, sea_state=4, ramp=0.0), unit_heave_table())
    t = np.arange(0.0, 600.0, 0.01)
    heave = m.sample(t).position[:, 2]  # compiled phasor recurrence
    eta = m.wave_elevation(t)  # direct sum of cosines
    assert np.std(eta) > 0.3
    np.testing.assert_allclose(heave, eta, rtol=0, atol=1e-9)


def test_long_record_has_the_requested_hs():
    for seed in (1, 2):
        m = IrregularMotion.from_sea(SeaSpec(seed=seed, hs=2.0, tp=8.8), unit_heave_table())
        t = np.arange(0.0, 3 * 3600.0, 0.2)
        heave = m.sample(t).position[:, 2]
        assert 4 * np.std(heave) == pytest.approx(2.0, rel=0.03)


def test_same_seed_same_record_other_seed_another():
    t = np.arange(0.0, 200.0, 0.05)
    a = IrregularMotion.from_sea(SeaSpec(seed=7, sea_state=6)).sample(t).angles
    b = IrregularMotion.from_sea(SeaSpec(seed=7, sea_state=6)).sample(t).angles
    c = IrregularMotion.from_sea(SeaSpec(seed=8, sea_state=6)).sample(t).angles
    np.testing.assert_array_equal(a, b)
    assert np.max(np.abs(a[:, 1] - c[:, 1])) > 0.2 * np.max(np.abs(a[:, 1]))


def test_frequencies_are_randomised_within_bins():
    a = IrregularMotion.from_sea(SeaSpec(seed=1, sea_state=4, n_components=50))
    d = np.diff(a.omega)
    assert np.all(d > 0) and np.std(d) > 0.1 * np.mean(d)  # not an evenly spaced (repeating) grid


def test_rates_and_accelerations_are_the_derivatives():
    m = IrregularMotion.from_sea(SeaSpec(seed=5, sea_state=5, heading=135.0))
    h = 1e-4
    t = np.linspace(10.0, 60.0, 400)
    s, sp, sm = m.sample(t), m.sample(t + h), m.sample(t - h)
    for k in (0, 1):
        np.testing.assert_allclose(s.rates[:, k], (sp.angles[:, k] - sm.angles[:, k]) / (2 * h),
                                   atol=1e-6 * np.max(np.abs(s.rates[:, k])))
        np.testing.assert_allclose(s.accels[:, k], (sp.rates[:, k] - sm.rates[:, k]) / (2 * h),
                                   atol=1e-6 * np.max(np.abs(s.accels[:, k])))


def test_uneven_times_give_the_same_motion_as_the_even_grid():
    m = IrregularMotion.from_sea(SeaSpec(seed=2, sea_state=4, heading=150.0))
    t = np.arange(0.0, 3000.0, 0.005)
    even = m.sample(t)
    idx = np.sort(np.random.default_rng(0).choice(t.size, 500, replace=False))
    odd = m.sample(t[idx])  # not evenly spaced: direct evaluation
    for name in ("angles", "rates", "accels"):
        ref = getattr(even, name)[idx]
        np.testing.assert_allclose(getattr(odd, name), ref, atol=1e-9 * np.max(np.abs(ref)) + 1e-15)


def test_heading_dependence_of_the_parametric_vessel():
    t = np.arange(0.0, 300.0, 0.1)
    beam = IrregularMotion.from_sea(SeaSpec(seed=1, sea_state=4, heading=90.0)).sample(t)
    head = IrregularMotion.from_sea(SeaSpec(seed=1, sea_state=4, heading=180.0)).sample(t)
    bow = IrregularMotion.from_sea(SeaSpec(seed=1, sea_state=4, heading=135.0)).sample(t)
    assert np.all(beam.angles[:, 0] == 0) and np.std(beam.angles[:, 1]) > 0
    assert np.all(head.angles[:, 1] == 0) and np.std(head.angles[:, 0]) > 0
    assert np.std(bow.angles[:, 0]) > 0 and np.std(bow.angles[:, 1]) > 0
    assert np.std(bow.angles[:, 1]) < np.std(beam.angles[:, 1])


def test_parametric_roll_rao_limits():
    v = ParametricVessel()
    w = np.array([1e-3])
    # very long waves: the deck follows the effective wave slope r k (a quarter period ahead
    # of the elevation: theta1y = -d eta / dx)
    z = v.rao(w, 90.0)["roll"][0]
    assert abs(z) == pytest.approx(v.roll_slope * w[0] ** 2 / 9.80665, rel=1e-6)
    assert np.angle(z) == pytest.approx(math.pi / 2, abs=1e-3)
    wn = 2 * math.pi / v.roll_period
    at_resonance = v.rao(np.array([wn]), 90.0)["roll"][0]
    k = wn**2 / 9.80665
    from cditm.sea.vessel import effective_slope_factor
    f = effective_slope_factor(np.array([k * v.beam / 2]))[0]
    assert abs(at_resonance) == pytest.approx(v.roll_slope * k * f / (2 * v.roll_damping),
                                              rel=1e-9)
    assert np.angle(at_resonance) == pytest.approx(0.0, abs=1e-9)  # a quarter period behind


def test_rao_table_written_and_read_back_gives_the_same_motion(tmp_path):
    v = ParametricVessel(roll_quadratic=0.0)  # linear: a table holds one damping
    w = np.linspace(0.05, 3.0, 2000)  # fine: the 3 % damped roll peak is 0.04 rad/s wide
    path = tmp_path / "rao.csv"
    write_rao_csv(v, path, omega=w, headings=(0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0))
    table = read_rao_csv(path)
    path2 = tmp_path / "rao2.csv"
    write_rao_csv(table, path2)
    table2 = read_rao_csv(path2)
    t = np.arange(0.0, 400.0, 0.05)
    spec = SeaSpec(seed=4, sea_state=5, heading=135.0)
    a = IrregularMotion.from_sea(spec, table).sample(t).angles
    b = IrregularMotion.from_sea(spec, table2).sample(t).angles
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    # and the tabulated vessel moves like the parametric one it was written from
    c = IrregularMotion.from_sea(spec, v).sample(t).angles
    for k in (0, 1):
        assert np.max(np.abs(a[:, k] - c[:, k])) < 0.01 * np.max(np.abs(c[:, k]))


def test_rao_phase_wrap_is_interpolated_without_a_dip():
    w = np.array([1.0, 2.0])
    table = RAOTable({(0.0, "heave"): RAOCurve(w, np.ones(2), np.unwrap(np.radians([179, -179])))})
    z = table.rao(np.array([1.5]), 0.0)["heave"][0]
    assert abs(z) == pytest.approx(1.0)
    assert abs(abs(np.degrees(np.angle(z))) - 180.0) < 1e-9


def test_rao_table_heading_interpolation():
    w = np.array([0.5, 1.0])
    curves = {(h, "roll"): RAOCurve(w, np.full(2, a), np.zeros(2))
              for h, a in ((0.0, 0.0), (90.0, 0.02), (180.0, 0.0), (270.0, 0.02))}
    table = RAOTable(curves)
    assert abs(table.rao(np.array([0.7]), 45.0)["roll"][0]) == pytest.approx(0.01)
    assert abs(table.rao(np.array([0.7]), 315.0)["roll"][0]) == pytest.approx(0.01)
    one = RAOTable({(90.0, "roll"): curves[(90.0, "roll")]}, source="x.csv")
    with pytest.raises(ConfigError, match="only for heading 90"):
        one.rao(w, 180.0)


def test_froude_scaling():
    lam = 25.0
    full = IrregularMotion.from_sea(SeaSpec(seed=9, sea_state=4, heading=120.0),
                                    unit_heave_table(120.0))
    model = IrregularMotion.from_sea(SeaSpec(seed=9, sea_state=4, heading=120.0,
                                             froude_scale=lam), unit_heave_table(120.0))
    t_full = np.linspace(0.0, 500.0, 2001)
    a, b = full.sample(t_full), model.sample(t_full / math.sqrt(lam))
    np.testing.assert_allclose(b.position[:, 2], a.position[:, 2] / lam, atol=1e-12)
    assert model.period == pytest.approx(full.period / math.sqrt(lam))
    p = IrregularMotion.from_sea(SeaSpec(seed=9, sea_state=4, heading=120.0))
    pm = IrregularMotion.from_sea(SeaSpec(seed=9, sea_state=4, heading=120.0, froude_scale=lam))
    np.testing.assert_allclose(pm.sample(t_full / math.sqrt(lam)).angles,
                               p.sample(t_full).angles, atol=1e-12)


def test_simulation_stores_seed_and_translations():
    m = IrregularMotion.from_sea(SeaSpec(seed=11, sea_state=4, froude_scale=30.0),
                                 unit_heave_table())
    r = cditm.simulate(excitation=m, t_end=10.0)
    assert r.success
    assert r.excitation["seed"] == 11 and r.attributes()["seed"] == "11"
    assert "heave" in r.data and r.units["heave"][0] == "m"
    json.dumps(r.excitation)
    ds = r.to_xarray()
    assert ds["heave"].attrs["units"] == "m"


def test_bad_sea_specs():
    with pytest.raises(ConfigError, match="seed"):
        SeaSpec(seed=-1, sea_state=4)
    with pytest.raises(ConfigError, match="sea state"):
        SeaSpec(seed=1)
    with pytest.raises(ConfigError, match="froude"):
        SeaSpec(seed=1, sea_state=4, froude_scale=0.0)


@pytest.mark.parametrize(("text", "match"), [
    ("heading_deg,omega_rad_s,dof,amplitude\n90,1,roll,1\n", "line 1 .*missing column.*phase_deg"),
    ("heading_deg,omega_rad_s,dof,amplitude,phase_deg\n90,1,roll,1,0\n90,x,roll,1,0\n",
     "line 3, column omega_rad_s"),
    ("heading_deg,omega_rad_s,dof,amplitude,phase_deg\n90,1,spin,1,0\n", "line 2: dof 'spin'"),
    ("heading_deg,omega_rad_s,dof,amplitude,phase_deg\n90,1,roll,nan,0\n",
     "line 2, column amplitude"),
])
def test_bad_rao_files(tmp_path, text, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ConfigError, match=match) as err:
        read_rao_csv(path)
    assert "\n" not in str(err.value)
