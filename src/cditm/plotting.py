"""Figures (Agg backend). matplotlib is imported by the plotting modules only: this one and
:mod:`cditm.studies.plotting`."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from cditm.output import atomic_path, check_output_path

FIGURE_FORMATS = (".png", ".pdf", ".svg")

#: Swing angles smaller than this [deg] are plotted as exact 0 (round-off, not motion).
ZERO_ATOL_DEG = 1e-9


def snap_zero(values: Any, atol: float = ZERO_ATOL_DEG) -> np.ndarray:
    """``values`` as a float array with every ``|x| < atol`` set to exactly 0 (NaN kept).

    Round-off of order 1e-16 deg would otherwise make matplotlib scale an axis to it and
    draw a panel of pure noise.
    """
    arr = np.array(values, dtype=float, copy=True)
    with np.errstate(invalid="ignore"):
        arr[np.abs(arr) < atol] = 0.0
    return arr


def check_figure_path(path: str | Path, option: str = "--plot") -> Path:
    """Validate a figure path's extension before any work is done."""
    return check_output_path(path, FIGURE_FORMATS, option)


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_swing(result: Any, path: str | Path, title: str | None = None) -> Path:
    """Swing angles (crane frame, and inertial dashed), tensions and the ship motion.

    The bottom panel shows the ship's pitch and roll [deg] (and yaw, and translations [m] on a
    second axis, when the motion has them): the excitation that drove the run.

    Parameters
    ----------
    result : SimulationResult
        The simulation to plot.
    path : str or Path
        Output file (.png, .pdf or .svg), written atomically.
    title : str, optional
        Figure title; default names the law and excitation.
    """
    path = check_figure_path(path)
    plt = _pyplot()
    t = result.t
    fig, (ax_swing, ax_tension, ax_ship) = plt.subplots(
        3, 1, figsize=(11, 8.5), sharex=True, gridspec_kw={"height_ratios": [3, 3, 2]})
    colours = {"psi_i": "tab:blue", "psi_o": "tab:orange"}
    for name, colour in colours.items():
        ax_swing.plot(t, snap_zero(result[name]), color=colour, lw=1.4,
                      label=f"{name} (crane frame)")
        ax_swing.plot(t, snap_zero(result[f"{name}_inertial"]), color=colour, lw=1.0, ls="--",
                      label=f"{name} (inertial)")
    ax_swing.axvspan(*result.window, color="0.93", zorder=0, label="evaluation window")
    ax_swing.set_ylabel("swing angle [deg]")
    ax_swing.grid(alpha=0.3)
    ax_swing.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, name in enumerate(result.tagline_names):
        colour = cycle[k % len(cycle)]
        ax_tension.plot(t, result[f"T{k + 1}"], lw=1.2, color=colour,
                        ls="--" if k == 2 and result.config.mechanism.kind == "cditm" else "-",
                        label=f"T{k + 1} (tagline {name})")
        if result.statics is not None:
            f, d = result.statics.F_s[k], result.statics.delta[k]
            ax_tension.axhspan(f - d, f + d, color=colour, alpha=0.08,
                               label=f"eq. 24 band of {name}")
    for name, label in (("theta1x", "pitch theta1x"), ("theta1y", "roll theta1y"),
                        ("theta1z", "yaw theta1z")):
        if name in result.data:
            ax_ship.plot(t, snap_zero(result[name]), lw=1.1, label=label)
    ax_ship.set_ylabel("ship angle [deg]")
    ax_ship.grid(alpha=0.3)
    moves = [n for n in ("sway", "surge", "heave") if n in result.data]
    if moves:
        ax_move = ax_ship.twinx()
        for name in moves:
            ax_move.plot(t, result[name], lw=0.9, ls=":", label=f"{name} [m]")
        ax_move.set_ylabel("translation [m]")
        ax_move.legend(loc="lower left", bbox_to_anchor=(1.08, 0.0), fontsize=8)
    # with a translation axis on the right, keep the legend clear of its tick labels
    ax_ship.legend(loc="upper left", bbox_to_anchor=(1.08 if moves else 1.01, 1.0), fontsize=8)
    ax_ship.set_xlabel("time t [s]")
    ax_tension.set_ylabel("tagline tension [N]")
    ax_tension.grid(alpha=0.3)
    ax_tension.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    if title is None:
        title = (f"cditm: tension law '{result.law.get('law')}', "
                 f"{result.excitation.get('label', result.excitation.get('excitation'))}")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path, dpi=120)


def save_figure(fig: Any, path: str | Path, dpi: int = 120, option: str = "--plot",
                **savefig: Any) -> Path:
    """Write ``fig`` to ``path`` (format from the extension) atomically, then close it.

    ``savefig`` goes to ``Figure.savefig`` (e.g. ``pil_kwargs`` for a PNG).
    """
    path = check_figure_path(path, option)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip(".").lower(), dpi=dpi, **savefig)
    _pyplot().close(fig)
    return path
