"""The reference's broad phase: verdicts on a path's sweep that never contradict it, from the tracking point's
curve and shapely's distances (the compiled checker's `broad_phase` is its exact sweep, which needs none).

`BroadPhase` is the part of `ReferenceChecker` that does this (a mixin: the checker's state is its own).
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from starplanner.collision.footprint import body_box
from starplanner.collision.sweep import SweepTooLarge, curve_points
from starplanner.path import Path


class BroadPhase:
    """`ReferenceChecker`'s broad phase (see the module's docstring)."""

    def surely_free(self, path: Path) -> bool:
        """True only when the sweep of `path` is certainly free (`broad_phase` says so)."""
        return self.broad_phase(path) is True

    def _broad_reach(self) -> float:
        """How far every curve sample must be from obstacles and bounds for `broad_phase` to accept."""
        front, rear, hw = body_box(self.vehicle)
        tol = self.sweep_tolerance
        return math.hypot(max(front, rear) + tol, hw + tol) + tol + 0.125 * self.vehicle.length + \
            self.contact_tolerance

    def broad_phase(self, path: Path) -> bool | None:
        """A broad phase that never changes a verdict: True when the sweep of `path` is certainly free, False
        when it certainly collides, None when only the exact sweep (`collides`, `first_collision`) can tell.

        Free: every hull the sweep builds is the hull of two footprints, each grown by at most
        `sweep_tolerance` (the sagitta bound; lines are not grown), at consecutive samples of the tracking
        point's curve. A grown footprint lies within rho = hypot(max(front, rear) + tol, W/2 + tol) of its
        tracking point, so a hull lies within rho of the chord between two samples, and the chord within its
        sagitta (<= tol) of the curve. Sampling the curve every h puts each of its points within h / 2 of a
        sample. So when every sample is farther than rho + tol + h / 2 (+ contact_tolerance, on the safe side)
        from every obstacle and every side of the bounds, no hull touches an obstacle or leaves the bounds.

        Colliding: each hull holds the stadium of radius min(front, rear, W / 2) - contact_tolerance about its
        chord (each shrunk footprint holds that disc about its tracking point), and the curve lies within tol of
        the chords, so with tol + contact_tolerance below that radius every curve point lies in some hull. A
        sample touching an obstacle, or beyond a side of the bounds by more than contact_tolerance, is then in a
        hull that the sweep reports."""
        tol, ctol = self.sweep_tolerance, self.contact_tolerance
        h = 0.25 * self.vehicle.length
        reach = self._broad_reach()
        try:
            self.sweep_size(path)
        except SweepTooLarge:
            return None  # the sweep refuses it (reported colliding), so no broad verdict may say otherwise
        can_reject = tol + ctol < min(body_box(self.vehicle))
        pts = curve_points(path.primitives, h)
        if pts is None:
            return None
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
