"""Funnels: a small search in a window around a tight end pose, for the manoeuvre a bay, a slot or a dead end asks.

Where the goal lies in a bay or a parallel slot, or the start in a dead end, no exact connection from the guide's
poses reaches it: the body must shuffle in (or out) with cusps. `funnel` searches outward from the end pose over
short arcs at the turning radius and straight pieces, forward and in reverse where the car can reverse (else
only the motions that drive forward in the path's own time): the motions of a Hybrid A* lattice, each checked
at samples with the footprint grown by the sampling margin so that nothing between them is missed; uniform cost
(length plus the cusp cost), within a window of a few turning radii and a bounded number of expansions. From the
goal it searches backwards in time: every pose it reaches has a known free path *to* the goal; from the start,
forwards: a known free path *from* it. It returns the poses where the body is out of the tight spot (its
footprint clears everything by a margin, or it left the window), cheapest first and spread out, with their
paths: the shortening DAG's `Extra.tails` and `Extra.heads`, which it joins to the guide by exact connections.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from starplanner.collision import CollisionChecker, sampling_margin
from starplanner.geometry import Pose, wrap_angle
from starplanner.path import Path, Primitive
from starplanner.planner import NEVER, Termination
from starplanner.plus.lattice import spacing, unit_motions


@dataclass(frozen=True)
class FunnelOptions:
    cusp_cost: float  # metres per change of direction
    max_expansions: int = 300
    window: float = 3.0  # in turning radii about the end pose
    heading_bins: int = 48
    keep: int = 8  # poses returned at most
    open_clearance: float = 0.5  # footprint clearance (in body widths) at which a pose is out of the tight spot
    stop: Termination = NEVER


@dataclass(frozen=True)
class _Motion:
    direction: int
    curvature: float
    length: float
    samples: np.ndarray  # poses along it in the frame of the pose it leaves
    fine: np.ndarray  # the same at 8 times the samples


def _motions(R: float, step: float, directions: tuple[int, ...], n: int) -> list[_Motion]:
    """The lattice's motions (`lattice.unit_motions`) in two lengths, sampled at n and at 8 times the samples."""
    return [_Motion(p.direction, p.curvature, p.length, p.pose_at(np.linspace(0.0, p.length, n)),
                    p.pose_at(np.linspace(0.0, p.length, 8 * (n - 1) + 1)))
            for p in unit_motions(R, directions, (step, 0.5 * step))]


def funnel(checker: CollisionChecker, root: Pose, to_root: bool, opts: FunnelOptions
           ) -> list[tuple[Pose, tuple[Primitive, ...]]]:
    """Poses out of the tight spot around `root`, each with its known free path: from the pose to `root` when
    `to_root` (a goal funnel), else from `root` to the pose (a start funnel). See the module's docstring.

    Parameters
    ----------
    checker : CollisionChecker
        The scene's checker.
    root : Pose
        The tight end pose (goal or start).
    to_root : bool
        True: the paths lead to `root` (search backwards in time); False: they leave it.
    opts : FunnelOptions
        Cusp cost, budget (expansions), window, output size.

    Returns
    -------
    list of (Pose, tuple of Primitive)
        Up to `opts.keep` poses, cheapest first, none within half a turning radius and 45 degrees of another.
    """
    v = checker.vehicle
    R = v.turning_radius
    res, step, n = spacing(v)
    grow = sampling_margin(checker, step / (n - 1))
    # A goal funnel traces its motions backwards (drive = -direction): a car that cannot reverse may only use
    # the motions that, traced so, drive forward.
    motions = _motions(R, step, (1, -1) if v.can_reverse else ((-1,) if to_root else (1,)), n)
    bins, window = opts.heading_bins, opts.window * R
    open_clear = opts.open_clearance * v.width

    def key(p: Pose):
        return (math.floor(p.x / res), math.floor(p.y / res), int(round(wrap_angle(p.theta) / (2 * math.pi) * bins))
                % bins)

    nodes: list[tuple[Pose, float, int, Primitive | None, int]] = [(root, 0.0, -1, None, 0)]
    heap, best, closed, found = [(0.0, 0)], {key(root): 0.0}, set(), []
    expansions = 0
    while heap and expansions < opts.max_expansions and not opts.stop():
        g, idx = heapq.heappop(heap)
        pose, _, _, _, d0 = nodes[idx]
        k = key(pose)
        if k in closed:
            continue
        closed.add(k)
        expansions += 1
        if idx and (pose.distance(root) > window or checker.clearances(np.array([[pose.x, pose.y, pose.theta]]))[0]
                    >= open_clear):
            found.append(idx)
            continue  # out: a pose to hand on, not to expand further
        for m, end in _free_motions(checker, pose, motions, grow):
            # the motion driven from `pose`; on a goal funnel it is traced backwards: end -> pose, direction -d
            drive = -m.direction if to_root else m.direction
            ng = g + m.length + (opts.cusp_cost if d0 and drive != d0 else 0.0)
            ck = key(end)
            if ck in closed or ng >= best.get(ck, math.inf):
                continue
            best[ck] = ng
            nodes.append((end, ng, idx, Primitive(pose, m.length, m.curvature, m.direction), drive))
            heapq.heappush(heap, (ng, len(nodes) - 1))
    return _spread([(nodes[i][0], _path(nodes, i, to_root)) for i in found], R, opts.keep)


def _free_motions(checker: CollisionChecker, pose: Pose, motions: list[_Motion], grow: float):
    """The longest free length of each motion from `pose`, with its end. Each motion's samples are checked with
    the footprint grown by `grow` (one vectorised call for all); a motion that fails only that way (the pose
    itself closer than the margin to an obstacle, deep in a bay) is checked again at 8 times the samples with an
    eighth of the margin, and without it (a sample whose footprint overlaps an obstacle: it surely collides); only
    what is still undecided goes to the exact sweep."""
    c, s = math.cos(pose.theta), math.sin(pose.theta)

    def world(samples):
        return np.column_stack([pose.x + c * samples[:, 0] - s * samples[:, 1],
                                pose.y + s * samples[:, 0] + c * samples[:, 1], pose.theta + samples[:, 2]])

    coarse = [world(m.samples) for m in motions]
    ok = checker.poses_valid(np.vstack(coarse), grow).reshape(len(motions), -1).all(axis=1)
    unsure = [i for i in range(len(motions)) if not ok[i]]
    if unsure:
        fine_grow = grow / 8.0 + (1 - 1 / 8.0) * (checker.sweep_tolerance + checker.contact_tolerance)
        fine = np.vstack([world(motions[i].fine) for i in unsure])
        n = len(fine) // len(unsure)
        again = checker.poses_valid(fine, fine_grow).reshape(len(unsure), n).all(axis=1)
        body = checker.poses_valid(fine).reshape(len(unsure), n).all(axis=1)  # False: surely collides
        for i, good, maybe in zip(unsure, again, body, strict=True):
            ok[i] = good or (maybe and checker.first_collision(Path([Primitive(
                pose, motions[i].length, motions[i].curvature, motions[i].direction)])) is None)
    done = set()
    for m, w, free in zip(motions, coarse, ok, strict=True):
        if free and (m.direction, m.curvature) not in done:
            done.add((m.direction, m.curvature))
            x, y, th = w[-1]
            yield m, Pose(float(x), float(y), float(wrap_angle(th)))


def _path(nodes, i: int, to_root: bool) -> tuple[Primitive, ...]:
    """The primitives from the root to node i (start funnel), or from node i to the root driven forwards in
    time (goal funnel: each motion reversed, in the opposite order)."""
    prims = []
    while i > 0:
        prims.append(nodes[i][3])
        i = nodes[i][2]
    prims.reverse()  # root -> node i, as expanded
    if not to_root:
        return tuple(prims)
    return tuple(p.reversed() for p in reversed(prims))


def _spread(found, R: float, keep: int):
    """At most `keep` of the poses (cheapest first, as found), none within R / 2 and 45 deg of one kept."""
    out = []
    for pose, prims in found:
        if all(pose.distance(q) > 0.5 * R or pose.heading_error(q) > math.pi / 4 for q, _ in out):
            out.append((pose, prims))
            if len(out) == keep:
                break
    return out
