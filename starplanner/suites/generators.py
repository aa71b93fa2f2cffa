"""Seeded random scene generators (convex and non-convex polygon fields)."""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Polygon

from starplanner.scene import Pose, Scene, SceneError, Vehicle


def random_convex(rng: np.random.Generator, centre, radius: float, n: int) -> Polygon:
    angles = np.sort(rng.uniform(0, 2 * math.pi, n))
    radii = radius * rng.uniform(0.6, 1.0, n)
    pts = np.column_stack([centre[0] + radii * np.cos(angles), centre[1] + radii * np.sin(angles)])
    return shapely.convex_hull(shapely.multipoints(pts))


def random_nonconvex(rng: np.random.Generator, centre, size: float) -> Polygon:
    """An L, U or comb shape, randomly rotated."""
    kind = rng.choice(["L", "U", "comb"])
    s = size
    w = 0.3 * s
    if kind == "L":
        pts = [(0, 0), (s, 0), (s, w), (w, w), (w, s), (0, s)]
    elif kind == "U":
        pts = [(0, 0), (s, 0), (s, s), (s - w, s), (s - w, w), (w, w), (w, s), (0, s)]
    else:
        t = s / 5
        pts = [(0, 0), (s, 0), (s, s), (4 * t, s), (4 * t, w), (3 * t, w), (3 * t, s), (2 * t, s), (2 * t, w),
               (t, w), (t, s), (0, s)]
    p = Polygon([(x - s / 2, y - s / 2) for x, y in pts])
    p = shapely.affinity.rotate(p, rng.uniform(0, 360), origin=(0, 0))
    return shapely.affinity.translate(p, centre[0], centre[1])


def random_scene(seed: int, n_obstacles: int = 6, size: float = 30.0, nonconvex: float = 0.3,
                 vehicle: Vehicle | None = None, vertices: int = 6, max_tries: int = 200) -> Scene:
    """A field of random polygons in a size x size square with random free start and goal poses."""
    rng = np.random.default_rng(seed)
    vehicle = vehicle or Vehicle(1.0, 0.6, 1.0)
    obstacles = []
    for _ in range(n_obstacles):
        c = rng.uniform(0.1 * size, 0.9 * size, 2)
        r = rng.uniform(0.04, 0.12) * size
        if rng.uniform() < nonconvex:
            obstacles.append(random_nonconvex(rng, c, 2 * r))
        else:
            obstacles.append(random_convex(rng, c, r, int(rng.integers(3, vertices + 1))))
    obstacles = [o for o in obstacles if o.is_valid and o.area > 0]
    bounds = (0.0, 0.0, size, size)
    free: list[Pose] = []
    for _ in range(max_tries):
        x, y = rng.uniform(0.05 * size, 0.95 * size, 2)
        p = Pose(float(x), float(y), float(rng.uniform(-math.pi, math.pi)))
        try:  # the scene's own validation is the shared collision check of the pose
            Scene.build(f"random-{seed}", bounds, tuple(obstacles), vehicle, p, p)
        except SceneError:
            continue
        free.append(p)
        if len(free) >= 2 and free[0].distance(free[-1]) > 0.4 * size:
            return Scene.build(f"random-{seed}", bounds, tuple(obstacles), vehicle, free[0], free[-1]).file_form()
    raise SceneError(f"random-{seed}: could not place start and goal")


def random_polygon_map(n_vertices: int, seed: int = 0, verts_per_polygon: int = 8):
    """Disjoint random convex polygons with about `n_vertices` vertices in all.

    The square is scaled so that the density stays constant; start and goal are at opposite corners.

    Parameters
    ----------
    n_vertices : int
        The number of vertices aimed at (fewer where a polygon could not be placed or its hull is smaller).
    seed : int
        Seed of the random generator: the same seed gives the same map.
    verts_per_polygon : int
        Random points per polygon (its convex hull is the polygon).

    Returns
    -------
    tuple
        (bounds, polygons, start, goal): bounds (x0, y0, x1, y1), a list of counter-clockwise shapely polygons,
        and the start and goal points.

    Examples
    --------
    >>> bounds, polys, start, goal = random_polygon_map(40, seed=1)
    >>> vertex_count(polys) <= 40 and bounds[0] < start[0] < goal[0] < bounds[2]
    True
    """
    rng = np.random.default_rng(seed)
    n_poly = max(1, n_vertices // verts_per_polygon)
    side = 10.0 * math.sqrt(n_poly)
    polys: list[shapely.Polygon] = []
    tree_geoms: list[shapely.Polygon] = []
    tries = 0
    while len(polys) < n_poly and tries < 50 * n_poly:
        tries += 1
        c = rng.uniform(0.05 * side, 0.95 * side, 2)
        r = rng.uniform(1.0, 3.0)
        ang = np.sort(rng.uniform(0, 2 * math.pi, verts_per_polygon))
        pts = np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang)])
        p = shapely.convex_hull(shapely.multipoints(pts))
        if not isinstance(p, shapely.Polygon) or len(p.exterior.coords) - 1 < 3:
            continue
        if tree_geoms and shapely.STRtree(tree_geoms).query(p.buffer(0.3), predicate="intersects").size:
            continue
        polys.append(shapely.geometry.polygon.orient(p, 1.0))
        tree_geoms.append(p)
    bounds = (0.0, 0.0, side, side)
    return bounds, polys, (0.01 * side, 0.01 * side), (0.99 * side, 0.99 * side)


def vertex_count(polys) -> int:
    """The number of vertices of `polys` (shapely polygons; closing points not counted).

    Parameters
    ----------
    polys : iterable of shapely.Polygon

    Returns
    -------
    int

    Examples
    --------
    >>> vertex_count([shapely.box(0, 0, 1, 1)])
    4
    """
    return sum(len(p.exterior.coords) - 1 for p in polys)
