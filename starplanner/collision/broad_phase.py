"""The broad phase: verdicts on a path's sweep that never contradict it, read from the occupancy grid where it
is built (`occupancy.py`), in one compiled call (`_sweep_kernel`).

`BroadPhase` is the part of `CollisionChecker` that does this (a mixin: the checker's state is its own).
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from starplanner import _jit
from starplanner.collision.occupancy import OccupancyGrid
from starplanner.collision.sweep import MAX_SWEEP_HULLS, SweepTooLarge, curve_points
from starplanner.path import Path


class BroadPhase:
    """`CollisionChecker`'s broad phase (see the module's docstring)."""

    def _broad_codes(self, grid: OccupancyGrid) -> np.ndarray:
        """Per cell (flat int8, row by row), what a curve sample rounded into it tells `broad_phase`: 1 the
        sample is farther than the reach from every obstacle and every side of the bounds, 2 it certainly lies
        in an obstacle or beyond a side by more than the contact tolerance (only where the broad phase may
        reject at all), 0 nothing. Each holds for every point within the margin of
        the cell, so the rounding of a coordinate to its cell cannot mislead it."""
        v, m, ctol = self.vehicle, grid.margin, self.contact_tolerance
        reach = self._broad_reach()
        xmin, ymin, xmax, ymax = self.world.bounds
        j, i = np.mgrid[0:grid.ny, 0:grid.nx]
        cx0, cy0 = grid.x0 + i * grid.cell - m, grid.y0 + j * grid.cell - m  # the cell grown by the margin
        cx1, cy1 = cx0 + grid.cell + 2 * m, cy0 + grid.cell + 2 * m
        far = grid.far_cells(reach) & (cx0 - xmin > reach) & (xmax - cx1 > reach) & (cy0 - ymin > reach) & (
            ymax - cy1 > reach)
        code = far.astype(np.int8)
        if self.sweep_tolerance + ctol < v.inner_radius:  # broad_phase's `can_reject`
            beyond = (cx1 < xmin - ctol) | (cx0 > xmax + ctol) | (cy1 < ymin - ctol) | (cy0 > ymax + ctol)
            code[grid.inside | beyond] = 2
        return code.ravel()

    def surely_free(self, path: Path) -> bool:
        """True only when the sweep of `path` is certainly free (`broad_phase` says so)."""
        return self.broad_phase(path) is True

    def _broad_reach(self) -> float:
        """How far every curve sample must be from obstacles and bounds for `broad_phase` to accept."""
        v, tol = self.vehicle, self.sweep_tolerance
        return math.hypot(max(v.front, v.rear) + tol, 0.5 * v.width + tol) + tol + 0.125 * v.length + \
            self.contact_tolerance

    def _grid_broad_phase(self, pts, can_reject: bool) -> bool | None:
        """`broad_phase`'s two tests read from the grid's cell codes (`_broad_codes`, one-sided)."""
        g, code = self._grid, self._cell_codes
        gx0, gy0, inv, nx, ny = g.x0, g.y0, 1.0 / g.cell, g.nx, g.ny
        all_far = True
        for x, y in pts:
            fi, fj = (x - gx0) * inv, (y - gy0) * inv
            if 0.0 <= fi < nx and 0.0 <= fj < ny:
                c = code[int(fj) * nx + int(fi)]
                if c == 2:
                    return False
                all_far = all_far and c == 1
            else:  # beyond the grid, which extends past the bounds by more than a cell
                xmin, ymin, xmax, ymax = self.world.bounds
                ctol = self.contact_tolerance
                if can_reject and (x < xmin - ctol or x > xmax + ctol or y < ymin - ctol or y > ymax + ctol):
                    return False
                all_far = False
        return True if all_far else None

    def broad_phase(self, path: Path) -> bool | None:
        """A broad phase that never changes a verdict: True when the sweep of `path` is certainly free, False
        when it certainly collides, None when only the exact sweep (`collides`, `first_collision`) can tell.

        Free: every hull the sweep builds is the hull of two footprints, each grown by at most
        `sweep_tolerance` (the sagitta bound of `_sweep_samples`; lines are not grown), at consecutive samples
        of the tracking point's curve. A grown footprint lies within rho = hypot(max(front, rear) + tol, W/2 + tol)
        of its tracking point, so a hull lies within rho of the chord between two samples, and the chord within its
        sagitta (at most r_far (1 - cos(dphi / 2)) <= tol, as R <= r_far) of the curve. Sampling the curve
        every h puts each of its points within h / 2 of a sample. So when every sample is farther than
        rho + tol + h / 2 (+ contact_tolerance, on the safe side) from every obstacle and every side of the
        bounds, no hull touches an obstacle or leaves the bounds and `first_collision` returns None.

        Colliding: each hull holds the stadium of radius `inner_radius` - contact_tolerance about its chord
        (each shrunk footprint holds that disc about its tracking point), and the curve lies within tol of the
        chords, so with tol + contact_tolerance < inner_radius every curve point lies in some hull. A sample
        touching an obstacle, or beyond a side of the bounds by more than contact_tolerance, is then in a hull
        that `_hull_hits` reports."""
        v, tol, ctol = self.vehicle, self.sweep_tolerance, self.contact_tolerance
        h = 0.25 * v.length
        reach = self._broad_reach()
        try:
            self.sweep_size(path)
        except SweepTooLarge:
            return None  # the sweep refuses it (reported colliding), so no broad verdict may say otherwise
        can_reject = tol + ctol < v.inner_radius
        if self._grid is not None and self.tree is not None and SWEEP_KERNEL is not None and path.primitives:
            # the two loops below in one compiled call (`_sweep_kernel`, the same samples and verdicts)
            prims = np.array([(p.start.x, p.start.y, p.start.theta, p.length, p.curvature, p.direction)
                              for p in path.primitives])
            grid_args, codes, bounds = self._grid_args
            verdict, xy = SWEEP_KERNEL.curve_codes(prims, h, MAX_SWEEP_HULLS, grid_args, codes, bounds, ctol,
                                                    can_reject)
            if verdict >= 0:
                return verdict == 1
            if len(xy) == 0:
                return None
        else:
            pts = curve_points(path.primitives, h)
            if pts is None:
                return None
            if self._grid is not None and self.tree is not None:
                verdict = self._grid_broad_phase(pts, can_reject)
                if verdict is not None:
                    return verdict  # else shapely's exact distances below may still decide
            xy = np.array(pts)
        xmin, ymin, xmax, ymax = self.world.bounds
        lo, hi = xy.min(axis=0), xy.max(axis=0)
        if can_reject and (lo[0] < xmin - ctol or hi[0] > xmax + ctol or lo[1] < ymin - ctol or hi[1] > ymax + ctol):
            return False
        clear = lo[0] - xmin > reach and xmax - hi[0] > reach and lo[1] - ymin > reach and ymax - hi[1] > reach
        if self.tree is None:
            return True if clear else None
        pts = shapely.points(xy)
        pairs = self.tree.query(pts, predicate="dwithin", distance=reach)
        if pairs.shape[1] == 0:
            return True if clear else None
        if can_reject and shapely.intersects(self.tree.geometries.take(pairs[1]), pts[pairs[0]]).any():
            return False
        return None


SWEEP_KERNEL = _jit.load("starplanner.collision._sweep_kernel")  # compiled; None only with STARPLANNER_NO_JIT=1
