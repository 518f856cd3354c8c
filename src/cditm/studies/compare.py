"""One scenario across tension laws or mechanisms, with vs without taglines (docs/model.md
section 6).

The reduction of a metric is ``1 - with / without`` against the free pendulum (law ``none``,
no taglines), for the peak magnitude ``max |psi_i|``, the variation range and the RMS of the
crane-frame in-plane swing (and the same for the inertial swing).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from cditm.config import Config, unknown_name_message
from cditm.errors import ConfigError
from cditm.excitation import Excitation
from cditm.laws import law_names
from cditm.mechanism import Mechanism
from cditm.metrics import reduction
from cditm.studies.paper import _SERIES, Comparison, _metrics_of, compare_laws

REDUCTION_METRICS = ("peak", "range", "rms")


def peak(metrics: dict[str, float], swing: str = "psi_i") -> float:
    """Peak magnitude ``max(|max|, |min|)`` of a swing [deg]."""
    return max(abs(metrics[f"{swing}_max"]), abs(metrics[f"{swing}_min"]))


def reductions(comp: Comparison, baseline: str = "none") -> list[dict[str, Any]]:
    """Per law other than ``baseline``: reduction of peak, range and RMS (crane, inertial)."""
    base = comp.metrics[baseline]
    rows = []
    for law, m in comp.metrics.items():
        if law == baseline:
            continue
        row: dict[str, Any] = {"law": law}
        for swing, tag in (("psi_i", ""), ("psi_i_inertial", " inertial")):
            row[f"peak{tag}"] = reduction(peak(m, swing), peak(base, swing))
            row[f"range{tag}"] = reduction(m[f"{swing}_range"], base[f"{swing}_range"])
            row[f"rms{tag}"] = reduction(m[f"{swing}_rms"], base[f"{swing}_rms"])
        rows.append(row)
    return rows


def compare(config: Config | None = None, laws: Sequence[str] = ("none", "constant", "damping"),
            excitation: Excitation | None = None, t_end: float = 30.0,
            workers: int | None = None, window_start: float | None = None,
            ) -> tuple[Comparison, list[dict[str, Any]]]:
    """Run ``config`` under every law (``none`` added as the baseline) and the reductions."""
    laws = list(dict.fromkeys(laws))
    if not laws:
        raise ConfigError("--laws: give at least one tension law")
    for law in laws:
        if law not in law_names():
            raise ConfigError(unknown_name_message(law, law_names(), what="tension law"))
    if "none" not in laws:
        laws.insert(0, "none")
    comps, _ = compare_laws({"scenario": excitation}, laws, config, t_end, workers,
                            progress=False, window_start=window_start)
    comp = comps["scenario"]
    return comp, reductions(comp)


def compare_mechanisms(config: Config | None, mechanisms: dict[str, Mechanism],
                       law: str = "damping", excitation: Excitation | None = None,
                       t_end: float = 30.0, workers: int | None = None,
                       window_start: float | None = None,
                       ) -> tuple[Comparison, list[dict[str, Any]]]:
    """Run ``config`` with every mechanism under ``law`` (the free pendulum added as the
    baseline ``none``) and the reductions. Keys of ``mechanisms`` label the results."""
    from cditm.batch import Case, require_complete, simulate_many

    config = config or Config()
    if not mechanisms:
        raise ConfigError("--mechanisms: give at least one mechanism")
    variants = {"none": (config, "none")}
    variants |= {label: (config.replace(mechanism=m), "none" if m.kind == "none" else law)
                 for label, m in mechanisms.items() if label != "none"}
    cases = [Case(c, lw, excitation, {"mechanism": label, "law": lw})
             for label, (c, lw) in variants.items()]
    ds = simulate_many(cases, t_end=t_end, workers=workers, progress=False,
                       window_start=window_start)
    require_complete(ds, "comparison")
    comp = Comparison("scenario", {}, t=ds["t"].values)
    for i, label in enumerate(variants):
        comp.metrics[label] = _metrics_of(ds, i) | {"status": float(ds["status"].values[i])}
        comp.series[label] = {n: ds[n].values[i] for n in _SERIES if n in ds}
    period = excitation.period if excitation is not None else config.period
    ws = window_start if window_start is not None else min(period or 0.0, t_end)
    comp.window = (float(ws), float(t_end))
    return comp, reductions(comp)
