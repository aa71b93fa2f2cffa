"""The shortest path between two points of a polygonal region: the PA stage of the paper as a library function.

`euclidean_shortest_path(free, start, goal)` is what the star planners run on the free region left by the offset
polygons (appendix I): an exact A* over the reduced visibility graph of the region's corners that builds no graph
(`star.shortest.lazy_visibility_astar`; edges are filtered for bitangency first and checked only when popped).
In the perf study it is about 100 times faster than extremitypathfinder at 400 vertices, with the same lengths.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from starplanner.star.shortest import lazy_visibility_astar
from starplanner.star.visibility import Corners, free_corners


@dataclass(frozen=True)
class EuclideanPath:
    """A shortest path: its vertices from start to goal (an (n, 2) array) and its length."""

    points: np.ndarray
    length: float


def _point(p, name: str) -> np.ndarray:
    try:
        xy = np.asarray(p, dtype=float).reshape(2)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected an (x, y) point, got {p!r}") from None
    if not np.isfinite(xy).all():
        raise ValueError(f"{name}: non-finite coordinates {p!r}")
    return xy


def euclidean_shortest_path(free: Polygon | MultiPolygon, start, goal) -> EuclideanPath | None:
    """The shortest path from `start` to `goal` inside the closed region `free`.

    Parameters
    ----------
    free : shapely Polygon or MultiPolygon
        The free space (holes allowed); the path may run along its boundary and touch its vertices.
    start, goal : (x, y)
        Points in `free` or on its boundary.

    Returns
    -------
    EuclideanPath or None
        `.points` (the path's vertices, start and goal included) and `.length`; None where no path exists (the
        two points lie in different components of `free`). Coincident points give a one-point path of length 0.

    Raises
    ------
    ValueError
        `free` is not a non-empty valid polygon or multipolygon, or a point is not in it.

    Examples
    --------
    >>> import shapely
    >>> room = shapely.box(0, 0, 10, 10).difference(shapely.box(4, 0, 6, 8))  # a wall with a gap at the top
    >>> p = euclidean_shortest_path(room, (2, 2), (8, 2))
    >>> p.points.tolist(), round(p.length, 6)
    ([[2.0, 2.0], [4.0, 8.0], [6.0, 8.0], [8.0, 2.0]], 14.649111)
    >>> euclidean_shortest_path(room, (2, 2), (2, 2)).length
    0.0
    >>> two = shapely.box(0, 0, 10, 10).difference(shapely.box(4, 0, 6, 10))  # the wall closes the room
    >>> euclidean_shortest_path(two, (2, 2), (8, 2)) is None
    True
    """
    if not isinstance(free, (Polygon, MultiPolygon)) or free.is_empty:
        raise ValueError(f"free: expected a non-empty shapely Polygon or MultiPolygon, got {type(free).__name__}")
    if not free.is_valid:
        raise ValueError(f"free: invalid geometry ({shapely.is_valid_reason(free)})")
    s, g = _point(start, "start"), _point(goal, "goal")
    for name, p in (("start", s), ("goal", g)):
        if not shapely.covers(free, shapely.Point(p)):
            raise ValueError(f"{name}: {tuple(p.tolist())} is not in the free region or on its boundary")
    if np.array_equal(s, g):
        return EuclideanPath(s[None].copy(), 0.0)
    c = free_corners(free)
    keep = c.bendable
    corners = Corners(c.xy[keep], c.prev[keep], c.next[keep], c.bendable[keep])
    sp, nodes, _ = lazy_visibility_astar(free, corners, s, g)
    if not sp.found or not math.isfinite(sp.length):
        return None
    return EuclideanPath(nodes[list(sp.nodes)], float(sp.length))
