"""Figures of the operability analysis (matplotlib through :func:`cditm.plotting._pyplot`)."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path
from typing import Any

import numpy as np

from cditm.plotting import check_figure_path, save_figure

#: Display names of the operational criteria (figure titles).
CRITERIA = {"psi_i": "in-plane swing ψi", "psi_o": "out-of-plane swing ψo",
            "excursion": "payload excursion", "tension_ratio_min": "slack (tension ratio)",
            "hoist_daf": "hoist DAF"}


def scenario_title(characteristic: str, criteria: list[str], seeds: int, duration: float,
                   sea: dict[str, Any]) -> str:
    """The operability figure's title: the criteria by name, the seeds and lift duration,
    and the sea settings common to every cell (spectrum, Froude scale)."""
    names = ", ".join(CRITERIA.get(c, c.replace("_", " ")) for c in criteria)
    common = [str(sea.get("spectrum", "jonswap")).upper()]
    if sea.get("gamma") is not None:
        common.append(f"gamma {sea['gamma']:g}")
    if sea.get("froude_scale"):
        common.append(f"Froude scale 1:{sea['froude_scale']:g}")
    return (f"cditm operability: utilisation of the {characteristic} ({names})\n"
            f"{', '.join(common)} sea; {seeds} seed(s) per cell, {duration:g}-s lifts")


def plot_operability(cells: list[dict[str, Any]], path: str | Path, title: str) -> Path:
    """Heat maps of the cells' utilisation, one panel per law/mechanism side by side (without
    CDITM, law ``none``, first) and one row per heading.

    Colour: the largest utilisation (characteristic / limit) over the criteria, 0 to 2; the
    black line is utilisation 1, the operability boundary; each cell is labelled with its
    utilisation and the limiting criterion's initial; hatched cells did not finish.
    """
    from cditm.plotting import _pyplot

    path = check_figure_path(path)
    plt = _pyplot()
    order = list(dict.fromkeys(c["variant"] for c in cells))
    variants = sorted(order, key=lambda v: (v != "none", order.index(v)))
    headings = sorted({c["heading"] for c in cells})
    hs = sorted({c["hs"] for c in cells})
    tp = sorted({c["tp"] for c in cells})
    height = 3.0 * len(headings) + 1.0
    fig, axes = plt.subplots(len(headings), len(variants), squeeze=False,
                             figsize=(3.6 * len(variants) + 1.2, height), sharex=True,
                             sharey=True)
    image = None
    for i, heading in enumerate(headings):
        for j, variant in enumerate(variants):
            mine = [c for c in cells if c["variant"] == variant and c["heading"] == heading]
            image = _panel(axes[i][j], mine, hs, tp)
            name = "without CDITM (law none)" if variant == "none" else variant
            axes[i][j].set_title(f"{name}, heading {heading:g} deg", fontsize=9)
    for ax in axes[-1]:
        ax.set_xlabel("peak period Tp [s] (full scale)")
    for ax in axes[:, 0]:
        ax.set_ylabel("significant wave height Hs [m] (full scale)")
    _finish(fig, title, height, image)
    return save_figure(fig, path, dpi=130)


def _finish(fig: Any, title: str, height: float, image: Any) -> None:
    """The title wrapped to the figure's width, the margins around it and the colorbar."""
    width = max(40, int(11 * fig.get_figwidth()))  # characters of a 10-pt line
    lines = [w for line in title.split("\n") for w in textwrap.wrap(line, width)]
    fig.suptitle("\n".join(lines), fontsize=10)
    top = 1 - (0.35 + 0.18 * len(lines)) / height
    fig.subplots_adjust(left=0.08, right=0.86, bottom=0.55 / height, top=top,
                        wspace=0.12, hspace=0.3)
    if image is not None:
        cax = fig.add_axes((0.89, 0.15, 0.02, 0.68))
        fig.colorbar(image, cax=cax, label="utilisation, characteristic / limit [-]")


def _panel(ax: Any, cells: list[dict[str, Any]], hs: list[float], tp: list[float]) -> Any:
    """One heat map: the cells' utilisation over (Tp, Hs), labelled; the boundary at 1."""
    u = np.full((len(hs), len(tp)), np.nan)
    labels: dict[tuple[int, int], str] = {}
    for c in cells:
        a, b = hs.index(c["hs"]), tp.index(c["tp"])
        util = c["utilisation"]
        u[a, b] = util if math.isfinite(util) else 2.0
        labels[a, b] = (f"{util:.2f}" if math.isfinite(util) else "stop") + (
            "" if c["pass"] else f"\n{c['limiting']}")
    image = ax.imshow(u, origin="lower", aspect="auto", cmap="RdYlGn_r", vmin=0.0, vmax=2.0,
                      extent=(-0.5, len(tp) - 0.5, -0.5, len(hs) - 0.5))
    if len(hs) > 1 and len(tp) > 1 and np.isfinite(u).all():
        ax.contour(np.arange(len(tp)), np.arange(len(hs)), u, levels=[1.0], colors="k",
                   linewidths=1.5)
    for (a, b), text in labels.items():
        ax.text(b, a, text, ha="center", va="center", fontsize=6.5)
    ax.set_xticks(range(len(tp)), [f"{v:g}" for v in tp])
    ax.set_yticks(range(len(hs)), [f"{v:g}" for v in hs])
    return image
