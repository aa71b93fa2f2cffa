"""`hard-forward`, `hard-racks` and `hard-clutter`: a forward-only car behind a wall, warehouse racks, dense clutter."""

from __future__ import annotations

import dataclasses
import math
from functools import lru_cache

import numpy as np
import shapely

from starplanner.collision import CollisionChecker
from starplanner.geometry import Pose, SceneError, Vehicle
from starplanner.suites.drawing import _DEG, Drawn, Seed, _draw, _keep, _pose, _scale, chain, vehicle_label
from starplanner.suites.generators import random_convex, random_nonconvex
from starplanner.suites.vehicles import SMALL
from starplanner.world import World


def forward_scene(seed: Seed, vehicle: Vehicle, name: str | None = None) -> Drawn:
    """A vehicle that cannot reverse, the goal behind a wall that stops short of the room's sides.

    Parameters
    ----------
    seed : int or numpy.random.Generator
        Fixes the wall's extent and the two poses (each 1 to 3 m, scaled, from the wall, headings anywhere).
    vehicle : Vehicle
        The body and radius; it is used with `can_reverse=False`. The room is 24 x 20 m times `_scale(vehicle)`.
    name : str, optional
        The scene's name.

    Returns
    -------
    Drawn
        The witness is Dubins pieces: to a pose beside one end of the wall heading past it, round the end, and to
        the goal.
    """
    v = dataclasses.replace(vehicle, can_reverse=False)
    k = _scale(v)
    L, W, R = v.length, v.width, v.turning_radius
    bounds = (0.0, 0.0, 24.0 * k, 20.0 * k)
    t = 0.5 * L
    x_w = 12.0 * k
    turn = max(R, t / 2 + W / 2 + 0.1 * k)  # the radius of the half turn round the wall's end
    label = name or f"forward-{vehicle_label(vehicle)}"

    def attempt(rng: np.random.Generator) -> Drawn | None:
        y0, y1 = rng.uniform(0.2, 0.35) * bounds[3], rng.uniform(0.65, 0.8) * bounds[3]
        wall = shapely.box(x_w - t / 2, y0, x_w + t / 2, y1)
        start = _pose((x_w - t / 2 - rng.uniform(1.0, 3.0) * k, rng.uniform(y0 + L, y1 - L)),
                      rng.uniform(-math.pi, math.pi))
        goal = _pose((x_w + t / 2 + rng.uniform(1.0, 3.0) * k, rng.uniform(y0 + L, y1 - L)),
                     rng.uniform(-math.pi, math.pi))
        top = rng.uniform() < 0.5
        m = L / 2 + 0.1 * k
        if top:
            a, b = _pose((x_w - turn, y1 + m), math.pi / 2), _pose((x_w + turn, y1 + m), -math.pi / 2)
        else:
            a, b = _pose((x_w - turn, y0 - m), -math.pi / 2), _pose((x_w + turn, y0 - m), math.pi / 2)
        note = (f"a vehicle that cannot reverse ({L:g} x {W:g} m, R = {R:g}); the goal is behind a wall "
                f"{y1 - y0:.1f} m long that stops {y0:.1f} and {bounds[3] - y1:.1f} m short of the room's sides; start "
                f"heading {math.degrees(start.theta):.0f} deg, goal {math.degrees(goal.theta):.0f} deg; witness: "
                f"Dubins pieces round the wall's {'upper' if top else 'lower'} end")
        return _keep(label, bounds, [wall], v, start, goal, note, lambda: chain(v, [start, a, b, goal]))

    return _draw(label, seed, attempt)


@lru_cache(maxsize=8)
def aisle_turn_width(vehicle: Vehicle, tol: float = 1e-3) -> float:
    """The least width (m) of two perpendicular aisles of equal width in which the vehicle turns from one into the
    other on a centred quarter arc of radius R, by bisection with the exact sweep.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    tol : float
        Bisection tolerance (m).

    Returns
    -------
    float
        The width w: an aisle along x (racks on both sides) ends at a cross aisle along y, both w wide, the cross
        aisle's far side a wall; the path runs on the aisle's centre line, turns on the arc of radius R that ends
        on the cross aisle's centre line, and goes on along it; w is the least width at which
        `CollisionChecker.first_collision` finds that path free. It is what a vehicle needs for a turn between
        aisles without cusps on centre lines; a planner may cut the corner and need less.
    """
    R, L = vehicle.turning_radius, vehicle.length
    big = 10.0 * (R + L)

    def free(w: float) -> bool:
        xe = 0.0  # the racks end at x = 0; the aisle is y in [0, w], the cross aisle x in [0, w]
        racks = (shapely.box(-big, w, xe, big), shapely.box(-big, -big, xe, 0.0),
                 shapely.box(xe + w, -big, xe + w + 1.0, big))
        world = World((-big, -big, big, big), racks, vehicle)
        xc = xe + w / 2
        a = Pose(xc - R - 2 * L, w / 2, 0.0)
        b = Pose(xc, w / 2 + R + 2 * L, math.pi / 2)
        return CollisionChecker(world).first_collision(chain(vehicle, [a, Pose(xc - R, w / 2, 0.0),
                                                                       Pose(xc, w / 2 + R, math.pi / 2), b])) is None

    lo, hi = vehicle.width, 2 * R + 2 * L
    if not free(hi):
        raise SceneError("aisle_turn_width: no width up to 2R + 2L lets the centred quarter turn through")
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if free(mid) else (mid, hi)
    return hi


def racks_scene(seed: Seed, vehicle: Vehicle, factor: float, name: str | None = None) -> Drawn:
    """Four rows of racks with aisles `factor` times `aisle_turn_width(vehicle)`; start and goal in different
    aisles at least two apart.

    Parameters
    ----------
    seed : int or numpy.random.Generator
        Fixes which aisles, where along them and the headings (the goal faces back the way the start faces).
    vehicle : Vehicle
        The vehicle; racks are 12 m long and 0.8 m deep times `_scale(vehicle)`.
    factor : float
        Aisle width over the width a centred quarter turn needs (1.05 and 1.25 in the suite).
    name : str, optional
        The scene's name.

    Returns
    -------
    Drawn
        Five aisles (between and outside the four racks) and a cross aisle of the same width at each end; the
        witness runs along the start's aisle to the cross aisle it faces, turns into it on a centred quarter arc,
        and turns into the goal's aisle the same way.
    """
    k = _scale(vehicle)
    L, W, R = vehicle.length, vehicle.width, vehicle.turning_radius
    a = factor * aisle_turn_width(vehicle)
    rack_len, rack_d = 12.0 * k, 0.8 * k
    racks = [shapely.box(a, a + i * (rack_d + a), a + rack_len, a + i * (rack_d + a) + rack_d) for i in range(4)]
    bounds = (0.0, 0.0, rack_len + 2 * a, 4 * rack_d + 5 * a)
    centres = [a / 2 + i * (rack_d + a) for i in range(5)]
    label = name or f"racks-{vehicle_label(vehicle)}-x{factor:g}"
    pairs = [(i, j) for i in range(5) for j in range(5) if abs(centres[i] - centres[j]) >= 2 * R + 0.5 * L]

    def attempt(rng: np.random.Generator) -> Drawn | None:
        i, j = pairs[int(rng.integers(len(pairs)))]
        east = rng.uniform() < 0.5
        h = 0.0 if east else math.pi
        xc = a + rack_len + a / 2 if east else a / 2
        d = 1.0 if east else -1.0
        lane = (a - W) / 4
        xs = xc - d * rng.uniform(R + 2 * L, rack_len - L)
        xg = xc - d * rng.uniform(R + 2 * L, rack_len - L)
        start = _pose((xs, centres[i] + rng.uniform(-lane, lane)), h + rng.uniform(-3 * _DEG, 3 * _DEG))
        goal = _pose((xg, centres[j] + rng.uniform(-lane, lane)), h + math.pi + rng.uniform(-3 * _DEG, 3 * _DEG))
        up = 1.0 if centres[j] > centres[i] else -1.0
        e1 = _pose((xc - d * R, centres[i]), h)
        e2 = _pose((xc, centres[i] + up * R), up * math.pi / 2)
        e3 = _pose((xc, centres[j] - up * R), up * math.pi / 2)
        e4 = _pose((xc - d * R, centres[j]), h + math.pi)
        note = (f"four rows of racks {rack_len:g} m long, aisles {a:.3f} m wide = {factor:g} x the "
                f"{aisle_turn_width(vehicle):.3f} m a centred quarter turn of radius R needs (the body is {W:g} m "
                f"wide); start in aisle {i}, goal in aisle {j} facing the other way; witness: along the aisle, "
                f"centred quarter arcs through the {'east' if east else 'west'} cross aisle")
        return _keep(label, bounds, racks, vehicle, start, goal, note,
                     lambda: chain(vehicle, [start, e1, e2, e3, e4, goal]))

    return _draw(label, seed, attempt)


def clutter_scene(seed: Seed, vehicle: Vehicle = SMALL, n_obstacles: int | None = None, name: str | None = None
                  ) -> Drawn:
    """Many random convex and non-convex polygons (L, U and comb shapes), start and goal in opposite corners.

    Parameters
    ----------
    seed : int or numpy.random.Generator
        Fixes everything.
    vehicle : Vehicle
        The vehicle; the room is 30 m square times `_scale(vehicle)`; polygons 2.4 to 5.6 m across (scaled).
    n_obstacles : int, optional
        How many polygons (default: 34 to 40, drawn).
    name : str, optional
        The scene's name.

    Returns
    -------
    Drawn
        The witness is drawn first: Reeds-Shepp pieces (Dubins if the vehicle cannot reverse) from the start
        through two random poses to the goal. Polygons (half of the draws non-convex) are then placed at random
        where they stay a quarter of the body's width clear of the witness's swept body and of each other, until
        there are `n_obstacles` of them.
    """
    k = _scale(vehicle)
    size = 30.0 * k
    W = vehicle.width
    bounds = (0.0, 0.0, size, size)
    label = name or f"clutter-{vehicle_label(vehicle)}"
    empty = CollisionChecker(World(bounds, (), vehicle))

    def attempt(rng: np.random.Generator) -> Drawn | None:
        count = int(rng.integers(34, 41)) if n_obstacles is None else n_obstacles
        corner = rng.integers(4)
        lo, hi = 0.05 * size, 0.22 * size
        sx, sy = rng.uniform(lo, hi, 2)
        gx, gy = size - rng.uniform(lo, hi, 2)
        if corner % 2:
            sx, gx = size - sx, size - gx
        if corner >= 2:
            sy, gy = size - sy, size - gy
        start = _pose((sx, sy), rng.uniform(-math.pi, math.pi))
        goal = _pose((gx, gy), rng.uniform(-math.pi, math.pi))
        vias = [_pose(rng.uniform(0.25, 0.75, 2) * size, rng.uniform(-math.pi, math.pi)) for _ in range(2)]
        witness = chain(vehicle, [start, *vias, goal])
        if empty.first_collision(witness) is not None:
            return None
        hulls, _, _ = empty.sweep_hulls(witness)
        corridor = shapely.union_all(shapely.convex_hull(shapely.multipoints(hulls))).buffer(0.25 * W)
        shapely.prepare(corridor)
        placed: list[shapely.Polygon] = []
        for _ in range(40 * count):
            if len(placed) >= count:
                break
            c = rng.uniform(0.03, 0.97, 2) * size
            r = rng.uniform(1.2, 2.8) * k
            poly = (random_nonconvex(rng, c, 2 * r) if rng.uniform() < 0.5
                    else random_convex(rng, c, r, int(rng.integers(3, 8))))
            if not poly.is_valid or poly.area <= 0 or not shapely.box(*bounds).contains(poly):
                continue
            if corridor.intersects(poly) or any(poly.distance(p) < 0.25 * W for p in placed):
                continue
            placed.append(poly)
        if len(placed) < count:
            return None
        nonconvex = sum(1 for p in placed if p.area < 0.999 * p.convex_hull.area)
        note = (f"{count} random polygons ({nonconvex} non-convex: L, U and comb shapes) in a {size:g} m square, "
                f"each at least {0.25 * W:g} m from the others and from a witness drawn first (Reeds-Shepp pieces "
                f"through two random poses); start and goal in opposite corners, {start.distance(goal):.1f} m apart")
        return _keep(label, bounds, placed, vehicle, start, goal, note, witness)

    return _draw(label, seed, attempt)
