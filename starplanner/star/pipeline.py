"""The paper's planner, section 3, as one pipeline: offset -> visibility -> PA -> PS -> headings -> PC.

Read `plan_pipeline` top to bottom: it is the paper's sequence, and every stage's output is kept in
`StarArtefacts` so figures and tests can show it. Its settings are a `StarSettings` (the planners `star` and
`star-paper` are presets of it, `star.presets`); it returns a `StarResult`. The pieces live by concern:
`candidates` (PA candidates), `assemble` (PC from PS and the end maneuvers), `join` (the PC candidates ranked),
`centring` (the centring move), `clearance` (the paper's clearance model), `failure` (reasons).

Where the paper is silent and something must still be sound:
- PS that does not fit (fillets overlapping on a short segment, or an arc clipping another obstacle): the
  next shortest PA is tried (Yen's k shortest paths), up to `k_paths`.
- Joining the headings: each end is a turning circle (an R-geodesic, left or right) or the point itself
  (aligned, or the Star maneuver there). All combinations are built; geodesics are preferred to Star
  maneuvers (the paper's order), then the shortest that is clear wins.
- No maneuver fits at the start or goal (d_min too small, or the point inside an offset polygon): the
  paper's centring move, a straight run along the current heading, then the pipeline again from there
  (centring.py: `star-paper` moves to the point of that line with the largest d_min, as the paper says;
  `star` and `star-reverse` try fixed steps of R/2 up to 4 R and keep the shortest PC).
- One extension point, not used by the paper: `legs`, a policy offering other ways of driving PS
  (`assemble.LegPolicy`; `starplanner.plus.reverse` drives a leg in reverse, the planner `star-reverse`).
- Clearance: the planner holds every piece to the paper's model, the tracking point at least d from every
  obstacle and inside the workspace shrunk by d (which keeps the rectangle inside the disk of radius d), and
  the result is then checked by the shared validator before it is returned.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from starplanner.bounded import HEAVY_WORK, TIMED_OUT, OutOfMemory, call_within, polygon_work
from starplanner.params import check_fields, choice, declared, flag, integer, number, setting
from starplanner.path import Path, Primitive, line
from starplanner.planner import NEVER, Termination
from starplanner.precision import vehicle_size
from starplanner.scene import Pose, Scene
from starplanner.star.assemble import FORWARD, PAPER_LEGS, Assembler, EndManeuver, LegPolicy, Legs, Reversal
from starplanner.star.candidates import CornerSource, PACandidate, PASearch, PASource, TooLarge
from starplanner.star.centring import fixed_step_moves, paper_moves
from starplanner.star.clearance import DiskClearance
from starplanner.star.context import Query, Setup
from starplanner.star.failure import Failure, FailureKind, Reject
from starplanner.star.fillet import FilletError, Smoothed, smooth
from starplanner.star.join import Joined, join_headings
from starplanner.star.offset import OffsetEnvironment, offset_environment
from starplanner.star.orientation import d_min_at
from starplanner.star.shortest import ShortestPath
from starplanner.star.visibility import VisibilityGraph

CENTRING_RULES = {"steps": fixed_step_moves, "paper": paper_moves}


@dataclass(frozen=True)
class StarSettings:
    """The pipeline's settings, each declared once (name, type, default, range, meaning) and checked when the
    settings are made; the planners' parameters are these declarations (`star.presets`).

    Examples
    --------
    >>> StarSettings(rule="paper").rule
    'paper'
    >>> StarSettings(k_paths=0)
    Traceback (most recent call last):
    ...
    starplanner.params.ParameterError: k_paths: expected an integer in [1, 1000], got 0
    """

    rule: str = setting(choice("rule", "minimal", ("minimal", "paper"),
                               "Star maneuver: the fewest arcs that fit (minimal) or 2^n arcs (paper, eqs. 7-8)"))
    search: str = setting(choice("search", "dijkstra", ("dijkstra", "taha"),
                                 "PA: exact lazy A* on the visibility graph, or Taha's algorithm as printed"))
    k_paths: int = setting(integer("k_paths", 8, "PA candidates tried (Yen) where PS or PC cannot be built",
                                   low=1, high=1000))
    max_arcs: int = setting(integer("max_arcs", 16, "most arcs of one Star maneuver (more: no room)", low=1,
                                    high=4096))
    centring: bool = setting(flag("centring", True, "the centring move (section 3.3.2) where no maneuver fits"))
    reduced: bool = setting(flag("reduced", True, "reduced visibility graph (bitangent edges only)"))
    mitre_limit: float | None = setting(number("mitre_limit", 2.0, "offset spikes clipped at this many z "
                                                "(none: every mitre vertex kept, as the paper)", low=1.0,
                                                high=1e6, optional=True))
    centring_rule: str = setting(choice("centring_rule", "steps", ("steps", "paper"),
                                        "centring moves: fixed steps of R/2 to 4R (steps) or to the largest "
                                        "d_min on the heading's line (paper)"))

    def __post_init__(self) -> None:
        check_fields(self)

    @classmethod
    def parameters(cls):
        return declared(cls)


@dataclass(frozen=True)
class StarResult:
    """What `plan_pipeline` returns: PC (or None), every stage's output, and why there is no path."""

    path: Path | None
    artefacts: StarArtefacts
    failure: Failure | None = None

    @property
    def reason(self) -> str | None:
        return None if self.failure is None else self.failure.message


@dataclass
class StarArtefacts:
    env: OffsetEnvironment | None = None
    graph: VisibilityGraph | None = None
    pa: ShortestPath | None = None
    pa_points: np.ndarray | None = None
    ps: Smoothed | None = None
    pc: Path | None = None
    start: EndManeuver | None = None
    goal: EndManeuver | None = None
    legs: Legs = FORWARD
    reversal: Reversal | None = None
    pa_tried: int = 0
    taha_gap: float = 0.0  # star-paper only: Taha's PA length minus the true shortest (inf: none found)
    stats_lazy: dict = field(default_factory=dict)  # lazy A*: pops, visibility checks
    notes: list[str] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    failure: Failure | None = None  # why no path, as a value (None when solved)
    pa_source: PASource | None = None  # where PA came from: exact, or Taha as printed (or the exact after it)
    paper_graph: VisibilityGraph | None = None  # star-paper: the graph of appendix I's matrix M (eq. A2)


@dataclass
class Attempt:
    """One run of stages 3-6 from one start and goal (`_plan_from`): the solution or why not, and what the
    PA search found on the way."""

    search: PASearch
    pa_tried: int = 0
    timings: dict[str, float] = field(default_factory=dict)
    pa: PACandidate | None = None
    ps: Smoothed | None = None
    joined: Joined | None = None
    failure: Failure | None = None

    @property
    def path(self) -> Path | None:
        return self.joined.path if self.joined is not None else None

    def artefacts(self, env: OffsetEnvironment, timings: dict[str, float]) -> StarArtefacts:
        s = self.search
        art = StarArtefacts(env=env, graph=s.graph, pa_tried=self.pa_tried, taha_gap=s.taha_gap,
                            stats_lazy=s.stats_lazy, notes=list(s.notes), pa_source=s.source,
                            paper_graph=s.paper_graph,
                            timings={**timings, **s.timings, **self.timings}, failure=self.failure)
        if self.joined is not None:
            j = self.joined
            art.pa, art.pa_points, art.ps, art.pc = self.pa.path, self.pa.points, self.ps, j.path
            art.start, art.goal, art.legs, art.reversal = j.start, j.goal, j.legs, j.reversal
        return art


def _try(ctx: Setup, q: Query, cand: PACandidate, att: Attempt) -> tuple[Smoothed, Joined] | Failure:
    """Stages 4-6 for one PA candidate: PS, then the headings joined."""
    t0 = time.perf_counter()
    try:
        ps = smooth(cand.points, ctx.scene.vehicle.turning_radius)  # stage 4: PS
    except FilletError as exc:
        return Failure(FailureKind.PS_FILLET, f"PS: {exc}")
    finally:
        att.timings["fillet"] += time.perf_counter() - t0
    t0 = time.perf_counter()
    if ctx.clearance.first_violation(ps.primitives) is not None:
        att.timings["fillet"] += time.perf_counter() - t0
        return Failure(FailureKind.PS_CLEARANCE, "PS: a fillet arc comes closer than d to an obstacle")
    att.timings["fillet"] += time.perf_counter() - t0
    t0 = time.perf_counter()
    joined = join_headings(ctx, q, ps)  # stages 5 and 6
    att.timings["orientation"] += time.perf_counter() - t0
    return joined if isinstance(joined, Failure) else (ps, joined)


def _plan_from(ctx: Setup, q: Query) -> Attempt:
    """Stages 3-6 from the query's start and goal: PA candidates, shortest first, until one gives a PC."""
    start, goal = q.scene.start, q.scene.goal
    search = PASearch(ctx.corners, (start.x, start.y), (goal.x, goal.y), ctx.search, ctx.k_paths, ctx.stop,
                      tol=1e-9 * vehicle_size(ctx.scene.vehicle))
    att = Attempt(search, timings={"fillet": 0.0, "orientation": 0.0})
    reasons: list[Failure] = []
    for batch in (search.first, search.rest):  # the longer candidates only if the first ones fail
        try:
            cands = batch()
        except TooLarge as exc:
            att.failure = Failure(FailureKind.TOO_LARGE, str(exc))
            return att
        for cand in cands:
            if ctx.stop():
                reasons.append(Failure(FailureKind.TIME_LIMIT, "time limit reached"))
                break
            att.pa_tried += 1
            got = _try(ctx, q, cand, att)
            if isinstance(got, Failure):
                reasons.append(got)
                continue
            att.pa, (att.ps, att.joined) = cand, got
            return att
        if reasons and reasons[-1].kind is FailureKind.TIME_LIMIT:
            break
    if att.pa_tried == 0 and not reasons and ctx.stop():
        att.failure = Failure(FailureKind.TIME_LIMIT, "time limit reached (searching for PA)")
        return att
    if att.pa_tried == 0 and not reasons:
        failure = Failure(FailureKind.NO_PA,
                          "no collision-free straight-line path between start and goal among the offset polygons")
        for label, p in (("start", start), ("goal", goal)):
            if d_min_at((p.x, p.y), ctx.env) <= 0:
                wall = min(p.x - ctx.scene.bounds[0], ctx.scene.bounds[2] - p.x, p.y - ctx.scene.bounds[1],
                           ctx.scene.bounds[3] - p.y)
                failure = Failure(FailureKind.END_IN_OFFSET, (
                    f"the {label} lies {wall:.3g} m from the workspace wall, closer than d = {ctx.env.d:.3g} m (the "
                    f"vehicle's circumradius, which the star planners keep from the walls)") if wall <= ctx.env.d
                    else f"the {label} lies inside an offset polygon (closer than z to an obstacle)")
        att.failure = failure
        return att
    # the shortest PA's reason is the informative one; say how many others were tried
    more = f" ({len(reasons) - 1} longer PAs also failed)" if len(reasons) > 1 else ""
    att.failure = Failure(reasons[0].kind, reasons[0].message + more) if reasons else \
        Failure(FailureKind.NO_CANDIDATE, "no PA candidate")
    return att


def offset_within(scene: Scene, mitre_limit: float | None, stop: Termination) -> OffsetEnvironment | None:
    """Stage 1 (`offset.offset_environment`) before `stop`: None if it cannot finish by then. GEOS's buffers are
    uninterruptible calls that grow far faster than linearly on spiky polygons (a mitre buffer of 5,000 random
    spikes takes 10 s, of 20,000 minutes), so where their estimated cost (`bounded.polygon_work`) is above
    `bounded.HEAVY_WORK` they run in a forked child killed at the deadline, whose memory is capped
    (`bounded.CHILD_MEMORY_CAP`; past it `bounded.OutOfMemory`, a one-line refusal). Any caller that offsets a
    scene under a time limit (star-plus's guides too) should come through here."""
    if polygon_work(scene.obstacles) <= HEAVY_WORK:
        return offset_environment(scene, mitre_limit)
    env = call_within(stop, offset_environment, scene, mitre_limit)
    return None if env is TIMED_OUT else env


def _in_place(ctx: Setup, art: StarArtefacts) -> StarResult:
    """Start and goal at the same point P (PA is a point): nothing to do, or the Star maneuver on the spot.

    The Star maneuver (eqs. 6-9) from the start heading to the goal heading ends r_min from P on the ray at
    the goal heading, driving forward along it; a straight move of r_min in reverse brings the vehicle back
    to P at the goal heading (one cusp more). The whole maneuver stays within r_min <= d_min of P."""
    scene = ctx.scene
    if scene.start.heading_error(scene.goal) <= 1e-12:
        art.start = art.goal = EndManeuver("aligned", Path([line(scene.start, 0.0)]))
        art.pc = Path([line(scene.start, 0.0)])
        return StarResult(art.pc, art)
    try:
        man, r_min = ctx.assembler.star_or_aligned(scene.start, scene.goal.theta, at_goal=False)
    except Reject as exc:
        art.failure = Failure(FailureKind.IN_PLACE,
                              f"start and goal coincide and the heading cannot be changed there: {exc}")
        return StarResult(None, art, art.failure)
    end = man.path.end
    back = line(Pose(end.x, end.y, scene.goal.theta), r_min, -1)  # straight back to P at the goal heading
    man = replace(man, path=Path(list(man.path.primitives) + [back]))
    if not ctx.checker.path_free(man.path):
        art.failure = Failure(FailureKind.IN_PLACE, "start and goal coincide and the Star maneuver there collides")
        return StarResult(None, art, art.failure)
    art.start, art.goal, art.pc = man, EndManeuver("aligned", Path([line(scene.goal, 0.0)])), man.path
    return StarResult(man.path, art)


def _centred_bound(pre: Primitive | None, start: Pose, post: Primitive | None, goal: Pose) -> float:
    """A lower bound on the length of any PC planned from centring moves `pre` and `post`: the moves themselves
    and the straight line between the points they reach (every path between two points is at least that long).
    A combination whose bound is not below the best PC so far cannot replace it (the loop keeps a strictly
    shorter one only), so it is not planned: the same answer, without its PA search, fillets and joins."""
    moves = (pre.length if pre is not None else 0.0) + (post.length if post is not None else 0.0)
    return moves + math.hypot(goal.x - start.x, goal.y - start.y)


def _moved(scene: Scene, start: Pose, goal: Pose) -> Scene:
    """The same scene (the same world, not rebuilt) with the maneuver points moved; the caller checked the
    moved poses and the moves to them with the world's checker."""
    return Scene.of(scene.world, start, goal, scene.name, scene.note)


def _query(ctx: Setup, start: Pose, goal: Pose, pre: Primitive | None, post: Primitive | None) -> Query:
    scene = _moved(ctx.scene, start, goal)
    return Query(scene, ctx.assembler.for_scene(scene), pre, post)


def plan_pipeline(scene: Scene, settings: StarSettings = StarSettings(), *, stop: Termination = NEVER,
                  corners: CornerSource | None = None, legs: LegPolicy = PAPER_LEGS,
                  cutoff: float = math.inf) -> StarResult:
    """Section 3 end to end: offset (eqs. 1-5) -> PA (appendix I) -> PS (fillets) -> headings (eqs. 6-9) -> PC.

    Parameters
    ----------
    scene : Scene
        The query: world, start and goal (a car-like vehicle of turning radius R).
    settings : StarSettings
        The paper's choices and this implementation's (Star rule, PA search, centring rule, mitre limit...).
    stop : Termination
        When to give up (`starplanner.planner.Termination`; never by default).
    corners : CornerSource, optional
        Stages 1 and 2 already done by the caller for this scene and `settings.mitre_limit`
        (`CornerSource(offset_environment(scene, mitre_limit), reduced)`): reused, with the PA it found.
    legs : LegPolicy
        The ways of driving PS (`assemble.PAPER_LEGS`, the paper's: forward only).
    cutoff : float
        A PC at least this long is not wanted (a caller that holds a path this long already, star-plus's safety
        phase): a centring combination whose bound (`_centred_bound`) reaches it is not planned. The default
        plans every combination the best PC so far does not rule out, as `star` does.

    Returns
    -------
    StarResult
        PC (None when there is none), every stage's output (`StarArtefacts`) and the `Failure` that says why.

    Examples
    --------
    >>> from starplanner import load_scene
    >>> r = plan_pipeline(load_scene("starplanner/suites/fig9.json"), StarSettings(rule="paper"))
    >>> r.artefacts.start.kind, r.artefacts.start.star.arcs
    ('star', 4)
    """
    timings: dict[str, float] = {}
    t = time.perf_counter()
    mitre, reduced = settings.mitre_limit, settings.reduced
    try:
        env = corners.env if corners is not None else offset_within(scene, mitre, stop)  # stage 1, eqs. 1-5
    except OutOfMemory as exc:
        failure = Failure(FailureKind.TOO_LARGE, f"offsetting the obstacles (eqs. 1-5): {exc}")
        return StarResult(None, StarArtefacts(timings=timings, failure=failure), failure)
    timings["offset"] = time.perf_counter() - t
    if env is None:
        failure = Failure(FailureKind.TIME_LIMIT, "time limit reached (offsetting the obstacles, eqs. 1-5)")
        return StarResult(None, StarArtefacts(timings=timings, failure=failure), failure)
    if corners is None or corners.reduced != reduced:
        corners = CornerSource(env, reduced)  # stage 2: corners now, their graph only if needed
    ctx = Setup(scene, env, corners, DiskClearance(scene, env.d), scene.checker,
                Assembler(scene, env, settings.rule, settings.max_arcs, legs), settings.search, settings.k_paths,
                stop)
    if scene.start.distance(scene.goal) <= 1e-9 * vehicle_size(scene.vehicle):  # one point: turn there
        return _in_place(ctx, StarArtefacts(env=env, timings=timings))

    first = _plan_from(ctx, Query(scene, ctx.assembler))
    art = first.artefacts(env, timings)
    if first.path is not None or not settings.centring or stop():
        return StarResult(first.path, art, first.failure)

    # The paper's last resort: a straight move along the current heading to where there is more room.
    t = time.perf_counter()
    best: tuple[Attempt, Primitive | None, Primitive | None] | None = None
    limit = cutoff  # a PC is wanted only if shorter than this: the cutoff, then also the best so far
    for (s_pre, s_pose), (g_post, g_pose) in CENTRING_RULES[settings.centring_rule](scene, ctx.checker, env):
        if stop():
            break
        if _centred_bound(s_pre, s_pose, g_post, g_pose) >= limit:
            continue  # its PC cannot be shorter than the best so far (or the cutoff): nothing to plan
        sub = _plan_from(ctx, _query(ctx, s_pose, g_pose, s_pre, g_post))
        if sub.path is not None and (best is None or sub.path.length < best[0].path.length):
            best = (sub, s_pre, g_post)
            limit = min(limit, sub.path.length)
    art.timings["centring"] = time.perf_counter() - t
    if best is None:
        return StarResult(None, art, first.failure)
    sub, s_pre, g_post = best
    out = sub.artefacts(env, {})
    out.timings = {**art.timings, **out.timings}
    out.notes.append("centring move made before the maneuver")
    for end, mv in (("start", s_pre), ("goal", g_post)):
        if mv is not None:
            setattr(out, end, replace(getattr(out, end), centring=mv.length * mv.direction))
    return StarResult(out.pc, out)
