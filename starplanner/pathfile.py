"""Path files (what `starplanner plan --out` writes): the one module that writes them and reads them back.

A path file holds `primitives` (the exact path: x, y, theta in radians, length, curvature, direction) and/or
`poses` (rows x, y, theta[, direction] sampled along it), with what `plan` writes about them: `status`,
`reason`, `planner`, `scene`, `units`, `angle_unit`, `planning_time_s`, `budget_ended_by`, `length`, `cusps`,
`step`, `arc_max_turn_rad` and `pose_fields`. `result_to_dict` is the writer (`path_file_text` its JSON);
`read_path_file` the reader, which checks every field that is there before any geometry is built (types,
finiteness, signs and ranges, units: angles are radians, a file in degrees is refused, not converted), so a bad
file is a one-line `PathFileError` naming the field and the valid range, never a traceback. `show` and
`animate` need only the poses or the primitives; `check` needs what `plan` writes and holds the file to its
scene (`starplanner.pathcheck`).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path as FilePath

import numpy as np

from starplanner.files import read_mapping
from starplanner.path import Path, Primitive, line
from starplanner.planner import Status
from starplanner.scene import Pose

__all__ = ["ARC_MAX_TURN", "MAX_COORDINATE", "MAX_PLANNING_TIME", "MAX_POSES", "POSE_FIELDS", "UNITS", "PathFile",
           "PathFileError", "capped_step", "default_step", "parse_meta", "parse_poses", "parse_primitives",
           "path_file_from_data", "path_file_text", "pose_count", "read_path_file", "result_to_dict"]

#: What the numbers in a path file mean (written into every file, and all a file may declare).
UNITS = {"length": "m", "angle": "rad", "time": "s", "curvature": "1/m"}
#: The columns of the poses `plan` writes; a file may also give poses without the direction.
POSE_FIELDS = ["x", "y", "theta", "direction"]
_ACCEPTED_POSE_FIELDS = (POSE_FIELDS[:3], POSE_FIELDS)
STATUSES = tuple(s.value for s in Status)  # what a PlanResult's status may be, so what plan may write
#: Most heading change between consecutive written poses on an arc (rad), whatever the step asks for.
ARC_MAX_TURN = 0.05
#: Most poses a path file holds (about 80 MB of JSON): a finer step is raised for a longer path (the exact
#: primitives are always written), and none are written where even the arcs alone need more.
MAX_POSES = 1_000_000
#: Largest |x|, |y| and length a path file may give (m): far beyond any scene float64 resolves
#: (`starplanner.precision`), and small enough that no sum or product of such overflows.
MAX_COORDINATE = 1e15
#: Longest planning time a path file may give (s): ten times the longest time limit `plan` accepts
#: (`starplanner.planner.MAX_TIME_LIMIT`).
MAX_PLANNING_TIME = 1e7

_PRIMITIVE_KEYS = ("x", "y", "theta", "length", "curvature", "direction")
_META = ("status", "reason", "planner", "scene", "units", "angle_unit", "planning_time_s", "budget_ended_by",
         "length", "cusps", "step", "arc_max_turn_rad", "pose_fields")


class PathFileError(ValueError):
    """A path file that cannot be read or whose fields are malformed; the message names the file and field."""


# -- writing -----------------------------------------------------------------------------------------------

def default_step(vehicle) -> float:
    """Spacing of the written poses when none is asked for: min(0.05 m, R/20, L/10), so that a consumer sees
    the curve (at most 1/20 rad of heading between poses on an arc) whatever the vehicle's size."""
    return min(0.05, vehicle.turning_radius / 20.0, vehicle.length / 10.0)


def pose_count(path: Path, step: float) -> float:
    """How many poses `path.sample(step, ARC_MAX_TURN)` gives (each primitive's count and its two ends)."""
    return sum(p.length / (step if p.curvature == 0 else min(step, ARC_MAX_TURN / abs(p.curvature))) + 2.0
               for p in path.primitives)


def capped_step(path: Path, step: float, cap: int | None = None) -> float | None:
    """`step`, or the smallest larger spacing whose poses fit in `cap`; None where none does (the arcs alone,
    sampled every ARC_MAX_TURN of heading, need more).

    Parameters
    ----------
    path : Path
        The path to sample.
    step : float
        The spacing asked for (m).
    cap : int, optional
        The most poses allowed (default MAX_POSES).

    Returns
    -------
    float or None
        The spacing to write the poses at (m).
    """
    cap = MAX_POSES if cap is None else cap
    if pose_count(path, step) <= cap:
        return step
    hi = max(path.length, step)
    if pose_count(path, hi) > cap:
        return None
    lo = step
    for _ in range(100):  # the count falls as the step grows: bisect to a relative 1e-9
        if hi - lo <= 1e-9 * hi:
            break
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if pose_count(path, mid) <= cap else (mid, hi)
    return hi


def result_to_dict(result, scene, step: float | None) -> dict:
    """The path file of a `PlanResult` (see the README's "Path files").

    Parameters
    ----------
    result : starplanner.planner.PlanResult
        The outcome; its path is written only when it is solved.
    scene : Scene
        The scene it was planned in (its name is written).
    step : float or None
        Spacing of the poses (m); None writes no poses, the exact primitives only.

    Returns
    -------
    dict
        The file's mapping, as `path_file_text` writes it.
    """
    path = result.path if result.solved else None
    poses = path.sample(step, ARC_MAX_TURN).tolist() if path and step is not None else []
    for row in poses:
        row[3] = int(row[3])
    return {
        "status": str(result.status), "reason": result.reason, "planner": result.planner, "scene": scene.name,
        "units": UNITS, "angle_unit": "rad", "planning_time_s": result.planning_time,
        "budget_ended_by": result.budget_ended_by, "length": path.length if path else None,
        "cusps": path.cusps if path else None, "step": step if poses else None, "arc_max_turn_rad": ARC_MAX_TURN,
        "pose_fields": POSE_FIELDS, "poses": poses, "primitives": path.to_dict() if path else [],
    }


def path_file_text(data: dict) -> str:
    """The JSON text of a path file's mapping (floats written so that they read back to the same bits)."""
    return json.dumps(data, indent=1) + "\n"


# -- reading -----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class PathFile:
    """A read path file: its primitives, its poses, its status and the rest of its metadata (`meta`: each key
    present in the file, its value checked)."""

    source: str
    primitives: tuple[Primitive, ...]
    poses: np.ndarray  # (N, 3) or (N, 4)
    status: object = None
    meta: dict = field(default_factory=dict, compare=False)

    def path(self) -> Path:
        """The exact primitives when present, else the path through the poses ending at the last pose."""
        if self.primitives:
            return Path(self.primitives)
        p = self.poses
        out = Path.from_poses(p)
        x, y, th = (float(v) for v in p[-1, :3])
        d = int(p[-1, 3]) if p.shape[1] == 4 else out.primitives[-1].direction
        return Path([*out.primitives, line(Pose(x, y, th), 0.0, d)])


def _kind(v) -> str:
    return "null" if v is None else type(v).__name__


def _number(v, where: str, lo: float = -math.inf, hi: float = math.inf, unit: str = "") -> float:
    """A finite number in [lo, hi] (one-line PathFileError naming `where` and the range otherwise)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise PathFileError(f"{where}: expected a number, got {_kind(v)}")
    try:
        f = float(v)
    except OverflowError:
        raise PathFileError(f"{where}: number too large") from None
    if not math.isfinite(f):
        raise PathFileError(f"{where}: non-finite number {v!r}")
    if not lo <= f <= hi:
        span = f">= {lo:g}" if hi == math.inf else f"in [{lo:g}, {hi:g}]"
        raise PathFileError(f"{where}: must be {span}{' ' + unit if unit else ''}, got {v!r}")
    return f


def _coordinate(v, where: str) -> float:
    return _number(v, where, -MAX_COORDINATE, MAX_COORDINATE, "m")


def _direction(v, where: str) -> int:
    d = _number(v, where)
    if d not in (1.0, -1.0):
        raise PathFileError(f"{where}: direction must be 1 or -1, got {v!r}")
    return int(d)


def parse_primitives(rows, where: str = "primitives") -> tuple[Primitive, ...]:
    """The primitives of a path file's `primitives` list (every key there, each value in its range)."""
    if not isinstance(rows, list):
        raise PathFileError(f"{where}: expected a list, got {_kind(rows)}")
    out = []
    for i, r in enumerate(rows):
        w = f"{where}[{i}]"
        if not isinstance(r, dict):
            raise PathFileError(f"{w}: expected a mapping, got {type(r).__name__}")
        missing = [k for k in _PRIMITIVE_KEYS if k not in r]
        unknown = [str(k) for k in r if k not in _PRIMITIVE_KEYS]
        if missing or unknown:
            raise PathFileError(f"{w}: " + "; ".join(
                ([f"missing key(s) {', '.join(missing)}"] if missing else [])
                + ([f"unknown key(s) {', '.join(unknown)}"] if unknown else [])))
        x, y = _coordinate(r["x"], f"{w}.x"), _coordinate(r["y"], f"{w}.y")
        th, k = _number(r["theta"], f"{w}.theta"), _number(r["curvature"], f"{w}.curvature")
        length = _number(r["length"], f"{w}.length", 0.0, MAX_COORDINATE, "m")
        out.append(Primitive(Pose(x, y, th), length, k, _direction(r["direction"], f"{w}.direction")))
    return tuple(out)


def parse_poses(rows, where: str = "poses") -> np.ndarray:
    """The (N, 3) or (N, 4) array of a path file's `poses` rows (one width, every value in its range)."""
    if not isinstance(rows, list):
        raise PathFileError(f"{where}: expected a list, got {_kind(rows)}")
    width = None
    out = []
    for i, r in enumerate(rows):
        w = f"{where}[{i}]"
        if not isinstance(r, list) or len(r) not in (3, 4):
            raise PathFileError(f"{w}: expected [x, y, theta] or [x, y, theta, direction]")
        if width is None:
            width = len(r)
        elif len(r) != width:
            raise PathFileError(f"{w}: {len(r)} values where the first pose has {width}")
        row = [_coordinate(r[0], f"{w}[0]"), _coordinate(r[1], f"{w}[1]"), _number(r[2], f"{w}[2]")]
        if width == 4:
            row.append(float(_direction(r[3], f"{w}[3]")))
        out.append(row)
    return np.array(out, dtype=float).reshape(len(out), width or 3)


def _angle_unit(v, where: str) -> str:
    if v == "deg":
        raise PathFileError(f"{where}: 'deg' is refused: path files hold angles in radians (theta of every pose "
                            "and primitive); convert them and write 'rad'")
    if v != "rad":
        raise PathFileError(f"{where}: expected 'rad', got {v!r}")
    return v


def _positive(v, where: str, hi: float = math.inf, unit: str = "") -> float:
    f = _number(v, where)
    if not 0 < f <= hi:
        raise PathFileError(f"{where}: must be > 0{f' and at most {hi:g}' if hi < math.inf else ''}"
                            f"{' ' + unit if unit else ''}, got {v!r}")
    return f


def _optional(parse):
    return lambda v, where: None if v is None else parse(v, where)


def _count(v, where: str) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or v < 0:
        raise PathFileError(f"{where}: expected an integer >= 0, got {v!r}")
    return v


def _text(v, where: str) -> str:
    if not isinstance(v, str):
        raise PathFileError(f"{where}: expected a string, got {type(v).__name__}")
    return v


def _units(v, where: str) -> dict:
    if not isinstance(v, dict):
        raise PathFileError(f"{where}: expected a mapping, got {type(v).__name__}")
    for key, value in v.items():
        if key not in UNITS:
            raise PathFileError(f"{where}: unknown unit {key!r} (known: {', '.join(UNITS)})")
        if key == "angle":
            _angle_unit(value, f"{where}.angle")
        elif value != UNITS[key]:
            raise PathFileError(f"{where}.{key}: expected {UNITS[key]!r}, got {value!r}")
    return v


def _status(v, where: str) -> str:
    if v not in STATUSES:
        raise PathFileError(f"{where}: unknown status {v!r} (one of {', '.join(STATUSES)})")
    return v


def _pose_fields(v, where: str) -> list:
    if v not in _ACCEPTED_POSE_FIELDS:
        raise PathFileError(f"{where}: must be [x, y, theta] or [x, y, theta, direction], got {v!r}")
    return v


def _budget_ended_by(v, where: str):
    """None, "time" or "iterations" (`PlanResult.budget_ended_by`)."""
    if v not in (None, "time", "iterations"):
        raise PathFileError(f"{where}: expected null, \"time\" or \"iterations\", got {v!r}")
    return v


_PARSERS = {
    "status": _status, "reason": _optional(_text), "planner": _optional(_text), "scene": _optional(_text),
    "units": _units, "angle_unit": _angle_unit,
    "planning_time_s": _optional(lambda v, w: _number(v, w, 0.0, MAX_PLANNING_TIME, "s")),
    "length": _optional(lambda v, w: _number(v, w, 0.0, MAX_COORDINATE, "m")), "cusps": _optional(_count),
    "step": _optional(lambda v, w: _positive(v, w, MAX_COORDINATE, "m")),
    "arc_max_turn_rad": lambda v, w: _positive(v, w, math.pi, "rad"),
    "pose_fields": _pose_fields, "budget_ended_by": _budget_ended_by,
}


def parse_meta(data: dict) -> dict:
    """Every metadata key of a path file, checked (PathFileError on an unknown key or a bad value)."""
    unknown = [str(k) for k in data if k not in _META and k not in ("poses", "primitives")]
    if unknown:
        raise PathFileError(f"unknown key(s) {', '.join(unknown)}")
    return {k: _PARSERS[k](data[k], k) for k in _META if k in data}


def path_file_from_data(data: dict, source: str = "path file") -> PathFile:
    """A path file's mapping with every field validated (PathFileError, one line, naming `source` and the
    field)."""
    try:
        meta = parse_meta(data)
        prims = parse_primitives(data["primitives"]) if "primitives" in data else ()
        poses = parse_poses(data["poses"]) if "poses" in data else np.zeros((0, 3))
        fields = meta.get("pose_fields")
        if fields is not None and len(poses) and poses.shape[1] != len(fields):
            raise PathFileError(f"pose_fields: {len(fields)} fields, but the poses have {poses.shape[1]} values")
    except PathFileError as exc:
        raise PathFileError(f"{source}: {exc}") from None
    if not prims and not len(poses):
        raise PathFileError(f"{source}: no poses in the path file (status {data.get('status')!r})")
    return PathFile(str(source), prims, poses, data.get("status"), meta)


def read_path_file(path: str | FilePath) -> PathFile:
    """A `plan` output file with every field validated (PathFileError, one line, naming the file and field)."""
    return path_file_from_data(read_mapping(path, PathFileError), str(path))
