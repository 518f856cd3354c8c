"""SciPy's adaptive integrators (``scipy.integrate.solve_ivp``) on the compiled dynamics.

Slower than :mod:`cditm.solvers.rk4` (the base motion is sampled from Python at every
evaluation) but controlled by tolerances: a reference for convergence checks.
"""

from __future__ import annotations

import numpy as np

from cditm import dynamics as dyn
from cditm.errors import ConfigError
from cditm.solvers.problem import Problem, Trajectory, stop_message

SCIPY_METHODS = ("RK45", "DOP853", "Radau", "LSODA")


def solve_scipy(
    problem: Problem,
    method: str = "DOP853",
    rtol: float = 1e-9,
    atol: float = 1e-11,
    max_step: float = np.inf,
) -> Trajectory:
    """Integrate ``problem`` with ``solve_ivp(method, rtol, atol, max_step)``."""
    from scipy.integrate import solve_ivp  # imported here: it costs 0.2 s at start-up

    if method not in SCIPY_METHODS:
        raise ConfigError(f"method={method!r} is not one of {', '.join(SCIPY_METHODS)}")
    for name, value in (("rtol", rtol), ("atol", atol)):
        if not value > 0:
            raise ConfigError(f"{name}={value!r} must be > 0")
    p, code = problem.params, problem.code
    obs = np.empty(dyn.N_OBS)

    def fun(t: float, y: np.ndarray) -> np.ndarray:
        dy = np.empty_like(y)
        dyn.rhs(y, problem.base_rows(np.array([t])), 0, p, code, dy, obs)
        return dy

    def out_of_plane(t: float, y: np.ndarray) -> float:
        return problem.psi_o_limit - abs(y[1])

    out_of_plane.terminal = True  # type: ignore[attr-defined]
    t_eval = problem.sample_times()
    sol = solve_ivp(
        fun, (0.0, problem.t_end), problem.y0.astype(float), method=method, t_eval=t_eval,
        rtol=rtol, atol=atol, max_step=max_step, events=out_of_plane,
    )
    states = sol.y.T.copy()
    finite = np.all(np.isfinite(states), axis=1)
    n_keep = int(np.argmin(finite)) if not finite.all() else states.shape[0]
    states = states[:n_keep]
    t = sol.t[:n_keep]
    obs_out = dyn.new_observation_buffer(n_keep)
    dyn.observe(states, problem.base_rows(t), np.arange(n_keep), p, code, obs_out)
    if sol.status == 1:
        status = dyn.STATUS_PSI_O_LIMIT
        message = stop_message(status, float(sol.t_events[0][0]), sol.y_events[0][0],
                               problem.psi_o_limit)
    elif sol.status < 0 or n_keep < t_eval.size:
        status = dyn.STATUS_NONFINITE
        message = f"stopped at t={sol.t[-1]:.4g} s: {sol.message}"
    else:
        status, message = dyn.STATUS_OK, "finished"
    return Trajectory(
        t=t, states=states, obs=obs_out, status=status, message=message,
        solver={"method": method, "rtol": rtol, "atol": atol, "nfev": int(sol.nfev)},
    )
