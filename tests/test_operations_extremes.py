"""The extreme statistics of cditm.operations.extremes against closed forms and synthetic data."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from cditm.operations import extremes as E


def _gaussian_record(seed: int, duration: float, dt: float = 0.05):
    """A linear Gaussian process: a random-phase sum over a Pierson-Moskowitz band.

    The frequencies are whole multiples of ``2 pi / duration`` and the record spans exactly
    one period (evaluated by an inverse FFT), so its sample variance is the spectrum's m0.
    Returns t, x, m0, m2.
    """
    rng = np.random.default_rng(seed)
    n = round(duration / dt)
    dw = 2 * math.pi / duration
    k = np.arange(int(0.35 / dw), int(1.6 / dw) + 1)
    w = k * dw
    wp = 0.6
    s = (wp / w) ** 5 * np.exp(-1.25 * (wp / w) ** 4)  # Pierson-Moskowitz shape
    a = np.sqrt(2 * s * dw)
    coef = np.zeros(n // 2 + 1, dtype=complex)
    coef[k] = a * np.exp(1j * rng.uniform(0, 2 * math.pi, w.size))
    x = np.fft.irfft(coef, n) * (n / 2)  # sum_k a_k cos(w_k t_j + phase_k)
    t = np.arange(n) * dt
    m0 = float(np.sum(a**2) / 2)
    m2 = float(np.sum(w**2 * a**2) / 2)
    return t, x + 0.3, m0, m2


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_rayleigh_mpm_matches_the_closed_form_on_a_linear_gaussian_case(seed):
    duration = 2 * 3600.0
    t, x, m0, m2 = _gaussian_record(seed, duration)
    tz = 2 * math.pi * math.sqrt(m0 / m2)  # Rice: the mean zero up-crossing period
    closed = 0.3 + math.sqrt(m0) * math.sqrt(2 * math.log(duration / tz))
    mpm = E.rayleigh_mpm(t, x, duration)
    assert mpm == pytest.approx(closed, rel=0.01)
    _, sigma, tz_rec = E.record_moments(t, x)
    assert sigma == pytest.approx(math.sqrt(m0), rel=1e-3)
    assert tz_rec == pytest.approx(tz, rel=0.03)


def test_rayleigh_mpm_is_near_the_mode_of_the_simulated_maxima():
    """Over many independent records the maxima are near-Gumbel with mode ~ the MPM."""
    maxima, mpms = [], []
    for seed in range(40):
        t, x, _, _ = _gaussian_record(100 + seed, 1200.0, dt=0.1)
        maxima.append(x.max())
        mpms.append(E.rayleigh_mpm(t, x))
    fit = E.gumbel_fit(maxima)
    assert fit.mu == pytest.approx(np.mean(mpms), rel=0.08)


def test_rayleigh_mpm_edge_cases():
    t = np.linspace(0, 10, 101)
    assert E.rayleigh_mpm(t, np.full(101, 2.5)) == 2.5  # no variance: the mean
    assert E.rayleigh_mpm_closed(1.0, 2.0, 5.0, 10.0) == 1.0  # shorter than one period
    assert math.isnan(E.rayleigh_mpm(t, t))  # a ramp never crosses its mean twice


def test_gumbel_fit_recovers_synthetic_gumbel_data():
    rng = np.random.default_rng(7)
    x = rng.gumbel(12.0, 1.5, 4000)
    fit = E.gumbel_fit(x)
    mu, beta = stats.gumbel_r.fit(x)
    assert fit.mu == pytest.approx(mu, rel=1e-8)
    assert fit.beta == pytest.approx(beta, rel=1e-6)
    se_mu = 1.5 * math.sqrt(1.1087 / 4000)
    assert abs(fit.mu - 12.0) < 4 * se_mu
    assert abs(fit.beta - 1.5) < 4 * 1.5 * math.sqrt(0.6079 / 4000)
    assert fit.quantile(0.9) == pytest.approx(fit.mu - fit.beta * math.log(-math.log(0.9)))
    assert E.gumbel_fit([3.0, 3.0, 3.0]).beta == 0.0


def test_gumbel_quantile_interval_covers_about_its_level():
    rng = np.random.default_rng(11)
    true = 5.0 - 2.0 * math.log(-math.log(0.9))
    trials = 600
    hits = sum(lo <= true <= hi for lo, hi in (
        E.gumbel_quantile_ci(E.gumbel_fit(rng.gumbel(5.0, 2.0, 30)))[1:]
        for _ in range(trials)))
    assert 0.89 <= hits / trials <= 0.98  # asymptotic interval: 0.93 measured at n = 30


def test_p90_order_statistic_interval_covers_at_least_its_level():
    rng = np.random.default_rng(5)
    true = stats.lognorm(0.5).ppf(0.9)
    trials = 600
    hits = 0
    for _ in range(trials):
        lo, hi = E.quantile_ci(stats.lognorm(0.5).rvs(size=50, random_state=rng))
        hits += lo <= true <= hi
    assert hits / trials >= 0.95 - 3 * math.sqrt(0.95 * 0.05 / trials)


def test_p90_with_ten_seeds_is_not_bounded_above_at_95_percent():
    lo, hi = E.quantile_ci(np.arange(1.0, 11.0))
    assert hi == math.inf and lo == 7.0
    # two-sided 95 %: the largest value bounds P90 once 1 - 0.9^n >= 0.975, n >= 36
    assert E.quantile_ci(np.arange(35.0))[1] == math.inf
    assert E.quantile_ci(np.arange(36.0))[1] == 35.0
    assert E.empirical_quantile(np.arange(1.0, 11.0)) == pytest.approx(9.9)
    assert E.empirical_quantile([4.0, 1.0]) == 4.0  # past the last plotting position


def test_mean_interval_is_student_t():
    m, lo, hi = E.mean_ci([1.0, 2.0, 3.0, 4.0])
    half = stats.t.ppf(0.975, 3) * np.std([1, 2, 3, 4], ddof=1) / 2
    assert (m, lo, hi) == pytest.approx((2.5, 2.5 - half, 2.5 + half))
    assert math.isnan(E.mean_ci([1.0])[1])


def test_characteristic_values_of_minima_keep_their_order():
    cv = E.characteristic_values([0.5, 0.4, 0.6, 0.45, 0.55], [0.3] * 5, kind="min")
    assert cv["p90"] < cv["mean"] < cv["max"]
    assert cv["p90_lo"] <= cv["p90"] <= cv["p90_hi"]
    assert cv["gumbel_p90_lo"] <= cv["gumbel_p90"] <= cv["gumbel_p90_hi"]
    assert cv["min"] == 0.4 and cv["rayleigh_mpm"] == pytest.approx(0.3)
