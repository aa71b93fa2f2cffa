"""The candidate scenes of the suites that predate the direct-path filter (paper, random-*, nonconvex, narrow,
parking, bugtrap, warehouse, reverse, tight, bench-mr), before `suites.py` keeps those that need planning."""

from __future__ import annotations

import math
from collections.abc import Iterator
from functools import cache
from pathlib import Path

import shapely

from starplanner.scene import Pose, Scene, SceneError, load_scene
from starplanner.suites.drawing import _scene
from starplanner.suites.generators import random_scene
from starplanner.suites.hard import Drawn, chain
from starplanner.suites.vehicles import CAR, SMALL

HERE = Path(__file__).resolve().parent


def _paper_all() -> list[Scene]:
    return [load_scene(HERE / "fig9.json"), load_scene(HERE / "three_polygons.json")]


_GENERATED = {  # name: (obstacles, non-convex share, name tag, first seed)
    "random-sparse": (4, 0.0, "sparse", 1000), "random-medium": (8, 0.0, "medium", 2000),
    "random-dense": (14, 0.0, "dense", 3000), "nonconvex": (5, 1.0, "nonconvex", 4000)}


@cache
def _random_candidate(name: str, seed: int) -> Scene | None:
    """The generated suite's scene for one seed (None when it cannot place start and goal); the name keeps the
    seed's offset. Scenes are immutable and the generators deterministic, so each is built once."""
    n_obstacles, nonconvex, tag, base = _GENERATED[name]
    try:
        s = random_scene(seed, n_obstacles=n_obstacles, nonconvex=nonconvex)
    except SceneError:
        return None
    return _scene(f"{tag}-{seed - base}", s.bounds, s.obstacles, s.vehicle, s.start, s.goal, s.note)


def _random_candidates(name: str, limit: int) -> Iterator[Scene]:
    """The generated suite's scenes in seed order, from its first seed up to `limit` seeds on."""
    base = _GENERATED[name][3]
    for seed in range(base, base + limit):
        if (s := _random_candidate(name, seed)) is not None:
            yield s


def _narrow_drawn() -> list[Drawn]:
    """The narrow passages with their witnesses (start and goal off the gap's axis)."""
    start, goal = Pose(4.0, 9.5, math.radians(-40.0)), Pose(26.0, 9.0, math.radians(140.0))
    out = []
    for w in (3.0, 2.0, 1.4, 1.0, 0.8, 0.7):
        lo, hi = 6.0 - w / 2, 6.0 + w / 2
        obstacles = (shapely.box(14.5, 0, 15.5, lo), shapely.box(14.5, hi, 15.5, 12))
        s = _scene(f"narrow-{w:g}m", (0, 0, 30, 12), obstacles, SMALL, start, goal,
                   note=f"gap {w:g} m wide for a vehicle {SMALL.width:g} m wide, in a wall 1 m thick across the room; "
                        f"start 3.5 m and goal 3 m off the gap's axis (same side), headings -40 and 140 deg")
        out.append(Drawn(s, chain(SMALL, [start, Pose(12.5, 6.0, 0.0), Pose(17.5, 6.0, 0.0), goal])))
    return out


def _narrow_all() -> list[Scene]:
    return [d.scene for d in _narrow_drawn()]


def _parked(x: float, y: float, heading: float) -> shapely.Polygon:
    """A parked car's outline (4.4 x 1.9 m) centred at (x, y)."""
    b = shapely.box(-2.2, -0.95, 2.2, 0.95)
    return shapely.affinity.translate(shapely.affinity.rotate(b, heading, origin=(0, 0)), x, y)


def _parking_all() -> list[Scene]:
    out = []
    # perpendicular: bays 3 m wide and 5.5 m deep above a 7 m lane; one bay free
    bays = [_parked(3.0 * i + 1.5, 17.25, 90) for i in range(10) if i != 5]
    wall = shapely.box(0, 20, 30, 21)
    for label, th in (("in", 90.0), ("out", -90.0)):  # nose in (drive forward in) or nose out (reverse in)
        out.append(_scene(f"perpendicular-{label}", (0, 0, 30, 21), tuple(bays) + (wall,), CAR,
                          Pose(4.0, 8.0, 0.0), Pose(16.5, 17.25, math.radians(th)),
                          note="free bay between parked cars; 'out' faces the lane, so the car must reverse in"))
    # parallel: a curb at y = 0..1, parked cars with an 11.2 m slot between them, lane above
    curb = shapely.box(0, 0, 40, 1.0)
    cars = (_parked(6.0, 2.1, 0), _parked(21.6, 2.1, 0), _parked(27.7, 2.1, 0))
    for label, th in (("forward", 0.0), ("reversed", 180.0)):
        out.append(_scene(f"parallel-{label}", (0, 0, 40, 14), (curb, *cars), CAR, Pose(3.0, 8.5, 0.0),
                          Pose(13.8, 2.45, math.radians(th)),
                          note="11.2 m slot along a curb; 'reversed' faces against the approach"))
    return out


def _bugtrap_all() -> list[Scene]:
    u = shapely.Polygon([(8, 4), (20, 4), (20, 16), (8, 16), (8, 14.5), (18.5, 14.5), (18.5, 5.5), (8, 5.5)])
    return [
        _scene("bugtrap", (0, 0, 28, 20), (u,), SMALL, Pose(14, 10, 0), Pose(24, 10, 0),
               note="start inside the trap facing its closed end"),
        _scene("bugtrap-reversed", (0, 0, 28, 20), (u,), SMALL, Pose(14, 10, math.pi), Pose(24, 10, math.pi),
               note="start facing the opening, goal facing back towards the trap"),
    ]


def _warehouse_all() -> list[Scene]:
    shelves = []
    for row in range(4):
        y0 = 3.0 + row * 4.0
        for col in range(3):
            x0 = 4.0 + col * 9.0
            shelves.append(shapely.box(x0, y0, x0 + 7.0, y0 + 1.6))
    shelves = tuple(shelves)
    # aisles run along y = 1.5 (below the first row), 5.8, 9.8, 13.8 and 18.3; cross aisles at x = 12 and 21
    queries = [((2.0, 1.5, 0.0), (30.5, 9.8, math.pi)), ((6.0, 5.8, 0.0), (17.0, 13.8, math.pi)),
               ((33.0, 9.0, math.pi / 2), (8.0, 9.8, math.pi)), ((16.5, 18.3, math.pi), (25.0, 5.8, 0.0))]
    return [_scene(f"warehouse-{k}", (0, 0, 36, 20), shelves, SMALL, Pose(*a), Pose(*b), note="aisle to aisle")
            for k, (a, b) in enumerate(queries)]


def _bay(width: float, depth: float) -> tuple[shapely.Polygon, ...]:
    """A 20 m lane (y 0..6) with one bay `width` wide and `depth` deep opening off it at x = 10."""
    top = 6.0 + depth
    return (shapely.box(0, 6, 10 - width / 2, top + 1), shapely.box(10 + width / 2, 6, 20, top + 1),
            shapely.box(10 - width / 2, top, 10 + width / 2, top + 1))


def _dead_end(width: float, bend: bool) -> tuple[shapely.Polygon, ...]:
    """A corridor `width` wide leaving a 20 x 6 m yard upwards at x = 4 and ending 4.5 m up, or (bend)
    turning right after 3 m and ending at x = 9."""
    lo, hi = 4.0 - width / 2, 4.0 + width / 2
    if not bend:
        return (shapely.box(0, 6, lo, 12), shapely.box(hi, 6, 20, 12), shapely.box(lo, 10.5, hi, 12))
    corridor = shapely.union_all([shapely.box(lo, 5.9, hi, 9.0 + width / 2),
                                  shapely.box(lo, 9.0 - width / 2, 9.0, 9.0 + width / 2)])
    return (shapely.box(0, 6, 20, 14).difference(corridor),)


def _reverse_all() -> list[Scene]:
    out = []
    for w in (1.6, 2.2, 3.0):
        for depth in (2.5, 4.0):
            out.append(_scene(f"bay-out-{w:g}x{depth:g}", (0, 0, 20, 7 + depth), _bay(w, depth), SMALL,
                              Pose(2, 3, 0), Pose(10, 6 + depth - 0.9, -math.pi / 2),
                              note=f"bay {w:g} m wide, {depth:g} m deep; the goal faces out of it"))
    for w in (1.6, 2.2, 3.0):
        out.append(_scene(f"dead-end-{w:g}", (0, 0, 20, 12), _dead_end(w, False), SMALL,
                          Pose(4, 9.6, math.pi / 2), Pose(16, 3, 0),
                          note=f"corridor {w:g} m wide; the start faces its closed end"))
    for w in (1.6, 2.2):
        out.append(_scene(f"dead-end-bend-{w:g}", (0, 0, 20, 14), _dead_end(w, True), SMALL, Pose(8.1, 9, 0),
                          Pose(16, 3, 0), note=f"corridor {w:g} m wide turning right; the start faces its end"))
    walls = (shapely.box(0, 6, 2.9, 12), shapely.box(5.1, 6, 11.7, 12), shapely.box(13.9, 6, 20, 12),
             shapely.box(2.9, 10.5, 5.1, 12), shapely.box(11.7, 10.5, 13.9, 12))  # two 2.2 m pockets
    out.append(_scene("dead-end-to-bay", (0, 0, 20, 12), walls, SMALL, Pose(4, 9.6, math.pi / 2),
                      Pose(12.8, 9.6, -math.pi / 2),
                      note="start facing a corridor's closed end, goal facing out of a bay: both ends against PS"))
    return out


def _tight_all() -> list[Scene]:
    out = []
    bay = _bay(0.84, 1.5)  # lane y 0..6, bay x 9.58..10.42, y 6..7.5
    out.append(_scene("bay-0.84", (0, 0, 20, 8.5), bay, SMALL, Pose(7.5, 3.0, 0.0), Pose(10.0, 6.9, math.pi / 2),
                      note="perpendicular bay 0.84 m wide, 1.5 m deep, for a 0.6 m wide body; nose in"))
    out.append(_scene("bay-0.84-out", (0, 0, 20, 8.5), bay, SMALL, Pose(7.5, 3.0, 0.0),
                      Pose(10.0, 6.9, -math.pi / 2),
                      note="the same bay, the goal facing the lane: the body must reverse in"))
    curb = shapely.box(0, 0, 20, 0.3)
    parked = (shapely.box(6.0, 0.35, 8.0, 1.0), shapely.box(10.2, 0.35, 12.2, 1.0))  # a 2.2 m slot between them
    out.append(_scene("parallel-2.2", (0, 0, 20, 6), (curb, *parked), SMALL, Pose(2.0, 2.5, 0.0),
                      Pose(9.1, 0.7, 0.0), note="parallel slot 2.2 m long, 0.7 m deep, for a 1.0 x 0.6 m body"))
    rocks = (shapely.box(5, 7, 7, 9), shapely.box(14, 7.5, 16, 9.5), shapely.box(9, 0, 11, 0.8))
    out.append(_scene("open-0", (0, 0, 20, 10), rocks, SMALL, Pose(2, 2, 0), Pose(17, 4, 0.5),
                      note="obstacles off the way: the obstacle-free Reeds-Shepp path is free"))
    out.append(_scene("open-1", (0, 0, 20, 10), rocks, SMALL, Pose(3, 4, math.pi / 2), Pose(12, 4, -math.pi / 2),
                      note="obstacles off the way: the obstacle-free Reeds-Shepp path is free"))
    return out


def _bench_mr_all() -> list[Scene]:
    from starplanner.suites.benchmr import bench_mr_scenes

    return bench_mr_scenes()
