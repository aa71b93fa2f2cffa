"""Scenes (queries: a world plus start and goal poses); loading, saving and validating scene files.

Angles are radians everywhere in code. Scene files (JSON or YAML, same keys) give headings in degrees:
that conversion happens here, at the file edge, and nowhere else.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Sequence
from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path as FilePath
from typing import Any

from shapely.geometry import Polygon

from starplanner.collision import CollisionChecker
from starplanner.files import is_yaml, read_data
from starplanner.geometry import Pose, SceneError, Vehicle, finite_numbers, make_polygon, wrap_angle
from starplanner.world import World

__all__ = ["Pose", "Scene", "SceneError", "Vehicle", "World", "load_scene", "make_polygon", "save_scene",
           "scene_from_dict", "wrap_angle"]


@dataclass(frozen=True)
class Scene:
    """A query: a `world` (workspace `bounds` (xmin, ymin, xmax, ymax), polygonal `obstacles`, a vehicle) and
    start and goal poses. Constructing a Scene validates it (SceneError on any problem): the world's part by
    `World`, the poses here. `Scene.of(world, start, goal)` reuses a world (and its collision checker)."""

    name: str
    bounds: tuple[float, float, float, float]
    obstacles: tuple[Polygon, ...]
    vehicle: Vehicle
    start: Pose
    goal: Pose
    note: str = ""
    world: World = field(default=None, repr=False, compare=False, kw_only=True)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise SceneError("name: must be a non-empty string")
        if not isinstance(self.note, str):
            raise SceneError("note: expected a string")
        world = self.world
        if not isinstance(world, World) or (world.bounds, world.obstacles, world.vehicle) != (
                self.bounds, self.obstacles, self.vehicle):
            world = World(self.bounds, self.obstacles, self.vehicle)
        object.__setattr__(self, "world", world)
        object.__setattr__(self, "bounds", world.bounds)
        object.__setattr__(self, "obstacles", world.obstacles)
        for label in ("start", "goal"):
            pose = getattr(self, label)
            if not isinstance(pose, Pose):
                raise SceneError(f"{label}: expected a Pose")
            finite_numbers([pose.x, pose.y, pose.theta], label, 3)
            object.__setattr__(self, label, Pose(pose.x, pose.y, wrap_angle(pose.theta)))
        for label in ("start", "goal"):
            problem = world.pose_problem(getattr(self, label))
            if problem:
                raise SceneError(f"{label}: {problem}")

    @classmethod
    def of(cls, world: World, start: Pose, goal: Pose, name: str = "query", note: str = "") -> Scene:
        """The query `start` -> `goal` in `world` (validated; the world's checker is shared, not rebuilt)."""
        return cls(name, world.bounds, world.obstacles, world.vehicle, start, goal, note, world=world)

    @property
    def checker(self) -> CollisionChecker:
        return self.world.checker

    @property
    def extent(self) -> float:
        """The workspace's larger side."""
        return self.world.extent

    @classmethod
    def unchecked(cls, bounds, obstacles, vehicle: Vehicle, start: Pose, goal: Pose, name: str = "unchecked",
                  note: str = "") -> Scene:
        """The world validated as always, the poses not: its one caller is `star-plus`, whose guide scenes are
        planned for a stand-in body (a disc's square) at poses already validated for the real vehicle. Probe a
        map with a `World` instead."""
        s = object.__new__(cls)
        world = World(bounds, obstacles, vehicle)
        values = {"name": name, "bounds": world.bounds, "obstacles": world.obstacles, "vehicle": vehicle,
                  "start": start, "goal": goal, "note": note, "world": world}
        for f in fields(cls):
            object.__setattr__(s, f.name, values[f.name])
        return s

    def replace(self, **changes: Any) -> Scene:
        """A validated copy with `changes` (the world is reused when they leave it alone)."""
        return dataclasses.replace(self, **changes)

    # -- file form ------------------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {}
        for f in _FIELDS:
            value = getattr(self, f.name)
            if f.default is MISSING or value != f.default:
                d[f.name] = _to_file(value)
        return d


_FIELDS = tuple(f for f in fields(Scene) if f.compare)  # the scene's own fields (the world is derived)
_REQUIRED = tuple(f.name for f in _FIELDS if f.default is MISSING)
_OPTIONAL = tuple(f.name for f in _FIELDS if f.default is not MISSING)
_VEHICLE_REQUIRED = tuple(f.name for f in fields(Vehicle) if f.default is MISSING)
_VEHICLE_OPTIONAL = tuple(f.name for f in fields(Vehicle) if f.default is not MISSING)


def _to_file(value: Any) -> Any:
    """The file form of one field's value (headings in degrees)."""
    if isinstance(value, Pose):
        return _pose_to_file(value)
    if isinstance(value, Vehicle):
        return {f.name: getattr(value, f.name) for f in fields(Vehicle)
                if f.default is MISSING or getattr(value, f.name) != f.default}
    if isinstance(value, tuple):
        return [[list(c) for c in v.exterior.coords[:-1]] if isinstance(v, Polygon) else v for v in value]
    return value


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
    x, y, deg = finite_numbers(value, where, 3)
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
    """Build and validate a Scene from the file form (headings in degrees); the values are checked by `Scene`,
    `World` and `Vehicle`, the keys here."""
    _check_keys(d, _REQUIRED, _OPTIONAL, source)
    v = d["vehicle"]
    _check_keys(v, _VEHICLE_REQUIRED, _VEHICLE_OPTIONAL, "vehicle")
    numbers = {k: float(x) for k, x in v.items() if type(x) is int}  # file integers are lengths like any other
    values = {**d, "vehicle": Vehicle(**{**v, **numbers}), "start": _pose_from_file(d["start"], "start"),
              "goal": _pose_from_file(d["goal"], "goal")}
    return Scene(**values)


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
