"""Stages 5 and 6 (section 3.3) put together: every PC candidate for a PS, ranked, and the first that is clear.

A candidate is one choice of start and goal anchor (an R-geodesic left or right, or the point itself: aligned
or the Star maneuver) and one way of driving PS (`assemble.Legs`; the paper's: forward). Each is held to the
paper's clearance model (the tracking point d from every obstacle) and then to the shared footprint sweep.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from starplanner.path import Path, flipped_pose
from starplanner.star.assemble import FORWARD, EndManeuver, Legs, Reversal, anchors
from starplanner.star.context import Query, Setup
from starplanner.star.failure import Failure, FailureKind, Reject
from starplanner.star.fillet import Smoothed


@dataclass(frozen=True)
class Candidate:
    """One assembled PC, with the key it is ranked by (`rank_key`) and the order it was built in (ties)."""

    key: tuple
    order: int
    pc: Path  # as assembled from PS and the end maneuvers
    full: Path  # with the centring moves, if any
    start: EndManeuver
    goal: EndManeuver
    legs: Legs
    reversal: Reversal | None

    @property
    def order_key(self) -> tuple:
        return (self.key, self.order)


@dataclass(frozen=True)
class Joined:
    """PC with the maneuvers that make it (the centring moves included in `path`)."""

    path: Path
    start: EndManeuver
    goal: EndManeuver
    legs: Legs
    reversal: Reversal | None


def _candidates(q: Query, ps: Smoothed, rejected: dict[Failure, None]) -> list[Candidate]:
    """Every start x goal anchor, for every way of driving PS the leg policy offers, ranked by its key."""
    scene, asm = q.scene, q.assembler
    pts = [np.asarray(p) for p in ps.points]
    R = scene.vehicle.turning_radius
    built: list[Candidate] = []
    for legs in asm.legs.options(scene, asm, ps):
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
                built.append(Candidate(asm.legs.rank_key(b.pc, full, b.start, b.goal), len(built), b.pc, full,
                                       b.start, b.goal, legs, b.reversal))
    return sorted(built, key=lambda c: c.order_key)


def join_headings(ctx: Setup, q: Query, ps: Smoothed) -> Joined | Failure:
    """Stages 5 and 6: the best candidate (`_candidates`) that is clear is PC. Ranking: the leg policy's key
    (the paper's order: geodesics before Star maneuvers, then length; `assemble.PaperLegs.rank_key`)."""
    rejected: dict[Failure, None] = {}  # distinct reasons, in order
    for c in _candidates(q, ps, rejected):
        if ctx.stop():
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
