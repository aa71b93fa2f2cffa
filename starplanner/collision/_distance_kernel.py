"""Distances and crossings of polylines and footprints with the obstacles' edges, compiled with numba: the twin
of `shapely.distance(lines, union_of_obstacles) < limit` (`distance.ObstacleDistance`, which falls back to it),
of `ReferenceChecker.clearances` (`footprint_clearances`) and a sure-crossing screen for the visibility test
(`segment_crosses`, `star.visibility.SegmentTester`).

A polyline is nearer than `limit` to the obstacles when one of its segments comes within `limit` of an obstacle
edge (segment-segment distance: 0 where they properly cross, else the least of the four end-to-segment distances)
or its first point lies inside an obstacle (parity of a ray's crossings with that obstacle's rings: holes count).
A polyline inside an obstacle without coming near an edge is wholly inside it, so the two cases are all. Edges are
culled by the polyline's box grown by the limit. The distances are the same formulas GEOS evaluates, so a
verdict can differ from shapely's only where the distance is within rounding of the limit.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from starplanner.collision._geom_kernel import crossing, point_segment_distance

_OPTS = {"cache": True, "error_model": "python"}


@njit(**_OPTS)
def _orient(ax, ay, bx, by, cx, cy):
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@njit(**_OPTS)
def segment_distance(ax, ay, bx, by, cx, cy, dx, dy):
    """Euclidean distance between the segments ab and cd."""
    o1, o2 = _orient(ax, ay, bx, by, cx, cy), _orient(ax, ay, bx, by, dx, dy)
    o3, o4 = _orient(cx, cy, dx, dy, ax, ay), _orient(cx, cy, dx, dy, bx, by)
    if ((o1 > 0 and o2 < 0) or (o1 < 0 and o2 > 0)) and ((o3 > 0 and o4 < 0) or (o3 < 0 and o4 > 0)):
        return 0.0
    return min(point_segment_distance(ax, ay, cx, cy, dx, dy), point_segment_distance(bx, by, cx, cy, dx, dy),
               point_segment_distance(cx, cy, ax, ay, bx, by), point_segment_distance(dx, dy, ax, ay, bx, by))


@njit(**_OPTS)
def _inside(px, py, edges, owner, lo, hi):
    """Whether (px, py) lies inside an obstacle: crossings of the ray to +x with each obstacle's rings, counted
    obstacle by obstacle (edges lo..hi-1, sorted by owner)."""
    inside = False
    current = -1
    for e in range(lo, hi):
        if owner[e] != current:
            if inside:
                return True
            current, inside = owner[e], False
        x1, y1, x2, y2 = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
        if (y1 > py) != (y2 > py):
            if px < x1 + (py - y1) * (x2 - x1) / (y2 - y1):
                inside = not inside
    return inside


@njit(**_OPTS)
def polylines_near(points, starts, limits, edges, owner):
    """For each polyline m (points[starts[m]:starts[m + 1]], at least one point), whether its distance to the
    obstacles (edges (E, 4) sorted by owner) is below limits[m]."""
    m_count = starts.shape[0] - 1
    out = np.zeros(m_count, dtype=np.bool_)
    n_edges = edges.shape[0]
    for m in range(m_count):
        lim = limits[m]
        a, b = starts[m], starts[m + 1]
        if lim <= 0.0 or n_edges == 0:
            continue
        xmin, xmax, ymin, ymax = math.inf, -math.inf, math.inf, -math.inf
        for k in range(a, b):
            xmin, xmax = min(xmin, points[k, 0]), max(xmax, points[k, 0])
            ymin, ymax = min(ymin, points[k, 1]), max(ymax, points[k, 1])
        xmin, xmax, ymin, ymax = xmin - lim, xmax + lim, ymin - lim, ymax + lim
        near = False
        for e in range(n_edges):
            x1, y1, x2, y2 = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
            if max(x1, x2) < xmin or min(x1, x2) > xmax or max(y1, y2) < ymin or min(y1, y2) > ymax:
                continue
            if b - a == 1:
                d = point_segment_distance(points[a, 0], points[a, 1], x1, y1, x2, y2)
                if d < lim:
                    near = True
                    break
            for k in range(a, b - 1):
                d = segment_distance(points[k, 0], points[k, 1], points[k + 1, 0], points[k + 1, 1], x1, y1, x2, y2)
                if d < lim:
                    near = True
                    break
            if near:
                break
        if not near:
            near = _inside(points[a, 0], points[a, 1], edges, owner, 0, n_edges)
        out[m] = near
    return out


@njit(**_OPTS)
def footprint_clearances(poses, front, rear, hw, edges, owner, bounds):
    """`ReferenceChecker.clearances`: per pose (x, y, theta), the distance from the footprint (`footprint_corners`'
    rectangle) to the nearest obstacle or side of `bounds` (xmin, ymin, xmax, ymax), 0 where it touches or overlaps
    one. The obstacle distance is the least segment distance between the rectangle's sides and the obstacles'
    edges (culled by their boxes against the best so far), 0 where the rectangle's first corner lies inside an
    obstacle or an obstacle's vertex inside the rectangle (one holds the other)."""
    n = poses.shape[0]
    out = np.empty(n)
    lx = np.array([front, -rear, -rear, front])
    ly = np.array([hw, hw, -hw, -hw])
    cx, cy = np.empty(4), np.empty(4)
    n_edges = edges.shape[0]
    for i in range(n):
        c, s = math.cos(poses[i, 2]), math.sin(poses[i, 2])
        for k in range(4):
            cx[k] = poses[i, 0] + lx[k] * c - ly[k] * s
            cy[k] = poses[i, 1] + lx[k] * s + ly[k] * c
        xmin, xmax = min(cx[0], cx[1], cx[2], cx[3]), max(cx[0], cx[1], cx[2], cx[3])
        ymin, ymax = min(cy[0], cy[1], cy[2], cy[3]), max(cy[0], cy[1], cy[2], cy[3])
        best = min(xmin - bounds[0], bounds[2] - xmax, ymin - bounds[1], bounds[3] - ymax)
        if best > 0.0:
            for e in range(n_edges):
                x1, y1, x2, y2 = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
                if min(x1, x2) - xmax >= best or xmin - max(x1, x2) >= best or min(y1, y2) - ymax >= best or \
                        ymin - max(y1, y2) >= best:
                    continue
                for k in range(4):
                    k1 = (k + 1) % 4
                    d = segment_distance(cx[k], cy[k], cx[k1], cy[k1], x1, y1, x2, y2)
                    if d < best:
                        best = d
                if best <= 0.0:
                    break
        if best > 0.0 and n_edges > 0:
            if _inside(cx[0], cy[0], edges, owner, 0, n_edges):
                best = 0.0
            else:
                for e in range(n_edges):  # an obstacle inside the rectangle: its vertices are
                    px, py = edges[e, 0], edges[e, 1]
                    inner = True
                    for k in range(4):
                        k1 = (k + 1) % 4
                        if _orient(cx[k], cy[k], cx[k1], cy[k1], px, py) < 0.0:
                            inner = False
                            break
                    if inner:
                        best = 0.0
                        break
        out[i] = max(best, 0.0)
    return out


@njit(**_OPTS)
def segment_crosses(ax, ay, bx, by, edges, tau):
    """Whether the segment ab properly crosses an edge (E, 4): the two cross at a point inside both, every
    orientation at least about `tau` from zero (`_geom_kernel.crossing`), so rounding cannot have made it up.
    At a point inside an edge of a valid polygon one side is the polygon's interior, so such a crossing enters it."""
    for e in range(edges.shape[0]):
        if crossing(ax, ay, bx, by, edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3], tau) == 1:
            return True
    return False


def _warm() -> None:
    edges = np.array([[0.0, 0.0, 1.0, 0.0], [1.0, 0.0, 1.0, 1.0], [1.0, 1.0, 0.0, 1.0], [0.0, 1.0, 0.0, 0.0]])
    polylines_near(np.array([[2.0, 0.5], [3.0, 0.5]]), np.array([0, 2], dtype=np.int64), np.array([0.5]), edges,
                   np.zeros(4, dtype=np.int64))
    segment_crosses(-1.0, 0.5, 2.0, 0.5, edges, 1e-12)
    footprint_clearances(np.array([[3.0, 0.5, 0.2]]), 0.5, 0.5, 0.3, edges, np.zeros(4, dtype=np.int64),
                         np.array([-5.0, -5.0, 5.0, 5.0]))


_warm()
