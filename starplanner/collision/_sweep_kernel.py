"""The grid part of `CollisionChecker.broad_phase`, compiled with numba (loaded by `starplanner._jit`).

`curve_codes` is `sweep.curve_points` followed by `CollisionChecker._grid_broad_phase` in one compiled
call: the tracking point's curve sampled primitive by primitive at a spacing of at most h (the same formulas,
both ends of every primitive), each sample looked up in the grid's cell codes. A sampling planner's motion
check runs it on every motion (about 30 us of plain Python, 2 us compiled). The tests hold it to the plain
functions: the same samples, the same verdicts.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_OPTS = {"cache": True, "error_model": "python"}


@njit(**_OPTS)
def _curve(prims, h, max_samples):
    """Samples (N, 2) of the curve of primitives (n, 6): x0, y0, theta0, length, curvature, direction; None
    beyond max_samples (as `_curve_points`)."""
    n = prims.shape[0]
    total = 0.0  # counted in floats (np.ceil: numba's math.ceil returns an int64, which can wrap)
    for p in range(n):
        total += max(1.0, np.ceil(prims[p, 3] / h))
        if not total <= max_samples:
            return None
    ms = np.empty(n, dtype=np.int64)
    for p in range(n):
        ms[p] = max(1, math.ceil(prims[p, 3] / h))
    pts = np.empty((int(total) + n, 2))
    q = 0
    for p in range(n):
        x0, y0, th0, length, k, sd = prims[p, 0], prims[p, 1], prims[p, 2], prims[p, 3], prims[p, 4], prims[p, 5]
        m = ms[p]
        dt = length / m
        if k != 0.0:  # Primitive.is_arc: its chord formula
            sk = sd * k
            for j in range(m + 1):
                t = j * dt
                half = 0.5 * (sk * t)
                chord = sd * t * (math.sin(half) / half if half != 0.0 else 1.0)
                pts[q, 0] = x0 + chord * math.cos(th0 + half)
                pts[q, 1] = y0 + chord * math.sin(th0 + half)
                q += 1
        else:
            ux, uy = sd * math.cos(th0), sd * math.sin(th0)
            for j in range(m + 1):
                pts[q, 0] = x0 + ux * (j * dt)
                pts[q, 1] = y0 + uy * (j * dt)
                q += 1
    return pts


@njit(**_OPTS)
def _codes(pts, grid, codes, bounds, ctol, can_reject):
    """`CollisionChecker._grid_broad_phase` on samples: 1 surely free, 0 surely colliding, -1 unknown."""
    gx0, gy0, inv, nx, ny = grid[0], grid[1], grid[2], int(grid[3]), int(grid[4])
    xmin, ymin, xmax, ymax = bounds[0], bounds[1], bounds[2], bounds[3]
    all_far = True
    for q in range(pts.shape[0]):
        x, y = pts[q, 0], pts[q, 1]
        fi, fj = (x - gx0) * inv, (y - gy0) * inv
        if 0.0 <= fi < nx and 0.0 <= fj < ny:
            c = codes[int(fj) * nx + int(fi)]
            if c == 2:
                return 0
            all_far = all_far and c == 1
        else:
            if can_reject and (x < xmin - ctol or x > xmax + ctol or y < ymin - ctol or y > ymax + ctol):
                return 0
            all_far = False
    return 1 if all_far else -1


@njit(**_OPTS)
def curve_codes(prims, h, max_samples, grid, codes, bounds, ctol, can_reject):
    """(verdict, samples): the samples of `_curve` (None when too many) and `_codes` on them (-1 then)."""
    pts = _curve(prims, h, max_samples)
    if pts is None:
        return -1, np.empty((0, 2))
    return _codes(pts, grid, codes, bounds, ctol, can_reject), pts


def _warm() -> None:
    prims = np.array([[0.0, 0.0, 0.0, 1.0, 1.0, 1.0], [0.5, 0.5, 1.0, 2.0, 0.0, -1.0]])
    curve_codes(prims, 0.25, 1000, np.array([-1.0, -1.0, 4.0, 8.0, 8.0]), np.zeros(64, dtype=np.int8),
                np.array([0.0, 0.0, 1.0, 1.0]), 1e-9, True)


_warm()
