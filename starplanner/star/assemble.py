"""Stages 5 and 6 (section 3.3): PC from PS and the end maneuvers.

Each end is an anchor: a turning circle (an R-geodesic, left or right; section 3.3.1) or the point itself
(aligned, or the Star maneuver there; section 3.3.2). `Assembler.build` makes PC for one choice of anchors and
one way of driving PS (`Legs`); `join.join_headings` builds every combination, ranks them and returns the first
that is clear.

The paper drives all of PS forward (`FORWARD`, `PaperLegs`). `Legs` and `LegPolicy` are the pipeline's one
extension point: a policy may offer other ways of driving PS (a leg in reverse, joined to the rest by a reversal
at a point Q of PS) and rank the candidates its own way; the reversal itself is the policy's to build.
`starplanner.plus.reverse` (the planner `star-reverse`) is such a policy; nothing here builds a reversal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Protocol

import numpy as np

from starplanner.path import Path, Primitive, flipped, flipped_path, flipped_pose, line, transform_for_goal
from starplanner.scene import Pose, Scene, wrap_angle
from starplanner.star.failure import FailureKind, Reject
from starplanner.star.fillet import Smoothed, fillet_corner, heading, signed_turn
from starplanner.star.offset import OffsetEnvironment
from starplanner.star.orientation import (
    StarParameters,
    arc_to,
    d_min_at,
    star_maneuver,
    star_parameters,
    tangent,
    turning_centre,
)


@dataclass(frozen=True)
class Legs:
    """Which way PS is driven. `before` up to the reversal point Q, `after` from it; without Q one direction
    throughout. Q is inserted into PS after vertex `segment` (it lies on the segment from that vertex to the
    next). The paper: `FORWARD`."""

    before: int = 1
    after: int = 1
    q: tuple[float, float] | None = None
    segment: int = -1

    @property
    def label(self) -> str:
        word = {1: "forward", -1: "reverse"}
        return word[self.before] if self.q is None else f"{word[self.before]}-then-{word[self.after]}"


FORWARD = Legs()


class LegPolicy(Protocol):
    """The ways of driving PS a planner considers, how it reverses at Q, and how it ranks PC candidates."""

    def options(self, scene: Scene, assembler: Assembler, ps: Smoothed) -> list[Legs]: ...

    def reversal(self, assembler: Assembler, Q: np.ndarray, u_in: np.ndarray, u_out: np.ndarray
                 ) -> tuple[float, Reversal]: ...

    def rank_key(self, pc: Path, full: Path, start: EndManeuver, goal: EndManeuver) -> tuple: ...


class PaperLegs:
    """The paper: PS driven forward throughout; candidates in the paper's order (fewest Star maneuvers, then
    length, then fewest maneuvers at all: on equal length an aligned end wins)."""

    def options(self, scene: Scene, assembler: Assembler, ps: Smoothed) -> list[Legs]:
        return [FORWARD]

    def reversal(self, assembler, Q, u_in, u_out):
        raise AssertionError("the paper's legs have no reversal")

    def rank_key(self, pc: Path, full: Path, start: EndManeuver, goal: EndManeuver) -> tuple:
        stars = (start.kind == "star") + (goal.kind == "star")
        plain = (start.kind != "aligned") + (goal.kind != "aligned")
        return (stars, round(pc.length, 9), plain)


PAPER_LEGS = PaperLegs()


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
    d_min shrinks towards 0. `legs`: the ways of driving PS (`PAPER_LEGS`: forward, the paper)."""

    def __init__(self, scene: Scene, env: OffsetEnvironment, rule: str, max_arcs: int,
                 legs: LegPolicy = PAPER_LEGS):
        self.scene, self.env, self.rule, self.max_arcs, self.legs = scene, env, rule, max_arcs, legs
        self.R = scene.vehicle.turning_radius

    def for_scene(self, scene: Scene) -> Assembler:
        """The same settings on another scene (the centring moves' moved start and goal)."""
        return Assembler(scene, self.env, self.rule, self.max_arcs, self.legs)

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
                t, reversal = self.legs.reversal(self, chain[k].centre, u_in, u_out)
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
