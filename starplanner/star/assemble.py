"""Stages 5 and 6 (section 3.3): PC from PS and the end maneuvers.

Each end is an anchor: a turning circle (an R-geodesic, left or right; section 3.3.1) or the point itself
(aligned, or the Star maneuver there; section 3.3.2). `Assembler.build` makes PC for one choice of anchors
and one way of driving PS (`reverse.Legs`); `join_headings` builds every combination, ranks them
(`candidates.Candidate`) and returns the first that is clear. Geodesics are preferred to Star maneuvers
(the paper's order), then the shortest wins.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from starplanner.path import Path, Primitive, flipped, flipped_path, flipped_pose, line, transform_for_goal
from starplanner.scene import Pose, Scene, wrap_angle
from starplanner.star.candidates import Candidate, rank_key
from starplanner.star.context import Query, Setup
from starplanner.star.failure import Failure, FailureKind, Reject
from starplanner.star.fillet import Smoothed, fillet_corner, heading, signed_turn
from starplanner.star.offset import OffsetEnvironment
from starplanner.star.orientation import (
    StarParameters,
    arc_to,
    d_min_at,
    reversal_maneuver,
    reversal_parameters,
    star_maneuver,
    star_parameters,
    tangent,
    turning_centre,
)
from starplanner.star.reverse import FORWARD, Legs, leg_options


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
class Reversal:
    """The reversal made at Q (eqs. 6-9 applied to a turn of the body by about pi; `reversal_parameters`)."""

    point: tuple[float, float]
    params: StarParameters
    path: Path


@dataclass(frozen=True)
class Anchor:
    kind: str  # "point" or "circle"
    centre: np.ndarray
    radius: float
    sense: int


def anchors(pose: Pose, R: float) -> list[tuple[str, Anchor]]:
    p = np.array([pose.x, pose.y])
    return [
        ("point", Anchor("point", p, 0.0, 1)),
        ("geodesic-left", Anchor("circle", turning_centre(pose, 1, R), R, 1)),
        ("geodesic-right", Anchor("circle", turning_centre(pose, -1, R), R, -1)),
    ]


@dataclass(frozen=True)
class Built:
    """One PC as built for one choice of anchors and legs (before the clearance and collision checks)."""

    pc: Path
    start: EndManeuver
    goal: EndManeuver
    reversal: Reversal | None


class Assembler:
    """Builds PC from the PS vertices for one choice of start and goal anchors and one way of driving PS.

    `max_arcs` caps the arcs of any one Star maneuver or reversal (default 16 in the planners): beyond it the
    end is refused as "no room" rather than built as a long shuffle; eq. 8's 2^n grows without bound as
    d_min shrinks towards 0."""

    def __init__(self, scene: Scene, env: OffsetEnvironment, rule: str, max_arcs: int, reverse: bool = False):
        self.scene, self.env, self.rule, self.max_arcs, self.reverse = scene, env, rule, max_arcs, reverse
        self.R = scene.vehicle.turning_radius

    def for_scene(self, scene: Scene) -> Assembler:
        """The same settings on another scene (the centring moves' moved start and goal)."""
        return Assembler(scene, self.env, self.rule, self.max_arcs, self.reverse)

    def star_or_aligned(self, pose: Pose, line_heading: float, at_goal: bool) -> tuple[EndManeuver, float]:
        """Maneuver at a point end so that the vehicle leaves (or, at the goal, arrives) along the line.
        Returns the maneuver and the length it takes of that line (r_min; 0 when aligned)."""
        if at_goal:
            theta_i, theta_path = wrap_angle(pose.theta + math.pi), wrap_angle(line_heading + math.pi)
        else:
            theta_i, theta_path = pose.theta, line_heading
        if abs(wrap_angle(theta_path - theta_i)) < 1e-9:
            return EndManeuver("aligned", Path([line(pose, 0.0)])), 0.0
        if not self.scene.vehicle.can_reverse:
            raise Reject(FailureKind.CANNOT_REVERSE,
                         "the Star maneuver needs reversing and the vehicle cannot reverse")
        P = (pose.x, pose.y)
        params = star_parameters(theta_i, theta_path, d_min_at(P, self.env), self.R, self.rule)
        if not math.isfinite(params.arcs) or params.arcs > self.max_arcs:
            raise Reject(FailureKind.NO_ROOM_STAR,
                         f"no room for a Star maneuver at ({pose.x:.3g}, {pose.y:.3g}): d_min = "
                         f"{params.d_min:.3g} m would need {params.arcs} arcs")
        path = star_maneuver(P, params)
        if at_goal:
            path = transform_for_goal(path)
        return EndManeuver("star", path, params), params.r_min

    def _reversal(self, Q: np.ndarray, u_in: np.ndarray, u_out: np.ndarray) -> tuple[float, Reversal]:
        params = reversal_parameters(heading(u_in), heading(u_out), d_min_at(Q, self.env), self.R, self.rule)
        if not math.isfinite(params.arcs) or params.arcs > self.max_arcs:
            raise Reject(FailureKind.NO_ROOM_REVERSAL, f"no room for a reversal at ({Q[0]:.3g}, {Q[1]:.3g})")
        pt = (float(Q[0]), float(Q[1]))
        return params.r_min, Reversal(pt, params, reversal_maneuver(Q, params))

    def build(self, pts: list[np.ndarray], start_choice, goal_choice, legs: Legs = FORWARD) -> Built:
        """PC for one choice of anchors.

        It is built in the frame of motion: forward primitives along the direction of travel, from the end
        poses turned round where that end's leg is driven in reverse (`join_headings` makes the anchors from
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
        chain = [sa] + [Anchor("point", p, 0.0, 1) for p in pts[1:-1]] + [ga]
        lines = []
        for a, b in zip(chain, chain[1:], strict=False):
            tl = tangent(a.centre, a.radius, a.sense, b.centre, b.radius, b.sense)
            if tl is None:
                raise Reject(FailureKind.NO_TANGENT, "no tangent line between consecutive anchors")
            lines.append(tl)
        start = self.scene.start if legs.before > 0 else flipped_pose(self.scene.start)
        goal = self.scene.goal if legs.after > 0 else flipped_pose(self.scene.goal)
        # start end
        if sa.kind == "circle":
            sm = EndManeuver(s_name, Path([arc_to(start, sa.sense, R, lines[0][0])]))
            res_s = 0.0
        else:
            sm, res_s = self.star_or_aligned(start, heading(lines[0][2]), at_goal=False)
        # goal end
        if ga.kind == "circle":
            T2, u = lines[-1][1], lines[-1][2]
            gm = EndManeuver(g_name, Path([arc_to(Pose(float(T2[0]), float(T2[1]), heading(u)), ga.sense, R,
                                                  np.array([goal.x, goal.y]))]))
            res_g = 0.0
        else:
            gm, res_g = self.star_or_aligned(goal, heading(lines[-1][2]), at_goal=True)
        # corners at the PS vertices, recomputed for the lines actually used; the reversal at Q
        corners: list[tuple[float, list[Primitive]]] = []  # (tangent length on each side, primitives)
        reversal = None
        for k in range(1, len(chain) - 1):
            u_in, u_out = lines[k - 1][2], lines[k][2]
            if k == at:
                t, reversal = self._reversal(chain[k].centre, u_in, u_out)
                corners.append((t, list(reversal.path.primitives)))
                continue
            if abs(signed_turn(u_in, u_out)) > math.pi - 1e-9:
                raise Reject(FailureKind.REVERSES_AT_VERTEX, "the path reverses at a vertex")
            c = fillet_corner(chain[k].centre, u_in, u_out, R)
            corners.append((c.tangent_length, [c.arc] if c.arc.length > 0 else []))

        def drive(j: int) -> int:  # the leg arriving at anchor j, and the corner there (Q's arrives `before`)
            return legs.before if at is None or j <= at else legs.after

        pieces: list[tuple[list[Primitive], int]] = [(list(sm.path.primitives), legs.before)]
        for k, (T1, _T2, u, L) in enumerate(lines):
            lead = res_s if k == 0 else corners[k - 1][0]
            tail = res_g if k == len(lines) - 1 else corners[k][0]
            run = L - lead - tail
            if run < -1e-9 * max(R, L):  # float rounding of the line's own length, never the scene's
                raise Reject(FailureKind.DOES_NOT_FIT,
                             f"maneuvers and fillets do not fit on line {k} ({lead + tail:.3g} m on {L:.3g} m)")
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
        return Built(Path([p for p in prims if p.length > 0] or prims[:1]), sm, gm, reversal)


@dataclass(frozen=True)
class Joined:
    """PC with the maneuvers that make it (the centring moves included in `path`)."""

    path: Path
    start: EndManeuver
    goal: EndManeuver
    legs: Legs
    reversal: Reversal | None


def _candidates(q: Query, ps: Smoothed, rejected: dict[Failure, None]) -> list[Candidate]:
    """Every start x goal anchor (and, with the reverse option, every way of driving PS), ranked."""
    scene, asm = q.scene, q.assembler
    pts = [np.asarray(p) for p in ps.points]
    R = scene.vehicle.turning_radius
    built: list[Candidate] = []
    for legs in leg_options(scene, asm, ps):
        s_pose = scene.start if legs.before > 0 else flipped_pose(scene.start)
        g_pose = scene.goal if legs.after > 0 else flipped_pose(scene.goal)
        for sc in anchors(s_pose, R):
            for gc in anchors(g_pose, R):
                try:
                    b = asm.build(pts, sc, gc, legs)
                except Reject as exc:
                    rejected[exc.failure] = None
                    continue
                full = Path(([q.pre] if q.pre is not None else []) + list(b.pc.primitives)
                            + ([q.post] if q.post is not None else []))
                built.append(Candidate(rank_key(b.pc, full, b.start, b.goal, asm.reverse), len(built), b.pc, full,
                                       b.start, b.goal, legs, b.reversal))
    return sorted(built, key=lambda c: c.order_key)


def join_headings(ctx: Setup, q: Query, ps: Smoothed) -> Joined | Failure:
    """Stages 5 and 6: the best candidate (`_candidates`) that is clear is PC. Ranking: the paper's order,
    geodesics before Star maneuvers, then length; with the reverse option, fewest cusps, then length, then
    the distance driven in reverse (`candidates.rank_key`)."""
    rejected: dict[Failure, None] = {}  # distinct reasons, in order
    for c in _candidates(q, ps, rejected):
        if ctx.expired():
            rejected[Failure(FailureKind.TIME_LIMIT, "time limit reached")] = None
            break
        what = f"{c.start.kind} / {c.goal.kind}" + ("" if c.legs == FORWARD else f" ({c.legs.label})")
        if ctx.clearance.first_violation(c.pc.primitives) is not None:
            rejected[Failure(FailureKind.CONNECTION_CLEARANCE,
                             f"the {what} connection comes closer than d to an obstacle")] = None
            continue
        if not ctx.checker.path_free(c.full):
            rejected[Failure(FailureKind.CONNECTION_COLLIDES, f"the {what} connection collides")] = None
            continue
        return Joined(c.full, c.start, c.goal, c.legs, c.reversal)
    # say the most telling reasons first: a vehicle that cannot reverse, then no room for a Star maneuver
    order = sorted(rejected, key=lambda f: f.kind.rank)
    if not order:
        return Failure(FailureKind.NO_HEADING_JOIN, "no way to meet the start and goal headings")
    return Failure(order[0].kind, "; ".join(f.message for f in order[:3]))
