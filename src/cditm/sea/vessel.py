"""Vessel response: RAO tables (CSV), the built-in parametric vessel and Froude scaling.

A vessel maps a regular wave of unit amplitude, angular frequency ``omega`` [rad/s] and
heading ``beta`` [deg] to a complex response amplitude operator ``H`` per degree of freedom:
the response to the wave ``eta(t) = a cos(omega t + eps)`` at the ship origin O1 is
``x(t) = a |H| cos(omega t + eps + arg H)`` (phase lead positive). Inside, ``H`` is in SI:
m/m for surge, sway, heave and rad/m for roll, pitch, yaw.

Axes are cditm's ship axes (docs/model.md section 1): the long axis is y1, so **surge** is along y,
**sway** along x, **heave** along z; **roll** is theta1y (about y1), **pitch** theta1x (about
x1), **yaw** theta1z. Convert a vessel's RAOs from its own convention (often x forward) before
writing the file. Heading: direction the waves travel relative to the bow, 0 deg following
seas, 90 deg beam seas (waves travelling along +x1), 180 deg head seas.

RAO CSV format (``#`` lines are comments; one header row; one row per heading, frequency and
degree of freedom)::

    heading_deg,omega_rad_s,dof,amplitude,phase_deg
    90,0.30,roll,0.71,-2.4

``amplitude`` in m/m (surge, sway, heave) or deg/m (roll, pitch, yaw), ``phase_deg`` the
phase lead of the response on the wave elevation at O1 [deg]. Between rows the RAO is
interpolated linearly in amplitude and in unwrapped phase (so a phase that wraps at +-180 deg
between two rows does not produce a spurious dip of a real/imaginary interpolation), and
between headings the same way; outside the table's frequency range it is zero, and the
excitation warns when that drops wave energy that matters.

Froude scaling with factor ``lambda`` (full-scale length / model length): lengths divide by
``lambda``, times and periods by ``sqrt(lambda)``, frequencies multiply by ``sqrt(lambda)``,
angles are unchanged (ITTC Recommended Procedure 7.5-02-07-03.1 / Froude similarity).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cditm.errors import ConfigError
from cditm.tables import read_csv_table

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
ROTATIONS = frozenset(("roll", "pitch", "yaw"))
# where each degree of freedom goes in a ShipMotion: (array, column)
DOF_SLOT = {"sway": ("position", 0), "surge": ("position", 1), "heave": ("position", 2),
            "pitch": ("angles", 0), "roll": ("angles", 1), "yaw": ("angles", 2)}
RAO_COLUMNS = ("heading_deg", "omega_rad_s", "dof", "amplitude", "phase_deg")
G = 9.80665  # standard gravity [m/s^2] for the deep-water dispersion relation


def froude_time_factor(scale: float) -> float:
    """Model time / full-scale time, ``1 / sqrt(lambda)``."""
    if not (math.isfinite(scale) and scale > 0):
        raise ConfigError(f"froude scale={scale!r} must be finite and > 0 (full/model length)")
    return 1.0 / math.sqrt(scale)


def effective_slope_factor(u: np.ndarray) -> np.ndarray:
    """Froude-Krylov moment of a box over its long-wave limit, ``3 (sin u - u cos u) / u^3``.

    ``u = k l / 2`` for a waterplane of length ``l`` along the wave direction and wave number
    ``k``; the factor is 1 for long waves and decays (with sign changes) for waves shorter than
    the hull (integral of ``x sin(k x)`` over the waterplane).
    """
    u = np.asarray(u, dtype=float)
    out = np.ones_like(u)
    big = np.abs(u) > 1e-3
    ub = u[big]
    out[big] = 3.0 * (np.sin(ub) - ub * np.cos(ub)) / ub**3
    small = ~big
    out[small] = 1.0 - u[small] ** 2 / 10.0
    return out


@dataclass(frozen=True)
class ParametricVessel:
    """Built-in vessel: second-order roll and pitch driven by the effective wave slope.

    ``H_roll(w, beta) = (k sin beta) f(k B |sin beta| / 2) / D(w; T_roll, zeta_roll)`` and
    ``H_pitch(w, beta) = -(k cos beta) f(k L |cos beta| / 2) / D(w; T_pitch, zeta_pitch)``
    [rad/m], with ``k = w^2 / g`` (deep water), ``f`` :func:`effective_slope_factor` and
    ``D = 1 - (w/wn)^2 + 2 i zeta w / wn``: a hull that follows the wave slope in long waves and
    responds as a damped oscillator near its natural period. Defaults describe a mid-sized
    offshore construction vessel (L = 90 m, B = 20 m, roll period 10 s with 10 % of critical
    damping (bilge keels included), pitch period 7 s with 30 %): typical values, not a
    particular ship.

    Attributes
    ----------
    roll_period, pitch_period : float
        Natural periods [s], full scale.
    roll_damping, pitch_damping : float
        Damping ratios [-] (fraction of critical), in (0, 2].
    length, beam : float
        Waterline length and beam [m], full scale.
    """

    roll_period: float = 10.0
    roll_damping: float = 0.10
    pitch_period: float = 7.0
    pitch_damping: float = 0.30
    length: float = 90.0
    beam: float = 20.0

    def __post_init__(self) -> None:
        for name in ("roll_period", "pitch_period", "length", "beam"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ConfigError(f"vessel {name}={v!r} must be finite and > 0")
        for name in ("roll_damping", "pitch_damping"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and 0 < v <= 2):
                raise ConfigError(f"vessel {name}={v!r} must be in (0, 2]")

    @property
    def dofs(self) -> tuple[str, ...]:
        return ("roll", "pitch")

    def rao(self, omega: np.ndarray, heading_deg: float) -> dict[str, np.ndarray]:
        """Complex RAOs [rad/m] of roll and pitch at ``omega`` [rad/s], full scale."""
        w = np.asarray(omega, dtype=float)
        b = math.radians(heading_deg)
        k = w**2 / G
        out = {}
        for dof, period, zeta, size, proj in (
            ("roll", self.roll_period, self.roll_damping, self.beam, math.sin(b)),
            ("pitch", self.pitch_period, self.pitch_damping, self.length, math.cos(b)),
        ):
            proj = 0.0 if abs(proj) < 1e-12 else proj  # exactly beam or head seas
            r = w * period / (2.0 * math.pi)
            d = 1.0 - r**2 + 2j * zeta * r
            sign = 1.0 if dof == "roll" else -1.0
            out[dof] = sign * k * proj * effective_slope_factor(k * size * abs(proj) / 2) / d
        return out

    def describe(self) -> dict[str, float | str]:
        return {"vessel": "parametric", **{f"vessel_{k}": getattr(self, k) for k in (
            "roll_period", "roll_damping", "pitch_period", "pitch_damping", "length", "beam")}}


@dataclass(frozen=True)
class RAOCurve:
    """RAO of one degree of freedom at one heading: frequency, amplitude, unwrapped phase."""

    omega: np.ndarray  # [rad/s], increasing
    amplitude: np.ndarray  # SI: m/m or rad/m
    phase: np.ndarray  # [rad], unwrapped

    def __call__(self, w: np.ndarray) -> np.ndarray:
        amp = np.interp(w, self.omega, self.amplitude, left=0.0, right=0.0)
        ph = np.interp(w, self.omega, self.phase)
        return amp * np.exp(1j * ph)


@dataclass(frozen=True)
class RAOTable:
    """RAOs read from a table (see the module docstring for the CSV format).

    Attributes
    ----------
    curves : dict of (float, str) to RAOCurve
        Curve per (heading [deg] in [0, 360), degree of freedom).
    source : str
        Where the table came from (file name), for the results' attributes.
    """

    curves: dict[tuple[float, str], RAOCurve] = field(repr=False)
    source: str = "table"

    @property
    def dofs(self) -> tuple[str, ...]:
        return tuple(d for d in DOFS if any(d == k[1] for k in self.curves))

    @property
    def headings(self) -> tuple[float, ...]:
        return tuple(sorted({h for h, _ in self.curves}))

    @property
    def omega_range(self) -> tuple[float, float]:
        lo = min(float(c.omega[0]) for c in self.curves.values())
        hi = max(float(c.omega[-1]) for c in self.curves.values())
        return lo, hi

    def default_heading(self) -> float | None:
        heads = self.headings
        return heads[0] if len(heads) == 1 else None

    def rao(self, omega: np.ndarray, heading_deg: float) -> dict[str, np.ndarray]:
        """Complex RAOs (SI) at ``omega`` [rad/s] and ``heading_deg``, interpolated."""
        w = np.asarray(omega, dtype=float)
        h = heading_deg % 360.0
        out = {}
        for dof in self.dofs:
            heads = sorted(k[0] for k in self.curves if k[1] == dof)
            if len(heads) == 1:
                if abs((heads[0] - h + 180.0) % 360.0 - 180.0) > 1e-9:
                    raise ConfigError(
                        f"RAO table {self.source} gives {dof} only for heading {heads[0]:g} deg, "
                        f"not {heading_deg:g} deg")
                out[dof] = self.curves[(heads[0], dof)](w)
                continue
            ext = [*heads, heads[0] + 360.0]
            i = int(np.searchsorted(ext, h, side="right")) - 1
            if i < 0:  # h below the first heading: wrap
                h += 360.0
                i = len(ext) - 2
            h0, h1 = ext[i], ext[i + 1]
            c0, c1 = self.curves[(h0 % 360.0, dof)], self.curves[(h1 % 360.0, dof)]
            s = (h - h0) / (h1 - h0)
            z0, z1 = c0(w), c1(w)
            amp = (1 - s) * np.abs(z0) + s * np.abs(z1)
            dph = np.angle(z1 * np.conj(z0))  # shortest phase step
            out[dof] = amp * np.exp(1j * (np.angle(z0) + s * dph))
        return out

    def describe(self) -> dict[str, str]:
        return {"vessel": "rao_table", "rao_file": self.source}


def read_rao_csv(path: str | Path) -> RAOTable:
    """Read a RAO table CSV (module docstring); bad content raises a one-line ConfigError."""
    table = read_csv_table(path, "RAO", RAO_COLUMNS)
    path = table.path
    rows: dict[tuple[float, str], list[tuple[float, float, float]]] = {}
    for lineno, cells in table:
        dof = cells[table.index("dof")].lower()
        if dof not in DOFS:
            raise ConfigError(f"{path}: line {lineno}: dof {cells[table.index('dof')]!r} is not "
                              f"one of {', '.join(DOFS)}")
        vals = {c: table.number(lineno, cells, c)
                for c in ("heading_deg", "omega_rad_s", "amplitude", "phase_deg")}
        if vals["omega_rad_s"] <= 0 or vals["amplitude"] < 0:
            raise ConfigError(f"{path}: line {lineno}: omega must be > 0 and amplitude >= 0")
        key = (vals["heading_deg"] % 360.0, dof)
        rows.setdefault(key, []).append((vals["omega_rad_s"], vals["amplitude"],
                                         vals["phase_deg"], lineno))
    if not rows:
        raise ConfigError(f"{path}: no data rows")
    curves = {}
    for key, items in rows.items():
        items.sort()
        w = np.array([r[0] for r in items])
        dup = np.flatnonzero(np.diff(w) == 0)
        if dup.size:
            raise ConfigError(f"{path}: line {items[dup[0] + 1][3]}: frequency {w[dup[0]]:g} "
                              f"rad/s repeated for {key[1]} at heading {key[0]:g} deg")
        amp = np.array([r[1] for r in items])
        if key[1] in ROTATIONS:
            amp = np.radians(amp)
        phase = np.unwrap(np.radians([r[2] for r in items]))
        curves[key] = RAOCurve(w, amp, phase)
    return RAOTable(curves, source=path.name)


def write_rao_csv(vessel: RAOTable | ParametricVessel, path: str | Path,
                  omega: np.ndarray | None = None,
                  headings: tuple[float, ...] | None = None) -> None:
    """Write a vessel's RAOs as a RAO table CSV (atomically).

    A :class:`RAOTable` is written at its own rows unless ``omega`` / ``headings`` are given;
    a parametric vessel needs both.
    """
    from cditm.output import write_text

    lines = ["# cditm RAO table: amplitude m/m (surge, sway, heave) or deg/m (roll, pitch, yaw);",
             "# phase_deg: lead of the response on the wave elevation at the ship origin",
             ",".join(RAO_COLUMNS)]
    if isinstance(vessel, RAOTable) and omega is None and headings is None:
        items = [(h, d, c.omega, c(c.omega)) for (h, d), c in sorted(vessel.curves.items())]
    else:
        if omega is None or headings is None:
            raise ConfigError("write_rao_csv: give omega and headings for this vessel")
        omega = np.asarray(omega, dtype=float)
        items = []
        for h in headings:
            for d, z in vessel.rao(omega, h).items():
                items.append((h, d, omega, z))
    for h, d, w, z in items:
        amp = np.abs(z)
        if d in ROTATIONS:
            amp = np.degrees(amp)
        ph = np.degrees(np.angle(z))
        for wi, ai, pi in zip(w, amp, ph, strict=True):
            lines.append(f"{h:.10g},{wi:.12g},{d},{ai:.15g},{pi:.15g}")
    write_text(path, "\n".join(lines) + "\n")
