"""Path files (what `starplanner plan` writes): reading them with every field validated, and checking them.

A path file holds `primitives` (the exact path: x, y, theta in radians, length, curvature, direction) and/or
`poses` (rows x, y, theta[, direction] sampled along it). `check` reads both:

- the primitives, when present, are the path; every pose must then lie on the primitives' curve within the
  position tolerance, with the curve's heading there (0.5 deg) and its driving direction, and the first and
  last poses must be the path's start and end;
- without primitives the poses are the path (`Path.from_poses`), closed by a zero-length piece at the last
  pose, so the last pose's heading is checked like every junction's and is the heading that must reach the
  goal.

Every field is checked (types, finiteness, ranges) before any geometry is built, so a bad file is a
one-line `PathFileError`, never a traceback; comparing poses with primitives works in bounded chunks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path as FilePath

import numpy as np

from starplanner.files import read_mapping
from starplanner.path import Path, Primitive, line
from starplanner.scene import Pose, Scene

MAX_PRIMITIVE_LENGTH = 1e15  # m: far beyond any representable scene, and sums of such stay finite
MAX_POSE_PAIRS = 100_000_000  # poses x primitives compared for agreement (a few seconds)
_PAIR_CHUNK = 200_000  # pairs per chunk: about 50 MB of temporaries
_PRIMITIVE_KEYS = ("x", "y", "theta", "length", "curvature", "direction")


class PathFileError(ValueError):
    """A path file that cannot be read or whose fields are malformed; the message names the file and field."""


@dataclass(frozen=True)
class PathFile:
    source: str
    primitives: tuple[Primitive, ...]
    poses: np.ndarray  # (N, 3) or (N, 4)
    status: object = None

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
        raise PathFileError(f"{where}: expected a number, got {type(v).__name__ if v is not None else 'null'}")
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


def parse_primitives(rows, where: str = "primitives") -> tuple[Primitive, ...]:
    if not isinstance(rows, list):
        raise PathFileError(f"{where}: expected a list, got {type(rows).__name__}")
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
        raise PathFileError(f"{where}: expected a list, got {type(rows).__name__}")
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


def read_path_file(path: str | FilePath) -> PathFile:
    """A `plan` output file with every field validated (PathFileError, one line, naming the field)."""
    data = read_mapping(path, PathFileError)
    try:
        prims = parse_primitives(data.get("primitives") or [])
        poses = parse_poses(data.get("poses") or [])
    except PathFileError as exc:
        raise PathFileError(f"{path}: {exc}") from None
    if not prims and not len(poses):
        raise PathFileError(f"{path}: no poses in the path file (status {data.get('status')!r})")
    return PathFile(str(path), prims, poses, data.get("status"))


# -- agreement of poses with primitives ----------------------------------------------------------------

def _nearest_on(prims: tuple[Primitive, ...], poses: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For poses (n, >=3) and primitives (m): distance to each primitive's nearest point, heading error there,
    and the primitive's direction, each (n, m)."""
    x0 = np.array([p.start.x for p in prims])
    y0 = np.array([p.start.y for p in prims])
    th0 = np.array([p.start.theta for p in prims])
    L = np.array([p.length for p in prims])
    k = np.array([p.curvature if p.is_arc else 0.0 for p in prims])
    s = np.array([p.direction for p in prims], dtype=float)
    px, py, pth = (poses[:, j:j + 1] for j in range(3))
    arc = k != 0
    ks = np.where(arc, k, 1.0)
    # lines: project onto the segment
    ux, uy = s * np.cos(th0), s * np.sin(th0)
    t = np.clip((px - x0) * ux + (py - y0) * uy, 0.0, L)
    qx, qy, qth = x0 + t * ux, y0 + t * uy, np.broadcast_to(th0, t.shape)
    # arcs: the position angle about the centre turns with the heading
    cx, cy = x0 - np.sin(th0) / ks, y0 + np.cos(th0) / ks
    r = 1.0 / np.abs(ks)
    a0 = np.arctan2(y0 - cy, x0 - cx)
    sweep = s * k * L
    sg = np.where(sweep < 0, -1.0, 1.0)
    delta = np.mod((np.arctan2(py - cy, px - cx) - a0) * sg, 2 * math.pi)
    span = np.abs(sweep)
    beyond = (span < 2 * math.pi) & (delta > span)
    delta = np.where(beyond, np.where(delta - span < 2 * math.pi - delta, span, 0.0), delta)
    ax, ay = cx + r * np.cos(a0 + sg * delta), cy + r * np.sin(a0 + sg * delta)
    ath = th0 + sg * delta
    qx, qy, qth = np.where(arc, ax, qx), np.where(arc, ay, qy), np.where(arc, ath, qth)
    dist = np.hypot(px - qx, py - qy)
    herr = np.abs((pth - qth + math.pi) % (2 * math.pi) - math.pi)
    return dist, herr, np.broadcast_to(s, dist.shape)


def agreement_problems(prims: tuple[Primitive, ...], poses: np.ndarray, pos_tol: float,
                       heading_tol: float) -> list[str]:
    """Why the poses do not describe the primitives' path (each on the curve with its heading and direction,
    the first at the start, the last at the end), or []. Poses and primitives in the same frame."""
    n, m = len(poses), len(prims)
    if n == 0 or m == 0:
        return []
    if n * m > MAX_POSE_PAIRS:
        return [f"{n} poses x {m} primitives is too many to compare (cap {MAX_POSE_PAIRS:,})"]
    bad = []
    chunk = max(1, _PAIR_CHUNK // m)
    for i0 in range(0, n, chunk):
        p = poses[i0:i0 + chunk]
        dist, herr, s = _nearest_on(prims, p)
        ok = (dist <= pos_tol) & (herr <= heading_tol)
        if p.shape[1] == 4:
            ok &= s == p[:, 3:4]
        bad.extend((i0 + np.flatnonzero(~ok.any(axis=1))).tolist())
    problems = []
    if bad:
        problems.append(f"{len(bad)} of {n} poses are not on the primitives' curve (first: pose {bad[0]})")
    path = Path(prims)
    for label, pose, want in (("first", poses[0], path.start), ("last", poses[-1], path.end)):
        got = Pose(*(float(v) for v in pose[:3]))
        if got.distance(want) > pos_tol or got.heading_error(want) > heading_tol:
            problems.append(f"the {label} pose is not the path's {'start' if label == 'first' else 'end'} "
                            f"(off by {got.distance(want):.3g} m, {math.degrees(got.heading_error(want)):.3g} deg)")
    return problems


def check_path_file(pf: PathFile, scene: Scene):
    """`evaluate` of the file's path in the scene, with the poses' agreement with the primitives."""
    from starplanner.frame import local_frame
    from starplanner.metrics import HEADING_TOLERANCE, evaluate, position_tolerance

    path = pf.path()
    m = evaluate(path, scene)
    if not pf.primitives or not len(pf.poses):
        return m
    frame = local_frame(scene)
    poses = pf.poses.copy()
    poses[:, 0] -= frame.dx
    poses[:, 1] -= frame.dy
    extra = agreement_problems(frame.path_to_local(path).primitives, poses, position_tolerance(scene),
                               HEADING_TOLERANCE)
    if not extra:
        return m
    return replace(m, valid=False, problems=m.problems + tuple(extra))
