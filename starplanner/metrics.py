"""One metrics module: every planner's path is scored here, never by the planner itself.

`evaluate(path, scene)` returns `Metrics`, including the single `valid` verdict: collision-free (swept body,
see collision.py, by the world's `validator_checker`, which shares no state with the planners' checker: its own
STRtree and its own prepared world), curvature <= 1/R, heading continuous along the path (exact primitives are
continuous within themselves; the junctions are checked), and start and goal reached within 1 cm and 0.5 degrees
(scaled to the scene for very small scenes).

Bench-MR's smoothness measures, defined on exact primitives rather than on sampled points:
- normalised curvature: sum over pieces of |curvature| * length (= total absolute turning, radians);
- AOL (angle over length): total absolute heading change divided by path length.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from starplanner.collision import Collision, CollisionChecker, SweepTooLarge
from starplanner.frame import local_frame
from starplanner.path import Path
from starplanner.precision import coordinate_resolution, vehicle_size
from starplanner.scene import Scene

POSITION_TOLERANCE = 0.01  # m: start and goal reached within 1 cm
HEADING_TOLERANCE = math.radians(0.5)
CURVATURE_RTOL = 1e-6
JUNCTION_HEADING_TOLERANCE = 1e-6  # rad: heading continuity between consecutive primitives
MAX_CLEARANCE_SAMPLES = 100_000  # bounds the clearance sampling of very long paths


@dataclass(frozen=True)
class Metrics:
    length: float
    cusps: int
    max_curvature: float
    normalized_curvature: float
    aol: float
    min_clearance: float
    mean_clearance: float
    collision_free: bool
    first_collision_s: float | None
    first_collision_what: str | None
    start_position_error: float
    start_heading_error: float
    goal_position_error: float
    goal_heading_error: float
    max_junction_gap: float
    max_junction_heading_gap: float
    valid: bool
    problems: tuple[str, ...] = field(default_factory=tuple)

    def as_dict(self) -> dict:
        d = asdict(self)
        d["problems"] = list(self.problems)
        return d


def position_tolerance(scene: Scene) -> float:
    """1 cm, but never more than a thousandth of the vehicle (scenes drawn in millimetres or smaller)."""
    return min(POSITION_TOLERANCE, 1e-3 * min(scene.vehicle.length, scene.vehicle.width))


def evaluate(path: Path, scene: Scene, clearance_step: float | None = None,
             with_clearance: bool = True) -> Metrics:
    """Score `path` in `scene` with the shared collision model: every metric and the one `valid` verdict.

    Parameters
    ----------
    path : Path
        Exact primitives (lines and arcs), in the scene's frame.
    scene : Scene
        The query the path is for (its start, goal, world and vehicle).
    clearance_step : float, optional
        Spacing of the clearance samples (default a quarter of the vehicle's smaller side); a metric only, the
        collision verdict is the exact sweep.
    with_clearance : bool
        Whether to sample clearances (the validator does not).

    Returns
    -------
    Metrics
        Length, cusps, curvature, smoothness, clearance, start and goal errors, junction gaps, and `valid` with
        the `problems` that make a path invalid.

    Examples
    --------
    >>> from starplanner import Pose, Scene, Vehicle, line, Path
    >>> s = Scene.build("open", (0, 0, 10, 10), [], Vehicle(1.0, 0.6, 1.0), Pose(1, 5, 0), Pose(9, 5, 0))
    >>> m = evaluate(Path([line(s.start, 8.0)]), s)
    >>> m.valid, m.length, m.cusps
    (True, 8.0, 0)
    >>> evaluate(Path([line(s.start, 7.0)]), s).problems
    ('does not reach the goal (off by 1 m, 0 deg)',)
    """
    if not path:
        return Metrics(0.0, 0, 0.0, 0.0, 0.0, 0.0, 0.0, False, None, None, math.inf, math.pi, math.inf,
                       math.pi, 0.0, 0.0, False, ("empty path",))
    # what a caller-frame file can resolve between two primitives, never more than the position tolerance
    gap_floor = min(coordinate_resolution(scene.bounds), position_tolerance(scene))
    frame = local_frame(scene)  # checked in the frame it is planned in: the scene centred on the origin
    path, scene = frame.path_to_local(path), frame.scene(scene)
    checker = validator_checker(scene)
    length, max_k, turning = path.length, path.max_curvature, path.total_turning
    problems = _kinematic_problems(path, scene, gap_floor)
    s_err, s_herr = path.start.distance(scene.start), path.start.heading_error(scene.start)
    g_err, g_herr = path.end.distance(scene.goal), path.end.heading_error(scene.goal)
    pos_tol = position_tolerance(scene)
    if s_err > pos_tol or s_herr > HEADING_TOLERANCE:
        problems.append(f"does not start at the start (off by {s_err:.3g} m, {math.degrees(s_herr):.3g} deg)")
    if g_err > pos_tol or g_herr > HEADING_TOLERANCE:
        problems.append(f"does not reach the goal (off by {g_err:.3g} m, {math.degrees(g_herr):.3g} deg)")
    try:
        checker.sweep_size(path)  # refuses, before allocating, a sweep too large to check
    except SweepTooLarge as exc:
        problems.append(str(exc))
        hit = Collision(0.0, path.start, "an unbounded sweep")
        with_clearance = False
    else:
        hit = checker.first_collision(path)
        if hit is not None:
            problems.append(f"collides with {hit.what} at s = {hit.s:.3f} m")
    junctions = path.junction_errors()
    gap = max((g for _, g, _ in junctions), default=0.0)
    hgap = max((h for _, _, h in junctions), default=0.0)

    clear = _clearances(path, checker, clearance_step, with_clearance)
    return Metrics(
        length=length, cusps=path.cusps, max_curvature=max_k, normalized_curvature=turning,
        aol=turning / length if length > 0 else 0.0, min_clearance=float(clear.min()),
        mean_clearance=float(clear.mean()), collision_free=hit is None,
        first_collision_s=None if hit is None else hit.s,
        first_collision_what=None if hit is None else hit.what,
        start_position_error=s_err,
        start_heading_error=s_herr,
        goal_position_error=g_err,
        goal_heading_error=g_herr,
        max_junction_gap=gap,
        max_junction_heading_gap=hgap,
        valid=not problems,
        problems=tuple(problems),
    )


def validator_checker(scene) -> CollisionChecker:
    """The validator's own checker: the world's `validator_checker` (no state a planner's checker holds, its
    prepared world least of all, is trusted), or for a scene-like object without a world a fresh one."""
    world = getattr(scene, "world", scene)
    checker = getattr(world, "validator_checker", None)
    return checker if isinstance(checker, CollisionChecker) else CollisionChecker(scene)


def _clearances(path: Path, checker, step: float | None, wanted: bool) -> np.ndarray:
    """Footprint clearances sampled along the path (a metric, not the verdict): every quarter of the vehicle, at
    most MAX_CLEARANCE_SAMPLES; NaN where not wanted."""
    step = step or max(0.25 * vehicle_size(checker.vehicle), path.length / MAX_CLEARANCE_SAMPLES)
    samples = path.sample(step) if wanted else np.zeros((0, 4))
    return checker.clearances(samples[:, :3]) if len(samples) else np.full(1, np.nan)


def _kinematic_problems(path: Path, scene: Scene, gap_floor: float) -> list[str]:
    """What makes the path undrivable for the vehicle: curvature beyond 1/R, reversing where it cannot, gaps and
    heading jumps at the junctions."""
    problems = []
    max_k, kmax = path.max_curvature, scene.vehicle.max_curvature
    if max_k > kmax * (1 + CURVATURE_RTOL):
        problems.append(f"curvature {max_k:.6g} exceeds 1/R = {kmax:.6g}")
    if not scene.vehicle.can_reverse and path.cusps + sum(p.direction < 0 for p in path.moving()):
        problems.append("the vehicle cannot reverse but the path does")
    junctions = path.junction_errors()
    gap = max((g for _, g, _ in junctions), default=0.0)
    hgap = max((h for _, _, h in junctions), default=0.0)
    if gap > max(position_tolerance(scene) * 1e-2, gap_floor):
        problems.append(f"path is not continuous: gap {gap:.3g} at a junction")
    if hgap > JUNCTION_HEADING_TOLERANCE:
        problems.append(f"heading jumps by {math.degrees(hgap):.4g} deg at a junction")
    return problems


def validate(path: Path, scene: Scene) -> tuple[bool, tuple[str, ...]]:
    """The shared `valid` verdict with its reasons: what `Planner.plan` holds every solved path to.

    Parameters
    ----------
    path : Path
        Exact primitives.
    scene : Scene
        The query.

    Returns
    -------
    (bool, tuple of str)
        Whether the path is collision-free (swept body), within the curvature bound, continuous, reversing only
        if the vehicle can, and from the start to the goal; and the problems where it is not.

    Examples
    --------
    >>> import shapely
    >>> from starplanner import Pose, Scene, Vehicle, line, Path
    >>> s = Scene.build("wall", (0, 0, 10, 10), [shapely.box(4, 0, 6, 10)], Vehicle(1.0, 0.6, 1.0),
    ...                 Pose(1, 5, 0), Pose(9, 5, 0))
    >>> validate(Path([line(s.start, 8.0)]), s)
    (False, ('collides with obstacle 0 at s = 2.500 m',))
    """
    m = evaluate(path, scene, with_clearance=False)
    return m.valid, m.problems
