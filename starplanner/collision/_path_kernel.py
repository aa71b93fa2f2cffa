"""Whole paths swept in one compiled call (numba): `sweep.SweepChecks`'s hulls, hit for hit.

A path is an (n, 6) float array of primitives (x0, y0, theta0, length, curvature, direction). Its sweep is the
reference's (`sweep.py`), number for number: the same hull counts (`hull_count`, `_sweep_count`), samples (the
chord formula of `Primitive.pose_at`), growths (`sagitta`), corners (`_narrow_kernel.corners_into`), the
coarse hulls in order, and a coarse hit confirmed by the same 16-way refinement, depth first (`_confirm`, here
with an explicit stack), so the first collision's place and obstacle are the reference's; each hull is the convex
hull of its two grown footprints (`_geom_kernel.hull`) tested by `_narrow_kernel.polygon_hit`, the bounds first.
A yes/no sweep (`any_hit`) also stops at a coarse hull whose end footprints themselves collide (a collision
the refinement would confirm) and takes any obstacle a hull meets, not the lowest.

Statuses: FREE_PATH (0), HIT (1), TOO_LARGE (2, more than `max_hulls` hulls: the reference raises SweepTooLarge).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from starplanner.collision._geom_kernel import bbox, hull
from starplanner.collision._narrow_kernel import (
    BOUNDS,
    CTOL,
    DELTA,
    FREE,
    REACH,
    SWEEP_TOL,
    XMAX,
    XMIN,
    YMAX,
    YMIN,
    box_free,
    corners_into,
    outside,
    polygon_hit,
    pose_code,
)

_OPTS = {"cache": True, "error_model": "python"}
FREE_PATH, HIT, TOO_LARGE = 0, 1, 2
DEPTH = 64  # the refinement's depth limit (`_confirm`'s)


@njit(**_OPTS)
def sagitta(length, k, circ):
    """`sweep.arc_sagitta`: the largest sagitta of any body point within circ over an arc (length, |k|)."""
    q = 0.25 * k * length
    if q == 0:
        return 0.0
    sq = math.sin(q)
    return 0.5 * length * sq * (sq / q) + 2.0 * circ * sq * sq


@njit(**_OPTS)
def hull_count(length, curvature, direction, circ, tol):
    """`SweepChecks._sweep_count`: the hulls of one primitive (10**18 for the absurd)."""
    if curvature == 0.0 or length == 0:
        return 1
    k = abs(curvature)
    if 0.25 * k * length < 0.5 * math.pi and sagitta(length, k, circ) <= tol:
        return 1
    dphi = 4.0 * math.asin(min(1.0, math.sqrt(0.5 * tol * k / (1.0 + circ * k))))
    n = abs(direction * curvature * length) / dphi
    return max(1, math.ceil(n)) if n < 1e18 else 10**18


@njit(**_OPTS)
def pose_at(prim, t):
    """`Primitive.pose_at(t)`: x, y, theta (not wrapped) at distance t along prim (a row of the array)."""
    x0, y0, th0, k, sd = prim[0], prim[1], prim[2], prim[4], prim[5]
    if k != 0.0:
        half = 0.5 * (sd * k * t)
        chord = sd * t * (math.sin(half) / half if half != 0 else 1.0)
        return x0 + chord * math.cos(th0 + half), y0 + chord * math.sin(th0 + half), th0 + 2.0 * half
    return x0 + sd * t * math.cos(th0), y0 + sd * t * math.sin(th0), th0


@njit(**_OPTS)
def _corners_at(prim, t, g, wf, bx, by, o):
    """The footprint at distance t along prim, each side grown by g, into (bx, by)[o:o + 4]."""
    x, y, th = pose_at(prim, t)
    corners_into(x, y, th, g, wf, bx, by, o)


@njit(**_OPTS)
def _hull_code(any_hit, wf, wi, bx, by, hx, hy):
    """BOUNDS, FREE or an obstacle: the hull of the two footprints in (bx, by)[0:8]."""
    if outside(bx, by, 8, wf):
        return BOUNDS
    if box_free(bbox(bx, by, 8), wf, wi):
        return FREE
    m = hull(bx, by, 8, hx, hy)
    return polygon_hit(hx, hy, m, any_hit, wf, wi)


@njit(**_OPTS)
def _shift(bx, by):
    """The second footprint becomes the first (the next hull shares it)."""
    for k in range(4):
        bx[k], by[k] = bx[k + 4], by[k + 4]


@njit(**_OPTS)
def _split(prim, level, lo, hi, grow, wf, st, ts):
    """Level `level` of the refinement: [lo, hi] in 16 (numpy.linspace's numbers) into ts[level], and
    st[level] = (lo, hi, the sub-hulls' growth min(grow, a sub-hull's sagitta), the next sub-hull to test)."""
    step = (hi - lo) / 16
    for i in range(17):
        ts[level, i] = (i / 16 * (hi - lo) if step == 0 else i * step) + lo
    ts[level, 16] = hi
    sub = sagitta((hi - lo) / 16.0, abs(prim[4]), wf[REACH]) if prim[4] != 0.0 else 0.0
    st[level, 0], st[level, 1], st[level, 2], st[level, 3] = lo, hi, min(grow, sub), 0.0


@njit(**_OPTS)
def _leaf(lo, hi, tol, depth):
    m, e = math.frexp(max(abs(lo), abs(hi), 1e-300))
    return hi - lo <= max(tol, 8.0 * math.ldexp(1.0, e - 53)) or depth >= DEPTH


@njit(**_OPTS)
def confirm(prim, lo, hi, grow, what, any_hit, wf, wi, bx, by, hx, hy):
    """`SweepChecks._confirm`: (True, where, what) for the first sub-hull shorter than the tolerance that hits,
    depth first, or (False, 0, FREE) when every sub-hull is free. A level's sub-hulls are tested in order only
    until one hits (the reference tests all 16 at once, then descends into the first that hits): the same first
    hit, without the sub-hulls after it, which a first-hit sweep at a contact mostly hits too."""
    tol = wf[SWEEP_TOL]
    if _leaf(lo, hi, tol, 0):
        return True, lo, what
    st = np.empty((DEPTH + 1, 4))
    ts = np.empty((DEPTH + 1, 17))
    whats = np.empty(DEPTH + 1, dtype=np.int64)
    _split(prim, 0, lo, hi, grow, wf, st, ts)
    whats[0] = what
    level = 0
    fresh = False  # whether (bx, by)[4:8] holds the footprint at ts[level, j], the sub-hull about to be tested
    while level >= 0:
        j = int(st[level, 3])
        g = st[level, 2] - wf[CTOL]
        code = FREE
        while j < 16:
            if not fresh:
                _corners_at(prim, ts[level, j], g, wf, bx, by, 4)
            _shift(bx, by)
            _corners_at(prim, ts[level, j + 1], g, wf, bx, by, 4)
            fresh = True
            code = _hull_code(any_hit, wf, wi, bx, by, hx, hy)
            if code != FREE:
                break
            j += 1
        if j == 16:
            level -= 1
            fresh = False
            continue
        st[level, 3] = j + 1
        a, b = ts[level, j], ts[level, j + 1]
        if a == st[level, 0] and b == st[level, 1]:
            return True, st[level, 0], whats[level]  # float64 splits no further
        if _leaf(a, b, tol, level + 1):
            return True, a, code
        _split(prim, level + 1, a, b, st[level, 2], wf, st, ts)
        whats[level + 1] = code
        level += 1
        fresh = False
    return False, 0.0, FREE


@njit(**_OPTS)
def _surely_free(prim, sag, wf, wi):
    """Whether the whole sweep of prim (its hulls grown by sag) surely meets nothing: the curve in pieces of at
    most a quarter turn, each inside the box of its ends grown by its own sagitta (a chord's, at most a quarter
    turn), the box grown by the grown body's reach, inside the bounds and over free cells only."""
    length, k = prim[3], abs(prim[4])
    pieces = 1 if k == 0.0 else max(1, math.ceil(k * length / (0.5 * math.pi)))
    if pieces > 64:
        return False
    rho = wf[REACH] + 1.5 * max(sag, 0.0) + wf[DELTA]
    tol = wf[CTOL]
    xa, ya, _ = pose_at(prim, 0.0)
    for i in range(pieces):
        xb, yb, _ = pose_at(prim, length * (i + 1) / pieces)
        r = rho + sagitta(length / pieces, k, 0.0)
        box = (min(xa, xb) - r, max(xa, xb) + r, min(ya, yb) - r, max(ya, yb) + r)
        if box[0] < wf[XMIN] - tol or box[1] > wf[XMAX] + tol or box[2] < wf[YMIN] - tol or box[3] > wf[YMAX] + tol:
            return False
        if not box_free(box, wf, wi):
            return False
        xa, ya = xb, yb
    return True


@njit(**_OPTS)
def _prim_hit(prim, any_hit, wf, wi, bx, by, hx, hy):
    """(hit?, t, what) of one primitive's sweep: its coarse hulls in order, a hit confirmed before it counts."""
    length, k = prim[3], prim[4]
    n, sag = 1, 0.0
    if k != 0.0 and length != 0:
        n = hull_count(length, k, prim[5], wf[REACH], wf[SWEEP_TOL])
        sag = sagitta(length / n, abs(k), wf[REACH])
    if _surely_free(prim, sag, wf, wi):
        return False, 0.0, FREE
    _corners_at(prim, 0.0, sag - wf[CTOL], wf, bx, by, 4)
    for j in range(n):
        ta, tb = length * j / n, length * (j + 1) / n
        _shift(bx, by)
        _corners_at(prim, tb, sag - wf[CTOL], wf, bx, by, 4)
        code = _hull_code(any_hit, wf, wi, bx, by, hx, hy)
        if code == FREE:
            continue
        if any_hit:
            for t in (ta, tb):  # an end footprint that collides: the refinement would confirm a hit
                x, y, th = pose_at(prim, t)
                if pose_code(x, y, th, 0.0, True, wf, wi) != FREE:
                    return True, t, code
        found, where, what = confirm(prim, ta, tb, sag, code, any_hit, wf, wi, bx, by, hx, hy)
        if found:
            return True, where, what
        _corners_at(prim, tb, sag - wf[CTOL], wf, bx, by, 4)  # the refinement used the buffers
    return False, 0.0, FREE


@njit(**_OPTS)
def sweep(prims, max_hulls, any_hit, wf, wi):
    """(status, s, x, y, theta, what) of the path's sweep: where it first collides and with what."""
    total = 0
    for p in range(prims.shape[0]):
        total += hull_count(prims[p, 3], prims[p, 4], prims[p, 5], wf[REACH], wf[SWEEP_TOL])
        if total > max_hulls:
            return TOO_LARGE, 0.0, 0.0, 0.0, 0.0, FREE
    bx, by, hx, hy = np.empty(8), np.empty(8), np.empty(9), np.empty(9)
    s0 = 0.0
    for p in range(prims.shape[0]):
        found, t, what = _prim_hit(prims[p], any_hit, wf, wi, bx, by, hx, hy)
        if found:
            x, y, th = pose_at(prims[p], t)
            return HIT, s0 + t, x, y, th, what
        s0 += prims[p, 3]
    return FREE_PATH, 0.0, 0.0, 0.0, 0.0, FREE


@njit(**_OPTS)
def sweeps(prims, starts, max_hulls, any_hit, wf, wi):
    """`sweep` of each path prims[starts[i]:starts[i + 1]]: (status (m,), out (m, 5): s, x, y, theta, what)."""
    m = starts.shape[0] - 1
    status = np.empty(m, dtype=np.int64)
    out = np.empty((m, 5))
    for i in range(m):
        r = sweep(prims[starts[i]:starts[i + 1]], max_hulls, any_hit, wf, wi)
        status[i] = r[0]
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4] = r[1], r[2], r[3], r[4], r[5]
    return status, out


@njit(**_OPTS)
def first_free(prims, group, max_hulls, wf, wi):
    """For each run of `group` consecutive rows, the index of its first row whose `sweep` (a path of that row
    alone) is free, or -1: the rows after it are not swept (Hybrid A*'s motions, longest first)."""
    m = prims.shape[0] // group
    out = np.full(m, -1, dtype=np.int64)
    for g in range(m):
        for i in range(g * group, (g + 1) * group):
            if sweep(prims[i:i + 1], max_hulls, True, wf, wi)[0] == FREE_PATH:
                out[g] = i
                break
    return out


def _warm() -> None:
    from starplanner.collision._narrow_kernel import empty_world

    wf, wi = empty_world()
    prims = np.array([[5.0, 5.0, 0.0, 1.0, 1.0, 1.0], [5.5, 5.5, 1.0, 2.0, 0.0, -1.0]])
    sweep(prims, 1000, True, wf, wi)
    sweeps(prims, np.array([0, 1, 2]), 1000, False, wf, wi)
    first_free(prims, 2, 1000, wf, wi)


_warm()
