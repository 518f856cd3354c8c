"""The "straightforward SciPy" baseline: a NumPy right-hand side of the CDITM equations.

This is what a careful user would write from the paper and docs/model.md, without
the cditm package: the state is the inertial swing ``[psi_i, psi_o, psi_i', psi_o']``
(docs/model.md section 4), the jib tip D, its acceleration D'' and the tagline anchors F, N, S are
recomputed on every call from the ship angles and their exact derivatives (eq. 5, passive
rotations of eq. 2), the tension follows the eq. 24 damping law, and ``scipy.integrate.solve_ivp``
(RK45 or DOP853) integrates it with output every ``dt_out``. Nothing from ``cditm`` is imported
here: the caller passes plain numbers (the Table 1 values and the statics' pre-tensions).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp


def _rx(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def _ry(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _rz(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def _drx(t: float) -> np.ndarray:
    """d Rx / dt(angle)."""
    c, s = math.cos(t), math.sin(t)
    return np.array([[0.0, 0.0, 0.0], [0.0, -s, c], [0.0, -c, -s]])


def _dry(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[-s, 0.0, -c], [0.0, 0.0, 0.0], [c, 0.0, -s]])


@dataclass(frozen=True)
class Case:
    """Plain numbers of one case (SI units, angles in rad)."""

    L: float
    m: float
    g: float
    points: np.ndarray  # (4, 3): D, F, N, S in the crane frame [m]
    P2: np.ndarray  # crane base in the ship frame [m]
    slew: float
    F_s: np.ndarray  # (3,) pre-tensions [N]
    delta: np.ndarray  # (3,) band half-widths [N]
    c_damp: float  # [N s/m]
    pitch_amp: float
    roll_amp: float
    period: float


def crane_points(theta2y, beta1, beta2, L_O2D, L_O2E, L_EF, L_O2H, L_HM, L_MN):
    """D, F, N, S in the crane frame (docs/model.md section 2), angles in rad."""
    j = np.array([math.cos(theta2y), 0.0, math.sin(theta2y)])
    lat = np.array([0.0, 1.0, 0.0])
    D = L_O2D * j
    E = L_O2E * j
    F = E + L_EF * np.array([math.cos(theta2y - beta1), 0.0, math.sin(theta2y - beta1)])
    H = L_O2H * j
    N = H + L_HM * lat + L_MN * (math.cos(beta2) * lat + math.sin(beta2) * j)
    S = H - L_HM * lat + L_MN * (-math.cos(beta2) * lat + math.sin(beta2) * j)
    return np.stack([D, F, N, S])


class ScipyModel:
    """Right-hand side and post-processing of the swing equations for one :class:`Case`."""

    def __init__(self, case: Case):
        self.case = case
        # Points fixed in the ship frame: X1 = P2 + Rz(theta2z)^T X2.
        self.ship_points = case.P2 + case.points @ _rz(case.slew)
        self.w = 2.0 * math.pi / case.period

    def ship(self, t: float):
        """A = R01^T, A' and A'' at time t (R01 = Rx(theta1x) Ry(theta1y), eq. 3)."""
        w, c = self.w, self.case
        s, co = math.sin(w * t), math.cos(w * t)
        tx, ty = c.pitch_amp * s, c.roll_amp * s
        wx, wy = c.pitch_amp * w * co, c.roll_amp * w * co
        ax, ay = -c.pitch_amp * w * w * s, -c.roll_amp * w * w * s
        rx, ry = _rx(tx), _ry(ty)
        drx, dry = _drx(tx), _dry(ty)
        # R01 = Rx Ry; derivatives by the product rule, d2R/dth2 = -R on the rotating block.
        d2rx = -rx.copy()
        d2rx[0, 0] = 0.0
        d2ry = -ry.copy()
        d2ry[1, 1] = 0.0
        r01 = rx @ ry
        r01_d = wx * drx @ ry + wy * rx @ dry
        r01_dd = (wx * wx * d2rx + ax * drx) @ ry + 2.0 * wx * wy * drx @ dry \
            + rx @ (wy * wy * d2ry + ay * dry)
        return r01.T, r01_d.T, r01_dd.T

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        c = self.case
        A, Ad, Add = self.ship(t)
        X = self.ship_points @ A.T  # (4, 3) inertial positions of D, F, N, S
        Xd = self.ship_points @ Ad.T
        Dacc = Add @ self.ship_points[0]
        psi_i, psi_o, wi, wo = y
        ci, si, co, so = math.cos(psi_i), math.sin(psi_i), math.cos(psi_o), math.sin(psi_o)
        u = np.array([co * si, -so, -co * ci])
        P = X[0] + c.L * u
        V = Xd[0] + c.L * np.array([co * ci * wi - so * si * wo, -co * wo,
                                    co * si * wi + so * ci * wo])
        d = X[1:] - P
        Lk = np.sqrt(np.sum(d * d, axis=1))
        n = d / Lk[:, None]
        Ldot = np.sum(n * (Xd[1:] - V), axis=1)
        T = c.F_s + np.clip(c.c_damp * Ldot, -c.delta, c.delta)
        T = np.maximum(T, 0.0)
        f = T @ n
        a = f / c.m - Dacc - np.array([0.0, 0.0, c.g])
        e_i = np.array([ci, 0.0, si])
        e_o = np.array([-so * si, -co, so * ci])
        return np.array([
            wi,
            wo,
            e_i @ a / (c.L * co) + 2.0 * math.tan(psi_o) * wo * wi,
            e_o @ a / c.L - so * co * wi * wi,
        ])

    def crane_swing_deg(self, t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Crane-frame swing psi_i, psi_o [deg] at times t for states y (4, n), vectorised."""
        c = self.case
        psi_i, psi_o = y[0], y[1]
        co = np.cos(psi_o)
        r = c.L * np.stack([co * np.sin(psi_i), -np.sin(psi_o), -co * np.cos(psi_i)])
        s = np.sin(self.w * t)
        tx, ty = c.pitch_amp * s, c.roll_amp * s
        # r1 = R01 r = Rx(tx) Ry(ty) r (ship frame), then r2 = Rz(theta2z) r1 (crane frame).
        cy, sy, cx, sx = np.cos(ty), np.sin(ty), np.cos(tx), np.sin(tx)
        a = cy * r[0] - sy * r[2]
        b = r[1]
        z = sy * r[0] + cy * r[2]
        r1 = np.stack([a, cx * b + sx * z, -sx * b + cx * z])
        r2 = _rz(c.slew) @ r1
        psi_o_c = -np.arcsin(np.clip(r2[1] / c.L, -1.0, 1.0))
        psi_i_c = np.arctan2(r2[0], -r2[2])
        return np.degrees(psi_i_c), np.degrees(psi_o_c)


def simulate(case: Case, t_end: float = 30.0, dt_out: float = 0.01, method: str = "RK45",
             rtol: float = 1e-6, atol: float | None = None):
    """Integrate from the plumb payload moving with the jib tip; returns (t, psi_i, psi_o, nfev).

    Crane-frame swing angles in degrees. ``atol`` defaults to ``rtol * 1e-3`` (the angles are
    ~0.1 rad, the rates ~0.1 rad/s).
    """
    model = ScipyModel(case)
    n = round(t_end / dt_out)
    t_eval = np.arange(n + 1) * dt_out
    sol = solve_ivp(model.rhs, (0.0, t_eval[-1]), np.zeros(4), method=method, t_eval=t_eval,
                    rtol=rtol, atol=rtol * 1e-3 if atol is None else atol)
    if not sol.success:
        raise RuntimeError(sol.message)
    psi_i, psi_o = model.crane_swing_deg(sol.t, sol.y)
    return sol.t, psi_i, psi_o, sol.nfev
