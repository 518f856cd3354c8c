"""Fixed-step classical Runge-Kutta (RK4), compiled with numba.

The base motion is sampled once per chunk of steps on the half-step grid (the three times an
RK4 step reads), so the compiled loop never calls back into Python and memory stays bounded for
long runs. The step must divide the output interval; the default step is chosen so that the
damping law's linear regime stays well inside RK4's stability region (``dt c_damp / m_P <= 1``),
and for the winch laws so that the fastest rope, winch or loop rate ``w`` has ``dt w <= 0.5``
(:func:`cditm.winch.fastest_rate`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from cditm import dynamics as dyn
from cditm.errors import ConfigError
from cditm.solvers.problem import Problem, Trajectory, stop_message

CHUNK_STEPS = 16384  # steps per precomputed block of base motion
DEFAULT_MAX_DT = 0.01  # [s]


@njit(cache=True, nogil=True)
def _combine(y, k1, k2, k3, k4, sixth):  # pragma: no cover - compiled
    """``y += sixth (k1 + 2 k2 + 2 k3 + k4)``; returns whether ``y`` stays finite."""
    finite = True
    for q in range(y.size):
        y[q] += sixth * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q])
        if not math.isfinite(y[q]):
            finite = False
    return finite


@njit(cache=True, nogil=True)
def _store(y, out, out_row):  # pragma: no cover - compiled
    for q in range(y.size):
        out[out_row, q] = y[q]


def _make_rk4_chunk(rhs):
    """A compiled RK4 chunk loop around the compiled right-hand side ``rhs``.

    Two loops are built, one per right-hand side: the ideal laws' (:func:`dyn.rhs_core`) keeps
    the law-state hook out of its hot loop, which is 1.8x faster than one loop with a branch.
    """

    @njit(cache=True, nogil=True)
    def chunk(y, base, h, n_steps, stride, p, code, out, out_row, psi_o_limit):  # pragma: no cover
        """Advance ``y`` in place by ``n_steps`` RK4 steps of ``h`` [s].

        ``base`` rows 2i, 2i+1, 2i+2 hold the base motion at the start, middle and end of step
        i. Every ``stride`` steps the state is stored in ``out[out_row]`` (row advancing).
        Returns ``(status, steps_done)``.
        """
        n = y.size
        k1 = np.empty(n)
        k2 = np.empty(n)
        k3 = np.empty(n)
        k4 = np.empty(n)
        tmp = np.empty(n)
        obs = np.empty(dyn.N_OBS)
        half = 0.5 * h
        sixth = h / 6.0
        for i in range(n_steps):
            r = 2 * i
            rhs(y, base, r, p, code, k1, obs)
            for q in range(n):
                tmp[q] = y[q] + half * k1[q]
            rhs(tmp, base, r + 1, p, code, k2, obs)
            for q in range(n):
                tmp[q] = y[q] + half * k2[q]
            rhs(tmp, base, r + 1, p, code, k3, obs)
            for q in range(n):
                tmp[q] = y[q] + h * k3[q]
            rhs(tmp, base, r + 2, p, code, k4, obs)
            if not _combine(y, k1, k2, k3, k4, sixth):
                return dyn.STATUS_NONFINITE, i + 1
            if abs(y[1]) > psi_o_limit:
                return dyn.STATUS_PSI_O_LIMIT, i + 1
            if (i + 1) % stride == 0:
                _store(y, out, out_row)
                out_row += 1
        return dyn.STATUS_OK, n_steps

    return chunk


_rk4_chunk = _make_rk4_chunk(dyn.rhs_core)  # ideal laws
_rk4_chunk_states = _make_rk4_chunk(dyn.rhs)  # laws with states of their own


def default_dt(sample_dt: float, params: np.ndarray, code: int) -> float:
    """Largest step <= :data:`DEFAULT_MAX_DT` dividing ``sample_dt`` [s], stable for the law."""
    dt_max = DEFAULT_MAX_DT
    if code == dyn.LAW_DAMPING and params[dyn.P_C] > 0:
        dt_max = min(dt_max, params[dyn.P_M] / params[dyn.P_C])
    elif code >= dyn.LAW_WINCH_DEADBAND:
        from cditm.winch import DEADBAND_MAX_DT, STEP_SAFETY, fastest_rate

        dt_max = min(dt_max, STEP_SAFETY / fastest_rate(params, code))
        if code == dyn.LAW_WINCH_DEADBAND:
            dt_max = min(dt_max, DEADBAND_MAX_DT)
    return sample_dt / math.ceil(sample_dt / dt_max - 1e-9)


def solve_rk4(problem: Problem, dt: float | None = None) -> Trajectory:
    """Integrate ``problem`` with fixed step ``dt`` [s] (default: :func:`default_dt`)."""
    sample_dt = problem.sample_dt
    if dt is None:
        dt = default_dt(sample_dt, problem.params, problem.code)
    if not (math.isfinite(dt) and dt > 0):
        raise ConfigError(f"dt={dt!r} s must be finite and > 0")
    stride = round(sample_dt / dt)
    if stride < 1 or abs(stride * dt - sample_dt) > 1e-9 * sample_dt:
        raise ConfigError(
            f"dt={dt:g} s must divide the output interval sample_dt={sample_dt:g} s "
            f"a whole number of times"
        )
    dt = sample_dt / stride
    n_out = problem.n_samples
    states = np.empty((n_out + 1, problem.y0.size))
    obs = dyn.new_observation_buffer(n_out + 1)
    states[0] = problem.y0
    y = problem.y0.astype(float).copy()
    chunk_out = max(1, CHUNK_STEPS // stride)
    status, done_out, steps_total = dyn.STATUS_OK, n_out, 0
    for out0 in range(0, n_out, chunk_out):
        m_out = min(chunk_out, n_out - out0)
        steps = m_out * stride
        k0 = out0 * stride
        times = (2 * k0 + np.arange(2 * steps + 1)) * (0.5 * dt)
        base = problem.base_rows(times)
        chunk = _rk4_chunk_states if problem.code >= dyn.LAW_WINCH_DEADBAND else _rk4_chunk
        status, done = chunk(
            y, base, dt, steps, stride, problem.params, problem.code, states, out0 + 1,
            problem.psi_o_limit,
        )
        steps_total += done
        # Whole output intervals stored in this chunk (a failing step stores nothing).
        reached = done // stride if status == dyn.STATUS_OK else (done - 1) // stride
        rows = np.arange(0, 2 * stride * reached + 1, 2 * stride)
        dyn.observe(
            states[out0:out0 + reached + 1], base, rows, problem.params, problem.code,
            obs[out0:out0 + reached + 1],
        )
        if status != dyn.STATUS_OK:
            done_out = out0 + reached
            break
    n_keep = done_out + 1
    t = np.arange(n_keep) * sample_dt
    message = stop_message(status, steps_total * dt, y, problem.psi_o_limit)
    return Trajectory(
        t=t, states=states[:n_keep], obs=obs[:n_keep], status=int(status), message=message,
        solver={"method": "rk4", "dt": dt, "steps": int(steps_total)},
    )
