"""Independent cross-check model of the CDITM payload, in Cartesian coordinates.

Paper: "Modeling and Analysis of Offshore Crane Retrofitted With Cable-Driven Inverted
Tetrahedron Mechanism" (IEEE Access), with the conventions of shared/design/model.md.

Unlike the paper's swing-angle equations (eqs. 13-21), the state here is the inertial position P
and velocity V of the payload. The hoist |P - D(t)| = L_PD is a holonomic constraint whose
Lagrange multiplier is the hoist tension |F_R| (eq. 18); Newton's law (eq. 19) reads

    m P'' = f_taglines - m g z0 + lam (D - P) / |D - P|.

Jib tip and anchor velocities/accelerations come from 6th-order central finite differences of the
inertial position function of time (eq. 5), never from the closed forms of eqs. 10-12.
Only numpy and scipy are used; nothing from the main simulator is imported.
"""

import math

import numpy as np
from scipy.integrate import solve_ivp

TABLE1 = {  # Table 1 of the paper (lengths in m, angles in deg, SI otherwise)
    "L_PD": 1.2, "L_O2D": 1.2, "L_O2E": 1.2, "L_EF": 0.5, "L_O2H": 0.32, "L_HM": 0.25,
    "L_MN": 0.75, "Lx": 0.0, "Ly": 0.0, "Lz": 0.42, "beta1": 0.0, "beta2": 10.0,
    "theta2y": 45.0, "theta2z": 0.0, "m_P": 25.0, "g": 9.8, "F1s": 40.0, "delta1": 11.0,
    "c_damp": 2000.0,
}
ANCHORS = ("F", "N", "S")  # taglines I, II, III
_FD1 = np.array([-1 / 60, 3 / 20, -3 / 4, 0.0, 3 / 4, -3 / 20, 1 / 60])  # 6th-order d/dt
_FD2 = np.array([1 / 90, -3 / 20, 3 / 2, -49 / 18, 3 / 2, -3 / 20, 1 / 90])  # 6th-order d2/dt2
_OFFSETS = np.arange(-3, 4)


def _params(params):
    """Table 1 merged with user overrides (unknown names are an error)."""
    p = dict(TABLE1)
    for k, v in (params or {}).items():
        if k not in p:
            raise KeyError(f"unknown parameter {k!r}")
        p[k] = float(v)
    return p


def rot(axis, a):
    """Passive elemental rotation matrices of eq. 2 (angle a in rad; works for complex a)."""
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(c), np.zeros_like(c)
    m = {
        "x": [[o, z, z], [z, c, s], [z, -s, c]],
        "y": [[c, z, -s], [z, o, z], [s, z, c]],
        "z": [[c, s, z], [-s, c, z], [z, z, o]],
    }[axis]
    return np.moveaxis(np.array(m), (0, 1), (-2, -1))


def anchor_points_crane(params=None):
    """Crane-frame points D, E, F, H, M, N, R, S of model.md section 2 (the paper's Fig. 2)."""
    p = _params(params)
    t2y, b1, b2 = (math.radians(p[k]) for k in ("theta2y", "beta1", "beta2"))
    j = np.array([math.cos(t2y), 0.0, math.sin(t2y)])
    lat = np.array([0.0, 1.0, 0.0])
    E = p["L_O2E"] * j
    H = p["L_O2H"] * j
    M, R = H + p["L_HM"] * lat, H - p["L_HM"] * lat
    return {
        "D": p["L_O2D"] * j,
        "E": E,
        "F": E + p["L_EF"] * np.array([math.cos(t2y - b1), 0.0, math.sin(t2y - b1)]),
        "H": H, "M": M, "R": R,
        "N": M + p["L_MN"] * (math.cos(b2) * lat + math.sin(b2) * j),
        "S": R + p["L_MN"] * (-math.cos(b2) * lat + math.sin(b2) * j),
    }


def static_pretensions(params=None):
    """F2s, F3s from the horizontal balance of the three taglines (eq. 24's F_is).

    Ship at rest, hoist vertical: payload at D - L_PD z0. Solves the 2x2 system
    F2s u2_h + F3s u3_h = -F1s u1_h for the horizontal unit-vector components u_k,h.
    """
    p = _params(params)
    pts = anchor_points_crane(p)
    Rz_T = rot("z", math.radians(p["theta2z"])).T
    P0 = Rz_T @ pts["D"] - np.array([0.0, 0.0, p["L_PD"]])
    u = [Rz_T @ pts[a] - P0 for a in ANCHORS]
    u = [v / np.linalg.norm(v) for v in u]
    F2s, F3s = np.linalg.solve(np.column_stack([u[1][:2], u[2][:2]]), -p["F1s"] * u[0][:2])
    return float(F2s), float(F3s)


class _Kinematics:
    """Inertial positions of crane-frame points, X0 = R01^T (P2 + Rz(theta2z)^T X2) (eqs. 3-5)."""

    def __init__(self, p, pitch_amp_deg, roll_amp_deg, period):
        pts = anchor_points_crane(p)
        self.names = ("D", *ANCHORS)
        rz_t = rot("z", math.radians(p["theta2z"])).T
        self.body = np.array([p["Lx"], p["Ly"], p["Lz"]]) + np.array(
            [rz_t @ pts[n] for n in self.names])  # (4, 3) points in the ship frame
        self.Rz = rot("z", math.radians(p["theta2z"]))
        self.ax, self.ay = math.radians(pitch_amp_deg), math.radians(roll_amp_deg)
        self.w = 2 * math.pi / period
        self.moving = self.ax != 0.0 or self.ay != 0.0
        self.h = period / 1000.0  # FD step: truncation ~ (w h)^6 / 140 ~ 4e-16, relative

    def angles(self, t):
        """theta1x (pitch), theta1y (roll) in rad, regular excitation of model.md section 6."""
        s = np.sin(self.w * t)
        return self.ax * s, self.ay * s

    def R01(self, t):
        tx, ty = self.angles(t)
        return rot("x", tx) @ rot("y", ty)  # eq. 3

    def positions(self, t):
        """Inertial positions (..., 4, 3) of D, F, N, S at time(s) t."""
        return np.einsum("...ji,nj->...ni", self.R01(t), self.body)

    def state(self, t):
        """Positions, velocities and accelerations (each (4, 3)) by 6th-order central FD."""
        if not self.moving:
            x = self.positions(t)
            return x, np.zeros_like(x), np.zeros_like(x)
        xs = self.positions(t + self.h * _OFFSETS)
        return (xs[3], np.tensordot(_FD1, xs, 1) / self.h,
                np.tensordot(_FD2, xs, 1) / self.h**2)


def _forces(p, law, pre, deltas, P, V, A, Av):
    """Tagline tensions T_k and total tagline force (eqs. 9, 17, 24, model.md section 5)."""
    d = A - P
    Lk = np.linalg.norm(d, axis=1)
    u = d / Lk[:, None]
    if law == "none":
        T = np.zeros(3)
    elif law == "constant":
        T = pre.copy()
    elif law == "damping":
        dL = np.einsum("ki,ki->k", u, Av - V)  # dL_k/dt with moving anchors
        T = pre + np.clip(p["c_damp"] * dL, -deltas, deltas)
    else:
        raise ValueError(f"unknown tension law {law!r}")
    return T, T @ u, Lk


def reference_solve(params=None, law="damping", pitch_amp_deg=0.0, roll_amp_deg=6.0,
                    period=6.0, t_end=30.0, dt_out=0.01, psi_i0_deg=0.0, psi_o0_deg=0.0,
                    baumgarte=2.0, max_step=2e-3):
    """Integrate the constrained Cartesian payload model; return sampled arrays.

    The multiplier lam (hoist tension) makes C = (|r|^2 - L^2)/2, r = P - D, satisfy
    C'' + 2 a C' + a^2 C = 0 (a = `baumgarte`, 1/s; exact constraint: C'' = 0), with
    C'' = r.(P'' - D'') + |V - D'|^2. Integrator: DOP853, rtol 1e-11, atol 1e-12.
    Angles out are in degrees: crane-frame swing psi_i, psi_o (eq. 1, r2 = R02 r with
    R02 = Rz(theta2z) R01) and inertial swing psi_*_inertial (eq. 13). 'energy' is
    0.5 m |V|^2 + m g z_P + sum F_ks L_k (conserved for a fixed base and the 'constant' law).
    """
    p = _params(params)
    m, g, L = p["m_P"], p["g"], p["L_PD"]
    kin = _Kinematics(p, pitch_amp_deg, roll_amp_deg, period)
    F2s, F3s = static_pretensions(p)
    pre = np.array([p["F1s"], F2s, F3s])
    deltas = p["delta1"] * pre / p["F1s"]
    gz = np.array([0.0, 0.0, g])
    a = baumgarte

    def accel(t, y):
        P, V = y[:3], y[3:]
        X, Xv, Xa = kin.state(t)
        T, f, Lk = _forces(p, law, pre, deltas, P, V, X[1:], Xv[1:])
        r, rv = P - X[0], V - Xv[0]
        rr = r @ r
        C, Cd = 0.5 * (rr - L * L), r @ rv
        a_free = f / m - gz - Xa[0]  # r'' without the hoist
        # r'' = a_free - (lam / m) r / |r|  =>  C'' = r.a_free - lam |r| / m + |rv|^2
        lam = m * (r @ a_free + rv @ rv + 2 * a * Cd + a * a * C) / math.sqrt(rr)
        Pa = f / m - gz - lam / m * r / math.sqrt(rr)
        return Pa, lam, T, Lk

    def rhs(t, y):
        return np.concatenate([y[3:], accel(t, y)[0]])

    pi0, po0 = math.radians(psi_i0_deg), math.radians(psi_o0_deg)
    X0, Xv0, _ = kin.state(0.0)
    u0 = np.array([math.cos(po0) * math.sin(pi0), -math.sin(po0), -math.cos(po0) * math.cos(pi0)])
    y0 = np.concatenate([X0[0] + L * u0, Xv0[0]])
    n = round(t_end / dt_out)
    t_eval = np.linspace(0.0, n * dt_out, n + 1)
    sol = solve_ivp(rhs, (0.0, t_eval[-1]), y0, method="DOP853", t_eval=t_eval,
                    rtol=1e-11, atol=1e-12, max_step=max_step)
    if not sol.success:
        raise RuntimeError(sol.message)

    out = {k: np.empty(t_eval.size) for k in (
        "psi_i", "psi_o", "psi_i_inertial", "psi_o_inertial", "T1", "T2", "T3",
        "hoist_tension", "energy")}
    cerr, pre_e = 0.0, pre * (law != "none")  # tagline potential F_ks L_k, none if no taglines
    for i, (t, y) in enumerate(zip(sol.t, sol.y.T, strict=True)):
        _, lam, T, Lk = accel(t, y)
        X = kin.positions(t)
        r = y[:3] - X[0]
        cerr = max(cerr, abs(np.linalg.norm(r) - L))
        r2 = kin.Rz @ kin.R01(t) @ r  # crane frame, R02 = Rz R01
        for sfx, v in (("", r2), ("_inertial", r)):
            out["psi_o" + sfx][i] = -math.degrees(math.asin(np.clip(v[1] / L, -1.0, 1.0)))
            out["psi_i" + sfx][i] = math.degrees(math.atan2(v[0], -v[2]))
        out["T1"][i], out["T2"][i], out["T3"][i] = T
        out["hoist_tension"][i] = lam
        out["energy"][i] = 0.5 * m * (y[3:] @ y[3:]) + m * g * y[2] + pre_e @ Lk
    out.update(t=sol.t, x_P=sol.y[0], y_P=sol.y[1], z_P=sol.y[2], constraint_error=cerr)
    return out


def self_check():
    """Pre-tensions against model.md section 2, and FD velocities against complex step."""
    F2s, F3s = static_pretensions()
    assert abs(F2s - 10.94) < 5e-3 and abs(F3s - F2s) < 1e-12, (F2s, F3s)
    assert abs(11.0 * F2s / 40.0 - 3.01) < 5e-3
    kin = _Kinematics(_params(None), 3.0, 6.0, 6.0)
    t, hc = 0.7, 1e-30
    v_cs = kin.positions(t + 1j * hc).imag / hc  # complex-step derivative of eq. 5
    assert np.max(np.abs(kin.state(t)[1] - v_cs)) < 1e-9
    return F2s


if __name__ == "__main__":
    print("F2s = F3s =", self_check())
