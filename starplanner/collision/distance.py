"""Is a polyline nearer than a limit to the obstacles? The threshold query star's clearance model
(`star.clearance.DiskClearance`, the tracking point at least d from every obstacle) and star-plus's chord screen
(`plus.connections.ChordTest`) ask of many short polylines at a time.

`ObstacleDistance.near` answers for a batch in one compiled call (`_distance_kernel`), or with shapely where numba
is switched off; the tests hold the two to each other outside a band of rounding about the limit.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
import shapely

from starplanner import _jit

_dk = _jit.load("starplanner.collision._distance_kernel")


def obstacle_edges(obstacles) -> tuple[np.ndarray, np.ndarray]:
    """Every ring's edges (E, 4) of the obstacles, obstacle by obstacle, and their obstacles' indices (E,): the
    arrays the compiled distance and crossing kernels take (`prepared._edges` without clipping)."""
    from starplanner.collision.prepared import _edges

    inf = float("inf")
    edges, owner, _ = _edges(list(obstacles), (-inf, -inf, inf, inf))
    return np.ascontiguousarray(edges, dtype=float).reshape(-1, 4), np.ascontiguousarray(owner, dtype=np.int64)


class ObstacleDistance:
    """The obstacles' edges, prepared once, for threshold distance queries.

    Parameters
    ----------
    obstacles : sequence of shapely.Polygon
        Any simple polygons (holes and multipolygons too; overlaps allowed).

    Examples
    --------
    >>> od = ObstacleDistance([shapely.box(0, 0, 1, 1)])
    >>> od.near([np.array([[2.0, 0.5], [3.0, 0.5]]), np.array([[0.5, 0.5], [0.6, 0.5]])], [1.5, 0.1]).tolist()
    [True, True]
    >>> od.near([np.array([[2.0, 0.5], [3.0, 0.5]])], [1.0]).tolist()
    [False]
    """

    def __init__(self, obstacles):
        self.obstacles = list(obstacles)
        self.edges, self.owner = obstacle_edges(self.obstacles)

    @cached_property
    def union(self):
        """The obstacles' union, prepared (None without obstacles): built on first use, by the shapely path and
        the callers that need true distances; the compiled queries read only the edges."""
        if not self.obstacles:
            return None
        union = shapely.union_all(self.obstacles)
        shapely.prepare(union)
        return union

    def near(self, polylines, limits) -> np.ndarray:
        """Whether each polyline ((n, 2) points, n >= 1) comes nearer than its limit to an obstacle (its distance
        to their union below the limit: 0 inside one)."""
        limits = np.asarray(limits, dtype=float)
        if not self.obstacles or len(polylines) == 0:
            return np.zeros(len(polylines), dtype=bool)
        if _dk is None:
            lines = [shapely.LineString(p) if len(p) > 1 else shapely.Point(p[0]) for p in polylines]
            return shapely.distance(np.array(lines, dtype=object), self.union) < limits
        starts = np.concatenate([[0], np.cumsum([len(p) for p in polylines])]).astype(np.int64)
        points = np.ascontiguousarray(np.concatenate(polylines), dtype=float)
        return _dk.polylines_near(points, starts, np.ascontiguousarray(limits), self.edges, self.owner)

    def near_packed(self, points: np.ndarray, starts: np.ndarray, limits) -> np.ndarray:
        """`near` for polylines packed in one array: polyline m is points[starts[m]:starts[m + 1]]."""
        if _dk is None or not self.obstacles:
            return self.near([points[a:b] for a, b in zip(starts[:-1], starts[1:], strict=True)], limits)
        return _dk.polylines_near(np.ascontiguousarray(points, dtype=float), np.asarray(starts, dtype=np.int64),
                                  np.ascontiguousarray(limits, dtype=float), self.edges, self.owner)

    def segments_near(self, a: np.ndarray, b: np.ndarray, limits) -> np.ndarray:
        """`near` for the segments a[k] -> b[k] ((n, 2) each), without a list of polylines.

        >>> ObstacleDistance([shapely.box(0, 0, 1, 1)]).segments_near(np.array([[2.0, 0.5]]), np.array([[3.0, 0.5]]),
        ...                                                           [1.5]).tolist()
        [True]
        """
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        if _dk is None or not self.obstacles:
            return self.near(list(np.stack([a, b], axis=1)), limits)
        points = np.ascontiguousarray(np.stack([a, b], axis=1).reshape(-1, 2))
        starts = np.arange(0, 2 * len(a) + 1, 2, dtype=np.int64)
        return _dk.polylines_near(points, starts, np.ascontiguousarray(limits, dtype=float), self.edges, self.owner)
