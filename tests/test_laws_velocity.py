"""Active velocity feedback (cditm.laws.velocity): its physics identities and winch variants."""

from __future__ import annotations

import numpy as np
import pytest

import cditm
from cditm import Config

T_END = 12.0


def test_crane_frame_feedback_with_a_fast_sensor_is_eq_24():
    """Along a tagline the payload's velocity relative to the crane is -dL/dt, exactly, so
    crane-frame velocity feedback with a fast sensor is the eq. 24 damping law."""
    cfg = Config(theta1y_amp=8.0, vf_gain=2000.0, c_damp=2000.0, sensor_bw=3000.0)
    a = cditm.simulate(cfg, law="velocity-crane", t_end=T_END, dt=1e-4)
    b = cditm.simulate(cfg, law="damping", t_end=T_END, dt=1e-4)
    late = a.t > 0.1  # the sensor starts from zero
    assert np.max(np.abs(a["psi_i"] - b["psi_i"])) < 0.02
    assert np.max(np.abs(a["T1"] - b["T1"])[late]) < 0.5
    slow = cditm.simulate(cfg.replace(sensor_bw=5.0), law="velocity-crane", t_end=T_END)
    assert np.max(np.abs(slow["psi_i"] - b["psi_i"])) > 0.1  # the sensor's lag shows


def test_inertial_feedback_damps_a_free_swing_on_a_still_ship():
    """Ship at rest: inertial and crane frames agree, and the feedback is a damper."""
    cfg = Config(theta1y_amp=0.0, psi_i0=6.0, psi_o0=3.0)
    free = cditm.simulate(cfg, law="constant", t_end=T_END, window_start=8.0).metrics()
    fb = cditm.simulate(cfg, law="velocity-inertial", t_end=T_END, window_start=8.0).metrics()
    damp = cditm.simulate(cfg, law="damping", t_end=T_END, window_start=8.0).metrics()
    for m in (fb, damp):
        assert m.swing["psi_i"].range < 0.5 * free.swing["psi_i"].range
    assert fb.swing["psi_i"].range == pytest.approx(damp.swing["psi_i"].range, rel=0.5)


@pytest.mark.parametrize("law", ["velocity-crane-winch", "velocity-inertial-winch"])
def test_winch_variants_track_the_command_within_the_band(law):
    r = cditm.simulate(Config(), law=law, t_end=T_END)
    assert r.success and "tau1" in r.data and r.law_report["slack_events"] == []
    st = r.statics
    w = r.t >= r.window[0]
    for k in range(3):
        ref = r[f"T_ref{k + 1}"][w]
        assert ref.min() >= st.F_s[k] - st.delta[k] - 1e-9
        assert ref.max() <= st.F_s[k] + st.delta[k] + 1e-9
        assert np.sqrt(np.mean((r[f"T{k + 1}"][w] - ref) ** 2)) < 0.3 * st.delta[k]
