"""Checking a path file against its scene: what `starplanner check` says, and what `plan` holds every file it
would write as solved to (`starplanner.pathfile` reads and writes the files).

`check_path_file` trusts nothing in the file:

- the metadata must be what `plan` writes and agree with the geometry: `status` "solved" (another status is
  "the file says it did not solve"), `length` and `cusps` those of the path (length within the position
  tolerance, a fraction of the vehicle), `step` the spacing of the poses written (null exactly when there are
  none, and no longer than the scene's diagonal: no line of a path in the scene is longer, so a larger step
  says nothing of the poses), `pose_fields` x, y, theta[, direction] as the poses;
- the primitives, when present, are the path; the poses must walk it (`starplanner.pathwalk`): each on the
  curve within the position tolerance, with its heading (0.5 deg) and driving direction, in order along it,
  at most `step` apart along the curve (on an arc of curvature k also at most `arc_max_turn_rad` / |k|, where
  given), from its start to its end;
- without primitives the poses are the path (`Path.from_poses`), closed by a zero-length piece at the last
  pose, so the last pose's heading is checked like every junction's and is the heading that must reach the
  goal; each step between consecutive poses at most the spacing above;
- the path is scored by the validator (`starplanner.metrics.evaluate`), which bounds each junction's gap and
  heading jump; what no single junction shows is bounded here: the motion all junctions hide together (their
  gaps, and their heading jumps times the vehicle's circumradius, the farthest any point of the body moves
  when it turns in place) must stay within the position tolerance, so that a car cannot slide, turn or jump
  in thousands of steps each below the per-junction limit.
"""

from __future__ import annotations

import math
from dataclasses import replace

from starplanner.path import Path
from starplanner.pathfile import PathFile, PathFileError
from starplanner.pathwalk import Tolerances, piece_problems, walk_problems
from starplanner.scene import Scene

__all__ = ["CHECK_NEEDS", "check_path_file", "hidden_motion", "tolerances"]

#: what `check` needs besides the geometry: what `plan` writes into every file
CHECK_NEEDS = ("status", "length", "cusps", "step", "pose_fields")


def tolerances(scene: Scene, path: Path) -> Tolerances:
    """The position and heading tolerances of the validator; arc lengths to a billionth of the vehicle plus the
    rounding of the path's length and the scene's extent."""
    from starplanner.metrics import HEADING_TOLERANCE, position_tolerance
    from starplanner.precision import vehicle_size

    along = 1e-9 * vehicle_size(scene.vehicle) + 1e-12 * max(path.length, scene.extent)
    return Tolerances(position_tolerance(scene), HEADING_TOLERANCE, along)


def hidden_motion(path: Path, vehicle) -> tuple[float, float]:
    """What the junctions of `path` move the vehicle without driving: the sum of their position gaps (m) and
    of their heading jumps (rad). Each jump of dtheta moves a point of the body by at most dtheta times the
    circumradius, so gaps + circumradius x jumps bounds how far any point of the body moved in all."""
    junctions = path.junction_errors()
    return math.fsum(g for _, g, _ in junctions), math.fsum(h for _, _, h in junctions)


def _hidden_motion_problems(local: Path, scene: Scene, pos_tol: float) -> list[str]:
    gaps, turns = hidden_motion(local, scene.vehicle)
    d = scene.vehicle.circumradius
    moved = gaps + d * turns
    if moved <= pos_tol:
        return []
    return [f"the junctions move the vehicle {moved:.3g} m without driving (gaps {gaps:.3g} m, heading jumps "
            f"{turns:.3g} rad x circumradius {d:.3g} m), more than the position tolerance {pos_tol:.3g} m in all"]


def meta_problems(pf: PathFile, path: Path, tol: float, scene: Scene) -> list[str]:
    """Where the file's metadata does not describe its path (the keys `check` needs are there)."""
    meta, problems = pf.meta, []
    if meta["status"] != "solved":
        problems.append(f"the file says it did not solve (status {meta['status']!r})")
    if meta["length"] is None or abs(meta["length"] - path.length) > tol:
        problems.append(f"length: the file says {meta['length']!r} m, the path is {path.length:.6g} m long")
    if meta["cusps"] is None or meta["cusps"] != path.cusps:
        problems.append(f"cusps: the file says {meta['cusps']!r}, the path has {path.cusps}")
    step = meta["step"]
    xmin, ymin, xmax, ymax = scene.bounds
    diagonal = math.hypot(xmax - xmin, ymax - ymin)
    if not len(pf.poses) and step is not None:
        problems.append("the file has no poses (plan writes them every step along the path)")
    elif len(pf.poses) and step is None:
        problems.append(f"step: null says no poses were written, but the file has {len(pf.poses)}")
    elif step is not None and step > diagonal:
        problems.append(f"step: {step:.6g} m is more than the scene's diagonal {diagonal:.6g} m, the longest line "
                        "a path in it can hold: the poses' spacing must be at most that")
    return problems


def check_path_file(pf: PathFile, scene: Scene, with_clearance: bool = True):
    """`evaluate` of the file's path in the scene, with the metadata against the geometry, the motion hidden
    in the junctions, and the poses' walk along the primitives (or, for poses alone, the spacing of the steps
    between them): the module's docstring says what each is held to.

    Parameters
    ----------
    pf : PathFile
        The file as read (`starplanner.pathfile.read_path_file`).
    scene : Scene
        The scene it is checked in.
    with_clearance : bool
        Whether to sample clearances (a metric; the verdict is the same without).

    Returns
    -------
    starplanner.metrics.Metrics
        The validator's metrics, `valid` False and the file's problems added where the file breaks a rule.
    """
    from starplanner.frame import local_frame
    from starplanner.metrics import evaluate

    missing = [k for k in CHECK_NEEDS if k not in pf.meta]
    if missing:
        raise PathFileError(f"{pf.source}: missing key(s) {', '.join(missing)} (check reads what plan writes)")
    path = pf.path()
    m = evaluate(path, scene, with_clearance=with_clearance)
    frame = local_frame(scene)
    local = frame.path_to_local(path)
    tol = tolerances(scene, local)
    extra = meta_problems(pf, path, tol.position, scene) + _hidden_motion_problems(local, scene, tol.position)
    step, max_turn = pf.meta["step"], pf.meta.get("arc_max_turn_rad")
    if pf.primitives and len(pf.poses) and step is not None:
        poses = pf.poses.copy()
        poses[:, 0] -= frame.dx
        poses[:, 1] -= frame.dy
        extra += walk_problems(local.primitives, poses, step, max_turn, tol)
    elif len(pf.poses) and step is not None:
        extra += piece_problems(local.primitives, step, max_turn, tol.along)
    if not extra:
        return m
    return replace(m, valid=False, problems=m.problems + tuple(extra))
