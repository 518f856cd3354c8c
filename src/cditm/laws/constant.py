"""Law ``constant``: every tagline holds its static pre-tension, ``|F_k| = F_ks``."""

from __future__ import annotations

from dataclasses import dataclass

from numba import njit

from cditm.core.layout import L_FS
from cditm.core.pendulum import evaluate, no_outputs, no_states
from cditm.core.rk4 import chunk_body
from cditm.laws.base import TensionLaw


@njit(cache=True, nogil=True, error_model="numpy")
def tension(k, y, lines, lp, length, ldot):  # pragma: no cover - compiled
    """The pre-tension F_ks [N] (eq. 24 with a zero band)."""
    return lines[k, L_FS]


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
class ConstantTension(TensionLaw):
    """Each tagline holds its pre-tension F_ks [N]."""

    name = "constant"
    description = "every tagline holds its static pre-tension F_s"
    kernel = staticmethod(chunk)
    rhs = staticmethod(rhs)
