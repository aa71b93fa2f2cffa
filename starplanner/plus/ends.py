"""The end planner: a bounded search rooted at an end pose for the few-cusp manoeuvre out of a tight spot.

Where the start or the goal lies in a bay, a parallel slot, a dead end, or touches an obstacle, no exact
connection from a guide's poses reaches it: the body must shuffle out (or in) with cusps first. `end_exits`
searches from the end pose over exact motions, forward and in reverse where the car can reverse, each an arc of
curvature in `curvatures` (the turning radius R, and gentler arcs 4 and 16 times wider, which a body close to a
curb needs: any arc at R dips a curb-side corner of a centred body by (hypot(L/2, R + W/2) - R - W/2) toward it,
9.3 cm for the 1 x 0.6 m car) or a straight piece. Each motion is driven as far as the shared sweep lets it, up to
one lattice step (`lattice_spacing`): `first_collision` gives where the body first touches, and the motion stops
a few sweep tolerances short of it. So a shuffle between a curb and two blocks goes as far as the slot allows at
every stroke, and the poses along the end's free axis (straight strokes forward and back) are the search's first
seeds.

Search: best first on cost = length + `cusp_cost` per change of direction (the ranking of the rest of
star-plus), with the heuristic h = max(0, open - clearance) / (1 + d / R) (d the body's reach): the clearance of
the footprint grows by at most (1 + d / R) per metre driven, so h never overestimates the length still to drive.
A pose is an *exit* once its footprint clears every obstacle and side by `open_clearance` body widths, or it
leaves the `window` (a few R about the root); exits are not expanded. Duplicates are cut on cells a twentieth of
the body's smaller side wide and a degree of heading (shuffles move centimetres), and the search stops after
`expansions` expansions, `keep` exits, or at `stop`.

Completeness: resolution-complete in the motion set. Every motion is exact and checked by the shared sweep, so
every exit comes with a free path; if a path of such strokes (each at least `min_stroke` long, cells and
headings told apart at the resolution above) leaves the tight spot within the budget, the search finds the
cheapest one to within that resolution. It does not decide that none exists: a budget that runs out says only
that none was found.

From the goal it searches backwards in time: a motion driven from a pose p is the path from its end to p driven
the other way (`Primitive.reversed`), so every exit has a known free path *to* the goal; a car that cannot reverse
then uses only the motions that, traced back, drive forward. From the start it searches forwards.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field

import numpy as np

from starplanner.collision import CollisionChecker
from starplanner.geometry import Pose, wrap_angle
from starplanner.path import Path, Primitive
from starplanner.planner import NEVER, Termination

CURVATURE_SCALES = (1.0, 0.25, 0.0625)  # arcs at R, 4 R and 16 R, left and right
HEADING_BINS = 360  # a degree
CELL_FRACTION = 0.05  # of the body's smaller side: the duplicate cells' side
MIN_STROKE_FRACTION = 0.05  # of the smaller side: shorter strokes are not driven


@dataclass(frozen=True)
class EndBudget:
    """How far one end search may go: `expansions`, the `window` (in R about the root), an exit's clearance
    (`open_clearance`, in body widths) and how many exits to return (`keep`)."""

    expansions: int = 150
    window: float = 3.0
    open_clearance: float = 0.5
    keep: int = 8


@dataclass(frozen=True)
class Exit:
    """A pose out of the tight spot, its free path (from the root for a start, to it for a goal: in driving
    order) and the path's cost (length plus cusp cost)."""

    pose: Pose
    path: tuple[Primitive, ...]
    cost: float


@dataclass
class EndStats:
    expansions: int = 0
    sweeps: int = 0
    exits: int = 0
    why_stopped: str = ""
    motions: list = field(default_factory=list, repr=False)


def lattice_spacing(vehicle) -> tuple[float, float]:
    """(cell, stroke): the lattice's cell, min(R / 2, half the smaller side), and the longest stroke, one and a half
    cell diagonals (what Hybrid A*-style lattices drive per expansion)."""
    res = min(0.5 * vehicle.turning_radius, 0.5 * min(vehicle.length, vehicle.width))
    return res, 1.5 * res * math.sqrt(2.0)


def motion_set(vehicle, to_root: bool) -> list[tuple[int, float]]:
    """(direction, curvature) of every motion the search drives from a pose: each of `CURVATURE_SCALES` left and
    right and a straight, forward and (where the car can reverse) in reverse; a goal search of a car that cannot
    reverse drives only backwards (traced back: forwards)."""
    k = vehicle.max_curvature
    curvatures = [0.0] + [s * c * k for c in CURVATURE_SCALES for s in (1.0, -1.0)]
    if vehicle.can_reverse:
        dirs = (1, -1)
    else:
        dirs = (-1,) if to_root else (1,)
    return [(d, c) for d in dirs for c in curvatures]


def end_exits(checker: CollisionChecker, root: Pose, to_root: bool, cusp_cost: float, budget: EndBudget = EndBudget(),
              stop: Termination = NEVER) -> tuple[list[Exit], EndStats]:
    """Poses out of the tight spot around `root`, cheapest first, each with its free path (module docstring).

    Parameters
    ----------
    checker : CollisionChecker
        The scene's checker (its vehicle, world and sweep).
    root : Pose
        The tight end pose.
    to_root : bool
        True for a goal (the paths lead to `root`), False for a start (they leave it).
    cusp_cost : float
        Metres per change of direction.
    budget : EndBudget
        Expansions, window, exit clearance, exits kept.
    stop : Termination
        The call's time limit.

    Returns
    -------
    (list of Exit, EndStats)
        Up to `budget.keep` exits, none within a quarter of R and 30 degrees of a cheaper one; the search's counts.

    Examples
    --------
    >>> import shapely
    >>> from starplanner import Vehicle
    >>> from starplanner.world import World
    >>> bay = [shapely.box(2, 0, 3, 1.5), shapely.box(3.8, 0, 4.8, 1.5)]  # a 0.8 m wide bay, 1.5 m deep
    >>> c = World((0, 0, 12, 6), bay, Vehicle(1.0, 0.6, 1.0)).checker
    >>> exits, stats = end_exits(c, Pose(3.4, 0.75, math.pi / 2), to_root=True, cusp_cost=1.0)
    >>> len(exits) > 0 and all(e.path[-1].end.distance(Pose(3.4, 0.75, 0)) < 1e-9 for e in exits)
    True
    """
    v = checker.vehicle
    R = v.turning_radius
    size = min(v.length, v.width)
    _, stroke = lattice_spacing(v)
    motions = motion_set(v, to_root)
    open_clear, window = budget.open_clearance * v.width, budget.window * R
    slope = 1.0 + v.circumradius / R
    q, bins = CELL_FRACTION * size, HEADING_BINS
    min_stroke, backoff = MIN_STROKE_FRACTION * size, 4.0 * checker.sweep_tolerance
    stats = EndStats()

    def key(p: Pose):
        return (math.floor(p.x / q), math.floor(p.y / q), int(round(wrap_angle(p.theta) / (2 * math.pi) * bins)) % bins)

    def clearance(p: Pose) -> float:
        return float(checker.clearances(np.array([[p.x, p.y, p.theta]]))[0])

    # nodes: (pose, cost, parent, primitive driven from the parent, driving direction in real time)
    nodes: list[tuple[Pose, float, int, Primitive | None, int]] = [(root, 0.0, -1, None, 0)]
    heap = [(max(0.0, open_clear - clearance(root)) / slope, 0.0, 0)]
    best, closed, found = {key(root): 0.0}, set(), []
    while heap:
        if stop():
            stats.why_stopped = "time limit"
            break
        if stats.expansions >= budget.expansions:
            stats.why_stopped = "expansions"
            break
        _, g, idx = heapq.heappop(heap)
        pose, _, _, _, d0 = nodes[idx]
        k = key(pose)
        if k in closed:
            continue
        closed.add(k)
        stats.expansions += 1
        if idx and (pose.distance(root) > window or clearance(pose) >= open_clear):
            found.append(idx)
            if len(_spread(nodes, found, R, budget.keep)) >= budget.keep:
                stats.why_stopped = "exits"
                break
            continue
        for d, kappa in motions:
            prim = _stroke(checker, pose, d, kappa, stroke, min_stroke, backoff, stats)
            if prim is None:
                continue
            end = prim.end
            drive = -d if to_root else d
            ng = g + prim.length + (cusp_cost if d0 and drive != d0 else 0.0)
            ck = key(end)
            if ck in closed or ng >= best.get(ck, math.inf):
                continue
            best[ck] = ng
            nodes.append((end, ng, idx, prim, drive))
            h = max(0.0, open_clear - clearance(end)) / slope
            heapq.heappush(heap, (ng + h, ng, len(nodes) - 1))
    else:
        stats.why_stopped = "exhausted"
    kept = _spread(nodes, found, R, budget.keep)
    stats.exits = len(kept)
    return [Exit(nodes[i][0], _path(nodes, i, to_root), nodes[i][1]) for i in kept], stats


def _stroke(checker: CollisionChecker, pose: Pose, d: int, kappa: float, stroke: float, min_stroke: float,
            backoff: float, stats: EndStats) -> Primitive | None:
    """The motion (d, kappa) from `pose` driven as far as the sweep lets it, up to `stroke`; None where less than
    `min_stroke` of it is free."""
    prim = Primitive(pose, stroke, kappa, d)
    stats.sweeps += 1
    hit = checker.first_collision(Path([prim]))
    if hit is None:
        return prim
    length = hit.s - backoff
    while length >= min_stroke:
        prim = Primitive(pose, length, kappa, d)
        stats.sweeps += 1
        if checker.first_collision(Path([prim])) is None:
            return prim
        length *= 0.5  # (the hit's s is where a hull first touches; a shorter stroke is free unless grazing)
    return None


def _path(nodes, i: int, to_root: bool) -> tuple[Primitive, ...]:
    """The primitives from the root to node i (a start search), or from node i to the root driven forwards in
    time (a goal search: each motion reversed, in the opposite order)."""
    prims = []
    while i > 0:
        prims.append(nodes[i][3])
        i = nodes[i][2]
    prims.reverse()
    if not to_root:
        return tuple(prims)
    return tuple(p.reversed() for p in reversed(prims))


def _spread(nodes, found: list[int], R: float, keep: int) -> list[int]:
    """The exits to keep, cheapest first: none within R / 4 and 30 degrees of a cheaper kept one."""
    out: list[int] = []
    for i in sorted(found, key=lambda i: (nodes[i][1], i)):
        p = nodes[i][0]
        if all(p.distance(nodes[j][0]) > 0.25 * R or p.heading_error(nodes[j][0]) > math.pi / 6 for j in out):
            out.append(i)
            if len(out) == keep:
                break
    return out
