"""Figures of the design commands (``cditm optimize``), drawn through :mod:`cditm.plotting`."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from cditm.plotting import _pyplot, check_figure_path, save_figure


def _axes_metrics(outcome: Any) -> tuple[str, str]:
    """The two metrics of the search figure: two objectives, or the objective and the first
    constraint (falling back on peak reduction and maximum tension)."""
    spec, metrics = outcome.spec, outcome.evaluator.metrics
    names = [o.metric for o in spec.objectives] + [c.metric for c in spec.constraints]
    names += [m for m in ("max_tension", "peak_reduction") if m in metrics]
    names = list(dict.fromkeys(n for n in names if n in metrics))
    if len(names) < 2:
        names = (names + [m for m in metrics if m not in names])[:2]
    return names[0], names[1]


def plot_search(outcome: Any, path: str | Path) -> Path:
    """Every design the search evaluated in the plane of two metrics (worst scenario), the
    feasible ones, their non-dominated front and the best design.

    Parameters
    ----------
    outcome : cditm.design.optimize.Outcome
        The finished search.
    path : str or Path
        Output figure (.png, .pdf, .svg), written atomically.
    """
    from cditm.design.objectives import aggregate, default_sense, unit
    from cditm.design.pareto import nondominated

    path = check_figure_path(path, "--out-dir")
    plt = _pyplot()
    mx, my = _axes_metrics(outcome)
    ev = outcome.evaluator
    qx, qy = ev.metrics.index(mx), ev.metrics.index(my)
    xs, ys, ok = [], [], []
    for b in outcome.archive.batches:
        for i in range(b.x.shape[0]):
            xs.append(aggregate(b.metrics[i, :, qx], ev.weights, default_sense(mx), "worst"))
            ys.append(aggregate(b.metrics[i, :, qy], ev.weights, default_sense(my), "worst"))
            ok.append(bool(b.feasible[i]))
    xs, ys, ok = np.array(xs), np.array(ys), np.array(ok)
    finite = np.isfinite(xs) & np.isfinite(ys)
    fig, ax = plt.subplots(figsize=(8, 5.5))
    bad = finite & ~ok
    ax.scatter(xs[bad], ys[bad], s=8, color="0.7", label="infeasible")
    good = finite & ok
    ax.scatter(xs[good], ys[good], s=12, color="tab:blue", label="feasible")
    if good.any():
        sx = 1.0 if default_sense(mx) == "min" else -1.0
        sy = 1.0 if default_sense(my) == "min" else -1.0
        idx = np.flatnonzero(good)
        front = idx[nondominated(np.column_stack([sx * xs[idx], sy * ys[idx]]))]
        front = front[np.argsort(xs[front])]
        ax.plot(xs[front], ys[front], "-o", color="tab:red", ms=4, lw=1.2,
                label="non-dominated (feasible)")
    best = outcome.best
    if best is not None:
        d = outcome.design_dict(best)
        ax.plot([d["worst"][mx]], [d["worst"][my]], "*", color="gold", mec="k", ms=16,
                label="best")
    for c in outcome.spec.constraints:
        for metric, line in ((mx, ax.axvline), (my, ax.axhline)):
            if c.metric == metric:
                for bound in (c.min, c.max):
                    if bound is not None:
                        line(bound, color="k", ls="--", lw=0.8)

    def label(m: str) -> str:
        u = unit(m)
        return f"{m} [{u}]" if u else m

    ax.set_xlabel(label(mx) + " (worst scenario)")
    ax.set_ylabel(label(my) + " (worst scenario)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    spec = outcome.spec
    ax.set_title(f"cditm optimize: {spec.algorithm.method}, law {spec.law}, "
                 f"{outcome.archive.evaluations} designs; dashed: constraint bounds",
                 fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path, dpi=110, option="--out-dir")


def plot_fronts(fronts: dict[tuple[str, str, float], list[dict[str, Any]]],
                geometries: list[str], rolls: list[float], laws: list[str], threshold: float,
                path: str | Path) -> Path:
    """Peak reduction against maximum tagline tension: one line per law (its non-dominated
    designs), one panel per roll amplitude (rows) and geometry (columns).

    Parameters
    ----------
    fronts : dict
        ``(geometry, law, roll) -> [{"max_tension": N, "reduction": fraction}, ...]``.
    geometries, rolls, laws : list
        Panel columns, rows [deg] and lines.
    threshold : float
        The paper's reduction claim (a dashed line).
    path : str or Path
        Output figure, written atomically.
    """
    path = check_figure_path(path, "figure")
    plt = _pyplot()
    fig, axes = plt.subplots(len(rolls), len(geometries), figsize=(5.2 * len(geometries),
                                                                   3.6 * len(rolls)),
                             sharex=True, sharey=True, squeeze=False)
    for r, roll in enumerate(rolls):
        for g, geo in enumerate(geometries):
            ax = axes[r][g]
            for law in laws:
                pts = fronts.get((geo, law, roll), [])
                if pts:
                    ax.plot([p["max_tension"] for p in pts],
                            [100 * p["reduction"] for p in pts], "-o", ms=3, lw=1.2,
                            label=law)
            ax.axhline(100 * threshold, color="k", ls="--", lw=0.8)
            ax.set_title(f"{geo}, roll {roll:g} deg", fontsize=9)
            ax.grid(alpha=0.3)
            if g == 0:
                ax.set_ylabel("peak psi_i reduction [%]")
            if r == len(rolls) - 1:
                ax.set_xlabel("max tagline tension [N]")
    axes[0][0].legend(fontsize=7)
    fig.suptitle("What it takes: peak crane-frame swing reduction against the largest tagline "
                 "tension (non-dominated designs per law; dashed: the paper's 76 %)",
                 fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path, dpi=110, option="figure")
