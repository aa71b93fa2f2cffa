"""Exact local connections for `star-plus`: Reeds-Shepp (or Dubins, forward only) between two poses.

`Steer` pairs OMPL's exact distance (about 2 us a call, used to rank and prune) with this project's own words
(`starplanner.reeds_shepp` / `starplanner.dubins`, the shortest verified candidate, about 20 us with the compiled
search), built only for the connections that may be swept. The cost used is always the length of the path that
is returned.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from starplanner import dubins, reeds_shepp
from starplanner.path import Path, Primitive
from starplanner.scene import Pose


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
        return (reeds_shepp if self.reverse else dubins).shortest_word(a, b, self.radius).to_path(a, self.radius)


def cusps_between(prims) -> int:
    """Changes of driving direction inside a list of primitives (zero-length ones carry none)."""
    dirs = [p.direction for p in prims if p.length > 0]
    return sum(1 for x, y in zip(dirs, dirs[1:], strict=False) if x != y)


def first_direction(prims) -> int:
    return next((p.direction for p in prims if p.length > 0), 0)


def last_direction(prims) -> int:
    return next((p.direction for p in reversed(prims) if p.length > 0), 0)
