"""Law ``none``: no CDITM fitted; the taglines are absent (a free spherical pendulum)."""

from __future__ import annotations

from dataclasses import dataclass

from numba import njit

from cditm.core.pendulum import evaluate, no_outputs, no_states
from cditm.core.rk4 import chunk_body
from cditm.laws.base import TensionLaw


@njit(cache=True, nogil=True, error_model="numpy")
def tension(k, y, lines, lp, length, ldot):  # pragma: no cover - compiled
    """No tagline pulls."""
    return 0.0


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
class NoTaglines(TensionLaw):
    """No CDITM: the taglines are absent (their lengths are still reported)."""

    name = "none"
    description = "no CDITM: a free spherical pendulum on the moving jib tip"
    uses_taglines = False
    kernel = staticmethod(chunk)
    rhs = staticmethod(rhs)
