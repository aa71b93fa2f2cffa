"""The world a vehicle plans in: workspace bounds, polygonal obstacles, the vehicle, and its collision checker.

A `World` is what a map is before anyone asks a question of it: probing it for free poses needs no start or
goal. A query (`starplanner.scene.Scene`) is a world plus a start and a goal pose. Constructing a World
validates it (SceneError on any problem); its checker is built once, when first asked for, and shared by the
planners; the validator has a checker of its own (`validator_checker`), with its own prepared world.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property

from shapely.geometry import Polygon

from starplanner.collision import CollisionChecker
from starplanner.geometry import Pose, SceneError, Vehicle, finite_numbers, make_polygon
from starplanner.precision import offset_problem, representability_problem


@dataclass(frozen=True)
class World:
    """Workspace `bounds` (xmin, ymin, xmax, ymax), polygonal `obstacles` (made valid and counter-clockwise)
    and the `vehicle`."""

    bounds: tuple[float, float, float, float]
    obstacles: tuple[Polygon, ...]
    vehicle: Vehicle

    def __post_init__(self) -> None:
        b = tuple(finite_numbers(self.bounds, "bounds", 4))
        if not (b[2] > b[0] and b[3] > b[1]):
            raise SceneError(f"bounds: need xmin < xmax and ymin < ymax, got {list(b)}")
        object.__setattr__(self, "bounds", b)
        if not isinstance(self.vehicle, Vehicle):
            raise SceneError("vehicle: expected a Vehicle")
        if problem := representability_problem(b, self.vehicle):
            raise SceneError(problem)
        if isinstance(self.obstacles, (str, bytes, dict)) or not isinstance(self.obstacles, Iterable):
            raise SceneError("obstacles: expected a list of polygons")
        obstacles = []
        for i, p in enumerate(self.obstacles):
            if problem := offset_problem(_farthest(p), self.vehicle, f"obstacles[{i}]"):
                raise SceneError(problem)  # before any geometry is computed with such coordinates
            obstacles.append(make_polygon(p, f"obstacles[{i}]"))
        object.__setattr__(self, "obstacles", tuple(obstacles))

    @classmethod
    def unvalidated(cls, bounds, obstacles, vehicle: Vehicle) -> World:
        """A world of already validated obstacles and bounds with a stand-in `vehicle`, not checked for
        representability (`Scene.stand_in`: guides planned for another body)."""
        w = object.__new__(cls)
        for key, value in (("bounds", tuple(bounds)), ("obstacles", tuple(obstacles)), ("vehicle", vehicle)):
            object.__setattr__(w, key, value)
        return w

    @property
    def extent(self) -> float:
        """The workspace's larger side."""
        return max(self.bounds[2] - self.bounds[0], self.bounds[3] - self.bounds[1])

    @cached_property
    def checker(self) -> CollisionChecker:
        """The collision checker with default tolerances, built once and shared by the scene's validation and the
        planners (each would otherwise build the same STRtree again); not the validator's (`validator_checker`)."""
        return CollisionChecker(self)

    @cached_property
    def validator_checker(self) -> CollisionChecker:
        """The validator's own collision checker (`starplanner.metrics`), built once and never handed to a
        planner: it shares no state with `checker` (its own STRtree and its own prepared world), so a
        broad phase a planner's checker got wrong cannot approve a colliding path."""
        return CollisionChecker(self)

    def pose_problem(self, pose: Pose) -> str | None:
        """Why the vehicle cannot stand at `pose`, in words (the tracking point outside the bounds, the footprint
        leaving them or overlapping an obstacle), or None."""
        b = self.bounds
        if not (b[0] <= pose.x <= b[2] and b[1] <= pose.y <= b[3]):
            return f"({pose.x:g}, {pose.y:g}) is outside the bounds {list(b)}"
        return self.checker.pose_problem(pose)


def _farthest(vertices) -> float:
    """The largest |coordinate| of an obstacle as given (a polygon or [x, y] vertices); 0 where it cannot be told
    (`make_polygon` then names what is wrong with it)."""
    import numpy as np

    try:
        xy = np.asarray(vertices.exterior.coords if isinstance(vertices, Polygon) else vertices, dtype=float)
    except (TypeError, ValueError):
        return 0.0
    finite = np.abs(xy[np.isfinite(xy)]) if xy.ndim == 2 else np.zeros(0)
    return float(finite.max()) if finite.size else 0.0
