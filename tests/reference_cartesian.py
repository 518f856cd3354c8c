"""Independent cross-check model of the CDITM payload, in Cartesian coordinates.

Paper: "Modeling and Analysis of Offshore Crane Retrofitted With Cable-Driven Inverted
Tetrahedron Mechanism" (IEEE Access), with the
conventions of docs/model.md.

Unlike the paper's swing-angle equations (eqs. 13-21), the state here is the inertial position P
and velocity V of the payload. The hoist |P - D(t)| = L_PD is a holonomic constraint whose
Lagrange multiplier is the hoist tension |F_R| (eq. 18); Newton's law (eq. 19) reads

    m P'' = f_taglines - m g z0 + lam (D - P) / |D - P|.

Jib tip and anchor velocities/accelerations come from 6th-order central finite differences of the
inertial position function of time (eq. 5), never from the closed forms of eqs. 10-12.
Only numpy and scipy are used; nothing from the main simulator is imported.

`reference_solve` is the CDITM's three taglines (anchors F, N, S). `reference_solve_lines`
takes any 1..8 taglines as data (crane-frame anchor, F_s, delta, and an attachment point Q on
the hoist line, a "rider block", treating D-P as a massless rigid rod), optional slew
theta2z(t); `cditm_lines` gives the three CDITM lines in that form, and with them
`reference_solve_lines` reproduces `reference_solve` to rounding.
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
    """Passive elemental rotation matrices of eq. 2 (angle a in rad; works for complex a).

    Rx = [[1, 0, 0], [0, c, s], [0, -s, c]], Ry = [[c, 0, -s], [0, 1, 0], [s, 0, c]],
    Rz = [[c, s, 0], [-s, c, 0], [0, 0, 1]]; an array a gives a stack (..., 3, 3).
    """
    c, s = np.cos(a), np.sin(a)
    m = np.zeros((*np.shape(c), 3, 3), dtype=np.result_type(c, 1.0))
    i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
    k = 3 - i - j
    m[..., k, k] = 1.0
    m[..., i, i] = c
    m[..., j, j] = c
    m[..., i, j] = s
    m[..., j, i] = -s
    return m


def anchor_points_crane(params=None):
    """Crane-frame points D, E, F, H, M, N, R, S of docs/model.md section 2 (the paper's Fig. 2)."""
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
    """Inertial positions of crane-frame points, X0 = R01^T (P2 + Rz(theta2z)^T X2) (eqs. 3-5).

    `points` are crane-frame points X2 (default: D, F, N, S of the CDITM). `slew`, if given,
    is theta2z(t) in rad (a callable, vectorised over t) and replaces the constant
    params["theta2z"]; the crane frame is then R02(t) = Rz(theta2z(t)) R01(t).
    """

    def __init__(self, p, pitch_amp_deg, roll_amp_deg, period, points=None, slew=None):
        self.names = ("D", *ANCHORS) if points is None else (
            "D", *(f"A{k}" for k in range(1, len(points))))
        if points is None:
            pts = anchor_points_crane(p)
            points = [pts[n] for n in self.names]
        self.crane = np.array(points, dtype=float)  # (n, 3) points in the crane frame
        self.P2 = np.array([p["Lx"], p["Ly"], p["Lz"]])
        rz_t = rot("z", math.radians(p["theta2z"])).T
        self.body = self.P2 + np.array([rz_t @ x for x in self.crane])  # (n, 3), ship frame
        self.Rz = rot("z", math.radians(p["theta2z"]))
        self.slew = slew
        self.ax, self.ay = math.radians(pitch_amp_deg), math.radians(roll_amp_deg)
        self.w = 2 * math.pi / period
        self.moving = self.ax != 0.0 or self.ay != 0.0 or slew is not None
        self.h = period / 1000.0  # FD step: truncation ~ (w h)^6 / 140 ~ 4e-16, relative

    def angles(self, t):
        """theta1x (pitch), theta1y (roll) in rad, regular excitation of docs/model.md section 6."""
        s = np.sin(self.w * t)
        return self.ax * s, self.ay * s

    def R01(self, t):
        tx, ty = self.angles(t)
        return rot("x", tx) @ rot("y", ty)  # eq. 3

    def R02(self, t):
        """Inertial -> crane frame, R02 = Rz(theta2z) R01."""
        rz = self.Rz if self.slew is None else rot("z", self.slew(t))
        return rz @ self.R01(t)

    def positions(self, t):
        """Inertial positions (..., n, 3) of the points at time(s) t."""
        if self.slew is None:
            return np.einsum("...ji,nj->...ni", self.R01(t), self.body)
        body = self.P2 + np.einsum("...ji,nj->...ni", rot("z", self.slew(t)), self.crane)
        return np.einsum("...ji,...nj->...ni", self.R01(t), body)

    def state(self, t):
        """Positions, velocities and accelerations (each (n, 3)) by 6th-order central FD."""
        if not self.moving:
            x = self.positions(t)
            return x, np.zeros_like(x), np.zeros_like(x)
        xs = self.positions(t + self.h * _OFFSETS)
        flat = xs.reshape(7, -1)  # np.tensordot(_FD, xs, 1) without its overhead
        return (xs[3], np.dot(_FD1[None], flat).reshape(xs.shape[1:]) / self.h,
                np.dot(_FD2[None], flat).reshape(xs.shape[1:]) / self.h**2)


def _forces(p, law, pre, deltas, P, V, A, Av):
    """Tagline tensions T_k and total tagline force (eqs. 9, 17, 24, docs/model.md section 5)."""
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


# --- Any set of taglines ----------------------------------------------------------------------

LAWS = ("none", "constant", "damping")
MAX_LINES = 8


def cditm_lines(params=None, attach=0.0):
    """The CDITM's taglines I, II, III as data for `reference_solve_lines`.

    Anchors F, N, S in the crane frame (docs/model.md section 2), pre-tensions F1s and the statics'
    F2s, F3s (`static_pretensions`), half-widths delta_k = delta1 F_ks / F1s as in
    `reference_solve`, all attached at `attach` m from the payload along the hoist line.
    """
    p = _params(params)
    pts = anchor_points_crane(p)
    F2s, F3s = static_pretensions(p)
    return [{"anchor": pts[name].copy(), "F_s": f, "delta": p["delta1"] * f / p["F1s"],
             "attach": float(attach)}
            for name, f in zip(ANCHORS, (p["F1s"], F2s, F3s), strict=True)]


def _line_arrays(lines, L):
    """Validate a list of tagline dicts; return anchors (n, 3), F_s, delta, attach (n,)."""
    lines = list(lines)
    if not 1 <= len(lines) <= MAX_LINES:
        raise ValueError(f"need 1..{MAX_LINES} taglines, got {len(lines)}")
    known = {"anchor", "F_s", "delta", "attach"}
    for k, line in enumerate(lines, 1):
        extra = set(line) - known
        if extra or "anchor" not in line or "F_s" not in line:
            raise ValueError(f"tagline {k}: needs 'anchor' and 'F_s' (optional 'delta', "
                             f"'attach'); unknown keys {sorted(extra)}")
    anchors = np.array([np.asarray(line["anchor"], dtype=float) for line in lines])
    if anchors.shape != (len(lines), 3):
        raise ValueError("each anchor must be a 3-vector")
    Fs = np.array([float(line["F_s"]) for line in lines])
    deltas = np.array([float(line.get("delta", 0.0)) for line in lines])
    attach = np.array([float(line.get("attach", 0.0)) for line in lines])
    if not (np.all(np.isfinite(anchors)) and np.all(np.isfinite(Fs))
            and np.all(np.isfinite(deltas))):
        raise ValueError("tagline data must be finite")
    if np.any(deltas < 0.0):
        raise ValueError("delta must be >= 0")
    if np.any(attach < 0.0) or np.any(attach >= L):
        raise ValueError(f"attach must be in [0, L_PD) = [0, {L})")
    return anchors, Fs, deltas, attach


def _tensions(law, Fs, deltas, c_damp, dL):
    """Tension laws (docs/model.md section 5), each line with its own F_s and delta; T >= 0."""
    if law == "none":
        return np.zeros_like(Fs)
    if law == "constant":
        return np.maximum(0.0, Fs)
    if law == "damping":
        return np.maximum(0.0, Fs + np.minimum(np.maximum(c_damp * dL, -deltas), deltas))
    raise ValueError(f"unknown tension law {law!r}; expected one of {LAWS}")


def _swing_dir(pi, po):
    """Unit vector of P - D for swing angles (rad) psi_i, psi_o (eq. 1) and its partials."""
    ci, si, co, so = math.cos(pi), math.sin(pi), math.cos(po), math.sin(po)
    u = np.array([co * si, -so, -co * ci])
    du_i = np.array([co * ci, 0.0, co * si])
    du_o = np.array([-so * si, -co, so * ci])
    return u, du_i, du_o


def reference_solve_lines(lines, law="damping", pitch_amp_deg=0.0, roll_amp_deg=6.0,
                          period=6.0, t_end=30.0, params=None, dt_out=0.01, max_step=2e-3,
                          rtol=1e-11, atol=1e-12, psi0=(0.0, 0.0), psid0=(0.0, 0.0),
                          theta2z_deg=None, baumgarte=2.0):
    """Constrained Cartesian payload model with 1..8 taglines given as data.

    lines: list of dicts {"anchor": crane-frame 3-vector [m], "F_s": pre-tension [N],
    "delta": half-width of the tension band [N] (default 0), "attach": distance [m] from the
    payload along the hoist line towards D (default 0, must be < L_PD)}. Line k acts at
    Q_k = D + s_k (P - D), s_k = 1 - attach_k / L_PD, on the straight massless hoist rod D-P;
    L_k = |A_k - Q_k|, n_k = (A_k - Q_k) / L_k, dL_k/dt = n_k . (A_k' - Q_k'). By virtual work
    (dQ_k = s_k dP) the payload sees the generalized force sum_k s_k T_k n_k, and

        m P'' = sum_k s_k T_k n_k - m g z0 - lam (P - D) / |P - D|,

    with the multiplier lam from the Baumgarte-stabilised constraint as in `reference_solve`.
    law: "none" (T = 0), "constant" (T = max(0, F_s)) or "damping"
    (T = max(0, F_s + clip(c_damp dL/dt, -delta, delta))).

    Ship: theta1x = pitch_amp sin(2 pi t / period), theta1y = roll_amp sin(2 pi t / period)
    (degrees). theta2z_deg: None (params["theta2z"]), a number (constant slew angle) or a
    callable t -> theta2z(t) in degrees, vectorised over numpy arrays (time-varying slew; the
    crane frame and its anchors rotate with it). Initial state: P(0) = D(0) + L_PD u(psi0),
    u of eq. 1 in the inertial frame (psi0 = inertial (psi_i, psi_o) in deg, default plumb),
    P'(0) = D'(0) + L_PD du/dt for the inertial swing rates psid0 (deg/s, default 0).

    Returns, on t = 0, dt_out, ..., t_end: t, psi_i, psi_o (crane frame), psi_i_inertial,
    psi_o_inertial [deg], x_P, y_P, z_P [m], vx_P, vy_P, vz_P [m/s], T1..TN [N], L1..LN [m]
    (at Q_k), hoist_tension [N] = -(R_D . u), the radial part of the pin reaction at D,
    R_D = m P'' - sum_k T_k n_k + m g z0 (full tagline forces; u = (P - D)/|P - D|, which is
    (P - D)/L_PD to the constraint error; equals lam when every attach is 0),
    hoist_multiplier [N] (lam, the rod's radial force on the payload), energy [J]
    (0.5 m |V|^2 + m g z_P + sum_k T_k0 L_k with T_k0 = max(0, F_ks), 0 for law "none";
    conserved on a fixed base with the "constant" law), and the scalars n_lines and
    constraint_error (max ||P - D| - L_PD|).
    """
    p = _params(params)
    slew = None
    if callable(theta2z_deg):
        def slew(t):
            return theta2z_deg(t) * (math.pi / 180.0)
    elif theta2z_deg is not None:
        p["theta2z"] = float(theta2z_deg)
    if law not in LAWS:
        raise ValueError(f"unknown tension law {law!r}; expected one of {LAWS}")
    m, g, L, c_damp = p["m_P"], p["g"], p["L_PD"], p["c_damp"]
    anchors, Fs, deltas, attach = _line_arrays(lines, L)
    nl = len(Fs)
    frac = (attach / L)[:, None]  # Q = P - frac (P - D)
    s = 1.0 - attach / L  # lever ratio dQ/dP
    kin = _Kinematics(p, pitch_amp_deg, roll_amp_deg, period,
                      points=[anchor_points_crane(p)["D"], *anchors], slew=slew)
    gz = np.array([0.0, 0.0, g])
    a = baumgarte

    def accel(t, y):
        P, V = y[:3], y[3:]
        X, Xv, Xa = kin.state(t)
        r, rv = P - X[0], V - Xv[0]
        Q, Qv = P - frac * r, V - frac * rv  # (nl, 3) tagline attachment points
        d = X[1:] - Q
        Lk = np.linalg.norm(d, axis=1)
        n = d / Lk[:, None]
        dL = np.einsum("ki,ki->k", n, Xv[1:] - Qv)
        T = _tensions(law, Fs, deltas, c_damp, dL)
        f = (s * T) @ n  # generalized tagline force on the payload
        rr = r @ r
        rn = math.sqrt(rr)
        C, Cd = 0.5 * (rr - L * L), r @ rv
        a_free = f / m - gz - Xa[0]  # r'' without the hoist
        lam = m * (r @ a_free + rv @ rv + 2 * a * Cd + a * a * C) / rn
        Pa = f / m - gz - lam / m * r / rn
        R_D = m * Pa - T @ n + m * gz  # pin reaction at D on the massless rod
        return Pa, lam, T, Lk, -(R_D @ r) / rn

    def rhs(t, y):
        return np.concatenate([y[3:], accel(t, y)[0]])

    pi0, po0 = (math.radians(v) for v in psi0)
    pid0, pod0 = (math.radians(v) for v in psid0)
    X0, Xv0, _ = kin.state(0.0)
    u0, du_i, du_o = _swing_dir(pi0, po0)
    v0 = Xv0[0] if pid0 == 0.0 and pod0 == 0.0 else Xv0[0] + L * (du_i * pid0 + du_o * pod0)
    y0 = np.concatenate([X0[0] + L * u0, v0])
    nt = round(t_end / dt_out)
    t_eval = np.linspace(0.0, nt * dt_out, nt + 1)
    sol = solve_ivp(rhs, (0.0, t_eval[-1]), y0, method="DOP853", t_eval=t_eval,
                    rtol=rtol, atol=atol, max_step=max_step)
    if not sol.success:
        raise RuntimeError(sol.message)

    keys = ("psi_i", "psi_o", "psi_i_inertial", "psi_o_inertial", "hoist_tension",
            "hoist_multiplier", "energy")
    out = {k: np.empty(t_eval.size) for k in keys}
    Tout, Lout = np.empty((nl, t_eval.size)), np.empty((nl, t_eval.size))
    cerr, pre_e = 0.0, np.maximum(0.0, Fs) * (law != "none")
    for i, (t, y) in enumerate(zip(sol.t, sol.y.T, strict=True)):
        _, lam, T, Lk, F_R = accel(t, y)
        r = y[:3] - kin.positions(t)[0]
        cerr = max(cerr, abs(np.linalg.norm(r) - L))
        r2 = kin.R02(t) @ r
        for sfx, v in (("", r2), ("_inertial", r)):
            out["psi_o" + sfx][i] = -math.degrees(math.asin(np.clip(v[1] / L, -1.0, 1.0)))
            out["psi_i" + sfx][i] = math.degrees(math.atan2(v[0], -v[2]))
        Tout[:, i], Lout[:, i] = T, Lk
        out["hoist_tension"][i] = F_R
        out["hoist_multiplier"][i] = lam
        out["energy"][i] = 0.5 * m * (y[3:] @ y[3:]) + m * g * y[2] + pre_e @ Lk
    for k in range(nl):
        out[f"T{k + 1}"], out[f"L{k + 1}"] = Tout[k], Lout[k]
    out.update(t=sol.t, x_P=sol.y[0], y_P=sol.y[1], z_P=sol.y[2], vx_P=sol.y[3],
               vy_P=sol.y[4], vz_P=sol.y[5], constraint_error=cerr, n_lines=nl)
    return out


def self_check():
    """Pre-tensions against docs/model.md section 2, and FD velocities against complex step."""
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
