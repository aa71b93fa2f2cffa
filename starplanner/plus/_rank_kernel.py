"""The shortening DAG's ranking of a node's predecessors (`connections.ranked_connections`), compiled with numba.

The same steps in the same order: the Euclidean lower bound of every finite predecessor, those below the bound
less the gain, the chord screen (`connections.ChordTest`: the chord nearer than its clearance to an obstacle,
`collision._distance_kernel.polylines_near`, the immediate predecessor always kept), then in order of the lower
bound the exact Reeds-Shepp length plus the guessed cusp cost (`connections.cusps_guess`), the m best kept with
the twin rule. Two things differ from the Python loop, neither in what it returns: the chord of a predecessor is
tested only when the loop reaches it (the loop stops at the first lower bound past the limit, and the limit moves
only when a predecessor is taken, so a chord the loop never reaches is never needed), and the exact length is
`_word_kernel.rs_length`, the shortest of the compiled candidate words (OMPL's distance, which the Python loop calls,
is the same minimum computed by other formulas: the two agree to rounding, which can reorder two predecessors whose
costs tie to about 1e-15 m). The tests hold the two rankings to each other.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from starplanner.collision import _distance_kernel as _dk
from starplanner.steering import _word_kernel as _wk

_OPTS = {"cache": True, "error_model": "python"}


@njit(**_OPTS)
def _sign(v):
    return (v > 0) - (v < 0)


@njit(**_OPTS)
def cusps_guess(a, b, arriving):
    """`connections.cusps_guess` for the poses a, b (x, y, theta)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    s0 = _sign(dx * math.cos(a[2]) + dy * math.sin(a[2]))
    s1 = _sign(dx * math.cos(b[2]) + dy * math.sin(b[2]))
    return int(arriving != 0 and s0 != 0 and s0 != arriving) + int(s0 != 0 and s1 != 0 and s0 != s1)


@njit(**_OPTS)
def _chord_near(xy, i, j, need, edges, owner):
    pts = np.empty((2, 2))
    pts[0, 0], pts[0, 1], pts[1, 0], pts[1, 1] = xy[i, 0], xy[i, 1], xy[j, 0], xy[j, 1]
    starts = np.array([0, 2], dtype=np.int64)
    return _dk.polylines_near(pts, starts, np.array([need]), edges, owner)[0]


@njit(**_OPTS)
def ranked(j, poses, xy, cost, arrive, bound, m, gain, radius, cusp_cost, ends, chords, edges, owner, out):
    """The m best predecessors of node j as `connections.ranked_connections` gives them: out[k] = (cost,
    index) for k < the count returned, cheapest first (out: m + 1 rows); also how many exact lengths were
    computed.

    `chords`: whether the chord screen applies (the scene has obstacles); `ends`: `ChordTest.ends`."""
    idx = np.empty(j, dtype=np.int64)
    lb = np.empty(j)
    n = 0
    for i in range(j):
        if math.isfinite(cost[i]):
            b = cost[i] + np.hypot(xy[i, 0] - xy[j, 0], xy[i, 1] - xy[j, 1])
            if b < bound - gain:
                idx[n], lb[n] = i, b
                n += 1
    screen = chords and n > 1
    order = np.argsort(lb[:n], kind="mergesort")
    count, distances = 0, 0
    for o in order:
        b = lb[o]
        limit = min(bound, out[count - 1, 0]) if count >= m else bound - gain
        if b >= limit:
            break
        i = idx[o]
        if screen and i != j - 1:
            need = min(ends[i], ends[j]) * (1.0 - 1e-9)
            if _chord_near(xy, i, j, need, edges, owner):
                continue
        distances += 1
        e = cost[i] + _wk.rs_length(poses[i], poses[j], radius) + cusp_cost * cusps_guess(poses[i], poses[j], arrive[i])
        if e < limit:
            twin = -1
            for k in range(count):
                if abs(out[k, 0] - e) <= gain:
                    twin = k
                    break
            if twin >= 0:
                if i > out[twin, 1]:
                    out[twin, 0], out[twin, 1] = min(e, out[twin, 0]), i
                continue
            out[count, 0], out[count, 1] = e, i
            count += 1
            _sort(out, count)  # `best.sort()` on (cost, index) pairs
            count = min(count, m)
    return count, distances


@njit(**_OPTS)
def _sort(out, count):
    """Insertion sort of out[:count] by (cost, index), as Python sorts the pairs."""
    for a in range(1, count):
        e, i = out[a, 0], out[a, 1]
        b = a - 1
        while b >= 0 and (out[b, 0] > e or (out[b, 0] == e and out[b, 1] > i)):
            out[b + 1, 0], out[b + 1, 1] = out[b, 0], out[b, 1]
            b -= 1
        out[b + 1, 0], out[b + 1, 1] = e, i


def _warm() -> None:
    poses = np.array([[0.0, 0.0, 0.0], [1.0, 0.5, 0.3], [3.0, 1.0, 0.1]])
    xy = np.ascontiguousarray(poses[:, :2])
    out = np.empty((5, 2))
    ranked(2, poses, xy, np.array([0.0, 1.2, np.inf]), np.zeros(3, dtype=np.int64), np.inf, 4, 1e-4, 1.0, 1.0,
           np.ones(3), True, np.array([[5.0, 5.0, 6.0, 5.0]]), np.zeros(1, dtype=np.int64), out)


_warm()
