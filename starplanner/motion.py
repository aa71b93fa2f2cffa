"""Whole motions between two states, checked in one compiled call: what a sampling planner asks of a collision
checker, answered exactly as the shared validator would answer it.

A motion from `a` to `b` is the curve OMPL's state space interpolates between them: the shortest
Reeds-Shepp path, or the shortest Dubins path (on the symmetric Dubins space the cheaper of a -> b and
b -> a, the latter driven backwards). `steering.motion_path` builds that curve as exact primitives; `MotionCheck`
sweeps it with the validator's sweep (`CollisionChecker.collides` / `first_collision`). A path made of motions
this check accepts is therefore accepted by the validator (the hulls of a concatenation are the hulls of its
pieces), with no footprint margin and no sampling resolution to choose. The word, its primitives and the sweep
are one compiled call (`collision._motion_kernel`, the same numbers as `motion_path` and the sweep); with
STARPLANNER_NO_JIT=1 (or a world the compiled core refuses) the Python steering and the shapely reference answer.

A single check is bounded: a motion whose sweep would need more than `max_hulls` hulls (a car thousands of
times smaller than its turning radius, where the sweep tolerance, a thousandth of the car, asks for about
2 pi / sqrt(2 tol / R) hulls a turn) is refused, i.e. treated as colliding, and counted; after the
termination condition `stop` every motion is refused at once, so a planner's loop sees it promptly.

`ompl_validator_class()` is the `ompl.base.MotionValidator` around a `MotionCheck` that the OMPL baselines give
their space information.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass

from starplanner import _jit
from starplanner.collision import CollisionChecker, body_reach
from starplanner.path import Path
from starplanner.planner import NEVER, Termination
from starplanner.scene import Pose, wrap_angle
from starplanner.steering import SPACES, motion_path

MAX_HULLS = 10_000  # per motion (about 0.1 s of sweeping); a normal car needs about 120 a full turn, a car
# 100 times smaller than its turning radius about 6,000 for the longest Reeds-Shepp curve (3 pi of turning)
_mk = _jit.load("starplanner.collision._motion_kernel")


@dataclass
class MotionStats:
    """Counters of one `MotionCheck`: motions checked, their verdicts and the time spent on them."""

    motions: int = 0
    invalid: int = 0
    refused: int = 0  # too many hulls, or past the deadline: treated as colliding without a sweep
    seconds: float = 0.0

    def as_dict(self) -> dict:
        return {"motions": self.motions, "invalid_motions": self.invalid, "refused_motions": self.refused,
                "motion_check_s": self.seconds}


class MotionCheck:
    """Checks motions between poses with the shared sweep (one compiled call per motion)."""

    def __init__(self, checker: CollisionChecker, radius: float, space: str = "rs", symmetric: bool = False,
                 max_hulls: int = MAX_HULLS, stop: Termination = NEVER):
        if space not in SPACES:
            raise ValueError(f"space must be one of {SPACES}, got {space!r}")
        if not max_hulls >= 1:
            raise ValueError("max_hulls must be >= 1")
        self.checker, self.radius, self.space, self.symmetric = checker, float(radius), space, bool(symmetric)
        self.max_hulls, self.stop = int(max_hulls), stop
        self.stats = MotionStats()
        # the farthest body point from an arc's centre; hulls per radian of turning as the sweep samples it
        r_far = self.radius + body_reach(checker.vehicle)
        # 2 acos(1 - tol / r_far), as the sweep counts it (`sweep._sweep_count`), without 1 - x's cancellation
        dphi = 4.0 * math.asin(min(1.0, math.sqrt(0.5 * checker.sweep_tolerance / r_far)))
        self._hulls_per_radian = 1.0 / dphi if dphi > 0 else math.inf
        core = checker.prepare().core if hasattr(checker, "prepare") else None  # built now, outside any timed check
        self._compiled = _mk is not None and core is not None
        self._world = (core.wf, core.wi) if self._compiled else None

    def path(self, a: Pose, b: Pose) -> Path:
        return motion_path(a, b, self.radius, self.space, self.symmetric)

    def hulls(self, path: Path) -> float:
        """How many hulls the sweep of `path` needs (lines one each, arcs by their turning): an estimate
        made before any is built, to bound a check."""
        n = 0.0
        for p in path.primitives:
            n += math.ceil(abs(p.heading_change) * self._hulls_per_radian) if p.is_arc else 1
        return n

    def _refuse(self) -> None:
        self.stats.refused += 1
        self.stats.invalid += 1

    def _kernel(self, a, b, any_hit: bool):
        """The compiled check of a -> b (x, y, theta each): `_motion_kernel`'s tuple, or None when the Python path
        must answer (no compiled core, or no word: Python's steering raises)."""
        if not self._compiled:
            return None
        ax, ay, at, bx, by, bt = (float(v) for v in (*a, *b))
        dist = 0.0 if self.space == "rs" else math.hypot(bx - ax, by - ay)
        r = _mk.motion(self.space == "rs", ax, ay, at, bx, by, bt, dist, self.radius, self.symmetric,
                       self._hulls_per_radian, float(self.max_hulls), any_hit, *self._world)
        return None if r[0] == _mk.NO_CURVE else r

    def _admitted(self, a: Pose, b: Pose) -> Path | None:
        """Build the motion's curve, or None when it is refused unchecked (treated as colliding): a sweep
        needing more than `max_hulls` hulls."""
        path = self.path(a, b)
        if self.hulls(path) > self.max_hulls:
            self._refuse()
            return None
        return path

    def first_invalid(self, a: Pose, b: Pose) -> tuple[bool, float, Pose | None]:
        """(valid, fraction, last valid pose): for an invalid motion, the fraction of its length that is free
        and a valid pose there (None when not even the start is free); (True, 1.0, b) for a free one."""
        t0 = time.perf_counter()
        try:
            self.stats.motions += 1
            if self.stop():
                self._refuse()
                return False, 0.0, None
            r = self._kernel((a.x, a.y, a.theta), (b.x, b.y, b.theta), False)
            if r is not None:
                status, s, x, y, th, _what, length = r
                if status == _mk.REFUSED:
                    self._refuse()
                    return False, 0.0, None
                hit = None if status == 0 else (s, Pose(float(x), float(y), float(th)), length) \
                    if status == 1 else (0.0, a, length)
            else:
                path = self._admitted(a, b)
                if path is None:
                    return False, 0.0, None
                found = self.checker.first_collision(path)
                hit = None if found is None else (found.s, found.pose, path.length)
            if hit is None:
                return True, 1.0, b
            self.stats.invalid += 1
            s, pose, length = hit
            frac = s / length if length > 0 else 0.0
            last = pose if self.checker.pose_valid(pose) else None
            if last is None and self.checker.pose_valid(a):
                frac, last = 0.0, a
            return False, frac, last
        finally:
            self.stats.seconds += time.perf_counter() - t0

    def check(self, a: Pose, b: Pose) -> bool:
        """Whether the body's sweep along the motion from a to b is free (the validator's verdict)."""
        return self.check_xyt(a.x, a.y, a.theta, b.x, b.y, b.theta)

    def check_xyt(self, ax: float, ay: float, at: float, bx: float, by: float, bt: float) -> bool:
        """`check` of the motion from (ax, ay, at) to (bx, by, bt): one compiled call."""
        t0 = time.perf_counter()
        try:
            self.stats.motions += 1
            if self.stop():
                self._refuse()
                return False
            r = self._kernel((ax, ay, at), (bx, by, bt), True)
            if r is not None:
                if r[0] == _mk.REFUSED:
                    self._refuse()
                    return False
                ok = r[0] == 0
            else:
                path = self._admitted(Pose(ax, ay, at), Pose(bx, by, bt))
                if path is None:
                    return False
                ok = not self.checker.collides(path)
            self.stats.invalid += not ok
            return ok
        finally:
            self.stats.seconds += time.perf_counter() - t0


@functools.cache
def ompl_validator_class():
    """`ompl.base.MotionValidator` subclass around a `MotionCheck` (built on first use: OMPL is optional).

    OMPL 2.0's nanobind trampoline forwards only `checkMotion(s1, s2)` to Python: its C++
    `checkMotion(s1, s2, lastValid)`, which KPIECE, LBKPIECE and RRT-Connect-style planners call, calls the
    two-argument one and leaves `lastValid` as the caller set it (the planners then discard the valid prefix:
    slower, never wrong). Newer bindings look up `checkMotionWithLastValid(s1, s2, state) -> (valid,
    fraction)` and write the state through the reference; both are provided, so a later wheel uses them."""
    from ompl import base as ob

    class SweptMotionValidator(ob.MotionValidator):
        def __init__(self, si, motions: MotionCheck):
            super().__init__(si)
            self.motions = motions
            self.si = si  # keep the space information alive as long as the validator: a cycle through C++
            # (si holds the validator), broken by clearing __dict__ once the run is over
            # (`starplanner_baselines.ompl_budget.release`)

        @staticmethod
        def _pose(s) -> Pose:
            return Pose(s.getX(), s.getY(), s.getYaw())

        def checkMotion(self, s1, s2, lastValid=None):  # noqa: N802 (OMPL's name)
            if lastValid is None:
                return self.motions.check_xyt(s1.getX(), s1.getY(), s1.getYaw(), s2.getX(), s2.getY(), s2.getYaw())
            ok, frac = self.checkMotionWithLastValid(s1, s2, lastValid[0] if lastValid else None)
            if isinstance(lastValid, list):
                lastValid[1:] = [frac]
            return ok

        def checkMotionWithLastValid(self, s1, s2, state):  # noqa: N802
            ok, frac, last = self.motions.first_invalid(self._pose(s1), self._pose(s2))
            if not ok and state is not None:
                # the pose where the sweep first touches, checked free by `first_invalid` (else the start)
                p = last or self._pose(s1)
                state.setX(p.x)
                state.setY(p.y)
                state.setYaw(wrap_angle(p.theta))
            return ok, frac

    return SweptMotionValidator
