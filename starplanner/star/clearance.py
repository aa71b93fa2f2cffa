"""Clearance under the paper's model: the tracking point at least d from every obstacle and inside the
workspace shrunk by d (which keeps the rectangle inside the disk of radius d). Every piece the planner builds
is held to it; the result is then checked by the shared validator before it is returned."""

from __future__ import annotations

import math

import numpy as np
import shapely

from starplanner.path import Primitive
from starplanner.precision import vehicle_size
from starplanner.scene import Scene


class DiskClearance:
    """Tracking point at least d from every obstacle and inside the bounds shrunk by d."""

    def __init__(self, scene: Scene, d: float):
        self.d = d
        self.union = shapely.union_all(list(scene.obstacles)) if scene.obstacles else None
        if self.union is not None:
            shapely.prepare(self.union)
        xmin, ymin, xmax, ymax = scene.bounds
        self.box = (xmin + d, ymin + d, xmax - d, ymax - d)
        # contact tolerance: a tiny fraction of the vehicle, never of the scene (a 1e-9 x extent tolerance
        # let a 0.6 m car through a 0.5 m gap in a scene 5e8 m wide)
        self.tol = 1e-9 * vehicle_size(scene.vehicle)
        self.sag = 1e-4 * scene.vehicle.turning_radius

    def _points(self, prim: Primitive) -> np.ndarray:
        if not prim.is_arc:
            return prim.pose_at(np.array([0.0, prim.length]))[:, :2]
        # chord sagitta r (1 - cos(dphi / 2)) <= sag
        r = 1.0 / abs(prim.curvature)
        dphi = 2.0 * math.acos(max(-1.0, 1.0 - self.sag / r))
        n = max(2, math.ceil(abs(prim.heading_change) / dphi) + 1)
        return prim.pose_at(np.linspace(0.0, prim.length, n))[:, :2]

    def first_violation(self, prims) -> int | None:
        pts = [self._points(p) for p in prims if p.length > 0]
        if not pts:
            return None
        idx = [i for i, p in enumerate(prims) if p.length > 0]
        x0, y0, x1, y1 = self.box
        t = self.tol
        for k, xy in zip(idx, pts, strict=True):
            if (xy[:, 0] < x0 - t).any() or (xy[:, 0] > x1 + t).any() or (xy[:, 1] < y0 - t).any() \
                    or (xy[:, 1] > y1 + t).any():
                return k
        if self.union is None:
            return None
        lines = shapely.linestrings(pts) if len({len(p) for p in pts}) == 1 else \
            np.array([shapely.LineString(p) for p in pts], dtype=object)
        dist = shapely.distance(lines, self.union)
        margin = self.d - self.tol - self.sag
        bad = np.flatnonzero(dist < margin)
        return idx[int(bad[0])] if len(bad) else None
