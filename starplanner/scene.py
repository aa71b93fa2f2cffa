"""Scene model: poses, the vehicle, polygonal obstacles; loading, saving and validating scene files.

Angles are radians everywhere in code. Scene files (JSON or YAML, same keys) give headings in degrees:
that conversion happens here, at the file edge, and nowhere else.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path as FilePath
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Polygon

from starplanner.files import is_yaml, read_data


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
    """A car-like vehicle: a `length x width` rectangle centred on the tracking point, minimum turning
    radius `turning_radius` (the paper's R), and whether it may reverse (Reeds-Shepp car) or not (Dubins)."""

    length: float
    width: float
    turning_radius: float
    can_reverse: bool = True

    def __post_init__(self) -> None:
        for name in ("length", "width", "turning_radius"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
                raise SceneError(f"vehicle.{name} must be a finite number, got {value!r}")
            if value <= 0:
                raise SceneError(f"vehicle.{name} must be > 0, got {value!r}")

    @property
    def circumradius(self) -> float:
        """Eq. 1: d = sqrt(L^2 + W^2) / 2, the radius of the circle about the tracking point holding the body."""
        return 0.5 * math.hypot(self.length, self.width)

    @property
    def inner_radius(self) -> float:
        """Radius of the largest circle about the tracking point inside the body."""
        return 0.5 * min(self.length, self.width)

    @property
    def max_curvature(self) -> float:
        return 1.0 / self.turning_radius


def _finite_numbers(values: Any, where: str, count: int | None = None) -> list[float]:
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
        coords = [tuple(_finite_numbers(v, f"{where}[{i}]", 2)) for i, v in enumerate(vertices)]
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


@dataclass(frozen=True, eq=False)
class Scene:
    """A planning problem: workspace `bounds` (xmin, ymin, xmax, ymax), polygonal `obstacles`, a vehicle, and
    start and goal poses. Constructing a Scene validates it (SceneError on any problem)."""

    name: str
    bounds: tuple[float, float, float, float]
    obstacles: tuple[Polygon, ...]
    vehicle: Vehicle
    start: Pose
    goal: Pose
    note: str = ""
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise SceneError("name: must be a non-empty string")
        b = tuple(_finite_numbers(self.bounds, "bounds", 4))
        if not (b[2] > b[0] and b[3] > b[1]):
            raise SceneError(f"bounds: need xmin < xmax and ymin < ymax, got {list(b)}")
        object.__setattr__(self, "bounds", b)
        obstacles = tuple(make_polygon(p, f"obstacles[{i}]") for i, p in enumerate(self.obstacles))
        object.__setattr__(self, "obstacles", obstacles)
        if not isinstance(self.vehicle, Vehicle):
            raise SceneError("vehicle: expected a Vehicle")
        for label in ("start", "goal"):
            pose = getattr(self, label)
            if not isinstance(pose, Pose):
                raise SceneError(f"{label}: expected a Pose")
            _finite_numbers([pose.x, pose.y, pose.theta], label, 3)
            object.__setattr__(self, label, Pose(pose.x, pose.y, wrap_angle(pose.theta)))
        from starplanner.collision import CollisionChecker  # collision builds on the scene types

        checker = CollisionChecker.of(self)
        for label in ("start", "goal"):
            pose = getattr(self, label)
            if not (b[0] <= pose.x <= b[2] and b[1] <= pose.y <= b[3]):
                raise SceneError(f"{label}: ({pose.x:g}, {pose.y:g}) is outside the bounds {list(b)}")
            problem = checker.pose_problem(pose)
            if problem:
                raise SceneError(f"{label}: {problem}")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scene):
            return NotImplemented
        return (
            self.name == other.name
            and self.bounds == other.bounds
            and self.vehicle == other.vehicle
            and self.start == other.start
            and self.goal == other.goal
            and self.note == other.note
            and len(self.obstacles) == len(other.obstacles)
            and all(a.equals_exact(b, 0.0) for a, b in zip(self.obstacles, other.obstacles, strict=True))
        )

    def __hash__(self) -> int:
        return hash((self.name, self.bounds, self.vehicle, self.start, self.goal))

    @property
    def extent(self) -> float:
        """The workspace's larger side: the length scale that relative tolerances use."""
        return max(self.bounds[2] - self.bounds[0], self.bounds[3] - self.bounds[1])

    @property
    def bounds_polygon(self) -> Polygon:
        return shapely.box(*self.bounds)

    def cached(self, key: str, factory):
        """Per-scene memo for derived geometry (the collision checker's STRtree); scenes are immutable."""
        if key not in self._cache:
            self._cache[key] = factory()
        return self._cache[key]

    @classmethod
    def unchecked(cls, bounds, obstacles, vehicle: Vehicle, start: Pose | None = None, goal: Pose | None = None,
                  name: str = "unchecked", note: str = "") -> Scene:
        """A scene built without validation, for callers that checked what they pass themselves (probing a
        map for free poses before the start and goal exist, or moving the start along a checked move)."""
        s = object.__new__(cls)
        for k, v in (("name", name), ("bounds", tuple(bounds)), ("obstacles", tuple(obstacles)),
                     ("vehicle", vehicle), ("start", start), ("goal", goal), ("note", note), ("_cache", {})):
            object.__setattr__(s, k, v)
        return s

    def replace(self, **changes: Any) -> Scene:
        fields = {
            "name": self.name, "bounds": self.bounds, "obstacles": self.obstacles, "vehicle": self.vehicle,
            "start": self.start, "goal": self.goal, "note": self.note,
        }
        fields.update(changes)
        return Scene(**fields)

    # -- file form ------------------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "name": self.name,
            "bounds": list(self.bounds),
            "obstacles": [[list(c) for c in p.exterior.coords[:-1]] for p in self.obstacles],
            "vehicle": {
                "length": self.vehicle.length,
                "width": self.vehicle.width,
                "turning_radius": self.vehicle.turning_radius,
            },
            "start": _pose_to_file(self.start),
            "goal": _pose_to_file(self.goal),
        }
        if not self.vehicle.can_reverse:
            d["vehicle"]["can_reverse"] = False
        if self.note:
            d["note"] = self.note
        return d


_REQUIRED = ("name", "bounds", "obstacles", "vehicle", "start", "goal")
_OPTIONAL = ("note",)
_VEHICLE_REQUIRED = ("length", "width", "turning_radius")
_VEHICLE_OPTIONAL = ("can_reverse",)


def _pose_to_file(p: Pose) -> list[float]:
    """Degrees for the file, chosen so that loading gives back exactly the same radians: the short
    rounded form when it round-trips, else the nearest float that does."""
    deg = math.degrees(p.theta)
    candidates = [round(deg, 9), deg]
    for _ in range(4):
        candidates += [math.nextafter(candidates[-2], math.inf), math.nextafter(candidates[-1], -math.inf)]
    for c in candidates:
        if wrap_angle(math.radians(c)) == p.theta:
            return [p.x, p.y, c]
    return [p.x, p.y, deg]


def _pose_from_file(value: Any, where: str) -> Pose:
    x, y, deg = _finite_numbers(value, where, 3)
    return Pose(x, y, wrap_angle(math.radians(deg)))


def _check_keys(d: Any, required: Sequence[str], optional: Sequence[str], where: str) -> None:
    if not isinstance(d, dict):
        raise SceneError(f"{where}: expected a mapping, got {type(d).__name__}")
    missing = [k for k in required if k not in d]
    if missing:
        raise SceneError(f"{where}: missing key(s) {', '.join(missing)}")
    unknown = [k for k in d if k not in required and k not in optional]
    if unknown:
        raise SceneError(f"{where}: unknown key(s) {', '.join(map(str, unknown))}")


def scene_from_dict(d: Any, source: str = "scene") -> Scene:
    """Build and validate a Scene from the file form (headings in degrees)."""
    _check_keys(d, _REQUIRED, _OPTIONAL, source)
    v = d["vehicle"]
    _check_keys(v, _VEHICLE_REQUIRED, _VEHICLE_OPTIONAL, "vehicle")
    for key in _VEHICLE_REQUIRED:
        val = v[key]
        if isinstance(val, bool) or not isinstance(val, (int, float)):
            raise SceneError(f"vehicle.{key} must be a number, got {type(val).__name__}")
    can_reverse = v.get("can_reverse", True)
    if not isinstance(can_reverse, bool):
        raise SceneError("vehicle.can_reverse must be true or false")
    vehicle = Vehicle(float(v["length"]), float(v["width"]), float(v["turning_radius"]), can_reverse)
    obstacles = d["obstacles"]
    if isinstance(obstacles, (str, bytes, dict)) or not isinstance(obstacles, list):
        raise SceneError("obstacles: expected a list of polygons")
    note = d.get("note", "")
    if not isinstance(note, str):
        raise SceneError("note: expected a string")
    name = d["name"]
    if not isinstance(name, str):
        raise SceneError("name: must be a string")
    return Scene(
        name=name,
        bounds=tuple(_finite_numbers(d["bounds"], "bounds", 4)),
        obstacles=tuple(make_polygon(p, f"obstacles[{i}]") for i, p in enumerate(obstacles)),
        vehicle=vehicle,
        start=_pose_from_file(d["start"], "start"),
        goal=_pose_from_file(d["goal"], "goal"),
        note=note,
    )


def load_scene(path: str | FilePath) -> Scene:
    """Load a scene from a .json, .yaml or .yml file."""
    return scene_from_dict(read_data(path, SceneError), source=str(path))


def save_scene(scene: Scene, path: str | FilePath) -> None:
    path = FilePath(path)
    d = scene.to_dict()
    if is_yaml(path):
        import yaml

        path.write_text(yaml.safe_dump(d, sort_keys=False))
    else:
        path.write_text(_compact_json(d))


def _compact_json(d: dict[str, Any]) -> str:
    """One key a line, one polygon a line: scene files stay readable and diffable."""
    lines = []
    for key, value in d.items():
        if key == "obstacles" and value:
            inner = ",\n    ".join(json.dumps(p) for p in value)
            lines.append(f'  "{key}": [\n    {inner}\n  ]')
        else:
            lines.append(f"  {json.dumps(key)}: {json.dumps(value)}")
    return "{\n" + ",\n".join(lines) + "\n}\n"
