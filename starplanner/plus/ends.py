"""The end planner: a bounded search rooted at an end pose, over exact strokes swept by the shared checker.

Where the start or the goal lies in a bay, a parallel slot, a dead end, or touches an obstacle, no exact
connection from a guide's poses reaches it: the body must shuffle out (or in) with cusps first. One search does
that for both ends, and the same search, rooted at the start and aimed at the goal, is star-plus's last resort.

Strokes. From a pose the search drives each motion of `motion_set`: arcs of curvature +-1/R and, for the exits,
gentler arcs 4, 16 and 64 times wider (next to a curb every arc at R dips a curb-side corner of a centred body by
hypot(L/2, R + W/2) - R - W/2 toward it, 9.3 cm for the 1 x 0.6 m car: close to a curb only the gentle arcs
move), and a straight piece, forward and in reverse where the car can reverse. Each is driven as far as the shared
sweep lets it, up to one stroke (`lattice_spacing`; `strokes.py`): one compiled call gives, for all of a pose's
motions, where the body first touches, and the stroke stops a few sweep tolerances short of it. So a shuffle
between a curb and two blocks goes as far as the slot allows at every stroke, and the first strokes from the root,
straight forward and back, are the poses along the end's free axis. The exit search takes a pose's strokes with
their ends' cells, heuristic and clearances in two compiled calls (`strokes.ExitExpander`), the numbers of the
Python path (`strokes.Expander`, which the search to the goal and numba-off runs use).

Two goals (`end_exits`, `end_search`):
- *exits*: a pose is an exit once its footprint clears every obstacle and side by `open_clearance` body widths, or
  it leaves the `window` (a few R about the root); exits are not expanded. The heuristic is the tracking point's
  8-connected grid distance, over the window's cells that keep the body's inner radius from obstacles, to the
  nearest cell where any pose is open (its clearance at least the exit clearance plus the body's reach) or to the
  window's edge, weighted by `EXIT_WEIGHT`: it points the search out of the tight spot. Cells a twentieth of the
  smaller side and a degree of heading tell shuffles apart.
- *search*: from the start to the goal. Every few expansions, and at every pose within 3 R of the goal, the exact
  Reeds-Shepp (Dubins) word to the goal is swept and taken when free. The heuristic is the larger of the
  obstacle-free distance and 8-connected grid distances from the goal over cells that keep the body's inner
  radius from obstacles (`starplanner.grid`), weighted by 2 (a guide found fast; the shortening takes the
  detours out); cells of the lattice (`lattice_spacing`) and 5 degrees.

Cost is length + `cusp_cost` per change of direction, the ranking of the rest of star-plus. Budgets are counts
(expansions, exits kept); the only clock is `stop`.

Completeness: resolution-complete in the strokes. Every stroke is exact and checked by the shared sweep, so every
exit and every path comes with a free path; if a sequence of strokes (each at least `MIN_STROKE_FRACTION` of the
smaller side, poses told apart at the cells above) reaches an exit (the goal) within the budget, the search finds
the cheapest such one to within that resolution (for the weighted search: one at most twice as costly). It does
not decide that none exists: a budget that runs out says only that none was found.

From the goal it searches backwards in time: a stroke driven from a pose p is the path from its end to p driven
the other way (`Primitive.reversed`), so every exit has a known free path *to* the goal; a car that cannot reverse
then uses only the strokes that, traced back, drive forward. From the start it searches forwards.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from starplanner import _jit
from starplanner.collision import CollisionChecker
from starplanner.geometry import Pose
from starplanner.grid import Grid, GridTooLarge, clearance_field, free_cells, grid_distances
from starplanner.path import Path, Primitive
from starplanner.planner import NEVER, Termination
from starplanner.plus.strokes import MIN_STROKE_FRACTION, SEARCH_SCALES, ExitExpander, Expander, cells, motion_set

SEARCH_WEIGHT = 2.0
EXIT_WEIGHT = 4.0  # greedy: an exit found fast (the DAG then joins it to the guide by the cheapest words)
ANALYTIC_EVERY = 8
HEADING_BINS = 360  # the exit search's heading cells: a degree
_sk = _jit.load("starplanner.plus._strokes_kernel")


@dataclass(frozen=True)
class EndBudget:
    """How far one search for exits may go: `expansions`, the `window` (in R about the root), an exit's clearance
    (`open_clearance`, in body widths), how many exits to return (`keep`), and `patience`: once it has an exit,
    the search stops after this many expansions without a new one (apart from the earlier ones). Exits crowd
    where the way out is one corridor (a rack's slot, a parallel slot's far side): there the `keep` spread exits
    never come and, without patience, the search ran its whole budget and found no more (1000 was set on the `hard-*`
    suites and the older suites: every path there the same as with the whole budget, 750 changed one)."""

    expansions: int = 3000
    window: float = 3.0
    open_clearance: float = 0.5
    keep: int = 8
    patience: int = 1000

    @classmethod
    def of(cls, settings) -> EndBudget:
        """The budget star-plus's settings (`PlusSettings`) give one exit search."""
        return cls(settings.end_expansions, settings.end_window, settings.open_clearance,
                   patience=settings.end_patience)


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
    found: int = 0
    why_stopped: str = ""


def lattice_spacing(vehicle) -> tuple[float, float]:
    """(cell, stroke): the lattice's cell, min(R / 2, half the smaller side), and the longest stroke, one and a half
    cell diagonals (what a Hybrid A*-style lattice drives per expansion)."""
    res = min(0.5 * vehicle.turning_radius, 0.5 * min(vehicle.length, vehicle.width))
    return res, 1.5 * res * math.sqrt(2.0)


def _best_first(root: Pose, to_root: bool, cusp_cost: float, expand, terminal: Callable, expansions: int,
                stop: Termination) -> tuple[list, EndStats]:
    """The search engine both goals share: best first on g + h over cells. `expand` is a `strokes.Expander` (or
    `strokes.ExitExpander`): `expand.root(pose)` gives the root's (cell, h, aux), `expand(pose, stats)` a pose's strokes
    as (candidates, score): candidates (cell, end x, y, theta, length, curvature, direction), `score(indices)`
    (estimates, aux) for the ones kept; `terminal(idx, nodes)` says whether a popped node ends its branch and
    whether the search is done (True, True). Returns the nodes (pose, cost, parent, stroke from the parent as
    (length, curvature, direction), direction driven in real time, aux, cell) and the counts."""
    stats = EndStats()
    k0, h0, aux0 = expand.root(root)
    nodes: list[tuple] = [(root, 0.0, -1, None, 0, aux0, k0)]
    heap = [(h0, 0.0, 0)]
    best, closed = {k0: 0.0}, set()
    while heap:
        if stop():
            stats.why_stopped = "time limit"
            return nodes, stats
        if stats.expansions >= expansions:
            stats.why_stopped = "expansions"
            return nodes, stats
        _, g, idx = heapq.heappop(heap)
        pose, d0, k = nodes[idx][0], nodes[idx][4], nodes[idx][6]
        if k in closed:
            continue
        closed.add(k)
        stats.expansions += 1
        ends, done = terminal(idx, nodes)
        if done:
            stats.why_stopped = "found"
            return nodes, stats
        if ends:
            continue
        cands, score = expand(pose, stats)
        fresh = []
        for i, c in enumerate(cands):
            drive = -c[6] if to_root else c[6]
            ng = g + c[4] + (cusp_cost if d0 and drive != d0 else 0.0)
            ck = c[0]
            if ck in closed or ng >= best.get(ck, math.inf):
                continue
            best[ck] = ng
            fresh.append((i, ng, drive))
        if fresh:
            hs, aux = score([f[0] for f in fresh])
            for (i, ng, drive), hv, a in zip(fresh, hs, aux, strict=True):
                ck, x, y, th, length, curvature, direction = cands[i]
                nodes.append((Pose(x, y, th), ng, idx, (length, curvature, direction), drive, a, ck))
                heapq.heappush(heap, (ng + hv, ng, len(nodes) - 1))
    stats.why_stopped = "exhausted"
    return nodes, stats


def end_exits(checker: CollisionChecker, root: Pose, to_root: bool, cusp_cost: float, budget: EndBudget | None = None,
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
    budget = budget or EndBudget()
    open_clear, window = budget.open_clearance * v.width, budget.window * R

    to_open, opened = _open_distances(checker, root, open_clear, window)

    def h(poses):
        clear = checker.clearances(np.array([[p.x, p.y, p.theta] for p in poses]))
        return [EXIT_WEIGHT * to_open(p.x, p.y) for p in poses], [float(c) for c in clear]

    found: list[int] = []
    apart: list[Pose] = []  # exits, in the order found, none within R / 4 and 30 degrees of an earlier one
    popped = [0, 0]  # expansions so far, and at the last exit apart from the earlier ones

    def terminal(idx, nodes):
        popped[0] += 1
        pose, clear = nodes[idx][0], nodes[idx][5]
        if idx > 0 and (pose.distance(root) > window or clear >= open_clear):
            found.append(idx)
            if _apart(pose, apart, R):
                apart.append(pose)
                popped[1] = popped[0]
            return True, len(apart) >= budget.keep or popped[0] - popped[1] >= budget.patience
        return False, bool(apart) and popped[0] - popped[1] >= budget.patience

    q, motions, stroke = MIN_STROKE_FRACTION * min(v.length, v.width), motion_set(v, to_root), lattice_spacing(v)[1]
    if _sk is not None and checker.core is not None and \
            max(abs(root.x), abs(root.y)) + window + 2 * stroke < 0.5 * _sk.CELL_OFFSET * q:
        expand = ExitExpander(checker, motions, stroke, (q, HEADING_BINS), h, EXIT_WEIGHT, opened)
    else:  # (numba off, or a scene so far from its origin that the packed cells could collide)
        expand = Expander(checker, motions, stroke, cells(q, HEADING_BINS), h)
    nodes, stats = _best_first(root, to_root, cusp_cost, expand, terminal, budget.expansions, stop)
    if stats.why_stopped == "found" and len(apart) < budget.keep:
        stats.why_stopped = "patience"
    kept = _spread(nodes, found, R, budget.keep)
    stats.found = len(kept)
    return [Exit(nodes[i][0], _path(nodes, i, to_root), nodes[i][1]) for i in kept], stats


def end_search(scene, checker: CollisionChecker, steer, cusp_cost: float, expansions: int,
               stop: Termination = NEVER) -> tuple[Path | None, EndStats]:
    """A path from the scene's start to its goal by the end planner's strokes (module docstring: *search*), or
    None; the counts say why it stopped."""
    v = scene.vehicle
    res, stroke = lattice_spacing(v)
    goal = scene.goal
    try:
        dist = _distance_grid(scene, res, v.inner_radius, stop)
    except GridTooLarge as exc:
        return None, EndStats(why_stopped=f"the end planner's grid: {exc}")
    if dist is None:
        return None, EndStats(why_stopped="time limit (the distance grid)")

    def h(poses):
        out = []
        for p in poses:
            g2 = dist(p.x, p.y)
            out.append(SEARCH_WEIGHT * max(steer.length(p, goal), g2 if math.isfinite(g2) else 0.0))
        return out, [None] * len(poses)

    tail: list[Path] = []

    def terminal(idx, nodes):
        pose = nodes[idx][0]
        if idx % ANALYTIC_EVERY == 0 or steer.length(pose, goal) < 3 * v.turning_radius:
            word = steer.path(pose, goal)
            if checker.path_free(word):
                tail.append(Path(list(_path(nodes, idx, False)) + list(word.primitives)))
                return True, True
        return False, False

    expand = Expander(checker, motion_set(v, False, SEARCH_SCALES), stroke,
                       cells(res, 72, (scene.bounds[0], scene.bounds[1])), h)
    _, stats = _best_first(scene.start, False, cusp_cost, expand, terminal, expansions, stop)
    if not tail:
        return None, stats
    prims = [p for p in tail[0].primitives if p.length > 0]
    return Path(prims or tail[0].primitives[:1]), stats


def _open_distances(checker: CollisionChecker, root: Pose, open_clear: float, window: float):
    """The exits' heuristic (module docstring): a lookup at(x, y) of grid distances over the window about `root`
    to the nearest cell where every pose is open, or to the window's edge (0 where none is reachable); and
    (the grid, its distances), for the compiled lookup."""
    v, world = checker.vehicle, checker.world
    res = 0.5 * lattice_spacing(v)[0]
    xmin, ymin, xmax, ymax = world.bounds
    x0, y0 = max(xmin, root.x - window), max(ymin, root.y - window)
    nx = max(1, math.ceil((min(xmax, root.x + window) - x0) / res))
    ny = max(1, math.ceil((min(ymax, root.y + window) - y0) / res))
    grid = Grid(x0, y0, res, nx, ny)
    clear = clearance_field(world, grid)
    free = clear >= v.inner_radius - 0.75 * res  # (within a cell's reach of where the tracking point may be)
    sources = free & (clear >= open_clear + v.circumradius)
    sources[[0, -1], :] |= free[[0, -1], :]
    sources[:, [0, -1]] |= free[:, [0, -1]]
    dist = grid_distances(free, None, res, sources=sources)

    def at(x: float, y: float) -> float:
        d = float(dist[grid.cell(x, y)])
        return d if math.isfinite(d) else 0.0

    return at, (grid, dist)


def _distance_grid(scene, res: float, clearance: float, stop: Termination):
    """8-connected distances from the goal over the grid cells whose centre keeps `clearance` from every obstacle
    and side, and a lookup `at(x, y)` (inf where blocked or unreachable); None when `stop` comes first."""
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


def _path(nodes, i: int, to_root: bool) -> tuple[Primitive, ...]:
    """The primitives from the root to node i (a start search), or from node i to the root driven forwards in
    time (a goal search: each stroke reversed, in the opposite order)."""
    prims = []
    while i > 0:
        parent = nodes[i][2]
        length, curvature, direction = nodes[i][3]
        prims.append(Primitive(nodes[parent][0], length, curvature, direction))
        i = parent
    prims.reverse()
    if not to_root:
        return tuple(prims)
    return tuple(p.reversed() for p in reversed(prims))


def _apart(p: Pose, others, R: float) -> bool:
    """Whether `p` is at least R / 4 or 30 degrees from every pose of `others`."""
    return all(p.distance(q) > 0.25 * R or p.heading_error(q) > math.pi / 6 for q in others)


def _spread(nodes, found: list[int], R: float, keep: int) -> list[int]:
    """The exits to keep, cheapest first: none within R / 4 and 30 degrees of a cheaper kept one."""
    out: list[int] = []
    for i in sorted(found, key=lambda i: (nodes[i][1], i)):
        if _apart(nodes[i][0], [nodes[j][0] for j in out], R):
            out.append(i)
            if len(out) == keep:
                break
    return out
