"""The end planner's strokes from one pose in one compiled call (numba): `strokes.strokes` (to the sweep's rounding).

Each motion (direction, curvature) is swept alone as a primitive of length `stroke` (`_path_kernel.sweep`, its
first hit); a free one is kept whole, one cut short is shortened to `backoff` before its first hit where that
leaves at least `min_stroke`, then swept again and kept if free. The sharp motions (straight, or curvature at
least `kmax`) come first, the gentle ones only in a direction where a sharp one was cut; kept strokes are in the
order `strokes._driven` gives them (the free ones, then the shortened ones, sharp before gentle), each with its end
pose (`_word_kernel._line_or_arc_end`, `Primitive.end`'s numbers). A sweep the kernel refuses (too many hulls)
makes the call return -1: the caller asks the Python path, where the reference decides.

`exit_scores` gives the exit search (`ends.end_exits`) what it needs of each stroke's end pose in one more call:
its cell (`strokes.pack_cell`'s number), its heuristic (`ends._open_distances`' lookup, weighted) and its footprint's
clearance (`_distance_kernel.footprint_clearances`, what `CollisionChecker.clearances` returns): the same numbers
as the Python functions, one dispatch for all of a pose's strokes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from starplanner.collision._distance_kernel import footprint_clearances
from starplanner.collision._path_kernel import FREE_PATH, TOO_LARGE, sweep
from starplanner.steering._word_kernel import _line_or_arc_end

_OPTS = {"cache": True, "error_model": "python"}
CELL_OFFSET, CELL_SPAN = 2**21, 2**22  # `pack_cell`: cells within 2**21 of the origin pack without collisions


@njit(**_OPTS)
def _drive(x, y, th, stroke, motions, pick, min_stroke, backoff, max_hulls, wf, wi, out, n, counts):
    """Sweep the motions with pick[i] set; append the kept rows to out from row n. Returns (n, the
    directions cut short as a bit mask: 1 forward, 2 reverse), or (-1, 0) on a refused sweep."""
    m = motions.shape[0]
    row = np.empty((1, 6))
    hits = np.full(m, math.inf)
    cut_dirs = 0
    for i in range(m):  # the first hits, and the free strokes kept in order
        if not pick[i]:
            continue
        counts[0] += 1
        row[0, 0], row[0, 1], row[0, 2], row[0, 3], row[0, 4], row[0, 5] = x, y, th, stroke, motions[i, 1], \
            motions[i, 0]
        status, s, _, _, _, _ = sweep(row, max_hulls, False, wf, wi)
        if status == TOO_LARGE:
            return -1, 0
        if status == FREE_PATH:
            out[n] = row[0]
            n += 1
        else:
            hits[i] = s
            cut_dirs |= 1 if motions[i, 0] > 0 else 2
    for i in range(m):  # the shortened ones, swept again
        if not pick[i] or math.isinf(hits[i]) or not hits[i] - backoff >= min_stroke:
            continue
        counts[0] += 1
        row[0, 0], row[0, 1], row[0, 2], row[0, 3], row[0, 4], row[0, 5] = x, y, th, hits[i] - backoff, \
            motions[i, 1], motions[i, 0]
        status, _, _, _, _, _ = sweep(row, max_hulls, True, wf, wi)
        if status == FREE_PATH:
            out[n] = row[0]
            n += 1
    return n, cut_dirs


@njit(**_OPTS)
def strokes(x, y, th, stroke, motions, kmax, min_stroke, backoff, max_hulls, wf, wi, out, ends, counts):
    """The kept strokes from (x, y, th) into out (rows) and ends (poses); returns how many, or -1 (module
    docstring). motions (m, 2): direction, curvature; counts[0] += the sweeps run."""
    m = motions.shape[0]
    sharp = np.zeros(m, dtype=np.bool_)
    for i in range(m):
        sharp[i] = motions[i, 1] == 0.0 or abs(motions[i, 1]) >= kmax
    n, cut = _drive(x, y, th, stroke, motions, sharp, min_stroke, backoff, max_hulls, wf, wi, out, 0, counts)
    if n < 0:
        return -1
    gentle = np.zeros(m, dtype=np.bool_)
    for i in range(m):
        k = abs(motions[i, 1])
        gentle[i] = 0.0 < k < kmax and (cut & (1 if motions[i, 0] > 0 else 2)) != 0
    n, _ = _drive(x, y, th, stroke, motions, gentle, min_stroke, backoff, max_hulls, wf, wi, out, n, counts)
    if n < 0:
        return -1
    for k in range(n):
        ends[k, 0], ends[k, 1], ends[k, 2] = _line_or_arc_end(out[k, 0], out[k, 1], out[k, 2], out[k, 3], out[k, 4],
                                                              out[k, 5])
    return n


@njit(**_OPTS)
def pack_cell(x, y, th, q, bins):
    """`strokes.pack_cell`: the cell (floor(x / q), floor(y / q), the heading in `bins`) as one integer."""
    b = int(round(((th + math.pi) % (2.0 * math.pi) - math.pi) / (2.0 * math.pi) * bins)) % bins
    return ((math.floor(x / q) + CELL_OFFSET) * CELL_SPAN + (math.floor(y / q) + CELL_OFFSET)) * bins + b


@njit(**_OPTS)
def exit_scores(ends, n, q, bins, weight, grid, dist, body, edges, owner, bounds, keys, hs):
    """For ends[:n]: keys[i] (`pack_cell`), hs[i] = weight * the grid distance at the end's cell (0 where not
    finite; grid = x0, y0, resolution, nx, ny: `grid.Grid.cell`), and the footprints' clearances (returned;
    body = front, rear, half width)."""
    x0, y0, res, nx, ny = grid[0], grid[1], grid[2], int(grid[3]), int(grid[4])
    for i in range(n):
        keys[i] = pack_cell(ends[i, 0], ends[i, 1], ends[i, 2], q, bins)
        cx = min(nx - 1, max(0, int((ends[i, 0] - x0) / res)))
        cy = min(ny - 1, max(0, int((ends[i, 1] - y0) / res)))
        d = dist[cx, cy]
        hs[i] = weight * (d if math.isfinite(d) else 0.0)
    return footprint_clearances(ends[:n], body[0], body[1], body[2], edges, owner, bounds)


def _warm() -> None:
    from starplanner.collision._narrow_kernel import empty_world

    wf, wi = empty_world()
    motions = np.array([[1.0, 0.0], [1.0, 1.0], [-1.0, 0.25]])
    strokes(0.0, 0.0, 0.0, 0.5, motions, 1.0, 0.03, 0.004, 500_000, wf, wi, np.empty((6, 6)), np.empty((6, 3)),
            np.zeros(1, dtype=np.int64))
    edges = np.array([[0.0, 0.0, 1.0, 0.0], [1.0, 0.0, 1.0, 1.0], [1.0, 1.0, 0.0, 1.0], [0.0, 1.0, 0.0, 0.0]])
    exit_scores(np.array([[3.0, 0.5, 0.2]]), 1, 0.03, 360, 4.0, np.array([0.0, 0.0, 0.1, 4.0, 4.0]), np.zeros((4, 4)),
                np.array([0.5, 0.5, 0.3]), edges, np.zeros(4, dtype=np.int64), np.array([-5.0, -5.0, 5.0, 5.0]),
                np.empty(1, dtype=np.int64), np.empty(1))


_warm()
