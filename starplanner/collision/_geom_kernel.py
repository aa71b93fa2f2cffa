"""Exact-up-to-a-tolerance plane predicates for the compiled narrow phase, compiled with numba.

Every predicate here decides closed sets and is one-sided at float-rounding level: a configuration within
`tau` of a contact (a determinant that rounding could flip) counts as touching, so the callers' verdicts can only
err towards "collision", never towards "free". `tau` is an absolute distance (the prepared world's, 8 eps times
its box's size: above the rounding of any difference of coordinates inside the box, below the contact
tolerance for every scene `frame.py` accepts).

- `separated(px, py, m, ax, ay, bx, by, tau)`: the segment ab and the convex polygon (CCW, m vertices) are
  strictly more than about `tau` apart along one of the polygon's edge normals, the segment's normal or an axis
  (the separating-axis theorem: two convex sets are disjoint iff some such axis separates them);
- `crossing(rx, ry, qx, qy, ax, ay, bx, by, tau)`: whether the segment rq crosses the segment ab (1), surely not
  (0), or a determinant is too close to zero to say (-1, the caller takes another query point);
- `hull(xs, ys, n, hx, hy)`: the convex hull of n <= 8 points, counter-clockwise (Andrew's monotone chain);
- `slab_span(px, py, m, x_lo, x_hi)`: the y-range of a convex polygon (or a segment, m = 2) within a slab.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_OPTS = {"cache": True, "error_model": "python"}


@njit(**_OPTS)
def bbox(px, py, m):
    """(xmin, xmax, ymin, ymax) of the points (px, py)[:m]."""
    xmin, xmax, ymin, ymax = px[0], px[0], py[0], py[0]
    for k in range(1, m):
        xmin, xmax = min(xmin, px[k]), max(xmax, px[k])
        ymin, ymax = min(ymin, py[k]), max(ymax, py[k])
    return xmin, xmax, ymin, ymax


@njit(**_OPTS)
def separated(px, py, m, box, ax, ay, bx, by, tau):
    """True when the segment ab surely misses the convex polygon (px, py)[:m] (CCW, bounding box `box` as
    `bbox` gives it), by more than about tau."""
    if max(ax, bx) < box[0] - tau or min(ax, bx) > box[1] + tau or max(ay, by) < box[2] - tau or \
            min(ay, by) > box[3] + tau:
        return True
    for k in range(m):  # the polygon's edges: both ends of ab strictly outside one of them
        k1 = k + 1 if k + 1 < m else 0
        ex, ey = px[k1] - px[k], py[k1] - py[k]
        tol = -tau * (abs(ex) + abs(ey))
        if ex * (ay - py[k]) - ey * (ax - px[k]) < tol and ex * (by - py[k]) - ey * (bx - px[k]) < tol:
            return True
    dx, dy = bx - ax, by - ay
    tol = tau * (abs(dx) + abs(dy))
    above = below = True
    for k in range(m):  # the segment's line: every vertex strictly on one side of it
        c = dx * (py[k] - ay) - dy * (px[k] - ax)
        above = above and c > tol
        below = below and c < -tol
    return above or below


@njit(**_OPTS)
def _side(ux, uy, vx, vy, wx, wy, tau):
    """Sign of orient(u, v, w) (w left of the line uv: 1), 0 when w is within about tau of the line."""
    ex, ey = vx - ux, vy - uy
    c = ex * (wy - uy) - ey * (wx - ux)
    tol = tau * (abs(ex) + abs(ey))
    return 1 if c > tol else -1 if c < -tol else 0


@njit(**_OPTS)
def crossing(rx, ry, qx, qy, ax, ay, bx, by, tau):
    """1 when the segment rq properly crosses the segment ab, 0 when it surely does not, -1 when undecided."""
    if max(ax, bx) < min(rx, qx) - tau or min(ax, bx) > max(rx, qx) + tau or \
            max(ay, by) < min(ry, qy) - tau or min(ay, by) > max(ry, qy) + tau:
        return 0
    sa, sb = _side(rx, ry, qx, qy, ax, ay, tau), _side(rx, ry, qx, qy, bx, by, tau)
    if sa * sb > 0:
        return 0
    sr, sq = _side(ax, ay, bx, by, rx, ry, tau), _side(ax, ay, bx, by, qx, qy, tau)
    if sr * sq > 0:
        return 0
    if sa * sb < 0 and sr * sq < 0:
        return 1
    return -1


@njit(**_OPTS)
def hull(xs, ys, n, hx, hy):
    """The convex hull of the points (xs, ys)[:n] (n <= 8) into (hx, hy), counter-clockwise; returns its vertex
    count. Collinear and repeated points are dropped."""
    order = np.empty(n, dtype=np.int64)
    for i in range(n):  # insertion sort by (x, y): n <= 8
        j = i
        while j > 0 and (xs[order[j - 1]] > xs[i] or (xs[order[j - 1]] == xs[i] and ys[order[j - 1]] > ys[i])):
            order[j] = order[j - 1]
            j -= 1
        order[j] = i
    k = 0
    for pas in range(2):  # lower chain left to right, then upper chain right to left
        start = k
        for t in range(n):
            i = order[t] if pas == 0 else order[n - 1 - t]
            while k >= start + 2 and (hx[k - 1] - hx[k - 2]) * (ys[i] - hy[k - 2]) - \
                    (hy[k - 1] - hy[k - 2]) * (xs[i] - hx[k - 2]) <= 0.0:
                k -= 1
            hx[k], hy[k] = xs[i], ys[i]
            k += 1
        k -= 1  # the chain's last point starts the other chain
    return max(k, 1)


@njit(**_OPTS)
def slab_span(px, py, m, x_lo, x_hi):
    """(y_min, y_max) of the convex polygon (px, py)[:m] within x_lo <= x <= x_hi (y_min > y_max: none)."""
    lo, hi = math.inf, -math.inf
    for k in range(m):
        if x_lo <= px[k] <= x_hi:
            lo, hi = min(lo, py[k]), max(hi, py[k])
        k1 = k + 1 if k + 1 < m else 0
        ux, uy, vx, vy = px[k], py[k], px[k1], py[k1]
        for xb in (x_lo, x_hi):
            if (ux - xb) * (vx - xb) < 0.0:
                y = uy + (xb - ux) * ((vy - uy) / (vx - ux))
                lo, hi = min(lo, y), max(hi, y)
    return lo, hi


@njit(**_OPTS)
def point_segment_distance(px, py, ax, ay, bx, by):
    """Euclidean distance from (px, py) to the segment ab."""
    dx, dy = bx - ax, by - ay
    dd = dx * dx + dy * dy
    t = 0.0 if dd == 0.0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / dd))
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy))


def _warm() -> None:
    px, py = np.array([0.0, 1.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0, 1.0])
    separated(px, py, 4, bbox(px, py, 4), 2.0, 2.0, 3.0, 3.0, 1e-12)
    crossing(0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1e-12)
    hull(px, py, 4, np.empty(9), np.empty(9))
    slab_span(px, py, 4, 0.2, 0.4)
    point_segment_distance(0.5, 0.5, 0.0, 0.0, 1.0, 0.0)


_warm()
