"""One scenario across tension laws, with vs without CDITM (model.md section 6).

The reduction of a metric is ``1 - with / without`` against the law ``none`` (no taglines),
for the peak magnitude ``max |psi_i|``, the variation range and the RMS of the crane-frame
in-plane swing (and the same for the inertial swing).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from cditm.config import Config, unknown_name_message
from cditm.errors import ConfigError
from cditm.excitation import Excitation
from cditm.laws import law_names
from cditm.metrics import reduction
from cditm.studies.paper import Comparison, compare_laws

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
