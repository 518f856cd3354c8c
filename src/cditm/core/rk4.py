"""Classical fixed-step Runge-Kutta (RK4) loop, compiled and specialised per tension law.

:func:`chunk_body` is inlined into one module-level wrapper per law (in the law's module), which
numba caches on disk: no closures, so a new process loads every loop from the cache and the
cache does not grow. The base motion comes precomputed for the chunk on the half-step grid: rows
``2i, 2i + 1, 2i + 2`` hold it at the start, middle and end of step i.

Samples are written from the first evaluation (k1) of every step that starts on a sample time,
so the observations cost nothing extra; the sample at the end of the run comes from one more
evaluation when ``final`` is set.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from cditm.core.layout import (
    M_N,
    M_PSI_I_LIMIT,
    M_PSI_O_LIMIT,
    O_LINE_W,
    O_LINES,
    STATUS_NONFINITE,
    STATUS_OK,
    STATUS_PSI_I_LIMIT,
    STATUS_PSI_O_LIMIT,
)
from cditm.core.pendulum import evaluate, write_sample


@njit(cache=True, nogil=True, inline="always")
def chunk_body(tension, derivatives, outputs, y, base, h, k0, n_steps, stride, final, j_base,
               model, lines, lp, out, dy_last):  # pragma: no cover - compiled
    """Advance ``y`` in place by ``n_steps`` RK4 steps of ``h`` [s], from global step ``k0``.

    Every global step index ``k`` with ``k % stride == 0`` writes sample ``k // stride - j_base``
    of ``out``; with ``final`` the state after the last step is evaluated once more (its
    derivative into ``dy_last``) and written as the sample ``(k0 + n_steps) // stride - j_base``.
    Returns ``(status, steps_done)``: status 0, or why the run stopped (non-finite value, swing
    beyond the limits of the model vector).
    """
    n = y.size
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    tmp = np.empty(n)
    obs = np.zeros(O_LINES + O_LINE_W * int(model[M_N]))
    half = 0.5 * h
    sixth = h / 6.0
    psi_o_limit = model[M_PSI_O_LIMIT]
    psi_i_limit = model[M_PSI_I_LIMIT]
    for i in range(n_steps):
        r = 2 * i
        evaluate(tension, derivatives, y, base, r, model, lines, lp, k1, obs)
        k = k0 + i
        if k % stride == 0:
            if not write_sample(outputs, y, base, r, model, lines, lp, obs, out,
                                k // stride - j_base):
                return STATUS_NONFINITE, i
        for q in range(n):
            tmp[q] = y[q] + half * k1[q]
        evaluate(tension, derivatives, tmp, base, r + 1, model, lines, lp, k2, obs)
        for q in range(n):
            tmp[q] = y[q] + half * k2[q]
        evaluate(tension, derivatives, tmp, base, r + 1, model, lines, lp, k3, obs)
        for q in range(n):
            tmp[q] = y[q] + h * k3[q]
        evaluate(tension, derivatives, tmp, base, r + 2, model, lines, lp, k4, obs)
        finite = True
        for q in range(n):
            y[q] += sixth * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q])
            if not math.isfinite(y[q]):
                finite = False
        if not finite:
            return STATUS_NONFINITE, i + 1
        if abs(y[1]) > psi_o_limit:
            return STATUS_PSI_O_LIMIT, i + 1
        if abs(y[0]) > psi_i_limit:
            return STATUS_PSI_I_LIMIT, i + 1
    if final:
        evaluate(tension, derivatives, y, base, 2 * n_steps, model, lines, lp, dy_last, obs)
        if not write_sample(outputs, y, base, 2 * n_steps, model, lines, lp, obs, out,
                            (k0 + n_steps) // stride - j_base):
            return STATUS_NONFINITE, n_steps
    return STATUS_OK, n_steps
