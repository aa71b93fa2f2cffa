"""Stage 4 (section 3.2): smooth PA into PS by filleting each interior corner with an arc of radius R.

A corner where the direction turns by phi (0 < |phi| < pi) becomes the arc tangent to both segments; its
tangent points lie t = R tan(|phi|/2) from the vertex. The paper says the fillet "will always work well
because of the offsetting": that holds for clearance at the vertex's own polygon, not for fit. Two fillets on
one short segment can need t1 + t2 > segment length. When the two corners turn the same way they are merged
into one corner at the intersection of the outer segments (one larger turn, one arc); otherwise smoothing
fails with the reason, and the planner tries another PA. Clearance of the arcs is checked by the planner.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from starplanner.path import Primitive, line
from starplanner.scene import Pose

_TURN_EPS = 1e-9


class FilletError(Exception):
    """PA cannot be smoothed as given; `segment` is the index of the segment that does not fit, if any."""

    def __init__(self, reason: str, segment: int | None = None):
        super().__init__(reason)
        self.segment = segment


def heading(v: np.ndarray) -> float:
    return math.atan2(v[1], v[0])


def unit(v: np.ndarray) -> np.ndarray:
    n = math.hypot(v[0], v[1])
    return v / n


def signed_turn(u_in: np.ndarray, u_out: np.ndarray) -> float:
    """Signed angle from direction u_in to u_out, in (-pi, pi]."""
    return math.atan2(u_in[0] * u_out[1] - u_in[1] * u_out[0], u_in[0] * u_out[0] + u_in[1] * u_out[1])


@dataclass(frozen=True)
class Corner:
    vertex: tuple[float, float]
    turn: float  # signed heading change phi
    tangent_length: float  # R tan(|phi| / 2)
    arc: Primitive


def fillet_corner(vertex, u_in, u_out, R: float, direction: int = 1) -> Corner:
    """The arc of radius R tangent to the line arriving at `vertex` along u_in and leaving along u_out.

    u_in/u_out are directions of motion; with direction -1 the vehicle drives the same trace in reverse
    (heading opposite to motion), which the Star maneuver uses."""
    vertex = np.asarray(vertex, float)
    phi = signed_turn(u_in, u_out)
    t = R * math.tan(abs(phi) / 2.0)
    start = vertex - t * np.asarray(u_in)
    theta = heading(u_in) + (0.0 if direction > 0 else math.pi)
    if abs(phi) < _TURN_EPS:
        arc = line(Pose(float(start[0]), float(start[1]), theta), 0.0, direction)
    else:
        k = math.copysign(1.0 / R, phi) * direction  # heading change phi = direction * k * length
        arc = Primitive(Pose(float(start[0]), float(start[1]), theta), R * abs(phi), k, direction)
    return Corner((float(vertex[0]), float(vertex[1])), phi, t, arc)


@dataclass(frozen=True)
class Smoothed:
    """Stage 4's output: the vertices actually filleted (after merges), the corners, and PS itself."""

    points: tuple[tuple[float, float], ...]  # polyline after merging corners
    corners: tuple[Corner, ...]
    primitives: tuple[Primitive, ...]
    merges: int


def _line_intersection(p, u, q, v):
    """Point p + s u = q + r v, with (s, r)."""
    den = u[0] * v[1] - u[1] * v[0]
    if abs(den) < 1e-12:
        return None
    w = q - p
    s = (w[0] * v[1] - w[1] * v[0]) / den
    r = (w[0] * u[1] - w[1] * u[0]) / den
    return p + s * u, s, r


def smooth(points, R: float, reserve_start: float = 0.0, reserve_end: float = 0.0,
           merge: bool = True, max_merges: int = 64) -> Smoothed:
    """Fillet the interior vertices of the polyline `points` (PA) with radius R.

    `reserve_start`/`reserve_end`: length the first/last segment must keep free at its outer end (room for
    the start and goal maneuvers). Raises FilletError when the fillets cannot be made to fit."""
    pts = [np.asarray(p, float) for p in points]
    merges = 0
    while True:
        # drop repeated points: they carry no direction
        pts = [p for i, p in enumerate(pts) if i == 0 or np.hypot(*(p - pts[i - 1])) > 1e-12]
        if len(pts) < 2:
            raise FilletError("PA has fewer than two distinct points")
        dirs = [unit(b - a) for a, b in zip(pts, pts[1:], strict=False)]
        lens = [float(np.hypot(*(b - a))) for a, b in zip(pts, pts[1:], strict=False)]
        turns = [signed_turn(dirs[k - 1], dirs[k]) for k in range(1, len(pts) - 1)]
        for k, phi in enumerate(turns, start=1):
            if abs(phi) > math.pi - 1e-9:
                raise FilletError(f"PA reverses direction at vertex {k}; no fillet exists", k)
        t = [0.0] + [R * math.tan(abs(phi) / 2.0) for phi in turns] + [0.0]
        need = [t[k] + t[k + 1] for k in range(len(lens))]
        need[0] += reserve_start
        need[-1] += reserve_end
        bad = [k for k in range(len(lens)) if need[k] > lens[k] * (1 + 1e-12) + 1e-12]
        if not bad:
            break
        k = bad[0]
        a, b = k, k + 1  # the segment runs from vertex a to vertex b
        interior = 0 < a and b < len(pts) - 1
        if not (merge and interior and merges < max_merges and turns[a - 1] * turns[b - 1] > 0):
            raise FilletError(
                f"fillets do not fit on PA segment {k}: need {need[k]:.4g} m, segment is {lens[k]:.4g} m", k)
        hit = _line_intersection(pts[a - 1], dirs[a - 1], pts[b + 1], -dirs[b])
        if hit is None or hit[1] <= 0 or hit[2] <= 0 or abs(turns[a - 1] + turns[b - 1]) >= math.pi - 1e-9:
            raise FilletError(f"fillets do not fit on PA segment {k} and the corners cannot be merged", k)
        pts = pts[:a] + [hit[0]] + pts[b + 1:]
        merges += 1

    prims: list[Primitive] = []
    corners: list[Corner] = []
    pos = pts[0] + reserve_start * dirs[0]
    for k in range(len(lens)):
        seg_end = pts[k + 1] - t[k + 1] * dirs[k]
        if k == len(lens) - 1:
            seg_end = pts[-1] - reserve_end * dirs[k]
        run = float(np.dot(seg_end - pos, dirs[k]))
        prims.append(line(Pose(float(pos[0]), float(pos[1]), heading(dirs[k])), max(run, 0.0)))
        if k < len(lens) - 1:
            c = fillet_corner(pts[k + 1], dirs[k], dirs[k + 1], R)
            corners.append(c)
            if c.arc.length > 0:
                prims.append(c.arc)
            pos = pts[k + 1] + t[k + 1] * dirs[k + 1]
    return Smoothed(tuple((float(p[0]), float(p[1])) for p in pts), tuple(corners), tuple(prims), merges)
