"""Physics self-tests of the independent Cartesian reference (tests/reference_cartesian.py).

These check the reference against itself and against closed-form physics only; nothing from
the simulator is imported. Each test is short (fixed base where possible, t_end of a few s).
"""

import math

import numpy as np
import pytest
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq
from scipy.special import ellipk

import reference_cartesian as rc

P = rc._params(None)
M, G, L = P["m_P"], P["g"], P["L_PD"]
P2 = np.array([P["Lx"], P["Ly"], P["Lz"]])  # crane base in the ship frame (= inertial at rest)
D2 = rc.anchor_points_crane()["D"]
FIXED = {"pitch_amp_deg": 0.0, "roll_amp_deg": 0.0}
KEYS = ("t", "psi_i", "psi_o", "psi_i_inertial", "psi_o_inertial", "T1", "T2", "T3",
        "hoist_tension", "x_P", "y_P", "z_P", "energy")


def _inertial_at_rest(x2, theta2z_deg=0.0):
    """Crane-frame point -> inertial, ship at rest: X0 = P2 + Rz(theta2z)^T X2 (own code)."""
    c, s = math.cos(math.radians(theta2z_deg)), math.sin(math.radians(theta2z_deg))
    x, y, z = x2
    return P2 + np.array([c * x - s * y, s * x + c * y, z])


def _hoist_at_rest_plumb(lines, T):
    """m g - sum T_k n_z,k for the payload hanging plumb (Q_k on the vertical below D)."""
    D = _inertial_at_rest(D2)
    total = 0.0
    for line, tk in zip(lines, T, strict=True):
        Q = D - (L - line.get("attach", 0.0)) * np.array([0.0, 0.0, 1.0])
        d = _inertial_at_rest(line["anchor"]) - Q
        total += tk * d[2] / np.linalg.norm(d)
    return M * G - total


def _static_angle(anchor2, F, attach):
    """In-plane equilibrium swing angle (rad) for one tagline in the x-z plane through D.

    Moment about the pin D of the massless rod: r x (s F n(Q) - m g z0) = 0 with
    r = L [sin phi, 0, -cos phi], Q = D + s r, s = 1 - attach / L (pure statics, own code).
    """
    A, D, s = _inertial_at_rest(anchor2), _inertial_at_rest(D2), 1.0 - attach / L

    def torque_y(phi):
        r = L * np.array([math.sin(phi), 0.0, -math.cos(phi)])
        d = A - (D + s * r)
        f = s * F * d / np.linalg.norm(d) - M * G * np.array([0.0, 0.0, 1.0])
        return r[2] * f[0] - r[0] * f[2]

    return brentq(torque_y, -1.4, 1.4, xtol=1e-15)


# --- the CDITM as data -----------------------------------------------------------------------

def test_cditm_lines_are_the_files_anchors_and_statics():
    lines = rc.cditm_lines()
    pts = rc.anchor_points_crane()
    F2s, F3s = rc.static_pretensions()
    assert len(lines) == 3
    for line, name, f in zip(lines, rc.ANCHORS, (P["F1s"], F2s, F3s), strict=True):
        np.testing.assert_array_equal(line["anchor"], pts[name])
        assert line["F_s"] == f and line["attach"] == 0.0
        assert line["delta"] == pytest.approx(P["delta1"] * f / P["F1s"], rel=1e-15)
    assert rc.cditm_lines(attach=0.3)[1]["attach"] == 0.3


@pytest.mark.parametrize("case", [
    {"law": "damping", "pitch_amp_deg": 3.0, "roll_amp_deg": 6.0, "t_end": 2.0},
    {"law": "constant", "pitch_amp_deg": 2.0, "roll_amp_deg": 4.0, "t_end": 1.0,
     "psi": (3.0, -2.0), "params": {"theta2z": 20.0}},
    {"law": "none", "pitch_amp_deg": 5.0, "roll_amp_deg": 0.0, "t_end": 1.0},
])
def test_three_line_special_case_equals_reference_solve(case):
    case = dict(case)
    pi0, po0 = case.pop("psi", (0.0, 0.0))
    ref = rc.reference_solve(psi_i0_deg=pi0, psi_o0_deg=po0, **case)
    new = rc.reference_solve_lines(rc.cditm_lines(case.get("params")), psi0=(pi0, po0), **case)
    assert new["n_lines"] == 3
    for k in KEYS:
        np.testing.assert_allclose(new[k], ref[k], rtol=0.0, atol=1e-9, err_msg=k)
    # attach = 0: the pin-reaction definition of the hoist tension is the multiplier
    np.testing.assert_allclose(new["hoist_tension"], new["hoist_multiplier"], atol=1e-9)


# --- statics ---------------------------------------------------------------------------------

def test_no_taglines_hoist_tension_at_rest_is_mg():
    out = rc.reference_solve_lines(rc.cditm_lines(), law="none", t_end=2.0, max_step=np.inf,
                                   **FIXED)
    np.testing.assert_allclose(out["hoist_tension"], M * G, rtol=1e-12)
    np.testing.assert_allclose(out["hoist_multiplier"], M * G, rtol=1e-12)
    assert np.max(np.abs(out["psi_i"])) < 1e-9 and np.max(np.abs(out["psi_o"])) < 1e-9
    np.testing.assert_allclose(out["z_P"], _inertial_at_rest(D2)[2] - L, atol=1e-12)
    assert all(np.all(out[f"T{k}"] == 0.0) for k in (1, 2, 3))


def test_cditm_pretensions_hold_the_payload_plumb():
    """The file's statics (F2s, F3s) balance the payload: it stays at rest under 'constant'."""
    lines = rc.cditm_lines()
    out = rc.reference_solve_lines(lines, law="constant", t_end=2.0, max_step=np.inf, **FIXED)
    assert np.max(np.abs(out["psi_i"])) < 1e-8 and np.max(np.abs(out["psi_o"])) < 1e-8
    expect = _hoist_at_rest_plumb(lines, [line["F_s"] for line in lines])
    np.testing.assert_allclose(out["hoist_tension"], expect, rtol=1e-10)


def test_eight_symmetric_lines_with_rider_blocks_hold_plumb():
    ring = [np.array([1.5 * math.cos(k * math.pi / 4), 1.5 * math.sin(k * math.pi / 4),
                      -0.3 + 0.1 * (k % 2)]) for k in range(8)]
    lines = [{"anchor": D2 + ring[k],
              "F_s": 20.0 + 5.0 * (k % 2), "delta": 3.0, "attach": 0.2 * (k % 2)}
             for k in range(8)]
    out = rc.reference_solve_lines(lines, law="damping", t_end=1.0, max_step=np.inf, **FIXED)
    assert out["n_lines"] == 8 and "T8" in out and "L8" in out
    assert np.max(np.abs(out["psi_i"])) < 1e-8 and np.max(np.abs(out["psi_o"])) < 1e-8
    for k, line in enumerate(lines, 1):
        np.testing.assert_allclose(out[f"T{k}"], line["F_s"], atol=1e-7)
        Q = _inertial_at_rest(D2) - (L - line["attach"]) * np.array([0.0, 0.0, 1.0])
        np.testing.assert_allclose(out[f"L{k}"],
                                   np.linalg.norm(_inertial_at_rest(line["anchor"]) - Q),
                                   rtol=1e-12)
    expect = _hoist_at_rest_plumb(lines, [line["F_s"] for line in lines])
    np.testing.assert_allclose(out["hoist_tension"], expect, rtol=1e-10)


@pytest.mark.parametrize("attach", [0.0, 0.5])
def test_rider_block_equilibrium_is_stationary(attach):
    """Start a near tagline at the independently solved static angle: nothing moves, and the
    hoist tension is the pin reaction m g cos(phi) + F n.u (full tagline force)."""
    anchor, F = np.array([1.6, 0.0, 0.2]), 60.0
    phi = _static_angle(anchor, F, attach)
    out = rc.reference_solve_lines([{"anchor": anchor, "F_s": F, "attach": attach}],
                                   law="constant", t_end=3.0, max_step=np.inf,
                                   psi0=(math.degrees(phi), 0.0), **FIXED)
    assert np.max(np.abs(out["psi_i"] - math.degrees(phi))) < 1e-8
    assert np.max(np.abs(out["psi_o"])) < 1e-12
    u = np.array([math.sin(phi), 0.0, -math.cos(phi)])
    Q = _inertial_at_rest(D2) + (L - attach) * u
    n = _inertial_at_rest(anchor) - Q
    n /= np.linalg.norm(n)
    np.testing.assert_allclose(out["hoist_tension"], M * G * math.cos(phi) + F * n @ u,
                               rtol=1e-9)
    np.testing.assert_allclose(out["L1"], np.linalg.norm(_inertial_at_rest(anchor) - Q),
                               rtol=1e-12)


def test_rider_block_lever_ratio_shifts_the_equilibrium():
    """A far horizontal tagline (n ~ const) settles (damping law) at tan(phi) = s F / (m g),
    s = 1 - a / L: the rider block at a scales the swing-angle tangent by the lever ratio."""
    F, a = 60.0, 0.4
    far = [D2[0] + 1000.0, 0.0, D2[2] - L]
    tans = []
    for attach in (0.0, a):
        out = rc.reference_solve_lines(
            [{"anchor": far, "F_s": F, "delta": 50.0, "attach": attach}], law="damping",
            t_end=12.0, max_step=np.inf, rtol=1e-10, params={"c_damp": 150.0}, **FIXED)
        phi = out["psi_i"][-1]
        assert abs(phi - math.degrees(_static_angle(far, F, attach))) < 1e-4
        assert np.max(np.abs(out["psi_o"])) < 1e-12
        tans.append(math.tan(math.radians(phi)))
        assert tans[-1] == pytest.approx((1 - attach / L) * F / (M * G), rel=2e-4)
    assert tans[1] / tans[0] == pytest.approx(1 - a / L, rel=1e-4)


# --- dynamics --------------------------------------------------------------------------------

def test_plain_pendulum_tension_and_period():
    """Law 'none' from rest at phi0: hoist tension m g (3 cos phi - 2 cos phi0) (radial
    equation + energy), first zero crossing at a quarter of the exact period
    4 sqrt(L/g) K(sin^2(phi0/2)), motion in the plane of the initial swing."""
    phi0 = math.radians(20.0)
    out = rc.reference_solve_lines(rc.cditm_lines(), law="none", t_end=1.2, max_step=np.inf,
                                   psi0=(20.0, 0.0), **FIXED)
    psi, t = out["psi_i"], out["t"]
    np.testing.assert_allclose(
        out["hoist_tension"], M * G * (3 * np.cos(np.radians(psi)) - 2 * math.cos(phi0)),
        rtol=1e-8)
    assert np.max(np.abs(out["psi_o"])) < 1e-12
    k = int(np.argmax(psi < 0.0))
    t0 = t[k - 1] - psi[k - 1] * (t[k] - t[k - 1]) / (psi[k] - psi[k - 1])
    assert t0 == pytest.approx(math.sqrt(L / G) * ellipk(math.sin(phi0 / 2) ** 2), rel=1e-5)


def test_initial_swing_rates():
    rates = (15.0, -25.0)
    out = rc.reference_solve_lines(rc.cditm_lines(), law="none", t_end=0.02, max_step=np.inf,
                                   psi0=(5.0, 3.0), psid0=rates, **FIXED)
    h = out["t"][1]
    for key, rate in zip(("psi_i_inertial", "psi_o_inertial"), rates, strict=True):
        y = out[key]
        assert (-3 * y[0] + 4 * y[1] - y[2]) / (2 * h) == pytest.approx(rate, abs=0.05)
    assert out["psi_i"][0] == pytest.approx(5.0, abs=1e-12)
    assert out["psi_o"][0] == pytest.approx(3.0, abs=1e-12)


def test_constant_tension_on_fixed_base_conserves_energy():
    """Kinetic + gravity + sum F_s L_k (lengths at the rider blocks) is conserved."""
    lines = [
        {"anchor": [1.8, 0.3, 0.1], "F_s": 40.0, "attach": 0.0},
        {"anchor": [0.2, 1.2, 0.3], "F_s": 15.0, "attach": 0.3},
        {"anchor": [0.3, -1.0, 0.5], "F_s": 20.0, "attach": 0.5},
        {"anchor": [-0.6, 0.1, 0.9], "F_s": 10.0, "attach": 0.2},
    ]
    out = rc.reference_solve_lines(lines, law="constant", t_end=4.0, max_step=np.inf,
                                   psi0=(10.0, -6.0), psid0=(15.0, 25.0), **FIXED)
    ke = 0.5 * M * (out["vx_P"] ** 2 + out["vy_P"] ** 2 + out["vz_P"] ** 2)
    assert np.ptp(ke) > 1.0  # the payload really swings
    assert np.ptp(out["energy"]) < 1e-7
    assert out["constraint_error"] < 1e-10


def test_mirror_symmetric_lines_under_pure_roll_stay_in_plane():
    """Roll theta1y rotates about y; anchors mirrored in y = 0 keep the payload there."""
    half = [
        {"anchor": [1.2, 0.6, 0.2], "F_s": 30.0, "delta": 8.0, "attach": 0.0},
        {"anchor": [-0.4, 0.9, 0.5], "F_s": 15.0, "delta": 4.0, "attach": 0.25},
    ]
    lines = []
    for line in half:
        x, y, z = line["anchor"]
        lines += [line, dict(line, anchor=[x, -y, z])]
    out = rc.reference_solve_lines(lines, law="damping", pitch_amp_deg=0.0, roll_amp_deg=6.0,
                                   t_end=3.0, max_step=5e-3)
    assert np.ptp(out["psi_i"]) > 1.0
    assert np.max(np.abs(out["psi_o"])) < 1e-9
    assert np.max(np.abs(out["psi_o_inertial"])) < 1e-9
    assert np.max(np.abs(out["y_P"])) < 1e-10
    for k in (1, 3):
        np.testing.assert_allclose(out[f"T{k}"], out[f"T{k + 1}"], atol=1e-9)
        np.testing.assert_allclose(out[f"L{k}"], out[f"L{k + 1}"], atol=1e-12)
    assert np.ptp(out["T1"]) > 1.0  # the damping law is active


def test_damping_law_uses_the_rate_of_the_length_at_the_rider_block():
    """T_k = max(0, F_s + clip(c dL_k/dt, +-delta)) with dL_k/dt the derivative of the
    reported L_k (lengths at Q_k, moving anchors), here from a spline through the samples
    (its error peaks, ~2e-3 N, at the kinks of the law)."""
    c = 150.0
    lines = [
        {"anchor": [1.8, 0.3, 0.1], "F_s": 40.0, "delta": 6.0, "attach": 0.0},
        {"anchor": [0.2, 1.2, 0.3], "F_s": 25.0, "delta": 30.0, "attach": 0.3},
        {"anchor": [0.3, -1.0, 0.5], "F_s": 20.0, "delta": 30.0, "attach": 0.6},
    ]
    out = rc.reference_solve_lines(lines, law="damping", pitch_amp_deg=4.0, roll_amp_deg=6.0,
                                   period=3.0, t_end=2.0, max_step=5e-3,
                                   params={"c_damp": c}, psid0=(20.0, 10.0))
    inner = slice(20, -20)
    for k, line in enumerate(lines, 1):
        dL = CubicSpline(out["t"], out[f"L{k}"]).derivative()(out["t"])[inner]
        band = np.clip(c * dL, -line["delta"], line["delta"])
        err = np.abs(out[f"T{k}"][inner] - np.maximum(0.0, line["F_s"] + band))
        assert err.max() < 1e-2 and np.median(err) < 1e-5, (k, err.max(), np.median(err))
        assert np.ptp(c * dL) > 20.0  # the law is exercised
    assert np.any(np.abs(out["T1"] - 40.0) == 6.0)  # the clip at +-delta
    assert np.any(out["T2"] == 0.0)  # and the slack clamp at zero


# --- slew ------------------------------------------------------------------------------------

def test_slew_kinematics_against_complex_step():
    kin = rc._Kinematics(P, 3.0, 6.0, 6.0, points=[D2, [1.0, 0.5, 0.2]],
                         slew=lambda t: 0.3 * np.sin(0.8 * t) + 0.1 * t)
    t, hc = 0.7, 1e-30
    v_cs = kin.positions(t + 1j * hc).imag / hc
    assert np.max(np.abs(kin.state(t)[1] - v_cs)) < 1e-9


def test_constant_slew_forms_agree():
    lines = rc.cditm_lines({"theta2z": 25.0})
    kw = {"law": "damping", "pitch_amp_deg": 2.0, "roll_amp_deg": 3.0, "t_end": 0.5}
    a = rc.reference_solve_lines(lines, params={"theta2z": 25.0}, **kw)
    b = rc.reference_solve_lines(lines, theta2z_deg=25.0, **kw)
    c = rc.reference_solve_lines(lines, theta2z_deg=lambda t: 25.0 + 0.0 * t, **kw)
    for k in (*KEYS, "psi_i", "psi_o"):
        np.testing.assert_array_equal(a[k], b[k])
        np.testing.assert_allclose(c[k], a[k], atol=1e-9, err_msg=k)


def test_steady_slew_conserves_the_jacobi_integral():
    """Ship at rest, crane slewing at constant w, constant tension: in the rotating frame the
    system is conservative, so 0.5 m |V - w x (P - O2)|^2 + m g z - 0.5 m w^2 rho^2 + sum F L
    is conserved (rho = distance from the slew axis)."""
    rate = 20.0  # deg/s
    w = math.radians(rate)
    lines = rc.cditm_lines()
    out = rc.reference_solve_lines(lines, law="constant", t_end=3.0, max_step=np.inf,
                                   theta2z_deg=lambda t: rate * t, **FIXED)
    x, y = out["x_P"] - P2[0], out["y_P"] - P2[1]  # slew axis through O2
    assert np.ptp(out["psi_i"]) > 1.0 or np.ptp(out["psi_o"]) > 1.0  # it swings
    # E - w L_z, L_z = m (x vy - y vx): the rho^2 terms of the two forms cancel
    jac = out["energy"] - M * w * (x * out["vy_P"] - y * out["vx_P"])
    assert np.ptp(jac) < 1e-7
    # the inertial energy alone is not conserved (the slew drive does work)
    assert np.ptp(out["energy"]) > 0.1


# --- validation ------------------------------------------------------------------------------

@pytest.mark.parametrize("lines", [
    [],
    [{"anchor": [1.0, 0.0, 0.0], "F_s": 1.0}] * 9,
    [{"anchor": [1.0, 0.0, 0.0], "F_s": 1.0, "attach": L}],
    [{"anchor": [1.0, 0.0], "F_s": 1.0}],
    [{"anchor": [1.0, 0.0, 0.0], "F_s": 1.0, "colour": "red"}],
    [{"anchor": [1.0, 0.0, 0.0], "F_s": 1.0, "delta": -1.0}],
])
def test_bad_lines_are_rejected(lines):
    with pytest.raises(ValueError):
        rc.reference_solve_lines(lines, law="constant", t_end=0.1, **FIXED)


def test_unknown_law_is_rejected():
    with pytest.raises(ValueError):
        rc.reference_solve_lines(rc.cditm_lines(), law="magic", t_end=0.1, **FIXED)
