"""`hybrid-astar`: Hybrid A* (Dolgov, Thrun, Montemerlo, Diebel 2008), the planner autonomous cars use.

A* over (x, y, heading) cells whose nodes keep continuous states. Each expansion applies motion primitives:
arcs at the minimum radius R (left, right) and a straight piece, forward and (for a car that can reverse)
reverse, each `step` long (or a half or a quarter of it where the full length collides); the node and all its
successors' samples are checked in one vectorised call. Costs are length, times `reverse_penalty` in reverse,
plus `switch_penalty` at every change of direction, `steer_penalty` per metre of turning and
`steer_change_penalty` when the steering changes. The heuristic, weighted by `heuristic_weight` (1.5: a
weighted A*, as Hybrid A* implementations use; at 1 the penalties make the search flood), is the maximum of
the obstacle-free Reeds-Shepp (or Dubins) distance, the "non-holonomic without obstacles" heuristic, and the
holonomic-with-obstacles heuristic: 8-connected grid distances from the goal over cells whose centre keeps the
vehicle's inner radius from obstacles, computed once per scene as an array (a vectorised relaxation; the grid
coarsened to about HEURISTIC_CELLS cells, a scene needing more than MAX_COARSENING times coarser cells is
refused with a reason; the deadline is honoured while it is computed). The exact Reeds-Shepp path to the
goal is tried on a schedule that depends on the heuristic, more often near the goal (Dolgov et al.): at every
node within 2 R, every k-th node at 2 k R, at most every `analytic_every`; it is accepted when the shared
swept check finds it free, so the goal is reached exactly.

Primitive pieces are checked on samples with the footprint grown by the largest body displacement between
samples, so no collision hides between them; the returned path then passes the shared validator.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass

import numpy as np
import shapely

from starplanner import dubins, reeds_shepp
from starplanner.collision import CollisionChecker
from starplanner.path import Path, Primitive
from starplanner.planner import Planner, PlanResult, failed, register, solved
from starplanner.scene import Pose, Scene, wrap_angle

HEURISTIC_CELLS = 160_000  # the 2-D heuristic grid is coarsened to about this many cells (about 1.3 MB an array)
MAX_COARSENING = 8  # ... but its cells at most this many times the search's cells: beyond, the scene is refused


class GridTooLarge(ValueError):
    """The scene needs more than HEURISTIC_CELLS * MAX_COARSENING**2 cells at the search's resolution."""


@dataclass(frozen=True)
class Grid:
    """An axis-aligned grid of square cells over the scene's bounds."""

    x0: float
    y0: float
    resolution: float
    nx: int
    ny: int

    @classmethod
    def over(cls, scene: Scene, resolution: float) -> Grid:
        """At `resolution`, or coarser (up to MAX_COARSENING times) to stay near HEURISTIC_CELLS cells."""
        xmin, ymin, xmax, ymax = scene.bounds
        cell = max(resolution, math.sqrt((xmax - xmin) * (ymax - ymin) / HEURISTIC_CELLS))
        if cell > MAX_COARSENING * resolution:
            n = (xmax - xmin) * (ymax - ymin) / resolution**2
            raise GridTooLarge(f"the scene needs a heuristic grid of {n:.3g} cells at {resolution:.3g} m, above the "
                               f"cap of {HEURISTIC_CELLS * MAX_COARSENING**2:,} (set a coarser xy_resolution)")
        nx = max(1, math.ceil((xmax - xmin) / cell))
        ny = max(1, math.ceil((ymax - ymin) / cell))
        return cls(xmin, ymin, cell, nx, ny)

    def centres(self) -> tuple[np.ndarray, np.ndarray]:
        xs = self.x0 + (np.arange(self.nx) + 0.5) * self.resolution
        ys = self.y0 + (np.arange(self.ny) + 0.5) * self.resolution
        return np.meshgrid(xs, ys, indexing="ij")

    def cell(self, x: float, y: float) -> tuple[int, int]:
        return (min(self.nx - 1, max(0, int((x - self.x0) / self.resolution))),
                min(self.ny - 1, max(0, int((y - self.y0) / self.resolution))))


def free_cells(scene: Scene, grid: Grid, clearance: float | None, deadline: float | None = None) -> np.ndarray | None:
    """Cells a search may cross. With a clearance: cells whose centre keeps that distance from obstacles and
    bounds (the obstacles grown once by the clearance, then one vectorised point test). With None: every cell
    but those obstacles cover entirely, an over-approximation of the free space, so "unreachable" on it means
    unreachable for the vehicle. None when the deadline passes first."""
    gx, gy = grid.centres()
    xmin, ymin, xmax, ymax = scene.bounds
    if clearance is None:
        free = np.ones((grid.nx, grid.ny), bool)
        if scene.obstacles:
            union = shapely.union_all(list(scene.obstacles))
            shapely.prepare(union)
            inside = np.flatnonzero(shapely.contains_xy(union, gx, gy).ravel())  # only these can be covered
            h = 0.5 * grid.resolution
            flat = free.ravel()
            for k in range(0, len(inside), 20_000):
                if deadline is not None and time.perf_counter() > deadline:
                    return None
                idx = inside[k:k + 20_000]
                x, y = gx.ravel()[idx], gy.ravel()[idx]
                flat[idx] = ~shapely.covered_by(shapely.box(x - h, y - h, x + h, y + h), union)
        return free
    free = (gx - xmin >= clearance) & (xmax - gx >= clearance) & (gy - ymin >= clearance) & (ymax - gy >= clearance)
    if scene.obstacles:
        grown = shapely.union_all(list(scene.obstacles)).buffer(max(clearance, 1e-12), quad_segs=4)
        shapely.prepare(grown)
        free &= ~shapely.intersects_xy(grown, gx, gy)
    return free


def grid_distances(free: np.ndarray, goal: tuple[int, int], resolution: float,
                   deadline: float | None = None) -> np.ndarray | None:
    """8-connected shortest distances (metres) from the goal cell over free cells; inf where unreachable.

    Dijkstra's distances computed as the fixpoint of Bellman-Ford relaxation, each sweep vectorised over the
    whole grid (the number of sweeps is at most the longest shortest path in cells). None at the deadline."""
    nx, ny = free.shape
    dist = np.full((nx + 2, ny + 2), np.inf)  # padded: the border is never free
    ok = np.zeros((nx + 2, ny + 2), bool)
    ok[1:-1, 1:-1] = free
    ok[goal[0] + 1, goal[1] + 1] = True
    dist[goal[0] + 1, goal[1] + 1] = 0.0
    moves = [(di, dj, resolution * math.hypot(di, dj)) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj]
    inner = dist[1:-1, 1:-1]
    while True:
        if deadline is not None and time.perf_counter() > deadline:
            return None
        best = inner.copy()
        for di, dj, c in moves:
            np.minimum(best, dist[1 + di:nx + 1 + di, 1 + dj:ny + 1 + dj] + c, out=best)
        best[~ok[1:-1, 1:-1]] = np.inf
        if np.array_equal(best, inner):
            return inner.copy()
        inner[...] = best


def holonomic_heuristic(scene: Scene, resolution: float, clearance: float | None,
                        deadline: float | None = None) -> tuple[np.ndarray | None, Grid]:
    """The holonomic-with-obstacles heuristic of Dolgov et al.: grid distances from the goal (metres; inf where
    blocked or unreachable), computed once per scene as an array. None when the deadline passes first."""
    grid = Grid.over(scene, resolution)
    free = free_cells(scene, grid, clearance, deadline)
    if free is None:
        return None, grid
    return grid_distances(free, grid.cell(scene.goal.x, scene.goal.y), grid.resolution, deadline), grid


@register("hybrid-astar")
class HybridAStar(Planner):
    name = "hybrid-astar"
    deterministic = True
    description = "Hybrid A* (Dolgov et al. 2008): lattice of arcs at R, RS + 2-D heuristics, analytic RS expansion"

    def __init__(self, xy_resolution: float | None = None, heading_bins: int = 72, step: float | None = None,
                 reverse_penalty: float = 2.0, switch_penalty: float | None = None, steer_penalty: float = 0.05,
                 steer_change_penalty: float = 0.1, analytic_every: int = 10, heuristic_weight: float = 1.5,
                 max_expansions: int = 200_000):
        if xy_resolution is not None and not xy_resolution > 0:
            raise ValueError("xy_resolution must be > 0")
        if heading_bins < 8:
            raise ValueError("heading_bins must be >= 8")
        if step is not None and not step > 0:
            raise ValueError("step must be > 0")
        if not int(analytic_every) >= 1:
            raise ValueError("analytic_every must be >= 1")
        self.xy_resolution, self.heading_bins, self.step = xy_resolution, int(heading_bins), step
        self.reverse_penalty, self.switch_penalty = float(reverse_penalty), switch_penalty
        self.steer_penalty, self.steer_change_penalty = float(steer_penalty), float(steer_change_penalty)
        self.analytic_every, self.heuristic_weight = int(analytic_every), float(heuristic_weight)
        self.max_expansions = int(max_expansions)

    default_time_limit = 10.0

    def _solve(self, scene: Scene, time_limit: float | None, seed: int | None) -> PlanResult:
        t_end = time.perf_counter() + (time_limit if time_limit is not None else self.default_time_limit)
        v = scene.vehicle
        R = v.turning_radius
        res = self.xy_resolution or min(0.5 * R, 0.5 * min(v.length, v.width))  # defaults scaled to R, body
        step = self.step or 1.5 * res * math.sqrt(2)  # long enough to leave the cell
        switch = self.switch_penalty if self.switch_penalty is not None else 2.0 * R
        checker = CollisionChecker.of(scene)
        goal = scene.goal
        directions = (1, -1) if v.can_reverse else (1,)
        steers = (1.0 / R, 0.0, -1.0 / R)

        late = PlanResult("timeout", reason="the time limit passed while the 2-D heuristic was computed",
                          stats={"expansions": 0})
        try:
            h2d, grid = holonomic_heuristic(scene, res, v.inner_radius, t_end)
        except GridTooLarge as exc:
            return failed(str(exc))
        if h2d is None:
            return late
        gx0, gy0, gres, gnx, gny = grid.x0, grid.y0, grid.resolution, grid.nx, grid.ny
        si, sj = grid.cell(scene.start.x, scene.start.y)
        if not math.isfinite(h2d[si, sj]):
            # the inner-radius grid may close a passage only the discretisation narrows: fall back to the
            # grid that over-approximates free space; if even that has no route, no path exists
            h2d, _ = holonomic_heuristic(scene, res, None, t_end)
            if h2d is None:
                return late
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
        since_analytic = math.inf  # the start itself is tried first
        analytic_tries = 0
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
            since_analytic += 1
            if since_analytic >= self._analytic_interval(hv, R):
                since_analytic = 0
                analytic_tries += 1
                tail = self._analytic(Pose(x, y, th), goal, R, v.can_reverse, checker)
                if tail is not None:
                    path = Path(self._chain(nodes, idx) + list(tail.primitives))
                    return solved(path, stats={"expansions": expansions, "nodes": len(nodes),
                                               "analytic_tries": analytic_tries})
            # all successors' samples in one vectorised check
            c, s_ = math.cos(th), math.sin(th)
            world = []
            for smp in local_samples:
                wx = x + c * smp[:, 0] - s_ * smp[:, 1]
                wy = y + s_ * smp[:, 0] + c * smp[:, 1]
                world.append(np.column_stack([wx, wy, th + smp[:, 2]]))
            # the node and all its successors' samples in one vectorised call
            valid = checker.poses_valid(np.vstack([np.array([[x, y, th]])] + world), grow)
            if valid[0]:
                ok = valid[1:].reshape(len(local), n_samples).all(axis=1)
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

    def _analytic_interval(self, h: float, R: float) -> float:
        """Expansions between two analytic expansions (Dolgov et al.: more often near the goal): every node
        within 2 R of the goal by the heuristic, then one more expansion per 2 R, at most `analytic_every`
        (also where the heuristic is infinite: a node the 2-D grid does not connect to the goal)."""
        if not h < 2 * R * self.analytic_every:
            return self.analytic_every
        return max(1, int(h / (2 * R)))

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
