"""Where things go on a plot: labels of points off obstacles and walls (`PlacedLabel`), notes in a panel's free
spot (`free_spot`), and the places a full view cannot show, where a path's cusps cluster (`cusp_clusters`: the
zooms `starplanner.plot` draws). Everything here is also importable from `starplanner.plot`."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.text import Annotation
from matplotlib.transforms import IdentityTransform

from starplanner.path import Path
from starplanner.scene import Pose, Scene

# where a pose's label may go, in order of preference: offset (points) from the pose and the text's alignment; first
# next to the pose, then farther out (with a leader line) for poses in bays and corridors too narrow for a label
_NEAR_SPOTS = (((6, -4), "left", "top"), ((6, 4), "left", "bottom"), ((-6, 4), "right", "bottom"),
               ((-6, -4), "right", "top"), ((9, 0), "left", "center"), ((-9, 0), "right", "center"),
               ((0, -9), "center", "top"), ((0, 9), "center", "bottom"))
_DIRECTIONS = ((0, -1), (0, 1), (1, 0), (-1, 0), (0.7, -0.7), (-0.7, -0.7), (0.7, 0.7), (-0.7, 0.7))
_LABEL_SPOTS = _NEAR_SPOTS + tuple(
    ((r * dx, r * dy), "left" if dx > 0 else "right" if dx < 0 else "center",
     "bottom" if dy > 0 else "top" if dy < 0 else "center")
    for r in (18, 30, 45, 60, 80, 100) for dx, dy in _DIRECTIONS)
LEADER = 12.0  # points: a label farther from its point than this gets a leader line


def _points_per_unit(ax) -> float:
    """Points per data unit along x of `ax` as it is now (final once the figure's layout is)."""
    (x0, _), (x1, _) = ax.transData.transform([(0.0, 0.0), (1.0, 0.0)])
    return max(abs(x1 - x0) * 72.0 / ax.figure.dpi, 1e-12)


def _obstacle_union(scene: Scene | None):
    """All of `scene`'s obstacles as one geometry (None without any), computed once per scene."""
    import shapely

    if scene is None or not scene.obstacles:
        return None
    union = scene.__dict__.get("_plot_obstacle_union")
    if union is None:
        union = shapely.union_all(list(scene.obstacles))
        object.__setattr__(scene, "_plot_obstacle_union", union)  # a memo, not a field (scenes are immutable)
    return union


def _label_spot(ax, pose, text: str, fontsize: float, scene: Scene | None, avoid=()):
    """The first of `_LABEL_SPOTS` around `pose` (a Pose or (x, y)) whose text box (estimated, with a margin)
    stays inside the workspace, off every obstacle and the walls, and clear of `avoid` (shapely geometries:
    arrows, other labels); the first one off obstacles and walls if none is clear of all, else the default.
    Returns (offset in points, ha, va, box)."""
    from shapely.geometry import box as make_box

    px, py = (pose.x, pose.y) if isinstance(pose, Pose) else (float(pose[0]), float(pose[1]))
    ppu = _points_per_unit(ax)
    w, h = 1.2 * 0.6 * fontsize * len(text) / ppu, 1.15 * fontsize / ppu
    walls = None
    obstacles = _obstacle_union(scene)
    if scene is not None:
        x0, y0, x1, y1 = scene.bounds
        m = 2.0 / ppu  # the wall's line width
        walls = make_box(x0 + m, y0 + m, x1 - m, y1 - m)
    fallback = None
    for (dx, dy), ha, va in _LABEL_SPOTS:
        ax_ = px + dx / ppu
        ay = py + dy / ppu
        left = ax_ - (w if ha == "right" else w / 2 if ha == "center" else 0.0)
        bottom = ay - (h if va == "top" else h / 2 if va == "center" else 0.0)
        b = make_box(left, bottom, left + w, bottom + h)
        if walls is not None and (not walls.contains(b) or (obstacles is not None and b.intersects(obstacles))):
            continue
        if fallback is None:
            fallback = ((dx, dy), ha, va, b)
        if not any(b.intersects(g) for g in avoid):
            return (dx, dy), ha, va, b
    return fallback or (_LABEL_SPOTS[0][0], _LABEL_SPOTS[0][1], _LABEL_SPOTS[0][2], None)


class PlacedLabel(Annotation):
    """A label of the point `xy` that picks its spot (`_label_spot`: off obstacles and walls, clear of `avoid`
    and of the labels `after`) each time it is drawn, when the layout is final and a point's size in data units
    known; with a thin leader line back to `xy` when it lands farther than `LEADER` points (out of a bay)."""

    def __init__(self, ax, xy, text: str, scene: Scene | None, avoid=(), after=(), fontsize: float = 9, **kw):
        super().__init__(text, xy, xytext=(0, 0), textcoords="offset points", fontsize=fontsize,
                         arrowprops={"arrowstyle": "-", "color": kw.get("color", "k"), "lw": 0.7, "alpha": 0.8,
                                     "shrinkA": 2, "shrinkB": 3}, **kw)
        self._scene, self._avoid, self._after = scene, [g for g in avoid if g is not None], list(after)
        self.box = None
        self.set_transform(IdentityTransform())
        ax.add_artist(self)
        self.place()  # a first guess (and the spot of a figure never drawn)

    def place(self) -> None:
        avoid = [*self._avoid, *(o.box for o in self._after if o.box is not None)]
        offset, ha, va, self.box = _label_spot(self.axes, self.xy, self.get_text(), self.get_fontsize(),
                                               self._scene, avoid)
        self.xyann = offset
        self.set_horizontalalignment(ha)
        self.set_verticalalignment(va)
        self.arrow_patch.set_visible(math.hypot(*offset) > LEADER)

    def draw(self, renderer):
        self.place()
        super().draw(renderer)


def free_spot(ax, scene: Scene | None, width_pt: float, height_pt: float, candidates, avoid=(), strict=False):
    """The first of `candidates` ((x, y, ha, va) in axes fractions) where a box of the given size in points stays
    inside `scene`'s workspace, off its obstacles and clear of `avoid` (shapely geometries), and clear of start
    and goal; the first inside and off the obstacles if none is clear of all; else the first (with `strict`,
    None instead of either fallback). For notes inside a panel that must not cover what it shows: call it once
    the figure's layout is final (after a draw), when a point's size in data units is known."""
    import shapely
    from shapely.geometry import box as make_box

    ppu = _points_per_unit(ax)
    w, h = width_pt / ppu, height_pt / ppu
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    obstacles = _obstacle_union(scene)
    inside = None
    if scene is not None:
        m = 3.0 / ppu
        inside = make_box(scene.bounds[0] + m, scene.bounds[1] + m, scene.bounds[2] - m, scene.bounds[3] - m)
        reach = 1.2 * scene.vehicle.length + 10.0 / ppu  # a pose's footprint, arrow and label
        avoid = [*avoid, *(shapely.Point(p.x, p.y).buffer(reach) for p in (scene.start, scene.goal))]
    fallback = None
    for fx, fy, ha, va in candidates:
        x, y = x0 + fx * (x1 - x0), y0 + fy * (y1 - y0)
        left = x - (w if ha == "right" else w / 2 if ha == "center" else 0.0)
        bottom = y - (h if va == "top" else h / 2 if va == "center" else 0.0)
        b = make_box(left, bottom, left + w, bottom + h)
        if (inside is not None and not inside.contains(b)) or (obstacles is not None and b.intersects(obstacles)):
            continue
        if fallback is None:
            fallback = (fx, fy, ha, va)
        if not any(b.intersects(g) for g in avoid):
            return fx, fy, ha, va
    return None if strict else fallback or candidates[0]


def cusp_points(path: Path) -> np.ndarray:
    """(x, y) of every cusp (change of driving direction) of `path`."""
    moving = path.moving()
    pts = [(a.end.x, a.end.y) for a, b in zip(moving, moving[1:], strict=False) if a.direction != b.direction]
    return np.asarray(pts, float).reshape(-1, 2)


def cusp_count(path: Path, box) -> int:
    """How many of `path`'s cusps lie in `box` (xmin, ymin, xmax, ymax)."""
    pts = cusp_points(path)
    return int(((pts[:, 0] >= box[0]) & (pts[:, 0] <= box[2]) & (pts[:, 1] >= box[1]) & (pts[:, 1] <= box[3])).sum())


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
