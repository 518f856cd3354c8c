"""Tagline and winch sizing (``cditm size``): the smallest pre-tension and band that do the job.

For a set of scenarios (regular roll amplitudes, regular pitch amplitudes at one period, and
irregular WMO sea states of one seed, optionally Froude-scaled to the rig) and an allowed
crane-frame swing, find the smallest pre-tension ``F1s`` and threshold ``delta1``
(``F2s, F3s, delta2, delta3`` from the statics, model.md section 5) such that, in every
scenario, under a winch law:

* no tagline goes slack, and
* the crane-frame swing ``|psi_i|``, ``|psi_o|`` stays within the limits,

both over the evaluation window (after one excitation period, the peak period of a sea state;
the start from rest is an artificial transient). Then report the winch torque, speed and power
that design requires, peak and RMS per tagline, the worst over the scenarios: what a motor must
deliver.

Search: for each ``delta1`` of a grid, a coarse grid of ``F1s`` (``delta1 < F1s``, so the band
stays above zero), then bisection between the last infeasible and the first feasible value.
This assumes feasibility does not come and go within one coarse cell (slack gets rarer with
``F1s``; the swing grows with ``F1s``, paper Fig. 6). The chosen design is the smallest ``F1s``,
then the smallest ``delta1``. When nothing searched is feasible, the report says so and gives
the smallest swing any searched design reached, and the swing without CDITM for reference.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cditm.config import Config
from cditm.errors import CditmError, ConfigError
from cditm.excitation import RegularMotion


@dataclass(frozen=True)
class Scenario:
    """One ship motion of the scenario set: regular amplitudes [deg] or a WMO sea state."""

    pitch: float
    roll: float
    sea_state: int | None = None

    @property
    def label(self) -> str:
        if self.sea_state is not None:
            return f"sea state {self.sea_state}"
        return f"pitch {self.pitch:g}/roll {self.roll:g} deg"

    def as_dict(self) -> dict[str, Any]:
        return {"label": self.label, "pitch": self.pitch, "roll": self.roll,
                "sea_state": self.sea_state}


@dataclass(frozen=True)
class SizingSpec:
    """What to size for. Angles [deg], forces [N], times [s]."""

    roll_max: float = 8.0
    roll_step: float = 2.0
    pitch_max: float = 0.0
    pitch_step: float = 2.0
    period: float | None = None
    psi_i_max: float = 8.0
    psi_o_max: float = 3.0
    f1s_min: float = 5.0
    f1s_max: float = 60.0
    delta_min: float = 4.0
    delta_max: float = 24.0
    delta_step: float = 4.0
    coarse: int = 8
    bisect: int = 5
    periods: float = 3.0
    law: str = "winch"
    sea_states: tuple[int, ...] = ()
    seed: int = 1
    froude_scale: float = 1.0

    def __post_init__(self) -> None:
        self._check_values()
        if self.roll_max == 0.0 and self.pitch_max == 0.0 and not self.sea_states:
            raise ConfigError("size: no scenario (roll-max and pitch-max are both 0 and no "
                              "--sea-state is given)")
        if self.sea_states:  # fail now, not in the middle of the search
            from cditm.sea.irregular import SeaSpec

            for s in self.sea_states:
                SeaSpec(seed=self.seed, sea_state=s, froude_scale=self.froude_scale)
        if not self.law.startswith("winch"):
            raise ConfigError(f"size: law {self.law!r} is not a winch law (winch, "
                              f"winch-deadband, winch-tracking)")

    def _check(self, name: str, ok: bool, what: str) -> None:
        value = getattr(self, name)
        if isinstance(value, bool) or not ok:
            raise ConfigError(f"size option {name.replace('_', '-')}={value!r} {what}")

    def _check_values(self) -> None:
        """Every numeric option in its range; one-line errors naming the option."""
        for name in ("roll_max", "pitch_max"):
            v = getattr(self, name)
            self._check(name, math.isfinite(v) and 0.0 <= v <= 45.0,
                        "deg must be in [0, 45] deg")
        self._check("delta_min", math.isfinite(self.delta_min) and self.delta_min >= 0.0,
                    "N must be finite and >= 0 N")
        for name in ("roll_step", "pitch_step", "psi_i_max", "psi_o_max", "f1s_min",
                     "delta_step", "periods"):
            v = getattr(self, name)
            self._check(name, math.isfinite(v) and v > 0.0, "must be finite and > 0")
        if self.period is not None:
            self._check("period", math.isfinite(self.period) and self.period > 0,
                        "must be > 0 s")
        self._check("f1s_max", math.isfinite(self.f1s_max) and self.f1s_max > self.f1s_min,
                    f"N must be finite and > f1s-min={self.f1s_min:g} N")
        self._check("delta_max",
                    math.isfinite(self.delta_max) and self.delta_max >= self.delta_min,
                    f"N must be finite and >= delta-min={self.delta_min:g} N")
        self._check("coarse", self.coarse >= 2, "must be >= 2")
        self._check("bisect", 0 <= self.bisect <= 30, "must be in [0, 30]")

    def scenarios(self) -> list[Scenario]:
        """Regular roll, then regular pitch amplitudes [deg], then irregular sea states."""
        out = [Scenario(0.0, a) for a in _amplitudes(self.roll_max, self.roll_step)]
        out += [Scenario(a, 0.0) for a in _amplitudes(self.pitch_max, self.pitch_step)]
        out += [Scenario(0.0, 0.0, s) for s in self.sea_states]
        return out


    def deltas(self) -> list[float]:
        n = math.floor((self.delta_max - self.delta_min) / self.delta_step + 1e-9)
        return [self.delta_min + i * self.delta_step for i in range(n + 1)]


def _amplitudes(top: float, step: float) -> list[float]:
    if top <= 0.0:
        return []
    n = math.ceil(top / step - 1e-9)
    return [min(top, step * (i + 1)) for i in range(n)]


def _run(config: Config, law: str, scenario: Scenario, spec: SizingSpec) -> Any:
    """Simulate one scenario for ``periods`` evaluated periods after a settling one."""
    from cditm.simulate import simulate

    if scenario.sea_state is None:
        c = config.replace(theta1x_amp=scenario.pitch, theta1y_amp=scenario.roll)
        excitation: Any = RegularMotion.from_config(c)
    else:
        from cditm.sea.irregular import IrregularMotion, SeaSpec

        c = config
        excitation = IrregularMotion.from_sea(SeaSpec(
            seed=spec.seed, sea_state=scenario.sea_state, froude_scale=spec.froude_scale))
    t_end = _t_end(excitation.period, spec.periods)
    return simulate(c, law=law, t_end=t_end, excitation=excitation, sample_dt=0.01)


def _t_end(period: float, periods: float) -> float:
    return round(period * (periods + 1.0) / 0.01) * 0.01


#: Winch duty figures of a winch law's metrics (``<law>_duty_<tagline>_<figure>_peak|rms``).
DUTY_FIGURES = ("torque_Nm", "speed_rad_s", "line_speed_m_s", "power_W")


def _infeasible(f1s: float, delta1: float, reason: str) -> dict[str, Any]:
    return {"feasible": False, "reason": reason, "F1s": f1s, "delta1": delta1}


@dataclass
class _Worst:
    """The worst over the scenarios of one design: swing, slack events, winch duty."""

    psi_i: float = 0.0
    psi_o: float = 0.0
    slack: int = 0
    duty: dict[str, dict[str, dict[str, float]]] = field(default_factory=dict)

    def add(self, result: Any) -> None:
        m = result.metrics()
        self.psi_i = max(self.psi_i, m.swing["psi_i"].peak)
        self.psi_o = max(self.psi_o, m.swing["psi_o"].peak)
        # slack events are not metrics (a list of intervals): the law's own report
        self.slack += sum(1 for ev in result.law_report["slack_events"]
                          if ev["end_s"] > result.window[0])
        prefix = f"{result.tension_law.report_key}_duty"
        for name in result.tagline_names:
            d = self.duty.setdefault(name, {})
            for key in DUTY_FIGURES:
                cur = d.setdefault(key, {"peak": 0.0, "rms": 0.0})
                for stat in ("peak", "rms"):
                    cur[stat] = max(cur[stat], m.extras[f"{prefix}_{name}_{key}_{stat}"])

    def reasons(self, spec: SizingSpec) -> list[str]:
        out = []
        if self.slack:
            out.append(f"{self.slack} slack event(s)")
        if self.psi_i > spec.psi_i_max:
            out.append(f"|psi_i| {self.psi_i:.3f} > {spec.psi_i_max:g} deg")
        if self.psi_o > spec.psi_o_max:
            out.append(f"|psi_o| {self.psi_o:.3f} > {spec.psi_o_max:g} deg")
        return out


def evaluate(config: Config, spec: SizingSpec, f1s: float, delta1: float) -> dict[str, Any]:
    """Run every scenario for one design; feasibility, worst swing and winch duty."""
    period = spec.period or config.period
    try:
        c = config.replace(F1s=f1s, delta1=delta1, F2s=None, F3s=None, delta2=None,
                           delta3=None, period=period)
    except CditmError as exc:
        return _infeasible(f1s, delta1, str(exc))
    worst = _Worst()
    for scenario in spec.scenarios():
        try:
            r = _run(c, spec.law, scenario, spec)
        except CditmError as exc:
            return _infeasible(f1s, delta1, str(exc))
        if not r.success:
            return _infeasible(f1s, delta1, r.message)
        worst.add(r)
    reasons = worst.reasons(spec)
    return {
        "feasible": not reasons, "reason": "; ".join(reasons) or "ok", "F1s": f1s,
        "delta1": delta1, "statics_N": r.statics.as_dict(), "psi_i_max_deg": worst.psi_i,
        "psi_o_max_deg": worst.psi_o, "slack_events": worst.slack, "duty": worst.duty,
    }


@dataclass
class _Search:
    """The state of :func:`size`'s search: runs made, best design, closest infeasible one."""

    config: Config
    spec: SizingSpec
    runs: int = 0
    best: dict[str, Any] | None = None
    closest: dict[str, Any] | None = None

    def evaluate(self, f1s: float, delta1: float) -> dict[str, Any]:
        ev = evaluate(self.config, self.spec, f1s, delta1)
        self.runs += 1
        return ev

    def delta(self, delta1: float) -> dict[str, Any]:
        """The smallest feasible F1s for ``delta1``: coarse grid, then bisection."""
        spec = self.spec
        lo_f = max(spec.f1s_min, delta1 * 1.0001)
        if lo_f >= spec.f1s_max:
            return {"delta1": delta1, "F1s_min": None,
                    "note": f"delta1 >= f1s-max={spec.f1s_max:g} N"}
        found, prev = self._coarse(np.linspace(lo_f, spec.f1s_max, spec.coarse), delta1)
        if found is not None and prev is not None:
            found = self._bisect(prev, found, delta1)
        if found is not None and (self.best is None or found["F1s"] < self.best["F1s"] - 1e-9):
            self.best = found
        return {"delta1": delta1, "F1s_min": found["F1s"] if found else None,
                "note": "ok" if found else "no feasible F1s in the searched range"}

    def _coarse(self, grid: np.ndarray, delta1: float
                ) -> tuple[dict[str, Any] | None, float | None]:
        """The first feasible design of ``grid`` and the grid value before it."""
        prev = None
        for f in grid:
            ev = self.evaluate(float(f), delta1)
            if "psi_i_max_deg" in ev and (self.closest is None or _swing_excess(
                    ev, self.spec) < _swing_excess(self.closest, self.spec)):
                self.closest = ev
            if ev["feasible"]:
                return ev, prev
            prev = float(f)
        return None, prev

    def _bisect(self, a: float, found: dict[str, Any], delta1: float) -> dict[str, Any]:
        """Bisection between the infeasible ``a`` and the feasible ``found``."""
        b = found["F1s"]
        for _ in range(self.spec.bisect):
            mid = 0.5 * (a + b)
            ev = self.evaluate(mid, delta1)
            if ev["feasible"]:
                found, b = ev, mid
            else:
                a = mid
        return found

    def message(self) -> str:
        best, closest = self.best, self.closest
        if best is not None:
            return f"smallest design: F1s={best['F1s']:.4g} N, delta1={best['delta1']:g} N"
        if closest is None:
            return "no feasible design in the searched range"
        return ("no feasible design in the searched range; the smallest swing reached was "
                f"|psi_i| {closest['psi_i_max_deg']:.3f} deg, |psi_o| "
                f"{closest['psi_o_max_deg']:.3f} deg (F1s={closest['F1s']:.3g} N, "
                f"delta1={closest['delta1']:g} N; {closest['reason']})")


def size(config: Config, spec: SizingSpec) -> dict[str, Any]:
    """Search the designs (module docstring); JSON-ready report."""
    search = _Search(config, spec)
    per_delta = [search.delta(delta1) for delta1 in spec.deltas()]
    out: dict[str, Any] = {
        "law": spec.law, "period_s": spec.period or config.period,
        "scenarios_deg": [s.as_dict() for s in spec.scenarios()],
        "sea": {"seed": spec.seed, "froude_scale": spec.froude_scale} if spec.sea_states
        else None,
        "limits_deg": {"psi_i": spec.psi_i_max, "psi_o": spec.psi_o_max},
        "search": {"F1s_N": [spec.f1s_min, spec.f1s_max], "delta1_N": spec.deltas(),
                   "coarse": spec.coarse, "bisect": spec.bisect,
                   "designs_evaluated": search.runs},
        "per_delta1": per_delta,
        "feasible": search.best is not None,
        "design": search.best,
        "reference_without_cditm_deg": _without(config, spec),
    }
    if search.best is None:
        out["closest"] = search.closest
    out["message"] = search.message()
    return out


def _swing_excess(ev: dict[str, Any], spec: SizingSpec) -> float:
    return max(ev["psi_i_max_deg"] / spec.psi_i_max, ev["psi_o_max_deg"] / spec.psi_o_max)


def _finite_peak(m: Any) -> float:
    """Peak magnitude of a swing [deg], non-finite extremes counted as 0."""
    return max(abs(v) if math.isfinite(v) else 0.0 for v in (m.max, m.min))


def _without(config: Config, spec: SizingSpec) -> list[dict[str, float]]:
    """Crane-frame swing without CDITM in each scenario (for comparison)."""
    period = spec.period or config.period
    c = config.replace(period=period)
    rows = []
    for scenario in spec.scenarios():
        swing = _run(c, "none", scenario, spec).metrics().swing
        rows.append({**scenario.as_dict(), "psi_i_max": _finite_peak(swing["psi_i"]),
                     "psi_o_max": _finite_peak(swing["psi_o"])})
    return rows


def format_report(rep: dict[str, Any]) -> str:
    """Text form of :func:`size`'s report."""
    lines = [
        f"cditm size: law {rep['law']}, period {rep['period_s']:g} s, scenarios "
        + ", ".join(s["label"] for s in rep["scenarios_deg"]),
        f"limits (crane frame, evaluation window): |psi_i| <= {rep['limits_deg']['psi_i']:g} deg, "
        f"|psi_o| <= {rep['limits_deg']['psi_o']:g} deg, no slack",
        f"{'delta1 [N]':>10}  {'smallest F1s [N]':>17}",
    ]
    for row in rep["per_delta1"]:
        f = "-" if row["F1s_min"] is None else f"{row['F1s_min']:.4g}"
        lines.append(f"{row['delta1']:>10g}  {f:>17}  {row['note'] if f == '-' else ''}".rstrip())
    ref = ", ".join(f"{r['psi_i_max']:.2f}/{r['psi_o_max']:.2f}"
                    for r in rep["reference_without_cditm_deg"])
    lines.append(f"without CDITM, |psi_i|/|psi_o| max per scenario [deg]: {ref}")
    lines.append(rep["message"])
    d = rep["design"]
    if d:
        st = d["statics_N"]
        lines.append(
            f"design: F1s={st['F1s']:.4g} F2s={st['F2s']:.4g} F3s={st['F3s']:.4g} N, "
            f"delta1={st['delta1']:.4g} delta2={st['delta2']:.4g} delta3={st['delta3']:.4g} N; "
            f"swing |psi_i| {d['psi_i_max_deg']:.3f} deg, |psi_o| {d['psi_o_max_deg']:.3f} deg")
        lines.append("winch duty (worst scenario, evaluation window):")
        lines.append(f"{'tagline':<8}{'torque [N m]':>18}{'speed [rad/s]':>18}"
                     f"{'line [m/s]':>16}{'power [W]':>16}")
        lines.append(f"{'':<8}" + "".join(f"{'peak':>9}{'rms':>9}" for _ in range(2))
                     + "".join(f"{'peak':>8}{'rms':>8}" for _ in range(2)))
        for name in d["duty"]:
            u = d["duty"][name]
            lines.append(
                f"{name:<8}{u['torque_Nm']['peak']:>9.3f}{u['torque_Nm']['rms']:>9.3f}"
                f"{u['speed_rad_s']['peak']:>9.3f}{u['speed_rad_s']['rms']:>9.3f}"
                f"{u['line_speed_m_s']['peak']:>8.3f}{u['line_speed_m_s']['rms']:>8.3f}"
                f"{u['power_W']['peak']:>8.2f}{u['power_W']['rms']:>8.2f}")
    lines.append(f"({rep['search']['designs_evaluated']} designs evaluated)")
    return "\n".join(lines)
