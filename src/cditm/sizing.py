"""Tagline and winch sizing (``cditm size``): the smallest pre-tension and band that do the job.

For a set of scenarios (regular roll amplitudes, regular pitch amplitudes at one period, and
irregular WMO sea states of one seed, optionally Froude-scaled to the rig) and an allowed
crane-frame swing, find the smallest pre-tension ``F1s`` and threshold ``delta1``
(``F2s, F3s, delta2, delta3`` from the statics, docs/model.md section 5) such that, in every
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

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from cditm.config import FORCE_MAX, Config
from cditm.errors import CditmError, ConfigError
from cditm.excitation import RegularMotion

#: At most this many roll (and as many pitch) amplitudes, delta1 values and sea states.
MAX_SCENARIOS = 50
MAX_DELTAS = 50
#: Longest evaluation, in periods after the settling one.
MAX_PERIODS = 100.0


@dataclass(frozen=True)
class Scenario:
    """One ship motion of the scenario set: regular amplitudes [deg], a WMO sea state, an
    irregular sea of the sea settings' Hs and Tp (``irregular``), or a recorded ``motion``."""

    pitch: float
    roll: float
    sea_state: int | None = None
    irregular: bool = False
    motion: str | None = None

    @property
    def is_sea(self) -> bool:
        return self.sea_state is not None or self.irregular

    @property
    def label(self) -> str:
        if self.sea_state is not None:
            return f"sea state {self.sea_state}"
        if self.irregular:
            return "irregular sea"
        if self.motion is not None:
            return f"recorded motion {Path(self.motion).name}"
        return f"pitch {self.pitch:g}/roll {self.roll:g} deg"

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"label": self.label, "pitch": self.pitch, "roll": self.roll,
                               "sea_state": self.sea_state}
        if self.motion is not None:
            out["motion"] = self.motion
        return out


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
    sea: Any = None  # cditm.sea.settings.SeaSettings: hs, tp, heading, rao, motion, ramp, ...

    def __post_init__(self) -> None:
        def check(name: str, ok: bool, what: str) -> None:
            value = getattr(self, name)
            if isinstance(value, bool) or not ok:
                raise ConfigError(f"size option {name.replace('_', '-')}={value!r} {what}")

        for name in ("roll_max", "pitch_max"):
            v = getattr(self, name)
            check(name, math.isfinite(v) and 0.0 <= v <= 45.0, "deg must be in [0, 45] deg")
        check("delta_min", math.isfinite(self.delta_min) and self.delta_min >= 0.0,
              "N must be finite and >= 0 N")
        for name in ("roll_step", "pitch_step", "psi_i_max", "psi_o_max", "f1s_min",
                     "delta_step", "periods"):
            v = getattr(self, name)
            check(name, math.isfinite(v) and v > 0.0, "must be finite and > 0")
        if self.period is not None:
            check("period", math.isfinite(self.period) and self.period > 0, "must be > 0 s")
        check("f1s_max", math.isfinite(self.f1s_max) and self.f1s_max > self.f1s_min,
              f"N must be finite and > f1s-min={self.f1s_min:g} N")
        check("delta_max", math.isfinite(self.delta_max) and self.delta_max >= self.delta_min,
              f"N must be finite and >= delta-min={self.delta_min:g} N")
        check("coarse", self.coarse >= 2, "must be >= 2")
        check("bisect", 0 <= self.bisect <= 30, "must be in [0, 30]")
        # bounds that keep the search finite: a tiny step would ask for billions of scenarios
        check("periods", self.periods <= MAX_PERIODS, f"must be <= {MAX_PERIODS:g}")
        if self.period is not None:
            check("period", 0.1 <= self.period <= 3600.0, "s must be in [0.1, 3600] s")
        for name in ("psi_i_max", "psi_o_max"):
            check(name, getattr(self, name) <= 180.0, "deg must be <= 180 deg")
        for name in ("f1s_max", "delta_max"):
            check(name, getattr(self, name) <= FORCE_MAX, f"N must be <= {FORCE_MAX:g} N")
        check("coarse", self.coarse <= 100, "must be <= 100")
        for top, step in (("roll_max", "roll_step"), ("pitch_max", "pitch_step")):
            count = getattr(self, top) / getattr(self, step)
            check(step, count <= MAX_SCENARIOS + 1e-9,
                  f"deg gives {_count_text(count)} {top.split('_')[0]} scenarios up to "
                  f"{top.replace('_', '-')}={getattr(self, top):g} deg; allowed: at most "
                  f"{MAX_SCENARIOS} (a larger step)")
        count = (self.delta_max - self.delta_min) / self.delta_step + 1.0
        check("delta_step", count <= MAX_DELTAS + 1e-9,
              f"N gives {_count_text(count)} values of delta1 from {self.delta_min:g} to "
              f"{self.delta_max:g} N; allowed: at most {MAX_DELTAS} (a larger step)")
        if len(self.sea_states) > MAX_SCENARIOS:
            raise ConfigError(f"size: {len(self.sea_states)} sea states; allowed: at most "
                              f"{MAX_SCENARIOS}")
        from cditm.sea.settings import SeaSettings
        from cditm.sea.states import sea_state

        for code in self.sea_states:
            sea_state(code)  # "sea state 12 is not a WMO sea-state code; allowed: 0-9"

        sea = self.sea if self.sea is not None else SeaSettings()
        if sea.sea_state is not None:  # the codes are the scenarios (sea_states)
            sea = dataclasses.replace(sea, sea_state=None)
        object.__setattr__(self, "sea", sea)
        if set(sea.given()) - {"seed", "froude_scale", "motion"} and not any(
                sc.is_sea for sc in self.scenarios()):
            from cditm.sea.settings import sea_spec

            sea_spec(sea)  # raises: e.g. "--heading needs an irregular sea: ..."
        if self.roll_max == 0.0 and self.pitch_max == 0.0 and not self.sea_states \
                and not self._extra_scenarios():
            raise ConfigError("size: no scenario (roll-max and pitch-max are both 0 and no "
                              "--sea-state, --hs/--tp or --motion is given)")
        for scenario in self.scenarios():  # fail now, not in the middle of the search
            if scenario.is_sea or scenario.motion is not None:
                scenario_excitation(scenario, self.sea_settings())
        if not self.law.startswith("winch"):
            raise ConfigError(f"size: law {self.law!r} is not a winch law (winch, "
                              f"winch-deadband, winch-tracking)")

    def sea_settings(self) -> Any:
        """The sea settings with this spec's seed and Froude scale."""
        return self.sea.updated(seed=self.seed, froude_scale=self.froude_scale)

    def _extra_scenarios(self) -> list[Scenario]:
        sea = self.sea
        out = []
        if not self.sea_states and sea.hs is not None and sea.tp is not None:
            out.append(Scenario(0.0, 0.0, irregular=True))
        if sea.motion is not None:
            out.append(Scenario(0.0, 0.0, motion=sea.motion))
        return out

    def scenarios(self) -> list[Scenario]:
        """Regular roll, then regular pitch amplitudes [deg], then irregular sea states (or
        the sea settings' Hs and Tp), then a recorded motion."""
        out = [Scenario(0.0, a) for a in _amplitudes(self.roll_max, self.roll_step)]
        out += [Scenario(a, 0.0) for a in _amplitudes(self.pitch_max, self.pitch_step)]
        out += [Scenario(0.0, 0.0, s) for s in self.sea_states]
        return out + self._extra_scenarios()


    def deltas(self) -> list[float]:
        n = math.floor((self.delta_max - self.delta_min) / self.delta_step + 1e-9)
        return [self.delta_min + i * self.delta_step for i in range(n + 1)]


def _count_text(count: float) -> str:
    return f"{count:.3g}" if math.isfinite(count) else "infinitely many"


def _amplitudes(top: float, step: float) -> list[float]:
    if top <= 0.0:
        return []
    n = math.ceil(top / step - 1e-9)
    return [min(top, step * (i + 1)) for i in range(n)]


@lru_cache(maxsize=64)
def scenario_excitation(scenario: Scenario, sea: Any) -> Any:
    """The excitation of a sea-state or recorded scenario (built once for the search)."""
    from cditm.sea.settings import build_excitation

    if scenario.motion is not None:
        return build_excitation(sea.__class__(motion=scenario.motion))
    settings = dataclasses.replace(sea, sea_state=scenario.sea_state, motion=None)
    return build_excitation(settings)


def run_plan(scenario: Scenario, spec: SizingSpec, period: float) -> dict[str, Any]:
    """How long ``scenario`` runs and why: ``t_end``, window start [s] and the explanation.

    Regular motion and records: one settling period then ``periods`` evaluated ones.
    Irregular seas: the start-up ramp (at least one peak period), then ``periods`` evaluated
    peak periods.
    """
    n = spec.periods
    if scenario.is_sea:
        exc = scenario_excitation(scenario, spec.sea_settings())
        tp, start = exc.period, exc.settled
        t_end = _round(start + n * tp)
        lead = f"ramp {exc.ramp:.4g} s" if exc.ramp >= tp else "1 settling Tp"
        why = (f"{lead}, then {n:g} evaluated peak periods Tp = {tp:.4g} s: window "
               f"{start:.4g}-{t_end:.4g} s")
        return {"t_end_s": t_end, "window_start_s": start, "period_s": tp, "why": why}
    if scenario.motion is not None:
        exc = scenario_excitation(scenario, spec.sea_settings())
        period = exc.period or exc.duration / (n + 1)
        t_end = min(_t_end(period, n), _round(exc.duration - 0.005))
        if t_end < _t_end(period, n):
            why = (f"1 settling period of {period:.4g} s, then the rest of the "
                   f"{exc.duration:.4g}-s record: window {period:.4g}-{t_end:.4g} s")
            return {"t_end_s": t_end, "window_start_s": min(period, t_end),
                    "period_s": period, "why": why}
    t_end = _t_end(period, n)
    why = (f"1 settling period, then {n:g} evaluated periods of {period:.4g} s: window "
           f"{period:.4g}-{t_end:.4g} s")
    return {"t_end_s": t_end, "window_start_s": min(period, t_end), "period_s": period,
            "why": why}


def _run(config: Config, law: str, scenario: Scenario, spec: SizingSpec) -> Any:
    """Simulate one scenario for ``periods`` evaluated periods after its start (run_plan)."""
    from cditm.simulate import simulate

    if scenario.is_sea or scenario.motion is not None:
        c = config
        excitation: Any = scenario_excitation(scenario, spec.sea_settings())
    else:
        c = config.replace(theta1x_amp=scenario.pitch, theta1y_amp=scenario.roll)
        excitation = RegularMotion.from_config(c)
    plan = run_plan(scenario, spec, c.period)
    return simulate(c, law=law, t_end=plan["t_end_s"], excitation=excitation, sample_dt=0.01,
                    window_start=plan["window_start_s"])


def _round(t: float) -> float:
    return round(t / 0.01) * 0.01


def _t_end(period: float, periods: float) -> float:
    return _round(period * (periods + 1.0))


def evaluate(config: Config, spec: SizingSpec, f1s: float, delta1: float) -> dict[str, Any]:
    """Run every scenario for one design; feasibility, worst swing and winch duty."""
    period = spec.period or config.period
    try:
        c = config.replace(F1s=f1s, delta1=delta1, F2s=None, F3s=None, delta2=None,
                           delta3=None, period=period)
    except CditmError as exc:
        return {"feasible": False, "reason": str(exc), "F1s": f1s, "delta1": delta1}
    worst_i = worst_o = 0.0
    slack = 0
    duty: dict[str, dict[str, dict[str, float]]] = {}
    for scenario in spec.scenarios():
        try:
            r = _run(c, spec.law, scenario, spec)
        except CditmError as exc:
            return {"feasible": False, "reason": str(exc), "F1s": f1s, "delta1": delta1}
        if not r.success:
            return {"feasible": False, "reason": r.message, "F1s": f1s, "delta1": delta1}
        s = r.summary()
        worst_i = max(worst_i, abs(s["psi_i"]["max"]), abs(s["psi_i"]["min"]))
        worst_o = max(worst_o, abs(s["psi_o"]["max"]), abs(s["psi_o"]["min"]))
        slack += sum(1 for ev in s["winch"]["slack_events"] if ev["end_s"] > r.window[0])
        for name, entry in s["winch"]["duty"].items():
            d = duty.setdefault(name, {})
            for key, v in entry.items():
                cur = d.setdefault(key, {"peak": 0.0, "rms": 0.0})
                cur["peak"] = max(cur["peak"], v["peak"])
                cur["rms"] = max(cur["rms"], v["rms"])
    st = r.statics
    feasible = slack == 0 and worst_i <= spec.psi_i_max and worst_o <= spec.psi_o_max
    reasons = []
    if slack:
        reasons.append(f"{slack} slack event(s)")
    if worst_i > spec.psi_i_max:
        reasons.append(f"|psi_i| {worst_i:.3f} > {spec.psi_i_max:g} deg")
    if worst_o > spec.psi_o_max:
        reasons.append(f"|psi_o| {worst_o:.3f} > {spec.psi_o_max:g} deg")
    return {
        "feasible": feasible, "reason": "; ".join(reasons) or "ok", "F1s": f1s,
        "delta1": delta1, "statics_N": st.as_dict(), "psi_i_max_deg": worst_i,
        "psi_o_max_deg": worst_o, "slack_events": slack, "duty": duty,
    }


def size(config: Config, spec: SizingSpec) -> dict[str, Any]:
    """Search the designs (module docstring); JSON-ready report."""
    per_delta = []
    best = None
    closest = None
    n_runs = 0
    for delta1 in spec.deltas():
        lo_f = max(spec.f1s_min, delta1 * 1.0001)
        if lo_f >= spec.f1s_max:
            per_delta.append({"delta1": delta1, "F1s_min": None,
                              "note": f"delta1 >= f1s-max={spec.f1s_max:g} N"})
            continue
        grid = np.linspace(lo_f, spec.f1s_max, spec.coarse)
        found, prev = None, None
        for f in grid:
            ev = evaluate(config, spec, float(f), delta1)
            n_runs += 1
            if "psi_i_max_deg" in ev and (closest is None or _swing_excess(ev, spec)
                                          < _swing_excess(closest, spec)):
                closest = ev
            if ev["feasible"]:
                found = ev
                break
            prev = float(f)
        if found is not None and prev is not None:
            a, b = prev, found["F1s"]
            for _ in range(spec.bisect):
                mid = 0.5 * (a + b)
                ev = evaluate(config, spec, mid, delta1)
                n_runs += 1
                if ev["feasible"]:
                    found, b = ev, mid
                else:
                    a = mid
        per_delta.append({"delta1": delta1, "F1s_min": found["F1s"] if found else None,
                          "note": "ok" if found else "no feasible F1s in the searched range"})
        if found is not None and (best is None or found["F1s"] < best["F1s"] - 1e-9):
            best = found
    out: dict[str, Any] = {
        "law": spec.law, "period_s": spec.period or config.period,
        "scenarios_deg": [{**s.as_dict(), "run": run_plan(s, spec, spec.period
                                                           or config.period)}
                          for s in spec.scenarios()],
        "sea": {"seed": spec.seed, "froude_scale": spec.froude_scale}
        if any(s.is_sea for s in spec.scenarios()) else None,
        "sea_settings": spec.sea_settings().as_dict()
        if any(s.is_sea for s in spec.scenarios()) else None,
        "limits_deg": {"psi_i": spec.psi_i_max, "psi_o": spec.psi_o_max},
        "search": {"F1s_N": [spec.f1s_min, spec.f1s_max], "delta1_N": spec.deltas(),
                   "coarse": spec.coarse, "bisect": spec.bisect, "designs_evaluated": n_runs},
        "per_delta1": per_delta,
        "feasible": best is not None,
        "design": best,
        "reference_without_cditm_deg": _without(config, spec),
    }
    if best is None:
        out["closest"] = closest
        out["message"] = (
            "no feasible design in the searched range" + (
                f"; the smallest swing reached was |psi_i| {closest['psi_i_max_deg']:.3f} deg, "
                f"|psi_o| {closest['psi_o_max_deg']:.3f} deg (F1s={closest['F1s']:.3g} N, "
                f"delta1={closest['delta1']:g} N; {closest['reason']})" if closest else "")
        )
    else:
        out["message"] = (f"smallest design: F1s={best['F1s']:.4g} N, "
                          f"delta1={best['delta1']:g} N")
    return out


def _swing_excess(ev: dict[str, Any], spec: SizingSpec) -> float:
    return max(ev["psi_i_max_deg"] / spec.psi_i_max, ev["psi_o_max_deg"] / spec.psi_o_max)


def _without(config: Config, spec: SizingSpec) -> list[dict[str, float]]:
    """Crane-frame swing without CDITM in each scenario (for comparison)."""
    period = spec.period or config.period
    c = config.replace(period=period)
    rows = []
    for scenario in spec.scenarios():
        r = _run(c, "none", scenario, spec)
        s = r.summary()
        rows.append({**scenario.as_dict(),
                     "psi_i_max": max(abs(s["psi_i"]["max"] or 0), abs(s["psi_i"]["min"] or 0)),
                     "psi_o_max": max(abs(s["psi_o"]["max"] or 0), abs(s["psi_o"]["min"] or 0))})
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
    lines.append("scenario runs (evaluation window after the start):")
    for sc in rep["scenarios_deg"]:
        lines.append(f"  {sc['label']}: {sc['run']['t_end_s']:.4g} s = {sc['run']['why']}")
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
