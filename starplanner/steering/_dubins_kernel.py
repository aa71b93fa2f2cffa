"""The Dubins motion as primitives, compiled with numba: `steer.motion_path(a, b, radius, "dubins", symmetric)` in
one call (its numbers: the tests hold the two to each other bit for bit).

The six candidates are `dubins._candidates`' formulas in their order, `_m` its angle normalisation, the choice
`reeds_shepp.shortest_verified`'s (the first of the shortest if it verifiably arrives, else the shortest that does),
the coincident case `dubins._coincident`'s, the primitives `Word.to_path`'s, and on the symmetric space the cheaper
of a -> b and b -> a, the latter driven backwards (`Primitive.reversed`), as `motion_path` has it. The distance
between the poses comes in from the caller (CPython's `math.hypot`, which numba does not reproduce to the bit).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from starplanner.steering._word_kernel import _arrives, _line_or_arc_end, wrap

_OPTS = {"cache": True, "error_model": "python"}
_TWO_PI = 2.0 * math.pi
KINDS = np.array([[1, 0, 1], [2, 0, 2], [1, 0, 2], [2, 0, 1], [2, 1, 2], [1, 2, 1]], dtype=np.int64)  # LSL .. LRL
NO_WORD = -1


@njit(**_OPTS)
def _m(x):
    """`dubins._m`: the angle in [0, 2 pi), values within 1e-7 below a full turn 0."""
    v = x % _TWO_PI
    return 0.0 if v > _TWO_PI - 1e-7 else v


@njit(**_OPTS)
def _candidates(d, a, b, out, found):
    """`dubins._candidates`: the lengths of LSL, RSR, LSR, RSL, RLR, LRL into out (6, 3), found (6,)."""
    sa, sb, ca, cb = math.sin(a), math.sin(b), math.cos(a), math.cos(b)
    cab = math.cos(a - b)
    found[:] = False
    p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb)
    if p2 >= 0:
        tmp = math.atan2(cb - ca, d + sa - sb)
        out[0, 0], out[0, 1], out[0, 2], found[0] = _m(-a + tmp), math.sqrt(p2), _m(b - tmp), True
    p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa)
    if p2 >= 0:
        tmp = math.atan2(ca - cb, d - sa + sb)
        out[1, 0], out[1, 1], out[1, 2], found[1] = _m(a - tmp), math.sqrt(p2), _m(-b + tmp), True
    p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb)
    if p2 >= 0:
        p = math.sqrt(p2)
        tmp = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        out[2, 0], out[2, 1], out[2, 2], found[2] = _m(-a + tmp), p, _m(-_m(b) + tmp), True
    p2 = -2 + d * d + 2 * cab - 2 * d * (sa + sb)
    if p2 >= 0:
        p = math.sqrt(p2)
        tmp = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        out[3, 0], out[3, 1], out[3, 2], found[3] = _m(a - tmp), p, _m(b - tmp), True
    tmp = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8
    if abs(tmp) <= 1:
        p = _m(_TWO_PI - math.acos(tmp))
        t = _m(a - math.atan2(ca - cb, d - sa + sb) + p / 2)
        out[4, 0], out[4, 1], out[4, 2], found[4] = t, p, _m(a - b - t + p), True
    tmp = (6 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8
    if abs(tmp) <= 1:
        p = _m(_TWO_PI - math.acos(tmp))
        t = _m(-a - math.atan2(ca - cb, d + sa - sb) + p / 2)
        out[5, 0], out[5, 1], out[5, 2], found[5] = t, p, _m(_m(b) - a - t + p), True


@njit(**_OPTS)
def _word(s, g, dist, radius, lengths, kinds):
    """`dubins.shortest_word(s, g, radius)` into lengths (3,) and kinds (3,), with `dist` = hypot(g - s): its
    length, or -1.0 when no candidate arrives."""
    d = dist / radius
    if d < 1e-6 and abs(wrap(g[2] - s[2])) < 1e-6:  # `_coincident`: joined straight
        lengths[0], lengths[1], lengths[2] = 0.0, d, 0.0
        kinds[0], kinds[1], kinds[2] = 1, 0, 1
        return d
    phi = math.atan2(g[1] - s[1], g[0] - s[0])
    cand, found = np.empty((6, 3)), np.empty(6, dtype=np.bool_)
    _candidates(d, _m(s[2] - phi), _m(g[2] - phi), cand, found)
    total = np.full(6, np.inf)
    for i in range(6):
        if found[i]:
            total[i] = cand[i, 0] + cand[i, 1] + cand[i, 2]  # Word.length's sum (all lengths >= 0)
    for i in np.argsort(total, kind="mergesort"):  # stable: the first of the shortest first
        if not found[i]:
            break
        if _arrives(s, g, KINDS[i], cand[i], 3, radius):
            lengths[:] = cand[i]
            kinds[:] = KINDS[i]
            return total[i]
    return -1.0


@njit(**_OPTS)
def _rows(s, lengths, kinds, radius, out):
    """`Word.to_path(s, radius)`'s primitives into out; returns how many."""
    x, y, th = s[0], s[1], s[2]
    n = 0
    for j in range(3):
        v = lengths[j]
        if abs(v) < 1e-14:
            continue
        k = 1.0 / radius if kinds[j] == 1 else -1.0 / radius if kinds[j] == 2 else 0.0
        sd = 1.0 if v > 0 else -1.0
        out[n, 0], out[n, 1], out[n, 2], out[n, 3], out[n, 4], out[n, 5] = x, y, th, abs(v) * radius, k, sd
        x, y, th = _line_or_arc_end(x, y, th, abs(v) * radius, k, sd)
        n += 1
    if n == 0:
        out[0, 0], out[0, 1], out[0, 2], out[0, 3], out[0, 4], out[0, 5] = s[0], s[1], s[2], 0.0, 0.0, 1.0
        n = 1
    return n


@njit(**_OPTS)
def dubins_primitives(a, b, dist, radius, symmetric, out):
    """The rows of `motion_path(a, b, radius, "dubins", symmetric)` into out (>= 3 rows), `dist` = hypot(b - a);
    returns how many, or NO_WORD (the caller asks the Python module, which raises)."""
    if a[0] == b[0] and a[1] == b[1] and a[2] == b[2]:
        out[0, 0], out[0, 1], out[0, 2], out[0, 3], out[0, 4], out[0, 5] = a[0], a[1], a[2], 0.0, 0.0, 1.0
        return 1
    lf, kf = np.empty(3), np.empty(3, dtype=np.int64)
    fwd = _word(a, b, dist, radius, lf, kf)
    if fwd < 0:
        return NO_WORD
    if symmetric:
        lb, kb = np.empty(3), np.empty(3, dtype=np.int64)
        back = _word(b, a, dist, radius, lb, kb)
        if back < 0:
            return NO_WORD
        if back < fwd - 1e-12:  # the b -> a curve, driven backwards: each piece from its end, reversed
            rows = np.empty((3, 6))
            n = _rows(b, lb, kb, radius, rows)
            for i in range(n):
                r = rows[n - 1 - i]
                x, y, th = _line_or_arc_end(r[0], r[1], r[2], r[3], r[4], r[5])
                out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4], out[i, 5] = x, y, th, r[3], r[4], -r[5]
            return n
    return _rows(a, lf, kf, radius, out)

