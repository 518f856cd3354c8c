"""Figures of the linear analysis: Bode-style RAOs and sea-state response spectra.

matplotlib comes through :mod:`cditm.plotting`, the only module that imports it (Agg
backend). Every figure is written atomically.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cditm.plotting import _pyplot, save_figure


def plot_rao(raos: Sequence[tuple[str, Any]], path: str | Path, title: str = "",
             outputs: Sequence[str] | None = None, option: str = "--plot") -> Path:
    """Amplitude and phase of RAOs against the period, one column per output.

    Parameters
    ----------
    raos : sequence of (label, RAO)
        Curves to overlay (:class:`cditm.linear.rao.RAO`), e.g. with and without CDITM.
    path : str or Path
        Figure file (.png, .pdf, .svg), written atomically.
    title : str
        Figure title.
    outputs : sequence of str, optional
        Outputs to draw (default those of the first RAO).
    """
    plt = _pyplot()
    names = list(outputs or raos[0][1].outputs)
    fig, axes = plt.subplots(2, len(names), figsize=(3.4 * len(names) + 1.5, 6.2),
                             sharex=True, squeeze=False)
    for k, name in enumerate(names):
        ax_a, ax_p = axes[0, k], axes[1, k]
        peaks = [float(np.max(r.amplitude[:, r.outputs.index(name)])) for _, r in raos
                 if name in r.outputs]
        lows = [float(np.min(r.amplitude[:, r.outputs.index(name)])) for _, r in raos
                if name in r.outputs]
        # Bode style: a logarithmic amplitude when the curves span decades (a resonance)
        log = bool(peaks) and min(lows) > 1e-9 * max(peaks) and max(peaks) > 20 * min(lows)
        for label, r in raos:
            if name not in r.outputs:
                continue
            q = r.outputs.index(name)
            line, = ax_a.plot(r.periods, r.amplitude[:, q], lw=1.4, label=label)
            ax_p.plot(r.periods, _break_wraps(r.phase_deg[:, q]), lw=1.1,
                      color=line.get_color())
            unit = r.units[q]
        if log:
            ax_a.set_yscale("log")
        ax_a.set_title(name, fontsize=9)
        ax_a.set_ylabel(f"amplitude [{unit}]")
        ax_p.set_ylabel("phase lead [deg]")
        ax_p.set_xlabel("period T [s]")
        ax_p.set_ylim(-185, 185)
        ax_p.set_yticks([-180, -90, 0, 90, 180])
        for ax in (ax_a, ax_p):
            ax.grid(alpha=0.3)
    axes[0, -1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    # fixed margins: tight_layout would lay out the log axes' ticks twice (seconds)
    width = fig.get_figwidth()
    fig.subplots_adjust(left=0.9 / width, right=1.0 - 1.9 / width, bottom=0.09, top=0.9,
                        wspace=0.35, hspace=0.08)
    return save_figure(fig, path, dpi=110, option=option)


def _break_wraps(phase: np.ndarray) -> np.ndarray:
    """The phase with NaN where it wraps by +-360 deg, so the line is not drawn across."""
    out = np.array(phase, dtype=float)
    jump = np.flatnonzero(np.abs(np.diff(out)) > 180.0)
    out[jump + 1] = np.nan if out.size > 2 else out[jump + 1]
    return out


def plot_sea_response(response: Any, path: str | Path, title: str = "",
                      option: str = "--plot") -> Path:
    """Response spectra of a sea state (:class:`cditm.linear.spectral.SeaResponse`)."""
    plt = _pyplot()
    names = list(response.outputs)
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names) + 1.0, 3.6),
                             squeeze=False)
    for k, name in enumerate(names):
        ax = axes[0, k]
        ax.plot(response.omega, response.density[:, k], lw=1.3)
        ax.set_title(f"{name}: 2 sqrt(m0) = {response.significant[k]:.3g} "
                     f"{response.units[k]}", fontsize=8)
        ax.set_xlabel("omega [rad/s] (model scale)")
        ax.set_ylabel(f"S [{response.units[k]}^2 s/rad]")
        ax.grid(alpha=0.3)
        ax.set_xlim(float(np.min(response.omega)), float(np.max(response.omega)))
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path, dpi=110, option=option)
