"""Exact local connections for `star-plus`: Reeds-Shepp (or Dubins, forward only) between two poses.

`Steer` pairs OMPL's exact distance (about 2 us a call, used to rank and prune) with this project's own words
(`starplanner.reeds_shepp` / `starplanner.dubins`), built only for the connections that may be swept. The word
is chosen as those modules choose it, shortest verified candidate first, but each candidate's end is
integrated in closed form (a few microseconds) instead of through primitives, and only the winner is turned
into primitives: about 10x faster than `reeds_shepp.shortest_path`, with the same answer (the tests compare
them). The cost used is always the length of the path that is returned.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from starplanner import dubins, reeds_shepp
from starplanner.path import Path, Primitive
from starplanner.reeds_shepp import Word
from starplanner.scene import Pose, wrap_angle


def word_end(start: Pose, types: str, lengths, radius: float) -> tuple[float, float, float]:
    """Where a word (segment types, signed lengths in radii) ends, in closed form (as `Word.to_path(...).end`)."""
    x, y, th = start.x, start.y, start.theta
    for kind, v in zip(types, lengths, strict=True):
        if kind == "S":
            x += v * radius * math.cos(th)
            y += v * radius * math.sin(th)
        elif kind == "L":
            x += radius * (math.sin(th + v) - math.sin(th))
            y -= radius * (math.cos(th + v) - math.cos(th))
            th += v
        else:
            x -= radius * (math.sin(th - v) - math.sin(th))
            y += radius * (math.cos(th - v) - math.cos(th))
            th -= v
    return x, y, th


def word_path(start: Pose, word: Word, radius: float) -> Path:
    """`word.to_path(start, radius)` with each segment's start pose in closed form (`word_end`)."""
    prims, pose = [], start
    for kind, v in zip(word.types, word.lengths, strict=True):
        if abs(v) < 1e-14:
            continue
        k = 1.0 / radius if kind == "L" else -1.0 / radius if kind == "R" else 0.0
        prims.append(Primitive(pose, abs(v) * radius, k, 1 if v > 0 else -1))
        x, y, th = word_end(pose, kind, (v,), radius)
        pose = Pose(x, y, wrap_angle(th))
    return Path(prims or [Primitive(start, 0.0)])


def _relative(a: Pose, b: Pose, radius: float) -> tuple[float, float, float]:
    dx, dy = b.x - a.x, b.y - a.y
    c, s = math.cos(a.theta), math.sin(a.theta)
    return (c * dx + s * dy) / radius, (-s * dx + c * dy) / radius, wrap_angle(b.theta - a.theta)


def _dubins_args(a: Pose, b: Pose, radius: float) -> tuple[float, float, float]:
    dx, dy = b.x - a.x, b.y - a.y
    phi = math.atan2(dy, dx)
    return math.hypot(dx, dy) / radius, (a.theta - phi) % (2 * math.pi), (b.theta - phi) % (2 * math.pi)


def shortest_word(a: Pose, b: Pose, radius: float, reverse: bool) -> Word | None:
    """The shortest candidate word (Reeds-Shepp, or Dubins if not `reverse`) that verifiably reaches b."""
    if reverse:
        cands = reeds_shepp._candidates(*_relative(a, b, radius))  # the module's word families
    else:
        d, al, be = _dubins_args(a, b, radius)
        if d < 1e-6 and abs(wrap_angle(b.theta - a.theta)) < 1e-6:
            return Word("LSL", (0.0, d, 0.0))
        cands = dubins._candidates(d, dubins._m(al), dubins._m(be))
    tol = 1e-7 * max(radius, a.distance(b))
    ranked = sorted(((sum(abs(v) for v in ls), t, tuple(float(v) for v in ls)) for t, ls in cands),
                    key=lambda c: c[0])
    for _, types, lengths in ranked:
        x, y, th = word_end(a, types, lengths, radius)
        if math.hypot(x - b.x, y - b.y) <= tol and abs(wrap_angle(th - b.theta)) <= 1e-7:
            return Word(types, lengths)
    return None


@dataclass
class Steer:
    """Shortest obstacle-free connections with turning radius `radius`; `reverse` False: Dubins."""

    radius: float
    reverse: bool = True
    words_built: int = 0
    _dist: object = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self._dist = reeds_shepp.ompl_distance(self.radius, reverse=self.reverse)

    def length(self, a: Pose, b: Pose) -> float:
        """The exact shortest length (OMPL's state space)."""
        return float(self._dist((a.x, a.y, a.theta), (b.x, b.y, b.theta)))

    def path(self, a: Pose, b: Pose) -> Path:
        """The shortest connection as exact primitives (this project's words, verified to reach b)."""
        self.words_built += 1
        if a.distance(b) == 0 and a.heading_error(b) == 0:
            return Path([Primitive(a, 0.0)])
        w = shortest_word(a, b, self.radius, self.reverse)
        if w is None:  # cannot happen for a correct word set: fall back to the modules' own search
            w = (reeds_shepp if self.reverse else dubins).shortest_word(a, b, self.radius)
        return word_path(a, w, self.radius)


def cusps_between(prims) -> int:
    """Changes of driving direction inside a list of primitives (zero-length ones carry none)."""
    dirs = [p.direction for p in prims if p.length > 0]
    return sum(1 for x, y in zip(dirs, dirs[1:], strict=False) if x != y)


def first_direction(prims) -> int:
    return next((p.direction for p in prims if p.length > 0), 0)


def last_direction(prims) -> int:
    return next((p.direction for p in reversed(prims) if p.length > 0), 0)
