"""Drawing scenes, stage artefacts and paths with matplotlib (the entry points choose the headless backend).

Where labels, notes and zooms go is `starplanner.plot_layout`'s; its public names are importable from here too."""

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
from starplanner.plot_layout import LEADER as LEADER  # placement: also importable from here
from starplanner.plot_layout import PlacedLabel, cusp_clusters
from starplanner.plot_layout import cusp_count as cusp_count
from starplanner.plot_layout import cusp_points as cusp_points
from starplanner.plot_layout import free_spot as free_spot
from starplanner.scene import Pose, Scene

# Okabe & Ito's colour-blind-safe palette (https://jfly.uni-koeln.de/color/), black left out for paths.
OKABE_ITO = {"blue": "#0072B2", "vermillion": "#D55E00", "bluish green": "#009E73", "reddish purple": "#CC79A7",
             "orange": "#E69F00", "sky blue": "#56B4E9", "yellow": "#F0E442", "black": "#000000"}
FORWARD_COLOR = OKABE_ITO["blue"]
REVERSE_COLOR = OKABE_ITO["vermillion"]
START_COLOR = OKABE_ITO["bluish green"]
GOAL_COLOR = OKABE_ITO["reddish purple"]
# the star planners' offset polygons (C-obstacles, eqs. 1-5): translucent orange, as in the paper's figures
OFFSET_STYLE = {"facecolor": "#f4a23a22", "edgecolor": "#e08a00", "linewidth": 1.3, "zorder": 1}
# a path the planner gave up on or the validator refused: black, dotted, under the drawn path
REJECTED_STYLE = {"color_fwd": "#000000", "color_rev": "#000000", "lw": 1.4, "alpha": 0.85, "zorder": 3,
                  "cusp_size": 3.5}

# One colour per planner, the same in every figure: fixed (and distinct) for the 17 planners the study compares
# (Okabe-Ito's eight, then Paul Tol's colour-blind-safe "muted" palette, a post-processed variant in a colour near
# its planner's, and two greys), otherwise picked from a few more of Tol's colours by a hash of the name (stable
# across runs, unlike Python's hash()).
_PLANNER_COLORS = {
    "star": "#0072B2", "star-paper": "#56B4E9", "star-reverse": "#009E73", "hybrid-astar": "#E69F00",
    "laumond": "#CC79A7", "reeds-shepp": "#000000", "ompl-rrtstar-rs": "#D55E00", "ompl-rrtconnect-rs": "#332288",
    "ompl-informedrrtstar-rs": "#882255", "ompl-bitstar-rs": "#999933", "ompl-rrtstar-dubins": "#7F7F7F",
    "star-plus": "#CC6677", "hybrid-astar+shortcut": "#DDCC77", "ompl-bitstar-rs+simplify": "#117733",
    "ompl-rrtconnect-rs+simplify": "#88CCEE", "ompl-rrtconnect-rs+shortcut": "#AA4499",
    "ompl-bitstar-dubins": "#44AA99",
}
_FALLBACK = ["#6699CC", "#EE99AA", "#EECC66", "#994455", "#997700", "#004488", "#F0E442", "#595959"]


def planner_color(name: str) -> str:
    """The colour of planner `name` (a name or a study's label) in every figure, "#rrggbb": a fixed, colour-blind-safe
    mapping; a tuned variant (`ompl-rrtstar-rs-tuned`) is its planner's colour darkened by a third.

    >>> planner_color("ompl-rrtstar-rs"), planner_color("ompl-rrtstar-rs-tuned")
    ('#D55E00', '#8e3f00')
    """
    if "-tuned" in name and name not in _PLANNER_COLORS:
        base = planner_color(name.replace("-tuned", "", 1))
        return "#" + "".join(f"{round(int(base[i:i + 2], 16) * 2 / 3):02x}" for i in (1, 3, 5))
    return _PLANNER_COLORS.get(name) or _FALLBACK[zlib.crc32(name.encode()) % len(_FALLBACK)]


def format_time(seconds: float) -> str:
    """A planning time as a reader wants it: "0.43 ms", "3.8 ms", "76 ms", "1.24 s", "15.0 s"."""
    if not math.isfinite(seconds):
        return "n/a"
    ms = 1e3 * seconds
    if ms < 1.0:
        return f"{ms:.2g} ms"
    if ms < 10.0:
        return f"{ms:.1f} ms"
    if ms < 1000.0:
        return f"{ms:.0f} ms"
    return f"{seconds:.3g} s" if seconds < 10 else f"{seconds:.1f} s"


def plain_number(v: float) -> str:
    """A tick value as a plain number: 0.001, 0.02, 0.5, 3, 60, 2000 (never 6x10^1)."""
    if v <= 0 or not math.isfinite(v):
        return f"{v:g}"
    if v >= 1:
        return f"{v:.0f}" if abs(v - round(v)) < 1e-9 * v else f"{v:.3g}"
    digits = 2 - math.floor(math.log10(v) + 1e-12)  # three significant digits, zeros dropped
    return f"{v:.{digits}f}".rstrip("0").rstrip(".")


def plain_log_axis(ax, which: str = "both") -> None:
    """Log axes of `ax` ("x", "y" or "both") labelled with plain numbers: decades (0.01, 0.1, 1, 10, 100) and,
    where fewer than three decades are in view at draw time, 2 and 5 times them too."""
    from matplotlib.ticker import FuncFormatter

    for name in ("x", "y") if which == "both" else (which,):
        axis = getattr(ax, f"{name}axis")
        if axis.get_scale() != "log":
            continue

        def minor(v, _pos, axis=axis):
            lo, hi = sorted(axis.get_view_interval())
            lead = round(v / 10 ** math.floor(math.log10(v) + 1e-12)) if v > 0 else 0
            if lo <= 0 or lead not in (2, 5):
                return ""
            decades = math.floor(math.log10(hi) + 1e-9) - math.ceil(math.log10(lo) - 1e-9) + 1
            return plain_number(v) if decades < 3 else ""

        axis.set_major_formatter(FuncFormatter(lambda v, _pos: plain_number(v)))
        axis.set_minor_formatter(FuncFormatter(minor))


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


def draw_pose(ax, pose: Pose, color: str, label: str | None = None, scale: float = 1.0, bounds=None,
              scene: Scene | None = None, avoid=(), after=()):
    """A dot and a heading arrow of length `scale`, shortened so that its tip stays inside `bounds`; `label`
    where it falls on no obstacle or wall of `scene` and clear of `avoid` (shapely geometries) and of the
    labels `after`. Returns the label (a `PlacedLabel`), or None."""
    from shapely.geometry import LineString

    if bounds is not None:
        scale = _clip_arrow(pose, scale, bounds)
    ax.plot(pose.x, pose.y, "o", color=color, ms=5, zorder=6)
    tip = (pose.x + scale * math.cos(pose.theta), pose.y + scale * math.sin(pose.theta))
    ax.annotate("", xy=tip, xytext=(pose.x, pose.y), arrowprops={"arrowstyle": "->", "color": color, "lw": 1.8},
                zorder=6)
    if not label:
        return None
    arrow = LineString([(pose.x, pose.y), tip]) if scale > 0 else None
    return PlacedLabel(ax, (pose.x, pose.y), label, scene, [*avoid, arrow], after, color=color, zorder=6)


def path_outline(path: Path | None):
    """`path`'s trace as a shapely geometry (for labels to keep clear of), or None."""
    from shapely.geometry import LineString

    if path is None or not path or path.length <= 0:
        return None
    xy = path.sample(max(path.length / 200.0, 1e-6))[:, :2]
    return LineString(xy) if len(xy) > 1 else None


def draw_scene(ax, scene: Scene, *, show_poses: bool = True, label_obstacles: bool = True, avoid=()) -> None:
    """The workspace, its obstacles (numbered with `label_obstacles`) and, with `show_poses`, start and goal
    (footprint, heading arrow, a label placed off obstacles and walls and, where it can, clear of `avoid`:
    shapely geometries such as `path_outline` of the path to be drawn); equal axes in metres."""
    xmin, ymin, xmax, ymax = scene.bounds
    ax.plot([xmin, xmax, xmax, xmin, xmin], [ymin, ymin, ymax, ymax, ymin], color="k", lw=1.2)
    for i, o in enumerate(scene.obstacles):
        draw_polygon(ax, o, facecolor="#7a7a7a", edgecolor="#333333", linewidth=1.0, zorder=2)
        c = o.representative_point()
        if label_obstacles and len(scene.obstacles) <= 30:
            ax.annotate(str(i), (c.x, c.y), color="white", fontsize=7, ha="center", va="center", zorder=3)
    ax.set_aspect("equal")
    label_axes(ax)
    pad = 0.02 * scene.extent
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    if show_poses:  # after the limits: the labels are placed by their size in data units
        from shapely.geometry import Polygon as ShapelyPolygon

        scale = 1.2 * scene.vehicle.length
        corners = {}
        for pose, color in ((scene.start, START_COLOR), (scene.goal, GOAL_COLOR)):
            c = footprint_corners(scene.vehicle, np.array([[pose.x, pose.y, pose.theta]]))[0]
            ax.add_patch(MplPolygon(c, closed=True, fill=False, edgecolor=color, lw=1.2, zorder=5))
            corners[color] = ShapelyPolygon(c)
            if not scene.vehicle.centred:  # the body off its tracking point: mark the point the pose is of
                ax.plot([pose.x], [pose.y], "o", ms=3.5, color=color, zorder=6)
        avoid = [g for g in avoid if g is not None]
        start = draw_pose(ax, scene.start, START_COLOR, "start", scale, scene.bounds, scene,
                          avoid=[*avoid, corners[START_COLOR]])
        draw_pose(ax, scene.goal, GOAL_COLOR, "goal", scale, scene.bounds, scene,
                  avoid=[*avoid, corners[START_COLOR], corners[GOAL_COLOR]], after=[start])


def draw_path(ax, path: Path, scene: Scene | None = None, *, step: float | None = None,
              footprints: int = 0, color_fwd: str = FORWARD_COLOR, color_rev: str = REVERSE_COLOR,
              lw: float = 2.0, label: str | None = None, alpha: float = 1.0, zorder: int = 4,
              cusp_size: float = 5, ls: str | None = None) -> None:
    """Forward pieces solid, reverse pieces dashed in another colour (`ls`: one line style for both), cusps as
    black diamonds."""
    step = step or max(path.length / 400.0, 1e-3)
    labelled = False
    for prim in path.primitives:
        if prim.length == 0:
            continue
        n = max(2, math.ceil(prim.length / step) + 1)
        xy = prim.pose_at(np.linspace(0, prim.length, n))
        fwd = prim.direction > 0
        style = ls or ("-" if fwd else "--")
        ax.plot(xy[:, 0], xy[:, 1], color=color_fwd if fwd else color_rev, lw=lw, ls=style,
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


def _geometries(offsets) -> list:
    """`offsets` as a list of shapely geometries: one geometry, an iterable of them, or None."""
    if offsets is None:
        return []
    if hasattr(offsets, "geom_type"):
        return [] if offsets.is_empty else [offsets]
    return [g for g in offsets if not g.is_empty]


def star_offsets(result, scene: Scene) -> list:
    """The offset polygons a star planner's run built (`result.artefacts["star"].env.merged`), in `scene`'s frame
    (the planners plan, and keep their artefacts, in a frame centred on the scene: `starplanner.frame`), for
    `plot_scene(..., offsets=)`; [] for other planners or a run that built none."""
    import shapely

    from starplanner.frame import local_frame

    env = getattr(getattr(result, "artefacts", {}).get("star"), "env", None)
    if env is None:
        return []
    frame = local_frame(scene)
    if frame.is_identity:
        return list(env.merged)
    return [shapely.transform(g, lambda c: c + np.array([frame.dx, frame.dy])) for g in env.merged]


def _first_collision(rejected: Path, scene: Scene) -> tuple[float, float] | None:
    """(x, y) where `rejected` first collides in `scene` (the shared collision model), or None."""
    from starplanner.metrics import evaluate

    s = evaluate(rejected, scene, with_clearance=False).first_collision_s
    if s is None:
        return None
    for prim in rejected.primitives:
        if s <= prim.length or prim is rejected.primitives[-1]:
            x, y = prim.pose_at(min(max(s, 0.0), prim.length))[:2]
            return float(x), float(y)
        s -= prim.length
    return None


def _draw_layers(ax, scene: Scene, path: Path | None, rejected: Path | None, offsets: list, *,
                 footprints: int = 0, step: float | None = None, cusp_size: float = 5, hit=None) -> None:
    """What plot_scene and its zooms draw over the scene: offsets, the rejected path (and its first collision),
    then the path."""
    for g in offsets:
        draw_polygon(ax, g, **OFFSET_STYLE)
    if rejected is not None and rejected:
        draw_path(ax, rejected, scene, step=step, ls=":", **{**REJECTED_STYLE, "cusp_size": 0.7 * cusp_size})
        if hit is not None:
            ax.plot(*hit, "X", color="#000000", ms=1.8 * cusp_size, markeredgecolor="white", zorder=7, ls="")
    if path is not None and path:
        draw_path(ax, path, scene, footprints=footprints, step=step, cusp_size=cusp_size)


def draw_zoom(ax, scene: Scene, path: Path | None, box, label: str, host=None, *, rejected: Path | None = None,
              offsets=None, hit=None) -> None:
    """`ax` shows the square around `box` of the scene and path (a zoom), and `host` marks it with `label`."""
    draw_scene(ax, scene, show_poses=False, label_obstacles=False)
    side = max(box[2] - box[0], box[3] - box[1])
    _draw_layers(ax, scene, path, rejected, _geometries(offsets), step=side / 300.0, cusp_size=3, hit=hit)
    mx, my = (box[0] + box[2]) / 2, (box[1] + box[3]) / 2
    ax.set_xlim(mx - side / 2, mx + side / 2)
    ax.set_ylim(my - side / 2, my + side / 2)
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(f"{label} ({side:.2g} m wide)", fontsize=9)
    if host is not None:
        from matplotlib.patches import Rectangle
        from shapely.geometry import box as shapely_box

        host.add_patch(Rectangle((mx - side / 2, my - side / 2), side, side, fill=False, edgecolor="k", lw=1.0,
                                 ls=":", zorder=7))
        corner = (mx + side / 2, my + side / 2)
        square = shapely_box(mx - side / 2, my - side / 2, mx + side / 2, my + side / 2)
        PlacedLabel(host, corner, label, scene, [square], fontweight="bold", zorder=7)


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
               title: str | None = None, footprints: int = 12, *, rejected: Path | None = None, offsets=None):
    """The scene (and path) with axes in metres, a legend outside the axes listing only what is drawn, and
    zooms (up to two, right of the scene) where cusps cluster. `title` defaults to the scene name (the CLI gives
    planner, length, cusps and time).

    For a run that failed: `rejected` is a path the planner gave up on or the validator refused
    (`PlanResult.rejected_path`), drawn black and dotted with its first collision marked (X); `offsets` is
    geometry to draw under everything as the planner's offset polygons (C-obstacles): a shapely Polygon or
    MultiPolygon, or an iterable of them, in the scene's frame: `star_offsets(result, scene)` gives a star
    planner's (`result.artefacts["star"].env.merged` is in the planning frame, which differs for a scene far
    from the origin). Both are in the legend when drawn."""
    w = max(scene.bounds[2] - scene.bounds[0], 1e-9)
    h = scene.bounds[3] - scene.bounds[1]
    has_path = path is not None and bool(path)
    has_rejected = rejected is not None and bool(rejected)
    geoms = _geometries(offsets)
    hit = _first_collision(rejected, scene) if has_rejected else None
    boxes = cusp_clusters(path, scene) if has_path else cusp_clusters(rejected, scene) if has_rejected else []
    height = min(8 * h / w, 10) + 0.8
    if boxes:  # zooms in a column right of the scene, under the legend
        fig = plt.figure(figsize=(8 + 0.3 * height, height))
        gs = fig.add_gridspec(3, 2, width_ratios=[8, 0.3 * height], height_ratios=[1.25, 1, 1], hspace=0.6)
        ax = fig.add_subplot(gs[:, 0])
        for i, box in enumerate(boxes):
            draw_zoom(fig.add_subplot(gs[i + 1, 1]), scene, path if has_path else None, box, "AB"[i], host=ax,
                      rejected=rejected, offsets=geoms, hit=hit)
    else:
        fig, ax = plt.subplots(figsize=(8, height))
    draw_scene(ax, scene, avoid=[path_outline(path), path_outline(rejected)])
    _draw_layers(ax, scene, path, rejected, geoms, footprints=footprints, hit=hit)
    handles = path_legend_handles(path, scene)
    if footprints and has_path:
        handles.append(MplPolygon(np.zeros((3, 2)), closed=True, fill=False, edgecolor="#555555", lw=0.6,
                                  label="footprint"))
    if has_rejected:
        from matplotlib.lines import Line2D

        handles.append(Line2D([], [], color=REJECTED_STYLE["color_fwd"], lw=REJECTED_STYLE["lw"], ls=":",
                              label=f"rejected path ({rejected.length:.2f} m)"))
        if hit is not None:
            handles.append(Line2D([], [], color="#000000", marker="X", ls="", markeredgecolor="white", ms=9,
                                  label="its first collision"))
    if geoms:
        handles.append(MplPolygon(np.zeros((3, 2)), closed=True, facecolor=OFFSET_STYLE["facecolor"],
                                  edgecolor=OFFSET_STYLE["edgecolor"], lw=OFFSET_STYLE["linewidth"],
                                  label="offset polygons"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=9,
              frameon=False)
    ax.set_title(title or scene.name, fontsize=11)
    if out is not None:
        fig.savefig(out, dpi=130, bbox_inches="tight")
        plt.close(fig)
    return fig
