"""One motion of a sampling planner checked in one compiled call (numba): the Reeds-Shepp or Dubins curve OMPL
interpolates between two states (`steering._word_kernel.rs_primitives`, `steering._dubins_kernel`: the numbers of
`steering.motion_path`), bounded as `motion.MotionCheck` bounds it (its hull estimate against `max_hulls`), then
swept (`_path_kernel.sweep`).

Statuses: `_path_kernel`'s FREE_PATH, HIT and TOO_LARGE, and REFUSED (more hulls than `max_hulls`: treated as
colliding, unswept) and NO_WORD (no candidate word arrives: the caller asks the Python steering, which raises).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from starplanner.collision._narrow_kernel import FREE
from starplanner.collision._path_kernel import sweep
from starplanner.collision.sweep import MAX_SWEEP_HULLS
from starplanner.steering._dubins_kernel import dubins_primitives
from starplanner.steering._word_kernel import NO_WORD, rs_primitives

_OPTS = {"cache": True, "error_model": "python"}
REFUSED, NO_CURVE = 3, 4


@njit(**_OPTS)
def _estimate(prims, n, hulls_per_radian):
    """`MotionCheck.hulls`: lines one hull, arcs ceil(|turn| x hulls per radian)."""
    total = 0.0
    for p in range(n):
        if prims[p, 4] != 0.0:
            total += math.ceil(abs(prims[p, 5] * prims[p, 4] * prims[p, 3]) * hulls_per_radian)
        else:
            total += 1
    return total


@njit(**_OPTS)
def _swept(prims, n, hulls_per_radian, max_hulls, any_hit, wf, wi):
    """(status, s, x, y, theta, what, length) of the motion prims[:n] (NO_WORD: no curve)."""
    if n == NO_WORD:
        return NO_CURVE, 0.0, 0.0, 0.0, 0.0, FREE, 0.0
    length = 0.0
    for p in range(n):
        length += prims[p, 3]
    if _estimate(prims, n, hulls_per_radian) > max_hulls:
        return REFUSED, 0.0, 0.0, 0.0, 0.0, FREE, length
    status, s, x, y, th, what = sweep(prims[:n], MAX_SWEEP_HULLS, any_hit, wf, wi)
    return status, s, x, y, th, what, length


@njit(**_OPTS)
def motion(reeds_shepp, ax, ay, at, bx, by, bt, dist, radius, symmetric, hulls_per_radian, max_hulls, any_hit, wf,
           wi):
    """(status, s, x, y, theta, what, length) of the motion (ax, ay, at) -> (bx, by, bt) on the Reeds-Shepp space
    (`reeds_shepp`) or the (`symmetric`) Dubins space; `dist` = hypot(b - a) as CPython computes it (Dubins only).
    One entry for both spaces: one copy of the sweep to load at import."""
    a, b = np.empty(3), np.empty(3)
    a[0], a[1], a[2], b[0], b[1], b[2] = ax, ay, at, bx, by, bt
    prims = np.empty((5, 6))
    if reeds_shepp:
        n = rs_primitives(a, b, radius, prims)
    else:
        n = dubins_primitives(a, b, dist, radius, symmetric, prims)
    return _swept(prims, n, hulls_per_radian, max_hulls, any_hit, wf, wi)


def _warm() -> None:
    from starplanner.collision._narrow_kernel import empty_world

    wf, wi = empty_world()
    motion(True, 4.0, 5.0, 0.0, 6.0, 5.5, 0.3, math.hypot(2.0, 0.5), 1.0, False, 20.0, 10_000.0, True, wf, wi)


_warm()
