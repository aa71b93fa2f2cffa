"""`hybrid-astar`: Hybrid A* (Dolgov, Thrun, Montemerlo, Diebel 2008), the planner autonomous cars use.

A* over (x, y, heading) cells whose nodes keep continuous states. Each expansion applies motion primitives: arcs at
the minimum radius R (left, right) and a straight piece, forward and (for a car that can reverse) reverse, each
`step` long (or a half or a quarter of it where the full length collides); every successor of a node is swept
exactly by the shared checker in one compiled call (`CollisionChecker.first_free`: the longest free length of each
motion, a shorter one swept only where the longer collides). Costs are length, times
`reverse_penalty` in reverse, plus `switch_penalty` at every change of direction, `steer_penalty` per metre of
turning and `steer_change_penalty` when the steering changes. The heuristic, weighted by `heuristic_weight` (1.5: a
weighted A*, as Hybrid A* implementations use; at 1 the penalties make the search flood), is the maximum of the
obstacle-free Reeds-Shepp (or Dubins) distance, the "non-holonomic without obstacles" heuristic, and the holonomic-
with-obstacles heuristic: 8-connected grid distances from the goal over cells whose centre keeps the vehicle's inner
radius from obstacles, computed once per scene as an array (a vectorised relaxation; the grid coarsened to about
HEURISTIC_CELLS cells, a scene needing more than MAX_COARSENING times coarser cells is refused with a reason; the
deadline is honoured while it is computed). The exact Reeds-Shepp path to the goal is tried on a schedule that
depends on the heuristic, more often near the goal (Dolgov et al.): at every node within 2 R, every k-th node at 2 k
R, at most every `analytic_every`; it is accepted when the shared swept check finds it free, so the goal is reached
exactly.

Every primitive is the shared sweep's verdict (the validator's model, no margin), so the returned path passes the
shared validator as it stands.

Bounded whatever the parameters: the resolution and the motion length are checked against the scene and the vehicle
before any work (a cell or a motion larger than the scene, a motion longer than MAX_MOTION_SAMPLES quarters of the
body's smaller side, which the sweep would cut into that many hulls: a one-line failure, where `xy_resolution=1e6`
ran 117 s past a 10 s limit and `step=1e9` died of a MemoryError); the grid is capped (`starplanner.grid`), its free
cells on large polygons are computed in a child killed at the deadline, and the search holds at most MAX_NODES
nodes.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from starplanner.collision import CollisionChecker
from starplanner.collision.rows import row_primitives
from starplanner.grid import Grid, GridTooLarge, holonomic_heuristic
from starplanner.params import integer, number
from starplanner.path import Path, Primitive
from starplanner.planner import Planner, PlanResult, Termination, failed, solved, timed_out
from starplanner.registry import register
from starplanner.scene import Pose, Scene, wrap_angle
from starplanner.steering import reeds_shepp, shortest_path
from starplanner.steering.steer import rs_word_rows

#: a motion at most this many quarters of the body's smaller side long (the sweep's work grows with it)
MAX_MOTION_SAMPLES = 2000
#: nodes the search may hold (about 500 bytes each with their heap entry, cell key and cost): 1 GB
MAX_NODES = 2_000_000


@dataclass(frozen=True)
class Motion:
    """One motion primitive in the frame of the pose it leaves: direction, curvature, length, where it ends."""

    direction: int
    curvature: float
    length: float
    end: tuple[float, float, float]  # its end pose, from (0, 0, 0)


@dataclass
class _Search:
    """What one search shares: the scene and checker, the discretisation, the motions and the heuristic."""

    scene: Scene
    checker: CollisionChecker
    res: float
    heading_bins: int
    switch: float
    motions: list[Motion]
    h2d: np.ndarray
    grid: Grid
    rs_dist: object
    weight: float

    def __post_init__(self):
        # every motion's row with the pose left blank (filled per expansion), for the one compiled sweep call
        self.rows = np.array([(0.0, 0.0, 0.0, m.length, m.curvature, m.direction) for m in self.motions])
        g, goal = self.grid, self.scene.goal
        self._cells = (g.x0, g.y0, g.resolution, g.nx - 1, g.ny - 1, self.h2d.tolist())  # python floats: same values
        self._goal = (goal.x, goal.y, goal.theta)

    def h(self, x: float, y: float, th: float) -> float:
        """max(obstacle-free Reeds-Shepp distance, 2-D grid distance), weighted (Dolgov et al.)."""
        x0, y0, res, ni, nj, h2d = self._cells
        i = min(ni, max(0, int((x - x0) / res)))
        j = min(nj, max(0, int((y - y0) / res)))
        return self.weight * max(self.rs_dist((x, y, th), self._goal), h2d[i][j])

    def key(self, x: float, y: float, th: float) -> tuple[int, int, int]:
        """The (x, y, heading) cell of a pose."""
        g, bins = self.grid, self.heading_bins
        b = int(round(wrap_angle(th) / (2 * math.pi) * bins)) % bins
        return (int(math.floor((x - g.x0) / self.res)), int(math.floor((y - g.y0) / self.res)), b)


@register("hybrid-astar")
class HybridAStar(Planner):
    """Hybrid A* in the steps of PythonRobotics' implementation: the heuristic (`_heuristic`), the motions
    (`_motions`), a node's successors (`_successors`) with their costs (`_cost`), the analytic expansion
    (`_analytic`), and the search that puts them together (`_search`)."""

    name = "hybrid-astar"
    deterministic = True
    description = "Hybrid A* (Dolgov et al. 2008): lattice of arcs at R, RS + 2-D heuristics, analytic RS expansion"
    default_time_limit = 10.0
    parameters = (
        number("xy_resolution", None, "cell side in metres (none: min(R, width) / 2 times resolution_scale)",
               low=0.0, low_open=True, high=1e4, optional=True),
        number("resolution_scale", 1.0, "the default cell side's factor (a vehicle-relative resolution: 0.5 halves "
                                        "the cells of every vehicle)", low=0.01, high=100.0),
        integer("heading_bins", 72, "heading cells per turn", low=8, high=3600),
        number("step", None, "motion length in metres (none: 1.5 sqrt(2) cells)", low=0.0, low_open=True, high=1e4,
               optional=True),
        number("reverse_penalty", 2.0, "cost factor of driving in reverse", low=1.0, high=100.0),
        number("switch_penalty", None, "cost of a change of direction in metres (none: 2 R)", low=0.0, high=1e6,
               optional=True),
        number("steer_penalty", 0.05, "cost per metre of turning, in turning radii", low=0.0, high=100.0),
        number("steer_change_penalty", 0.1, "cost of a change of steering, in turning radii", low=0.0, high=100.0),
        integer("analytic_every", 10, "most expansions between two analytic Reeds-Shepp expansions", low=1,
                high=1_000_000),
        number("heuristic_weight", 1.5, "weight of the heuristic (weighted A*)", low=1.0, high=100.0),
        integer("max_expansions", 200_000, "most node expansions", low=1, high=100_000_000),
    )

    def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
        v = scene.vehicle
        R = v.turning_radius
        res = self.xy_resolution or self.resolution_scale * min(0.5 * R, 0.5 * min(v.length, v.width))  # R, body
        step = self.step or 1.5 * res * math.sqrt(2)  # long enough to leave the cell
        n_samples = max(2, math.ceil(step / (0.25 * min(v.length, v.width))) + 1)
        if problem := self._scale_problem(scene, res, step, n_samples):
            return failed(problem)
        h2d = self._heuristic(scene, res, stop)
        if isinstance(h2d, PlanResult):
            return h2d
        h2d, grid = h2d
        search = _Search(scene, scene.checker, res, self.heading_bins,
                         self.switch_penalty if self.switch_penalty is not None else 2.0 * R, self._motions(v, step),
                         h2d, grid, reeds_shepp.ompl_distance(R, reverse=v.can_reverse), self.heuristic_weight)
        return self._search(search, stop)

    @staticmethod
    def _scale_problem(scene: Scene, res: float, step: float, n_samples: int) -> str | None:
        """Why the resolution and the motion length cannot work in this scene for this vehicle, in one line (a
        cell or a motion larger than the scene, or a motion of more than MAX_MOTION_SAMPLES quarters of the body,
        each swept at every expansion), or None. The declared ranges are static; these are not."""
        extent = scene.extent
        if res > extent:
            return (f"xy_resolution {res:g} m is larger than the scene ({extent:g} m): one cell would hold it all "
                    "(set it below the scene's extent)")
        if step > extent:
            return f"step {step:g} m is longer than the scene ({extent:g} m): every motion would leave it"
        if n_samples > MAX_MOTION_SAMPLES:
            return (f"step {step:g} m needs {n_samples:,} samples per motion for a body of "
                    f"{min(scene.vehicle.length, scene.vehicle.width):g} m (at most {MAX_MOTION_SAMPLES:,}): "
                    "set a shorter step or a coarser xy_resolution no larger")
        return None

    def _heuristic(self, scene: Scene, res: float, stop: Termination):
        """(2-D distances, grid) at the inner-radius clearance, or on the over-approximated free space where that
        closes a passage only the discretisation narrows; a PlanResult where none can be had."""
        late = timed_out("the time limit passed while the 2-D heuristic was computed", stats={"expansions": 0})
        try:
            h2d, grid = holonomic_heuristic(scene, res, scene.vehicle.inner_radius, stop)
        except GridTooLarge as exc:
            return failed(str(exc))
        if h2d is None:
            return late
        si, sj = grid.cell(scene.start.x, scene.start.y)
        if not math.isfinite(h2d[si, sj]):
            # the inner-radius grid may close a passage only the discretisation narrows: fall back to the
            # grid that over-approximates free space; if even that has no route, no path exists
            try:
                h2d, _ = holonomic_heuristic(scene, res, None, stop)
            except GridTooLarge as exc:
                return failed(str(exc))
            if h2d is None:
                return late
            if not math.isfinite(h2d[si, sj]):
                return failed("the goal is unreachable: no 2-D route from the start even for a point")
        return h2d, grid

    @staticmethod
    def _motions(v, step: float) -> list[Motion]:
        """Arcs at R left and right and a straight piece, forward and (if the car can reverse) reverse, each in
        three lengths; the shorter ones are taken only where the full one collides (tight spots)."""
        R = v.turning_radius
        out = []
        for d in ((1, -1) if v.can_reverse else (1,)):
            for k in (1.0 / R, 0.0, -1.0 / R):
                for L in (step, 0.5 * step, 0.25 * step):
                    out.append(Motion(d, k, L, tuple(float(q) for q in Primitive(Pose(0, 0, 0), L, k, d).pose_at(L))))
        return out

    @staticmethod
    def _successors(s: _Search, x: float, y: float, th: float) -> list[tuple[int, float, float, float]]:
        """The longest free length of each motion from (x, y, th): (index into `s.motions`, end pose). Every
        motion swept exactly, in one compiled call that sweeps a shorter length only where the longer collides."""
        c, s_ = math.cos(th), math.sin(th)
        rows = s.rows.copy()
        rows[:, 0], rows[:, 1], rows[:, 2] = x, y, th
        out = []
        for i in s.checker.first_free(rows, 3).tolist():  # each (direction, curvature) in three lengths
            if i >= 0:
                ex, ey, et = s.motions[i].end
                out.append((i, x + c * ex - s_ * ey, y + s_ * ex + c * ey, th + et))
        return out

    def _cost(self, m: Motion, direction: int, curvature: float, R: float, switch: float) -> float:
        """Length, times `reverse_penalty` in reverse, plus the steering, switching and steering-change penalties
        (`direction`, `curvature`: those of the motion that reached the node, direction 0 at the start)."""
        cost = m.length * (self.reverse_penalty if m.direction < 0 else 1.0)
        cost += self.steer_penalty * m.length * abs(m.curvature) * R
        if direction and m.direction != direction:
            cost += switch
        if direction and m.curvature != curvature:
            cost += self.steer_change_penalty * abs(m.curvature - curvature) * R
        return cost

    def _search(self, s: _Search, stop: Termination) -> PlanResult:
        """A* over (x, y, heading) cells whose nodes keep continuous poses, with the analytic expansion.

        A node is a tuple (x, y, theta, g, parent, motion index (-1 at the start), cell key, heuristic): the key
        and the heuristic are computed once, when the node is made; its primitive only for the path returned
        (`_chain`)."""
        scene, R = s.scene, s.scene.vehicle.turning_radius
        st, motions = scene.start, s.motions
        # each motion's cost after each motion (the last row: after none, at the start), the same sums as _cost's
        cost_after = [[self._cost(m, p.direction, p.curvature, R, s.switch) for m in motions] for p in motions]
        cost_after.append([self._cost(m, 0, 0.0, R, s.switch) for m in motions])
        key, h_of, successors, heappush, inf = s.key, s.h, self._successors, heapq.heappush, math.inf
        key0, h0 = key(st.x, st.y, st.theta), h_of(st.x, st.y, st.theta)
        nodes = [(st.x, st.y, st.theta, 0.0, -1, -1, key0, h0)]
        best_g = {key0: 0.0}
        heap = [(h0, 0, 0)]
        counter, expansions, analytic_tries = 1, 0, 0
        since_analytic = math.inf  # the start itself is tried first
        closed = set()
        reason = "the search space was exhausted: no path"
        while heap:
            if stop():
                return timed_out(f"no path within the time limit ({expansions} expansions)",
                                 stats={"expansions": expansions})
            if expansions >= self.max_expansions:
                reason = f"no path within {self.max_expansions} expansions"
                break
            if len(nodes) > MAX_NODES:
                reason = f"the search holds {len(nodes):,} nodes, past its memory cap of {MAX_NODES:,} (about 1 GB)"
                break
            idx = heapq.heappop(heap)[2]
            x, y, th, g, _, mi, kk, h = nodes[idx]
            if kk in closed:
                continue
            closed.add(kk)
            expansions += 1
            since_analytic += 1
            if since_analytic >= self._analytic_interval(h, R):
                since_analytic = 0
                analytic_tries += 1
                tail = self._analytic(Pose(x, y, th), scene.goal, R, scene.vehicle.can_reverse, s.checker)
                if tail is not None:
                    path = Path(self._chain(nodes, motions, idx) + list(tail.primitives))
                    return solved(path, stats={"expansions": expansions, "nodes": len(nodes),
                                               "analytic_tries": analytic_tries})
            costs = cost_after[mi]
            for i, nx_, ny_, nth in successors(s, x, y, th):
                ng = g + costs[i]
                nk = key(nx_, ny_, nth)
                if nk in closed or ng >= best_g.get(nk, inf):
                    continue
                best_g[nk] = ng
                nh = h_of(nx_, ny_, nth)
                nodes.append((nx_, ny_, nth, ng, idx, i, nk, nh))
                heappush(heap, (ng + nh, counter, len(nodes) - 1))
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
    def _chain(nodes: list[tuple], motions: list[Motion], idx: int) -> list[Primitive]:
        """The primitives from the start to node `idx`, each from its parent's pose."""
        prims = []
        while idx > 0:
            parent, m = nodes[idx][4], motions[nodes[idx][5]]
            px, py, pth = nodes[parent][:3]
            prims.append(Primitive(Pose(px, py, pth), m.length, m.curvature, m.direction))
            idx = parent
        return prims[::-1]

    @staticmethod
    def _analytic(pose: Pose, goal: Pose, R: float, can_reverse: bool, checker: CollisionChecker) -> Path | None:
        """The exact Reeds-Shepp (Dubins, forward only) path to the goal, if the shared sweep finds it free. A
        Reeds-Shepp word is built as rows by the compiled steering kernel (bit for bit `shortest_path`'s) and
        swept as rows; its primitives are made only when it is free."""
        if can_reverse and (built := rs_word_rows([pose], goal, R)) is not None:
            w = built[0][0, :built[1][0]]
            return Path(row_primitives(w)) if checker.rows_free([w])[0] else None
        tail = shortest_path(pose, goal, R, can_reverse)
        return tail if checker.first_collision(tail) is None else None
