"""Scenes from SVG drawings: every filled rectangle, polygon and closed path becomes an obstacle polygon.

Parsing and transforms are svgelements' (a maintained SVG library): group and element transforms are applied,
curves are flattened to points. Coordinates are the drawing's user units (the viewBox's), not pixels.

By default the scene is the drawing as it looks: its bounds are the drawing's frame (the viewBox, else the
width and height; grown by `margin`), and y is mirrored inside the frame, y -> top + bottom - y, since SVG's y
points down and a scene's up, so x and y are measured from the frame's lower-left corner as the drawing shows
it. Only filled shapes are obstacles: an unfilled one (`fill="none"`, a frame drawn as a stroke) is left out, and
the scene's note says so. Without start or goal, poses are chosen where the star planners can start (see
`starplanner.defaultposes`).

Drawings are read by svgelements after `svg_problem` has found nothing to refuse (a viewBox of zero size, a
<use> containing itself, more than MAX_SVG_ELEMENTS elements once every <use> is inlined), so a 2 KB file of
nested <use> cannot take gigabytes; `import-svg` also reads it in a child whose memory is capped.

`benchmr=True` reproduces Bench-MR's convention (its SvgPolygonLoader) exactly as before: y flipped, (x, y) ->
(x, -y), every shape kept, bounds the obstacles' bounding box (grown by `margin`), so its maps and query
coordinates line up; Bench-MR also replaces non-convex polygons by their convex hulls, which `convex_hull=True`
offers (by default polygons are kept as drawn).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path as FilePath

import numpy as np
import shapely
from shapely.geometry import Polygon

from starplanner.defaultposes import default_poses, first_free
from starplanner.scene import Pose, Scene, SceneError, Vehicle, World, make_polygon

_CURVE_POINTS = 8  # points per curved segment when flattening
#: Most elements a drawing may expand to, every <use> inlined as svgelements inlines it (a 2 KB file of nested
#: <use> expands to 10^7, which took gigabytes): a few KB of parser state each, so well under the memory cap.
MAX_SVG_ELEMENTS = 50_000
_XLINK_HREF = "{http://www.w3.org/1999/xlink}href"


def svg_problem(path: str | FilePath) -> str | None:
    """Why a drawing is refused before svgelements reads it, or None: not XML, a viewBox without a positive
    finite width and height, a <use> that contains itself, or more than MAX_SVG_ELEMENTS elements once every
    <use> is inlined (counted without inlining anything)."""
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(str(path)).getroot()
    except (ET.ParseError, ValueError) as exc:
        return f"not a readable SVG ({exc})"
    vb = root.attrib.get("viewBox")
    if vb is not None:
        try:
            w, h = (float(v) for v in vb.replace(",", " ").split()[2:4])
        except ValueError:
            return f"viewBox {vb!r}: expected four numbers, min-x min-y width height"
        if not (math.isfinite(w) and math.isfinite(h) and w > 0 and h > 0):
            return f"viewBox {vb!r}: width and height must be finite and > 0"
    ids = {e.attrib["id"]: e for e in root.iter() if "id" in e.attrib}
    sizes: dict[int, int] = {}

    def size(e, open_: set[int]) -> int:
        key = id(e)
        if key in sizes:
            return sizes[key]
        if key in open_:
            raise ValueError(f"a <use> contains itself (#{e.attrib.get('id', '?')})")
        open_.add(key)
        n = 1 + sum(size(c, open_) for c in e)
        href = e.attrib.get("href", e.attrib.get(_XLINK_HREF)) if e.tag.rsplit("}", 1)[-1] == "use" else None
        if href and href.startswith("#") and href[1:] in ids:
            n += size(ids[href[1:]], open_)
        open_.discard(key)
        sizes[key] = n = min(n, MAX_SVG_ELEMENTS + 1)  # past the cap, the count need go no further
        return n

    try:
        total = size(root, set())
    except ValueError as exc:
        return str(exc)
    except RecursionError:
        return "elements nested more deeply than the import reads (about 900 levels)"
    if total > MAX_SVG_ELEMENTS:
        return (f"expands to more than {MAX_SVG_ELEMENTS:,} elements once every <use> is inlined (the most an import "
                "reads): flatten or simplify the drawing")
    return None


def _svg(path: str | FilePath):
    try:
        import svgelements as se
    except ImportError as exc:  # pragma: no cover - a declared dependency
        raise SceneError("SVG import needs the svgelements package") from exc
    if not FilePath(path).is_file():
        raise SceneError(f"{path}: cannot read (no such file)")
    if problem := svg_problem(path):
        raise SceneError(f"{path}: {problem}")
    try:
        doc = se.SVG.parse(str(path), reify=False)
    except Exception as exc:  # the parser raises many kinds; the message is what matters
        raise SceneError(f"{path}: not a readable SVG ({exc})") from None
    return se, doc


@dataclass(frozen=True)
class SvgShape:
    """One closed shape of a drawing: its vertices in user units (y as drawn, pointing down), what element it
    came from, and whether it is filled (SVG's default fill is black; `fill="none"` is unfilled)."""

    index: int
    kind: str
    ring: np.ndarray
    filled: bool


def svg_shapes(path: str | FilePath) -> list[SvgShape]:
    """The closed shapes of an SVG file, in document order (each subpath of a path separately), y as drawn."""
    se, doc = _svg(path)
    unview = ~se.Matrix(doc.viewbox_transform) if doc.viewbox_transform else se.Matrix()
    shapes: list[SvgShape] = []
    for el in doc.elements():
        kind = type(el).__name__.lower()
        if isinstance(el, (se.Rect, se.Polygon, se.Polyline, se.Circle, se.Ellipse)):
            fill = el.fill
            el = se.Path(el)
        elif isinstance(el, se.Path):
            fill = el.fill
        else:
            continue
        filled = fill is not None and getattr(fill, "value", None) is not None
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
                shapes.append(SvgShape(len(shapes), kind, xy, filled))
    return shapes


def svg_polygons(path: str | FilePath, *, flip_y: bool = False) -> list[np.ndarray]:
    """The closed shapes of an SVG file as vertex arrays in user units (each subpath of a path separately), filled
    or not; `flip_y`: (x, y) -> (x, -y), Bench-MR's convention."""
    rings = []
    for shape in svg_shapes(path):
        xy = shape.ring.copy()
        if flip_y:
            xy[:, 1] = -xy[:, 1]
        rings.append(xy)
    return rings


def svg_frame(path: str | FilePath) -> tuple[float, float, float, float] | None:
    """The drawing's frame (xmin, ymin, xmax, ymax) in user units, y as drawn: its viewBox, else (0, 0, width,
    height); None when it gives neither."""
    _, doc = _svg(path)
    vb = doc.viewbox
    if vb is not None and vb.width and vb.height and vb.width > 0 and vb.height > 0:
        return (float(vb.x), float(vb.y), float(vb.x + vb.width), float(vb.y + vb.height))
    if doc.values.get("width") is not None and doc.values.get("height") is not None and doc.width > 0 \
            and doc.height > 0:
        return (0.0, 0.0, float(doc.width), float(doc.height))
    return None


def vehicle_from_svg(path: str | FilePath, turning_radius: float) -> Vehicle:
    """A vehicle whose footprint is the bounding box of the drawing's shapes (Bench-MR's robot shapes)."""
    rings = svg_polygons(path)
    if not rings:
        raise SceneError(f"{path}: no shapes to take a footprint from")
    allpts = np.vstack(rings)
    w, h = np.ptp(allpts[:, 0]), np.ptp(allpts[:, 1])
    return Vehicle(float(max(w, h)), float(min(w, h)), float(turning_radius))


def _polygon(xy: np.ndarray, where: str, convex_hull: bool) -> Polygon:
    poly = Polygon(xy)
    if not poly.is_valid:
        poly = shapely.make_valid(poly)
        parts = [g for g in getattr(poly, "geoms", [poly]) if isinstance(g, Polygon) and g.area > 0]
        if not parts:
            raise SceneError(f"{where} is not a polygon")
        poly = max(parts, key=lambda g: g.area)
    if convex_hull:
        poly = poly.convex_hull
    poly = shapely.simplify(poly, 1e-9)
    return make_polygon(Polygon(poly.exterior.coords), where)


@dataclass(frozen=True)
class SvgMap:
    """A drawing read as a map: its obstacles (in the scene's frame), its bounds, and notes on what was left
    out or changed (unfilled shapes, shapes beyond the frame), for the scene's note."""

    obstacles: tuple[Polygon, ...]
    bounds: tuple[float, float, float, float] | None
    notes: tuple[str, ...]


def svg_map(path: str | FilePath, *, benchmr: bool = False, convex_hull: bool = False,
            margin: float = 0.0) -> SvgMap:
    """The obstacles and bounds of a drawing (see the module docstring for the two conventions).

    Parameters
    ----------
    path : str or pathlib.Path
        The SVG file.
    benchmr : bool
        Bench-MR's convention: y -> -y, every shape an obstacle, bounds the obstacles' bounding box.
    convex_hull : bool
        Replace each polygon by its convex hull (Bench-MR).
    margin : float
        Grow the bounds by this on every side (user units, metres in the scene).

    Returns
    -------
    SvgMap
        Obstacles in the scene's frame (y up), the bounds (None where neither a frame nor an obstacle gives
        them), and the notes.
    """
    shapes = svg_shapes(path)
    notes: list[str] = []
    if benchmr:
        kept = shapes
        frame = None
    else:
        kept = [sh for sh in shapes if sh.filled]
        left = [sh for sh in shapes if not sh.filled]
        if left:
            kinds = sorted({sh.kind for sh in left})
            notes.append(f"{len(left)} unfilled shape(s) ({', '.join(kinds)}; fill none) left out: only filled "
                         f"shapes are obstacles.")
            if not kept:
                raise SceneError(f"{path}: every shape is unfilled (fill=\"none\": {len(left)} shape(s)), and only "
                                 f"filled shapes are obstacles; fill the obstacles")
        frame = svg_frame(path)
    obstacles = []
    for sh in kept:
        xy = sh.ring.copy()
        if benchmr:
            xy[:, 1] = -xy[:, 1]
        elif frame is not None:
            xy[:, 1] = frame[1] + frame[3] - xy[:, 1]  # mirrored inside the frame: the drawing's lower edge is ymin
        else:
            xy[:, 1] = -xy[:, 1]
        obstacles.append(_polygon(xy, f"{path}: shape {sh.index}", convex_hull))
    if frame is not None:
        bounds = frame
        outside = sum(not shapely.box(*frame).covers(o) for o in obstacles)
        if outside:
            notes.append(f"{outside} obstacle(s) extend beyond the drawing's frame (kept as drawn; the workspace is "
                         f"the frame).")
    elif obstacles:
        bounds = shapely.union_all(obstacles).bounds
        if not benchmr:
            notes.append("The drawing gives no viewBox or size: the bounds are the obstacles' bounding box, y "
                         "flipped (y -> -y).")
    else:
        bounds = None
    if bounds is not None:
        x0, y0, x1, y1 = bounds
        bounds = (x0 - margin, y0 - margin, x1 + margin, y1 + margin)
    return SvgMap(tuple(obstacles), bounds, tuple(notes))


def obstacles_from_svg(path: str | FilePath, *, benchmr: bool = False, convex_hull: bool = False
                       ) -> list[Polygon]:
    """The obstacle polygons of a drawing (`svg_map`'s), in the scene's frame."""
    return list(svg_map(path, benchmr=benchmr, convex_hull=convex_hull).obstacles)


def scene_from_svg(path: str | FilePath, vehicle: Vehicle, *, start: Pose | None = None, goal: Pose | None = None,
                   benchmr: bool = False, convex_hull: bool = False, bounds=None, margin: float = 0.0,
                   name: str | None = None, note: str = "") -> Scene:
    """A scene whose obstacles are the SVG's (filled) shapes. Bounds default to the drawing's frame (Bench-MR's:
    the obstacles' bounding box) grown by `margin`; without start or goal, `default_poses` chooses them (for
    Bench-MR's maps, as always, the free poses nearest the lower-left and upper-right corners). What was left out
    or chosen is said in the scene's note."""
    m = svg_map(path, benchmr=benchmr, convex_hull=convex_hull, margin=margin)
    if not m.obstacles and (bounds is None and m.bounds is None):
        raise SceneError(f"{path}: no obstacles found")
    bounds = m.bounds if bounds is None else bounds
    name = name or FilePath(path).stem
    world = World(tuple(bounds), tuple(m.obstacles), vehicle)  # probed for free poses, then the scene's own
    notes = [note] if note else []
    notes += list(m.notes)
    if (start is None or goal is None) and benchmr:  # Bench-MR's maps as they always were
        start = start or first_free(world, "low")
        goal = goal or first_free(world, "high")
        notes.append("Start/goal not given: the free poses nearest two corners were used.")
    elif start is None or goal is None:
        start, goal, far = default_poses(world, start, goal)
        notes.append("Start/goal not given: chosen in the star planners' free region (more than z from every "
                     "obstacle, more than d from the walls), near the lower-left and upper-right corners.")
        notes += [far] if far else []
    return Scene.of(world, start, goal, name, " ".join(notes))
