"""Active velocity feedback on the payload's swing rate, saturated to the tension band.

Each tagline pulls ``|F_k| = F_ks + clip(-c_v n_k . v, -delta_k, delta_k)``: the band of
eq. 24 around the pre-tension, the gain ``c_v`` = ``vf_gain`` [N s/m] on the payload's swing
velocity ``v`` as a sensor measures it, resolved along the tagline's direction ``n_k`` (from
its attachment point toward its anchor). The force change ``-c_v sum_k n_k n_k^T v`` is a
damper (positive semi-definite): it takes energy out of the measured motion. The sensor is a
first-order filter of bandwidth ``sensor_bw`` [rad/s] (its states are the law's):

``velocity-crane`` (jib encoder)
    ``v`` is the payload's velocity relative to the crane, from the crane-frame swing (eq. 1)
    that an encoder on the jib measures. Resolved along a tagline it is exactly ``-dL_k/dt``
    (its anchor is fixed on the crane, and the crane's rotation moves P and A_k alike along
    ``n_k``: ``n_k . (w x (P - A_k)) = 0``), so the command is ``F_ks + clip(c_v s_k, ...)``
    with ``s_k`` the filtered length rate: eq. 24 with the sensor's lag.
``velocity-inertial`` (IMU on the hook)
    ``v = arm_k (psi_i' du/dpsi_i + psi_o' du/dpsi_o)``, from the inertial swing rates (eq. 13)
    that a gyro on the hook measures, resolved along the taglines' directions at rest (the
    allocation ``a_k = n_k0 . du/dpsi_i``, ``b_k = n_k0 . du/dpsi_o``, fixed when the law is
    made). It damps the swing against the true vertical (a "skyhook"), not against the crane.

Each has a ``-winch`` variant: the winch of ``winch-tracking`` following this command
(:mod:`cditm.laws.winch_command`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from cditm.core.layout import (
    L_ARM,
    L_DELTA,
    L_FS,
    N_SWING_STATES,
    O_LDOT,
    O_LINE_W,
    O_LINES,
    Y_DPSI_I,
    Y_DPSI_O,
)
from cditm.core.pendulum import clip, evaluate, no_outputs
from cditm.core.rk4 import chunk_body
from cditm.laws.base import TensionLaw
from cditm.laws.winch import outputs as winch_outputs
from cditm.laws.winch import tension as _rope
from cditm.laws.winch_command import LP_LAW, CommandWinch, track_command
from cditm.statics import Statics

VF_PARAMS = ("vf_gain", "sensor_bw")
# the law's parameter block (from offset p0): first state index of the sensor, gain, bandwidth,
# then (inertial) the allocation a_k, b_k of each tagline
B_S0, B_GAIN, B_BW, B_ALLOC = 0, 1, 2, 3


# ---------------------------------------------------------------- compiled pieces, any offset
@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _crane_command(p0, k, y, lines, lp):  # pragma: no cover - compiled
    s = y[int(lp[p0 + B_S0]) + k]  # filtered dL_k/dt [m/s]
    delta = lines[k, L_DELTA]
    return lines[k, L_FS] + clip(lp[p0 + B_GAIN] * s, -delta, delta)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _crane_sensor(p0, y, lp, obs, dy, n_lines):  # pragma: no cover - compiled
    s0 = int(lp[p0 + B_S0])
    bw = lp[p0 + B_BW]
    for k in range(n_lines):
        dy[s0 + k] = bw * (obs[O_LINES + O_LINE_W * k + O_LDOT] - y[s0 + k])


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _inertial_command(p0, k, y, lines, lp):  # pragma: no cover - compiled
    s0 = int(lp[p0 + B_S0])
    a = lp[p0 + B_ALLOC + 2 * k]
    b = lp[p0 + B_ALLOC + 2 * k + 1]
    v = lines[k, L_ARM] * (a * y[s0] + b * y[s0 + 1])  # n_k . v [m/s]
    delta = lines[k, L_DELTA]
    return lines[k, L_FS] + clip(-lp[p0 + B_GAIN] * v, -delta, delta)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _inertial_sensor(p0, y, lp, obs, dy, n_lines):  # pragma: no cover - compiled
    s0 = int(lp[p0 + B_S0])
    bw = lp[p0 + B_BW]
    dy[s0] = bw * (y[Y_DPSI_I] - y[s0])
    dy[s0 + 1] = bw * (y[Y_DPSI_O] - y[s0 + 1])


# ---------------------------------------------------------------- ideal actuator (p0 = 0)
@njit(cache=True, nogil=True, error_model="numpy")
def crane_tension(k, y, lines, lp, length, ldot):  # pragma: no cover - compiled
    return _crane_command(0, k, y, lines, lp)


@njit(cache=True, nogil=True, error_model="numpy")
def crane_derivatives(y, lines, lp, obs, dy, n_lines):  # pragma: no cover - compiled
    _crane_sensor(0, y, lp, obs, dy, n_lines)


@njit(cache=True, nogil=True, error_model="numpy")
def inertial_tension(k, y, lines, lp, length, ldot):  # pragma: no cover - compiled
    return _inertial_command(0, k, y, lines, lp)


@njit(cache=True, nogil=True, error_model="numpy")
def inertial_derivatives(y, lines, lp, obs, dy, n_lines):  # pragma: no cover - compiled
    _inertial_sensor(0, y, lp, obs, dy, n_lines)


@njit(cache=True, nogil=True, error_model="numpy")
def crane_rhs(y, base, row, model, lines, lp, dy, obs):  # pragma: no cover - compiled
    evaluate(crane_tension, crane_derivatives, y, base, row, model, lines, lp, dy, obs)


@njit(cache=True, nogil=True, error_model="numpy")
def crane_chunk(y, base, h, k0, n_steps, stride, final, j_base, model, lines, lp, out,
                dy_last, motion):  # pragma: no cover - compiled
    return chunk_body(crane_tension, crane_derivatives, no_outputs, y, base, h, k0, n_steps,
                      stride, final, j_base, model, lines, lp, out, dy_last, motion)


@njit(cache=True, nogil=True, error_model="numpy")
def inertial_rhs(y, base, row, model, lines, lp, dy, obs):  # pragma: no cover - compiled
    evaluate(inertial_tension, inertial_derivatives, y, base, row, model, lines, lp, dy, obs)


@njit(cache=True, nogil=True, error_model="numpy")
def inertial_chunk(y, base, h, k0, n_steps, stride, final, j_base, model, lines, lp, out,
                   dy_last, motion):  # pragma: no cover - compiled
    return chunk_body(inertial_tension, inertial_derivatives, no_outputs, y, base, h, k0,
                      n_steps, stride, final, j_base, model, lines, lp, out, dy_last, motion)


# ---------------------------------------------------------------- winch (p0 = LP_LAW)
@njit(cache=True, nogil=True, error_model="numpy")
def _crane_winch_command(k, y, lines, lp, length, ldot):  # pragma: no cover - compiled
    return _crane_command(LP_LAW, k, y, lines, lp)


@njit(cache=True, nogil=True, error_model="numpy")
def _inertial_winch_command(k, y, lines, lp, length, ldot):  # pragma: no cover - compiled
    return _inertial_command(LP_LAW, k, y, lines, lp)


@njit(cache=True, nogil=True, error_model="numpy")
def crane_winch_derivatives(y, lines, lp, obs, dy, n_lines):  # pragma: no cover - compiled
    track_command(_crane_winch_command, y, lines, lp, obs, dy, n_lines)
    _crane_sensor(LP_LAW, y, lp, obs, dy, n_lines)


@njit(cache=True, nogil=True, error_model="numpy")
def inertial_winch_derivatives(y, lines, lp, obs, dy, n_lines):  # pragma: no cover - compiled
    track_command(_inertial_winch_command, y, lines, lp, obs, dy, n_lines)
    _inertial_sensor(LP_LAW, y, lp, obs, dy, n_lines)


@njit(cache=True, nogil=True, error_model="numpy")
def crane_winch_rhs(y, base, row, model, lines, lp, dy, obs):  # pragma: no cover - compiled
    evaluate(_rope, crane_winch_derivatives, y, base, row, model, lines, lp, dy, obs)


@njit(cache=True, nogil=True, error_model="numpy")
def crane_winch_chunk(y, base, h, k0, n_steps, stride, final, j_base, model, lines, lp, out,
                      dy_last, motion):  # pragma: no cover - compiled
    return chunk_body(_rope, crane_winch_derivatives, winch_outputs, y, base, h, k0, n_steps,
                      stride, final, j_base, model, lines, lp, out, dy_last, motion)


@njit(cache=True, nogil=True, error_model="numpy")
def inertial_winch_rhs(y, base, row, model, lines, lp, dy, obs):  # pragma: no cover - compiled
    evaluate(_rope, inertial_winch_derivatives, y, base, row, model, lines, lp, dy, obs)


@njit(cache=True, nogil=True, error_model="numpy")
def inertial_winch_chunk(y, base, h, k0, n_steps, stride, final, j_base, model, lines, lp, out,
                         dy_last, motion):  # pragma: no cover - compiled
    return chunk_body(_rope, inertial_winch_derivatives, winch_outputs, y, base, h, k0,
                      n_steps, stride, final, j_base, model, lines, lp, out, dy_last, motion)


# ---------------------------------------------------------------- the laws
def rest_allocation(config, statics: Statics) -> np.ndarray:
    """``[a_1, b_1, a_2, b_2, ...]``: tagline directions at rest on the swing directions.

    ``a_k = n_k0 . du/dpsi_i``, ``b_k = n_k0 . du/dpsi_o`` at the rest pose, in the inertial
    frame of the level ship (crane frame turned back by the slew); ``n_k0`` from the
    attachment point toward the anchor.
    """
    from cditm.frames import crane_geometry, resolve_mechanism, rot
    from cditm.kinematics import swing_unit_vector

    geo = resolve_mechanism(config)
    crane = crane_geometry(config)
    turn = rot("z", crane.slew).T  # crane -> inertial directions at a level ship
    psi_i, psi_o = statics.rest_pose
    u = swing_unit_vector(psi_i, psi_o)
    du_i = np.array([math.cos(psi_o) * math.cos(psi_i), 0.0, math.cos(psi_o) * math.sin(psi_i)])
    du_o = np.array([-math.sin(psi_o) * math.sin(psi_i), -math.cos(psi_o),
                     math.sin(psi_o) * math.cos(psi_i)])
    out = []
    for k in range(geo.n_lines):
        arm = config.L_PD - geo.attach[k]
        d = turn @ (geo.anchors[k] - crane.D) - arm * u
        n = d / np.linalg.norm(d)
        out += [float(n @ du_i), float(n @ du_o)]
    return np.array(out)


def _vf_step(config, rates: list[float]) -> float | None:
    c = config
    limits = [0.5 / c.sensor_bw] + [0.5 / r for r in rates if r > 0]
    if c.vf_gain > 0:
        limits.append(c.m_P / c.vf_gain)
    return min(limits)


@dataclass(frozen=True)
class VelocityCrane(TensionLaw):
    """Velocity feedback on the crane-frame swing (a jib encoder), within the band."""

    name = "velocity-crane"
    description = ("F_s + clip(vf_gain n.v, -delta, delta), v the payload's velocity relative "
                   "to the crane (jib encoder, filtered): eq. 24 with a sensor lag")
    parameters = VF_PARAMS
    kernel = staticmethod(crane_chunk)
    rhs = staticmethod(crane_rhs)
    frame = "crane"

    def n_states(self, n_lines: int) -> int:
        return n_lines if self.frame == "crane" else 2

    def state_names(self, names: tuple[str, ...]) -> list[tuple[str, str]]:
        if self.frame == "crane":
            return [(f"vf_ldot_{n}", "m/s") for n in names]
        return [("vf_dpsi_i", "rad/s"), ("vf_dpsi_o", "rad/s")]

    def block(self, statics: Statics | None, s0: int) -> np.ndarray:
        c = self.config
        out = [float(s0), c.vf_gain, c.sensor_bw]
        if self.frame == "inertial" and statics is not None:
            out += list(rest_allocation(c, statics))
        return np.array(out)

    def law_parameters(self, statics: Statics | None) -> np.ndarray:
        return self.block(statics, N_SWING_STATES)

    def initial_states(self, statics: Statics | None, lengths0: np.ndarray) -> np.ndarray:
        return np.zeros(self.n_states(lengths0.size))  # the filter starts from zero

    def max_step(self, statics: Statics | None, n_lines: int) -> float | None:
        return _vf_step(self.config, []) if n_lines else None

    def step_limit_reason(self) -> str:
        return "vf_gain on m_P (dt <= m_P / vf_gain) and the sensor bandwidth sensor_bw"

    def describe(self) -> dict[str, object]:
        return {"law": self.name, "frame": self.frame,
                **{n: float(getattr(self.config, n)) for n in VF_PARAMS}}


@dataclass(frozen=True)
class VelocityInertial(VelocityCrane):
    """Velocity feedback on the inertial swing rate (an IMU on the hook), within the band."""

    name = "velocity-inertial"
    description = ("F_s + clip(-vf_gain n0.v, -delta, delta), v from the inertial swing rates "
                   "(IMU on the hook, filtered), resolved along the taglines at rest")
    kernel = staticmethod(inertial_chunk)
    rhs = staticmethod(inertial_rhs)
    frame = "inertial"


@dataclass(frozen=True)
class VelocityCraneWinch(CommandWinch):
    """Winch-driven taglines (eqs. 22-23) tracking ``velocity-crane``'s command."""

    name = "velocity-crane-winch"
    description = "winch-driven taglines (eqs. 22-23) tracking the velocity-crane command"
    parameters = (*CommandWinch.parameters[:-1], *VF_PARAMS)
    kernel = staticmethod(crane_winch_chunk)
    rhs = staticmethod(crane_winch_rhs)
    frame = "crane"

    def _ideal(self) -> VelocityCrane:
        return (VelocityCrane if self.frame == "crane" else VelocityInertial)(self.config)

    def law_rates(self) -> list[float]:
        c = self.config
        return [c.sensor_bw, c.vf_gain / c.m_P]


@dataclass(frozen=True)
class VelocityInertialWinch(VelocityCraneWinch):
    """Winch-driven taglines (eqs. 22-23) tracking ``velocity-inertial``'s command."""

    name = "velocity-inertial-winch"
    description = "winch-driven taglines (eqs. 22-23) tracking the velocity-inertial command"
    kernel = staticmethod(inertial_winch_chunk)
    rhs = staticmethod(inertial_winch_rhs)
    frame = "inertial"
