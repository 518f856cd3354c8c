"""Exceptions raised by cditm.

Every error carries a one-line message that names the offending parameter, its value and what
is allowed; the CLI prints that line and exits with a non-zero code, never a traceback.
"""

from __future__ import annotations


class CditmError(Exception):
    """Base class of every error cditm raises on purpose."""


class ConfigError(CditmError, ValueError):
    """A configuration value, file or option is invalid."""


class StaticsError(ConfigError):
    """The static equilibrium has no feasible (all-positive) pre-tension."""


class SimulationError(CditmError, RuntimeError):
    """A simulation could not be carried out."""


class Terminated(BaseException):
    """The process received SIGTERM (raised by the ``cditm`` command so cleanup runs).

    A ``BaseException``, like ``KeyboardInterrupt``: nothing that handles errors catches it,
    while ``finally`` blocks and :func:`cditm.output.atomic_path` remove partial files.
    """
