"""What every solver receives and returns."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cditm import dynamics as dyn
from cditm.errors import ConfigError
from cditm.excitation import Excitation
from cditm.frames import CraneGeometry
from cditm.kinematics import packed_base_rows

# Results hold about 60 doubles per output sample (states, observations, output variables).
BYTES_PER_SAMPLE = 60 * 8
MAX_SAMPLES = 20_000_000  # ~9 GiB of results: beyond this a run would exhaust the machine


@dataclass(frozen=True)
class Problem:
    """An initial-value problem for the compiled dynamics.

    Attributes
    ----------
    geometry : CraneGeometry
        Crane-frame points.
    excitation : Excitation
        Ship motion.
    params : ndarray
        Kernel parameter vector (:func:`cditm.laws.pack_parameters`).
    code : int
        Tension-law code.
    y0 : ndarray
        Initial state (inertial swing [rad], rates [rad/s], law states).
    t_end : float
        Simulated duration [s].
    sample_dt : float
        Output interval [s]; ``t_end`` must be a whole number of intervals.
    psi_o_limit : float
        The run stops when the inertial out-of-plane swing exceeds this [rad] (the spherical
        coordinates are singular at pi/2).
    """

    geometry: CraneGeometry
    excitation: Excitation
    params: np.ndarray
    code: int
    y0: np.ndarray
    t_end: float
    sample_dt: float
    psi_o_limit: float

    @property
    def n_samples(self) -> int:
        """Number of output intervals."""
        n = round(self.t_end / self.sample_dt)
        if n < 1 or abs(n * self.sample_dt - self.t_end) > 1e-9 * max(1.0, self.t_end):
            raise ConfigError(
                f"t_end={self.t_end:g} s must be a positive whole multiple of "
                f"sample_dt={self.sample_dt:g} s"
            )
        if n > MAX_SAMPLES:
            gib = n * BYTES_PER_SAMPLE / 2**30
            raise ConfigError(
                f"t_end={self.t_end:g} s at sample_dt={self.sample_dt:g} s gives {n:.3g} output "
                f"samples (about {gib:.3g} GiB); allowed: at most {MAX_SAMPLES:.0e} (raise "
                f"sample_dt or shorten t_end)"
            )
        return n

    def sample_times(self) -> np.ndarray:
        """Output times [s]."""
        return np.arange(self.n_samples + 1) * self.sample_dt

    def base_rows(self, t: np.ndarray) -> np.ndarray:
        """Packed base motion at times ``t`` [s]."""
        return packed_base_rows(self.geometry, self.excitation.sample(t))


@dataclass(frozen=True)
class Trajectory:
    """States and observations at the output times.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Output times reached [s] (fewer than asked if the run stopped).
    states : ndarray, shape (n, n_state)
        States at ``t``.
    obs : ndarray, shape (n, N_OBS)
        Observations (:mod:`cditm.dynamics` layout).
    status : int
        0 success, 1 non-finite state, 2 out-of-plane swing limit reached.
    message : str
        What happened, with the time when it stopped early.
    solver : dict
        Method and its settings (step, tolerances, evaluations).
    """

    t: np.ndarray
    states: np.ndarray
    obs: np.ndarray
    status: int
    message: str
    solver: dict

    @property
    def success(self) -> bool:
        return self.status == dyn.STATUS_OK


def stop_message(status: int, t_stop: float, state: np.ndarray, limit: float) -> str:
    """Message of a run that stopped at ``t_stop`` [s] with ``state``."""
    if status == dyn.STATUS_NONFINITE:
        return (
            f"stopped at t={t_stop:.4g} s: the state became non-finite (the motion diverged; "
            f"try a smaller dt)"
        )
    if status == dyn.STATUS_PSI_O_LIMIT:
        return (
            f"stopped at t={t_stop:.4g} s: inertial out-of-plane swing psi_o reached "
            f"{math.degrees(state[1]):.2f} deg, beyond the +-{math.degrees(limit):g} deg limit "
            f"where the swing coordinates become singular"
        )
    return "finished"
