"""The rest pose of any mechanism: its points, lengths and pre-tensions, and a labelled sketch.

:func:`rest_geometry` is pure (the numbers ``cditm geometry`` prints); :func:`plot_geometry`
draws them in 3-D with matplotlib, obtained through :func:`cditm.plotting._pyplot` (the one
place matplotlib is imported). Coordinates are in the crane frame x2y2z2 (origin O2, the crane
base; x2 the jib's direction in plan), with the ship level.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from cditm.config import Config
from cditm.frames import crane_geometry, resolve_mechanism, rot
from cditm.viz.scene import Scene, rest_scene

MEANING = {
    "O2": "crane base (top of the pedestal)",
    "D": "hoist sheave at the jib tip",
    "E": "root of knuckle jib I on the main jib",
    "F": "tip of knuckle jib I: anchor of tagline I",
    "H": "root of knuckle jibs II and III on the main jib",
    "M": "end of the lateral arm toward jib II",
    "N": "tip of knuckle jib II: anchor of tagline II",
    "R": "end of the lateral arm toward jib III",
    "S": "tip of knuckle jib III: anchor of tagline III",
    "W": "rider-block tagline winches' station on the main jib",
    "R1": "winch of rider-block tagline R1 (anchor)",
    "R2": "winch of rider-block tagline R2 (anchor)",
    "P": "payload at rest",
}
SKIP = ("deck1", "deck2", "deck3", "deck4", "keel1", "keel2", "keel3", "keel4", "foot", "tip")


def crane_frame(config: Config, points: np.ndarray) -> np.ndarray:
    """Ship-frame points (ship level: also inertial) in the crane frame."""
    crane = crane_geometry(config)
    return (np.asarray(points) - crane.ship_offset) @ rot("z", crane.slew).T


def _meaning(name: str, scene: Scene) -> str:
    if name in MEANING:
        return MEANING[name]
    if name.startswith("Q"):
        return f"rider block of tagline(s) {name[1:] or ', '.join(scene.tagline_names)}: " \
               f"where they grip the hoist line"
    if name.startswith("A"):
        return f"anchor of tagline {name[1:]}"
    if name.startswith("J"):
        return f"foot of the strut to anchor A{name[1:]} on the main jib"
    return name


def rest_geometry(config: Config) -> dict[str, Any]:
    """Points, lengths, taglines and pre-tensions of the rest pose (JSON-ready)."""
    scene = rest_scene(config)
    pts = crane_frame(config, scene.points(0))
    points = {name: {"xyz": [round(float(v), 12) for v in pts[i]],
                     "meaning": _meaning(name, scene)}
              for i, name in enumerate(scene.names) if name not in SKIP}
    mech = config.mechanism
    lengths = {"L_PD": config.L_PD, "L_O2D": config.L_O2D}
    if mech.kind == "cditm":
        lengths |= {n: getattr(config, n) for n in ("L_O2E", "L_EF", "L_O2H", "L_HM", "L_MN")}
    elif mech.kind == "rbts":
        lengths |= {"rbts_station": mech.rbts_station, "rbts_lateral": mech.rbts_lateral,
                    "rbts_attach": mech.rbts_attach}
    out: dict[str, Any] = {"mechanism": mech.kind, "frame": "crane x2y2z2, origin O2 [m]",
                           "points": points, "lengths": lengths, "taglines": []}
    mg = resolve_mechanism(config)
    if mg.n_lines:
        from cditm.statics import solve_statics

        st = solve_statics(config)
        for k, name in enumerate(mg.names):
            out["taglines"].append({
                "name": name, "anchor": scene.names[scene.anchor_index[k]],
                "grip": scene.names[scene.grip_index[k]], "attach_m": float(mg.attach[k]),
                "length": float(st.lengths[k]), "F_s": float(st.F_s[k]),
                "delta": float(st.delta[k]),
                "derived": [d for d in (f"F{k + 1}s", f"delta{k + 1}") if d in st.derived]})
        out["hoist_tension"] = float(st.hoist_tension)
        out["rest_pose_deg"] = [round(math.degrees(a), 9) + 0.0 for a in st.rest_pose]
    else:
        out["hoist_tension"] = config.m_P * config.g
        out["rest_pose_deg"] = [0.0, 0.0]
    return out


COLOURS = {"pedestal": "#464650", "jib": "#284678", "knuckle": "#c8781e",
           "bracket": "#6e6e6e", "hoist": "#3c3c3c", "tagline": "#c0282d"}
WIDTHS = {"pedestal": 4.0, "jib": 3.5, "knuckle": 3.0, "bracket": 2.0, "hoist": 1.2,
          "tagline": 1.6}


def plot_geometry(config: Config, path: str | Path, title: str | None = None) -> Path:
    """Write the labelled 3-D sketch of the rest pose to ``path`` (.png, .pdf or .svg)."""
    from cditm.plotting import _pyplot, check_figure_path, save_figure

    path = check_figure_path(path)
    geo = rest_geometry(config)
    scene = rest_scene(config)
    pts = crane_frame(config, scene.points(0))
    plt = _pyplot()
    fig = plt.figure(figsize=(10, 8))
    ax = fig.add_subplot(projection="3d")
    deck = pts[[scene.index(f"deck{k}") for k in (1, 2, 3, 4, 1)]]
    ax.plot(*deck.T, color="#786446", lw=1.0)
    ax.plot_trisurf(deck[:4, 0], deck[:4, 1], deck[:4, 2], color="#cdbea0", alpha=0.35,
                    linewidth=0)
    idx = {n: i for i, n in enumerate(scene.names)}
    _draw_segments(ax, scene, pts, geo)
    for name, length in _length_labels(config, scene):
        a, b = (pts[idx[n]] for n in name)
        mid = (a + b) / 2
        ax.text(*mid, f"{length[0]} = {length[1]:.3g} m", color="#555555", fontsize=7)
    _draw_points(ax, pts, idx, geo)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = np.maximum(hi - lo, 1e-3)
    ax.set_box_aspect(tuple(span))
    ax.set_xlabel("crane frame x2 [m]")
    ax.set_ylabel("crane frame y2 [m]")
    ax.set_zlabel("crane frame z2 [m]")
    ax.view_init(elev=22, azim=-58)
    ax.set_title(_default_title(geo) if title is None else title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path, dpi=120)


def _draw_segments(ax: Any, scene: Scene, pts: np.ndarray, geo: dict[str, Any]) -> None:
    """The structure, hoist line and taglines (each tagline labelled with its pre-tension
    and length)."""
    for seg in scene.segments:
        a, b = pts[seg.a], pts[seg.b]
        ax.plot(*np.stack([a, b]).T, color=COLOURS[seg.kind], lw=WIDTHS[seg.kind],
                solid_capstyle="round")
        if seg.kind == "tagline":
            t = geo["taglines"][seg.line]
            mid = a + 0.35 * (b - a)  # nearer the anchor: clear of the hoist's label
            ax.text(*mid, f" {t['name']}: {t['F_s']:.3g} N\n {t['length']:.3f} m",
                    color=COLOURS["tagline"], fontsize=8)


def _draw_points(ax: Any, pts: np.ndarray, idx: dict[str, int], geo: dict[str, Any]) -> None:
    """The named points, coinciding ones labelled together (``D = E``)."""
    labelled: set[str] = set()
    for name in geo["points"]:
        p = pts[idx[name]]
        ax.scatter(*p, color="#961e28" if name == "P" else "#222222",
                   s=60 if name == "P" else 12, depthshade=False)
        if name in labelled:
            continue
        same = [n for n in geo["points"] if np.allclose(pts[idx[n]], p, atol=1e-9)]
        ax.text(*p, "  " + " = ".join(same), fontsize=10, fontweight="bold")
        labelled.update(same)


def _default_title(geo: dict[str, Any]) -> str:
    tens = ", ".join(f"{t['name']} {t['F_s']:.4g} N" for t in geo["taglines"]) or "none"
    return (f"cditm rest pose, mechanism {geo['mechanism']} (crane frame, ship level)\n"
            f"pre-tensions: {tens}; hoist {geo['hoist_tension']:.4g} N; rest swing "
            f"ψi, ψo = {geo['rest_pose_deg'][0]:.3g}, {geo['rest_pose_deg'][1]:.3g} deg")


def _length_labels(config: Config, scene: Scene) -> list[tuple[tuple[str, str],
                                                               tuple[str, float]]]:
    names = set(scene.names)
    pairs = [(("D", "P"), ("L_PD", config.L_PD)), (("O2", "D"), ("L_O2D", config.L_O2D))]
    if config.mechanism.kind == "cditm":
        pairs += [(("E", "F"), ("L_EF", config.L_EF)), (("H", "M"), ("L_HM", config.L_HM)),
                  (("M", "N"), ("L_MN", config.L_MN))]
    return [(p, v) for p, v in pairs if set(p) <= names]
