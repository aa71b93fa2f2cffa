"""Clearance under the paper's model: the tracking point at least d from every obstacle and inside the
workspace shrunk by d (which keeps the rectangle inside the disk of radius d). Every piece the planner builds
is held to it; the result is then checked by the shared validator before it is returned."""

from __future__ import annotations

import math

import numpy as np

from starplanner.path import Primitive, _sinc
from starplanner.precision import vehicle_size
from starplanner.scene import Scene

MAX_REMEMBERED = 100_000  # primitives whose verdicts a DiskClearance keeps


class DiskClearance:
    """Tracking point at least d from every obstacle and inside the bounds shrunk by d."""

    def __init__(self, scene: Scene, d: float):
        self.d = d
        self.distance = scene.checker.obstacle_distance
        xmin, ymin, xmax, ymax = scene.bounds
        self.box = (xmin + d, ymin + d, xmax - d, ymax - d)
        # contact tolerance: a tiny fraction of the vehicle, never of the scene (a 1e-9 x extent tolerance
        # let a 0.6 m car through a 0.5 m gap in a scene 5e8 m wide)
        self.tol = 1e-9 * vehicle_size(scene.vehicle)
        self.sag = 1e-4 * scene.vehicle.turning_radius
        self._seen: dict[Primitive, tuple[bool, bool]] = {}  # (leaves the box, comes closer than d)

    def _counts(self, prims) -> np.ndarray:
        """Samples per primitive: a line's two ends; an arc's every dphi, its chord's sagitta
        r (1 - cos(dphi / 2)) at most `sag`, both ends included."""
        out = []
        for prim in prims:
            if not prim.is_arc:
                out.append(2)
                continue
            r = 1.0 / abs(prim.curvature)
            dphi = 2.0 * math.acos(max(-1.0, 1.0 - self.sag / r))
            out.append(max(2, math.ceil(abs(prim.heading_change) / dphi) + 1))
        return np.array(out, dtype=np.int64)

    def _points(self, prims) -> tuple[np.ndarray, np.ndarray]:
        """(points (N, 2), starts): the samples of every primitive in one array, primitive k's at
        points[starts[k]:starts[k + 1]]; the numbers `Primitive.pose_at` gives at `numpy.linspace(0, length, n)`
        (its chord formula, numpy's sin and cos for an arc's samples; a line's ends are its start and `end`)."""
        counts = self._counts(prims)
        starts = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        of = np.repeat(np.arange(len(prims)), counts)
        f = np.array([(p.start.x, p.start.y, p.start.theta, p.length, p.curvature, p.direction) for p in prims],
                     dtype=float).reshape(-1, 6)[of]
        n = counts[of]
        t = (np.arange(len(of)) - starts[of]) * (f[:, 3] / (n - 1))  # linspace's arange(n) * step
        t[starts[1:] - 1] = f[starts[1:] - 1, 3]  # and its last sample, the length itself
        half = 0.5 * (f[:, 5] * f[:, 4] * t)
        chord = f[:, 5] * t * _sinc(half, np.sin)
        mid = f[:, 2] + half
        pts = np.stack([f[:, 0] + chord * np.cos(mid), f[:, 1] + chord * np.sin(mid)], axis=1)
        for k, p in enumerate(prims):  # a line's ends with math's sin and cos, as `pose_at` takes them
            if not p.is_arc:
                e = p.end
                pts[starts[k]], pts[starts[k] + 1] = (p.start.x, p.start.y), (e.x, e.y)
        return pts, starts

    def first_violation(self, prims) -> int | None:
        """The index of the first primitive whose samples leave the box shrunk by d, else of the first whose
        samples come closer than d to an obstacle (less the contact tolerance and the sagitta), else None.
        Verdicts are remembered per primitive: the joins try many end maneuvers around one PS."""
        idx = [i for i, p in enumerate(prims) if p.length > 0]
        if not idx:
            return None
        if len(self._seen) + len(idx) > MAX_REMEMBERED:
            self._seen.clear()  # (before this call's lookups: every verdict it needs is then computed below)
        todo = list(dict.fromkeys(prims[i] for i in idx if prims[i] not in self._seen))
        if todo:
            pts, starts = self._points(todo)
            x0, y0, x1, y1 = self.box
            t = self.tol
            out = (pts[:, 0] < x0 - t) | (pts[:, 0] > x1 + t) | (pts[:, 1] < y0 - t) | (pts[:, 1] > y1 + t)
            box_bad = np.logical_or.reduceat(out, starts[:-1])
            near = np.zeros(len(todo), dtype=bool)
            if self.distance.obstacles:
                margin = self.d - self.tol - self.sag
                near = self.distance.near_packed(pts, starts, np.full(len(todo), margin))
            for p, b, c in zip(todo, box_bad.tolist(), near.tolist(), strict=True):
                self._seen[p] = (b, c)
        for which in (0, 1):
            for i in idx:
                if self._seen[prims[i]][which]:
                    return i
        return None
