"""Stage 1 (section 3.1, eqs. 1-5): offset every obstacle polygon so the vehicle can round its vertices.

For a polygon whose sharpest convex vertex has interior angle 2*alpha,

    d = sqrt(L^2 + W^2) / 2                     (eq. 1)
    H = R / sin(alpha),  d1 = H - R             (eqs. 2, 3)
    z = (d + d1) sin(alpha) = R - R sin(alpha) + d sin(alpha)   (eqs. 4, 5)

With this offset, the fillet of radius R at the offset vertex passes exactly d from the original vertex.
When R < d, eq. 5 gives z < d, and a straight run along an offset edge would bring the body closer than d,
so the offset used is max(z, d) (and said so in the artefacts: `OffsetPolygon.z_eq5` beside `z`).

Offsets use mitred joins that keep every vertex (shapely's mitre limit is raised above 1/sin(alpha) so no
vertex is bevelled); overlapping offset polygons are merged, and the workspace is shrunk by d.

Beyond the paper: a vertex of half-angle alpha puts its offset vertex z / sin(alpha) away, so a sliver
(alpha of a degree or two) grows a spike tens of z long that can cut a map in two. `mitre_limit` clips
such spikes square at mitre_limit * z from the vertex, which keeps every offset point at least z away.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from starplanner.scene import Scene


def vertex_angles(poly: Polygon) -> tuple[np.ndarray, np.ndarray]:
    """Interior angle at each exterior vertex of a CCW polygon, and whether the vertex is convex."""
    xy = np.asarray(poly.exterior.coords)[:-1]
    if not poly.exterior.is_ccw:
        xy = xy[::-1]
    prev = np.roll(xy, 1, axis=0)
    nxt = np.roll(xy, -1, axis=0)
    a = prev - xy
    b = nxt - xy
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    dot = (a * b).sum(axis=1)
    between = np.arctan2(np.abs(cross), dot)  # in [0, pi]
    convex = cross < 0  # CCW: walking prev -> v -> next turns left at convex vertices
    interior = np.where(convex, between, 2 * math.pi - between)
    return interior, convex


def sharpest_half_angle(poly: Polygon) -> float:
    """alpha of eq. 2: half the interior angle of the polygon's sharpest convex vertex."""
    interior, convex = vertex_angles(poly)
    return 0.5 * float(interior[convex].min())


def offset_distance(R: float, d: float, alpha: float) -> float:
    """Eq. 5: z = R - R sin(alpha) + d sin(alpha)."""
    return R - R * math.sin(alpha) + d * math.sin(alpha)


@dataclass(frozen=True)
class OffsetPolygon:
    index: int  # the obstacle's index in the scene
    source: Polygon
    alpha: float  # half-angle of the sharpest convex vertex (radians)
    z_eq5: float  # eq. 5 as printed
    z: float  # the offset used: max(z_eq5, d)
    polygon: Polygon


@dataclass(frozen=True)
class OffsetEnvironment:
    """Stage 1's output: every polygon's offset, their union, the shrunk workspace and the free region."""

    d: float
    R: float
    polygons: tuple[OffsetPolygon, ...]
    merged: tuple[Polygon, ...]  # the offset polygons after merging overlaps (C-obstacles)
    workspace: Polygon  # bounds shrunk by d
    free: Polygon | MultiPolygon  # workspace minus merged: where the tracking point may be

    @cached_property
    def free_boundary(self):
        """The free region's boundary, where d_min is measured (built once: every d_min query needs it)."""
        return self.free.boundary

    @property
    def obstacles_union(self):
        return shapely.union_all(list(self.merged)) if self.merged else Polygon()


def offset_polygon(poly: Polygon, R: float, d: float, index: int = 0,
                   mitre_limit: float | None = None) -> OffsetPolygon:
    """Offset one polygon by max(z, d). `mitre_limit=None` keeps every vertex (the paper); a number clips
    mitres longer than mitre_limit * z square, at that distance from the vertex (never closer than z)."""
    alpha = sharpest_half_angle(poly)
    z5 = offset_distance(R, d, alpha)
    z = max(z5, d)
    # mitre length / offset distance is 1/sin(half interior angle): above that every vertex is kept
    limit = 1.0 / max(math.sin(alpha), 1e-9) * 1.001 + 1.0 if mitre_limit is None else float(mitre_limit)
    grown = poly.buffer(z, join_style="mitre", mitre_limit=limit)
    grown = shapely.simplify(grown, 0.0)  # drop collinear points the buffer may leave
    return OffsetPolygon(index, poly, alpha, z5, z, grown)


def offset_environment(scene: Scene, mitre_limit: float | None = None) -> OffsetEnvironment:
    """Stage 1 for a whole scene. See `offset_polygon` for `mitre_limit`."""
    if mitre_limit is not None and not mitre_limit >= 1.0:
        raise ValueError("mitre_limit must be >= 1 (or None to keep every vertex)")
    R = scene.vehicle.turning_radius
    d = scene.vehicle.circumradius
    polys = tuple(offset_polygon(p, R, d, i, mitre_limit) for i, p in enumerate(scene.obstacles))
    xmin, ymin, xmax, ymax = scene.bounds
    if xmax - xmin <= 2 * d or ymax - ymin <= 2 * d:
        workspace = Polygon()
    else:
        workspace = shapely.box(xmin + d, ymin + d, xmax - d, ymax - d)
    union = shapely.union_all([p.polygon for p in polys]) if polys else Polygon()
    merged = tuple(getattr(union, "geoms", [union])) if not union.is_empty else ()
    free = workspace.difference(union) if not workspace.is_empty else Polygon()
    free = shapely.simplify(free, 0.0)
    return OffsetEnvironment(d, R, polys, tuple(merged), workspace, free)
