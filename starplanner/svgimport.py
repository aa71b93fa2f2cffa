"""Scenes from SVG drawings: every rectangle, polygon and closed path becomes an obstacle polygon.

Parsing and transforms are svgelements' (a maintained SVG library): group and element transforms are applied,
curves are flattened to points. Coordinates are the drawing's user units (the viewBox's), not pixels.

`benchmr=True` reproduces Bench-MR's convention (its SvgPolygonLoader): y flipped, (x, y) -> (x, -y), so its
maps and query coordinates line up; Bench-MR also replaces non-convex polygons by their convex hulls, which
`convex_hull=True` offers (by default polygons are kept as drawn).
"""

from __future__ import annotations

import math
from pathlib import Path as FilePath

import numpy as np
import shapely
from shapely.geometry import Polygon

from starplanner.scene import Pose, Scene, SceneError, Vehicle, World, make_polygon

_CURVE_POINTS = 8  # points per curved segment when flattening


def _svg(path: str | FilePath):
    try:
        import svgelements as se
    except ImportError as exc:  # pragma: no cover - a declared dependency
        raise SceneError("SVG import needs the svgelements package") from exc
    try:
        doc = se.SVG.parse(str(path), reify=False)
    except FileNotFoundError:
        raise SceneError(f"{path}: cannot read (no such file)") from None
    except Exception as exc:  # the parser raises many kinds; the message is what matters
        raise SceneError(f"{path}: not a readable SVG ({exc})") from None
    return se, doc


def svg_polygons(path: str | FilePath, *, flip_y: bool = False) -> list[np.ndarray]:
    """The closed shapes of an SVG file as vertex arrays in user units (each subpath of a path separately)."""
    se, doc = _svg(path)
    unview = ~se.Matrix(doc.viewbox_transform) if doc.viewbox_transform else se.Matrix()
    rings: list[np.ndarray] = []
    for el in doc.elements():
        if isinstance(el, (se.Rect, se.Polygon, se.Polyline, se.Circle, se.Ellipse)):
            el = se.Path(el)
        if not isinstance(el, se.Path):
            continue
        p = el * unview
        p.reify()
        for sub in p.as_subpaths():
            pts: list[tuple[float, float]] = []
            for seg in sub:
                if isinstance(seg, se.Move):
                    pts.append((seg.end.x, seg.end.y))
                elif isinstance(seg, (se.Line, se.Close)):
                    if seg.end is not None:
                        pts.append((seg.end.x, seg.end.y))
                elif seg.end is not None:  # curves and arcs: flattened
                    for t in np.linspace(0, 1, _CURVE_POINTS + 1)[1:]:
                        q = seg.point(t)
                        pts.append((q.x, q.y))
            xy = np.array(pts, float)
            if len(xy) >= 2 and np.allclose(xy[0], xy[-1]):
                xy = xy[:-1]
            if len(xy) >= 3:
                if flip_y:
                    xy[:, 1] = -xy[:, 1]
                rings.append(xy)
    return rings


def vehicle_from_svg(path: str | FilePath, turning_radius: float) -> Vehicle:
    """A vehicle whose footprint is the bounding box of the drawing's shapes (Bench-MR's robot shapes)."""
    rings = svg_polygons(path)
    if not rings:
        raise SceneError(f"{path}: no shapes to take a footprint from")
    allpts = np.vstack(rings)
    w, h = np.ptp(allpts[:, 0]), np.ptp(allpts[:, 1])
    return Vehicle(float(max(w, h)), float(min(w, h)), float(turning_radius))


def obstacles_from_svg(path: str | FilePath, *, benchmr: bool = False, convex_hull: bool = False
                       ) -> list[Polygon]:
    polys = []
    for i, xy in enumerate(svg_polygons(path, flip_y=benchmr)):
        poly = Polygon(xy)
        if not poly.is_valid:
            poly = shapely.make_valid(poly)
            parts = [g for g in getattr(poly, "geoms", [poly]) if isinstance(g, Polygon) and g.area > 0]
            if not parts:
                raise SceneError(f"{path}: shape {i} is not a polygon")
            poly = max(parts, key=lambda g: g.area)
        if convex_hull:
            poly = poly.convex_hull
        poly = shapely.simplify(poly, 1e-9)
        polys.append(make_polygon(Polygon(poly.exterior.coords), f"{path}: shape {i}"))
    return polys


def _parse_pose(text: str | None, where: str) -> Pose | None:
    if text is None:
        return None
    try:
        x, y, deg = (float(v) for v in text.split(","))
    except ValueError:
        raise SceneError(f"{where}: expected x,y,heading_deg, got {text!r}") from None
    return Pose(x, y, math.radians(deg))


def _first_free(world: World, corner: str) -> Pose:
    """A free pose nearest the given corner of the bounds (used when no start or goal is given)."""
    xmin, ymin, xmax, ymax = world.bounds
    xs = np.linspace(xmin, xmax, 60)
    ys = np.linspace(ymin, ymax, 60)
    gx, gy = np.meshgrid(xs, ys)
    cx, cy = (xmin, ymin) if corner == "low" else (xmax, ymax)
    order = np.argsort(np.hypot(gx - cx, gy - cy), axis=None)
    cand = np.column_stack([gx.ravel()[order], gy.ravel()[order], np.zeros(order.size)])
    for th in (0.0, math.pi / 2):
        cand[:, 2] = th
        ok = np.flatnonzero(world.checker.poses_valid(cand))
        if len(ok):
            x, y, t = cand[ok[0]]
            return Pose(float(x), float(y), float(t))
    raise SceneError("no free pose found for the vehicle in this map")


def scene_from_svg(path: str | FilePath, vehicle: Vehicle, *, start: Pose | None = None, goal: Pose | None = None,
                   benchmr: bool = False, convex_hull: bool = False, bounds=None, margin: float = 0.0,
                   name: str | None = None, note: str = "") -> Scene:
    """A scene whose obstacles are the SVG's shapes. Bounds default to the obstacles' bounding box (as Bench-MR)
    grown by `margin`; without start or goal, free poses near the lower-left and upper-right corners are used."""
    obstacles = obstacles_from_svg(path, benchmr=benchmr, convex_hull=convex_hull)
    if not obstacles:
        raise SceneError(f"{path}: no obstacles found")
    if bounds is None:
        x0, y0, x1, y1 = shapely.union_all(obstacles).bounds
        bounds = (x0 - margin, y0 - margin, x1 + margin, y1 + margin)
    name = name or FilePath(path).stem
    world = World(tuple(bounds), tuple(obstacles), vehicle)  # probed for free poses, then the scene's own
    if start is None or goal is None:
        start = start or _first_free(world, "low")
        goal = goal or _first_free(world, "high")
        note = (note + " " if note else "") + "Start/goal not given: the free poses nearest two corners were used."
    return Scene.of(world, start, goal, name, note)
