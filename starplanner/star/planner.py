"""The paper's planner, section 3, as one pipeline: offset -> visibility -> PA -> PS -> headings -> PC.

Read `plan_pipeline` top to bottom: it is the paper's sequence, and every stage's output is kept in
`StarArtefacts` so figures and tests can show it.

Where the paper is silent and something must still be sound:
- PS that does not fit (fillets overlapping on a short segment, or an arc clipping another obstacle): the
  next shortest PA is tried (Yen's k shortest paths), up to `k_paths`.
- Joining the headings: each end is a turning circle (an R-geodesic, left or right) or the point itself
  (aligned, or the Star maneuver there). All combinations are built; geodesics are preferred to Star
  maneuvers (the paper's order), then the shortest that is clear wins.
- No maneuver fits at the start or goal (d_min too small, or the point inside an offset polygon): the
  paper's centring move, a straight run along the current heading, then the pipeline again from there.
- Beyond the paper, off by default (`reverse=True`, the planner `star-reverse`): an end whose heading faces
  against PS has its leg of PS driven in reverse, joined to the rest by one reversal at a point of PS with
  room (`_leg_options`, `reversal_points`, `orientation.reversal_parameters`).
- Clearance: the planner holds every piece to the paper's model, the tracking point at least d from every
  obstacle and inside the workspace shrunk by d (which keeps the rectangle inside the disk of radius d), and
  the result is then checked by the shared validator before it is returned.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np
import shapely

from starplanner.collision import CollisionChecker
from starplanner.path import Path, Primitive, flipped, flipped_path, flipped_pose, line, transform_for_goal
from starplanner.planner import Planner, PlanResult, failed, register, solved
from starplanner.scene import Pose, Scene, wrap_angle
from starplanner.star.fillet import FilletError, Smoothed, fillet_corner, heading, signed_turn, smooth
from starplanner.star.offset import OffsetEnvironment, offset_environment
from starplanner.star.orientation import (
    StarParameters,
    arc_to,
    d_min_at,
    d_min_many,
    reversal_maneuver,
    reversal_parameters,
    star_maneuver,
    star_parameters,
    tangent,
    turning_centre,
)
from starplanner.star.shortest import ShortestPath, dijkstra, k_shortest, lazy_visibility_astar, taha
from starplanner.star.visibility import (
    Corners,
    SegmentTester,
    VisibilityGraph,
    connect,
    corner_graph,
    free_corners,
)


@dataclass(frozen=True)
class EndManeuver:
    """How one end meets its heading: `aligned`, `geodesic-left`, `geodesic-right` or `star`.

    Where that end's leg is driven in reverse (direction -1), `kind` and `star` describe the maneuver built
    for the turned-round pose (heading + pi), and `path` is the maneuver as driven."""

    kind: str
    path: Path
    star: StarParameters | None = None
    centring: float = 0.0  # length of the centring move made first (signed: + forward)
    direction: int = 1  # how PS is driven at this end: +1 forward (the paper), -1 in reverse (option)


@dataclass(frozen=True)
class Legs:
    """Which way PS is driven (beyond the paper). `before` up to the reversal point Q, `after` from it;
    without Q one direction throughout. Q is inserted into PS after vertex `segment` (it lies on the
    segment from that vertex to the next)."""

    before: int = 1
    after: int = 1
    q: tuple[float, float] | None = None
    segment: int = -1

    @property
    def label(self) -> str:
        word = {1: "forward", -1: "reverse"}
        return word[self.before] if self.q is None else f"{word[self.before]}-then-{word[self.after]}"


FORWARD = Legs()


@dataclass(frozen=True)
class Reversal:
    """The reversal made at Q (eqs. 6-9 applied to a turn of the body by about pi; `reversal_parameters`)."""

    point: tuple[float, float]
    params: StarParameters
    path: Path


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


class _Reject(Exception):
    pass


# -- clearance under the paper's model ----------------------------------------------------------------


class DiskClearance:
    """Tracking point at least d from every obstacle and inside the bounds shrunk by d."""

    def __init__(self, scene: Scene, d: float):
        self.d = d
        self.union = shapely.union_all(list(scene.obstacles)) if scene.obstacles else None
        if self.union is not None:
            shapely.prepare(self.union)
        xmin, ymin, xmax, ymax = scene.bounds
        self.box = (xmin + d, ymin + d, xmax - d, ymax - d)
        self.tol = 1e-9 * max(scene.extent, 1.0)
        self.sag = 1e-4 * scene.vehicle.turning_radius

    def _points(self, prim: Primitive) -> np.ndarray:
        if not prim.is_arc:
            return prim.pose_at(np.array([0.0, prim.length]))[:, :2]
        # chord sagitta r (1 - cos(dphi / 2)) <= sag
        r = 1.0 / abs(prim.curvature)
        dphi = 2.0 * math.acos(max(-1.0, 1.0 - self.sag / r))
        n = max(2, math.ceil(abs(prim.heading_change) / dphi) + 1)
        return prim.pose_at(np.linspace(0.0, prim.length, n))[:, :2]

    def first_violation(self, prims) -> int | None:
        pts = [self._points(p) for p in prims if p.length > 0]
        if not pts:
            return None
        idx = [i for i, p in enumerate(prims) if p.length > 0]
        x0, y0, x1, y1 = self.box
        t = self.tol
        for k, xy in zip(idx, pts, strict=True):
            if (xy[:, 0] < x0 - t).any() or (xy[:, 0] > x1 + t).any() or (xy[:, 1] < y0 - t).any() \
                    or (xy[:, 1] > y1 + t).any():
                return k
        if self.union is None:
            return None
        lines = shapely.linestrings(pts) if len({len(p) for p in pts}) == 1 else \
            np.array([shapely.LineString(p) for p in pts], dtype=object)
        dist = shapely.distance(lines, self.union)
        margin = self.d - self.tol - self.sag
        bad = np.flatnonzero(dist < margin)
        return idx[int(bad[0])] if len(bad) else None


# -- joining the ends ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Anchor:
    kind: str  # "point" or "circle"
    centre: np.ndarray
    radius: float
    sense: int


def _anchors(pose: Pose, R: float) -> list[tuple[str, _Anchor]]:
    p = np.array([pose.x, pose.y])
    return [
        ("point", _Anchor("point", p, 0.0, 1)),
        ("geodesic-left", _Anchor("circle", turning_centre(pose, 1, R), R, 1)),
        ("geodesic-right", _Anchor("circle", turning_centre(pose, -1, R), R, -1)),
    ]


class _Assembler:
    """Builds PC from the PS vertices for one choice of start and goal anchors and one way of driving PS."""

    def __init__(self, scene: Scene, env: OffsetEnvironment, rule: str, max_arcs: int, reverse: bool = False):
        self.scene, self.env, self.rule, self.max_arcs, self.reverse = scene, env, rule, max_arcs, reverse
        self.R = scene.vehicle.turning_radius

    def for_scene(self, scene: Scene) -> _Assembler:
        """The same settings on another scene (the centring moves' moved start and goal)."""
        return _Assembler(scene, self.env, self.rule, self.max_arcs, self.reverse)

    def _star_or_aligned(self, pose: Pose, line_heading: float, at_goal: bool):
        """Maneuver at a point end so that the vehicle leaves (or, at the goal, arrives) along the line."""
        if at_goal:
            theta_i, theta_path = wrap_angle(pose.theta + math.pi), wrap_angle(line_heading + math.pi)
        else:
            theta_i, theta_path = pose.theta, line_heading
        if abs(wrap_angle(theta_path - theta_i)) < 1e-9:
            return EndManeuver("aligned", Path([line(pose, 0.0)])), 0.0
        if not self.scene.vehicle.can_reverse:
            raise _Reject("the Star maneuver needs reversing and the vehicle cannot reverse")
        P = (pose.x, pose.y)
        params = star_parameters(theta_i, theta_path, d_min_at(P, self.env), self.R, self.rule)
        if not math.isfinite(params.arcs) or params.arcs > self.max_arcs:
            raise _Reject(f"no room for a Star maneuver at ({pose.x:.3g}, {pose.y:.3g}): d_min = "
                          f"{params.d_min:.3g} m would need {params.arcs} arcs")
        path = star_maneuver(P, params)
        if at_goal:
            path = transform_for_goal(path)
        return EndManeuver("star", path, params), params.r_min

    def _reversal(self, Q: np.ndarray, u_in: np.ndarray, u_out: np.ndarray) -> tuple[float, Reversal]:
        params = reversal_parameters(heading(u_in), heading(u_out), d_min_at(Q, self.env), self.R, self.rule)
        if not math.isfinite(params.arcs) or params.arcs > self.max_arcs:
            raise _Reject(f"no room for a reversal at ({Q[0]:.3g}, {Q[1]:.3g})")
        pt = (float(Q[0]), float(Q[1]))
        return params.r_min, Reversal(pt, params, reversal_maneuver(Q, params))

    def build(self, pts: list[np.ndarray], start_choice, goal_choice, legs: Legs = FORWARD):
        """PC for one choice of anchors. Returns (PC, start maneuver, goal maneuver, reversal or None).

        It is built in the frame of motion: forward primitives along the direction of travel, from the end
        poses turned round where that end's leg is driven in reverse (`_join_headings` makes the anchors from
        those poses); the reversed pieces are then flipped (same trace, heading + pi, direction -1), and the
        reversal at Q joins the two legs. With `FORWARD` this is the paper's construction."""
        R = self.R
        s_name, sa = start_choice
        g_name, ga = goal_choice
        pts = list(pts)
        at = None  # index of Q among the anchors
        if legs.q is not None:
            at = legs.segment + 1
            pts.insert(at, np.asarray(legs.q, float))
        anchors = [sa] + [_Anchor("point", p, 0.0, 1) for p in pts[1:-1]] + [ga]
        lines = []
        for a, b in zip(anchors, anchors[1:], strict=False):
            tl = tangent(a.centre, a.radius, a.sense, b.centre, b.radius, b.sense)
            if tl is None:
                raise _Reject("no tangent line between consecutive anchors")
            lines.append(tl)
        start = self.scene.start if legs.before > 0 else flipped_pose(self.scene.start)
        goal = self.scene.goal if legs.after > 0 else flipped_pose(self.scene.goal)
        # start end
        if sa.kind == "circle":
            sm = EndManeuver(s_name, Path([arc_to(start, sa.sense, R, lines[0][0])]))
            res_s = 0.0
        else:
            sm, res_s = self._star_or_aligned(start, heading(lines[0][2]), at_goal=False)
        # goal end
        if ga.kind == "circle":
            T2, u = lines[-1][1], lines[-1][2]
            gm = EndManeuver(g_name, Path([arc_to(Pose(float(T2[0]), float(T2[1]), heading(u)), ga.sense, R,
                                                  np.array([goal.x, goal.y]))]))
            res_g = 0.0
        else:
            gm, res_g = self._star_or_aligned(goal, heading(lines[-1][2]), at_goal=True)
        # corners at the PS vertices, recomputed for the lines actually used; the reversal at Q
        corners: list[tuple[float, list[Primitive]]] = []  # (tangent length on each side, primitives)
        reversal = None
        for k in range(1, len(anchors) - 1):
            u_in, u_out = lines[k - 1][2], lines[k][2]
            if k == at:
                t, reversal = self._reversal(anchors[k].centre, u_in, u_out)
                corners.append((t, list(reversal.path.primitives)))
                continue
            if abs(signed_turn(u_in, u_out)) > math.pi - 1e-9:
                raise _Reject("the path reverses at a vertex")
            c = fillet_corner(anchors[k].centre, u_in, u_out, R)
            corners.append((c.tangent_length, [c.arc] if c.arc.length > 0 else []))

        def drive(j: int) -> int:  # the leg arriving at anchor j, and the corner there (Q's arrives `before`)
            return legs.before if at is None or j <= at else legs.after

        pieces: list[tuple[list[Primitive], int]] = [(list(sm.path.primitives), legs.before)]
        for k, (T1, _T2, u, L) in enumerate(lines):
            lead = res_s if k == 0 else corners[k - 1][0]
            tail = res_g if k == len(lines) - 1 else corners[k][0]
            run = L - lead - tail
            if run < -1e-9 * max(1.0, L):
                raise _Reject(f"maneuvers and fillets do not fit on line {k} ({lead + tail:.3g} m on {L:.3g} m)")
            p0 = T1 + lead * u
            pieces.append(([line(Pose(float(p0[0]), float(p0[1]), heading(u)), max(run, 0.0))], drive(k + 1)))
            if k < len(corners):
                pieces.append((corners[k][1], drive(k + 1)))
        pieces.append((list(gm.path.primitives), legs.after))
        prims = [p if d > 0 else flipped(p) for group, d in pieces for p in group]
        if legs.before < 0:
            sm = replace(sm, path=flipped_path(sm.path), direction=-1)
        if legs.after < 0:
            gm = replace(gm, path=flipped_path(gm.path), direction=-1)
        if reversal is not None and legs.before < 0:
            reversal = replace(reversal, path=flipped_path(reversal.path))
        return Path([p for p in prims if p.length > 0] or prims[:1]), sm, gm, reversal


# -- the pipeline -------------------------------------------------------------------------------------


class _LazyCorners:
    """The free region's corners; the corner-to-corner visibility graph is built on first use only."""

    def __init__(self, env: OffsetEnvironment, reduced: bool):
        self.env, self.reduced = env, reduced
        c = free_corners(env.free)
        keep = c.bendable
        self.corners = Corners(c.xy[keep], c.prev[keep], c.next[keep], c.bendable[keep])
        self._graph = None
        self.tester = SegmentTester(env.free, env.workspace) if not env.workspace.is_empty else None

    @property
    def graph(self):
        if self._graph is None:
            self._graph = corner_graph(self.env.free, self.reduced)
        return self._graph


def _pa_candidates(cg: _LazyCorners, start: Pose, goal: Pose, search: str, k: int, art: StarArtefacts):
    """PA candidates, shortest first (stage 3). Dijkstra's optimum comes from lazy A* without building the
    graph; the graph is built only if a longer candidate is needed (Yen) or for Taha's algorithm."""
    s, g = (start.x, start.y), (goal.x, goal.y)
    if search not in ("dijkstra", "taha"):
        raise ValueError(f"unknown search {search!r} (dijkstra or taha)")
    first_nodes = None
    if search == "dijkstra" and cg.reduced:
        t = time.perf_counter()
        sp, nodes, stats = lazy_visibility_astar(cg.env.free, cg.corners, s, g, tester=cg.tester)
        art.timings["search"] = art.timings.get("search", 0.0) + time.perf_counter() - t
        art.stats_lazy = stats
        if not sp.found:
            return
        art.graph = None
        first_nodes = sp.nodes
        yield sp, nodes
        if k <= 1:
            return
    t = time.perf_counter()
    graph = connect(cg.graph, s, g)
    art.graph = graph
    art.timings["graph"] = art.timings.get("graph", 0.0) + time.perf_counter() - t
    t = time.perf_counter()
    adj = graph.adjacency()
    if search == "taha":
        first = taha(graph.matrix())
        best = dijkstra(adj, graph.start, graph.goal)
        art.taha_gap = (first.length if first.found else math.inf) - best.length if best.found else 0.0
        if art.taha_gap > 1e-9:
            art.notes.append(f"Taha's algorithm (as printed) gave a PA {art.taha_gap:.4g} m longer than the "
                             "shortest; the next candidates come from Yen's k shortest paths")
        rest = [p for p in k_shortest(adj, graph.start, graph.goal, k) if p.nodes != first.nodes]
        cands = ([first] if first.found else []) + rest[: k - 1]
    else:
        cands = [p for p in k_shortest(adj, graph.start, graph.goal, k) if p.nodes != first_nodes]
    art.timings["search"] = art.timings.get("search", 0.0) + time.perf_counter() - t
    for p in cands:
        yield p, graph.nodes


def plan_pipeline(scene: Scene, *, rule: str = "minimal", search: str = "dijkstra", k_paths: int = 8,
                  max_arcs: int = 16, centring: bool = True, reduced: bool = True,
                  mitre_limit: float | None = None, deadline: float | None = None, reverse: bool = False
                  ) -> tuple[Path | None, StarArtefacts, str | None]:
    """Section 3 end to end. Returns (PC or None, artefacts, reason when no path).

    `reverse` (beyond the paper): also consider driving a leg of PS in reverse (`_leg_options`)."""
    art = StarArtefacts()
    t = time.perf_counter()
    env = offset_environment(scene, mitre_limit)  # stage 1, eqs. 1-5
    art.env = env
    art.timings["offset"] = time.perf_counter() - t
    cg = _LazyCorners(env, reduced)  # stage 2: corners now, their full graph only if it is needed
    clearance = DiskClearance(scene, env.d)
    checker = CollisionChecker.of(scene)
    assembler = _Assembler(scene, env, rule, max_arcs, reverse)
    if scene.start.distance(scene.goal) <= 1e-9 * max(1.0, scene.extent):
        return _in_place(scene, env, assembler, checker, art)

    path, reason = _plan_from(scene, scene.start, scene.goal, cg, env, clearance, checker, assembler,
                              search, k_paths, art, deadline=deadline)
    if path is not None or not centring:
        return path, art, reason

    # The paper's last resort: a straight move along the current heading to where there is more room.
    t = time.perf_counter()
    best = None
    for moves in _centring_moves(scene, checker, env):
        if deadline is not None and time.perf_counter() > deadline:
            break
        (s_pre, s_pose), (g_post, g_pose) = moves
        sub = StarArtefacts()
        p, _ = _plan_from(scene, s_pose, g_pose, cg, env, clearance, checker, assembler, search, k_paths, sub,
                          deadline=deadline, pre=s_pre, post=g_post)
        if p is not None and (best is None or p.length < best[0].length):
            best = (p, sub, s_pre, g_post)
    art.timings["centring"] = time.perf_counter() - t
    if best is None:
        return None, art, reason
    p, sub, s_pre, g_post = best
    sub.timings = {**art.timings, **sub.timings}
    sub.env = env
    sub.notes.append("centring move made before the maneuver")
    for end, mv in (("start", s_pre), ("goal", g_post)):
        if mv is not None:
            m = getattr(sub, end)
            setattr(sub, end, replace(m, centring=mv.length * mv.direction))
    return p, sub, None


def _in_place(scene: Scene, env: OffsetEnvironment, assembler: _Assembler, checker: CollisionChecker,
              art: StarArtefacts) -> tuple[Path | None, StarArtefacts, str | None]:
    """Start and goal at the same point: nothing to do, or a Star maneuver on the spot (PA is a point)."""
    if scene.start.heading_error(scene.goal) <= 1e-12:
        art.start = art.goal = EndManeuver("aligned", Path([line(scene.start, 0.0)]))
        art.pc = Path([line(scene.start, 0.0)])
        return art.pc, art, None
    try:
        man, _ = assembler._star_or_aligned(scene.start, scene.goal.theta, at_goal=False)
    except _Reject as exc:
        return None, art, f"start and goal coincide and the heading cannot be changed there: {exc}"
    if not checker.path_free(man.path):
        return None, art, "start and goal coincide and the Star maneuver there collides"
    art.start, art.goal, art.pc = man, EndManeuver("aligned", Path([line(scene.goal, 0.0)])), man.path
    return man.path, art, None


def _centring_moves(scene: Scene, checker: CollisionChecker, env: OffsetEnvironment):
    """Candidate straight moves at the start and/or goal along the current heading, nearest first."""
    R = scene.vehicle.turning_radius
    dists = [0.5 * R * i for i in range(1, 9)]

    def moves(pose: Pose, at_goal: bool):
        out = [(None, pose)]
        for dist in dists:
            for s in (1, -1):
                if s < 0 and not scene.vehicle.can_reverse:
                    continue
                if at_goal:
                    # arrive at the goal by the straight move: it starts `dist` before the goal
                    x = pose.x - s * dist * math.cos(pose.theta)
                    y = pose.y - s * dist * math.sin(pose.theta)
                    mv = line(Pose(x, y, pose.theta), dist, s)
                    new = Pose(x, y, pose.theta)
                else:
                    mv = line(pose, dist, s)
                    new = mv.end
                if not checker.pose_valid(new) or not checker.path_free(Path([mv])):
                    continue
                if d_min_at((new.x, new.y), env) <= 0:
                    continue
                out.append((mv, new))
        return out

    starts = moves(scene.start, False)
    goals = moves(scene.goal, True)
    combos = [(a, b) for a in starts for b in goals if a[0] is not None or b[0] is not None]
    combos.sort(key=lambda c: (c[0][0].length if c[0][0] else 0) + (c[1][0].length if c[1][0] else 0))
    return combos[:40]


def _plan_from(scene, start: Pose, goal: Pose, cg: _LazyCorners, env, clearance, checker, assembler,
               search, k_paths, art: StarArtefacts, deadline, pre=None, post=None):
    sub_scene = scene if (pre is None and post is None) else _moved(scene, start, goal)
    asm = assembler if sub_scene is scene else assembler.for_scene(sub_scene)
    reasons: list[str] = []
    t_fillet = t_orient = 0.0
    n = -1
    for n, (pa, nodes) in enumerate(_pa_candidates(cg, start, goal, search, k_paths, art)):
        if deadline is not None and time.perf_counter() > deadline:
            reasons.append("time limit reached")
            break
        art.pa_tried = n + 1
        pts = nodes[list(pa.nodes)]
        t0 = time.perf_counter()
        try:
            ps = smooth(pts, scene.vehicle.turning_radius)  # stage 4: PS
        except FilletError as exc:
            reasons.append(f"PS: {exc}")
            t_fillet += time.perf_counter() - t0
            continue
        if clearance.first_violation(ps.primitives) is not None:
            reasons.append("PS: a fillet arc comes closer than d to an obstacle")
            t_fillet += time.perf_counter() - t0
            continue
        t_fillet += time.perf_counter() - t0
        t0 = time.perf_counter()
        pc, sm, gm, legs, rev, why = _join_headings(sub_scene, asm, ps, clearance, checker, pre, post)  # stage 5
        t_orient += time.perf_counter() - t0
        if pc is None:
            reasons.append(why)
            continue
        art.pa, art.pa_points, art.ps, art.pc, art.start, art.goal = pa, pts, ps, pc, sm, gm
        art.legs, art.reversal = legs, rev
        art.timings["fillet"] = t_fillet
        art.timings["orientation"] = t_orient
        return pc, None
    art.timings["fillet"] = t_fillet
    art.timings["orientation"] = t_orient
    if n < 0:
        why = "no collision-free straight-line path between start and goal among the offset polygons"
        for label, p in (("start", start), ("goal", goal)):
            if d_min_at((p.x, p.y), env) <= 0:
                why = f"the {label} lies inside an offset polygon (closer than z to an obstacle)"
        return None, why
    # the shortest PA's reason is the informative one; say how many others were tried
    more = f" ({len(reasons) - 1} longer PAs also failed)" if len(reasons) > 1 else ""
    return None, (reasons[0] + more) if reasons else "no PA candidate"


def _moved(scene: Scene, start: Pose, goal: Pose) -> Scene:
    """The same scene with the maneuver points moved (validation of the new poses was done by the caller)."""
    return Scene.unchecked(scene.bounds, scene.obstacles, scene.vehicle, start, goal, scene.name, scene.note)


def _join_headings(scene, asm: _Assembler, ps: Smoothed, clearance: DiskClearance, checker: CollisionChecker,
                   pre, post):
    """Stages 5 and 6: try every start x goal anchor (and, with the reverse option, every way of driving PS);
    the best that is clear is PC. Ranking: the paper's order, geodesics before Star maneuvers, then length;
    with the reverse option, fewest cusps, then length, then the distance driven in reverse.
    Returns (PC, start maneuver, goal maneuver, legs, reversal, reason)."""
    pts = [np.asarray(p) for p in ps.points]
    R = scene.vehicle.turning_radius
    built = []
    rejected: dict[str, None] = {}  # distinct reasons, in order
    for legs in _leg_options(scene, asm, ps):
        s_pose = scene.start if legs.before > 0 else flipped_pose(scene.start)
        g_pose = scene.goal if legs.after > 0 else flipped_pose(scene.goal)
        for sc in _anchors(s_pose, R):
            for gc in _anchors(g_pose, R):
                try:
                    pc, sm, gm, rev = asm.build(pts, sc, gc, legs)
                except _Reject as exc:
                    rejected[str(exc)] = None
                    continue
                full = Path(([pre] if pre is not None else []) + list(pc.primitives)
                            + ([post] if post is not None else []))
                if asm.reverse:
                    back = sum(p.length for p in full.primitives if p.direction < 0)
                    key = (full.cusps, round(pc.length, 9), round(back, 9))
                else:
                    stars = (sm.kind == "star") + (gm.kind == "star")
                    plain = (sm.kind != "aligned") + (gm.kind != "aligned")  # on equal length, no maneuver wins
                    key = (stars, round(pc.length, 9), plain)
                built.append((key, len(built), pc, full, sm, gm, legs, rev))
    built.sort(key=lambda b: b[:2])
    for _, _, pc, full, sm, gm, legs, rev in built:
        what = f"{sm.kind} / {gm.kind}" + ("" if legs == FORWARD else f" ({legs.label})")
        if clearance.first_violation(pc.primitives) is not None:
            rejected[f"the {what} connection comes closer than d to an obstacle"] = None
            continue
        if not checker.path_free(full):
            rejected[f"the {what} connection collides"] = None
            continue
        return full, sm, gm, legs, rev, None
    # say the most telling reasons first: a vehicle that cannot reverse, then no room for a Star maneuver
    order = sorted(rejected, key=lambda r: (0 if "cannot reverse" in r else 1 if "Star" in r else 2))
    return None, None, None, FORWARD, None, "; ".join(order[:3]) or "no way to meet the start and goal headings"


# -- beyond the paper: driving a leg of PS in reverse ----------------------------------------------------


def _leg_options(scene: Scene, asm: _Assembler, ps: Smoothed):
    """FORWARD (the paper), and with the reverse option the ways of driving PS that can pay off: where an
    end's heading faces against PS (more than 90 degrees off), that end's leg is driven in reverse, with one
    reversal at a point of PS chosen by `reversal_points`; where both ends face against PS, all of it is."""
    yield FORWARD
    if not asm.reverse or not scene.vehicle.can_reverse:
        return
    pts = np.asarray(ps.points, float)
    first, last = heading(pts[1] - pts[0]), heading(pts[-1] - pts[-2])
    start_against = abs(wrap_angle(scene.start.theta - first)) > math.pi / 2
    goal_against = abs(wrap_angle(scene.goal.theta - last)) > math.pi / 2
    if start_against and goal_against:
        yield Legs(-1, -1)
    elif goal_against:
        for q, seg in reversal_points(ps, asm.env, asm.R, asm.rule, asm.max_arcs, reversed_end="goal"):
            yield Legs(1, -1, q, seg)
    elif start_against:
        for q, seg in reversal_points(ps, asm.env, asm.R, asm.rule, asm.max_arcs, reversed_end="start"):
            yield Legs(-1, 1, q, seg)


def reversal_points(ps: Smoothed, env: OffsetEnvironment, R: float, rule: str, max_arcs: int,
                    reversed_end: str, count: int = 4) -> list[tuple[tuple[float, float], int]]:
    """Where along PS to reverse: points on its straight runs, sampled every R/4, ranked by the arcs the
    reversal needs there (room: d_min, and the run on either side), then by the distance left to drive in
    reverse. Up to `count` points at least R apart along PS; each with the PA segment it lies on."""
    rows = []  # (arcs, reversed distance, s along PS, point, segment)
    total = sum(p.length for p in ps.primitives)
    s0, seg = 0.0, 0
    for p in ps.primitives:
        if not p.is_arc:
            L = p.length
            n = math.ceil(L / (0.25 * R))
            t = (np.arange(n) + 0.5) * (L / n) if n > 0 else np.zeros(0)
            if len(t):
                xy = p.pose_at(t)[:, :2]
                room = np.minimum(d_min_many(xy, env), np.minimum(t, L - t))
                for ti, (x, y), r in zip(t, xy, room, strict=True):
                    arcs = reversal_parameters(0.0, 0.0, float(r), R, rule).arcs if r > 0 else math.inf
                    if math.isfinite(arcs) and arcs <= max_arcs:
                        s = s0 + float(ti)
                        back = total - s if reversed_end == "goal" else s
                        rows.append((arcs, back, s, (float(x), float(y)), seg))
            seg += 1
        s0 += p.length
    rows.sort(key=lambda r: r[:2])
    out, taken = [], []
    for _arcs, _back, s, q, sg in rows:
        if all(abs(s - o) >= R for o in taken):
            out.append((q, sg))
            taken.append(s)
            if len(out) == count:
                break
    return out


@register("star")
class StarPlanner(Planner):
    """The paper's planner (section 3) with the provably optimal search and the minimal Star rule.

    `mitre_limit` (default 2) clips the offset spikes of very sharp vertices (see offset.py); None keeps
    every vertex as the paper does. `reverse` (beyond the paper, off by default): where the start or goal
    heading faces against PS, drive that leg of PS in reverse with one reversal placed where there is room
    along PS (`reversal_points`), instead of turning round on the spot in a tight end; candidates are then
    ranked by cusps, then length (see `_join_headings`)."""

    name = "star"
    deterministic = True
    description = "Paper's planner: offset, visibility PA (Dijkstra), fillets, R-geodesics / minimal Star rule"

    def __init__(self, rule: str = "minimal", search: str = "dijkstra", k_paths: int = 8, max_arcs: int = 16,
                 centring: bool = True, reduced: bool = True, mitre_limit: float | None = 2.0,
                 reverse: bool = False):
        if rule not in ("minimal", "paper"):
            raise ValueError(f"rule must be 'minimal' or 'paper', got {rule!r}")
        if search not in ("dijkstra", "taha"):
            raise ValueError(f"search must be 'dijkstra' or 'taha', got {search!r}")
        self.rule, self.search, self.k_paths, self.max_arcs = rule, search, int(k_paths), int(max_arcs)
        self.centring, self.reduced = bool(centring), bool(reduced)
        if mitre_limit is not None and not mitre_limit >= 1.0:
            raise ValueError("mitre_limit must be >= 1 or None")
        self.mitre_limit = mitre_limit
        self.reverse = bool(reverse)

    def _solve(self, scene: Scene, time_limit: float | None, seed: int | None) -> PlanResult:
        deadline = time.perf_counter() + time_limit if time_limit else None
        path, art, reason = plan_pipeline(scene, rule=self.rule, search=self.search, k_paths=self.k_paths,
                                          max_arcs=self.max_arcs, centring=self.centring, reduced=self.reduced,
                                          mitre_limit=self.mitre_limit, deadline=deadline, reverse=self.reverse)
        artefacts = {"star": art}
        stats = {"pa_tried": art.pa_tried, "legs": art.legs.label, **{f"time_{k}": v for k, v in art.timings.items()}}
        if path is None:
            if deadline is not None and time.perf_counter() > deadline:
                return PlanResult("timeout", reason=reason or "time limit reached", artefacts=artefacts,
                                  stats=stats)
            return failed(reason or "no path", artefacts=artefacts, stats=stats)
        return solved(path, artefacts=artefacts, stats=stats)


@register("star-paper")
class StarPaperPlanner(StarPlanner):
    """The paper as printed: Taha's label-correcting search and the 2^n-arc Star rule."""

    name = "star-paper"
    description = "Paper's planner as printed: Taha's algorithm (appendix I) and the 2^n-arc Star rule (eqs. 7-8)"

    def __init__(self, rule: str = "paper", search: str = "taha", mitre_limit: float | None = None, **kw):
        super().__init__(rule=rule, search=search, mitre_limit=mitre_limit, **kw)


@register("star-reverse")
class StarReversePlanner(StarPlanner):
    """`star` with the reverse option on: legs of PS driven in reverse where an end faces against PS."""

    name = "star-reverse"
    description = "star, plus legs of PS driven in reverse with one reversal where there is room (beyond the paper)"

    def __init__(self, reverse: bool = True, **kw):
        super().__init__(reverse=reverse, **kw)
