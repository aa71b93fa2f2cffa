"""Drawing scenes, stage artefacts and paths with matplotlib (the entry points choose the headless backend)."""

from __future__ import annotations

import math
from pathlib import Path as FilePath

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Polygon as MplPolygon

from starplanner.collision import footprint_corners
from starplanner.path import Path
from starplanner.scene import Pose, Scene

FORWARD_COLOR = "#1f5fbf"
REVERSE_COLOR = "#d2452f"


def draw_polygon(ax, poly, **kw) -> None:
    """A shapely Polygon or MultiPolygon (holes drawn as outlines)."""
    geoms = getattr(poly, "geoms", [poly])
    for g in geoms:
        ax.add_patch(MplPolygon(np.asarray(g.exterior.coords), closed=True, **kw))
        for hole in g.interiors:
            h = np.asarray(hole.coords)
            ax.plot(h[:, 0], h[:, 1], color=kw.get("edgecolor", "k"), lw=kw.get("linewidth", 1))


def draw_pose(ax, pose: Pose, color: str, label: str | None = None, scale: float = 1.0) -> None:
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
        draw_pose(ax, scene.start, "#2a9d3a", "start", scale)
        draw_pose(ax, scene.goal, "#8e2ab3", "goal", scale)
        for pose, color in ((scene.start, "#2a9d3a"), (scene.goal, "#8e2ab3")):
            c = footprint_corners(scene.vehicle, np.array([[pose.x, pose.y, pose.theta]]))[0]
            ax.add_patch(MplPolygon(c, closed=True, fill=False, edgecolor=color, lw=1.2, zorder=5))
    ax.set_aspect("equal")
    pad = 0.02 * scene.extent
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)


def draw_path(ax, path: Path, scene: Scene | None = None, *, step: float | None = None,
              footprints: int = 0, color_fwd: str = FORWARD_COLOR, color_rev: str = REVERSE_COLOR,
              lw: float = 2.0, label: str | None = None, alpha: float = 1.0, zorder: int = 4) -> None:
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
            ax.plot(e.x, e.y, "D", color="k", ms=5, zorder=zorder + 1)
    if footprints and scene is not None and path.length > 0:
        samples = path.sample(path.length / footprints)
        idx = np.linspace(0, len(samples) - 1, footprints + 1).round().astype(int)
        for c in footprint_corners(scene.vehicle, samples[idx, :3]):
            ax.add_patch(MplPolygon(c, closed=True, fill=False, edgecolor="#555555", lw=0.6, alpha=0.6,
                                    zorder=zorder - 1))


def plot_scene(scene: Scene, path: Path | None = None, out: str | FilePath | None = None,
               title: str | None = None, footprints: int = 12):
    fig, ax = plt.subplots(figsize=(8, 8 * (scene.bounds[3] - scene.bounds[1]) /
                                    max(scene.bounds[2] - scene.bounds[0], 1e-9) + 0.6))
    draw_scene(ax, scene)
    if path is not None and path:
        draw_path(ax, path, scene, footprints=footprints)
        from matplotlib.lines import Line2D

        ax.legend(handles=[Line2D([], [], color=FORWARD_COLOR, lw=2, label="forward"),
                           Line2D([], [], color=REVERSE_COLOR, lw=2, ls="--", label="reverse"),
                           Line2D([], [], color="k", marker="D", ls="", label="cusp")],
                  loc="upper left", fontsize=8)
    ax.set_title(title or scene.name)
    fig.tight_layout()
    if out is not None:
        fig.savefig(out, dpi=130)
        plt.close(fig)
    return fig
