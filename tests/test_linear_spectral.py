"""Spectral response in a sea state against time-domain runs over seeds (sea state 4 on the
Froude-scaled lab rig); the statistical linearisation's fixed point; refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cditm
from cditm.errors import ConfigError
from cditm.linear import describing, linearize
from cditm.linear.spectral import sea_response
from cditm.sea import IrregularMotion, SeaSpec

SEEDS = range(20)
T_END, WINDOW = 180.0, 20.0  # s at model scale: 100 peak periods after the transient


def time_domain(names, seeds=SEEDS):
    """Per seed: 2 std of each output over the window (the significant amplitude)."""
    out = []
    for seed in seeds:
        exc = IrregularMotion.from_sea(SeaSpec(seed=seed, sea_state=4, froude_scale=30))
        r = cditm.simulate(law="damping", excitation=exc, t_end=T_END, window_start=WINDOW)
        sel = r.t >= WINDOW
        out.append([2 * np.std(r[n][sel]) for n in names])
    return np.array(out)


def test_significant_swing_matches_the_mean_of_20_seeds_at_sea_state_4():
    names = ["psi_i", "psi_i_inertial", "theta1y"]
    sea = SeaSpec(seed=0, sea_state=4, froude_scale=30)
    spectral = sea_response(sea, law="damping", outputs=names[:2])
    td = time_domain(names)
    mean = td.mean(axis=0)
    half_ci = 2.093 * td.std(axis=0, ddof=1) / math.sqrt(len(td))  # t(0.975, 19 dof)
    for k, name in enumerate(names[:2]):
        assert half_ci[k] < 0.05 * mean[k]  # the mean is known to 5 % (95 %): enough for 10 %
        assert spectral.significant[k] == pytest.approx(mean[k], rel=0.10), (
            name, spectral.significant[k], mean[k], half_ci[k])
    # the ship motion itself: the vessel RAO times the wave spectrum
    assert spectral.ship_significant["roll"] == pytest.approx(mean[2], rel=0.03)
    # the band matters: without the statistical linearisation the swing is 25x too small
    linear = sea_response(sea, law="damping", outputs=["psi_i"], linearise_band=False)
    assert linear.significant[0] < 0.1 * mean[0]


def test_statistical_linearisation_is_a_fixed_point():
    model = linearize(law="damping")
    r = sea_response(SeaSpec(seed=0, sea_state=4, froude_scale=30), model=model)
    np.testing.assert_allclose(r.gains, describing.gaussian_gain(r.rate_std, model.split.c,
                                                                 model.split.delta), rtol=1e-8)
    assert np.all(r.gains < model.split.c)
    k = r.outputs.index("psi_i")
    assert r.mpm[k] > r.significant[k]  # 3 h at full scale: many more than 3 peaks
    # Rayleigh: most probable maximum of N = tau / Tz peaks
    n = r.duration / r.tz[k]
    assert r.mpm[k] == pytest.approx(math.sqrt(r.m0[k] * 2 * math.log(n)), rel=1e-12)


def test_an_undamped_swing_in_the_sea_band_is_refused():
    with pytest.raises(ConfigError, match="law='none': an undamped mode"):
        sea_response(SeaSpec(seed=0, sea_state=4, froude_scale=30), law="none")
