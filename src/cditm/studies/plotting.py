"""Figures of the studies (sweeps, paper studies, comparisons, validation).

matplotlib comes through :mod:`cditm.plotting` (Agg backend); only the plotting modules
import it. Every figure is written atomically.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cditm.plotting import ZERO_ATOL_DEG, _pyplot, save_figure, snap_zero

SWING_LABELS = {"psi_i": "in-plane swing psi_i", "psi_o": "out-of-plane swing psi_o"}


def _save(fig: Any, path: str | Path, dpi: int = 90) -> Path:
    return save_figure(fig, path, dpi=dpi, option="figure")


#: Above this many lines a sweep figure colours them by a colormap with a colorbar
#: instead of a legend (which would cover the axes).
MAX_LEGEND_LINES = 8


def _colorbar_ticks(n: int, most: int = 9) -> list[int]:
    """Indices of at most ``most`` lines to label on the colorbar (first and last always)."""
    if n <= most:
        return list(range(n))
    return sorted(set(np.rint(np.linspace(0, n - 1, most)).astype(int).tolist()))


def _mark_all_zero(ax: Any, ys: Sequence[np.ndarray]) -> None:
    finite = [y[np.isfinite(y)] for y in ys]
    if finite and all(y.size and not np.any(y) for y in finite):
        ax.text(0.5, 0.62, f"0 to within {ZERO_ATOL_DEG:g} deg (plotted as 0)", ha="center",
                va="center", transform=ax.transAxes, fontsize=8, color="0.35")


def plot_sweep(x: Sequence[float], lines: Sequence[tuple[str, dict[str, Any]]],
               path: str | Path, xlabel: str, swings: Sequence[str] = ("psi_i", "psi_o"),
               title: str = "", inertial: bool = False,
               max_legend: int = MAX_LEGEND_LINES) -> Path:
    """Maximum and variation range of each swing against a swept parameter (Figs. 4-15).

    ``lines`` holds ``(label, metrics)`` pairs, one per excitation/law case, where
    ``metrics["psi_i_max"]`` etc. are arrays over ``x``. With ``inertial`` the inertial swing
    is drawn dashed in the same colour. Values with ``|x| < 1e-9`` deg are drawn as 0. Up to
    ``max_legend`` lines get a legend below the axes; more lines are coloured by a colormap
    with a colorbar that names some of them (the figure notes how many lines there are).
    """
    plt = _pyplot()
    many = len(lines) > max_legend
    fig, axes = plt.subplots(len(swings), 2, figsize=(10.5 if many else 9.5, 3.0 * len(swings)),
                             squeeze=False, layout="constrained")
    if many:
        cmap = plt.get_cmap("viridis")
        colours = [cmap(k / max(len(lines) - 1, 1)) for k in range(len(lines))]
    else:
        cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        colours = [cycle[k % len(cycle)] for k in range(len(lines))]
    for row, swing in enumerate(swings):
        for col, metric in enumerate(("max", "range")):
            ax = axes[row, col]
            drawn = []
            for k, (label, metrics) in enumerate(lines):
                y = snap_zero(metrics[f"{swing}_{metric}"])
                drawn.append(y)
                ax.plot(x, y, "o-", ms=2 if many else 3, lw=1.0 if many else 1.4,
                        color=colours[k],
                        label=f"{label} (crane frame)" if inertial else label)
                key = f"{swing}_inertial_{metric}"
                if inertial and key in metrics:
                    yi = snap_zero(metrics[key])
                    drawn.append(yi)
                    ax.plot(x, yi, "s--", ms=2.5, lw=1.0, color=colours[k], alpha=0.7,
                            label=f"{label} (inertial)")
            _mark_all_zero(ax, drawn)
            name = "maximum value" if metric == "max" else "variation range"
            ax.set_title(f"{SWING_LABELS.get(swing, swing)}: {name}", fontsize=9)
            ax.set_ylabel("[deg]")
            ax.set_xlabel(xlabel)
            ax.grid(alpha=0.3)
    if many:
        from matplotlib.cm import ScalarMappable
        from matplotlib.colors import BoundaryNorm, ListedColormap

        n = len(lines)
        norm = BoundaryNorm(np.arange(n + 1) - 0.5, n)
        sm = ScalarMappable(norm=norm, cmap=ListedColormap(colours))
        ticks = _colorbar_ticks(n)
        cbar = fig.colorbar(sm, ax=axes.ravel().tolist(), ticks=ticks, aspect=40)
        cbar.ax.set_yticklabels([lines[k][0] for k in ticks], fontsize=7)
        cbar.ax.minorticks_off()
        labelled = "all labelled" if len(ticks) == n else f"{len(ticks)} labelled"
        style = "; solid: crane frame, dashed: inertial" if inertial else ""
        cbar.set_label(f"{n} lines ({labelled}){style}", fontsize=8)
    else:
        handles, labels = axes[0, 0].get_legend_handles_labels()
        if handles:
            fig.legend(handles, labels, loc="outside lower center", fontsize=7,
                       ncol=min(len(handles), 4), frameon=False)
    if title:
        fig.suptitle(title, fontsize=10)
    return _save(fig, path)


def plot_comparison(t: np.ndarray, series: dict[str, dict[str, np.ndarray]], path: str | Path,
                    window: tuple[float, float] | None = None, title: str = "",
                    band: tuple[float, float] | None = None) -> Path:
    """Overlaid crane-frame (and inertial) in-plane swing and tension II per law.

    Legends sit outside the axes, to the right, so they never cover a curve; the grey
    shading is the evaluation window and is named in the legend.
    """
    plt = _pyplot()
    with_tension = any("T2" in s and np.any(s["T2"] > 0) for s in series.values())
    fig, axes = plt.subplots(2 if with_tension else 1, 1,
                             figsize=(11.5, 6 if with_tension else 3.6),
                             sharex=True, squeeze=False, layout="constrained")
    ax = axes[0, 0]
    for law, s in series.items():
        (line,) = ax.plot(t, snap_zero(s["psi_i"]), lw=1.3, label=f"{law}: psi_i (crane frame)")
        if "psi_i_inertial" in s:
            ax.plot(t, snap_zero(s["psi_i_inertial"]), lw=0.9, ls="--", color=line.get_color(),
                    label=f"{law}: psi_i (inertial)")
    if window is not None:
        for k, a in enumerate(axes[:, 0]):
            a.axvspan(*window, color="0.92", zorder=0,
                      label=f"evaluation window {window[0]:g}-{window[1]:g} s" if k == 0
                      else None)
    ax.set_ylabel("in-plane swing [deg]")
    ax.grid(alpha=0.3)
    legend = {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "fontsize": 8,
              "borderaxespad": 0.0}
    ax.legend(**legend)
    if with_tension:
        ax2 = axes[1, 0]
        for law, s in series.items():
            if np.any(s["T2"] > 0):
                ax2.plot(t, s["T2"], lw=1.1, label=f"{law}: T2 (tagline II)")
        if band is not None:
            ax2.axhspan(*band, color="tab:orange", alpha=0.1,
                        label=f"paper's band of II ({band[0]:g}-{band[1]:g} N)")
        ax2.set_ylabel("tension [N]")
        ax2.grid(alpha=0.3)
        ax2.legend(**legend)
    axes[-1, 0].set_xlabel("time t [s]")
    if title:
        fig.suptitle(title, fontsize=10)
    return _save(fig, path)


def plot_reduction(rows: Sequence[dict[str, Any]], path: str | Path, title: str = "") -> Path:
    """Bars of the reduction ``1 - with/without`` [%] per metric, one group per law."""
    plt = _pyplot()
    metrics = [k for k in rows[0] if k != "law"] if rows else []
    fig, ax = plt.subplots(figsize=(8, 3.6))
    width = 0.8 / max(len(rows), 1)
    xs = np.arange(len(metrics))
    for k, row in enumerate(rows):
        ax.bar(xs + k * width, [100 * row[m] for m in metrics], width, label=row["law"])
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(xs + width * (len(rows) - 1) / 2, metrics, fontsize=8)
    ax.set_ylabel("reduction vs no CDITM [%]")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def plot_validation(t_meas: np.ndarray, measured: np.ndarray, t_sim: np.ndarray,
                    simulated: np.ndarray, path: str | Path, lag: float | None = None,
                    title: str = "") -> Path:
    """Measured against simulated in-plane swing (and the simulation shifted by the lag)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(10, 3.8))
    ax.plot(t_meas, measured, lw=1.0, color="0.3", label="measured")
    ax.plot(t_sim, simulated, lw=1.3, color="tab:blue", label="simulated")
    if lag:
        ax.plot(t_sim + lag, simulated, lw=1.0, ls="--", color="tab:red",
                label=f"simulated, shifted by the lag {lag:.3f} s")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("in-plane swing psi_i [deg]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)
