"""A lower bound on the length of any feasible path of a query: the yardstick of the comparisons' length ratios.

Kept apart from `metrics` (which `Planner.plan`'s validator imports) because it needs the visibility-graph
shortest path of the Star pipeline's stages.
"""

from __future__ import annotations

import math

import shapely

from starplanner.scene import Scene
from starplanner.star.shortest import dijkstra
from starplanner.star.visibility import connect, corner_graph
from starplanner.steering import dubins, reeds_shepp


def lower_bound(scene: Scene) -> tuple[float, float, float]:
    """A lower bound on the length of any feasible path: the larger of the obstacle-free Reeds-Shepp (Dubins)
    distance and the Euclidean shortest path among the obstacles inflated by the vehicle's inner radius.

    The inflation uses shapely's round buffer, whose polygon is inscribed in the true rounded shape, so the
    shortest path around it is never longer than the true one: still a lower bound.

    Parameters
    ----------
    scene : Scene
        The query.

    Returns
    -------
    (float, float, float)
        The bound, the Reeds-Shepp (Dubins) distance, and the Euclidean shortest path length.

    Examples
    --------
    >>> import shapely
    >>> from starplanner import Pose, Scene, Vehicle
    >>> s = Scene.build("wall", (0, 0, 10, 10), [shapely.box(4, 0, 6, 8)], Vehicle(1.0, 0.6, 1.0),
    ...                 Pose(1, 2, 0), Pose(9, 2, 0))
    >>> bound, rs, euclid = lower_bound(s)
    >>> rs, round(euclid, 3), bound == euclid
    (8.0, 16.09, True)
    """
    v = scene.vehicle
    rs = (reeds_shepp.distance if v.can_reverse else dubins.distance)(scene.start, scene.goal, v.turning_radius)
    r = v.inner_radius
    xmin, ymin, xmax, ymax = scene.bounds
    box = shapely.box(xmin + r, ymin + r, xmax - r, ymax - r)
    grown = shapely.union_all([o.buffer(r, quad_segs=4) for o in scene.obstacles]) if scene.obstacles else None
    free = box.difference(grown) if grown is not None else box
    g = connect(corner_graph(free, True), (scene.start.x, scene.start.y), (scene.goal.x, scene.goal.y))
    sp = dijkstra(g.adjacency(), g.start, g.goal)
    euclid = sp.length if sp.found else math.hypot(scene.goal.x - scene.start.x, scene.goal.y - scene.start.y)
    return max(rs, euclid), rs, euclid
