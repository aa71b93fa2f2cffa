"""The collision checker of one world: footprints at poses, sweeps along paths, the broad phase and clearances.

It is the one collision model every planner and the validator share. A pose is valid when the footprint lies
inside the workspace bounds and does not overlap any obstacle's interior (touching is allowed; a margin of
`contact_tolerance`, a fraction of the vehicle, absorbs floating-point noise at exact contacts).

Two implementations answer, with the same verdicts (outside a band of the contact tolerance, where the compiled
one may only say "collision" more often):
- `CollisionChecker`, the compiled narrow phase (`compiled.CompiledChecks` on `prepared.PreparedWorld`), what
  every planner and the validator use;
- `ReferenceChecker`, shapely's STRtree with the footprints and hulls as polygons (`sweep.SweepChecks`,
  `broad_phase.BroadPhase`): the reference the tests compare against, and what a `CollisionChecker` answers with
  where the compiled core is not there (`STARPLANNER_NO_JIT=1`, `exact="shapely"`, or a world its grid refuses).
Each checker prepares its own world and shares nothing with another, so the validator's checker
(`World.validator_checker`) trusts nothing a planner's checker holds.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.strtree import STRtree

from starplanner import _jit
from starplanner.collision.broad_phase import BroadPhase
from starplanner.collision.compiled import CompiledChecks
from starplanner.collision.footprint import footprint_corners
from starplanner.collision.sweep import SweepChecks
from starplanner.geometry import Pose
from starplanner.precision import contact_tolerance, vehicle_size

EXACT = ("compiled", "shapely")


class ReferenceChecker(SweepChecks, BroadPhase):
    """Vectorised footprint checks against one world's obstacles and bounds, with shapely (the reference)."""

    def __init__(self, world, sweep_tolerance: float | None = None, *, grid: bool = True):
        """`world`: anything with `bounds`, `obstacles` and `vehicle` (a World or a Scene); its extent is never read.
        `grid` is accepted for the callers that still name it (the validator's checker, `grid=False`): every
        checker prepares its own world, and none has a grid another could change."""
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
        self.grid_allowed = bool(grid)
        self._obstacle_distance = None

    @property
    def obstacle_distance(self):
        """Threshold distance queries to this world's obstacles (`distance.ObstacleDistance`), prepared on first
        use and kept."""
        if self._obstacle_distance is None:
            from starplanner.collision.distance import ObstacleDistance

            self._obstacle_distance = ObstacleDistance(self.obstacles)
        return self._obstacle_distance

    @classmethod
    def of(cls, world) -> CollisionChecker:
        """The checker of a `World` (or of a `Scene`'s world), built once and shared."""
        return world.checker

    # -- poses ----------------------------------------------------------------------------------------

    def _outside_bounds(self, corners: np.ndarray) -> np.ndarray:
        """Whether a corner lies beyond a side of the bounds. The corners are those of the footprint already shrunk
        by the contact tolerance: the one margin at bounds as at obstacles (a body touching a wall is inside)."""
        xmin, ymin, xmax, ymax = self.world.bounds
        x, y = corners[..., 0], corners[..., 1]
        return ((x < xmin) | (x > xmax) | (y < ymin) | (y > ymax)).any(axis=-1)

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

    def pose_codes(self, poses: np.ndarray, grow=0.0, any_hit: bool = False) -> np.ndarray:
        """Per pose (N, >=3): -1 valid, -2 leaves the bounds, else the lowest index of an obstacle it overlaps;
        the footprint grown by `grow` (`any_hit` is the compiled checks': the reference always gives the lowest)."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        corners = footprint_corners(self.vehicle, poses, np.asarray(grow, dtype=float) - self.contact_tolerance)
        out = self._outside_bounds(corners)
        code = np.where(out, -2, -1).astype(np.int64)
        idx = np.flatnonzero(~out)
        if len(idx):
            code[idx] = self._hits(shapely.polygons(corners[idx]))
        return code

    def poses_valid(self, poses: np.ndarray, grow=0.0) -> np.ndarray:
        """Boolean validity of each pose (N, >=3); `grow` pushes each side of the footprint out (a margin)."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        corners = footprint_corners(self.vehicle, poses, np.asarray(grow, dtype=float) - self.contact_tolerance)
        ok = ~self._outside_bounds(corners)
        idx = np.flatnonzero(ok)
        if len(idx):
            ok[idx] = self._hits(shapely.polygons(corners[idx])) < 0
        return ok

    def pose_valid(self, pose: Pose, grow: float = 0.0) -> bool:
        return bool(self.poses_valid(np.array([[pose.x, pose.y, pose.theta]]), grow)[0])

    def pose_problem(self, pose: Pose) -> str | None:
        """Why a pose is invalid, in words, or None."""
        code = int(self.pose_codes(np.array([[pose.x, pose.y, pose.theta]]))[0])
        if code == -2:
            return "footprint leaves the bounds"
        return None if code == -1 else f"footprint collides with obstacle {code}"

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


class CollisionChecker(CompiledChecks, ReferenceChecker):
    """The shared collision checker: the compiled narrow phase, with the shapely reference behind it."""

    def __init__(self, world, sweep_tolerance: float | None = None, *, grid: bool = True, exact: str = "compiled"):
        """As `ReferenceChecker`; `exact="shapely"` answers with the reference throughout (as STARPLANNER_NO_JIT=1
        does). The prepared world is built on the first compiled check (`prepare` builds it at once)."""
        if exact not in EXACT:
            raise ValueError(f"exact must be one of {EXACT}, got {exact!r}")
        super().__init__(world, sweep_tolerance, grid=grid)
        self.exact = exact
        self._core = None
        self._core_wanted = exact == "compiled" and _jit.enabled()
        self.core_problem: str | None = None
