"""Dubins shortest paths (forward only; Dubins 1957) as exact primitives.

The six words LSL, RSR, LSR, RSL, RLR, LRL in the usual normalised form (distance d = |goal - start| / R,
alpha and beta the headings against the line joining the points). As in `reeds_shepp`, each candidate is
integrated and kept only if it reaches the goal; the tests compare lengths with OMPL's DubinsStateSpace.
"""

from __future__ import annotations

import math

from starplanner.geometry import Pose, wrap_angle
from starplanner.steering.reeds_shepp import Word, shortest_verified, verified

_TWO_PI = 2 * math.pi


def _m(x: float) -> float:
    """Angle in [0, 2 pi); values within 1e-7 below a full turn are 0, not 2 pi (a spurious loop), the
    tolerance OMPL's Dubins space uses too, so both pick the same word."""
    v = x % _TWO_PI
    return 0.0 if v > _TWO_PI - 1e-7 else v


def _candidates(d: float, a: float, b: float):
    sa, sb, ca, cb = math.sin(a), math.sin(b), math.cos(a), math.cos(b)
    cab = math.cos(a - b)
    p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb)
    if p2 >= 0:
        tmp = math.atan2(cb - ca, d + sa - sb)
        yield "LSL", (_m(-a + tmp), math.sqrt(p2), _m(b - tmp))
    p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa)
    if p2 >= 0:
        tmp = math.atan2(ca - cb, d - sa + sb)
        yield "RSR", (_m(a - tmp), math.sqrt(p2), _m(-b + tmp))
    p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb)
    if p2 >= 0:
        p = math.sqrt(p2)
        tmp = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        yield "LSR", (_m(-a + tmp), p, _m(-_m(b) + tmp))
    p2 = -2 + d * d + 2 * cab - 2 * d * (sa + sb)
    if p2 >= 0:
        p = math.sqrt(p2)
        tmp = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        yield "RSL", (_m(a - tmp), p, _m(b - tmp))
    tmp = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8
    if abs(tmp) <= 1:
        p = _m(_TWO_PI - math.acos(tmp))
        t = _m(a - math.atan2(ca - cb, d - sa + sb) + p / 2)
        yield "RLR", (t, p, _m(a - b - t + p))
    tmp = (6 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8
    if abs(tmp) <= 1:
        p = _m(_TWO_PI - math.acos(tmp))
        t = _m(-a - math.atan2(ca - cb, d + sa - sb) + p / 2)
        yield "LRL", (t, p, _m(_m(b) - a - t + p))


def _normalised(start: Pose, goal: Pose, radius: float) -> tuple[float, float, float]:
    dx, dy = goal.x - start.x, goal.y - start.y
    phi = math.atan2(dy, dx)
    return math.hypot(dx, dy) / radius, _m(start.theta - phi), _m(goal.theta - phi)


def _coincident(d: float, start: Pose, goal: Pose) -> bool:
    return d < 1e-6 and abs(wrap_angle(goal.theta - start.theta)) < 1e-6


def words(start: Pose, goal: Pose, radius: float) -> list[Word]:
    """Every Dubins word from start to goal that verifiably reaches it, shortest first."""
    d, a, b = _normalised(start, goal, radius)
    if _coincident(d, start, goal):
        return [Word("LSL", (0.0, d, 0.0))]  # as OMPL: states equal up to rounding are joined straight
    return verified(_candidates(d, a, b), start, goal, radius)


def shortest_word(start: Pose, goal: Pose, radius: float) -> Word:
    """The shortest Dubins word that verifiably reaches the goal (only the shortest candidates integrated)."""
    d, a, b = _normalised(start, goal, radius)
    if _coincident(d, start, goal):
        return Word("LSL", (0.0, d, 0.0))
    w = shortest_verified(_candidates(d, a, b), start, goal, radius)
    if w is None:
        raise RuntimeError(f"no Dubins word reaches {goal} from {start}")
    return w


def distance(start: Pose, goal: Pose, radius: float) -> float:
    if start.distance(goal) == 0 and abs(wrap_angle(goal.theta - start.theta)) == 0:
        return 0.0
    return shortest_word(start, goal, radius).length * radius
