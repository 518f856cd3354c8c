"""Figures of the studies (sweeps, paper studies, comparisons, validation).

matplotlib comes through :mod:`cditm.plotting`, the only module that imports it (Agg
backend). Every figure is written atomically.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cditm.plotting import _pyplot, save_figure

SWING_LABELS = {"psi_i": "in-plane swing psi_i", "psi_o": "out-of-plane swing psi_o"}


def _save(fig: Any, path: str | Path, dpi: int = 90) -> Path:
    return save_figure(fig, path, dpi=dpi, option="figure")


def plot_sweep(x: Sequence[float], lines: Sequence[tuple[str, dict[str, Any]]],
               path: str | Path, xlabel: str, swings: Sequence[str] = ("psi_i", "psi_o"),
               title: str = "", inertial: bool = False) -> Path:
    """Maximum and variation range of each swing against a swept parameter (Figs. 4-15).

    ``lines`` holds ``(label, metrics)`` pairs, one per excitation/law case, where
    ``metrics["psi_i_max"]`` etc. are arrays over ``x``. With ``inertial`` the inertial swing
    is drawn dashed in the same colour.
    """
    plt = _pyplot()
    fig, axes = plt.subplots(len(swings), 2, figsize=(9.5, 3.0 * len(swings)), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for row, swing in enumerate(swings):
        for col, metric in enumerate(("max", "range")):
            ax = axes[row, col]
            for k, (label, metrics) in enumerate(lines):
                colour = colours[k % len(colours)]
                ax.plot(x, metrics[f"{swing}_{metric}"], "o-", ms=3, lw=1.4, color=colour,
                        label=f"{label} (crane frame)" if inertial else label)
                key = f"{swing}_inertial_{metric}"
                if inertial and key in metrics:
                    ax.plot(x, metrics[key], "s--", ms=2.5, lw=1.0, color=colour, alpha=0.7,
                            label=f"{label} (inertial)")
            name = "maximum value" if metric == "max" else "variation range"
            ax.set_title(f"{SWING_LABELS.get(swing, swing)}: {name}", fontsize=9)
            ax.set_ylabel("[deg]")
            ax.set_xlabel(xlabel)
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def plot_comparison(t: np.ndarray, series: dict[str, dict[str, np.ndarray]], path: str | Path,
                    window: tuple[float, float] | None = None, title: str = "",
                    band: tuple[float, float] | None = None) -> Path:
    """Overlaid crane-frame (and inertial) in-plane swing and tension II per law."""
    plt = _pyplot()
    with_tension = any("T2" in s and np.any(s["T2"] > 0) for s in series.values())
    fig, axes = plt.subplots(2 if with_tension else 1, 1, figsize=(10, 6 if with_tension else 3.6),
                             sharex=True, squeeze=False)
    ax = axes[0, 0]
    for law, s in series.items():
        (line,) = ax.plot(t, s["psi_i"], lw=1.3, label=f"{law}: psi_i (crane frame)")
        if "psi_i_inertial" in s:
            ax.plot(t, s["psi_i_inertial"], lw=0.9, ls="--", color=line.get_color(),
                    label=f"{law}: psi_i (inertial)")
    if window is not None:
        ax.axvspan(*window, color="0.94", zorder=0)
    ax.set_ylabel("in-plane swing [deg]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")
    if with_tension:
        ax2 = axes[1, 0]
        for law, s in series.items():
            if np.any(s["T2"] > 0):
                ax2.plot(t, s["T2"], lw=1.1, label=f"{law}: T2 (tagline II)")
        if band is not None:
            ax2.axhspan(*band, color="tab:orange", alpha=0.1, label="paper's band of II")
        ax2.set_ylabel("tension [N]")
        ax2.grid(alpha=0.3)
        ax2.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("time t [s]")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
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
