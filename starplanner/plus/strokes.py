"""The end planner's strokes (`ends.py`): the motions from a pose, each driven as far as the shared sweep lets it.

`motion_set` lists the motions: arcs of curvature +-1/R, gentler ones 4, 16 and 64 times wider for the exits, and a
straight piece, forward and (where the car can reverse) in reverse. `strokes` drives them from one pose: in one
compiled call (`plus._strokes_kernel`), or with two compiled calls per group and numpy between them where numba is
off or a sweep is refused; the same strokes in the same order either way, to within the sweep's rounding (a first
hit may land one refinement sub-hull apart where the kernel's compiled sweep rounds a determinant differently;
`tests/test_star_plus_ends.py`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from starplanner import _jit
from starplanner.collision import MAX_SWEEP_HULLS, CollisionChecker
from starplanner.geometry import Pose, wrap_angle
from starplanner.path import Primitive

_wk = _jit.load("starplanner.steering._word_kernel")
_sk = _jit.load("starplanner.plus._strokes_kernel")
EXIT_SCALES = (1.0, 0.25, 0.0625, 0.015625)  # the exits' arcs: at R, 4 R, 16 R and 64 R
SEARCH_SCALES = (1.0,)  # the search's: at R (a lattice's)
MIN_STROKE_FRACTION = 0.05  # of the smaller side: shorter strokes are not driven


def motion_set(vehicle, to_root: bool, scales=EXIT_SCALES) -> list[tuple[int, float]]:
    """(direction, curvature) of every stroke from a pose: a straight and arcs at each of `scales` times 1/R left
    and right, forward and (where the car can reverse) in reverse; a goal search of a car that cannot reverse
    drives only backwards (traced back: forwards)."""
    k = vehicle.max_curvature
    curvatures = [0.0] + [s * c * k for c in scales for s in (1.0, -1.0)]
    dirs = (1, -1) if vehicle.can_reverse else ((-1,) if to_root else (1,))
    return [(d, c) for d in dirs for c in curvatures]


def strokes(checker: CollisionChecker, pose: Pose, motions, stroke: float, stats
            ) -> list[tuple[Primitive, Pose]]:
    """Each motion from `pose` driven as far as the shared sweep lets it, up to `stroke` (module docstring), with
    its end pose (`Primitive.end`'s numbers, compiled: `steering._word_kernel.primitive_ends`); those with less
    than `MIN_STROKE_FRACTION` of the smaller side free are left out. The gentle arcs (curvature below
    1/R) are driven only in a direction where a stroke at 1/R or a straight one was cut short: in the open they
    add nothing the sharper strokes do not reach. A few compiled calls for all."""
    if _sk is not None and checker.core is not None:
        fast = _compiled_strokes(checker, pose, motions, stroke, stats)
        if fast is not None:
            return fast
    return python_strokes(checker, pose, motions, stroke, stats)


def python_strokes(checker: CollisionChecker, pose: Pose, motions, stroke: float, stats
                   ) -> list[tuple[Primitive, Pose]]:
    """`strokes` without its one compiled call: two compiled calls a group (or the reference's sweeps) and numpy
    between them, where numba is off or the kernel refuses a sweep."""
    kmax = checker.vehicle.max_curvature
    sharp = [(d, k) for d, k in motions if k == 0.0 or abs(k) >= kmax]
    out, cut_dirs = _driven(checker, pose, sharp, stroke, stats)
    gentle = [(d, k) for d, k in motions if 0.0 < abs(k) < kmax and d in cut_dirs]
    if gentle:
        out += _driven(checker, pose, gentle, stroke, stats)[0]
    return out


def _compiled_strokes(checker: CollisionChecker, pose: Pose, motions, stroke: float, stats):
    """`strokes` in one compiled call (`plus._strokes_kernel`, the same strokes in the same order), or None
    where the kernel refuses a sweep (the Python path then asks the reference)."""
    got = stroke_rows(checker, pose, np.array(motions, dtype=float).reshape(-1, 2), stroke, stats)
    if got is None:
        return None
    n, out, ends = got
    return [(Primitive(pose, float(r[3]), float(r[4]), int(r[5])), Pose(float(e[0]), float(e[1]), float(e[2])))
            for r, e in zip(out[:n], ends[:n], strict=True)]


def stroke_rows(checker: CollisionChecker, pose: Pose, motions: np.ndarray, stroke: float, stats):
    """The compiled call behind `strokes`: (n, rows, end poses), the kept strokes in rows[:n] (x0, y0, theta0,
    length, curvature, direction) and their end poses in ends[:n]; `motions` an (m, 2) float array. None where
    the kernel refuses a sweep."""
    v = checker.vehicle
    out, ends, counts = np.empty((2 * len(motions), 6)), np.empty((2 * len(motions), 3)), np.zeros(1, dtype=np.int64)
    w = checker.core
    min_stroke = MIN_STROKE_FRACTION * min(v.length, v.width)
    # floats whatever the pose holds: a scene's integer start would compile a second signature inside a plan
    n = _sk.strokes(float(pose.x), float(pose.y), float(pose.theta), float(stroke), motions, float(v.max_curvature),
                    float(min_stroke), 4.0 * checker.sweep_tolerance, MAX_SWEEP_HULLS, w.wf, w.wi, out, ends, counts)
    if n < 0:
        return None
    stats.sweeps += int(counts[0])
    return n, out, ends


def _driven(checker: CollisionChecker, pose: Pose, motions, stroke: float, stats):
    """(the strokes, the directions in which one was cut short) for `motions` from `pose`: two compiled calls on
    arrays of primitives (how far each may go, then whether each shortened stroke is free), and Primitives built
    only for the strokes kept."""
    v = checker.vehicle
    min_stroke = MIN_STROKE_FRACTION * min(v.length, v.width)
    backoff = 4.0 * checker.sweep_tolerance
    rows = np.array([(pose.x, pose.y, pose.theta, stroke, k, d) for d, k in motions], dtype=float).reshape(-1, 6)
    stats.sweeps += len(rows)
    hit = checker.primitive_first_hits(rows)
    free = np.isinf(hit)
    dirs = {int(d) for d in rows[~free, 5]}
    short = ~free & (hit - backoff >= min_stroke)  # cut short, with enough left to drive
    cut = rows[short]
    cut[:, 3] = hit[short] - backoff
    kept = [rows[i] for i in np.flatnonzero(free)]
    if len(cut):
        stats.sweeps += len(cut)
        # (the hit is where a hull first touches: the stroke short of it is free unless it grazes all along)
        kept += [r for r, good in zip(cut, checker.primitives_free(cut), strict=True) if good]
    if not kept:
        return [], dirs
    kept = np.array(kept).reshape(-1, 6)
    ends = _wk.primitive_ends(kept) if _wk is not None else None
    out = []
    for k, r in enumerate(kept):
        prim = Primitive(pose, float(r[3]), float(r[4]), int(r[5]))
        out.append((prim, prim.end if ends is None else
                    Pose(float(ends[k, 0]), float(ends[k, 1]), float(ends[k, 2]))))
    return out, dirs


class Expander:
    """A pose's strokes for the end planner's search (`ends._best_first`) through `strokes`, with cells by
    `key(pose)` and the heuristic and aux by `h(poses)` (for the kept strokes only)."""

    def __init__(self, checker: CollisionChecker, motions, stroke: float, key: Callable, h: Callable):
        self.checker, self.motions, self.stroke, self.key, self.h = checker, motions, stroke, key, h

    def root(self, pose: Pose):
        hs, aux = self.h([pose])
        return self.key(pose), hs[0], aux[0]

    def __call__(self, pose: Pose, stats, drive=strokes):
        got = drive(self.checker, pose, self.motions, self.stroke, stats)
        cands = [(self.key(end), end.x, end.y, end.theta, prim.length, prim.curvature, prim.direction)
                 for prim, end in got]
        return cands, lambda idx: self.h([got[i][1] for i in idx])


class ExitExpander(Expander):
    """The exit search's strokes in two compiled calls a pose (`stroke_rows`, then
    `_strokes_kernel.exit_scores` for every end's cell, heuristic and clearance): the numbers of `Expander` with
    `pack_cell` cells (`cells`: their size and heading bins) and the exits' heuristic (`weight` times the grid
    distances of `opened`: the grid and its array), without a Python object a stroke. A pose whose sweep the kernel
    refuses goes through `Expander` (the reference decides)."""

    def __init__(self, checker: CollisionChecker, motions, stroke: float, cells: tuple[float, int], h: Callable,
                 weight: float, opened):
        q, bins = cells
        super().__init__(checker, motions, stroke, lambda p: pack_cell(p.x, p.y, p.theta, q, bins), h)
        self.array, self.q, self.bins, self.weight = np.array(motions, dtype=float).reshape(-1, 2), q, bins, weight
        grid, dist = opened
        self.grid = np.array([grid.x0, grid.y0, grid.resolution, grid.nx, grid.ny], dtype=float)
        self.dist = np.ascontiguousarray(dist, dtype=float)
        body, self.edges, self.owner, self.bounds = checker.clearance_arrays()
        self.body = np.array(body, dtype=float)

    def __call__(self, pose: Pose, stats):
        got = stroke_rows(self.checker, pose, self.array, self.stroke, stats)
        if got is None:  # a sweep the kernel refuses: the Python path, where the reference decides
            return super().__call__(pose, stats, python_strokes)
        n, rows, ends = got
        keys, hs = np.empty(n, dtype=np.int64), np.empty(n)
        clear = _sk.exit_scores(ends, n, self.q, self.bins, self.weight, self.grid, self.dist, self.body,
                                self.edges, self.owner, self.bounds, keys, hs).tolist()
        hs = hs.tolist()
        cands = [(k, e[0], e[1], e[2], r[3], r[4], int(r[5]))
                 for k, e, r in zip(keys.tolist(), ends[:n].tolist(), rows[:n].tolist(), strict=True)]
        return cands, lambda idx: ([hs[i] for i in idx], [clear[i] for i in idx])


def cells(q: float, bins: int, origin=(0.0, 0.0)) -> Callable[[Pose], tuple[int, int, int]]:
    """The end planner's cells: a pose's (floor((x - x0) / q), floor((y - y0) / q), its heading in `bins`), for
    cells of side `q` from `origin` (x0, y0)."""

    def key(p: Pose) -> tuple[int, int, int]:
        return cell(p.x - origin[0], p.y - origin[1], p.theta, q, bins)

    return key


def cell(x: float, y: float, th: float, q: float, bins: int) -> tuple[int, int, int]:
    """(floor(x / q), floor(y / q), the heading th in `bins`, a bin centred on each multiple of 2 pi / bins)."""
    return math.floor(x / q), math.floor(y / q), int(round(wrap_angle(th) / (2 * math.pi) * bins)) % bins


def pack_cell(x: float, y: float, th: float, q: float, bins: int) -> int:
    """The exit search's cell of a pose (`cell`) as one integer (`_strokes_kernel.pack_cell`'s): distinct cells
    give distinct integers within 2**21 cells of the origin. Used with the compiled exit search only (its constants
    are the kernel's; numba off, the search keeps tuple cells)."""
    i, j, b = cell(x, y, th, q, bins)
    off, span = _sk.CELL_OFFSET, _sk.CELL_SPAN
    return ((i + off) * span + (j + off)) * bins + b
