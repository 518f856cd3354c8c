"""Recorded ship motion (an MRU log or a model-test record) replayed as the excitation.

CSV format: ``#`` lines are comments; one header row; columns (any order, extra columns
ignored):

=========  ======  ==========================================================
column     unit    meaning
=========  ======  ==========================================================
t          s       time, strictly increasing, evenly sampled (no gaps)
theta1x    deg     pitch, about x1 (required)
theta1y    deg     roll, about y1 (required)
theta1z    deg     yaw (optional)
sway       m       ship-origin translation along x0 (optional)
surge      m       along y0, the ship's long axis (optional)
heave      m       along z0, up (optional)
=========  ======  ==========================================================

Velocities and accelerations come from a cubic smoothing spline of each column
(:func:`scipy.interpolate.make_smoothing_spline`; smoothing chosen by generalised
cross-validation unless given), evaluated with its exact derivatives. Past the end of the
record the ship is held at the last recorded pose with zero rates, and a warning says so.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cditm.errors import ConfigError
from cditm.excitation import ShipMotion
from cditm.tables import read_csv_table

REQUIRED = ("t", "theta1x", "theta1y")
OPTIONAL = ("theta1z", "sway", "surge", "heave")
ANGLE_COLUMNS = ("theta1x", "theta1y", "theta1z")
# column -> (ShipMotion array group, index)
SLOT = {"theta1x": (0, 0), "theta1y": (0, 1), "theta1z": (0, 2),
        "sway": (1, 0), "surge": (1, 1), "heave": (1, 2)}
DEFAULT_MAX_DT = 0.1  # [s]
GAP_FACTOR = 2.5  # a step longer than this many median steps is a gap
MIN_SAMPLES_PER_PERIOD = 20


def read_motion_csv(path: str | Path) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray]:
    """Read a motion CSV: time [s], columns in file units, and the file line of each row.

    Raises
    ------
    ConfigError
        One line naming the file and the row: missing column, non-numeric or NaN cell,
        time not increasing.
    """
    table = read_csv_table(path, "motion", REQUIRED, OPTIONAL)
    path = table.path
    use = [c for c in (*REQUIRED, *OPTIONAL) if c in table.columns]
    rows, linenos = [], []
    for lineno, cells in table:
        row = [table.number(lineno, cells, c) for c in use]
        if rows and row[0] <= rows[-1][0]:
            raise ConfigError(f"{path}: line {lineno}: t={row[0]:g} s is not after the previous "
                              f"row's t={rows[-1][0]:g} s (time must increase)")
        rows.append(row)
        linenos.append(lineno)
    if len(rows) < 4:
        raise ConfigError(f"{path}: {len(rows)} data rows; need at least 4")
    a = np.array(rows)
    return a[:, 0], {c: a[:, k] for k, c in enumerate(use) if c != "t"}, np.array(linenos)


def _zero_crossing_period(t: np.ndarray, x: np.ndarray) -> float | None:
    """Mean zero-upcrossing period of ``x - mean(x)`` [s], or None with fewer than 2."""
    y = x - x.mean()
    up = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    if up.size < 2:
        return None
    return float((t[up[-1]] - t[up[0]]) / (up.size - 1))


@dataclass(frozen=True)
class RecordedMotion:
    """Excitation replaying a recorded motion (module docstring for the format).

    Parameters
    ----------
    t : ndarray
        Times [s], increasing, evenly sampled.
    columns : dict of str to ndarray
        Recorded columns in file units (angles [deg], translations [m]); ``theta1x`` and
        ``theta1y`` required.
    source : str
        Name of the record for messages and the results' attributes.
    smoothing : float, optional
        Smoothing parameter ``lam`` of the spline (0 interpolates); default GCV.
    max_dt : float
        Coarsest sampling accepted [s].
    rows : ndarray, optional
        File line of each sample (for messages).
    """

    t: np.ndarray = field(repr=False)
    columns: dict[str, np.ndarray] = field(repr=False)
    source: str = "record"
    smoothing: float | None = None
    max_dt: float = DEFAULT_MAX_DT
    rows: np.ndarray | None = field(default=None, repr=False)
    splines: dict[str, object] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        rows = self.rows if self.rows is not None else np.arange(t.size) + 1
        where = lambda i: f"line {rows[i]}" if self.rows is not None else f"sample {i}"  # noqa: E731
        for c in ("theta1x", "theta1y"):
            if c not in self.columns:
                raise ConfigError(f"{self.source}: missing column {c}")
        if not (math.isfinite(self.max_dt) and self.max_dt > 0):
            raise ConfigError(f"max_dt={self.max_dt!r} s must be finite and > 0")
        if self.smoothing is not None and not (math.isfinite(self.smoothing)
                                               and self.smoothing >= 0):
            raise ConfigError(f"smoothing={self.smoothing!r} must be finite and >= 0")
        dt = np.diff(t)
        if np.any(dt <= 0):
            i = int(np.flatnonzero(dt <= 0)[0]) + 1
            raise ConfigError(f"{self.source}: {where(i)}: time does not increase")
        med = float(np.median(dt))
        if med > self.max_dt:
            raise ConfigError(f"{self.source}: sampling interval {med:g} s is too coarse "
                              f"(at most {self.max_dt:g} s)")
        gaps = np.flatnonzero(dt > GAP_FACTOR * med)
        if gaps.size:
            i = int(gaps[0])
            raise ConfigError(
                f"{self.source}: gap of {dt[i]:g} s between {where(i)} (t={t[i]:g} s) and "
                f"{where(i + 1)} (t={t[i + 1]:g} s); the record is sampled every {med:g} s")
        for c in ANGLE_COLUMNS:
            if c in self.columns and np.ptp(self.columns[c]) > 0:
                tz = _zero_crossing_period(t, self.columns[c])
                if tz is not None and tz / med < MIN_SAMPLES_PER_PERIOD:
                    raise ConfigError(
                        f"{self.source}: {c} has a mean period of {tz:.3g} s but is sampled "
                        f"every {med:g} s: too coarse (need {MIN_SAMPLES_PER_PERIOD} samples "
                        f"per period)")
        splines = {}
        for c, v in self.columns.items():
            y = np.radians(v) if c in ANGLE_COLUMNS else np.asarray(v, dtype=float)
            splines[c] = _smoothing_spline(t, y, lam=self.smoothing)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "splines", splines)

    @classmethod
    def from_csv(cls, path: str | Path, smoothing: float | None = None,
                 max_dt: float = DEFAULT_MAX_DT) -> RecordedMotion:
        """Read and check a motion CSV (raises one-line :class:`ConfigError`)."""
        t, cols, rows = read_motion_csv(path)
        return cls(t, cols, source=Path(path).name, smoothing=smoothing, max_dt=max_dt,
                   rows=rows)

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    @property
    def period(self) -> float | None:
        """Mean zero-upcrossing period of the larger of roll and pitch [s] (None if unclear)."""
        c = max(("theta1y", "theta1x"), key=lambda k: float(np.std(self.columns[k])))
        return _zero_crossing_period(self.t, self.columns[c])

    def sample(self, t: np.ndarray) -> ShipMotion:
        """Ship motion at ``t`` [s]: the splines and their derivatives; held after the end."""
        t = np.asarray(t, dtype=float)
        motion = ShipMotion.zeros(t)
        if t.size and (t.min() < self.t[0] - 1e-9):
            raise ConfigError(f"{self.source}: the record starts at t={self.t[0]:g} s, after "
                              f"the simulation's t={t.min():g} s")
        past = t > self.t[-1] + 1e-9
        if np.any(past):
            warnings.warn(
                f"motion record {self.source} ends at t={self.t[-1]:g} s, before the end of "
                f"the simulation; after it the ship is held at the last recorded pose",
                stacklevel=2)
        tc = np.minimum(t, self.t[-1])
        groups = ((motion.angles, motion.rates, motion.accels),
                  (motion.position, motion.velocity, motion.acceleration))
        for c, spl in self.splines.items():
            g, k = SLOT[c]
            groups[g][0][:, k] = spl(tc)
            groups[g][1][:, k] = np.where(past, 0.0, spl(tc, 1))
            groups[g][2][:, k] = np.where(past, 0.0, spl(tc, 2))
        return motion

    def describe(self) -> dict[str, float | int | str]:
        return {
            "excitation": "recorded",
            "label": f"recorded motion {self.source} ({self.duration:g} s)",
            "motion_file": self.source,
            "columns": ",".join(self.columns),
            "samples": int(self.t.size),
            "duration_s": self.duration,
            "smoothing": "gcv" if self.smoothing is None else self.smoothing,
        }


def _smoothing_spline(t: np.ndarray, y: np.ndarray, lam: float | None) -> object:
    """:func:`scipy.interpolate.make_smoothing_spline`, imported when first needed."""
    from scipy.interpolate import make_smoothing_spline

    return make_smoothing_spline(t, y, lam=lam)
