"""A small bounded lattice search, the last resort of `star-plus` (beyond the paper).

Where even the smallest offsets give no guide (a goal deep in a bay the disc model cannot enter, a map the
offsets cut in two), this finds one with the exact footprint: A* over (x, y, heading) cells whose nodes keep
continuous poses (the idea of Dolgov et al.'s Hybrid A*, written here in small steps):

1. `distance_grid`: 2-D shortest distances from the goal over grid cells that keep the body's inner radius from
   obstacles (`starplanner.grid`), an admissible-in-practice estimate of the distance around them;
2. `_motions`: arcs at the turning radius R left and right and a straight piece, `step` long, forward and
   (for a vehicle that can reverse) reverse, each also at a half and a quarter of that length;
3. `_expand`: every motion's samples checked at once with the footprint grown by the largest displacement
   between samples (so nothing between them is missed);
4. `_analytic`: every few expansions the exact Reeds-Shepp (Dubins) path to the goal, kept when the shared
   sweep finds it free, so the goal is reached exactly.

Cost is length plus `cusp_cost` per change of direction: the same ranking as the rest of `star-plus`, no
penalty for reversing as such. The heuristic is weighted (`heuristic_weight`, default 2: weighted A*, whose
paths cost at most twice the lattice optimum) because the path is only a guide: finding one fast matters more
than its length, which the shortening recovers. Bounded by `max_expansions` and the termination condition; the
path it returns is then shortened by `shortcut` and judged, like every other, by the shared sweep and the validator.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from starplanner.collision import CollisionChecker, sampling_margin
from starplanner.grid import Grid, GridTooLarge, free_cells, grid_distances
from starplanner.path import Path, Primitive
from starplanner.planner import NEVER, Termination
from starplanner.scene import Pose, Scene, wrap_angle
from starplanner.steering import Steer


@dataclass(frozen=True)
class LatticeOptions:
    cusp_cost: float  # metres per change of direction
    max_expansions: int = 20_000
    stop: Termination = NEVER
    heading_bins: int = 72
    analytic_every: int = 8
    heuristic_weight: float = 2.0  # weighted A*: a guide found fast; `shortcut` then takes the detours out


def distance_grid(scene: Scene, res: float, clearance: float, stop: Termination = NEVER):
    """Step 1: 8-connected shortest distances from the goal (metres; inf where blocked or unreachable) over the
    cells of `starplanner.grid` whose centre keeps `clearance` from every obstacle and the bounds (exact
    distances), and a lookup `at(x, y)`; None when `stop` expires first. The goal's own cell is always free."""
    grid = Grid.over(scene, res)
    free = free_cells(scene, grid, clearance, stop, exact=True)
    if free is None:
        return None
    dist = grid_distances(free, grid.cell(scene.goal.x, scene.goal.y), grid.resolution, stop)
    if dist is None:
        return None

    def at(x: float, y: float) -> float:
        i, j = grid.cell(x, y)
        return float(dist[i, j])

    return at


def spacing(vehicle) -> tuple[float, float, int]:
    """The lattice's cell size, motion length and samples per motion for `vehicle` (the funnels' too): cells of
    half the turning radius or half the smaller side, motions one cell diagonal and a half long, samples a
    quarter of the smaller side apart."""
    res = min(0.5 * vehicle.turning_radius, 0.5 * min(vehicle.length, vehicle.width))
    step = 1.5 * res * math.sqrt(2.0)
    return res, step, max(2, math.ceil(step / (0.25 * min(vehicle.length, vehicle.width))) + 1)


def unit_motions(R: float, directions: tuple[int, ...], lengths: tuple[float, ...]) -> list[Primitive]:
    """The motions from the origin pose: left, straight and right at the turning radius `R`, in each of
    `directions` and each of `lengths`, in that order."""
    return [Primitive(Pose(0.0, 0.0, 0.0), length, k, d)
            for d in directions for k in (1.0 / R, 0.0, -1.0 / R) for length in lengths]


def _motions(R: float, step: float, can_reverse: bool, n_samples: int):
    """Step 2: (direction, curvature, length, samples in the frame of the pose they leave). Each motion comes
    in three lengths, step, step / 2 and step / 4; the shorter ones count only where the longer collide (in a
    bay the full step often cannot be driven at all)."""
    prims = unit_motions(R, (1, -1) if can_reverse else (1,), (step, 0.5 * step, 0.25 * step))
    return [(p.direction, p.curvature, p.length, p.pose_at(np.linspace(0.0, p.length, n_samples))) for p in prims]


def lattice_search(scene: Scene, checker: CollisionChecker, steer: Steer, opts: LatticeOptions
                   ) -> tuple[Path | None, dict]:
    """A path from the scene's start to its goal, or None (with the reason in the stats)."""
    v = scene.vehicle
    R = v.turning_radius
    res, step, n_samples = spacing(v)
    try:
        at = distance_grid(scene, res, v.inner_radius, opts.stop)
    except GridTooLarge as exc:
        return None, {"expansions": 0, "reason": f"lattice search: {exc}"}
    if at is None:
        return None, {"expansions": 0, "reason": "lattice search: time budget spent (the distance grid)"}
    s, goal = scene.start, scene.goal
    grow = sampling_margin(checker, step / (n_samples - 1))
    motions = _motions(R, step, v.can_reverse, n_samples)
    bins = opts.heading_bins

    x0, y0 = scene.bounds[0], scene.bounds[1]

    def key(x, y, th):
        return (math.floor((x - x0) / res), math.floor((y - y0) / res),
                int(round(wrap_angle(th) / (2 * math.pi) * bins)) % bins)

    def h(pose: Pose) -> float:
        g2 = at(pose.x, pose.y)
        return opts.heuristic_weight * max(steer.length(pose, goal), g2 if math.isfinite(g2) else 0.0)

    # nodes: (pose, cost, parent, primitive, direction)
    nodes: list[tuple[Pose, float, int, Primitive | None, int]] = [(s, 0.0, -1, None, 0)]
    best = {key(s.x, s.y, s.theta): 0.0}
    heap = [(h(s), 0)]
    closed: set = set()
    stats = {"expansions": 0}
    while heap:
        if opts.stop():
            stats["reason"] = "lattice search: time budget spent"
            return None, stats
        if stats["expansions"] >= opts.max_expansions:
            stats["reason"] = f"lattice search: no path within {opts.max_expansions} expansions"
            return None, stats
        _, idx = heapq.heappop(heap)
        pose, g, _, _, d0 = nodes[idx]
        k = key(pose.x, pose.y, pose.theta)
        if k in closed:
            continue
        closed.add(k)
        stats["expansions"] += 1
        if stats["expansions"] % opts.analytic_every == 1 or steer.length(pose, goal) < 3 * R:
            tail = _analytic(pose, goal, steer, checker)
            if tail is not None:
                prims = _chain(nodes, idx) + list(tail.primitives)
                return Path([p for p in prims if p.length > 0] or prims[:1]), stats
        for d, kappa, length, end in _expand(pose, motions, checker, grow):
            ng = g + length + (opts.cusp_cost if d0 and d != d0 else 0.0)
            ck = key(end.x, end.y, end.theta)
            if ck in closed or ng >= best.get(ck, math.inf):
                continue
            best[ck] = ng
            nodes.append((end, ng, idx, Primitive(pose, length, kappa, d), d))
            heapq.heappush(heap, (ng + h(end), len(nodes) - 1))
    stats["reason"] = "lattice search: the reachable lattice was exhausted"
    return None, stats


def _expand(pose: Pose, motions, checker: CollisionChecker, grow: float):
    """Step 3: for each motion the longest of its lengths whose grown samples are all free, with its end."""
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    world = []
    for *_, smp in motions:
        world.append(np.column_stack([pose.x + c * smp[:, 0] - s * smp[:, 1], pose.y + s * smp[:, 0] + c * smp[:, 1],
                                      pose.theta + smp[:, 2]]))
    m = len(world[0])
    valid = checker.poses_valid(np.vstack([np.array([[pose.x, pose.y, pose.theta]]), *world]), grow)  # one call
    if valid[0]:
        ok = valid[1:].reshape(len(motions), m).all(axis=1)
    else:  # a node closer than the margin to an obstacle (a start in a bay): exact sweeps
        ok = [checker.first_collision(Path([Primitive(pose, length, k, d)])) is None for d, k, length, _ in motions]
    done = set()
    for (d, k, length, _), w, free in zip(motions, world, ok, strict=True):
        if free and (d, k) not in done:
            done.add((d, k))
            x, y, th = w[-1]
            yield d, k, length, Pose(float(x), float(y), float(th))


def _analytic(pose: Pose, goal: Pose, steer: Steer, checker: CollisionChecker) -> Path | None:
    """Step 4: the exact connection to the goal, if the shared sweep finds it free."""
    tail = steer.path(pose, goal)
    return tail if checker.first_collision(tail) is None else None


def _chain(nodes, idx: int) -> list[Primitive]:
    prims = []
    while idx > 0:
        prims.append(nodes[idx][3])
        idx = nodes[idx][2]
    return prims[::-1]
