"""Beyond the paper: driving a leg of PS in reverse (the planner `star-reverse`, and star-plus's guides).

The paper always drives PS forward. Where an end's heading faces against PS (a goal facing out of its bay, a
start facing the closed end of a corridor) the end must turn round on the spot, with 8 or 16 cusps in a tight
end. `ReverseLegs`, a leg policy of the pipeline (`starplanner.star.assemble.LegPolicy`), offers instead to drive
that end's leg of PS in reverse, joined to the rest by one reversal at a point Q of PS where there is room
(`reversal_points`): eqs. 6-9 applied to a turn of the body by about pi (`reversal_parameters`). Reversed pieces
are built as forward ones and flipped (heading + pi, same trace), so the paper's construction is reused
unchanged; candidates are then ranked by cusps, then length, then the distance driven in reverse.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from starplanner.geometry import Pose, wrap_angle
from starplanner.path import Path, line
from starplanner.registry import register
from starplanner.scene import Scene
from starplanner.star.assemble import FORWARD, Assembler, EndManeuver, Legs, Reversal
from starplanner.star.failure import FailureKind, Reject
from starplanner.star.fillet import Smoothed, heading
from starplanner.star.offset import OffsetEnvironment
from starplanner.star.orientation import StarParameters, d_min_at, d_min_many, direction, fillet_arcs, star_parameters
from starplanner.star.presets import StarPlanner


def reversal_parameters(h_in: float, h_out: float, d_min: float, R: float, rule: str = "minimal"
                        ) -> StarParameters:
    """Eqs. 6-9 for a reversal at a point Q of PS: arrive moving along h_in driving forward, leave moving
    along h_out driving in reverse (body heading h_out + pi). Not in the paper.

    The body turns by beta = |h_out + pi - h_in| (pi where PS runs straight through Q), made by an even
    number k of arcs so that the first is driven forward and the last in reverse: k - 1 cusps, no straight
    moves, and every arc the fillet of a corner at Q, so the whole reversal stays within r_min of Q
    exactly as a Star maneuver does. `minimal`: the fewest even k that fit; `paper`: k = 2^n, n >= 1.
    Where PS runs straight on, k = 2 (one cusp, r_min = R) needs d_min >= R: the familiar three-point turn
    without its middle straight."""
    p = star_parameters(h_in, wrap_angle(h_out + math.pi), d_min, R, rule)
    if p.arcs in (0, math.inf) or p.arcs % 2 == 0:
        return p
    k = p.arcs + 1  # only the paper rule's n = 0 (one arc) or an odd minimal count gets here
    alpha = math.pi - p.beta / k
    return replace(p, arcs=k, n=(1 if rule == "paper" else None), alpha=alpha, r_min=R / math.tan(alpha / 2.0))


def reversal_maneuver(Q, params: StarParameters) -> Path:
    """The reversal of `params` at Q, arriving forward r_min before Q along theta_i, leaving in reverse
    r_min beyond Q along theta_path + pi (the direction of motion). Zero arcs: a plain cusp at Q."""
    Q = np.asarray(Q, float)
    if params.arcs == 0:
        return Path([line(Pose(float(Q[0]), float(Q[1]), params.theta_i), 0.0)])
    if not math.isfinite(params.arcs):
        raise ValueError("no reversal fits: d_min is zero")
    return Path(fillet_arcs(Q, direction(params.theta_i), params, 1))



class ReverseLegs:
    """The leg policy of `star-reverse`: FORWARD, and where an end's heading faces against PS (more than 90
    degrees off), that end's leg in reverse with one reversal at a point of PS (`reversal_points`); where both
    ends face against PS, all of it in reverse."""

    def options(self, scene: Scene, asm: Assembler, ps: Smoothed) -> list[Legs]:
        out = [FORWARD]
        if not scene.vehicle.can_reverse:
            return out
        pts = np.asarray(ps.points, float)
        first, last = heading(pts[1] - pts[0]), heading(pts[-1] - pts[-2])
        start_against = abs(wrap_angle(scene.start.theta - first)) > math.pi / 2
        goal_against = abs(wrap_angle(scene.goal.theta - last)) > math.pi / 2
        if start_against and goal_against:
            out.append(Legs(-1, -1))
        elif goal_against:
            for q, seg in reversal_points(ps, asm.env, asm.R, asm.rule, asm.max_arcs, reversed_end="goal"):
                out.append(Legs(1, -1, q, seg))
        elif start_against:
            for q, seg in reversal_points(ps, asm.env, asm.R, asm.rule, asm.max_arcs, reversed_end="start"):
                out.append(Legs(-1, 1, q, seg))
        return out

    def reversal(self, asm: Assembler, Q: np.ndarray, u_in: np.ndarray, u_out: np.ndarray
                 ) -> tuple[float, Reversal]:
        """The reversal at Q between the legs: (r_min, its maneuver); Reject where there is no room."""
        params = reversal_parameters(heading(u_in), heading(u_out), d_min_at(Q, asm.env), asm.R, asm.rule)
        if not math.isfinite(params.arcs) or params.arcs > asm.max_arcs:
            raise Reject(FailureKind.NO_ROOM_REVERSAL, f"no room for a reversal at ({Q[0]:.3g}, {Q[1]:.3g})")
        pt = (float(Q[0]), float(Q[1]))
        return params.r_min, Reversal(pt, params, reversal_maneuver(Q, params))

    def rank_key(self, pc: Path, full: Path, start: EndManeuver, goal: EndManeuver) -> tuple:
        """Fewest cusps, then length, then the distance driven in reverse."""
        back = sum(p.length for p in full.primitives if p.direction < 0)
        return (full.cusps, round(pc.length, 9), round(back, 9))


REVERSE_LEGS = ReverseLegs()


@register("star-reverse")
class StarReversePlanner(StarPlanner):
    """`star` with legs of PS driven in reverse where an end faces against PS (`ReverseLegs`)."""

    description = "star, plus legs of PS driven in reverse with one reversal where there is room (beyond the paper)"
    legs = REVERSE_LEGS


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
