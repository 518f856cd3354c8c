"""Wave spectra and the sea-state table (DNV-RP-C205 3.5.5; WMO code table 3700)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate

from cditm.errors import ConfigError
from cditm.sea import spectra
from cditm.sea.states import SEA_STATES, sea_state, sea_state_parameters


def _m0(fun, tp):
    """Zeroth moment by adaptive quadrature over the whole axis, split around the peak."""
    wp = 2 * math.pi / tp
    edges = [1e-6 * wp, 0.5 * wp, 0.9 * wp, wp, 1.1 * wp, 2 * wp, 10 * wp, np.inf]
    return math.fsum(integrate.quad(lambda w: float(fun(np.array([w]))[0]), a, b,
                                    limit=200, epsrel=1e-10)[0]
                     for a, b in itertools.pairwise(edges))


@settings(max_examples=25, deadline=None)
@given(hs=st.floats(0.1, 15.0), tp=st.floats(2.0, 20.0), gamma=st.floats(1.0, 7.0))
def test_jonswap_integrates_to_hs_and_peaks_at_tp(hs, tp, gamma):
    m0 = _m0(lambda w: spectra.jonswap(w, hs, tp, gamma), tp)
    assert 4 * math.sqrt(m0) == pytest.approx(hs, rel=0.01)
    assert 4 * math.sqrt(m0) == pytest.approx(hs, rel=1e-6)  # normalised exactly
    wp = 2 * math.pi / tp
    w = np.linspace(0.5 * wp, 2 * wp, 30001)
    assert w[np.argmax(spectra.jonswap(w, hs, tp, gamma))] == pytest.approx(wp, rel=1e-3)


@pytest.mark.parametrize(("hs", "tp"), [(1.88, 8.8), (5.0, 12.4), (0.3, 3.0)])
def test_pierson_moskowitz_integrates_to_hs_and_peaks_at_tp(hs, tp):
    m0 = _m0(lambda w: spectra.pierson_moskowitz(w, hs, tp), tp)
    assert 4 * math.sqrt(m0) == pytest.approx(hs, rel=1e-6)
    wp = 2 * math.pi / tp
    w = np.linspace(0.5 * wp, 2 * wp, 30001)
    assert w[np.argmax(spectra.pierson_moskowitz(w, hs, tp))] == pytest.approx(wp, rel=1e-3)


def test_pierson_moskowitz_matches_its_alpha_g2_form():
    """Second form (DNV-RP-C205 3.5.5.1): S = alpha g^2 w^-5 exp(-5/4 (w/wp)^-4), with the
    Phillips constant alpha = 5/16 Hs^2 wp^4 / g^2."""
    hs, tp, g = 3.0, 9.0, 9.81
    wp = 2 * math.pi / tp
    alpha = 5 / 16 * hs**2 * wp**4 / g**2
    w = np.linspace(0.2, 4.0, 500)
    other = alpha * g**2 * w**-5 * np.exp(-1.25 * (w / wp) ** -4)
    np.testing.assert_allclose(spectra.pierson_moskowitz(w, hs, tp), other, rtol=1e-12)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0])
def test_jonswap_normalisation_agrees_with_dnv_approximation(gamma):
    """DNV-RP-C205 eq. 3.5.5.3: A_gamma = 1 - 0.287 ln(gamma), an approximation good to ~1-2 %."""
    exact = spectra.jonswap_normalisation(gamma)
    assert exact == pytest.approx(1 - 0.287 * math.log(gamma), rel=0.02)
    if gamma == 1.0:
        assert exact == pytest.approx(1.0, rel=1e-9)  # gamma 1 is Pierson-Moskowitz


@pytest.mark.parametrize(("gamma", "sigma_a", "sigma_b"), [
    (1.0, 0.07, 0.09), (3.3, 0.07, 0.09), (5.0, 0.07, 0.09), (20.0, 0.07, 0.09),
    (3.3, 0.005, 0.005), (3.3, 0.5, 0.5), (7.0, 0.02, 0.2)])
def test_jonswap_normalisation_matches_adaptive_quadrature(gamma, sigma_a, sigma_b):
    """The Gauss-Legendre pieces give scipy's adaptive quadrature's integral (to 1e-12),
    narrow and wide peaks alike."""
    from scipy import integrate

    def f(x):
        return float(spectra._jonswap_shape(np.array([x]), gamma, sigma_a, sigma_b)[0])

    near_peak = [c for c in (1.0 - 3 * sigma_a, 1.0, 1.0 + 3 * sigma_b) if 0.0 < c < 4.0]
    total = (integrate.quad(f, 0.0, 4.0, points=near_peak, limit=500, epsabs=0,
                            epsrel=1e-13)[0]
             + integrate.quad(f, 4.0, np.inf, limit=200, epsabs=0, epsrel=1e-13)[0])
    assert spectra.jonswap_normalisation(gamma, sigma_a, sigma_b) == pytest.approx(
        (1 / 16) / total, rel=1e-12)


def test_cumulative_trapezoid_is_scipys():
    from scipy import integrate

    rng = np.random.default_rng(4)
    x = np.sort(rng.uniform(0, 5, 300))
    y = rng.normal(size=300)
    np.testing.assert_array_equal(spectra.cumulative_trapezoid(y, x),
                                  integrate.cumulative_trapezoid(y, x, initial=0.0))


def test_jonswap_with_gamma_one_is_pierson_moskowitz():
    w = np.linspace(0.1, 3.0, 300)
    np.testing.assert_allclose(spectra.jonswap(w, 2.0, 8.0, 1.0),
                               spectra.pierson_moskowitz(w, 2.0, 8.0), rtol=1e-9)


@pytest.mark.parametrize(("hs", "tp", "expected"), [
    (4.0, 6.0, 5.0),  # phi = 3 <= 3.6
    (4.0, 20.0, 1.0),  # phi = 10 >= 5
    (4.0, 8.0, math.exp(5.75 - 1.15 * 4.0)),  # phi = 4
])
def test_dnv_gamma_rule(hs, tp, expected):
    assert spectra.dnv_gamma(hs, tp) == pytest.approx(expected)


def test_dnv_gamma_rule_is_continuous():
    for phi in (3.6, 5.0):
        lo, hi = spectra.dnv_gamma(1.0, phi - 1e-9), spectra.dnv_gamma(1.0, phi + 1e-9)
        assert lo == pytest.approx(hi, rel=1e-3, abs=0.02)


def test_energy_band_holds_all_but_the_tails():
    hs, tp = 2.0, 8.0
    lo, hi = spectra.energy_band(hs, tp, 3.3)
    m0 = _m0(lambda w: spectra.jonswap(w, hs, tp, 3.3), tp)
    inside = integrate.quad(lambda w: float(spectra.jonswap(np.array([w]), hs, tp, 3.3)[0]),
                            lo, hi, limit=200)[0]
    assert inside / m0 == pytest.approx(1 - 2e-3, abs=2e-4)


def test_bad_spectrum_parameters():
    with pytest.raises(ConfigError, match="Tp"):
        spectra.jonswap(np.ones(3), 1.0, -1.0)
    with pytest.raises(ConfigError, match="gamma"):
        spectra.jonswap(np.ones(3), 1.0, 8.0, 0.5)


def test_sea_state_table():
    assert [s.code for s in SEA_STATES] == list(range(10))
    for a, b in itertools.pairwise(SEA_STATES):
        assert a.hs_max == b.hs_min  # contiguous ranges
    for s in SEA_STATES:
        if s.hs is not None:
            assert s.hs_min <= s.hs <= s.hs_max
    assert (sea_state(4).hs_min, sea_state(4).hs_max) == (1.25, 2.5)  # docs/model.md section 6
    assert (sea_state(6).hs_min, sea_state(6).hs_max) == (4.0, 6.0)
    with pytest.raises(ConfigError, match="0-9"):
        sea_state(10)
    with pytest.raises(ConfigError, match="outside sea state 4"):
        sea_state_parameters(4, hs=3.0)
    with pytest.raises(ConfigError, match="give --tp"):
        sea_state_parameters(1)
    assert sea_state_parameters(6, tp=10.0) == (5.0, 10.0)
