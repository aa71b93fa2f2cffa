"""The end planner's strokes (`ends.py`): the motions from a pose, each driven as far as the shared sweep lets it.

`motion_set` lists the motions: arcs of curvature +-1/R, gentler ones 4, 16 and 64 times wider for the exits, and a
straight piece, forward and (where the car can reverse) in reverse. `strokes` drives them from one pose: in one
compiled call (`plus._strokes_kernel`), or with two compiled calls per group and numpy between them where numba is
off or a sweep is refused; the same strokes in the same order either way, to within the sweep's rounding (a first
hit may land one refinement sub-hull apart where the kernel's compiled sweep rounds a determinant differently;
`tests/test_star_plus_ends.py`).
"""

from __future__ import annotations

import numpy as np

from starplanner import _jit
from starplanner.collision import MAX_SWEEP_HULLS, CollisionChecker
from starplanner.geometry import Pose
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
    v = checker.vehicle
    kmax = v.max_curvature
    if _sk is not None and checker.core is not None:
        fast = _compiled_strokes(checker, pose, motions, stroke, stats)
        if fast is not None:
            return fast
    sharp = [(d, k) for d, k in motions if k == 0.0 or abs(k) >= kmax]
    out, cut_dirs = _driven(checker, pose, sharp, stroke, stats)
    gentle = [(d, k) for d, k in motions if 0.0 < abs(k) < kmax and d in cut_dirs]
    if gentle:
        out += _driven(checker, pose, gentle, stroke, stats)[0]
    return out


def _compiled_strokes(checker: CollisionChecker, pose: Pose, motions, stroke: float, stats):
    """`strokes` in one compiled call (`plus._strokes_kernel`, the same strokes in the same order), or None
    where the kernel refuses a sweep (the Python path then asks the reference)."""
    v = checker.vehicle
    m = np.array(motions, dtype=float).reshape(-1, 2)
    out, ends, counts = np.empty((2 * len(m), 6)), np.empty((2 * len(m), 3)), np.zeros(1, dtype=np.int64)
    w = checker.core
    min_stroke = MIN_STROKE_FRACTION * min(v.length, v.width)
    # floats whatever the pose holds: a scene's integer start would compile a second signature inside a plan
    n = _sk.strokes(float(pose.x), float(pose.y), float(pose.theta), float(stroke), m, float(v.max_curvature),
                    float(min_stroke), 4.0 * checker.sweep_tolerance, MAX_SWEEP_HULLS, w.wf, w.wi, out, ends, counts)
    if n < 0:
        return None
    stats.sweeps += int(counts[0])
    return [(Primitive(pose, float(r[3]), float(r[4]), int(r[5])), Pose(float(e[0]), float(e[1]), float(e[2])))
            for r, e in zip(out[:n], ends[:n], strict=True)]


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
