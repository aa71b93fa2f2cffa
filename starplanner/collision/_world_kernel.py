"""The prepared world's build, compiled with numba: obstacle edges into a uniform grid, and per cell a reference
point with the set of obstacles that contain it.

Invariants the narrow phase (`_narrow_kernel`) relies on:
- every edge is listed in every cell whose box, grown by `delta`, it meets (`assign`); a cell's list is in edge
  order, and edges are numbered obstacle by obstacle, so it is sorted by obstacle too;
- every cell has a reference point at least `clear` from every edge of its list, and the sorted list of the
  obstacles containing it (`references`). Row by row, from a point left of the grid (outside every obstacle,
  all of which lie inside the grid's box), the set is carried from one cell's reference to the next by the
  parity of the crossings of the segment joining them, which lies in the two cells, so only their edges can
  cross it. A reference whose segment a determinant leaves undecided is moved (a fixed sequence of points in
  the cell); a cell where none decides makes the build fail, naming an edge of it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from starplanner.collision._geom_kernel import crossing, point_segment_distance, slab_span

_OPTS = {"cache": True, "error_model": "python"}
CANDIDATES = 48  # reference points tried in a cell before the build gives up on it


@njit(**_OPTS)
def _cols(lo, hi, x0, inv, n):
    """The cell indices [i0, i1] covering lo..hi, clipped to 0..n-1 (i0 > i1: none)."""
    a = math.floor((lo - x0) * inv)
    b = math.floor((hi - x0) * inv)
    return max(0, a), min(n - 1, b)


@njit(**_OPTS)
def assign(edges, grid, delta, counts, cell_edges, cursor, cap):
    """Count (cell_edges empty) or fill the (edge, cell) incidences; returns the total, or -1 beyond `cap`.

    `grid` is (x0, y0, cell, nx, ny). Each edge is cut into the grid's columns (widened by delta) and listed in
    every cell its piece's y-range (widened by delta) meets."""
    x0, y0, cell, nx, ny = grid[0], grid[1], grid[2], int(grid[3]), int(grid[4])
    inv = 1.0 / cell
    fill = cell_edges.shape[0] > 0
    total = 0
    sx, sy = np.empty(2), np.empty(2)
    for e in range(edges.shape[0]):
        sx[0], sy[0], sx[1], sy[1] = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
        i0, i1 = _cols(min(sx[0], sx[1]) - delta, max(sx[0], sx[1]) + delta, x0, inv, nx)
        vertical = abs(sx[1] - sx[0]) <= 2.0 * delta
        for i in range(i0, i1 + 1):
            if vertical:
                lo, hi = min(sy[0], sy[1]), max(sy[0], sy[1])
            else:
                lo, hi = slab_span(sx, sy, 2, x0 + i * cell - delta, x0 + (i + 1) * cell + delta)
                if lo > hi:
                    continue
            j0, j1 = _cols(lo - delta, hi + delta, y0, inv, ny)
            for j in range(j0, j1 + 1):
                c = j * nx + i
                if fill:
                    cell_edges[cursor[c]] = e
                    cursor[c] += 1
                else:
                    counts[c] += 1
                total += 1
                if total > cap:
                    return -1
    return total


@njit(**_OPTS)
def _decides(rx, ry, qx, qy, edges, lists, tau):
    """Whether every crossing of the segment rq with the edges of the cell lists (a, b) (of cell_edges) is
    decided; the crossings toggle `lists`' obstacles later (`_carry`)."""
    for lst in lists:
        for e in lst:
            if crossing(rx, ry, qx, qy, edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3], tau) < 0:
                return False
    return True


@njit(**_OPTS)
def _toggle(cur, n, j):
    """Insert obstacle j into the sorted set cur[:n], or remove it; returns the new size."""
    for k in range(n):
        if cur[k] == j:
            for m in range(k, n - 1):
                cur[m] = cur[m + 1]
            return n - 1
        if cur[k] > j:
            for m in range(n, k, -1):
                cur[m] = cur[m - 1]
            cur[k] = j
            return n + 1
    cur[n] = j
    return n + 1


@njit(**_OPTS)
def _carry(rx, ry, qx, qy, edges, edge_obs, prev, here, tau, cur, n):
    """The set of obstacles containing q from the set cur[:n] containing r: toggled once per edge (of the two
    sorted lists, an edge listed in both counted once) that the segment rq crosses."""
    a = b = 0
    while a < prev.shape[0] or b < here.shape[0]:
        if b >= here.shape[0] or (a < prev.shape[0] and prev[a] < here[b]):
            e = prev[a]
            a += 1
        else:
            e = here[b]
            if a < prev.shape[0] and prev[a] == e:
                a += 1
            b += 1
        if crossing(rx, ry, qx, qy, edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3], tau) == 1:
            n = _toggle(cur, n, edge_obs[e])
    return n


@njit(**_OPTS)
def _candidate(k, cx, cy, cell):
    """The k-th reference point tried in the cell centred at (cx, cy): the centre, then a Halton sequence over
    the middle 80 % of the cell."""
    if k == 0:
        return cx, cy
    f, u, i = 0.5, 0.0, k
    while i > 0:
        u += f * (i % 2)
        i //= 2
        f *= 0.5
    f, v, i = 1.0 / 3.0, 0.0, k
    while i > 0:
        v += f * (i % 3)
        i //= 3
        f /= 3.0
    return cx + (0.8 * u - 0.4) * cell, cy + (0.8 * v - 0.4) * cell


@njit(**_OPTS)
def references(edges, edge_obs, n_obs, cell_start, cell_edges, grid, clear, tau):
    """(ref (ncells, 2), in_start (ncells + 1), in_ids, failed edge or -1): see the module's docstring."""
    x0, y0, cell, nx, ny = grid[0], grid[1], grid[2], int(grid[3]), int(grid[4])
    ncells = nx * ny
    ref = np.empty((ncells, 2))
    in_start = np.zeros(ncells + 1, dtype=np.int64)
    ids = np.empty(max(16, ncells // 4), dtype=np.int64)
    cur = np.empty(n_obs + 1, dtype=np.int64)
    empty = cell_edges[:0]
    for j in range(ny):
        rx, ry = x0 - 0.5 * cell, y0 + (j + 0.5) * cell  # left of the grid: inside no obstacle
        prev = empty
        n = 0
        for i in range(nx):
            c = j * nx + i
            here = cell_edges[cell_start[c]:cell_start[c + 1]]
            cx, cy = x0 + (i + 0.5) * cell, y0 + (j + 0.5) * cell
            qx, qy = cx, cy
            if here.shape[0] or prev.shape[0]:
                k = 0
                while k < CANDIDATES:
                    qx, qy = _candidate(k, cx, cy, cell)
                    ok = True
                    for e in here:
                        if point_segment_distance(qx, qy, edges[e, 0], edges[e, 1], edges[e, 2],
                                                  edges[e, 3]) <= clear:
                            ok = False
                            break
                    if ok and _decides(rx, ry, qx, qy, edges, (prev, here), tau):
                        break
                    k += 1
                if k == CANDIDATES:
                    return ref, in_start, ids, here[0] if here.shape[0] else prev[0]
                n = _carry(rx, ry, qx, qy, edges, edge_obs, prev, here, tau, cur, n)
            ref[c, 0], ref[c, 1] = qx, qy
            start = in_start[c]
            if start + n > ids.shape[0]:
                grown = np.empty(2 * (start + n), dtype=np.int64)
                grown[:start] = ids[:start]
                ids = grown
            ids[start:start + n] = cur[:n]
            in_start[c + 1] = start + n
            rx, ry, prev = qx, qy, here
    return ref, in_start, ids[:in_start[ncells]].copy(), -1


def _warm() -> None:
    edges = np.array([[1.0, 1.0, 3.0, 1.0], [3.0, 1.0, 2.0, 3.0], [2.0, 3.0, 1.0, 1.0]])
    grid = np.array([0.0, 0.0, 1.0, 4.0, 4.0])
    counts = np.zeros(16, dtype=np.int64)
    total = assign(edges, grid, 1e-9, counts, np.empty(0, dtype=np.int64), counts, 100)
    start = np.concatenate((np.zeros(1, dtype=np.int64), np.cumsum(counts)))
    cell_edges = np.empty(total, dtype=np.int64)
    assign(edges, grid, 1e-9, counts, cell_edges, start[:-1].copy(), 100)
    references(edges, np.zeros(3, dtype=np.int64), 1, start, cell_edges, grid, 1e-6, 1e-12)


_warm()
