"""The collision checker of one world: footprints at poses, sweeps along paths, the broad phase and clearances.

It is the one collision model every planner and the validator share. A pose is valid when the footprint lies
inside the workspace bounds and does not overlap any obstacle's interior (touching is allowed; a margin of
`contact_tolerance`, a fraction of the vehicle, absorbs floating-point noise at exact contacts).
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.strtree import STRtree

from starplanner.collision.broad_phase import BroadPhase
from starplanner.collision.footprint import footprint_corners
from starplanner.collision.occupancy import OccupancyGrid
from starplanner.collision.sweep import SweepChecks
from starplanner.geometry import Pose
from starplanner.precision import contact_tolerance, vehicle_size

GRID_CELL = 0.125  # occupancy-grid cell side, in car lengths (a 30 m scene of the study: 60,000 cells, ~10 ms)


class CollisionChecker(SweepChecks, BroadPhase):
    """Vectorised footprint checks against one world's obstacles and bounds."""

    @classmethod
    def of(cls, world) -> CollisionChecker:
        """The checker of a `World` (or of a `Scene`'s world), built once and shared."""
        return world.checker

    def __init__(self, world, sweep_tolerance: float | None = None, *, grid: bool = True):
        """`world`: anything with `bounds`, `obstacles` and `vehicle` (a World or a Scene); its extent is never read.
        `grid=False`: a checker that never builds the occupancy grid, so every hull meets the exact test (the
        validator's, `World.validator_checker`: nothing a planner's checker holds can approve a path)."""
        self.world = world
        self.vehicle = world.vehicle
        size = vehicle_size(world.vehicle)
        # Relative to the vehicle only, never to the scene (a large scene must not shrink the car); frame.py
        # refuses worlds whose extent float64 cannot resolve to this precision.
        self.contact_tolerance = contact_tolerance(world.vehicle)
        self.sweep_tolerance = sweep_tolerance if sweep_tolerance is not None else 1e-3 * size
        self.obstacles = list(world.obstacles)
        self.tree = STRtree(self.obstacles) if self.obstacles else None
        for o in self.obstacles:
            shapely.prepare(o)
        self._grid: OccupancyGrid | None = None
        self.grid_allowed = bool(grid)

    @property
    def grid(self) -> OccupancyGrid:
        """The world's occupancy grid (`starplanner.collision.occupancy`), built on first use: cells GRID_CELL of the
        car's length, margin the sweep tolerance. Once built, sweeps skip the hulls it proves free and the
        broad phase reads it before querying shapely; neither changes a verdict. `MotionCheck` asks for it
        after its first GRID_AFTER motions (about 10 ms for a 30 m scene, inside the planner's own time); a
        single validation does not."""
        if self._grid is None:
            if not self.grid_allowed:
                raise RuntimeError("this checker never builds an occupancy grid (the validator's: every hull of its "
                                   "sweeps meets the exact test)")
            grid = OccupancyGrid.build(self.world.bounds, self.obstacles, GRID_CELL * self.vehicle.length,
                                       self.sweep_tolerance)
            codes = self._broad_codes(grid)
            self._cell_codes = codes.tolist()  # the plain loop reads single cells: a list is faster there
            self._grid_args = (np.array([grid.x0, grid.y0, 1.0 / grid.cell, grid.nx, grid.ny]), codes,
                               np.array(self.world.bounds, dtype=float))  # the compiled loop's arguments
            self._grid = grid
        return self._grid

    def _maybe_hit(self, corners: np.ndarray) -> np.ndarray:
        """Indices of the hulls (N, 8, 2) that may overlap an obstacle: all of them, or with the grid built,
        those whose bounding box it cannot prove free (the others overlap nothing)."""
        if self._grid is None:
            return np.arange(len(corners))
        lo, hi = corners.min(axis=1), corners.max(axis=1)
        return np.flatnonzero(~self._grid.boxes_clear(np.concatenate([lo, hi], axis=1)))

    # -- poses ----------------------------------------------------------------------------------------

    def _outside_bounds(self, corners: np.ndarray) -> np.ndarray:
        xmin, ymin, xmax, ymax = self.world.bounds
        tol = self.contact_tolerance
        x, y = corners[..., 0], corners[..., 1]
        return ((x < xmin - tol) | (x > xmax + tol) | (y < ymin - tol) | (y > ymax + tol)).any(axis=-1)

    def _hits(self, geoms: np.ndarray) -> np.ndarray:
        """Index of the first obstacle each geometry overlaps, or -1."""
        hit = np.full(len(geoms), -1, dtype=np.int64)
        if self.tree is None or len(geoms) == 0:
            return hit
        pairs = self.tree.query(geoms, predicate="intersects")
        if pairs.shape[1]:
            # lowest obstacle index per geometry, so messages are stable
            order = np.lexsort((pairs[1], pairs[0]))
            g, o = pairs[0][order], pairs[1][order]
            first = np.unique(g, return_index=True)[1]
            hit[g[first]] = o[first]
        return hit

    def poses_valid(self, poses: np.ndarray, grow: float = 0.0) -> np.ndarray:
        """Boolean validity of each pose (N, >=3); `grow` pushes each side of the footprint out (a margin)."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        corners = footprint_corners(self.vehicle, poses, grow - self.contact_tolerance)
        ok = ~self._outside_bounds(corners)
        idx = np.flatnonzero(ok)
        if len(idx):
            ok[idx] = self._hits(shapely.polygons(corners[idx])) < 0
        return ok

    def pose_valid(self, pose: Pose, grow: float = 0.0) -> bool:
        return bool(self.poses_valid(np.array([[pose.x, pose.y, pose.theta]]), grow)[0])

    def pose_problem(self, pose: Pose) -> str | None:
        """Why a pose is invalid, in words, or None."""
        p = np.array([[pose.x, pose.y, pose.theta]])
        corners = footprint_corners(self.vehicle, p, -self.contact_tolerance)
        if self._outside_bounds(corners)[0]:
            return "footprint leaves the bounds"
        hit = self._hits(shapely.polygons(corners))[0]
        if hit >= 0:
            return f"footprint collides with obstacle {hit}"
        return None

    # -- clearance ------------------------------------------------------------------------------------

    def clearances(self, poses: np.ndarray) -> np.ndarray:
        """Distance from each footprint to the nearest obstacle or bounds side (0 when touching/overlapping)."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        corners = footprint_corners(self.vehicle, poses)
        xmin, ymin, xmax, ymax = self.world.bounds
        x, y = corners[..., 0], corners[..., 1]
        to_bounds = np.minimum.reduce([x.min(1) - xmin, xmax - x.max(1), y.min(1) - ymin, ymax - y.max(1)])
        if self.tree is None:
            return np.maximum(to_bounds, 0.0)
        polys = shapely.polygons(corners)
        _, dist = self.tree.query_nearest(polys, return_distance=True, all_matches=False)
        return np.maximum(np.minimum(to_bounds, dist), 0.0)
