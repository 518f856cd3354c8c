"""Irregular motion: the start-up ramp, the equal-energy frequency bins and the record's
autocorrelation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cditm.sea.irregular import (
    DEFAULT_COMPONENTS,
    IrregularMotion,
    SeaSpec,
    smooth_ramp,
)


def test_smooth_ramp_is_c2_with_exact_derivatives():
    t = np.linspace(-1.0, 12.0, 130001)
    r, dr, ddr = smooth_ramp(t, 10.0)
    assert r[0] == 0 and r[-1] == 1 and np.all(np.diff(r) >= 0)
    for end in (0.0, 10.0):  # value, slope and curvature continuous at both ends
        i = np.searchsorted(t, end)
        assert dr[i] == pytest.approx(0.0, abs=1e-9) and ddr[i] == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(np.gradient(r, t), dr, atol=1e-6)
    np.testing.assert_allclose(np.gradient(dr, t), ddr, atol=1e-5)
    one, zero, _ = smooth_ramp(t, 0.0)
    assert np.all(one == 1) and np.all(zero == 0)


def test_ramped_motion_starts_at_rest_and_has_exact_rates():
    m = IrregularMotion.from_sea(SeaSpec(seed=2, sea_state=6, heading=120.0))
    assert m.ramp == pytest.approx(2 * 12.4)  # two peak periods by default
    s0 = m.sample(np.array([0.0]))
    assert np.all(s0.angles == 0) and np.all(s0.rates == 0) and np.all(s0.accels == 0)
    h = 1e-4
    t = np.linspace(1.0, 40.0, 500)  # across the end of the ramp
    s, sp, sm = m.sample(t), m.sample(t + h), m.sample(t - h)
    for k in (0, 1):
        np.testing.assert_allclose(s.rates[:, k], (sp.angles[:, k] - sm.angles[:, k]) / (2 * h),
                                   atol=1e-6 * np.max(np.abs(s.rates[:, k])))
        np.testing.assert_allclose(s.accels[:, k], (sp.rates[:, k] - sm.rates[:, k]) / (2 * h),
                                   atol=1e-6 * np.max(np.abs(s.accels[:, k])))
    # after the ramp: the stationary motion, the same as without a ramp
    plain = IrregularMotion.from_sea(SeaSpec(seed=2, sea_state=6, heading=120.0, ramp=0.0))
    late = np.linspace(25.0, 60.0, 300)
    np.testing.assert_allclose(m.sample(late).angles, plain.sample(late).angles, atol=1e-15)
    assert m.settled == m.ramp and plain.settled == plain.period
    assert m.describe()["ramp_s"] == m.ramp


def test_froude_scaled_ramp_scales_with_the_peak_period():
    m = IrregularMotion.from_sea(SeaSpec(seed=1, sea_state=4, froude_scale=25.0))
    assert m.ramp == pytest.approx(2 * 8.8 / 5.0)


def test_equal_energy_bins_give_the_spectral_variance():
    """The components' variance sums to the spectral moments of the wave and of the roll
    response (unbiased bins: a_k^2 / 2 = S(w_k) dw_k with w_k uniform in its bin)."""
    spec = SeaSpec(seed=4, sea_state=5, heading=90.0)
    m = IrregularMotion.from_sea(spec)
    assert 4 * math.sqrt(0.5 * np.sum(m.amplitude**2)) == pytest.approx(spec.hs, rel=0.03)
    from cditm.sea.irregular import frequency_grid

    w = frequency_grid(spec)
    h = m.vessel.rao(w, 90.0, roll_damping=m.roll_damping)["roll"]
    var = np.trapezoid(np.abs(h) ** 2 * spec.density(w), w)
    assert 0.5 * np.sum(np.abs(m.coef[1]) ** 2) == pytest.approx(var, rel=0.03)
    # the bins follow the response: many components in the roll resonance band
    wn = 2 * math.pi / m.vessel.roll_period
    near = np.sum(np.abs(m.omega - wn) < 2 * m.roll_damping * wn)
    assert near > 0.2 * DEFAULT_COMPONENTS


@pytest.mark.parametrize(("sea_state", "heading"), [(4, 135.0), (6, 90.0), (6, 150.0)])
def test_the_record_forgets_beyond_a_few_minutes(sea_state, heading):
    """Autocorrelation of the components (the ensemble over phases) below 0.1 from 5 min to
    3 h, for pitch and roll (200 evenly spread components: 0.43-0.82, README)."""
    lags = np.arange(300.0, 3 * 3600.0, 0.5)
    for seed in (1, 2):
        m = IrregularMotion.from_sea(SeaSpec(seed=seed, sea_state=sea_state, heading=heading))
        for slot in m.active_slots:
            assert np.max(np.abs(m.autocorrelation(lags, slot))) < 0.1
            assert m.autocorrelation(np.array([0.0]), slot)[0] == pytest.approx(1.0)


def test_a_3_hour_record_has_no_false_memory():
    """The sample autocorrelation of one 3-h roll record, lags 5 min-1.5 h: below 0.15 (the
    sampling noise of a 3-h estimate of a narrow-band process is about 0.1 there; it was
    0.40-0.54 with 200 components)."""
    m = IrregularMotion.from_sea(SeaSpec(seed=1, sea_state=6, heading=90.0, ramp=0.0))
    t = np.arange(0.0, 3 * 3600.0, 0.5)
    x = m.sample(t).angles[:, 1]
    x = x - x.mean()
    f = np.fft.rfft(x, 2 * x.size)
    ac = np.fft.irfft(f * np.conj(f))[:x.size]
    ac /= ac[0]
    sel = (t >= 300.0) & (t <= 5400.0)
    assert np.max(np.abs(ac[sel])) < 0.15


def test_seed_fixes_the_record_and_is_stored():
    a = IrregularMotion.from_sea(SeaSpec(seed=7, sea_state=5))
    b = IrregularMotion.from_sea(SeaSpec(seed=7, sea_state=5))
    np.testing.assert_array_equal(a.omega, b.omega)
    np.testing.assert_array_equal(a.phase, b.phase)
    d = a.describe()
    assert d["seed"] == 7 and d["n_components"] == DEFAULT_COMPONENTS
    assert 0.03 < d["vessel_roll_damping_equivalent"] < 0.2
