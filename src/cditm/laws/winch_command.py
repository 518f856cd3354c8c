"""A winch that tracks any law's tension command: the ``*-winch`` variants of the active laws.

The rope and winch are those of :mod:`cditm.laws.winch` (eqs. 22-23, the same parameters and
load-compensated speed loop), and the controller is ``winch-tracking``'s, with the reference
``F_ref`` given by the law's compiled ``command(k, y, lines, lp, length, ldot)`` instead of
eq. 24's: ``r q'_cmd = -(dL/dt + (w_T / k) (|F| - F_ref))`` within the line-speed and torque
limits. A command below zero is tracked as zero (the rope cannot push).

Layouts: states ``[swing (4), q (n), q' (n), the law's own states...]``; kernel parameters
``[WINCH_PARAMS (8), c_damp, the law's own parameters...]`` (:data:`LP_LAW`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from cditm.core.layout import N_SWING_STATES, O_DEMAND, O_LDOT, O_LENGTH, O_LINE_W, O_LINES, O_T
from cditm.core.pendulum import clip
from cditm.laws.winch import LP_C as LP_FRICTION
from cditm.laws.winch import (
    LP_J,
    LP_K,
    LP_R,
    LP_SPEED_BW,
    LP_TAUMAX,
    LP_TENSION_BW,
    LP_VMAX,
    S_STRETCH,
    S_TAU,
    S_TREF,
    WINCH_PARAMS,
    WinchTracking,
)
from cditm.statics import Statics

LP_LAW = len(WINCH_PARAMS) + 1  # first parameter of the law's own block


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def track_command(command, y, lines, lp, obs, dy, n_lines):  # pragma: no cover - compiled
    """Eq. 22 under the tracking speed loop with the reference from ``command``."""
    r = lp[LP_R]
    inertia = lp[LP_J]
    fric = lp[LP_FRICTION]
    gain = lp[LP_TENSION_BW] / lp[LP_K]
    w_lim = lp[LP_VMAX] / r
    tau_lim = lp[LP_TAUMAX]
    for k in range(n_lines):
        o = O_LINES + O_LINE_W * k
        t = obs[o + O_T]
        ldot = obs[o + O_LDOT]
        ref = command(k, y, lines, lp, obs[o + O_LENGTH], ldot)
        if ref.real < 0.0:
            ref = 0.0 * ref
        w = y[N_SWING_STATES + n_lines + k]
        w_cmd = clip(-(ldot + gain * (t - ref)) / r, -w_lim, w_lim)
        tau = clip(r * t + fric * w + inertia * lp[LP_SPEED_BW] * (w_cmd - w), -tau_lim, tau_lim)
        dy[N_SWING_STATES + k] = w
        dy[N_SWING_STATES + n_lines + k] = (tau - fric * w - r * t) / inertia
        obs[o + S_STRETCH] = obs[o + O_DEMAND] / lp[LP_K]
        obs[o + S_TAU] = tau
        obs[o + S_TREF] = ref


@dataclass(frozen=True)
class CommandWinch(WinchTracking):
    """Base of the ``*-winch`` laws: the winch of ``winch-tracking`` following a law's command.

    Subclasses set ``kernel``/``rhs`` (their compiled loops) and :meth:`_ideal`, the ideal
    law whose command the winch follows: its states come after the winch's, its parameter
    block after the winch's parameters.
    """

    control = "command"

    def _ideal(self) -> Any:
        """The ideal-actuator law of the same frame and parameters."""
        raise NotImplementedError

    def law_states(self, n_lines: int) -> int:
        return self._ideal().n_states(n_lines)

    def law_block(self, statics: Statics | None) -> np.ndarray:
        n = statics.n_lines if statics is not None else 0
        return self._ideal().block(statics, N_SWING_STATES + 2 * n)

    def law_state_names(self, names: tuple[str, ...]) -> list[tuple[str, str]]:
        return self._ideal().state_names(names)

    def n_states(self, n_lines: int) -> int:
        return 2 * n_lines + self.law_states(n_lines)

    def state_names(self, names: tuple[str, ...]) -> list[tuple[str, str]]:
        return ([(f"q_{n}", "rad") for n in names] + [(f"dq_{n}", "rad/s") for n in names]
                + self.law_state_names(names))

    def law_parameters(self, statics: Statics | None) -> np.ndarray:
        c = self.config
        return np.array([*(getattr(c, n) for n in WINCH_PARAMS), c.c_damp,
                         *self.law_block(statics)], dtype=float)

    def initial_states(self, statics: Statics | None, lengths0: np.ndarray) -> np.ndarray:
        n = lengths0.size
        out = np.zeros(self.n_states(n))
        out[:2 * n] = super().initial_states(statics, lengths0)[:2 * n]
        return out

    def law_rates(self) -> list[float]:
        """The law's own fastest rates [1/s] (for the RK4 step)."""
        return []

    def fastest_rate(self, n_lines: int) -> float:
        return max([super().fastest_rate(n_lines), *self.law_rates()])

    def describe(self) -> dict[str, Any]:
        out = super().describe()
        out["control"] = "tracks the law's tension command"
        return {**out, **self._ideal().describe(), "law": self.name}
