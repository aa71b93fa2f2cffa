"""Drawing scenes, stage artefacts and paths with matplotlib (the entry points choose the headless backend)."""

from __future__ import annotations

import functools
import math
import zlib
from pathlib import Path as FilePath

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Polygon as MplPolygon

from starplanner.collision import footprint_corners
from starplanner.path import Path
from starplanner.scene import Pose, Scene

# Okabe & Ito's colour-blind-safe palette (https://jfly.uni-koeln.de/color/), black left out for paths.
OKABE_ITO = {"blue": "#0072B2", "vermillion": "#D55E00", "bluish green": "#009E73", "reddish purple": "#CC79A7",
             "orange": "#E69F00", "sky blue": "#56B4E9", "yellow": "#F0E442", "black": "#000000"}
FORWARD_COLOR = OKABE_ITO["blue"]
REVERSE_COLOR = OKABE_ITO["vermillion"]
START_COLOR = OKABE_ITO["bluish green"]
GOAL_COLOR = OKABE_ITO["reddish purple"]

# One colour per planner, the same in every figure: fixed for the planners a study compares (Okabe-Ito's eight,
# then Paul Tol's colour-blind-safe "muted" indigo, wine and olive, and a mid grey), otherwise picked from the
# rest of Tol's muted palette by a hash of the name (stable across runs, unlike Python's hash()).
_PLANNER_COLORS = {
    "star": "#0072B2", "star-paper": "#56B4E9", "star-reverse": "#009E73", "hybrid-astar": "#E69F00",
    "laumond": "#CC79A7", "reeds-shepp": "#000000", "ompl-rrtstar-rs": "#D55E00", "ompl-rrtconnect-rs": "#332288",
    "ompl-informedrrtstar-rs": "#882255", "ompl-bitstar-rs": "#999933", "ompl-rrtstar-dubins": "#7F7F7F",
}
_FALLBACK = ["#CC6677", "#DDCC77", "#117733", "#88CCEE", "#44AA99", "#AA4499", "#F0E442", "#595959"]


def planner_color(name: str) -> str:
    """The colour of planner `name` in every figure (a fixed, colour-blind-safe mapping)."""
    return _PLANNER_COLORS.get(name) or _FALLBACK[zlib.crc32(name.encode()) % len(_FALLBACK)]


@functools.cache
def figure_formats() -> tuple[str, ...]:
    """File extensions (without the dot) matplotlib can write a figure as."""
    fig = plt.figure()
    try:
        return tuple(sorted(fig.canvas.get_supported_filetypes()))
    finally:
        plt.close(fig)


def label_axes(ax) -> None:
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def draw_polygon(ax, poly, **kw) -> None:
    """A shapely Polygon or MultiPolygon (holes drawn as outlines)."""
    geoms = getattr(poly, "geoms", [poly])
    for g in geoms:
        ax.add_patch(MplPolygon(np.asarray(g.exterior.coords), closed=True, **kw))
        for hole in g.interiors:
            h = np.asarray(hole.coords)
            ax.plot(h[:, 0], h[:, 1], color=kw.get("edgecolor", "k"), lw=kw.get("linewidth", 1))


def _clip_arrow(pose: Pose, scale: float, bounds) -> float:
    """The longest arrow (up to `scale`) from `pose` along its heading whose tip stays inside `bounds`."""
    xmin, ymin, xmax, ymax = bounds
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    t = scale
    for d, lo, hi, p in ((c, xmin, xmax, pose.x), (s, ymin, ymax, pose.y)):
        if d > 1e-12:
            t = min(t, (hi - p) / d)
        elif d < -1e-12:
            t = min(t, (lo - p) / d)
    return max(t, 0.0)


def draw_pose(ax, pose: Pose, color: str, label: str | None = None, scale: float = 1.0, bounds=None) -> None:
    """A dot and a heading arrow of length `scale`, shortened so that its tip stays inside `bounds`."""
    if bounds is not None:
        scale = _clip_arrow(pose, scale, bounds)
    ax.plot(pose.x, pose.y, "o", color=color, ms=5, zorder=6)
    ax.annotate("", xy=(pose.x + scale * math.cos(pose.theta), pose.y + scale * math.sin(pose.theta)),
                xytext=(pose.x, pose.y), arrowprops={"arrowstyle": "->", "color": color, "lw": 1.8}, zorder=6)
    if label:
        ax.annotate(label, (pose.x, pose.y), textcoords="offset points", xytext=(6, -12), color=color,
                    fontsize=9, zorder=6)


def draw_scene(ax, scene: Scene, *, show_poses: bool = True, label_obstacles: bool = True) -> None:
    xmin, ymin, xmax, ymax = scene.bounds
    ax.plot([xmin, xmax, xmax, xmin, xmin], [ymin, ymin, ymax, ymax, ymin], color="k", lw=1.2)
    for i, o in enumerate(scene.obstacles):
        draw_polygon(ax, o, facecolor="#7a7a7a", edgecolor="#333333", linewidth=1.0, zorder=2)
        c = o.representative_point()
        if label_obstacles and len(scene.obstacles) <= 30:
            ax.annotate(str(i), (c.x, c.y), color="white", fontsize=7, ha="center", va="center", zorder=3)
    if show_poses:
        scale = 1.2 * scene.vehicle.length
        draw_pose(ax, scene.start, START_COLOR, "start", scale, scene.bounds)
        draw_pose(ax, scene.goal, GOAL_COLOR, "goal", scale, scene.bounds)
        for pose, color in ((scene.start, START_COLOR), (scene.goal, GOAL_COLOR)):
            c = footprint_corners(scene.vehicle, np.array([[pose.x, pose.y, pose.theta]]))[0]
            ax.add_patch(MplPolygon(c, closed=True, fill=False, edgecolor=color, lw=1.2, zorder=5))
    ax.set_aspect("equal")
    label_axes(ax)
    pad = 0.02 * scene.extent
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)


def draw_path(ax, path: Path, scene: Scene | None = None, *, step: float | None = None,
              footprints: int = 0, color_fwd: str = FORWARD_COLOR, color_rev: str = REVERSE_COLOR,
              lw: float = 2.0, label: str | None = None, alpha: float = 1.0, zorder: int = 4,
              cusp_size: float = 5) -> None:
    """Forward pieces solid, reverse pieces dashed in another colour, cusps as black diamonds."""
    step = step or max(path.length / 400.0, 1e-3)
    labelled = False
    for prim in path.primitives:
        if prim.length == 0:
            continue
        n = max(2, math.ceil(prim.length / step) + 1)
        xy = prim.pose_at(np.linspace(0, prim.length, n))
        fwd = prim.direction > 0
        ax.plot(xy[:, 0], xy[:, 1], color=color_fwd if fwd else color_rev, lw=lw, ls="-" if fwd else "--",
                alpha=alpha, zorder=zorder, label=None if labelled else label)
        labelled = True
    moving = path.moving()
    for a, b in zip(moving, moving[1:], strict=False):
        if a.direction != b.direction:
            e = a.end
            ax.plot(e.x, e.y, "D", color="k", ms=cusp_size, zorder=zorder + 1)
    if footprints and scene is not None and path.length > 0:
        samples = path.sample(path.length / footprints)
        idx = np.linspace(0, len(samples) - 1, footprints + 1).round().astype(int)
        for c in footprint_corners(scene.vehicle, samples[idx, :3]):
            ax.add_patch(MplPolygon(c, closed=True, fill=False, edgecolor="#555555", lw=0.6, alpha=0.6,
                                    zorder=zorder - 1))


def cusp_points(path: Path) -> np.ndarray:
    """(x, y) of every cusp (change of driving direction) of `path`."""
    moving = path.moving()
    pts = [(a.end.x, a.end.y) for a, b in zip(moving, moving[1:], strict=False) if a.direction != b.direction]
    return np.asarray(pts, float).reshape(-1, 2)


def cusp_clusters(path: Path, scene: Scene, min_cusps: int = 3, max_fraction: float = 0.15,
                  limit: int = 2) -> list[tuple[float, float, float, float]]:
    """Boxes (xmin, ymin, xmax, ymax) around up to `limit` groups of at least `min_cusps` cusps lying within two
    turning radii (or vehicle lengths) of each other and spanning less than `max_fraction` of the scene, largest
    group first: the places a full view of the scene cannot show (a turn on the spot)."""
    pts = cusp_points(path)
    v = scene.vehicle
    reach = 2.0 * max(v.turning_radius, v.length)
    boxes = []
    while len(pts) >= min_cusps and len(boxes) < limit:
        d = np.hypot(*(pts[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
        best = int(np.argmax((d <= reach).sum(axis=1)))
        near = d[best] <= reach
        group, pts = pts[near], pts[~near]
        if len(group) < min_cusps:
            break
        lo, hi = group.min(axis=0), group.max(axis=0)
        span = float(max(hi - lo))
        if span > max_fraction * scene.extent:
            continue
        pad = max(0.6 * span, 0.25 * v.length)
        boxes.append((lo[0] - pad, lo[1] - pad, hi[0] + pad, hi[1] + pad))
    return boxes


def draw_zoom(ax, scene: Scene, path: Path, box, label: str, host=None) -> None:
    """`ax` shows the square around `box` of the scene and path (a zoom), and `host` marks it with `label`."""
    draw_scene(ax, scene, show_poses=False, label_obstacles=False)
    side = max(box[2] - box[0], box[3] - box[1])
    draw_path(ax, path, scene, step=side / 300.0, cusp_size=3)
    mx, my = (box[0] + box[2]) / 2, (box[1] + box[3]) / 2
    ax.set_xlim(mx - side / 2, mx + side / 2)
    ax.set_ylim(my - side / 2, my + side / 2)
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(f"{label} ({side:.2g} m wide)", fontsize=9)
    if host is not None:
        from matplotlib.patches import Rectangle

        host.add_patch(Rectangle((mx - side / 2, my - side / 2), side, side, fill=False, edgecolor="k", lw=1.0,
                                 ls=":", zorder=7))
        host.annotate(label, (mx + side / 2, my + side / 2), textcoords="offset points", xytext=(2, 2),
                      fontsize=9, fontweight="bold", zorder=7)


def path_legend_handles(path: Path | None, scene: Scene | None = None) -> list:
    """Legend entries for what a path drawing shows: forward/reverse only where driven, cusps only if any."""
    from matplotlib.lines import Line2D

    handles = []
    if scene is not None:
        handles += [Line2D([], [], color=START_COLOR, marker="o", lw=1.8, label="start (heading)"),
                    Line2D([], [], color=GOAL_COLOR, marker="o", lw=1.8, label="goal (heading)")]
    if path is None or not path:
        return handles
    dirs = {p.direction for p in path.primitives if p.length > 0}
    if 1 in dirs:
        handles.append(Line2D([], [], color=FORWARD_COLOR, lw=2, label="forward"))
    if -1 in dirs:
        handles.append(Line2D([], [], color=REVERSE_COLOR, lw=2, ls="--", label="reverse"))
    if path.cusps:
        handles.append(Line2D([], [], color="k", marker="D", ls="", label=f"cusp ({path.cusps})"))
    return handles


def plot_scene(scene: Scene, path: Path | None = None, out: str | FilePath | None = None,
               title: str | None = None, footprints: int = 12):
    """The scene (and path) with axes in metres, a legend outside the axes listing only what is drawn, and
    zooms (up to two, right of the scene) where cusps cluster. `title` defaults to the scene name (the CLI gives
    planner, length, cusps and time)."""
    w = max(scene.bounds[2] - scene.bounds[0], 1e-9)
    h = scene.bounds[3] - scene.bounds[1]
    boxes = cusp_clusters(path, scene) if path is not None and path else []
    height = min(8 * h / w, 10) + 0.8
    if boxes:  # zooms in a column right of the scene, under the legend
        fig = plt.figure(figsize=(8 + 0.3 * height, height))
        gs = fig.add_gridspec(3, 2, width_ratios=[8, 0.3 * height], height_ratios=[1.25, 1, 1], hspace=0.6)
        ax = fig.add_subplot(gs[:, 0])
        for i, box in enumerate(boxes):
            draw_zoom(fig.add_subplot(gs[i + 1, 1]), scene, path, box, "AB"[i], host=ax)
    else:
        fig, ax = plt.subplots(figsize=(8, height))
    draw_scene(ax, scene)
    if path is not None and path:
        draw_path(ax, path, scene, footprints=footprints)
    handles = path_legend_handles(path, scene)
    if footprints and path is not None and path:
        handles.append(MplPolygon(np.zeros((3, 2)), closed=True, fill=False, edgecolor="#555555", lw=0.6,
                                  label="footprint"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=9,
              frameon=False)
    ax.set_title(title or scene.name, fontsize=11)
    if out is not None:
        fig.savefig(out, dpi=130, bbox_inches="tight")
        plt.close(fig)
    return fig
