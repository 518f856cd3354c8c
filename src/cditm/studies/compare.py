"""One scenario across tension laws or mechanisms, with vs without taglines (docs/model.md
section 6).

The reduction of a metric is ``1 - with / without`` against the free pendulum (law ``none``,
no taglines), for the peak magnitude ``max |psi_i|``, the variation range and the RMS of the
crane-frame in-plane swing (and the same for the inertial swing).

A run that stopped early (a non-finite state, the out-of-plane swing limit) covers only part of
the window: its metrics are kept, marked, but no reduction is computed from it (``None``), nor
from any law when the baseline stopped. Each reduction row says ``status`` (``finished`` or
``stopped``) and the ``message`` of the run.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from cditm.batch import Case, require_complete, simulate_many
from cditm.config import Config, unknown_name_message
from cditm.errors import ConfigError
from cditm.excitation import Excitation
from cditm.laws import law_names
from cditm.mechanism import Mechanism
from cditm.metrics import reduction
from cditm.studies.paper import Comparison

REDUCTION_METRICS = ("peak", "range", "rms")
SERIES = ("psi_i", "psi_o", "psi_i_inertial", "T1", "T2", "T3", "theta1y")
FINISHED, STOPPED = "finished", "stopped"


@dataclass
class LawComparison(Comparison):
    """A :class:`~cditm.studies.paper.Comparison` with each law's run message."""

    messages: dict[str, str] = field(default_factory=dict)

    def stopped(self) -> dict[str, str]:
        """``{law: message}`` of the runs that stopped early."""
        return {law: self.messages.get(law, STOPPED) for law in self.metrics
                if _stopped(self, law)}


def peak(metrics: dict[str, float], swing: str = "psi_i") -> float:
    """Peak magnitude ``max(|max|, |min|)`` of a swing [deg]."""
    return max(abs(metrics[f"{swing}_max"]), abs(metrics[f"{swing}_min"]))


def _stopped(comp: Comparison, law: str) -> bool:
    return comp.metrics[law].get("status", 0.0) != 0.0


def reductions(comp: Comparison, baseline: str = "none",
               messages: dict[str, str] | None = None) -> list[dict[str, Any]]:
    """Per law other than ``baseline``: reduction of peak, range and RMS (crane, inertial).

    Each row also holds ``status`` and ``message``; when the law's run or the baseline's
    stopped early, every reduction of the row is ``None``.
    """
    if messages is None:
        messages = getattr(comp, "messages", {})
    base = comp.metrics[baseline]
    rows = []
    for law, m in comp.metrics.items():
        if law == baseline:
            continue
        row: dict[str, Any] = {"law": law}
        stopped = _stopped(comp, law) or _stopped(comp, baseline)
        for swing, tag in (("psi_i", ""), ("psi_i_inertial", " inertial")):
            if stopped:
                row |= {f"{k}{tag}": None for k in REDUCTION_METRICS}
                continue
            row[f"peak{tag}"] = reduction(peak(m, swing), peak(base, swing))
            row[f"range{tag}"] = reduction(m[f"{swing}_range"], base[f"{swing}_range"])
            row[f"rms{tag}"] = reduction(m[f"{swing}_rms"], base[f"{swing}_rms"])
        if _stopped(comp, law):
            row |= {"status": STOPPED, "message": messages.get(law, STOPPED)}
        elif stopped:
            row |= {"status": STOPPED, "message": f"baseline {baseline} "
                                                  f"{messages.get(baseline, STOPPED)}"}
        else:
            row |= {"status": FINISHED, "message": FINISHED}
        rows.append(row)
    return rows


def compare(config: Config | None = None, laws: Sequence[str] = ("none", "constant", "damping"),
            excitation: Excitation | None = None, t_end: float = 30.0,
            workers: int | None = None, window_start: float | None = None,
            ) -> tuple[LawComparison, list[dict[str, Any]]]:
    """Run ``config`` under every law (``none`` added as the baseline) and the reductions.

    ``comp.metrics[law]`` holds the metrics with ``status`` (0 finished, > 0 stopped early),
    ``comp.messages[law]`` what happened (``finished`` or when and why it stopped); see
    :func:`reductions`.
    """
    laws = list(dict.fromkeys(laws))
    if not laws:
        raise ConfigError("--laws: give at least one tension law")
    for law in laws:
        if law not in law_names():
            raise ConfigError(unknown_name_message(law, law_names(), what="tension law"))
    if "none" not in laws:
        laws.insert(0, "none")
    config = config or Config()
    return _compare({law: (config, law) for law in laws}, excitation, t_end, workers,
                    window_start)


def compare_mechanisms(config: Config | None, mechanisms: dict[str, Mechanism],
                       law: str = "damping", excitation: Excitation | None = None,
                       t_end: float = 30.0, workers: int | None = None,
                       window_start: float | None = None,
                       ) -> tuple[LawComparison, list[dict[str, Any]]]:
    """Run ``config`` with every mechanism under ``law`` (the free pendulum added as the
    baseline ``none``) and the reductions. Keys of ``mechanisms`` label the results."""
    config = config or Config()
    if not mechanisms:
        raise ConfigError("--mechanisms: give at least one mechanism")
    variants = {"none": (config, "none")}
    variants |= {label: (config.replace(mechanism=m), "none" if m.kind == "none" else law)
                 for label, m in mechanisms.items() if label != "none"}
    return _compare(variants, excitation, t_end, workers, window_start)


def _compare(variants: dict[str, tuple[Config, str]], excitation: Excitation | None,
             t_end: float, workers: int | None, window_start: float | None,
             ) -> tuple[LawComparison, list[dict[str, Any]]]:
    """Run each ``label: (config, law)`` under ``excitation``; the comparison and reductions."""
    cases = [Case(c, law, excitation, {"case": label, "law": law})
             for label, (c, law) in variants.items()]
    ds = simulate_many(cases, t_end=t_end, workers=workers, progress=False,
                       window_start=window_start)
    require_complete(ds, "comparison")
    comp = LawComparison("scenario", {})
    messages: dict[str, str] = {}
    for i, label in enumerate(variants):
        comp.metrics[label] = {name: float(ds[name].values[i]) for name in ds.data_vars
                               if ds[name].dims == ("case",) and ds[name].dtype.kind == "f"}
        comp.metrics[label]["status"] = float(ds["status"].values[i])
        messages[label] = str(ds["message"].values[i])
        comp.series[label] = {n: ds[n].values[i] for n in SERIES if n in ds}
    comp.t = ds["t"].values
    config = next(iter(variants.values()))[0]
    period = excitation.period if excitation is not None else config.period
    ws = window_start if window_start is not None else min(period or 0.0, t_end)
    comp.window = (float(ws), float(t_end))
    comp.messages = messages
    return comp, reductions(comp)
