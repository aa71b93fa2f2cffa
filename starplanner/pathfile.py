"""Path files (what `starplanner plan` writes): reading them with every field validated, and checking them.

A path file holds `primitives` (the exact path: x, y, theta in radians, length, curvature, direction) and/or
`poses` (rows x, y, theta[, direction] sampled along it), with what `plan` writes about them: `status`,
`length`, `cusps`, `step`, `arc_max_turn_rad`, `pose_fields`, `angle_unit` and `units`. Reading checks every
field that is there (types, finiteness, ranges, units: angles are radians, a file in degrees is refused, not
converted); `show` and `animate` need only the poses or the primitives. `check` reads the whole file:

- the metadata must be what `plan` writes and agree with the geometry: `status` "solved" (another status is
  "the file says it did not solve"), `length` and `cusps` those of the path (length within the position
  tolerance, a fraction of the vehicle), `step` > 0, `pose_fields` x, y, theta[, direction] as the poses;
- the primitives, when present, are the path; the poses must walk it (`starplanner.pathwalk`): each on the
  curve within the position tolerance, with its heading (0.5 deg) and driving direction, in order along it,
  at most `step` apart along the curve (on an arc of curvature k also at most `arc_max_turn_rad` / |k|, where
  given), from its start to its end;
- without primitives the poses are the path (`Path.from_poses`), closed by a zero-length piece at the last
  pose, so the last pose's heading is checked like every junction's and is the heading that must reach the
  goal; each step between consecutive poses at most the spacing above.

Every field is checked before any geometry is built, so a bad file is a one-line `PathFileError`, never a
traceback; comparing poses with primitives is bounded (`pathwalk.MAX_POSE_PAIRS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path as FilePath

import numpy as np

from starplanner.files import read_mapping
from starplanner.path import Path, Primitive, line
from starplanner.pathwalk import MAX_POSE_PAIRS, Tolerances, piece_problems, walk_problems
from starplanner.scene import Pose, Scene

__all__ = ["MAX_POSE_PAIRS", "PathFile", "PathFileError", "agreement_problems", "check_path_file",
           "parse_poses", "parse_primitives", "read_path_file"]

MAX_PRIMITIVE_LENGTH = 1e15  # m: far beyond any representable scene, and sums of such stay finite
_PRIMITIVE_KEYS = ("x", "y", "theta", "length", "curvature", "direction")
STATUSES = ("solved", "failed", "timeout")
POSE_FIELDS = (["x", "y", "theta"], ["x", "y", "theta", "direction"])
UNITS = {"length": "m", "angle": "rad", "time": "s", "curvature": "1/m"}
_META = ("status", "reason", "planner", "scene", "units", "angle_unit", "planning_time_s", "budget_ended_by",
         "length", "cusps", "step", "arc_max_turn_rad", "pose_fields")
#: what `check` needs besides the geometry: what `plan` writes into every file
CHECK_NEEDS = ("status", "length", "cusps", "step", "pose_fields", "poses")


class PathFileError(ValueError):
    """A path file that cannot be read or whose fields are malformed; the message names the file and field."""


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


def _number(v, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise PathFileError(f"{where}: expected a number, got {_kind(v)}")
    try:
        f = float(v)
    except OverflowError:
        raise PathFileError(f"{where}: number too large") from None
    if not math.isfinite(f):
        raise PathFileError(f"{where}: non-finite number {v!r}")
    return f


def _direction(v, where: str) -> int:
    d = _number(v, where)
    if d not in (1.0, -1.0):
        raise PathFileError(f"{where}: direction must be 1 or -1, got {v!r}")
    return int(d)


def _kind(v) -> str:
    return "null" if v is None else type(v).__name__


def parse_primitives(rows, where: str = "primitives") -> tuple[Primitive, ...]:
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
        x, y, th, length, k = (_number(r[key], f"{w}.{key}") for key in _PRIMITIVE_KEYS[:5])
        if not 0.0 <= length <= MAX_PRIMITIVE_LENGTH:
            raise PathFileError(f"{w}.length: must be in [0, {MAX_PRIMITIVE_LENGTH:g}] m, got {length!r}")
        out.append(Primitive(Pose(x, y, th), length, k, _direction(r["direction"], f"{w}.direction")))
    return tuple(out)


def parse_poses(rows, where: str = "poses") -> np.ndarray:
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
        row = [_number(v, f"{w}[{j}]") for j, v in enumerate(r[:3])]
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


def _positive(v, where: str) -> float:
    f = _number(v, where)
    if not f > 0:
        raise PathFileError(f"{where}: must be > 0, got {v!r}")
    return f


def _optional(v, where: str, parse):
    return None if v is None else parse(v, where)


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
    if v not in POSE_FIELDS:
        raise PathFileError(f"{where}: must be [x, y, theta] or [x, y, theta, direction], got {v!r}")
    return v


def _budget_ended_by(v, where: str):
    """None, "time" or "iterations" (`PlanResult.budget_ended_by`)."""
    if v not in (None, "time", "iterations"):
        raise PathFileError(f"{where}: expected null, \"time\" or \"iterations\", got {v!r}")
    return v


_PARSERS = {
    "status": _status, "reason": lambda v, w: _optional(v, w, _text), "planner": lambda v, w: _optional(v, w, _text),
    "scene": lambda v, w: _optional(v, w, _text), "units": _units, "angle_unit": _angle_unit,
    "planning_time_s": lambda v, w: _optional(v, w, _number), "length": lambda v, w: _optional(v, w, _number),
    "cusps": lambda v, w: _optional(v, w, _count), "step": _positive, "arc_max_turn_rad": _positive,
    "pose_fields": _pose_fields, "budget_ended_by": _budget_ended_by,
}


def parse_meta(data: dict) -> dict:
    """Every metadata key of a path file, checked (PathFileError on an unknown key or a bad value)."""
    unknown = [str(k) for k in data if k not in _META and k not in ("poses", "primitives")]
    if unknown:
        raise PathFileError(f"unknown key(s) {', '.join(unknown)}")
    return {k: _PARSERS[k](data[k], k) for k in _META if k in data}


def read_path_file(path: str | FilePath) -> PathFile:
    """A `plan` output file with every field validated (PathFileError, one line, naming the field)."""
    data = read_mapping(path, PathFileError)
    try:
        meta = parse_meta(data)
        prims = parse_primitives(data["primitives"]) if "primitives" in data else ()
        poses = parse_poses(data["poses"]) if "poses" in data else np.zeros((0, 3))
        fields = meta.get("pose_fields")
        if fields is not None and len(poses) and poses.shape[1] != len(fields):
            raise PathFileError(f"pose_fields: {len(fields)} fields, but the poses have {poses.shape[1]} values")
    except PathFileError as exc:
        raise PathFileError(f"{path}: {exc}") from None
    if not prims and not len(poses):
        raise PathFileError(f"{path}: no poses in the path file (status {data.get('status')!r})")
    return PathFile(str(path), prims, poses, data.get("status"), meta)


# -- checking ------------------------------------------------------------------------------------------

def tolerances(scene: Scene, path: Path) -> Tolerances:
    """The position and heading tolerances of the validator; arc lengths to a billionth of the vehicle plus the
    rounding of the path's length and the scene's extent."""
    from starplanner.metrics import HEADING_TOLERANCE, position_tolerance
    from starplanner.precision import vehicle_size

    along = 1e-9 * vehicle_size(scene.vehicle) + 1e-12 * max(path.length, scene.extent)
    return Tolerances(position_tolerance(scene), HEADING_TOLERANCE, along)


def agreement_problems(prims: tuple[Primitive, ...], poses: np.ndarray, pos_tol: float, heading_tol: float,
                       step: float = math.inf, max_turn: float | None = None, along: float = 1e-9) -> list[str]:
    """Why the poses do not walk the primitives' path (on the curve with its heading and direction, in order,
    at most `step` apart along it, from its start to its end), or []. Poses and primitives in the same frame
    (`pathwalk.walk_problems`)."""
    return walk_problems(prims, poses, step, max_turn, Tolerances(pos_tol, heading_tol, along))


def meta_problems(pf: PathFile, path: Path, tol: float) -> list[str]:
    """Where the file's metadata does not describe its path (the keys `check` needs are there)."""
    meta, problems = pf.meta, []
    if meta["status"] != "solved":
        problems.append(f"the file says it did not solve (status {meta['status']!r})")
    if meta["length"] is None or abs(meta["length"] - path.length) > tol:
        problems.append(f"length: the file says {meta['length']!r} m, the path is {path.length:.6g} m long")
    if meta["cusps"] is None or meta["cusps"] != path.cusps:
        problems.append(f"cusps: the file says {meta['cusps']!r}, the path has {path.cusps}")
    if not len(pf.poses):
        problems.append("the file has no poses (plan writes them every step along the path)")
    return problems


def check_path_file(pf: PathFile, scene: Scene):
    """`evaluate` of the file's path in the scene, with the metadata against the geometry and the poses'
    walk along the primitives (or, for poses alone, the spacing of the steps between them)."""
    from starplanner.frame import local_frame
    from starplanner.metrics import evaluate

    missing = [k for k in CHECK_NEEDS if k not in pf.meta and k != "poses"]
    if missing:
        raise PathFileError(f"{pf.source}: missing key(s) {', '.join(missing)} (check reads what plan writes)")
    path = pf.path()
    m = evaluate(path, scene)
    frame = local_frame(scene)
    local = frame.path_to_local(path)
    tol = tolerances(scene, local)
    extra = meta_problems(pf, path, tol.position)
    step, max_turn = pf.meta["step"], pf.meta.get("arc_max_turn_rad")
    if pf.primitives and len(pf.poses):
        poses = pf.poses.copy()
        poses[:, 0] -= frame.dx
        poses[:, 1] -= frame.dy
        extra += walk_problems(local.primitives, poses, step, max_turn, tol)
    elif len(pf.poses):
        extra += piece_problems(local.primitives, step, max_turn, tol.along)
    if not extra:
        return m
    return replace(m, valid=False, problems=m.problems + tuple(extra))
