"""The plain values everything else builds on: angles, poses, the vehicle, polygons.

Nothing here imports another starplanner module, so every layer above (paths, collision, the world, scenes)
can use these without importing in a circle. Angles are radians.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Polygon


class SceneError(ValueError):
    """Any problem with a scene or its file. The message names the problem and where it is."""


def wrap_angle(theta: float) -> float:
    """Angle in [-pi, pi)."""
    return (theta + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class Pose:
    """A planar pose of the tracking point; `theta` in radians."""

    x: float
    y: float
    theta: float

    @property
    def xy(self) -> np.ndarray:
        return np.array([self.x, self.y])

    def distance(self, other: Pose) -> float:
        return math.hypot(self.x - other.x, self.y - other.y)

    def heading_error(self, other: Pose) -> float:
        """Absolute smallest angle between the two headings."""
        return abs(wrap_angle(self.theta - other.theta))


@dataclass(frozen=True)
class Vehicle:
    """A car-like vehicle: a `length x width` rectangle, minimum turning radius `turning_radius` (the paper's R),
    whether it may reverse (Reeds-Shepp car) or not (Dubins), and where its tracking point sits.

    Poses are poses of the tracking point, the point whose path has curvature at most 1/R. `rear_overhang` is its
    distance from the body's rear face along the heading: the body reaches `rear` behind it and `front` =
    length - rear_overhang ahead, width / 2 to each side. None (the default) is the paper's model, the tracking
    point at the body's centre (rear_overhang = length / 2, which is stored as None, so both spell one vehicle);
    a real car's rear-axle midpoint has rear_overhang = its rear overhang (0.93 m for a 4.7 m car).

    Examples
    --------
    >>> v = Vehicle(4.7, 1.9, 3.0, rear_overhang=0.93)
    >>> round(v.front, 2), v.rear, round(v.circumradius, 3), v.centred
    (3.77, 0.93, 3.888, False)
    >>> Vehicle(1.0, 0.6, 1.0, rear_overhang=0.5) == Vehicle(1.0, 0.6, 1.0)
    True
    """

    length: float
    width: float
    turning_radius: float
    can_reverse: bool = True
    rear_overhang: float | None = None

    def __post_init__(self) -> None:
        for name in ("length", "width", "turning_radius"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
                raise SceneError(f"vehicle.{name} must be a finite number, got {value!r}")
            if value <= 0:
                raise SceneError(f"vehicle.{name} must be > 0, got {value!r}")
        if not isinstance(self.can_reverse, bool):
            raise SceneError("vehicle.can_reverse must be true or false")
        r = self.rear_overhang
        if r is not None:
            if not isinstance(r, (int, float)) or isinstance(r, bool) or not math.isfinite(r) or \
                    not 0 <= r <= self.length:
                raise SceneError(f"vehicle.rear_overhang must be a number of metres in [0, length = "
                                 f"{self.length:g}], got {r!r}")
            object.__setattr__(self, "rear_overhang", None if r == 0.5 * self.length else float(r))

    @property
    def centred(self) -> bool:
        """Whether the tracking point is the body's centre (the paper's model)."""
        return self.rear_overhang is None

    @property
    def rear(self) -> float:
        """How far the body reaches behind the tracking point."""
        return 0.5 * self.length if self.rear_overhang is None else self.rear_overhang

    @property
    def front(self) -> float:
        """How far the body reaches ahead of the tracking point."""
        return 0.5 * self.length if self.rear_overhang is None else self.length - self.rear_overhang

    @property
    def circumradius(self) -> float:
        """Eq. 1: d = sqrt(L^2 + W^2) / 2, the radius of the circle about the tracking point holding the body; for a
        body off its tracking point (beyond the paper) the distance to its farthest corner, hypot(max(front,
        rear), W / 2), so that every rule built on eq. 1's disc still holds the whole body."""
        if self.rear_overhang is None:
            return 0.5 * math.hypot(self.length, self.width)
        return math.hypot(max(self.front, self.rear), 0.5 * self.width)

    @property
    def inner_radius(self) -> float:
        """Radius of the largest circle about the tracking point inside the body: min(front, rear, W / 2)."""
        if self.rear_overhang is None:
            return 0.5 * min(self.length, self.width)
        return min(self.front, self.rear, 0.5 * self.width)

    @property
    def max_curvature(self) -> float:
        return 1.0 / self.turning_radius


def finite_numbers(values: Any, where: str, count: int | None = None) -> list[float]:
    if isinstance(values, (str, bytes, dict)) or not isinstance(values, Iterable):
        raise SceneError(f"{where}: expected a list of numbers, got {type(values).__name__}")
    values = list(values)
    if count is not None and len(values) != count:
        raise SceneError(f"{where}: expected {count} numbers, got {len(values)}")
    out = []
    for i, v in enumerate(values):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise SceneError(f"{where}[{i}]: expected a number, got {type(v).__name__}")
        if not math.isfinite(float(v)):
            raise SceneError(f"{where}[{i}]: non-finite number {v!r}")
        out.append(float(v))
    return out


def make_polygon(vertices: Any, where: str = "polygon") -> Polygon:
    """A valid, counter-clockwise shapely polygon from a vertex list (either orientation accepted)."""
    if isinstance(vertices, Polygon):
        if len(vertices.interiors):
            raise SceneError(f"{where}: polygons with holes are not supported; give the ring as separate polygons")
        coords = list(vertices.exterior.coords)[:-1]
    else:
        if isinstance(vertices, (str, bytes, dict)) or not isinstance(vertices, Iterable):
            raise SceneError(f"{where}: expected a list of [x, y] vertices, got {type(vertices).__name__}")
        coords = [tuple(finite_numbers(v, f"{where}[{i}]", 2)) for i, v in enumerate(vertices)]
    if len(coords) >= 2 and coords[0] == coords[-1]:
        coords = coords[:-1]  # an explicitly closed ring
    if len(coords) < 3:
        raise SceneError(f"{where}: a polygon needs at least 3 vertices, got {len(coords)}")
    poly = Polygon(coords)
    # "zero" relative to the polygon's own size, so millimetre polygons far from the origin are not zero
    size2 = max(poly.length, 1e-300) ** 2
    if poly.convex_hull.area <= 1e-12 * size2:
        raise SceneError(f"{where}: polygon has zero area")
    if not poly.is_valid:
        reason = shapely.is_valid_reason(poly)
        if "Self-intersection" in reason:
            raise SceneError(f"{where}: self-intersecting polygon ({reason})")
        raise SceneError(f"{where}: invalid polygon ({reason})")
    if poly.area <= 1e-12 * size2:
        raise SceneError(f"{where}: polygon has zero area")
    if not poly.exterior.is_ccw:
        # counter-clockwise, keeping the first vertex where the file put it (vertex numbering, fig. A1)
        coords = [coords[0]] + coords[:0:-1]
        poly = Polygon(coords)
    return poly
