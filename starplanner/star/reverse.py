"""Beyond the paper, off by default (`reverse=True`, the planner `star-reverse`): driving a leg of PS in reverse.

An end whose heading faces against PS has its leg of PS driven in reverse, joined to the rest by one
reversal at a point of PS with room (`leg_options`, `reversal_points`, `orientation.reversal_parameters`).
The assembler (assemble.py) builds PC for each `Legs`; the reversal itself is eqs. 6-9 applied to a turn
of the body by about pi.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from starplanner.scene import Scene, wrap_angle
from starplanner.star.fillet import Smoothed, heading
from starplanner.star.offset import OffsetEnvironment
from starplanner.star.orientation import d_min_many, reversal_parameters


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


def leg_options(scene: Scene, asm, ps: Smoothed) -> list[Legs]:
    """FORWARD (the paper), and with the reverse option the ways of driving PS that can pay off: where an
    end's heading faces against PS (more than 90 degrees off), that end's leg is driven in reverse, with one
    reversal at a point of PS chosen by `reversal_points`; where both ends face against PS, all of it is.
    `asm` is the scene's `assemble.Assembler` (its env, R, rule, max_arcs and reverse option)."""
    out = [FORWARD]
    if not asm.reverse or not scene.vehicle.can_reverse:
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
