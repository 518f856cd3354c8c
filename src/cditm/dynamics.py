"""Equations of motion of the constrained pendulum on a moving base (eqs. 13-21).

The state is the *inertial* swing (model.md sections 3-4):
``y = [psi_i, psi_o, psi_i', psi_o', law states...]`` [rad, rad/s], the payload at
``P = D + L_PD u(psi)`` with ``u = [cos psi_o sin psi_i, -sin psi_o, -cos psi_o cos psi_i]``
(eq. 13). Newton's law ``m a_P = F1 + F2 + F3 + F_R - G`` (eq. 19) projected on the two
tangent directions of the sphere about D gives (model.md section 4, which agrees with eq. 21 and
corrects eq. 20)::

    a = (f - m D'') / m - g z0
    psi_i'' = e_i . a / (L cos psi_o) + 2 tan(psi_o) psi_o' psi_i'
    psi_o'' = e_o . a / L - sin(psi_o) cos(psi_o) psi_i'^2

with ``e_i = [cos psi_i, 0, sin psi_i]``, ``e_o = [-sin psi_o sin psi_i, -cos psi_o,
sin psi_o cos psi_i]``. The hoist tension is the radial balance,
``F_R = m u . a + m L (cos^2 psi_o psi_i'^2 + psi_o'^2)``.

The right-hand side is compiled with numba and allocation-free; the base motion (jib tip and
anchors) comes precomputed, one row per time (:mod:`cditm.kinematics`). Tension laws are
selected by an integer code (:mod:`cditm.laws`); the tension of a tagline is the law's demand
clamped at zero, since a tagline cannot push.

Winch-driven laws (:mod:`cditm.winch`, eqs. 22-23) carry their own states after the pendulum's,
``y[4:7] = q_1..q_3`` (winch angles, hauling in positive) [rad] and ``y[7:10]`` their speeds
[rad/s]; :func:`law_state_derivatives` writes their derivatives. The ideal laws skip it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Parameter vector layout (see cditm.laws.pack_parameters).
P_L, P_M, P_G = 0, 1, 2
P_FS = 3  # F1s..F3s [N]
P_DELTA = 6  # delta1..delta3 [N]
P_C = 9  # damping gain [N s/m]
P_LAW = 10  # first law-specific parameter
N_BASE_PARAMS = 10

# Law codes (kernel branches). Codes >= LAW_WINCH_DEADBAND have winch states.
LAW_NONE, LAW_CONSTANT, LAW_DAMPING = 0, 1, 2
LAW_WINCH_DEADBAND, LAW_WINCH_TRACKING = 3, 4

# Winch parameters, after the base ones (cditm.winch.WinchLaw.law_parameters).
W_R = P_LAW  # drum radius r [m]
W_J = P_LAW + 1  # winch inertia J [kg m^2]
W_C = P_LAW + 2  # winch viscous friction c [N m s/rad]
W_K = P_LAW + 3  # tagline stiffness k [N/m]
W_SPEED_BW = P_LAW + 4  # speed-loop bandwidth [rad/s]
W_TENSION_BW = P_LAW + 5  # tension-loop bandwidth [rad/s]
W_VMAX = P_LAW + 6  # line-speed limit [m/s]
W_TAUMAX = P_LAW + 7  # torque limit [N m]
W_LS = P_LAW + 8  # static tagline lengths L_ks [m] (3)
W_ES = P_LAW + 11  # static pre-stretch F_ks / k [m] (3; eq. 23's Delta L_is)
N_WINCH_PARAMS = 14
Y_Q = 4  # first winch angle in the state
Y_W = 7  # first winch speed in the state

# Observation vector layout, written by `rhs` for every evaluation.
OBS_T = 0  # applied tensions T1..T3 [N]
OBS_DEMAND = 3  # law demand before clamping at zero [N]
OBS_HOIST = 6  # hoist tension [N]
OBS_LENGTH = 7  # tagline lengths L_PF, L_PN, L_PS [m]
OBS_LDOT = 10  # their rates [m/s]
N_RHS_OBS = 13  # written by `rhs`; the rest by `observe`
OBS_P = 13  # payload position, inertial [m]
OBS_PSI_CRANE = 16  # crane-frame swing psi_i, psi_o [rad] (eq. 1)
OBS_SHIP_ANGLES = 18  # ship pitch, roll, yaw [rad]
OBS_ORIGIN = 21  # ship origin O1 [m]
OBS_LAW = 24  # law observations, written by `rhs` for winch laws only (zero otherwise):
OBS_STRETCH = 24  # tagline stretch, eq. 23's bracket [m] (negative: slack)
OBS_TAU = 27  # winch torque tau_k [N m] (eq. 22)
OBS_TREF = 30  # tension the controller drives toward [N]
N_OBS = 33


STATUS_OK, STATUS_NONFINITE, STATUS_PSI_O_LIMIT = 0, 1, 2


@njit(cache=True, nogil=True)
def law_tension(code, k, p, length, ldot, y):  # pragma: no cover - compiled
    """Tension demanded of tagline ``k`` [N] by law ``code`` (eq. 24, model.md section 5)."""
    if code == LAW_CONSTANT:
        return p[P_FS + k]
    if code == LAW_DAMPING:
        delta = p[P_DELTA + k]
        return p[P_FS + k] + min(max(p[P_C] * ldot, -delta), delta)
    return 0.0


@njit(cache=True, nogil=True)
def winch_tension(k, p, length, y):  # pragma: no cover - compiled
    """Tension of winch-driven tagline ``k`` before clamping at zero [N] (eq. 23).

    ``k (r q + Delta L_d + Delta L_s)`` with ``Delta L_d = L - L_s``; negative means slack.
    """
    return p[W_K] * (p[W_R] * y[Y_Q + k] + (length - p[W_LS + k]) + p[W_ES + k])


@njit(cache=True, nogil=True)
def law_state_derivatives(code, p, y, dy, obs):  # pragma: no cover - compiled
    """Winch dynamics (eq. 22) and controllers, from the tensions already in ``obs``.

    ``J q'' + c q' + r |F| = tau``. The torque comes from a load-compensated speed loop
    (a proportional valve on a hydraulic motor): ``tau = r |F| + c q' + J w_b (q'_cmd - q')``,
    clipped to +-tau_max, so the winch follows its speed command with time constant 1/w_b
    until the torque saturates. The speed command, clipped to the line-speed limit, is
    ``r q'_cmd = -(dL/dt + (w_T / k) e)`` with ``e`` the tension error: it follows the
    payload (dL/dt feed-forward) and removes the error at the tension-loop bandwidth w_T.

    * dead band (rig, Section V): ``e`` is the excursion beyond the eq. 24 band
      ``[F_s - delta, F_s + delta]``; inside the band the valve is closed (``q'_cmd = 0``).
    * tracking: ``e = |F| - F_ref`` with ``F_ref = F_s + clip(c_damp dL/dt, -delta, delta)``,
      the eq. 24 damping command.
    """
    if code < LAW_WINCH_DEADBAND:
        return
    r = p[W_R]
    inertia = p[W_J]
    fric = p[W_C]
    gain = p[W_TENSION_BW] / p[W_K]
    w_lim = p[W_VMAX] / r
    tau_lim = p[W_TAUMAX]
    for k in range(3):
        tension = obs[OBS_T + k]
        ldot = obs[OBS_LDOT + k]
        w = y[Y_W + k]
        fs = p[P_FS + k]
        delta = p[P_DELTA + k]
        if code == LAW_WINCH_TRACKING:
            ref = fs + min(max(p[P_C] * ldot, -delta), delta)
            w_cmd = -(ldot + gain * (tension - ref)) / r
        else:
            lo = fs - delta
            hi = fs + delta
            if tension > hi:
                ref = hi
                w_cmd = -(ldot + gain * (tension - hi)) / r
            elif tension < lo:
                ref = lo
                w_cmd = -(ldot + gain * (tension - lo)) / r
            else:
                ref = tension
                w_cmd = 0.0
        w_cmd = min(max(w_cmd, -w_lim), w_lim)
        tau = r * tension + fric * w + inertia * p[W_SPEED_BW] * (w_cmd - w)
        tau = min(max(tau, -tau_lim), tau_lim)
        dy[Y_Q + k] = w
        dy[Y_W + k] = (tau - fric * w - r * tension) / inertia
        obs[OBS_STRETCH + k] = obs[OBS_DEMAND + k] / p[W_K]
        obs[OBS_TAU + k] = tau
        obs[OBS_TREF + k] = ref


@njit(cache=True, nogil=True)
def rhs(y, base, row, p, code, dy, obs):  # pragma: no cover - compiled
    """Write ``dy/dt`` of state ``y`` (law states included) and the observations ``obs``.

    :func:`rhs_core`, then for a law with states :func:`law_state_derivatives`.
    """
    rhs_core(y, base, row, p, code, dy, obs)
    if code >= LAW_WINCH_DEADBAND:
        law_state_derivatives(code, p, y, dy, obs)


@njit(cache=True, nogil=True)
def rhs_core(y, base, row, p, code, dy, obs):  # pragma: no cover - compiled
    """Write ``dy/dt`` of the pendulum states and the observations ``obs`` at base row ``row``.

    Complete for the ideal laws (no states of their own); the compiled RK4 loop of those laws
    calls it directly, which keeps the law-state hook out of their hot loop.

    Parameters
    ----------
    y : ndarray
        State (inertial swing [rad], rates [rad/s], law states).
    base : ndarray, shape (n, 42)
        Packed base motion (:data:`cditm.kinematics.BASE_WIDTH` layout), inertial frame.
    row : int
        Row of ``base`` at the evaluation time.
    p : ndarray
        Parameter vector (:func:`cditm.laws.pack_parameters`).
    code : int
        Tension-law code.
    dy, obs : ndarray
        Outputs: state derivative, and the first :data:`N_RHS_OBS` observations.
    """
    length = p[P_L]
    mass = p[P_M]
    grav = p[P_G]
    psi_i, psi_o, wi, wo = y[0], y[1], y[2], y[3]
    ci, si = math.cos(psi_i), math.sin(psi_i)
    co, so = math.cos(psi_o), math.sin(psi_o)
    ux, uy, uz = co * si, -so, -co * ci
    px = base[row, 0] + length * ux
    py = base[row, 1] + length * uy
    pz = base[row, 2] + length * uz
    # P' = D' + L (du/dpsi_i psi_i' + du/dpsi_o psi_o')
    vx = base[row, 3] + length * (co * ci * wi - so * si * wo)
    vy = base[row, 4] - length * co * wo
    vz = base[row, 5] + length * (co * si * wi + so * ci * wo)
    fx = 0.0
    fy = 0.0
    fz = 0.0
    for k in range(3):
        dx = base[row, 9 + 3 * k] - px
        dyy = base[row, 10 + 3 * k] - py
        dz = base[row, 11 + 3 * k] - pz
        lk = math.sqrt(dx * dx + dyy * dyy + dz * dz)
        nx, ny, nz = dx / lk, dyy / lk, dz / lk  # eq. 17 direction cosines
        ldot = (
            nx * (base[row, 18 + 3 * k] - vx)
            + ny * (base[row, 19 + 3 * k] - vy)
            + nz * (base[row, 20 + 3 * k] - vz)
        )
        if code >= LAW_WINCH_DEADBAND:
            demand = winch_tension(k, p, lk, y)
        else:
            demand = law_tension(code, k, p, lk, ldot, y)
        tension = demand if demand > 0.0 else 0.0
        fx += tension * nx
        fy += tension * ny
        fz += tension * nz
        obs[OBS_T + k] = tension
        obs[OBS_DEMAND + k] = demand
        obs[OBS_LENGTH + k] = lk
        obs[OBS_LDOT + k] = ldot
    ax = fx / mass - base[row, 6]
    ay = fy / mass - base[row, 7]
    az = fz / mass - base[row, 8] - grav
    a_i = ci * ax + si * az
    a_o = -so * si * ax - co * ay + so * ci * az
    dy[0] = wi
    dy[1] = wo
    dy[2] = a_i / (length * co) + 2.0 * (so / co) * wo * wi
    dy[3] = a_o / length - so * co * wi * wi
    obs[OBS_HOIST] = mass * (ux * ax + uy * ay + uz * az) + mass * length * (
        co * co * wi * wi + wo * wo
    )


@njit(cache=True, nogil=True)
def observe(states, base, rows, p, code, obs_out):  # pragma: no cover - compiled
    """All :data:`N_OBS` observations of ``states`` at base ``rows``.

    Tensions, hoist tension and tagline lengths (from :func:`rhs`), the payload position, the
    crane-frame swing ``r2 = R02 (P - D)`` inverted as in eq. 1, and the ship motion.
    """
    dy = np.empty(states.shape[1])
    obs = np.zeros(N_OBS)
    length = p[P_L]
    for j in range(states.shape[0]):
        row = rows[j]
        rhs(states[j], base, row, p, code, dy, obs)
        for q in range(N_RHS_OBS):
            obs_out[j, q] = obs[q]
        for q in range(OBS_LAW, N_OBS):
            obs_out[j, q] = obs[q]
        psi_i, psi_o = states[j, 0], states[j, 1]
        co = math.cos(psi_o)
        r0 = length * co * math.sin(psi_i)
        r1 = -length * math.sin(psi_o)
        r2 = -length * co * math.cos(psi_i)
        for i in range(3):
            obs_out[j, OBS_P + i] = base[row, i] + (r0 if i == 0 else (r1 if i == 1 else r2))
        c0 = base[row, 27] * r0 + base[row, 28] * r1 + base[row, 29] * r2
        c1 = base[row, 30] * r0 + base[row, 31] * r1 + base[row, 32] * r2
        c2 = base[row, 33] * r0 + base[row, 34] * r1 + base[row, 35] * r2
        obs_out[j, OBS_PSI_CRANE] = math.atan2(c0, -c2)
        obs_out[j, OBS_PSI_CRANE + 1] = -math.asin(min(1.0, max(-1.0, c1 / length)))
        for i in range(3):
            obs_out[j, OBS_SHIP_ANGLES + i] = base[row, 36 + i]
            obs_out[j, OBS_ORIGIN + i] = base[row, 39 + i]


def new_observation_buffer(n: int) -> np.ndarray:
    """Empty array for ``n`` rows of observations."""
    return np.empty((n, N_OBS))
