"""2-D grids over a world: cells, the cells a search may cross, and shortest distances over them.

What the grid-based planners share (Hybrid A*'s holonomic-with-obstacles heuristic, star-plus's end planner):
a square grid over the scene's bounds whose size is bounded (`Grid.over` coarsens it to about HEURISTIC_CELLS
cells, at most MAX_COARSENING times the asked resolution, and refuses larger scenes with `GridTooLarge`), the
free cells (`free_cells`) and 8-connected shortest distances from the goal (`grid_distances`: Dijkstra's
algorithm compiled in `_grid_kernel`, or, where numba is switched off, a vectorised Bellman-Ford fixpoint, one numpy
sweep at a time; the two give the same array bit for bit).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from starplanner import _jit
from starplanner.bounded import HEAVY_WORK, TIMED_OUT, OutOfMemory, call_within, polygon_work
from starplanner.scene import Scene

HEURISTIC_CELLS = 160_000  # the 2-D heuristic grid is coarsened to about this many cells (about 1.3 MB an array)
MAX_COARSENING = 8  # ... but its cells at most this many times the search's cells: beyond, the scene is refused

_gk = _jit.load("starplanner._grid_kernel")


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


def free_cells(scene: Scene, grid: Grid, clearance: float | None, stop=None, exact: bool = False
               ) -> np.ndarray | None:
    """Cells a search may cross. With a clearance: cells whose centre keeps that distance from obstacles and
    bounds (the obstacles grown once by the clearance, then one vectorised point test; `exact`: the centres'
    exact distances to the obstacles instead, a little slower). With None: every cell but those obstacles cover
    entirely, an over-approximation of the free space, so "unreachable" on it means unreachable for the
    vehicle. None when `stop()` becomes true first.

    The union and the buffer are single GEOS calls no check can interrupt, and on large polygons they take
    seconds to minutes (a buffer of 20,000 random spikes: 17 s and 1.8 GB): where their estimated cost
    (`bounded.polygon_work`) is above `bounded.HEAVY_WORK` and `stop` has a deadline, the whole computation runs
    in a forked child killed at the deadline, with its memory capped (past the cap: GridTooLarge)."""
    deadline = getattr(stop, "deadline", None)
    if deadline is not None and scene.obstacles and polygon_work(scene.obstacles) > HEAVY_WORK:
        try:
            got = call_within(stop, _free_cells, scene, grid, clearance, stop, exact)
        except OutOfMemory as exc:
            raise GridTooLarge(f"the free cells of the 2-D grid: {exc}") from None
        return None if got is TIMED_OUT else got
    return _free_cells(scene, grid, clearance, stop, exact)


def _free_cells(scene: Scene, grid: Grid, clearance: float | None, stop, exact: bool) -> np.ndarray | None:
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
                if stop is not None and stop():
                    return None
                idx = inside[k:k + 20_000]
                x, y = gx.ravel()[idx], gy.ravel()[idx]
                flat[idx] = ~shapely.covered_by(shapely.box(x - h, y - h, x + h, y + h), union)
        return free
    free = (gx - xmin >= clearance) & (xmax - gx >= clearance) & (gy - ymin >= clearance) & (ymax - gy >= clearance)
    if scene.obstacles and exact:
        union = shapely.union_all(list(scene.obstacles))
        free &= (shapely.distance(shapely.points(gx.ravel(), gy.ravel()), union) >= clearance).reshape(free.shape)
    elif scene.obstacles:
        grown = shapely.union_all(list(scene.obstacles)).buffer(max(clearance, 1e-12), quad_segs=4)
        shapely.prepare(grown)
        free &= ~shapely.intersects_xy(grown, gx, gy)
    return free


def grid_distances(free: np.ndarray, goal: tuple[int, int] | None, resolution: float, stop=None,
                   sources: np.ndarray | None = None) -> np.ndarray | None:
    """8-connected shortest distances (metres) from the goal cell (or from every cell of the mask `sources`) over
    free cells; inf where unreachable.

    Dijkstra's algorithm, compiled (`_grid_kernel`; at most a few milliseconds on the largest grid `Grid.over`
    makes), or where numba is off the fixpoint of Bellman-Ford relaxation, each sweep vectorised over the whole
    grid (the number of sweeps is at most the longest shortest path in cells): the same array bit for bit (the
    kernel's docstring says why). None once `stop()` is true.

    >>> free = np.ones((3, 2), bool)
    >>> free[1, 0] = False
    >>> grid_distances(free, (0, 0), 1.0).round(3).tolist()
    [[0.0, 1.0], [inf, 1.414], [2.828, 2.414]]
    """
    nx, ny = free.shape
    dist = np.full((nx + 2, ny + 2), np.inf)  # padded: the border is never free
    ok = np.zeros((nx + 2, ny + 2), bool)
    ok[1:-1, 1:-1] = free
    if sources is None:
        ok[goal[0] + 1, goal[1] + 1] = True
        dist[goal[0] + 1, goal[1] + 1] = 0.0
    else:
        ok[1:-1, 1:-1] |= sources
        dist[1:-1, 1:-1][sources] = 0.0
    moves = [(di, dj, resolution * math.hypot(di, dj)) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj]
    if _gk is not None:
        if stop is not None and stop():
            return None
        # over the padded arrays, as the relaxation: a goal cell in the padding (one just off the grid) is a source
        _gk.dijkstra(ok, dist, np.array([m[0] for m in moves], np.int64), np.array([m[1] for m in moves], np.int64),
                     np.array([m[2] for m in moves]))
        return dist[1:-1, 1:-1].copy()
    return _relaxed(dist, ok, moves, stop)


def _relaxed(dist: np.ndarray, ok: np.ndarray, moves, stop) -> np.ndarray | None:
    """The Bellman-Ford fixpoint over the padded arrays, one vectorised sweep at a time (the plain path)."""
    nx, ny = dist.shape[0] - 2, dist.shape[1] - 2
    inner = dist[1:-1, 1:-1]
    while True:
        if stop is not None and stop():
            return None
        best = inner.copy()
        for di, dj, c in moves:
            np.minimum(best, dist[1 + di:nx + 1 + di, 1 + dj:ny + 1 + dj] + c, out=best)
        best[~ok[1:-1, 1:-1]] = np.inf
        if np.array_equal(best, inner):
            return inner.copy()
        inner[...] = best


def clearance_field(scene: Scene, grid: Grid) -> np.ndarray:
    """(nx, ny): each cell centre's distance to the nearest obstacle or side of the bounds (0 inside an obstacle).

    >>> import shapely
    >>> from starplanner import Pose, Scene, Vehicle
    >>> s = Scene.build("x", (0, 0, 4, 2), [shapely.box(2, 0, 4, 2)], Vehicle(0.4, 0.2, 1.0), Pose(0.5, 1, 0),
    ...                 Pose(1.5, 1, 0))
    >>> clearance_field(s, Grid(0.0, 0.0, 1.0, 4, 2)).round(2).tolist()
    [[0.5, 0.5], [0.5, 0.5], [0.0, 0.0], [0.0, 0.0]]
    """
    gx, gy = grid.centres()
    xmin, ymin, xmax, ymax = scene.bounds
    out = np.maximum(np.minimum.reduce([gx - xmin, xmax - gx, gy - ymin, ymax - gy]), 0.0)
    if scene.obstacles:
        union = shapely.union_all(list(scene.obstacles))
        out = np.minimum(out, shapely.distance(shapely.points(gx.ravel(), gy.ravel()), union).reshape(out.shape))
    return out


def holonomic_heuristic(scene: Scene, resolution: float, clearance: float | None,
                        stop=None) -> tuple[np.ndarray | None, Grid]:
    """The holonomic-with-obstacles heuristic of Dolgov et al.: grid distances from the goal (metres; inf where
    blocked or unreachable), computed once per scene as an array. None when `stop()` becomes true first."""
    grid = Grid.over(scene, resolution)
    free = free_cells(scene, grid, clearance, stop)
    if free is None:
        return None, grid
    return grid_distances(free, grid.cell(scene.goal.x, scene.goal.y), grid.resolution, stop), grid
