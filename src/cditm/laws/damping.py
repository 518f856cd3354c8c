"""Law ``damping``: eq. 24 in its ideal form, the paper's damping-based tension band.

``|F_k| = F_ks + clip(c dL_k/dt, -delta_k, delta_k)`` with ``c`` = ``c_damp`` [N s/m] and
``dL_k/dt`` the tagline's length rate at its attachment point: inside the band the tension
always takes energy out of the swing; a large ``c`` approaches ``F_ks + delta_k sign(dL_k/dt)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from cditm.core.layout import L_DELTA, L_FS
from cditm.core.pendulum import clip, evaluate, no_outputs, no_states
from cditm.core.rk4 import chunk_body
from cditm.laws.base import TensionLaw
from cditm.statics import Statics

LP_C = 0  # damping gain c_damp [N s/m]


@njit(cache=True, nogil=True, error_model="numpy")
def tension(k, y, lines, lp, length, ldot):  # pragma: no cover - compiled
    """Eq. 24, ideal form [N]."""
    delta = lines[k, L_DELTA]
    return lines[k, L_FS] + clip(lp[LP_C] * ldot, -delta, delta)


@njit(cache=True, nogil=True, error_model="numpy")
def rhs(y, base, row, model, lines, lp, dy, obs):  # pragma: no cover - compiled
    """One evaluation of this law's right-hand side (:func:`cditm.core.pendulum.evaluate`)."""
    evaluate(tension, no_states, y, base, row, model, lines, lp, dy, obs)


@njit(cache=True, nogil=True, error_model="numpy")
def chunk(y, base, h, k0, n_steps, stride, final, j_base, model, lines, lp, out,
          dy_last, motion):  # pragma: no cover - compiled
    """RK4 chunk loop of this law (:func:`cditm.core.rk4.chunk_body`)."""
    return chunk_body(tension, no_states, no_outputs, y, base, h, k0, n_steps, stride, final,
                      j_base, model, lines, lp, out, dy_last, motion)


@dataclass(frozen=True)
class DampingTension(TensionLaw):
    """Eq. 24, ideal form: ``F_ks + clip(c dL_k/dt, -delta_k, delta_k)``, gain ``c_damp``."""

    name = "damping"
    description = "eq. 24: F_s + clip(c_damp dL/dt, -delta, delta), the damping-based band"
    parameters = ("c_damp",)
    kernel = staticmethod(chunk)
    rhs = staticmethod(rhs)

    def law_parameters(self, statics: Statics | None) -> np.ndarray:
        return np.array([self.config.c_damp])

    def max_step(self, statics: Statics | None, n_lines: int) -> float | None:
        """``m_P / c_damp``: the linear regime of the band, ``dt c / m <= 1``, stays inside
        RK4's stability region (the band's linear part is a damper of rate ``c / m``)."""
        c = self.config.c_damp
        return self.config.m_P / c if c > 0.0 and n_lines else None

    def step_limit_reason(self) -> str:
        return (f"c_damp={self.config.c_damp:g} N s/m on m_P={self.config.m_P:g} kg "
                f"(RK4 needs dt <= m_P / c_damp)")
