"""The perf study's inputs: seeded random polygon maps and query points, the peer (extremitypathfinder) and
our own prepared free region on them, and the scenes the planners are timed on."""

from __future__ import annotations

import sys

import numpy as np
import shapely

from starplanner.suites.generators import random_polygon_map, vertex_count  # noqa: F401 (the maps' source)

PEER_INSTALL = "pip install --no-deps extremitypathfinder networkx numba llvmlite scipy (what `make perf` runs)"


def random_free_points(bounds, polys, k: int, seed: int) -> list[tuple[float, float]]:
    """k seeded points in the bounds outside every polygon (query ends for the many-queries comparison).

    Parameters
    ----------
    bounds : tuple
        (x0, y0, x1, y1); points keep 1 % of the side away from the border.
    polys : list of shapely.Polygon
        No point lies within 0.05 of one.
    k : int
        How many points.
    seed : int
        Seed of the random generator.

    Returns
    -------
    list of (float, float)
    """
    rng = np.random.default_rng(seed)
    union = shapely.union_all(polys)
    shapely.prepare(union)
    x0, y0, x1, y1 = bounds
    out: list[tuple[float, float]] = []
    while len(out) < k:
        p = rng.uniform([x0 + 0.01 * (x1 - x0), y0 + 0.01 * (y1 - y0)], [x1 - 0.01 * (x1 - x0), y1 - 0.01 * (y1 - y0)])
        if not union.intersects(shapely.Point(p).buffer(0.05)):
            out.append((float(p[0]), float(p[1])))
    return out


def require_peer() -> None:
    """Stop the study with a one-line message (exit status 2) when the peer cannot be imported.

    Raises
    ------
    SystemExit
        With status 2, after saying on stderr how to install the peer.
    """
    try:
        import extremitypathfinder  # noqa: F401
        import networkx  # noqa: F401
    except ImportError as exc:
        print(f"perf: the study's peer extremitypathfinder cannot be imported ({exc}); {PEER_INSTALL}",
              file=sys.stderr)
        raise SystemExit(2) from None


def peer_environment(bounds, polys):
    """The peer's prepared map: extremitypathfinder's `PolygonEnvironment` of `polys` in the `bounds` box.

    Parameters
    ----------
    bounds : tuple
        (x0, y0, x1, y1), the boundary polygon.
    polys : list of shapely.Polygon
        The holes (counter-clockwise; handed to the peer clockwise, as it expects).

    Returns
    -------
    extremitypathfinder.PolygonEnvironment
        Stored and prepared: ready for `find_shortest_path`.
    """
    from extremitypathfinder import PolygonEnvironment

    x0, y0, x1, y1 = bounds
    env = PolygonEnvironment()
    holes = [list(np.asarray(p.exterior.coords)[:-1][::-1]) for p in polys]  # holes clockwise
    env.store([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], holes, validate=False)  # stores and prepares
    if not env.prepared:  # versions whose store() does not prepare
        env.prepare()
    return env


def prepared_free_region(bounds, polys):
    """What the star planner prepares before its lazy A*: the free region, its bendable corners and the
    segment tester.

    Parameters
    ----------
    bounds : tuple
        (x0, y0, x1, y1).
    polys : list of shapely.Polygon
        The obstacles.

    Returns
    -------
    tuple
        (free, corners, tester): the free region (a shapely geometry), a `visibility.Corners` of its bendable
        corners and a `visibility.SegmentTester`.
    """
    from starplanner.star.visibility import Corners, SegmentTester, free_corners

    box = shapely.box(*bounds)
    free = box.difference(shapely.union_all(polys))
    c = free_corners(free)
    k = c.bendable
    return free, Corners(c.xy[k], c.prev[k], c.next[k], k[k]), SegmentTester(free, box)


def fresh_world(scene):
    """The scene with a world of its own.

    Each OMPL run builds (and pays for) its collision checker's occupancy grid, as every run of the study does
    in its own process, instead of inheriting one an earlier run built.

    Parameters
    ----------
    scene : starplanner.scene.Scene

    Returns
    -------
    starplanner.scene.Scene
        The same scene on a new `World`.
    """
    from starplanner.world import World

    return scene.replace(world=World(scene.bounds, scene.obstacles, scene.vehicle))


def scene_by_name(suite_name: str, scene_name: str, n: int = 3):
    """The scene called `scene_name` among the first `n` of suite `suite_name`.

    Parameters
    ----------
    suite_name, scene_name : str
    n : int
        How many of the suite's scenes to build.

    Returns
    -------
    starplanner.scene.Scene
    """
    from starplanner.suites import suite

    return next(x for x in suite(suite_name, n) if x.name == scene_name)


def scene_pool() -> dict:
    """The scenes the anytime planners are timed on, by name: the first 4 of the paper, random-medium,
    random-dense and warehouse suites, and the `direct` suite (dense-0, whose direct path is free, is there).

    Returns
    -------
    dict
        Scene name -> `Scene`.
    """
    from starplanner.suites import suite

    # dense-0 (a free direct path) is in `direct` since the suites keep only scenes that need planning
    names = ("paper", "random-medium", "random-dense", "warehouse", "direct")
    return {s.name: s for name in names for s in suite(name, None if name == "direct" else 4)}
