"""Tagline tension laws (eq. 24; model.md section 5).

A law tells the compiled dynamics how hard each tagline pulls. Each law is a small frozen
object with a ``name``, the integer ``code`` of its kernel branch
(:func:`cditm.dynamics.law_tension`), the number of extra states it integrates
(``n_states``: 0 for the ideal laws, the winch states for a driven law) and its parameters.
Register a new law with :func:`register_law`; ``make_law(name, config)`` builds one by name.

Laws
----
``none``
    No CDITM: a free spherical pendulum on the moving jib tip.
``constant``
    Every tagline holds its static pre-tension, ``|F_k| = F_ks``.
``damping``
    Eq. 24 in its ideal form, ``|F_k| = F_ks + clip(c dL_k/dt, -delta_k, delta_k)``: inside the
    band the tension always takes energy out of the swing.
``winch-deadband`` (alias ``winch``), ``winch-tracking``
    Winch-driven elastic taglines (eqs. 22-23) under the rig's dead-band control or tracking
    the eq. 24 damping command (:mod:`cditm.winch`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from cditm import dynamics as dyn
from cditm.config import Config, unknown_name_message
from cditm.errors import ConfigError
from cditm.statics import Statics, solve_statics
from cditm.winch import WinchLaw


class TensionLaw(Protocol):
    """What the solver needs of a tension law."""

    name: str
    code: int
    n_states: int

    @property
    def uses_taglines(self) -> bool:
        """Whether the law pulls on the payload (needs the pre-tension statics)."""
        ...

    def law_parameters(self) -> np.ndarray:
        """Law-specific parameters appended to the kernel vector."""
        ...

    def initial_states(self, statics: Statics | None, lengths0: np.ndarray) -> np.ndarray:
        """Initial values of the law's own states, given the tagline lengths at t = 0 [m]."""
        ...

    def describe(self) -> dict[str, float | str]:
        """Flat description stored in the results."""
        ...


@dataclass(frozen=True)
class _IdealLaw:
    """Shared behaviour of the laws without states of their own."""

    name = "ideal"
    code = -1
    n_states = 0

    @property
    def uses_taglines(self) -> bool:
        return True

    def law_parameters(self) -> np.ndarray:
        return np.zeros(0)

    def initial_states(self, statics: Statics | None, lengths0: np.ndarray) -> np.ndarray:
        return np.zeros(0)

    def describe(self) -> dict[str, float | str]:
        return {"law": self.name}


@dataclass(frozen=True)
class NoTaglines(_IdealLaw):
    """No CDITM fitted: the taglines are absent."""

    name = "none"
    code = dyn.LAW_NONE

    @property
    def uses_taglines(self) -> bool:
        return False


@dataclass(frozen=True)
class ConstantTension(_IdealLaw):
    """Each tagline holds its pre-tension F_ks [N]."""

    name = "constant"
    code = dyn.LAW_CONSTANT


@dataclass(frozen=True)
class DampingTension(_IdealLaw):
    """Eq. 24, ideal form: ``F_ks + clip(c dL_k/dt, -delta_k, delta_k)``.

    The gain is the configuration's ``c_damp`` [N s/m].
    """

    name = "damping"
    code = dyn.LAW_DAMPING


_REGISTRY: dict[str, Callable[[Config], TensionLaw]] = {}


def register_law(name: str, factory: Callable[[Config], TensionLaw]) -> None:
    """Make ``factory(config)`` available as law ``name`` (CLI ``--law name``)."""
    _REGISTRY[name] = factory


register_law("none", lambda config: NoTaglines())
register_law("constant", lambda config: ConstantTension())
register_law("damping", lambda config: DampingTension())
register_law("winch", lambda config: WinchLaw.from_config(config, "deadband"))
register_law("winch-deadband", lambda config: WinchLaw.from_config(config, "deadband"))
register_law("winch-tracking", lambda config: WinchLaw.from_config(config, "tracking"))


def law_names() -> tuple[str, ...]:
    """Names of the registered laws."""
    return tuple(_REGISTRY)


def make_law(law: str | TensionLaw, config: Config) -> TensionLaw:
    """The law named ``law`` (or ``law`` itself if it already is one)."""
    if not isinstance(law, str):
        if not all(hasattr(law, a) for a in ("code", "n_states", "law_parameters")):
            raise ConfigError(f"law={law!r} is neither a law name nor a tension-law object")
        return law
    if law not in _REGISTRY:
        raise ConfigError(unknown_name_message(law, _REGISTRY, what="tension law"))
    return _REGISTRY[law](config)


def pack_parameters(config: Config, statics: Statics | None, law: TensionLaw) -> np.ndarray:
    """Kernel parameter vector (layout in :mod:`cditm.dynamics`)."""
    base = np.zeros(dyn.N_BASE_PARAMS)
    base[dyn.P_L] = config.L_PD
    base[dyn.P_M] = config.m_P
    base[dyn.P_G] = config.g
    if statics is not None:
        base[dyn.P_FS:dyn.P_FS + 3] = statics.F_s
        base[dyn.P_DELTA:dyn.P_DELTA + 3] = statics.delta
    base[dyn.P_C] = config.c_damp
    return np.concatenate([base, law.law_parameters()])


def law_statics(config: Config, law: TensionLaw) -> Statics | None:
    """The statics a law needs (``None`` for a law without taglines)."""
    return solve_statics(config) if law.uses_taglines else None
