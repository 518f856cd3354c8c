"""Winch-driven taglines (eqs. 22-23, model.md section 5): law, outputs, band and slack events.

Each tagline is an elastic rope of stiffness ``k`` (``k_tagline``) that cannot push, wound on a
winch drum of radius ``r``. Winding in ``q`` [rad] shortens its unstretched length by ``r q``, so
the tension is (eq. 23)::

    |F_k| = max(0, k (r q_k + (L_k - L_ks) + F_ks / k))

with ``L_ks`` the static tagline length and ``F_ks / k`` the pre-stretch (eq. 23's Delta L_is),
chosen so that at rest (``q = 0``, ``L = L_ks``) the tension is the statics' F_ks exactly. The
winch obeys eq. 22, ``J q'' + c q' + r |F_k| = tau_k``, ``q`` positive hauling in.

Controllers (compiled in :func:`cditm.dynamics.law_state_derivatives`)
------------------------------------------------------------------------
Both drive the winch through a load-compensated speed loop, the model of the rig's
proportional valve on a hydraulic motor (Section V): ``tau = r |F| + c q' + J w_b (q'_cmd - q')``
clipped to ``+-winch_tau_max`` (``w_b`` = ``winch_speed_bw``), so the winch follows its speed
command with a first-order lag ``1/w_b`` until the torque saturates. The line-speed command
``r q'_cmd = -(dL/dt + (w_T / k) e)``, clipped to ``+-winch_v_max``, follows the payload and
removes the tension error ``e`` at the tension-loop bandwidth ``w_T`` (``winch_tension_bw``).

``winch-deadband`` (also ``winch``)
    The rig's control: the valve is closed while the tension is inside the eq. 24 band
    ``[F_s - delta, F_s + delta]``; outside, ``e`` is the excursion beyond the band edge.
``winch-tracking``
    Tension tracking of the eq. 24 damping command: ``e = |F| - F_ref``,
    ``F_ref = F_s + clip(c_damp dL/dt, -delta, delta)``.

Outputs per winch: angle, speed, line speed, torque, mechanical power = tension x paid-out
speed ``= -|F| r q'`` (positive while the rope pulls line off the drum and drives the winch,
negative while the winch hauls in against the tension), stretch and reference tension; band
adherence (time outside the band, worst excursion) and slack events (``stretch < 0``), with
their start and end interpolated between output samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cditm import dynamics as dyn
from cditm import metrics
from cditm.config import Config
from cditm.statics import TAGLINES, Statics, solve_statics

CONTROLS = {"deadband": dyn.LAW_WINCH_DEADBAND, "tracking": dyn.LAW_WINCH_TRACKING}
WINCH_PARAMS = ("winch_r", "winch_J", "winch_c", "k_tagline", "winch_speed_bw",
                "winch_tension_bw", "winch_v_max", "winch_tau_max")
STEP_SAFETY = 0.5  # RK4 step <= STEP_SAFETY / fastest rate (stability limit is ~2.8)
# The dead-band valve switches the speed command at the band edge, a discontinuity that a
# fixed-step RK4 crosses at first order. Measured against dt = 0.05 ms (Table 1, 30 s): at
# 3.3 ms the swing is off by up to 0.29 deg and T2 by 3.1 N; at 2 ms by 0.18 deg and 1.7 N;
# at 1 ms by 0.07 deg and 1.0 N. 2 ms keeps a run within 7x the ideal law's cost; pass a
# smaller ``dt`` for converged dead-band tensions.
DEADBAND_MAX_DT = 0.002  # [s]


@dataclass(frozen=True)
class WinchLaw:
    """Winch-driven taglines with controller ``control`` (``deadband`` or ``tracking``)."""

    control: str
    config: Config = field(repr=False)
    statics: Statics = field(repr=False)

    @classmethod
    def from_config(cls, config: Config, control: str) -> WinchLaw:
        return cls(control=control, config=config, statics=solve_statics(config))

    @property
    def name(self) -> str:  # type: ignore[override]
        return f"winch-{self.control}"

    @property
    def code(self) -> int:  # type: ignore[override]
        return CONTROLS[self.control]

    n_states = 6  # q_1..q_3 [rad], q_1'..q_3' [rad/s]

    @property
    def uses_taglines(self) -> bool:
        return True

    def law_parameters(self) -> np.ndarray:
        c = self.config
        p = np.zeros(dyn.N_WINCH_PARAMS)
        p[:8] = [getattr(c, n) for n in WINCH_PARAMS]
        p[dyn.W_LS - dyn.P_LAW:dyn.W_LS - dyn.P_LAW + 3] = self.statics.lengths
        p[dyn.W_ES - dyn.P_LAW:dyn.W_ES - dyn.P_LAW + 3] = self.statics.F_s / c.k_tagline
        return p

    def initial_states(self, statics: Statics | None, lengths0: np.ndarray) -> np.ndarray:
        """Winch angles that give every tagline its pre-tension at t = 0, at rest.

        Eq. 23 with ``r q0 = L_s - L(0)``: the unstretched length is set for the actual
        starting pose (an initial swing or a tilted deck), so the run starts with ``F_ks``
        instead of the rest pose's stretch applied to another length.
        """
        y0 = np.zeros(self.n_states)
        y0[:3] = (self.statics.lengths - lengths0) / self.config.winch_r
        return y0

    def describe(self) -> dict[str, float | str]:
        out: dict[str, float | str] = {"law": self.name, "control": self.control}
        out |= {n: float(getattr(self.config, n)) for n in WINCH_PARAMS}
        return out


def fastest_rate(params: np.ndarray, code: int) -> float:
    """Fastest time scale of the winch model [1/s], to choose a stable RK4 step.

    The largest of: the rope mode against a winch that feels it (saturated torque) and up to
    three taglines on the payload, ``sqrt(k (r^2 / J + 3 / m))``; the speed loop ``w_b``; the
    tension loop ``w_T``; the friction ``c / J``; for tracking, the eq. 24 damping ``c_damp / m``.
    """
    k, r, inertia, mass = params[dyn.W_K], params[dyn.W_R], params[dyn.W_J], params[dyn.P_M]
    rates = [
        math.sqrt(k * (r * r / inertia + 3.0 / mass)),
        params[dyn.W_SPEED_BW],
        params[dyn.W_TENSION_BW],
        params[dyn.W_C] / inertia,
    ]
    if code == dyn.LAW_WINCH_TRACKING:
        rates.append(params[dyn.P_C] / mass)
    return max(rates)


# name pattern: (unit, description); one variable per tagline k = 1..3
WINCH_VARIABLES: dict[str, tuple[str, str]] = {
    "q{k}": ("deg", "winch {t} angle, hauling in positive (eq. 22)"),
    "dq{k}": ("deg/s", "winch {t} speed, hauling in positive"),
    "v_line{k}": ("m/s", "tagline {t} line speed at the drum, r q', hauling in positive"),
    "tau{k}": ("N m", "winch {t} torque (eq. 22)"),
    "P_winch{k}": ("W", "winch {t} mechanical power, tension x paid-out speed (negative: the "
                        "winch hauls in against the tension)"),
    "stretch{k}": ("m", "tagline {t} stretch, eq. 23's bracket (negative: slack)"),
    "T_ref{k}": ("N", "tension winch {t}'s controller drives toward"),
}


def winch_variables(states: np.ndarray, obs: np.ndarray, r: float
                    ) -> tuple[dict[str, np.ndarray], dict[str, tuple[str, str]]]:
    """Output variables of the winches (edge units) and their units."""
    data: dict[str, np.ndarray] = {}
    units: dict[str, tuple[str, str]] = {}
    for k in range(3):
        q = states[:, dyn.Y_Q + k]
        w = states[:, dyn.Y_W + k]
        tension = obs[:, dyn.OBS_T + k]
        values = {
            "q": np.degrees(q), "dq": np.degrees(w), "v_line": r * w,
            "tau": obs[:, dyn.OBS_TAU + k], "P_winch": -tension * r * w,
            "stretch": obs[:, dyn.OBS_STRETCH + k], "T_ref": obs[:, dyn.OBS_TREF + k],
        }
        for pattern, (unit, text) in WINCH_VARIABLES.items():
            name = pattern.format(k=k + 1)
            data[name] = values[pattern[:-3]] + 0.0
            units[name] = (unit, text.format(t=TAGLINES[k]))
    return data, units


def below_zero_intervals(t: np.ndarray, x: np.ndarray) -> list[tuple[float, float, bool]]:
    """``(start, end, ended)`` [s] of each interval where the sampled ``x < 0``.

    Edges are the zero crossings interpolated linearly between the bracketing samples (exact
    to second order in the output interval); ``ended`` is False if the run stops inside it.
    """
    neg = x < 0.0
    out: list[tuple[float, float, bool]] = []
    for a, b in metrics.intervals(np.arange(t.size, dtype=float), neg):
        i, j = int(a), int(b)
        start = t[0] if i == 0 else _crossing(t, x, i - 1)
        ended = j < t.size - 1
        end = _crossing(t, x, j) if ended else t[-1]
        out.append((float(start), float(end), ended))
    return out


def _crossing(t: np.ndarray, x: np.ndarray, i: int) -> float:
    """Zero crossing of ``x`` between samples ``i`` and ``i + 1``."""
    return float(t[i] + x[i] * (t[i + 1] - t[i]) / (x[i] - x[i + 1]))


def _clipped_time(spans: list[tuple[float, float, bool]], lo: float, hi: float) -> float:
    return float(sum(max(0.0, min(e, hi) - max(s, lo)) for s, e, _ in spans))


def winch_report(t: np.ndarray, data: dict[str, np.ndarray], statics: Statics,
                 window: tuple[float, float]) -> dict[str, Any]:
    """Band adherence, slack events and the winch duty (JSON-ready).

    Band adherence and duty (peak and RMS of torque, speed and power) are over the evaluation
    ``window``; slack events over the whole run.
    """
    mask = metrics.window_mask(t, *window)
    band: dict[str, Any] = {}
    duty: dict[str, Any] = {}
    slack: list[dict[str, Any]] = []
    for k in range(3):
        tension = data[f"T{k + 1}"]
        lo = statics.F_s[k] - statics.delta[k]
        hi = statics.F_s[k] + statics.delta[k]
        margin = np.minimum(tension - lo, hi - tension)  # < 0 outside the band
        spans = below_zero_intervals(t, margin)
        excursion = np.maximum(tension[mask] - hi, lo - tension[mask])
        band[TAGLINES[k]] = {
            "band_N": [float(lo), float(hi)],
            "time_outside_s": _clipped_time(spans, *window),
            "fraction_outside": (_clipped_time(spans, *window) / (window[1] - window[0])
                                 if window[1] > window[0] else 0.0),
            "worst_excursion_N": float(max(0.0, excursion.max())) if excursion.size else 0.0,
            "max_above_N": float(tension[mask].max() - hi) if mask.any() else 0.0,
            "max_below_N": float(lo - tension[mask].min()) if mask.any() else 0.0,
        }
        w = np.radians(data[f"dq{k + 1}"][mask])
        entry: dict[str, Any] = {}
        for key, x in (("torque_Nm", data[f"tau{k + 1}"][mask]), ("speed_rad_s", w),
                       ("line_speed_m_s", data[f"v_line{k + 1}"][mask]),
                       ("power_W", data[f"P_winch{k + 1}"][mask])):
            entry[key] = {"peak": float(np.max(np.abs(x))) if x.size else 0.0,
                          "rms": float(np.sqrt(np.mean(x * x))) if x.size else 0.0}
        duty[TAGLINES[k]] = entry
        for s, e, ended in below_zero_intervals(t, data[f"stretch{k + 1}"]):
            slack.append({"tagline": TAGLINES[k], "start_s": s, "end_s": e,
                          "duration_s": e - s, "retensioned": ended})
    slack.sort(key=lambda ev: ev["start_s"])
    return {"band": band, "duty": duty, "slack_events": slack}


def slack_warnings(report: dict[str, Any]) -> list[str]:
    """One line per tagline that went slack."""
    lines = []
    for name in TAGLINES:
        events = [ev for ev in report["slack_events"] if ev["tagline"] == name]
        if not events:
            continue
        first = events[0]
        total = sum(ev["duration_s"] for ev in events)
        open_ = "" if events[-1]["retensioned"] else "; still slack at the end of the run"
        lines.append(
            f"tagline {name} went slack {len(events)} time(s), {total:.3g} s in all; first at "
            f"t={first['start_s']:.4f} s for {first['duration_s']:.3g} s{open_}"
        )
    return lines
