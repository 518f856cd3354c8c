"""Irregular ship motion from a sea state: wave spectrum -> vessel RAO -> random-phase record.

The wave elevation at the ship origin and the ship response are sums of harmonic components
(the random-phase method, e.g. DNV-RP-C205 section 3.5.3 and Faltinsen 1990, ch. 2)::

    eta(t) = sum_k a_k cos(w_k t + eps_k),         a_k = sqrt(2 S(w_k) dw)
    x_d(t) = sum_k a_k |H_d(w_k)| cos(w_k t + eps_k + arg H_d(w_k))

with ``N`` equal bins of width ``dw`` over the band holding all but 0.1 % of the spectrum's
energy at each end, the frequency ``w_k`` drawn uniformly inside bin ``k`` (so the record does
not repeat after ``2 pi / dw``) and the phases ``eps_k`` uniform in ``[0, 2 pi)``, both from a
``numpy.random.Generator`` seeded by the user. Rates and accelerations are the exact
derivatives of the sum. With Froude scale ``lambda`` every frequency is multiplied by
``sqrt(lambda)`` and every translation divided by ``lambda`` (angles unchanged).

Speed: :meth:`IrregularMotion.sample` evaluates the sum in compiled code with a phasor
recurrence (one complex rotation per component and sample, re-anchored with exact cos/sin
every :data:`ANCHOR` samples) on the solver's evenly spaced time grids, and by direct cos/sin
on any other times.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numba import njit

from cditm.errors import ConfigError
from cditm.excitation import ShipMotion
from cditm.sea import spectra
from cditm.sea.states import sea_state_parameters
from cditm.sea.vessel import DOF_SLOT, DOFS, ParametricVessel, RAOTable, froude_time_factor

ANCHOR = 256  # samples between exact re-evaluations of the phasors
DEFAULT_COMPONENTS = 1500  # harmonic components (see the module docstring: autocorrelation)
MAX_COMPONENTS = 20000
RAMP_PERIODS = 2.0  # default ramp length in peak periods
GRID_POINTS = 4000  # dense frequency grid of the bins and of the roll linearisation
BAND_TAIL = 1e-4  # wave energy left out below and above the band
SPECTRA = ("jonswap", "pm")
SLOTS = ("theta1x", "theta1y", "theta1z", "sway", "surge", "heave")
_SLOT_INDEX = {("angles", 0): 0, ("angles", 1): 1, ("angles", 2): 2,
               ("position", 0): 3, ("position", 1): 4, ("position", 2): 5}


@njit(cache=True, fastmath=True, nogil=True)
def _sum_uniform(t0, h, n, omega, phase, cr, ci, out):  # pragma: no cover - compiled
    """``out[j, s, 0:3]`` = value, rate, acceleration of slot ``s`` at ``t0 + j h``."""
    n_slot, n_comp = cr.shape
    zr = np.empty(n_comp)
    zi = np.empty(n_comp)
    rr = np.empty(n_comp)
    ri = np.empty(n_comp)
    w2 = np.empty(n_comp)
    for k in range(n_comp):
        rr[k] = math.cos(omega[k] * h)
        ri[k] = math.sin(omega[k] * h)
        w2[k] = omega[k] * omega[k]
    for j in range(n):
        if j % 256 == 0:
            tj = t0 + j * h
            for k in range(n_comp):
                arg = omega[k] * tj + phase[k]
                zr[k] = math.cos(arg)
                zi[k] = math.sin(arg)
        for s in range(n_slot):
            x = 0.0
            v = 0.0
            a = 0.0
            for k in range(n_comp):
                p = cr[s, k] * zr[k] - ci[s, k] * zi[k]
                q = cr[s, k] * zi[k] + ci[s, k] * zr[k]
                x += p
                v -= omega[k] * q
                a -= w2[k] * p
            out[j, s, 0] = x
            out[j, s, 1] = v
            out[j, s, 2] = a
        for k in range(n_comp):
            tr = zr[k] * rr[k] - zi[k] * ri[k]
            zi[k] = zr[k] * ri[k] + zi[k] * rr[k]
            zr[k] = tr


@njit(cache=True, fastmath=True, nogil=True)
def _sum_direct(t, omega, phase, cr, ci, out):  # pragma: no cover - compiled
    """As :func:`_sum_uniform` at arbitrary times ``t`` (exact cos/sin per component)."""
    n_slot, n_comp = cr.shape
    for j in range(t.size):
        for s in range(n_slot):
            x = 0.0
            v = 0.0
            a = 0.0
            for k in range(n_comp):
                arg = omega[k] * t[j] + phase[k]
                c = math.cos(arg)
                sn = math.sin(arg)
                p = cr[s, k] * c - ci[s, k] * sn
                q = cr[s, k] * sn + ci[s, k] * c
                x += p
                v -= omega[k] * q
                a -= omega[k] * omega[k] * p
            out[j, s, 0] = x
            out[j, s, 1] = v
            out[j, s, 2] = a


@dataclass(frozen=True)
class SeaSpec:
    """A short-term sea state and how to realise it.

    Attributes
    ----------
    seed : int
        Seed of the ``numpy.random.Generator`` drawing phases and frequencies (>= 0).
    hs, tp : float, optional
        Significant wave height [m] and peak period [s], full scale; default the
        representative values of ``sea_state``.
    sea_state : int, optional
        WMO sea-state code 0-9 (:mod:`cditm.sea.states`).
    spectrum : str
        ``"jonswap"`` (default) or ``"pm"`` (Pierson-Moskowitz).
    gamma : float, optional
        JONSWAP peak enhancement; default the DNV-RP-C205 rule (:func:`spectra.dnv_gamma`).
    heading : float, optional
        Wave heading relative to the bow [deg] (0 following, 90 beam, 180 head); default 90
        (beam seas, the paper's roll-dominated case) or the RAO table's only heading.
    froude_scale : float
        Full-scale / model length ratio lambda (1: full scale).
    n_components : int
        Number of harmonic components (frequency bins), default :data:`DEFAULT_COMPONENTS`.
    ramp : float, optional
        Length of the start-up ramp [s] in the simulation's time (model scale); default
        :data:`RAMP_PERIODS` peak periods; 0 turns it off.
    """

    seed: int
    hs: float | None = None
    tp: float | None = None
    sea_state: int | None = None
    spectrum: str = "jonswap"
    gamma: float | None = None
    heading: float | None = None
    froude_scale: float = 1.0
    n_components: int = 0  # 0: DEFAULT_COMPONENTS
    ramp: float | None = None

    def __post_init__(self) -> None:
        if self.n_components == 0 and not isinstance(self.n_components, bool):
            object.__setattr__(self, "n_components", DEFAULT_COMPONENTS)
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"seed={self.seed!r} must be an integer >= 0")
        if self.spectrum not in SPECTRA:
            raise ConfigError(f"spectrum={self.spectrum!r} is not one of {', '.join(SPECTRA)}")
        if self.sea_state is not None:
            hs, tp = sea_state_parameters(self.sea_state, self.hs, self.tp)
            object.__setattr__(self, "hs", hs)
            object.__setattr__(self, "tp", tp)
        if self.hs is None or self.tp is None:
            raise ConfigError("give a sea state (--sea-state) or both Hs (--hs) and Tp (--tp)")
        spectra._check(float(self.hs), float(self.tp))
        if self.gamma is not None and self.spectrum == "pm":
            raise ConfigError("gamma applies to the JONSWAP spectrum, not to 'pm'")
        if self.gamma is not None and not 1.0 <= self.gamma <= 7.0:
            raise ConfigError(f"gamma={self.gamma!r} is out of range; allowed: [1, 7] "
                              f"(DNV-RP-C205 3.5.5.5)")
        if self.heading is not None:
            if not math.isfinite(self.heading):
                raise ConfigError(f"heading={self.heading!r} deg must be finite")
            object.__setattr__(self, "heading", self.heading % 360.0)
        froude_time_factor(self.froude_scale)
        if not self.froude_scale >= 1.0:
            raise ConfigError(f"froude_scale={self.froude_scale!r} is out of range; allowed: "
                              f">= 1 (full-scale length / model length)")
        n = self.n_components
        if isinstance(n, bool) or not isinstance(n, int) or not 8 <= n <= MAX_COMPONENTS:
            raise ConfigError(f"n_components={n!r} must be an integer in [8, {MAX_COMPONENTS}]")
        if self.ramp is not None and (isinstance(self.ramp, bool)
                                      or not isinstance(self.ramp, (int, float))
                                      or not (math.isfinite(self.ramp) and self.ramp >= 0)):
            raise ConfigError(f"ramp={self.ramp!r} s is out of range; allowed: >= 0 s "
                              f"(0: no ramp)")

    @property
    def ramp_used(self) -> float:
        """Ramp length [s] at model scale (:data:`RAMP_PERIODS` peak periods by default)."""
        if self.ramp is not None:
            return float(self.ramp)
        return RAMP_PERIODS * float(self.tp) / math.sqrt(self.froude_scale)

    @property
    def gamma_used(self) -> float:
        """Peak enhancement actually used (1 for Pierson-Moskowitz)."""
        if self.spectrum == "pm":
            return 1.0
        return self.gamma if self.gamma is not None else spectra.dnv_gamma(self.hs, self.tp)

    def density(self, omega: np.ndarray) -> np.ndarray:
        """Wave spectrum [m^2 s/rad] at full-scale ``omega`` [rad/s]."""
        if self.spectrum == "pm":
            return spectra.pierson_moskowitz(omega, self.hs, self.tp)
        return spectra.jonswap(omega, self.hs, self.tp, self.gamma_used)


def smooth_ramp(t: np.ndarray, length: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """C2 start-up ramp and its first two time derivatives at ``t`` [s].

    ``r(s) = s^3 (10 - 15 s + 6 s^2)`` for ``s = t / length`` in [0, 1], 1 after: the quintic
    "smootherstep" whose first and second derivatives vanish at both ends, so a motion
    multiplied by it starts from rest with zero rate and acceleration and joins the
    stationary motion without a jump in acceleration. ``r' = 30 s^2 (1 - s)^2 / length``,
    ``r'' = 60 s (1 - s) (1 - 2 s) / length^2``. ``length = 0``: ``r = 1``.
    """
    t = np.asarray(t, dtype=float)
    if length <= 0:
        return np.ones_like(t), np.zeros_like(t), np.zeros_like(t)
    x = np.clip(t / length, 0.0, 1.0)
    r = x**3 * (10.0 - 15.0 * x + 6.0 * x * x)
    dr = 30.0 * x * x * (1.0 - x) ** 2 / length
    ddr = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / length**2
    return r, dr, ddr


def frequency_grid(spec: SeaSpec) -> np.ndarray:
    """Dense full-scale grid [rad/s] over the band holding all but :data:`BAND_TAIL` of the
    wave energy at each end (:data:`GRID_POINTS` points)."""
    w_lo, w_hi = spectra.energy_band(spec.hs, spec.tp, spec.gamma_used, tail=BAND_TAIL)
    return np.linspace(w_lo, w_hi, GRID_POINTS)


def equal_energy_bins(omega: np.ndarray, weight: np.ndarray, n: int) -> np.ndarray:
    """Edges (``n + 1``) of ``n`` bins holding equal shares of ``weight`` on ``omega``."""
    from scipy import integrate

    cum = integrate.cumulative_trapezoid(weight, omega, initial=0.0)
    cum /= cum[-1]
    # strictly increasing for the inverse interpolation: a flat stretch gets a tiny slope
    cum = np.maximum.accumulate(cum + 1e-12 * np.linspace(0.0, 1.0, cum.size))
    cum /= cum[-1]
    return np.interp(np.linspace(0.0, 1.0, n + 1), cum, omega)


@dataclass(frozen=True)
class IrregularMotion:
    """Excitation: ship motion of a vessel in an irregular sea (module docstring).

    Build with :meth:`from_sea`. Attributes hold model-scale components: ``omega`` [rad/s],
    ``phase`` [rad], wave amplitudes ``amplitude`` [m] and the complex coefficients
    ``coef[s, k]`` of slot ``s`` of :data:`SLOTS` (rad, or m for translations); ``ramp`` [s]
    the start-up ramp at model scale; ``roll_damping`` the (equivalent) roll damping ratio
    the parametric vessel was linearised to (None for a RAO table).
    """

    spec: SeaSpec
    vessel: Any
    heading: float
    omega: np.ndarray = field(repr=False)
    phase: np.ndarray = field(repr=False)
    amplitude: np.ndarray = field(repr=False)
    coef: np.ndarray = field(repr=False)
    ramp: float = 0.0
    roll_damping: float | None = None

    @classmethod
    def from_sea(cls, spec: SeaSpec, vessel: ParametricVessel | RAOTable | None = None
                 ) -> IrregularMotion:
        """Draw the components of ``spec`` for ``vessel`` (default :class:`ParametricVessel`).

        The parametric vessel's roll damping is first linearised for this sea state and
        heading (:meth:`ParametricVessel.equivalent_roll_damping`); then the bins are laid
        for equal energy of the wave and of each response (module docstring).
        """
        vessel = vessel or ParametricVessel()
        heading = spec.heading
        if heading is None:
            heading = (vessel.default_heading() if isinstance(vessel, RAOTable) else None)
            heading = 90.0 if heading is None else heading
        grid = frequency_grid(spec)
        density = spec.density(grid)
        zeta = None
        kwargs: dict[str, Any] = {}
        if hasattr(vessel, "equivalent_roll_damping"):
            zeta = vessel.equivalent_roll_damping(grid, density, heading)
            kwargs["roll_damping"] = zeta
        weight = density / max(float(np.trapezoid(density, grid)), 1e-300)
        for z in vessel.rao(grid, heading, **kwargs).values():
            resp = np.abs(z) ** 2 * density
            var = float(np.trapezoid(resp, grid))
            if var > 0:
                weight = weight + resp / var
        rng = np.random.default_rng(spec.seed)
        n = spec.n_components
        edges = equal_energy_bins(grid, weight, n)
        dw = np.diff(edges)
        w_full = edges[:-1] + dw * rng.uniform(0.0, 1.0, n)
        phase = rng.uniform(0.0, 2.0 * math.pi, n)
        amp_full = np.sqrt(2.0 * spec.density(w_full) * dw)
        raos = vessel.rao(w_full, heading, **kwargs)
        if isinstance(vessel, RAOTable):
            lo, hi = vessel.omega_range
            s = spec.density(w_full) * dw
            outside = float(s[(w_full < lo) | (w_full > hi)].sum() / max(s.sum(), 1e-300))
            if outside > 0.01:
                warnings.warn(
                    f"RAO table {vessel.source} covers {lo:g}-{hi:g} rad/s; {100 * outside:.1f} % "
                    f"of the wave energy lies outside it and is taken with zero response",
                    stacklevel=2)
        scale = spec.froude_scale
        coef = np.zeros((len(SLOTS), n), dtype=complex)
        for dof in DOFS:
            if dof in raos:
                factor = 1.0 if DOF_SLOT[dof][0] == "angles" else 1.0 / scale
                coef[_SLOT_INDEX[DOF_SLOT[dof]]] = amp_full * raos[dof] * factor
        omega = w_full * math.sqrt(scale)
        return cls(spec, vessel, float(heading), omega, phase, amp_full / scale, coef,
                   spec.ramp_used, zeta)

    @property
    def period(self) -> float:
        """Peak period at model scale [s]."""
        return self.spec.tp / math.sqrt(self.spec.froude_scale)

    @property
    def settled(self) -> float:
        """When the start is over [s]: the end of the ramp, and at least one peak period."""
        return max(self.ramp, self.period)

    @property
    def active_slots(self) -> tuple[int, ...]:
        return tuple(s for s in range(len(SLOTS)) if np.any(self.coef[s] != 0))

    def autocorrelation(self, lags: np.ndarray, slot: int = 1) -> np.ndarray:
        """Normalised autocorrelation of slot ``slot`` (default roll) at ``lags`` [s].

        The ensemble value over the random phases for the drawn frequencies, ``R(tau) =
        sum |c_k|^2 cos(w_k tau) / sum |c_k|^2``: what the finite set of components makes of
        the record's memory (a true Gaussian sea's autocorrelation decays to zero; a sum of
        ``N`` components keeps a floor of about ``1 / sqrt(2 N_eff)``).
        """
        p = np.abs(self.coef[slot]) ** 2
        lags = np.ascontiguousarray(lags, dtype=float)
        n = lags.size
        h = (lags[-1] - lags[0]) / (n - 1) if n > 1 else 0.0
        out = np.empty((n, 1, 3))
        zero = np.zeros((1, p.size))
        if n > 1 and h > 0 and np.max(np.abs(lags - (lags[0] + h * np.arange(n)))) < 1e-9:
            _sum_uniform(lags[0], h, n, self.omega, np.zeros(p.size), p[None, :], zero, out)
        else:
            _sum_direct(lags, self.omega, np.zeros(p.size), p[None, :], zero, out)
        return out[:, 0, 0] / p.sum()

    def wave_elevation(self, t: np.ndarray) -> np.ndarray:
        """Wave elevation at the ship origin [m] (model scale), by a direct sum of cosines.

        Without the ramp (the ramp applies to the ship motion)."""
        t = np.asarray(t, dtype=float)
        return np.cos(np.multiply.outer(t, self.omega) + self.phase) @ self.amplitude

    def sample(self, t: np.ndarray) -> ShipMotion:
        """Ship motion at times ``t`` [s] (vectorised, compiled), ramped up from rest.

        During the ramp the stationary motion ``y`` is multiplied by :func:`smooth_ramp`
        ``r``; rates and accelerations are the exact ones of the product, ``r y' + r' y`` and
        ``r y'' + 2 r' y' + r'' y``.
        """
        t = np.ascontiguousarray(t, dtype=float)
        motion = ShipMotion.zeros(t)
        slots = self.active_slots
        if not slots or t.size == 0:
            return motion
        cr = np.ascontiguousarray(self.coef[list(slots)].real)
        ci = np.ascontiguousarray(self.coef[list(slots)].imag)
        out = np.empty((t.size, len(slots), 3))
        n = t.size
        h = (t[-1] - t[0]) / (n - 1) if n > 1 else 0.0
        uniform = n > 1 and h > 0 and np.max(np.abs(t - (t[0] + h * np.arange(n)))) < 1e-9
        if uniform:
            _sum_uniform(t[0], h, n, self.omega, self.phase, cr, ci, out)
        else:
            _sum_direct(t, self.omega, self.phase, cr, ci, out)
        if self.ramp > 0 and t.min() < self.ramp:
            r, dr, ddr = smooth_ramp(t, self.ramp)
            y, dy, ddy = out[:, :, 0].copy(), out[:, :, 1].copy(), out[:, :, 2]
            out[:, :, 0] = r[:, None] * y
            out[:, :, 1] = r[:, None] * dy + dr[:, None] * y
            out[:, :, 2] = r[:, None] * ddy + 2.0 * dr[:, None] * dy + ddr[:, None] * y
        for col, s in enumerate(slots):
            if s < 3:
                motion.angles[:, s], motion.rates[:, s], motion.accels[:, s] = out[:, col].T
            else:
                motion.position[:, s - 3], motion.velocity[:, s - 3], \
                    motion.acceleration[:, s - 3] = out[:, col].T
        return motion

    def describe(self) -> dict[str, float | int | str]:
        sp = self.spec
        where = f"sea state {sp.sea_state} " if sp.sea_state is not None else ""
        name = "JONSWAP" if sp.spectrum == "jonswap" else "Pierson-Moskowitz"
        gamma = f" gamma {sp.gamma_used:.3g}" if sp.spectrum == "jonswap" else ""
        scale = f", Froude scale 1:{sp.froude_scale:g}" if sp.froude_scale != 1 else ""
        out: dict[str, float | int | str] = {
            "excitation": "irregular",
            "label": f"irregular {where}(Hs {sp.hs:g} m, Tp {sp.tp:g} s), {name}{gamma}, "
                     f"heading {self.heading:g} deg{scale}, seed {sp.seed}",
            "seed": sp.seed,
            "sea_state": -1 if sp.sea_state is None else sp.sea_state,
            "hs_m": sp.hs, "tp_s": sp.tp, "spectrum": sp.spectrum, "gamma": sp.gamma_used,
            "heading_deg": self.heading, "froude_scale": sp.froude_scale,
            "n_components": sp.n_components, "ramp_s": self.ramp,
            "omega_min_rad_s": float(self.omega.min()), "omega_max_rad_s": float(self.omega.max()),
        }
        out.update(self.vessel.describe())
        if self.roll_damping is not None:
            out["vessel_roll_damping_equivalent"] = self.roll_damping
        return out
