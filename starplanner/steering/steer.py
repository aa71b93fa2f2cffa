"""The one steering function every planner uses: the exact shortest obstacle-free connection between two poses.

- `shortest_path(a, b, radius, reverse)`: the Reeds-Shepp path (a car that can reverse) or the Dubins path
  (forward only), as exact primitives (`starplanner.steering.reeds_shepp`, `starplanner.steering.dubins`);
- `motion_path(a, b, radius, space, symmetric)`: the curve OMPL's state space interpolates between two states,
  on a Reeds-Shepp space or a (symmetric) Dubins space;
- `Steer`: `shortest_path` with OMPL's exact distance beside it, to rank many candidate connections cheaply
  (about 2 us a distance) and build only those that may be swept.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from starplanner import _jit
from starplanner.geometry import Pose
from starplanner.path import Path, Primitive
from starplanner.steering import dubins, reeds_shepp

SPACES = ("rs", "dubins")

_wk = _jit.load("starplanner.steering._word_kernel")


def shortest_path(a: Pose, b: Pose, radius: float, reverse: bool = True) -> Path:
    """The shortest path from `a` to `b` with turning radius `radius`: Reeds-Shepp, or Dubins if not `reverse`.

    Parameters
    ----------
    a, b : Pose
        Start and end poses (radians).
    radius : float
        The minimum turning radius R.
    reverse : bool
        Whether the vehicle may drive in reverse (Reeds-Shepp) or only forward (Dubins).

    Returns
    -------
    Path
        Exact line and arc primitives from `a` to `b` (one zero-length primitive where a == b).

    Examples
    --------
    >>> from starplanner.geometry import Pose
    >>> p = shortest_path(Pose(0, 0, 0), Pose(4, 0, 0), 1.0)
    >>> p.length, p.cusps
    (4.0, 0)
    """
    if a.distance(b) == 0 and a.heading_error(b) == 0:
        return Path([Primitive(a, 0.0)])
    word = (reeds_shepp if reverse else dubins).shortest_word(a, b, radius)
    return word.to_path(a, radius)


def rs_word_rows(starts, goal: Pose, radius: float):
    """`shortest_path(a, goal, radius)` (Reeds-Shepp) from each pose a of `starts` as rows, all built in one
    compiled call (`_word_kernel.rs_words`, bit for bit the same primitives), none made a Primitive.

    Parameters
    ----------
    starts : sequence of Pose
    goal : Pose
    radius : float

    Returns
    -------
    tuple or None
        (rows (m, 5, 6), counts (m,), summary (m, 3)): word k is rows[k, :counts[k]] (`collision.rows`' form) and
        summary[k] its length, cusps and first direction. None where numba is off or a word does not arrive (the
        Python steering then says why). The poses are read as floats whatever they hold: an integer pose (a scene
        file's) would be a second compiled signature, compiled inside a plan.

    Examples
    --------
    >>> rows, counts, summary = rs_word_rows([Pose(0, 0, 0)], Pose(4, 0, 0), 1.0)
    >>> counts.tolist(), summary.tolist()
    ([1], [[4.0, 0.0, 1.0]])
    """
    if _wk is None:
        return None
    m = len(starts)
    rows, counts, summary = np.empty((m, 5, 6)), np.empty(m, dtype=np.int64), np.empty((m, 3))
    a = np.array([[p.x, p.y, p.theta] for p in starts], dtype=float).reshape(m, 3)
    if _wk.rs_words(a, np.array([goal.x, goal.y, goal.theta], dtype=float), float(radius), rows, counts,
                    summary) >= 0:
        return None
    return rows, counts, summary


def motion_path(a: Pose, b: Pose, radius: float, space: str = "rs", symmetric: bool = False) -> Path:
    """The curve OMPL interpolates from `a` to `b` on a Reeds-Shepp (`rs`) or Dubins space, as primitives.

    On the symmetric Dubins space OMPL takes the cheaper of a -> b and b -> a, the latter driven backwards."""
    if space == "rs":
        return reeds_shepp.shortest_path(a, b, radius)
    if space != "dubins":
        raise ValueError(f"space must be one of {SPACES}, got {space!r}")
    if a == b:
        return Path([Primitive(a, 0.0)])
    fwd = dubins.shortest_word(a, b, radius)
    if symmetric:
        back = dubins.shortest_word(b, a, radius)
        if back.length < fwd.length - 1e-12:  # OMPL takes the b -> a curve, driven backwards
            return Path([p.reversed() for p in reversed(back.to_path(b, radius).primitives)])
    return fwd.to_path(a, radius)


@dataclass
class Steer:
    """Shortest obstacle-free connections with turning radius `radius`; `reverse` False: Dubins.

    `length` is OMPL's exact distance (to rank and prune); `path` builds this project's word, verified to reach
    the end (`shortest_path`). The cost used is always the length of the path that is returned."""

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
        return shortest_path(a, b, self.radius, self.reverse)
