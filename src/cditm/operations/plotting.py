"""Figures of the operability analysis (matplotlib through :func:`cditm.plotting._pyplot`)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from cditm.output import atomic_path
from cditm.plotting import check_figure_path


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
    variants = list(dict.fromkeys(c["variant"] for c in cells))
    order = list(variants)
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
            ax = axes[i][j]
            u = np.full((len(hs), len(tp)), np.nan)
            labels: dict[tuple[int, int], str] = {}
            for c in cells:
                if c["variant"] == variant and c["heading"] == heading:
                    a, b = hs.index(c["hs"]), tp.index(c["tp"])
                    util = c["utilisation"]
                    u[a, b] = util if math.isfinite(util) else 2.0
                    labels[a, b] = (f"{util:.2f}" if math.isfinite(util) else "stop") + (
                        "" if c["pass"] else f"\n{c['limiting']}")
            image = ax.imshow(u, origin="lower", aspect="auto", cmap="RdYlGn_r", vmin=0.0,
                              vmax=2.0, extent=(-0.5, len(tp) - 0.5, -0.5, len(hs) - 0.5))
            if len(hs) > 1 and len(tp) > 1 and np.isfinite(u).all():
                ax.contour(np.arange(len(tp)), np.arange(len(hs)), u, levels=[1.0],
                           colors="k", linewidths=1.5)
            for (a, b), text in labels.items():
                ax.text(b, a, text, ha="center", va="center", fontsize=6.5)
            ax.set_xticks(range(len(tp)), [f"{v:g}" for v in tp])
            ax.set_yticks(range(len(hs)), [f"{v:g}" for v in hs])
            name = "without CDITM (law none)" if variant == "none" else variant
            ax.set_title(f"{name}, heading {heading:g} deg", fontsize=9)
            if i == len(headings) - 1:
                ax.set_xlabel("Tp [s] (full scale)")
            if j == 0:
                ax.set_ylabel("Hs [m] (full scale)")
    fig.suptitle(title, fontsize=10)
    fig.subplots_adjust(left=0.08, right=0.86, bottom=0.55 / height, top=1 - 0.55 / height,
                        wspace=0.12, hspace=0.3)
    if image is not None:
        cax = fig.add_axes((0.89, 0.15, 0.02, 0.68))
        fig.colorbar(image, cax=cax, label="utilisation (characteristic / limit)")
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip(".").lower(), dpi=130)
    plt.close(fig)
    return path
