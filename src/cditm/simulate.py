"""Simulate one configuration: model -> solver -> :class:`~cditm.results.SimulationResult`."""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from cditm import dynamics as dyn
from cditm.config import Config
from cditm.errors import ConfigError
from cditm.excitation import Excitation, RegularMotion
from cditm.frames import crane_geometry
from cditm.kinematics import (
    BASE_ANCHORS,
    BASE_D,
    packed_base_rows,
    swing_angles,
    swing_unit_vector,
)
from cditm.laws import TensionLaw, law_statics, make_law, pack_parameters
from cditm.results import VARIABLES, SimulationResult
from cditm.solvers import SCIPY_METHODS, Problem, Trajectory, solve_rk4, solve_scipy
from cditm.winch import winch_report, winch_variables

METHODS = ("rk4", *SCIPY_METHODS)
DEFAULT_PSI_O_LIMIT_DEG = 85.0


def initial_state(config: Config, law: TensionLaw, statics: Any, base0: np.ndarray) -> np.ndarray:
    """Initial inertial swing [rad, rad/s] from the configuration, then the law's states.

    By default the payload hangs plumb below the jib tip and moves with it (model.md
    section 6). The law's states start from the tagline lengths at t = 0 [m], computed from
    ``base0``, the packed base motion at t = 0 (a winch starts holding its pre-tension there).
    """
    swing = np.array([config.rad(n) for n in ("psi_i0", "psi_o0", "dpsi_i0", "dpsi_o0")])
    payload = base0[BASE_D] + config.L_PD * swing_unit_vector(swing[0], swing[1])
    anchors = base0[BASE_ANCHORS].reshape(3, 3)
    lengths0 = np.linalg.norm(anchors - payload, axis=1)
    return np.concatenate([swing, law.initial_states(statics, lengths0)])


def build_problem(
    config: Config,
    law: TensionLaw,
    excitation: Excitation,
    t_end: float,
    sample_dt: float,
    psi_o_limit_deg: float = DEFAULT_PSI_O_LIMIT_DEG,
) -> tuple[Problem, Any]:
    """The initial-value problem for ``config`` under ``law`` and ``excitation``."""
    _check_positive("t_end", t_end, "s")
    _check_positive("sample_dt", sample_dt, "s")
    if not 0.0 < psi_o_limit_deg < 90.0:
        raise ConfigError(f"psi_o_limit={psi_o_limit_deg!r} deg must be in (0, 90) deg")
    statics = law_statics(config, law)
    geometry = crane_geometry(config)
    base0 = packed_base_rows(geometry, excitation.sample(np.zeros(1)))[0]
    problem = Problem(
        geometry=geometry,
        excitation=excitation,
        params=pack_parameters(config, statics, law),
        code=law.code,
        y0=initial_state(config, law, statics, base0),
        t_end=float(t_end),
        sample_dt=float(sample_dt),
        psi_o_limit=math.radians(psi_o_limit_deg),
    )
    _ = problem.n_samples  # validates t_end against sample_dt before any work
    return problem, statics


def simulate(
    config: Config | None = None,
    law: str | TensionLaw = "damping",
    t_end: float = 30.0,
    *,
    excitation: Excitation | None = None,
    sample_dt: float = 0.01,
    method: str = "rk4",
    dt: float | None = None,
    rtol: float = 1e-9,
    atol: float = 1e-11,
    window_start: float | None = None,
    psi_o_limit_deg: float = DEFAULT_PSI_O_LIMIT_DEG,
) -> SimulationResult:
    """Simulate the crane with CDITM.

    Parameters
    ----------
    config : Config, optional
        Model parameters (default: Table 1).
    law : str or TensionLaw
        Tension law: ``"none"``, ``"constant"``, ``"damping"`` (eq. 24), ``"winch"`` (=
        ``"winch-deadband"``), ``"winch-tracking"`` (eqs. 22-23) or a law object.
    t_end : float
        Duration [s].
    excitation : Excitation, optional
        Ship motion; default the regular roll/pitch of ``config``.
    sample_dt : float
        Output interval [s].
    method : str
        ``"rk4"`` (compiled fixed step, default) or a SciPy method (``"DOP853"``, ...).
    dt : float, optional
        RK4 step [s]; must divide ``sample_dt``. Default: the largest stable step <= 10 ms.
    rtol, atol : float
        Tolerances of the SciPy methods.
    window_start : float, optional
        Start of the evaluation window [s]; default one excitation period (0 without one).
    psi_o_limit_deg : float
        The run stops if the inertial out-of-plane swing passes this [deg].

    Returns
    -------
    SimulationResult
        ``status`` 0 if ``t_end`` was reached; otherwise ``message`` says when and why it
        stopped and the result holds the motion up to then.
    """
    config = config or Config()
    law = make_law(law, config)
    excitation = excitation or RegularMotion.from_config(config)
    if method not in METHODS:
        raise ConfigError(f"method={method!r} is not one of {', '.join(METHODS)}")
    problem, statics = build_problem(config, law, excitation, t_end, sample_dt, psi_o_limit_deg)
    if window_start is None:
        window_start = min(excitation.period or 0.0, t_end)
    if not 0.0 <= window_start <= t_end:
        raise ConfigError(f"window_start={window_start!r} s must be in [0, t_end={t_end:g}] s")
    started = time.perf_counter()
    if method == "rk4":
        traj = solve_rk4(problem, dt)
    else:
        traj = solve_scipy(problem, method=method, rtol=rtol, atol=atol)
    solver = dict(traj.solver, wall_time_s=time.perf_counter() - started)
    return assemble_result(config, law, excitation, statics, problem, traj, solver,
                           (float(window_start), float(t_end)))


def assemble_result(
    config: Config,
    law: TensionLaw,
    excitation: Excitation,
    statics: Any,
    problem: Problem,
    traj: Trajectory,
    solver: dict[str, Any],
    window: tuple[float, float],
) -> SimulationResult:
    """Convert a trajectory to output variables (degrees, crane and inertial swing)."""
    t = traj.t
    obs = traj.obs
    inert_i, inert_o = swing_angles(swing_unit_vector(traj.states[:, 0], traj.states[:, 1]))
    data = {
        "psi_i": np.degrees(obs[:, dyn.OBS_PSI_CRANE]),
        "psi_o": np.degrees(obs[:, dyn.OBS_PSI_CRANE + 1]),
        "psi_i_inertial": np.degrees(inert_i),
        "psi_o_inertial": np.degrees(inert_o),
        "T1": obs[:, dyn.OBS_T],
        "T2": obs[:, dyn.OBS_T + 1],
        "T3": obs[:, dyn.OBS_T + 2],
        "hoist_tension": obs[:, dyn.OBS_HOIST],
        "x_P": obs[:, dyn.OBS_P],
        "y_P": obs[:, dyn.OBS_P + 1],
        "z_P": obs[:, dyn.OBS_P + 2],
        "L_PF": obs[:, dyn.OBS_LENGTH],
        "L_PN": obs[:, dyn.OBS_LENGTH + 1],
        "L_PS": obs[:, dyn.OBS_LENGTH + 2],
        "theta1x": np.degrees(obs[:, dyn.OBS_SHIP_ANGLES]),
        "theta1y": np.degrees(obs[:, dyn.OBS_SHIP_ANGLES + 1]),
    }
    yaw = obs[:, dyn.OBS_SHIP_ANGLES + 2]
    if np.any(yaw):
        data["theta1z"] = np.degrees(yaw)
    for k, name in enumerate(("sway", "surge", "heave")):
        origin = obs[:, dyn.OBS_ORIGIN + k]
        if np.any(origin):
            data[name] = origin.copy()
    data = {k: v + 0.0 for k, v in data.items()}  # no negative zeros in the output
    units = dict(VARIABLES)
    window = (window[0], min(window[1], float(t[-1])))
    report: dict[str, Any] = {}
    if problem.code >= dyn.LAW_WINCH_DEADBAND:
        extra, extra_units = winch_variables(traj.states, obs, float(problem.params[dyn.W_R]))
        data |= extra
        units |= extra_units
        report = winch_report(t, data, statics, window)
    return SimulationResult(
        t=t, data=data, units=units, config=config, law=law.describe(), law_report=report,
        excitation=excitation.describe(), statics=statics, status=traj.status,
        message=traj.message, solver=solver, window=window,
        tension_demand=obs[:, dyn.OBS_DEMAND:dyn.OBS_DEMAND + 3].copy(),
        states=traj.states,
    )


def _check_positive(name: str, value: float, unit: str) -> float:
    """``value`` as a float if it is a finite real number > 0 (any ``numbers.Real`` but bool:
    ``np.float32``, ``np.int64``, ``Fraction`` ...); otherwise a one-line ConfigError."""
    import numbers

    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ConfigError(f"{name}={value!r} {unit} is not a real number; allowed: a finite "
                          "number > 0")
    try:
        number = float(value)
    except (OverflowError, ValueError):
        number = math.inf
    if not (math.isfinite(number) and number > 0):
        shown = repr(value) if len(repr(value)) <= 40 else repr(value)[:37] + "..."
        raise ConfigError(f"{name}={shown} {unit} must be finite and > 0")
    return number
