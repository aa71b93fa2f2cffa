"""The Hybrid A* of before issue 18, kept unchanged for the perf study's "old vs new" (not registered).

Differences from starplanner.baselines.hybrid_astar: the 2-D heuristic is a Python Dijkstra over cells
tested with shapely distances (and ignores the deadline), the analytic expansion is tried every 5 expansions or
within 4 R of the goal, the heuristic weight is 1, and the grid is not bounded. Its docstring as it was:

`hybrid-astar`: Hybrid A* (Dolgov, Thrun, Montemerlo, Diebel 2008), the planner autonomous cars use.

A* over (x, y, heading) cells whose nodes keep continuous states. Each expansion applies motion primitives:
arcs at the minimum radius R (left, right) and a straight piece, forward and (for a car that can reverse)
reverse, each `step` long (or a half or a quarter of it where the full length collides). Costs are length,
times `reverse_penalty` in reverse, plus `switch_penalty` at
every change of direction, `steer_penalty` per metre of turning and `steer_change_penalty` when the
steering changes. The heuristic is the maximum of the obstacle-free Reeds-Shepp (or Dubins) distance, the
"non-holonomic without obstacles" heuristic, and the holonomic-with-obstacles heuristic: a 2-D Dijkstra
distance from the goal over grid cells whose centre keeps the vehicle's inner radius from obstacles.
Every `analytic_every` expansions, and whenever the heuristic says the goal is near, the exact Reeds-Shepp
path to the goal is tried ("analytic expansion"); accepted when the shared swept check finds it free, so
the goal is reached exactly.

Primitive pieces are checked on samples with the footprint grown by the largest body displacement between
samples, so no collision hides between them; the returned path then passes the shared validator.
"""

from __future__ import annotations

import heapq
import math
import time

import numpy as np
import shapely

from starplanner import dubins, reeds_shepp
from starplanner.collision import CollisionChecker
from starplanner.path import Path, Primitive
from starplanner.planner import Planner, PlanResult, failed, solved
from starplanner.scene import Pose, Scene, wrap_angle


def holonomic_heuristic(scene: Scene, resolution: float, clearance: float | None) -> tuple[np.ndarray, tuple]:
    """Dijkstra distances from the goal over an 8-connected grid (metres; inf where blocked or unreachable).

    With a clearance, a cell is free when its centre keeps that distance from obstacles and bounds (the
    heuristic). With `clearance=None`, a cell is blocked only when obstacles cover it entirely: an
    over-approximation of the free space, so "unreachable" on that grid means unreachable for the vehicle."""
    xmin, ymin, xmax, ymax = scene.bounds
    nx = max(1, math.ceil((xmax - xmin) / resolution))
    ny = max(1, math.ceil((ymax - ymin) / resolution))
    xs = xmin + (np.arange(nx) + 0.5) * resolution
    ys = ymin + (np.arange(ny) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    union = shapely.union_all(list(scene.obstacles)) if scene.obstacles else None
    if clearance is None:
        free = np.ones((nx, ny), bool)
        if union is not None:
            h = 0.5 * resolution
            cells = shapely.box(gx.ravel() - h, gy.ravel() - h, gx.ravel() + h, gy.ravel() + h)
            free = ~shapely.covered_by(cells, union).reshape(nx, ny)
    else:
        free = (gx - xmin >= clearance) & (xmax - gx >= clearance) & (gy - ymin >= clearance) & \
            (ymax - gy >= clearance)
        if union is not None:
            shapely.prepare(union)
            pts = shapely.points(gx.ravel(), gy.ravel())
            free &= (shapely.distance(pts, union) >= max(clearance, 1e-12)).reshape(nx, ny)
    dist = np.full((nx, ny), np.inf)
    gi = min(nx - 1, max(0, int((scene.goal.x - xmin) / resolution)))
    gj = min(ny - 1, max(0, int((scene.goal.y - ymin) / resolution)))
    free[gi, gj] = True  # the goal itself is reachable by definition
    dist[gi, gj] = 0.0
    heap = [(0.0, gi, gj)]
    moves = [(di, dj, resolution * math.hypot(di, dj)) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj]
    while heap:
        d, i, j = heapq.heappop(heap)
        if d > dist[i, j]:
            continue
        for di, dj, c in moves:
            a, b = i + di, j + dj
            if 0 <= a < nx and 0 <= b < ny and free[a, b] and d + c < dist[a, b]:
                dist[a, b] = d + c
                heapq.heappush(heap, (d + c, a, b))
    return dist, (xmin, ymin, resolution, nx, ny)


class LegacyHybridAStar(Planner):
    name = "hybrid-astar-legacy"
    deterministic = True
    description = "Hybrid A* (Dolgov et al. 2008): lattice of arcs at R, RS + 2-D heuristics, analytic RS expansion"

    def __init__(self, xy_resolution: float | None = None, heading_bins: int = 72, step: float | None = None,
                 reverse_penalty: float = 2.0, switch_penalty: float | None = None, steer_penalty: float = 0.05,
                 steer_change_penalty: float = 0.1, analytic_every: int = 5, heuristic_weight: float = 1.0,
                 max_expansions: int = 200_000, time_limit: float = 10.0):
        if xy_resolution is not None and not xy_resolution > 0:
            raise ValueError("xy_resolution must be > 0")
        if heading_bins < 8:
            raise ValueError("heading_bins must be >= 8")
        if step is not None and not step > 0:
            raise ValueError("step must be > 0")
        self.xy_resolution, self.heading_bins, self.step = xy_resolution, int(heading_bins), step
        self.reverse_penalty, self.switch_penalty = float(reverse_penalty), switch_penalty
        self.steer_penalty, self.steer_change_penalty = float(steer_penalty), float(steer_change_penalty)
        self.analytic_every, self.heuristic_weight = int(analytic_every), float(heuristic_weight)
        self.max_expansions, self.time_limit = int(max_expansions), float(time_limit)

    def _solve(self, scene: Scene, time_limit: float | None, seed: int | None) -> PlanResult:
        t_end = time.perf_counter() + (time_limit or self.time_limit)
        v = scene.vehicle
        R = v.turning_radius
        res = self.xy_resolution or min(0.5 * R, 0.5 * min(v.length, v.width))  # defaults scaled to R, body
        step = self.step or 1.5 * res * math.sqrt(2)  # long enough to leave the cell
        switch = self.switch_penalty if self.switch_penalty is not None else 2.0 * R
        checker = CollisionChecker.of(scene)
        goal = scene.goal
        directions = (1, -1) if v.can_reverse else (1,)
        steers = (1.0 / R, 0.0, -1.0 / R)

        h2d, (gx0, gy0, gres, gnx, gny) = holonomic_heuristic(scene, res, v.inner_radius)
        si = min(gnx - 1, max(0, int((scene.start.x - gx0) / gres)))
        sj = min(gny - 1, max(0, int((scene.start.y - gy0) / gres)))
        if not math.isfinite(h2d[si, sj]):
            # the inner-radius grid may close a passage only the discretisation narrows: fall back to the
            # grid that over-approximates free space; if even that has no route, no path exists
            h2d, _ = holonomic_heuristic(scene, res, None)
            if not math.isfinite(h2d[si, sj]):
                return failed("the goal is unreachable: no 2-D route from the start even for a point")
        rs_dist = reeds_shepp.ompl_distance(R, reverse=v.can_reverse)
        gpose = (goal.x, goal.y, goal.theta)

        def h(x, y, th):
            i = min(gnx - 1, max(0, int((x - gx0) / gres)))
            j = min(gny - 1, max(0, int((y - gy0) / gres)))
            return self.heuristic_weight * max(rs_dist((x, y, th), gpose), h2d[i, j])

        def key(x, y, th):
            b = int(round(wrap_angle(th) / (2 * math.pi) * self.heading_bins)) % self.heading_bins
            return (int(math.floor((x - gx0) / res)), int(math.floor((y - gy0) / res)), b)

        # samples along a primitive, and the footprint growth that covers the sweep between them; each motion
        # comes in three lengths, the shorter ones tried only where the full one collides (tight spots)
        n_samples = max(2, math.ceil(step / (0.25 * min(v.length, v.width))) + 1)
        spacing = step / (n_samples - 1)
        grow = 0.5 * spacing * (1 + v.circumradius / R) + checker.sweep_tolerance + checker.contact_tolerance
        lengths = (step, 0.5 * step, 0.25 * step)
        local = [(d, k, L) for d in directions for k in steers for L in lengths]
        local_samples = [Primitive(Pose(0, 0, 0), L, k, d).pose_at(np.linspace(0, L, n_samples))
                         for d, k, L in local]
        # nodes: (x, y, theta, g, parent, primitive, direction, curvature)
        s = scene.start
        nodes = [(s.x, s.y, s.theta, 0.0, -1, None, 0, 0.0)]
        best_g = {key(s.x, s.y, s.theta): 0.0}
        heap = [(h(s.x, s.y, s.theta), 0, 0)]
        counter = 1
        expansions = 0
        closed = set()
        reason = "the search space was exhausted: no path"
        while heap:
            if time.perf_counter() > t_end:
                return PlanResult("timeout", reason=f"no path within the time limit ({expansions} expansions)",
                                  stats={"expansions": expansions})
            if expansions >= self.max_expansions:
                reason = f"no path within {self.max_expansions} expansions"
                break
            _, _, idx = heapq.heappop(heap)
            x, y, th, g, _, _, d0, k0 = nodes[idx]
            kk = key(x, y, th)
            if kk in closed:
                continue
            closed.add(kk)
            expansions += 1
            hv = h(x, y, th)
            if expansions % self.analytic_every == 1 or hv < 4 * R:
                tail = self._analytic(Pose(x, y, th), goal, R, v.can_reverse, checker)
                if tail is not None:
                    path = Path(self._chain(nodes, idx) + list(tail.primitives))
                    return solved(path, stats={"expansions": expansions, "nodes": len(nodes)})
            # all successors' samples in one vectorised check
            c, s_ = math.cos(th), math.sin(th)
            world = []
            for smp in local_samples:
                wx = x + c * smp[:, 0] - s_ * smp[:, 1]
                wy = y + s_ * smp[:, 0] + c * smp[:, 1]
                world.append(np.column_stack([wx, wy, th + smp[:, 2]]))
            if checker.poses_valid(np.array([[x, y, th]]), grow)[0]:
                ok = checker.poses_valid(np.vstack(world), grow).reshape(len(local), n_samples).all(axis=1)
            else:
                # a tight node (closer than the margin to an obstacle, e.g. a start in a bay): exact sweeps
                ok = [checker.first_collision(Path([Primitive(Pose(x, y, th), L, k, d)])) is None
                      for d, k, L in local]
            taken = set()
            for (d, k, L), smp, free in zip(local, world, ok, strict=True):
                if not free or (d, k) in taken:
                    continue
                taken.add((d, k))  # the longest free length of each motion
                nx_, ny_, nth = smp[-1]
                cost = L * (self.reverse_penalty if d < 0 else 1.0)
                cost += self.steer_penalty * L * abs(k) * R
                if d0 and d != d0:
                    cost += switch
                if d0 and k != k0:
                    cost += self.steer_change_penalty * abs(k - k0) * R
                ng = g + cost
                nk = key(nx_, ny_, nth)
                if nk in closed or ng >= best_g.get(nk, math.inf):
                    continue
                best_g[nk] = ng
                prim = Primitive(Pose(x, y, th), L, k, d)
                nodes.append((float(nx_), float(ny_), float(nth), ng, idx, prim, d, k))
                heapq.heappush(heap, (ng + h(nx_, ny_, nth), counter, len(nodes) - 1))
                counter += 1
        return failed(reason, stats={"expansions": expansions})

    @staticmethod
    def _chain(nodes, idx) -> list[Primitive]:
        prims = []
        while idx > 0:
            prims.append(nodes[idx][5])
            idx = nodes[idx][4]
        return prims[::-1]

    @staticmethod
    def _analytic(pose: Pose, goal: Pose, R: float, can_reverse: bool, checker: CollisionChecker) -> Path | None:
        """The exact Reeds-Shepp (Dubins, forward only) path to the goal, if the shared sweep finds it free."""
        if can_reverse:
            tail = reeds_shepp.shortest_path(pose, goal, R)
        else:
            tail = dubins.shortest_word(pose, goal, R).to_path(pose, R)
        return tail if checker.first_collision(tail) is None else None
