"""Scenes (queries: a world plus start and goal poses); loading, saving and validating scene files.

Angles are radians everywhere in code. Scene files (JSON or YAML, same keys) give headings in degrees:
that conversion happens here, at the file edge, and nowhere else.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
import warnings
from collections.abc import Sequence
from dataclasses import MISSING, dataclass, fields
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
    """A query: a `world` (workspace bounds, polygonal obstacles, the vehicle; `starplanner.world.World`) and
    the `start` and `goal` poses, with a `name` and a `note` (what the scene is for, how it was built).

    Constructing a Scene validates the poses (SceneError on any problem; the world validated itself).
    `Scene.build(name, bounds, obstacles, vehicle, start, goal)` makes the world too; `Scene.of(world, start,
    goal)` reuses a world and its collision checker. The world's fields read through: `bounds`, `obstacles`,
    `vehicle`, `checker`, `extent`.

    Examples
    --------
    >>> from starplanner import Pose, Scene, Vehicle
    >>> s = Scene.build("room", (0, 0, 10, 8), [[(4, 0), (6, 0), (6, 5), (4, 5)]], Vehicle(1.0, 0.6, 1.0),
    ...                 Pose(1, 1, 0), Pose(9, 1, 0))
    >>> s.bounds, len(s.obstacles), s.vehicle.turning_radius
    ((0.0, 0.0, 10.0, 8.0), 1, 1.0)
    """

    world: World
    start: Pose
    goal: Pose
    name: str = "query"
    note: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise SceneError("name: must be a non-empty string")
        if not isinstance(self.note, str):
            raise SceneError("note: expected a string")
        if not isinstance(self.world, World):
            raise SceneError("world: expected a World")
        for label in ("start", "goal"):
            pose = getattr(self, label)
            if not isinstance(pose, Pose):
                raise SceneError(f"{label}: expected a Pose")
            finite_numbers([pose.x, pose.y, pose.theta], label, 3)
            object.__setattr__(self, label, Pose(pose.x, pose.y, normal_angle(pose.theta)))
        for label in ("start", "goal"):
            problem = self.world.pose_problem(getattr(self, label))
            if problem:
                raise SceneError(f"{label}: {problem}")

    @classmethod
    def build(cls, name: str, bounds, obstacles, vehicle: Vehicle, start: Pose, goal: Pose, note: str = "") -> Scene:
        """The scene and its world from their parts (both validated)."""
        return cls(World(bounds, obstacles, vehicle), start, goal, name, note)

    @classmethod
    def of(cls, world: World, start: Pose, goal: Pose, name: str = "query", note: str = "") -> Scene:
        """The query `start` -> `goal` in `world` (validated; the world's checker is shared, not rebuilt)."""
        return cls(world, start, goal, name, note)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        return self.world.bounds

    @property
    def obstacles(self) -> tuple[Polygon, ...]:
        return self.world.obstacles

    @property
    def vehicle(self) -> Vehicle:
        return self.world.vehicle

    @property
    def checker(self) -> CollisionChecker:
        return self.world.checker

    @property
    def extent(self) -> float:
        """The workspace's larger side."""
        return self.world.extent

    def stand_in(self, vehicle: Vehicle) -> Scene:
        """The same geometry and poses with another body, nothing validated: for guides planned for a body that
        is not the vehicle (`star-plus` plans the paper's pipeline for a disc of half the car's width), whose
        every piece is then swept with the real vehicle. Probe a map with a `World` instead."""
        s = object.__new__(type(self))
        for key, value in (("world", World.unvalidated(self.bounds, self.obstacles, vehicle)), ("start", self.start),
                           ("goal", self.goal), ("name", self.name), ("note", self.note)):
            object.__setattr__(s, key, value)
        return s

    def file_form(self) -> Scene:
        """The scene as its file gives it back (`scene_from_dict(to_dict())`): the same, except a heading that no
        degree value in a file reaches exactly, which moves to the nearest one that does (about an ulp). Suites
        are built this way, so that an exported scene reruns to the same bytes."""
        return scene_from_dict(self.to_dict(), self.name)

    def replace(self, **changes: Any) -> Scene:
        """A validated copy with `changes`: any of name, note, start, goal, world, or the world's bounds,
        obstacles and vehicle (the world is reused when they leave it alone)."""
        parts = {k: changes.pop(k) for k in ("bounds", "obstacles", "vehicle") if k in changes}
        if parts:
            w = self.world
            changes["world"] = World(parts.get("bounds", w.bounds), parts.get("obstacles", w.obstacles),
                                     parts.get("vehicle", w.vehicle))
        return dataclasses.replace(self, **changes)

    # -- file form ------------------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {}
        for key in _FILE_KEYS:
            value = getattr(self, key)
            if key in _REQUIRED or value != _DEFAULTS[key]:
                d[key] = _to_file(value)
        return d


def normal_angle(theta: float) -> float:
    """`theta` in [-pi, pi): unchanged where it already is (so that normalising twice changes nothing, and a scene
    file gives back its scene's headings to the last bit), else `wrap_angle(theta)`."""
    return theta if -math.pi <= theta < math.pi else wrap_angle(theta)


_FILE_KEYS = ("name", "bounds", "obstacles", "vehicle", "start", "goal", "note")  # a scene file's keys, in order
_REQUIRED = _FILE_KEYS[:6]
_OPTIONAL = ("note",)
_DEFAULTS = {"note": ""}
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
    """Degrees for the file, chosen so that loading gives back exactly the same radians: the short rounded form
    when it round-trips, else the nearest float (within 8 ulps either side of degrees(theta)) that does. A heading
    that came from a file always has one; one computed in radians may have none (not every float is a degree
    value times pi / 180), and then moves by about an ulp when saved (`Scene.file_form` gives that value)."""
    deg = math.degrees(p.theta)
    candidates = [round(deg, 9), deg]
    up = down = deg
    for _ in range(8):
        up, down = math.nextafter(up, math.inf), math.nextafter(down, -math.inf)
        candidates += [up, down]
    for c in candidates:
        if normal_angle(math.radians(c)) == p.theta:
            return [p.x, p.y, c]
    return [p.x, p.y, deg]


def _pose_from_file(value: Any, where: str) -> Pose:
    x, y, deg = finite_numbers(value, where, 3)
    return Pose(x, y, normal_angle(math.radians(deg)))


def _check_keys(d: Any, required: Sequence[str], optional: Sequence[str], where: str) -> None:
    """SceneError unless `d` is a mapping with every required key and no other than the optional ones. An unknown
    key is named first, with the known key it is most like (a typo, "start_pose" for "start"), even where a
    required key is missing too: the typo is usually why."""
    if not isinstance(d, dict):
        raise SceneError(f"{where}: expected a mapping, got {type(d).__name__}")
    missing = [k for k in required if k not in d]
    unknown = [k for k in d if k not in required and k not in optional]
    problems = []
    if unknown:
        free = [k for k in (*required, *optional) if k not in d]  # a typo is for a key not given otherwise
        hints = []
        for k in unknown:
            close = difflib.get_close_matches(str(k), free, n=1, cutoff=0.5) if isinstance(k, str) else []
            hints.append(f"{k} (did you mean {close[0]!r}?)" if close else str(k))
        problems.append(f"unknown key(s) {', '.join(hints)}")
    if missing:
        problems.append(f"missing key(s) {', '.join(missing)}")
    if problems:
        raise SceneError(f"{where}: {'; '.join(problems)}")


def scene_from_dict(d: Any, source: str = "scene") -> Scene:
    """Build and validate a Scene from the file form (headings in degrees); the values are checked by `Scene`,
    `World` and `Vehicle`, the keys here."""
    _check_keys(d, _REQUIRED, _OPTIONAL, source)
    v = d["vehicle"]
    _check_keys(v, _VEHICLE_REQUIRED, _VEHICLE_OPTIONAL, "vehicle")
    numbers = {k: float(x) for k, x in v.items() if type(x) is int}  # file integers are lengths like any other
    values = {**d, "vehicle": Vehicle(**{**v, **numbers}), "start": _pose_from_file(d["start"], "start"),
              "goal": _pose_from_file(d["goal"], "goal")}
    return Scene.build(**values)


class SceneWarning(UserWarning):
    """Something in a scene file that is allowed but probably not meant (a heading that looks like radians)."""


def radian_like(deg: Any) -> bool:
    """Whether a scene file's heading (degrees) looks like radians: |value| <= 2 pi, within 1e-3 of a nonzero
    multiple of pi/12 read as radians (1.5708, 0.7854, 3.1416, 6.2832), and not a whole number of degrees."""
    if isinstance(deg, bool) or not isinstance(deg, (int, float)) or not math.isfinite(deg):
        return False
    if abs(deg) > 2 * math.pi + 1e-3 or float(deg).is_integer():  # the same 1e-3: 6.2832 is 2 pi written short
        return False
    k = round(deg / (math.pi / 12))
    return k != 0 and abs(deg - k * math.pi / 12) <= 1e-3


def _warn_radian_headings(d: Any, source: str) -> None:
    """One SceneWarning for the headings of `d` (a scene file's mapping) that look like radians."""
    if not isinstance(d, dict):
        return
    odd = [(k, d[k][2]) for k in ("start", "goal") if isinstance(d.get(k), list) and len(d[k]) == 3
           and radian_like(d[k][2])]
    if odd:
        told = ", ".join(f"{k} heading {v:g} (as radians {math.degrees(v):.4g} deg)" for k, v in odd)
        one = len(odd) == 1
        warnings.warn(f"{source}: {told} {'looks' if one else 'look'} like radians; headings in scene files are "
                      f"degrees, so {'it is' if one else 'they are'} read as {', '.join(f'{v:g}' for _, v in odd)} "
                      f"deg", SceneWarning, stacklevel=3)


def load_scene(path: str | FilePath) -> Scene:
    """Load a scene from a .json, .yaml or .yml file (headings in degrees: one that looks like radians, 1.5708,
    gives a `SceneWarning`, and is read as degrees)."""
    data = read_data(path, SceneError)
    _warn_radian_headings(data, str(path))
    return scene_from_dict(data, source=str(path))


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
