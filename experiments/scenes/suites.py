"""Scene suites for the comparative studies: seeded generators and the paper's scene files.

`suite(name, n)` returns up to n scenes. Every scene is a valid `Scene` (start and goal footprints free).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import shapely

from experiments.scenes.generators import random_scene
from starplanner.scene import Pose, Scene, SceneError, Vehicle, load_scene

HERE = Path(__file__).resolve().parent
SMALL = Vehicle(1.0, 0.6, 1.0)  # the paper-sized test vehicle
CAR = Vehicle(4.2, 1.8, 4.5)  # a passenger car: 4.2 x 1.8 m, 4.5 m minimum turning radius


def paper(n: int) -> list[Scene]:
    return [load_scene(HERE / "fig9.json"), load_scene(HERE / "three_polygons.json")][:n]


def _random(n: int, n_obstacles: int, nonconvex: float, tag: str, base: int) -> list[Scene]:
    out, seed = [], base
    while len(out) < n and seed < base + 50 * n + 50:
        try:
            s = random_scene(seed, n_obstacles=n_obstacles, nonconvex=nonconvex)
            out.append(s.replace(name=f"{tag}-{seed - base}"))
        except SceneError:
            pass
        seed += 1
    return out


def random_sparse(n: int) -> list[Scene]:
    return _random(n, 4, 0.0, "sparse", 1000)


def random_medium(n: int) -> list[Scene]:
    return _random(n, 8, 0.0, "medium", 2000)


def random_dense(n: int) -> list[Scene]:
    return _random(n, 14, 0.0, "dense", 3000)


def nonconvex(n: int) -> list[Scene]:
    return _random(n, 5, 1.0, "nonconvex", 4000)


def narrow(n: int) -> list[Scene]:
    """A wall across a 30 x 12 m room with one gap, from wide down to just above the vehicle's width."""
    widths = [3.0, 2.0, 1.4, 1.0, 0.8, 0.7]
    out = []
    for w in widths[:n] if n < len(widths) else widths:
        lo, hi = 6.0 - w / 2, 6.0 + w / 2
        obstacles = (shapely.box(14.5, 0, 15.5, lo), shapely.box(14.5, hi, 15.5, 12))
        out.append(Scene.build(f"narrow-{w:g}m", (0, 0, 30, 12), obstacles, SMALL, Pose(3, 6, 0), Pose(27, 6, 0),
                         note=f"gap {w:g} m wide for a vehicle {SMALL.width:g} m wide"))
    return out[:n]


def _parked(x: float, y: float, heading: float) -> shapely.Polygon:
    """A parked car's outline (4.4 x 1.9 m) centred at (x, y)."""
    b = shapely.box(-2.2, -0.95, 2.2, 0.95)
    return shapely.affinity.translate(shapely.affinity.rotate(b, heading, origin=(0, 0)), x, y)


def parking(n: int) -> list[Scene]:
    """Perpendicular bays off a lane and parallel slots along a curb; goals face against the approach."""
    out = []
    # perpendicular: bays 3 m wide and 5.5 m deep above a 7 m lane; one bay free
    bays = [_parked(3.0 * i + 1.5, 17.25, 90) for i in range(10) if i != 5]
    wall = shapely.box(0, 20, 30, 21)
    for label, th in (("in", 90.0), ("out", -90.0)):  # nose in (drive forward in) or nose out (reverse in)
        out.append(Scene.build(f"perpendicular-{label}", (0, 0, 30, 21), tuple(bays) + (wall,), CAR,
                         Pose(4.0, 8.0, 0.0), Pose(16.5, 17.25, math.radians(th)),
                         note="free bay between parked cars; 'out' faces the lane, so the car must reverse in"))
    # parallel: a curb at y = 0..1, parked cars with an 11.2 m slot between them, lane above
    curb = shapely.box(0, 0, 40, 1.0)
    cars = (_parked(6.0, 2.1, 0), _parked(21.6, 2.1, 0), _parked(27.7, 2.1, 0))
    for label, th in (("forward", 0.0), ("reversed", 180.0)):
        out.append(Scene.build(f"parallel-{label}", (0, 0, 40, 14), (curb, *cars), CAR, Pose(3.0, 8.5, 0.0),
                         Pose(13.8, 2.45, math.radians(th)),
                         note="11.2 m slot along a curb; 'reversed' faces against the approach"))
    return out[:n]


def bugtrap(n: int) -> list[Scene]:
    """A U-shaped trap: the start is inside, facing its closed end; the goal is behind it."""
    u = shapely.Polygon([(8, 4), (20, 4), (20, 16), (8, 16), (8, 14.5), (18.5, 14.5), (18.5, 5.5), (8, 5.5)])
    scenes = [
        Scene.build("bugtrap", (0, 0, 28, 20), (u,), SMALL, Pose(14, 10, 0), Pose(24, 10, 0),
              note="start inside the trap facing its closed end"),
        Scene.build("bugtrap-reversed", (0, 0, 28, 20), (u,), SMALL, Pose(14, 10, math.pi), Pose(24, 10, math.pi),
              note="start facing the opening, goal facing back towards the trap"),
    ]
    return scenes[:n]


def warehouse(n: int) -> list[Scene]:
    """Rows of shelves with 2.4 m aisles; start and goal in different aisles."""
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
    out = [Scene.build(f"warehouse-{k}", (0, 0, 36, 20), shelves, SMALL, Pose(*a), Pose(*b), note="aisle to aisle")
           for k, (a, b) in enumerate(queries)]
    return out[:n]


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


def reverse(n: int) -> list[Scene]:
    """Ends facing against PS, where driving a leg of PS in reverse pays: goals facing out of a bay (the
    vehicle must arrive reversing), starts facing the closed end of a corridor, and both at once."""
    out = []
    for w in (1.6, 2.2, 3.0):
        for depth in (2.5, 4.0):
            out.append(Scene.build(f"bay-out-{w:g}x{depth:g}", (0, 0, 20, 7 + depth), _bay(w, depth), SMALL,
                             Pose(2, 3, 0), Pose(10, 6 + depth - 0.9, -math.pi / 2),
                             note=f"bay {w:g} m wide, {depth:g} m deep; the goal faces out of it"))
    for w in (1.6, 2.2, 3.0):
        out.append(Scene.build(f"dead-end-{w:g}", (0, 0, 20, 12), _dead_end(w, False), SMALL, Pose(4, 9.6, math.pi / 2),
                         Pose(16, 3, 0), note=f"corridor {w:g} m wide; the start faces its closed end"))
    for w in (1.6, 2.2):
        out.append(Scene.build(f"dead-end-bend-{w:g}", (0, 0, 20, 14), _dead_end(w, True), SMALL, Pose(8.1, 9, 0),
                         Pose(16, 3, 0), note=f"corridor {w:g} m wide turning right; the start faces its end"))
    walls = (shapely.box(0, 6, 2.9, 12), shapely.box(5.1, 6, 11.7, 12), shapely.box(13.9, 6, 20, 12),
             shapely.box(2.9, 10.5, 5.1, 12), shapely.box(11.7, 10.5, 13.9, 12))  # two 2.2 m pockets
    out.append(Scene.build("dead-end-to-bay", (0, 0, 20, 12), walls, SMALL, Pose(4, 9.6, math.pi / 2),
                     Pose(12.8, 9.6, -math.pi / 2),
                     note="start facing a corridor's closed end, goal facing out of a bay: both ends against PS"))
    return out[:n]


def tight(n: int) -> list[Scene]:
    """Scenes a new user tried on `star` (issue 16), built to the issue's description (it prints no
    coordinates): a perpendicular bay 0.84 m wide for the 1.0 x 0.6 m body (R = 1) entered from the lane, a
    parallel slot 2.2 m long along a curb, two open scenes whose obstacle-free Reeds-Shepp path is free, and
    `dense-0` of the study."""
    out = []
    bay = _bay(0.84, 1.5)  # lane y 0..6, bay x 9.58..10.42, y 6..7.5
    out.append(Scene.build("bay-0.84", (0, 0, 20, 8.5), bay, SMALL, Pose(7.5, 3.0, 0.0), Pose(10.0, 6.9, math.pi / 2),
                     note="perpendicular bay 0.84 m wide, 1.5 m deep, for a 0.6 m wide body; nose in"))
    out.append(Scene.build("bay-0.84-out", (0, 0, 20, 8.5), bay, SMALL, Pose(7.5, 3.0, 0.0),
                     Pose(10.0, 6.9, -math.pi / 2),
                     note="the same bay, the goal facing the lane: the body must reverse in"))
    curb = shapely.box(0, 0, 20, 0.3)
    parked = (shapely.box(6.0, 0.35, 8.0, 1.0), shapely.box(10.2, 0.35, 12.2, 1.0))  # a 2.2 m slot between them
    out.append(Scene.build("parallel-2.2", (0, 0, 20, 6), (curb, *parked), SMALL, Pose(2.0, 2.5, 0.0),
                     Pose(9.1, 0.7, 0.0), note="parallel slot 2.2 m long, 0.7 m deep, for a 1.0 x 0.6 m body"))
    rocks = (shapely.box(5, 7, 7, 9), shapely.box(14, 7.5, 16, 9.5), shapely.box(9, 0, 11, 0.8))
    out.append(Scene.build("open-0", (0, 0, 20, 10), rocks, SMALL, Pose(2, 2, 0), Pose(17, 4, 0.5),
                     note="obstacles off the way: the obstacle-free Reeds-Shepp path is free"))
    out.append(Scene.build("open-1", (0, 0, 20, 10), rocks, SMALL, Pose(3, 4, math.pi / 2), Pose(12, 4, -math.pi / 2),
                     note="obstacles off the way: the obstacle-free Reeds-Shepp path is free"))
    out.extend(random_dense(1))
    return out[:n]


SUITES: dict[str, Callable[[int], list[Scene]]] = {
    "paper": paper, "random-sparse": random_sparse, "random-medium": random_medium, "random-dense": random_dense,
    "nonconvex": nonconvex, "narrow": narrow, "parking": parking, "bugtrap": bugtrap, "warehouse": warehouse,
    "reverse": reverse, "tight": tight,
}


SUITE_NAMES = (*SUITES, "bench-mr")  # every suite `suite` knows


def suite(name: str, n: int) -> list[Scene]:
    if name == "bench-mr":
        from experiments.scenes.benchmr import bench_mr_scenes

        return bench_mr_scenes()[: n if n > 0 else None]
    if name not in SUITES:
        raise KeyError(f"unknown suite {name!r}; known: {', '.join(SUITES)}")
    return SUITES[name](n)
