"""`starplanner check`: a path file scored against a scene, every metric with its unit, and a hint where the
headings look like degrees."""

from __future__ import annotations

import math
import re

import numpy as np

from starplanner.cli.commands import UsageError
from starplanner.scene import load_scene

#: The unit of each metric `check` prints ("" for counts and verdicts); angles are also given in degrees.
METRIC_UNITS = {"length": "m", "cusps": "", "max_curvature": "1/m", "normalized_curvature": "rad", "aol": "rad/m",
                "min_clearance": "m", "mean_clearance": "m", "collision_free": "", "first_collision_s": "m",
                "first_collision_what": "", "start_position_error": "m", "start_heading_error": "rad",
                "goal_position_error": "m", "goal_heading_error": "rad", "max_junction_gap": "m",
                "max_junction_heading_gap": "rad", "valid": ""}
_OFF_CURVE = re.compile(r"(\d+) of (\d+) poses are not on the primitives' curve")


def metric_line(name: str, value) -> str:
    """One metric as `check` prints it: name, value and unit (radians also in degrees)."""
    unit = METRIC_UNITS.get(name, "")
    if isinstance(value, float):
        text = f"{value:.6g}" + (f" {unit}" if unit else "")
        if unit == "rad" and math.isfinite(value):
            text += f" ({math.degrees(value):.4g} deg)"
        return f"{name:26s} {text}"
    return f"{name:26s} {value}"


def _in_radians(pf, poses: bool = True, primitives: bool = True):
    """The path file `pf` with its headings read as degrees and converted to radians."""
    from dataclasses import replace

    from starplanner.path import Primitive
    from starplanner.scene import Pose

    p = pf.poses.copy()
    if poses and len(p):
        p[:, 2] = np.radians(p[:, 2])
    prims = tuple(Primitive(Pose(q.start.x, q.start.y, math.radians(q.start.theta)), q.length, q.curvature,
                            q.direction) for q in pf.primitives) if primitives else pf.primitives
    return replace(pf, poses=p, primitives=prims)


def degrees_hint(pf, scene, metrics, meta: dict) -> str | None:
    """A hint when an invalid path file's headings look like degrees (path files give theta in radians): most
    poses off the primitives' curve (or no primitives), and the headings beyond 2 pi in magnitude or valid once
    converted from degrees. None otherwise.

    Parameters
    ----------
    pf : starplanner.pathfile.PathFile
        The path file as read.
    scene : Scene
        The scene it was checked in.
    metrics : starplanner.metrics.Metrics
        Its check (`check_path_file`).
    meta : dict
        The file's metadata (its `angle_unit` / `units.angle`).

    Returns
    -------
    str or None
        The hint, one line.
    """
    from starplanner.pathcheck import check_path_file
    from starplanner.pathfile import PathFileError

    if metrics.valid:
        return None
    units = meta.get("units") if isinstance(meta.get("units"), dict) else {}
    declared = meta.get("angle_unit", units.get("angle"))
    thetas = np.concatenate([pf.poses[:, 2] if len(pf.poses) else np.zeros(0),
                             np.array([q.start.theta for q in pf.primitives], dtype=float)])
    counts = [hit.groups() for hit in map(_OFF_CURVE.search, metrics.problems) if hit]
    if pf.primitives and len(pf.poses) and not any(int(a) > int(b) / 2 for a, b in counts):
        return None  # the poses lie on the curve: the headings agree with one another, whatever their unit
    beyond = bool(len(thetas)) and float(np.abs(thetas).max()) > 2 * math.pi + 1e-9
    fits = None
    for what, kw in (("the headings", {}), ("the poses' headings", {"primitives": False}),
                     ("the primitives' headings", {"poses": False})):
        try:
            if check_path_file(_in_radians(pf, **kw), scene).valid:
                fits = what
                break
        except (PathFileError, ValueError):
            continue
    if not (beyond or fits):
        return None
    said = f"the file declares {declared!r}" if declared is not None else "the file declares no angle unit"
    why = (f"read as degrees, {fits} make the path valid" if fits else
           f"|theta| reaches {float(np.abs(thetas).max()):.4g}, beyond 2 pi")
    return (f"headings look like degrees ({why}); path files give theta in radians, and {said}: convert with "
            f"radians(theta)")


def cmd_check(args) -> int:
    from starplanner.pathcheck import check_path_file
    from starplanner.pathfile import PathFileError, read_path_file

    scene = load_scene(args.scene)
    try:
        pf = read_path_file(args.path)
        m = check_path_file(pf, scene)  # the poses and the primitives, and their agreement
    except PathFileError as exc:
        raise UsageError(str(exc)) from None
    for k, v in m.as_dict().items():
        if k != "problems":
            print(metric_line(k, v))
    if (t := pf.meta.get("planning_time_s")) is not None:
        print(f"{'planning_time_s':26s} {t:.6g} s (from the path file)")
    if pf.meta.get("budget_ended_by"):
        print(f"{'budget_ended_by':26s} {pf.meta['budget_ended_by']} (from the path file)")
    for p in m.problems:
        print(f"problem: {p}")
    if hint := degrees_hint(pf, scene, m, pf.meta):
        print(f"hint: {hint}")
    print("VALID" if m.valid else "INVALID")
    return 0 if m.valid else 1
