"""The shortest Reeds-Shepp word as primitives, compiled with numba: `reeds_shepp.shortest_path` in one call.

The candidates are `_rs_kernel`'s enumeration; the choice is `reeds_shepp.shortest_word`'s (the first of the
shortest slots if it verifiably arrives, else the shortest that does, ties in slot order), with `_arrives` and
`word_end` as they are written there; the primitives are `Word.to_path`'s (segments shorter than 1e-14 radii
dropped, each starting at the previous one's wrapped end, `Primitive.end`'s chord formula). So the rows are the
numbers of `primitives_array(shortest_path(a, b, radius))`; the tests hold the two to each other. A motion check
of a sampling planner builds its curve here without a Python object (`collision._motion_kernel`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from starplanner.steering import _rs_kernel as _rk

_OPTS = {"cache": True, "error_model": "python"}
_TWO_PI = 2.0 * math.pi
TYPES = np.array([[{"S": 0, "L": 1, "R": 2}[c] for c in t] + [0] * (5 - len(t)) for t in _rk.SLOT_TYPES],
                 dtype=np.int64)  # per slot, its segments' kinds: 0 straight, 1 left, 2 right
TABLE = _rk._TABLE
NO_WORD = -1


@njit(**_OPTS)
def wrap(theta):
    """`geometry.wrap_angle`: the angle in [-pi, pi) (Python's float modulo, as numba computes it)."""
    return (theta + math.pi) % _TWO_PI - math.pi


@njit(**_OPTS)
def _word_end(x, y, th, kinds, lengths, count, radius):
    """`reeds_shepp.word_end`."""
    for j in range(count):
        v = lengths[j]
        if kinds[j] == 0:
            x += v * radius * math.cos(th)
            y += v * radius * math.sin(th)
        elif kinds[j] == 1:
            x += radius * (math.sin(th + v) - math.sin(th))
            y -= radius * (math.cos(th + v) - math.cos(th))
            th += v
        else:
            x -= radius * (math.sin(th - v) - math.sin(th))
            y += radius * (math.cos(th - v) - math.cos(th))
            th -= v
    return x, y, th


@njit(**_OPTS)
def _arrives(a, b, kinds, lengths, count, radius):
    """`reeds_shepp._arrives` for the poses a, b (x, y, theta)."""
    tol = 1e-7 * max(radius, math.hypot(b[0] - a[0], b[1] - a[1]))
    x, y, th = _word_end(a[0], a[1], a[2], kinds, lengths, count, radius)
    return math.hypot(x - b[0], y - b[1]) <= tol and abs(wrap(th - b[2])) <= 1e-7


@njit(**_OPTS)
def _total(lengths, count):
    """A candidate's length in radii: its segments' absolute lengths summed in order (`Word.length`'s sum)."""
    t = 0.0
    for j in range(count):
        t += abs(lengths[j])
    return t


@njit(**_OPTS)
def candidates(a, b, radius):
    """`_rs_kernel._enumerate` for the poses a, b (x, y, theta): b in a's frame, in radii."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    c, s = math.cos(a[2]), math.sin(a[2])
    return _rk._enumerate((c * dx + s * dy) / radius, (-s * dx + c * dy) / radius, wrap(b[2] - a[2]), TABLE)


@njit(**_OPTS)
def rs_length(a, b, radius):
    """The shortest Reeds-Shepp length from a to b in metres: the least candidate's (OMPL's distance, computed by
    other formulas, agrees to rounding). No word is built or verified: a length to rank by."""
    lengths, count, found, _best = candidates(a, b, radius)
    least = math.inf
    for i in range(lengths.shape[0]):
        if found[i]:
            least = min(least, _total(lengths[i], count[i]))
    return least * radius


@njit(**_OPTS)
def _choose(a, b, radius, lengths, count, found, best):
    """The slot `shortest_word` returns, or NO_WORD."""
    if best >= 0 and _arrives(a, b, TYPES[best], lengths[best], count[best], radius):
        return best
    n = lengths.shape[0]
    total = np.full(n, np.inf)
    for i in range(n):
        if found[i]:
            total[i] = _total(lengths[i], count[i])
    order = np.argsort(total, kind="mergesort")  # stable: ties keep the slots' order
    for i in order:
        if not found[i]:
            break
        if _arrives(a, b, TYPES[i], lengths[i], count[i], radius):
            return i
    return NO_WORD


@njit(**_OPTS)
def _line_or_arc_end(x0, y0, th0, length, k, sd):
    """`Primitive.end`: the pose after `length`, heading wrapped."""
    if k != 0.0:
        half = 0.5 * (sd * k * length)
        chord = sd * length * (math.sin(half) / half if half != 0 else 1.0)
        return x0 + chord * math.cos(th0 + half), y0 + chord * math.sin(th0 + half), wrap(th0 + 2.0 * half)
    return x0 + sd * length * math.cos(th0), y0 + sd * length * math.sin(th0), wrap(th0)


@njit(**_OPTS)
def rs_primitives(a, b, radius, out):
    """The rows (x0, y0, theta0, length, curvature, direction) of `reeds_shepp.shortest_path(a, b, radius)` into
    out (>= 5 rows); returns how many, or NO_WORD (no candidate arrives: the caller asks the Python module,
    which raises)."""
    if math.hypot(a[0] - b[0], a[1] - b[1]) == 0 and abs(wrap(a[2] - b[2])) == 0:
        out[0, 0], out[0, 1], out[0, 2], out[0, 3], out[0, 4], out[0, 5] = a[0], a[1], a[2], 0.0, 0.0, 1.0
        return 1
    lengths, count, found, best = candidates(a, b, radius)
    i = _choose(a, b, radius, lengths, count, found, best)
    if i == NO_WORD:
        return NO_WORD
    x, y, th = a[0], a[1], a[2]
    n = 0
    for j in range(count[i]):
        v = lengths[i, j]
        if abs(v) < 1e-14:
            continue
        kind = TYPES[i, j]
        k = 1.0 / radius if kind == 1 else -1.0 / radius if kind == 2 else 0.0
        sd = 1.0 if v > 0 else -1.0
        out[n, 0], out[n, 1], out[n, 2], out[n, 3], out[n, 4], out[n, 5] = x, y, th, abs(v) * radius, k, sd
        x, y, th = _line_or_arc_end(x, y, th, abs(v) * radius, k, sd)
        n += 1
    if n == 0:
        out[0, 0], out[0, 1], out[0, 2], out[0, 3], out[0, 4], out[0, 5] = a[0], a[1], a[2], 0.0, 0.0, 1.0
        n = 1
    return n



@njit(**_OPTS)
def rs_words(starts, b, radius, rows, counts, summary):
    """`rs_primitives` from each of `starts` (m, 3) to `b`: rows[k, :counts[k]] are word k's primitives, and
    summary[k] = (length, cusps, first direction) as `Path.length`, `path.cusps_of` and `first_direction` give
    them (the length summed in driving order, as Python's `sum`).
    Returns the index of a start no word arrives from, or -1."""
    for k in range(starts.shape[0]):
        n = rs_primitives(starts[k], b, radius, rows[k])
        if n == NO_WORD:
            return k
        counts[k] = n
        length, cusps, first, last = 0.0, 0, 0.0, 0.0
        for j in range(n):
            length += rows[k, j, 3]
            if rows[k, j, 3] > 0.0:
                d = rows[k, j, 5]
                if first == 0.0:
                    first = d
                elif d != last:
                    cusps += 1
                last = d
        summary[k, 0], summary[k, 1], summary[k, 2] = length, cusps, first
    return -1


@njit(**_OPTS)
def primitive_ends(rows):
    """`Primitive.end` of each row (x0, y0, theta0, length, curvature, direction): (n, 3), heading wrapped."""
    out = np.empty((rows.shape[0], 3))
    for k in range(rows.shape[0]):
        out[k, 0], out[k, 1], out[k, 2] = _line_or_arc_end(rows[k, 0], rows[k, 1], rows[k, 2], rows[k, 3],
                                                           rows[k, 4], rows[k, 5])
    return out


def _warm() -> None:
    rows, counts, summary = np.empty((1, 5, 6)), np.empty(1, dtype=np.int64), np.empty((1, 3))
    rs_words(np.array([[0.0, 0.0, 0.0]]), np.array([2.0, 1.0, 0.5]), 1.0, rows, counts, summary)
    primitive_ends(rows[0, :counts[0]])


_warm()
