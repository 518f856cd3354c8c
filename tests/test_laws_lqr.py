"""LQR laws (cditm.laws.lqr): a stable design from the linear model that damps the swing."""

from __future__ import annotations

import numpy as np

import cditm
from cditm import Config
from cditm.laws.lqr import lqr_design

STILL = Config(theta1y_amp=0.0, psi_i0=4.0, psi_o0=2.0, F1s=60.0, delta1=50.0)


def test_design_is_stable_and_damps_more_than_constant_tensions():
    d = lqr_design(STILL)
    lin = cditm.linearize(STILL, law="constant")
    open_loop = np.linalg.eigvals(lin.A[:4, :4]).real.max()
    assert d.poles.real.max() < -0.5 < open_loop + 0.5  # open loop: undamped (~0)
    assert d.K.shape == (3, 4)
    # the gain is python-control's lqr of the linear model's swing block
    import control

    split = cditm.linearize(STILL, law="damping").split
    a, g = split.constant.A[:4, :4], split.G[:4]
    amp, w = np.radians(STILL.lqr_swing), np.sqrt(STILL.g / STILL.L_PD)
    q = np.diag([1 / amp**2, 1 / amp**2, 1 / (w * amp) ** 2, 1 / (w * amp) ** 2])
    k, _, _ = control.lqr(a, g, q, np.eye(3) / STILL.lqr_tension**2)
    np.testing.assert_allclose(d.K, k, rtol=1e-6, atol=1e-9)
    # memoised on what the design depends on, not the ship's motion
    assert lqr_design(STILL.replace(theta1y_amp=8.0)) is d


def test_free_swing_decays_at_about_the_designed_rate():
    """On a still ship, with the band wide enough not to saturate, the swing decays like the
    slowest designed pole (the sensor's lag and the small-angle measurement aside)."""
    r = cditm.simulate(STILL, law="lqr-crane", t_end=6.0)
    for name, law in (("lqr-crane", r),
                      ("lqr-inertial", cditm.simulate(STILL, law="lqr-inertial", t_end=6.0))):
        psi = law["psi_i"]
        early = np.ptp(psi[(law.t > 0.5) & (law.t < 2.0)])
        late = np.ptp(psi[law.t > 4.0])
        rate = -lqr_design(STILL).poles.real.min()
        assert late < 0.3 * early, name
        assert late > early * np.exp(-3.0 * rate * 3.0), name  # not faster than possible
        assert law.metrics().demand_min > 0.0  # no slack


def test_winch_variant_runs_and_tracks():
    r = cditm.simulate(STILL, law="lqr-crane-winch", t_end=6.0)
    assert r.success and r.law_report["slack_events"] == []
    w = r.t > 1.0
    err = r["T1"][w] - r["T_ref1"][w]
    assert np.sqrt(np.mean(err ** 2)) < 2.0
