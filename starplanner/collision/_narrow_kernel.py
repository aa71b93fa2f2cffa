"""The compiled narrow phase: convex polygons (footprints, hulls) against the prepared world, compiled with numba.

The prepared world (`prepared.PreparedWorld`) is two flat arrays, `wf` (float64) and `wi` (int64), so that a call
costs one dispatch of a few arguments whatever it checks (`unpack` gives their parts back). A convex polygon P
meets an obstacle O (closed sets) iff an edge of O meets P, or P lies inside O; so `polygon_hit`
0. is done at once where every cell of P's bounding box is free (no edge, no obstacle: a summed-area table);
1. asks whether a point q of P lies in an obstacle: from the reference point r of q's cell, whose containing
   obstacles the world stores, the parity of the crossings of rq with the cell's edges (`inside_below`). A
   crossing too close to call moves q to another vertex of P (then its centroid); if none decides, P counts as
   colliding with that obstacle (conservative);
2. walks the cells P covers (those of its box, or column by column its exact y-range) and tests their edges
   against P with `_geom_kernel.separated` (touching counts as meeting, to within the world's `tau`), the
   lowest obstacle index first in each cell (lists are sorted by obstacle), skipping obstacles not below the
   best hit so far.
The verdict is the lowest index of an obstacle P meets, as shapely's STRtree query reports it.

Hit codes, here and in every compiled collision module: FREE (-1), BOUNDS (-2, a corner beyond a side of the
bounds by more than the contact tolerance, or not finite), else the obstacle's index.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from starplanner.collision._geom_kernel import bbox, crossing, separated, slab_span
from starplanner.collision._layout import (  # noqa: F401 (the layout's names, re-exported for the kernels)
    BOUNDS,
    CE,
    CELL,
    CS,
    CTOL,
    DELTA,
    EO,
    FREE,
    FRONT,
    HALF_W,
    HEADER,
    IHEADER,
    II,
    INV,
    IS,
    NX,
    NY,
    REACH,
    REAR,
    SA,
    SWEEP_TOL,
    TAU,
    X0,
    XMAX,
    XMIN,
    Y0,
    YMAX,
    YMIN,
)

_OPTS = {"cache": True, "error_model": "python"}


@njit(**_OPTS)
def unpack(wf, wi):
    """(edges (E, 4), ref (C, 2), cell_start, cell_edges, edge_obs, in_start, in_ids) as views of wf and wi (for
    tests and inspection: the kernels index wf and wi at the offsets of wi's header, which costs nothing)."""
    n_e, n_c = wi[0], wi[1]
    edges = wf[HEADER:HEADER + 4 * n_e].reshape((n_e, 4))
    ref = wf[HEADER + 4 * n_e:HEADER + 4 * n_e + 2 * n_c].reshape((n_c, 2))
    return (edges, ref, wi[wi[CS]:wi[CS] + n_c + 1], wi[wi[CE]:wi[CE] + wi[2]], wi[wi[EO]:wi[EO] + n_e],
            wi[wi[IS]:wi[IS] + n_c + 1], wi[wi[II]:wi[II] + wi[3]])


@njit(**_OPTS)
def _index(v, lo, inv, n):
    f = math.floor((v - lo) * inv)
    return 0 if f < 0 else n - 1 if f > n - 1 else int(f)


@njit(**_OPTS)
def _edge_misses(px, py, m, box, e, wf, tau):
    """`separated` for edge e of the world."""
    o = HEADER + 4 * e
    return separated(px, py, m, box, wf[o], wf[o + 1], wf[o + 2], wf[o + 3], tau)


@njit(**_OPTS)
def inside_below(qx, qy, best, wf, wi):
    """(1, j): q lies in obstacle j < best, the lowest such; (0, -1): in none below best; (-1, j): undecided
    (a crossing with an edge of obstacle j too close to call)."""
    nx, ny = int(wf[NX]), int(wf[NY])
    c = _index(qy, wf[Y0], wf[INV], ny) * nx + _index(qx, wf[X0], wf[INV], nx)
    ro = HEADER + 4 * wi[0] + 2 * c
    rx, ry, tau = wf[ro], wf[ro + 1], wf[TAU]
    s, s1 = wi[wi[IS] + c], wi[wi[IS] + c + 1]
    k, k1 = wi[wi[CS] + c], wi[wi[CS] + c + 1]
    ids, ce, owner = wi[II], wi[CE], wi[EO]
    while s < s1 or k < k1:  # obstacles in increasing order: the reference's set merged with the edges' owners
        j = wi[ids + s] if s < s1 else 1 << 62
        if k < k1:
            j = min(j, wi[owner + wi[ce + k]])
        if j >= best:
            break
        parity = 0
        if s < s1 and wi[ids + s] == j:
            parity = 1
            s += 1
        while k < k1 and wi[owner + wi[ce + k]] == j:
            o = HEADER + 4 * wi[ce + k]
            cr = crossing(rx, ry, qx, qy, wf[o], wf[o + 1], wf[o + 2], wf[o + 3], tau)
            if cr < 0:
                return -1, j
            parity ^= cr
            k += 1
        if parity:
            return 1, j
    return 0, -1


@njit(**_OPTS)
def _cell_hit(px, py, m, box, c, best, wf, wi):
    """The lowest obstacle below `best` with an edge listed in cell c meeting the polygon, else `best`."""
    ce, owner, tau = wi[CE], wi[EO], wf[TAU]
    for k in range(wi[wi[CS] + c], wi[wi[CS] + c + 1]):
        e = wi[ce + k]
        if wi[owner + e] >= best:
            break
        if not _edge_misses(px, py, m, box, e, wf, tau):
            return wi[owner + e]
    return best


@njit(**_OPTS)
def _edges_hit(px, py, m, box, best, any_hit, wf, wi):
    """The lowest obstacle index below `best` with an edge meeting the convex polygon (bounding box `box`), else
    `best`: the cells of its bounding box, or for a larger polygon those of its exact y-range column by column."""
    x0, y0, cell, inv, delta = wf[X0], wf[Y0], wf[CELL], wf[INV], wf[DELTA]
    nx, ny = int(wf[NX]), int(wf[NY])
    i0, i1 = _index(box[0] - delta, x0, inv, nx), _index(box[1] + delta, x0, inv, nx)
    j0, j1 = _index(box[2] - delta, y0, inv, ny), _index(box[3] + delta, y0, inv, ny)
    small = (i1 - i0 + 1) * (j1 - j0 + 1) <= 6
    for i in range(i0, i1 + 1):
        if not small:
            lo, hi = slab_span(px, py, m, x0 + i * cell - delta, x0 + (i + 1) * cell + delta)
            if lo > hi:
                continue
            j0, j1 = _index(lo - delta, y0, inv, ny), _index(hi + delta, y0, inv, ny)
        for j in range(j0, j1 + 1):
            c = j * nx + i
            if wi[wi[CS] + c] == wi[wi[CS] + c + 1]:
                continue
            best = _cell_hit(px, py, m, box, c, best, wf, wi)
            if any_hit and best < (1 << 62):
                return best
    return best


@njit(**_OPTS)
def box_free(box, wf, wi):
    """Whether every cell the box (xmin, xmax, ymin, ymax), grown by delta, meets is free: no edge listed in it
    and its reference inside no obstacle, so that nothing in the box can meet an obstacle (4 look-ups of the
    summed-area table)."""
    nx, ny = int(wf[NX]), int(wf[NY])
    x0, y0, inv, delta = wf[X0], wf[Y0], wf[INV], wf[DELTA]
    i0, i1 = _index(box[0] - delta, x0, inv, nx), _index(box[1] + delta, x0, inv, nx) + 1
    j0, j1 = _index(box[2] - delta, y0, inv, ny), _index(box[3] + delta, y0, inv, ny) + 1
    o, w = wi[SA], nx + 1
    return wi[o + j1 * w + i1] - wi[o + j0 * w + i1] - wi[o + j1 * w + i0] + wi[o + j0 * w + i0] == 0


@njit(**_OPTS)
def _inside_any(px, py, m, best, wf, wi):
    """(the lowest obstacle below best containing a point of the polygon, else best; the obstacle of an
    undecided crossing, or -1): each vertex in turn as the point, then the centroid, until one decides."""
    undecided = -1
    for k in range(m + 1):
        if k < m:
            qx, qy = px[k], py[k]
        else:
            qx, qy = 0.0, 0.0
            for t in range(m):
                qx += px[t] / m
                qy += py[t] / m
        status, j = inside_below(qx, qy, best, wf, wi)
        if status >= 0:
            return (j if status == 1 else best), -1
        undecided = j
    return best, undecided


@njit(**_OPTS)
def polygon_hit(px, py, m, any_hit, wf, wi):
    """FREE or the lowest index of an obstacle the convex polygon (px, py)[:m] (CCW) meets (with `any_hit`:
    some obstacle it meets, found sooner). Containment first (a point of the polygon inside an obstacle), then
    the edges of the obstacles below that one: the lower of the two is the lowest obstacle met."""
    box = bbox(px, py, m)
    if box_free(box, wf, wi):
        return FREE
    best, undecided = _inside_any(px, py, m, 1 << 62, wf, wi)
    if not (any_hit and best < (1 << 62)):
        best = _edges_hit(px, py, m, box, best, any_hit, wf, wi)
    if undecided >= 0:
        best = min(best, undecided)  # no point of the polygon decided: conservatively, a hit
    return FREE if best == (1 << 62) else best


@njit(**_OPTS)
def outside(px, py, m, wf):
    """Whether a corner (of the footprint shrunk by the contact tolerance) lies beyond a side of the bounds (or is
    not finite): the reference's `_outside_bounds`, the same comparisons."""
    for k in range(m):
        x, y = px[k], py[k]
        if not (math.isfinite(x) and math.isfinite(y)):
            return True
        if x < wf[XMIN] or x > wf[XMAX] or y < wf[YMIN] or y > wf[YMAX]:
            return True
    return False


@njit(**_OPTS)
def corners_into(x, y, th, g, wf, px, py, o):
    """The footprint at (x, y, th), each side pushed out by g, into (px, py)[o:o + 4]: `footprint_corners`'s
    formula, operation for operation (the same numbers)."""
    fl, rl, w = wf[FRONT] + g, wf[REAR] + g, wf[HALF_W] + g
    c, s = math.cos(th), math.sin(th)
    px[o], py[o] = x + fl * c - w * s, y + fl * s + w * c
    px[o + 1], py[o + 1] = x + -rl * c - w * s, y + -rl * s + w * c
    px[o + 2], py[o + 2] = x + -rl * c - -w * s, y + -rl * s + -w * c
    px[o + 3], py[o + 3] = x + fl * c - -w * s, y + fl * s + -w * c


@njit(**_OPTS)
def pose_code(x, y, th, grow, any_hit, wf, wi):
    """BOUNDS, FREE or the obstacle index (`polygon_hit`) of the footprint at a pose, grown by `grow` minus the
    contact tolerance."""
    px, py = np.empty(4), np.empty(4)
    corners_into(x, y, th, grow - wf[CTOL], wf, px, py, 0)
    if outside(px, py, 4, wf):
        return BOUNDS
    return polygon_hit(px, py, 4, any_hit, wf, wi)


@njit(**_OPTS)
def pose_codes(poses, grow, any_hit, wf, wi):
    """`pose_code` of every pose (N, >=3), with grow (N,)."""
    out = np.empty(poses.shape[0], dtype=np.int64)
    px, py = np.empty(4), np.empty(4)
    for n in range(poses.shape[0]):
        corners_into(poses[n, 0], poses[n, 1], poses[n, 2], grow[n] - wf[CTOL], wf, px, py, 0)
        out[n] = BOUNDS if outside(px, py, 4, wf) else polygon_hit(px, py, 4, any_hit, wf, wi)
    return out


def empty_world() -> tuple[np.ndarray, np.ndarray]:
    """A one-cell world without edges (the warm-up's, and a test's)."""
    wf = np.zeros(HEADER + 2)
    wf[[CELL, NX, NY, XMAX, YMAX, FRONT, REAR, HALF_W, INV]] = [10.0, 1, 1, 10.0, 10.0, 0.5, 0.5, 0.3, 0.1]
    wf[[CTOL, TAU, REACH, SWEEP_TOL, DELTA]] = [3e-8, 1e-14, 0.5830951894845301, 3e-4, 1e-5]
    wf[HEADER:] = [5.0, 5.0]
    wi = np.zeros(IHEADER + 8, dtype=np.int64)
    wi[1] = 1
    wi[[CS, CE, EO, IS, II, SA]] = [IHEADER, IHEADER + 2, IHEADER + 2, IHEADER + 2, IHEADER + 4, IHEADER + 4]
    return wf, wi


def _warm() -> None:
    wf, wi = empty_world()
    pose_code(5.0, 5.0, 0.1, 0.0, True, wf, wi)
    pose_codes(np.array([[5.0, 5.0, 0.1]]), np.zeros(1), False, wf, wi)


_warm()
