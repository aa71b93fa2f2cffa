"""Paths as sequences of exact primitives: straight lines and circular arcs.

A primitive starts at a pose, runs for `length` (>= 0, distance travelled) with signed steering
`curvature` (+ turns left when driving forward, 0 for a line) in `direction` +1 (forward) or -1 (reverse).
Along it, with t in [0, length] and s = direction:

    theta(t) = theta0 + s * curvature * t
    x(t), y(t) move with velocity s * (cos theta, sin theta)

so an arc's centre is at start + (1/curvature) * (-sin theta0, cos theta0), whichever the direction.

Every curvature is an arc, however small: a primitive is a line only when its curvature is exactly 0. Poses
are computed with the chord form of the formula above, with phi = s * curvature * t,

    x(t) = x0 + s t sinc(phi / 2) cos(theta0 + phi / 2),   y(t) = y0 + s t sinc(phi / 2) sin(theta0 + phi / 2)

which never divides by the curvature: it is exact for curvature 0 (the line) and keeps full precision for the
smallest ones, where (sin(theta0 + phi) - sin(theta0)) / curvature cancels (an arc of curvature 1e-12 1/m
and 1e7 m ends 50 m to the side of its tangent line; no rounding to a line may lose that).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from starplanner.geometry import Pose, wrap_angle

MAX_SAMPLES = 10_000_000  # poses `Path.sample` returns at most (320 MB)


@dataclass(frozen=True)
class Primitive:
    """One exact piece of a path: a line (curvature 0) or an arc."""

    start: Pose
    length: float
    curvature: float = 0.0
    direction: int = 1

    def __post_init__(self) -> None:
        if not (self.length >= 0 and math.isfinite(self.length)):
            raise ValueError(f"primitive length must be finite and >= 0, got {self.length}")
        if self.direction not in (1, -1):
            raise ValueError(f"direction must be +1 or -1, got {self.direction}")
        if not math.isfinite(self.curvature):
            raise ValueError("curvature must be finite")

    @property
    def is_arc(self) -> bool:
        """Whether the primitive turns at all (curvature not exactly 0): no curvature is rounded to a line."""
        return self.curvature != 0.0

    @property
    def heading_change(self) -> float:
        """Signed change of heading over the primitive."""
        return self.direction * self.curvature * self.length

    @property
    def centre(self) -> tuple[float, float]:
        if not self.is_arc:
            raise ValueError("a line has no centre")
        r = 1.0 / self.curvature
        return (self.start.x - r * math.sin(self.start.theta), self.start.y + r * math.cos(self.start.theta))

    def _pose(self, t, sin, cos):
        """x, y, theta at distance t: the chord formula of the module's docstring, for a float t with math's
        sin and cos or an array with numpy's (the same operations, so the same numbers)."""
        x0, y0, th0, s = self.start.x, self.start.y, self.start.theta, self.direction
        if self.is_arc:
            half = 0.5 * (s * self.curvature * t)
            mid = th0 + half
            chord = s * t * _sinc(half, sin)
            return x0 + chord * cos(mid), y0 + chord * sin(mid), th0 + 2.0 * half
        return x0 + s * t * math.cos(th0), y0 + s * t * math.sin(th0), th0

    def pose_at(self, t: np.ndarray | float) -> np.ndarray:
        """Poses (x, y, theta) at distances t along the primitive; theta is not wrapped (continuous)."""
        t = np.asarray(t, dtype=float)
        x, y, th = self._pose(t, np.sin, np.cos)
        return np.stack([x, y, th if self.is_arc else np.full_like(t, th)], axis=-1)

    @property
    def end(self) -> Pose:
        """The pose at the end, heading wrapped: `pose_at(length)` in plain floats (no numpy call overhead)."""
        x, y, th = self._pose(self.length, math.sin, math.cos)
        return Pose(float(x), float(y), wrap_angle(float(th)))

    def reversed(self) -> Primitive:
        """The same trace driven backwards in time: from this end to this start."""
        return Primitive(self.end, self.length, self.curvature, -self.direction)


def _sinc(u, sin):
    """sin(u) / u (1 at 0), for a float with math's sin or an array with numpy's: exact to the last bits for the
    smallest u, where sin(u) is u."""
    if isinstance(u, np.ndarray):
        nz = u != 0
        return np.where(nz, sin(u) / np.where(nz, u, 1.0), 1.0)
    return sin(u) / u if u != 0 else 1.0


def line(start: Pose, length: float, direction: int = 1) -> Primitive:
    return Primitive(start, float(length), 0.0, direction)


def arc(start: Pose, length: float, curvature: float, direction: int = 1) -> Primitive:
    return Primitive(start, float(length), float(curvature), direction)


@dataclass(frozen=True)
class Path:
    """A sequence of primitives, each starting where the previous one ends."""

    primitives: tuple[Primitive, ...]

    def __init__(self, primitives: Iterable[Primitive]):
        object.__setattr__(self, "primitives", tuple(p for p in primitives))

    def __len__(self) -> int:
        return len(self.primitives)

    def __bool__(self) -> bool:
        return bool(self.primitives)

    def __add__(self, other: Path) -> Path:
        return Path(self.primitives + other.primitives)

    @property
    def length(self) -> float:
        return float(sum(p.length for p in self.primitives))

    @property
    def start(self) -> Pose:
        return self.primitives[0].start

    @property
    def end(self) -> Pose:
        return self.primitives[-1].end

    def moving(self) -> list[Primitive]:
        """The primitives that actually move (zero-length ones carry no direction)."""
        return [p for p in self.primitives if p.length > 0]

    @property
    def cusps(self) -> int:
        """Number of changes of driving direction."""
        return cusps_of(self.primitives)

    @property
    def max_curvature(self) -> float:
        moving = self.moving()
        return max((abs(p.curvature) for p in moving), default=0.0)

    @property
    def total_turning(self) -> float:
        """Integral of |heading rate| over the path (radians)."""
        return float(sum(abs(p.heading_change) for p in self.primitives))

    def junction_errors(self) -> list[tuple[int, float, float]]:
        """For each junction i (end of primitive i, start of i+1): (i, position gap, heading gap)."""
        out = []
        for i, (a, b) in enumerate(zip(self.primitives, self.primitives[1:], strict=False)):
            e = a.end
            out.append((i, e.distance(b.start), e.heading_error(b.start)))
        return out

    def sample(self, step: float, max_turn: float = math.inf) -> np.ndarray:
        """Poses (x, y, theta, direction) at most `step` apart along the path, including every primitive's
        start and end; on an arc of curvature k at most min(step, max_turn / |k|) apart, so that a consumer
        following them sees the curve even with a coarse `step`. At a cusp the pose appears twice, once with
        each direction, so it is never lost."""
        if not step > 0:
            raise ValueError("step must be > 0")
        steps = [step if p.curvature == 0 else min(step, max_turn / abs(p.curvature)) for p in self.primitives]
        n_total = sum(p.length / s + 2.0 for p, s in zip(self.primitives, steps, strict=True))  # a float
        if n_total > MAX_SAMPLES:
            raise ValueError(f"sampling every {step:g} m needs {n_total:.3g} poses (> {MAX_SAMPLES:,}): "
                             f"use a larger step")
        rows: list[np.ndarray] = []
        last_dir = None
        for p, s in zip(self.primitives, steps, strict=True):
            n = max(1, math.ceil(p.length / s))
            t = np.linspace(0.0, p.length, n + 1)
            if last_dir == p.direction:
                t = t[1:]  # same pose as the previous primitive's end
            poses = p.pose_at(t)
            rows.append(np.column_stack([poses, np.full(len(t), p.direction)]))
            last_dir = p.direction
        if not rows:
            return np.zeros((0, 4))
        out = np.vstack(rows)
        out[:, 2] = (out[:, 2] + math.pi) % (2 * math.pi) - math.pi
        return out

    def to_dict(self) -> list[dict]:
        return [
            {"x": p.start.x, "y": p.start.y, "theta": p.start.theta, "length": p.length,
             "curvature": p.curvature, "direction": p.direction}
            for p in self.primitives
        ]

    @classmethod
    def from_dict(cls, rows: Sequence[dict]) -> Path:
        return cls(
            Primitive(Pose(r["x"], r["y"], r["theta"]), r["length"], r["curvature"], int(r["direction"]))
            for r in rows
        )

    @classmethod
    def from_poses(cls, poses: np.ndarray | Sequence[Sequence[float]]) -> Path:
        """A path through a dense list of poses (x, y, theta[, direction]), as sampling planners return.

        Between consecutive poses the piece is the arc (or line) that leaves the first pose tangentially and
        passes through the second point, so positions are exact and the first heading of each piece is the
        given one. Driving direction is taken from the fourth column if present, else inferred from motion
        against heading. Where the given headings are not those of such arcs the path shows heading jumps at
        the junctions, which the validator reports: a dense path is only as good as its samples.
        """
        a = np.asarray(poses, dtype=float)
        if a.ndim != 2 or a.shape[1] not in (3, 4) or len(a) < 1:
            raise ValueError("poses must be an (N, 3) or (N, 4) array")
        prims = []
        for i in range(len(a) - 1):
            x0, y0, th0 = a[i, :3]
            dx, dy = a[i + 1, 0] - x0, a[i + 1, 1] - y0
            chord = math.hypot(dx, dy)
            if chord == 0:
                continue
            if a.shape[1] == 4:
                s = 1 if a[i + 1, 3] >= 0 else -1
            else:
                s = 1 if dx * math.cos(th0) + dy * math.sin(th0) >= 0 else -1
            # Angle of the chord against the direction of motion s*heading.
            mx, my = s * math.cos(th0), s * math.sin(th0)
            lateral = mx * dy - my * dx
            along = mx * dx + my * dy
            half = math.atan2(lateral, along)  # half the change of the motion direction
            if half == 0.0:
                prims.append(line(Pose(x0, y0, th0), chord, s))
                continue
            turn = 2.0 * half
            length = chord / _sinc(half, math.sin)  # the arc through the point, however slight
            # motion direction rotates by `turn`; heading rotates the same way: turn = s*k*length
            prims.append(arc(Pose(x0, y0, th0), length, turn / (s * length), s))
        if not prims:
            x, y, th = a[0, :3]
            prims.append(line(Pose(x, y, th), 0.0))
        return cls(prims)


def cusps_of(prims: Sequence[Primitive]) -> int:
    """Changes of driving direction along a sequence of primitives (zero-length ones carry none)."""
    dirs = [p.direction for p in prims if p.length > 0]
    return sum(1 for a, b in zip(dirs, dirs[1:], strict=False) if a != b)


def first_direction(prims: Sequence[Primitive]) -> int:
    """The driving direction of the first primitive that moves (0 if none does)."""
    return next((p.direction for p in prims if p.length > 0), 0)


def last_direction(prims: Sequence[Primitive]) -> int:
    """The driving direction of the last primitive that moves (0 if none does)."""
    return next((p.direction for p in reversed(prims) if p.length > 0), 0)


def transform_for_goal(path: Path) -> Path:
    """Turn a maneuver planned *from* the goal with reversed heading into the one that *ends* at the goal.

    Time reversal flips each primitive's direction; flipping the heading by pi flips direction and curvature
    back. Together: order reversed, same trace, same direction, opposite curvature, heading + pi.
    Used for the goal, which the paper treats as the start problem run backwards (section 3.3).
    """
    out = []
    for p in reversed(path.primitives):
        e = p.end
        out.append(Primitive(Pose(e.x, e.y, wrap_angle(e.theta + math.pi)), p.length, -p.curvature, p.direction))
    return Path(out)


def flipped(p: Primitive) -> Primitive:
    """The same trace driven with the body turned round: heading + pi, direction and curvature negated.

    Velocity s (cos theta, sin theta) and heading rate s k are both unchanged, so the tracking point moves
    exactly as before; a forward leg becomes the same leg driven in reverse, and vice versa."""
    s = p.start
    return Primitive(Pose(s.x, s.y, wrap_angle(s.theta + math.pi)), p.length, -p.curvature, -p.direction)


def flipped_path(path: Path) -> Path:
    return Path(flipped(p) for p in path.primitives)


def flipped_pose(pose: Pose) -> Pose:
    return Pose(pose.x, pose.y, wrap_angle(pose.theta + math.pi))
