"""The `hard` suite family: scenes that need planning.

Every scene here is built so that (1) its direct path (the obstacle-free shortest Reeds-Shepp path, Dubins for a
vehicle that cannot reverse) collides, and (2) it is solvable: each generator builds, from the geometry alone,
a *witness* path from start to goal (Reeds-Shepp or Dubins pieces through waypoints the geometry dictates, or the
exact S-manoeuvre of `slot.py`) and keeps a draw only when the shared checker finds the witness free. A draw
failing either test is redrawn from the same random stream, so a seed fixes the scene. The witness is no
planner's answer and no planner chose the scenes; it only proves that every scene can be solved.

Families (one suite each; every generator takes an integer seed or a numpy Generator):

- `hard-gaps`: a gap of body width + 10 to 40 cm in a straight wall across the room, start and goal a few metres
  off the gap's axis with headings 30 to 135 deg off it (`gap_scene`);
- `hard-diagonal`: the same gaps in walls tilted 30, 45 and 60 deg, and a 45 deg wall with open ends that can be
  driven round (`gap_scene`);
- `hard-bays`: perpendicular and 45 deg bays off a lane, nose in and reverse in, both vehicles, from generous down
  to 5 cm wider than the body (`bay_scene`);
- `hard-parallel`: parallel slots 1.05, 1.1, 1.25 and 1.5 times the tightest slot of `slot.py`, both vehicles
  (`parallel_scene`);
- `hard-deadends`: corridors with a closed end, the start facing the end or the goal at the end facing out
  (`dead_end_scene`);
- `hard-forward`: a forward-only vehicle with the goal behind a wall it must loop round (`forward_scene`);
- `hard-racks`: warehouse racks whose aisles are 1.05 or 1.25 times the width the vehicle needs for a centred
  quarter turn between aisles (`aisle_turn_width`), start and goal in different aisles (`racks_scene`);
- `hard-clutter`: 34 to 40 random convex and non-convex polygons, start and goal far apart (`clutter_scene`).

The committed instances use the fixed seeds of the `_SPECS` tables below (`hard_seeds()` lists them); the
`heldout` family (`heldout.py`) draws the same generators with seeds reserved for evaluation. Distances scale with
the vehicle (`_scale`: 1 for SMALL, R/2 for CAR), so the two vehicles meet the same scene at their own size.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache, lru_cache

import numpy as np
import shapely

from experiments.scenes.direct import direct_free
from experiments.scenes.generators import random_convex, random_nonconvex
from experiments.scenes.slot import tightest_parallel_slot
from experiments.scenes.vehicles import CAR, SMALL
from starplanner.collision import CollisionChecker
from starplanner.geometry import Pose, SceneError, Vehicle, wrap_angle
from starplanner.path import Path, arc
from starplanner.scene import Scene
from starplanner.steering import shortest_path
from starplanner.world import World

Seed = int | np.random.Generator
MAX_TRIES = 400  # draws a generator makes before it gives up (SceneError)


@dataclass(frozen=True)
class Drawn:
    """A generated scene with its witness.

    Attributes
    ----------
    scene : Scene
        The scene (its direct path collides).
    witness : Path
        A collision-free path from start to goal, built from the scene's geometry (it proves the scene solvable).
    seed : int or None
        The integer seed it was drawn with (None when drawn from a Generator).
    """

    scene: Scene
    witness: Path
    seed: int | None = None


def _scene(name: str, bounds, obstacles, vehicle: Vehicle, start: Pose, goal: Pose, note: str) -> Scene:
    """The one place this module constructs a Scene (validated: start and goal footprints free), as its scene file
    gives it back: a heading in radians that no degree value in a file reaches exactly moves to the nearest one
    that does (by an ulp), so that an exported scene reruns exactly."""
    return Scene.build(name, tuple(bounds), tuple(obstacles), vehicle, start, goal, note).file_form()


def _rng(seed: Seed) -> np.random.Generator:
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def _seed_of(seed: Seed) -> int | None:
    return None if isinstance(seed, np.random.Generator) else int(seed)


def _scale(vehicle: Vehicle) -> float:
    """How much larger a scene is drawn for this vehicle: 1 for SMALL (R = 1), R / 2 for CAR."""
    return max(1.0, vehicle.turning_radius / 2)


def vehicle_label(vehicle: Vehicle) -> str:
    """The vehicle as scene names give it.

    Parameters
    ----------
    vehicle : Vehicle
        Any vehicle.

    Returns
    -------
    str
        `small` or `car` for SMALL's and CAR's sizes, else `LxWrR`; `-fwd` appended if it cannot reverse.
    """
    size = (vehicle.length, vehicle.width, vehicle.turning_radius)
    names = {(v.length, v.width, v.turning_radius): label for v, label in ((SMALL, "small"), (CAR, "car"))}
    base = names.get(size, f"{vehicle.length:g}x{vehicle.width:g}r{vehicle.turning_radius:g}")
    return base if vehicle.can_reverse else f"{base}-fwd"


def chain(vehicle: Vehicle, poses: Sequence[Pose]) -> Path:
    """The shortest obstacle-free paths (Reeds-Shepp, Dubins when the vehicle cannot reverse) between consecutive
    poses, joined into one path.

    Parameters
    ----------
    vehicle : Vehicle
        Gives the turning radius and whether reversing is allowed.
    poses : sequence of Pose
        Start, waypoints, goal.

    Returns
    -------
    Path
        Continuous (each word verifiably reaches its end pose) and within the curvature bound; no collision
        check is made here.
    """
    R = vehicle.turning_radius
    prims = []
    for a, b in zip(poses, poses[1:], strict=False):
        piece = shortest_path(a, b, R, vehicle.can_reverse)
        prims.extend(p for p in piece.primitives if p.length > 0)
    return Path(prims)


def _keep(name: str, bounds, obstacles, vehicle: Vehicle, start: Pose, goal: Pose, note: str,
          witness: Path | Callable[[], Path]) -> Drawn | None:
    """The draw as a Drawn, or None when it is no scene (a footprint not free), its direct path is free, or its
    witness collides."""
    try:
        scene = _scene(name, bounds, obstacles, vehicle, start, goal, note)
    except SceneError:
        return None
    if direct_free(scene):
        return None
    path = witness() if callable(witness) else witness
    if CollisionChecker.of(scene).first_collision(path) is not None:
        return None
    return Drawn(scene, path)


def _draw(what: str, seed: Seed, attempt: Callable[[np.random.Generator], Drawn | None]) -> Drawn:
    rng = _rng(seed)
    for _ in range(MAX_TRIES):
        drawn = attempt(rng)
        if drawn is not None:
            return dataclasses.replace(drawn, seed=_seed_of(seed))
    raise SceneError(f"{what}: no draw with a colliding direct path and a free witness in {MAX_TRIES} tries "
                     f"(seed {_seed_of(seed)})")


def _polygons(geom) -> list[shapely.Polygon]:
    if geom.is_empty:
        return []
    if isinstance(geom, shapely.Polygon):
        return [geom]
    return [g for g in geom.geoms if isinstance(g, shapely.Polygon) and g.area > 1e-9]


def _unit(angle: float) -> np.ndarray:
    return np.array([math.cos(angle), math.sin(angle)])


def _pose(xy, theta: float) -> Pose:
    return Pose(float(xy[0]), float(xy[1]), wrap_angle(float(theta)))


def _off(rng: np.random.Generator, lo: float, hi: float) -> float:
    """A heading offset of lo..hi (rad) either way."""
    return float(rng.choice([-1.0, 1.0]) * rng.uniform(lo, hi))


def _deg(angle: float) -> str:
    """An angle (rad) in whole-ish degrees, for names and notes."""
    return f"{round(math.degrees(angle), 6):g}"


_DEG = math.pi / 180  # one degree, in radians: the draws' ranges below are written as multiples of it


# -- gaps in straight and diagonal walls ----------------------------------------------------------------------

def gap_world(vehicle: Vehicle, width: float, tilt: float, bounds, thickness: float | None = None,
              wall_length: float | None = None) -> tuple[list[shapely.Polygon], np.ndarray, np.ndarray]:
    """A wall through the centre of `bounds` with one gap `width` wide at the centre.

    Parameters
    ----------
    vehicle : Vehicle
        Sets the default thickness (half a body length).
    width : float
        The gap's width (m).
    tilt : float
        The wall's tilt (rad) from the room's y axis: 0 is a wall across the room's x direction; the gap's axis
        (the wall's normal) is at `tilt` from the x axis.
    bounds : tuple
        The room.
    thickness : float, optional
        The wall's thickness (m).
    wall_length : float, optional
        The wall's length (m); by default it runs to the bounds (the gap is the only way through).

    Returns
    -------
    tuple
        (wall polygons, the gap's centre, the axis direction as a unit vector).
    """
    t = 0.5 * vehicle.length if thickness is None else thickness
    x0, y0, x1, y1 = bounds
    c = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
    n = _unit(tilt)
    u = _unit(tilt + math.pi / 2)
    half = (wall_length / 2) if wall_length is not None else 2 * max(x1 - x0, y1 - y0)
    corners = [c + s * half * u + r * (t / 2) * n for s, r in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    wall = shapely.Polygon(corners).intersection(shapely.box(*bounds))
    cut = shapely.Polygon([c + s * (width / 2) * u + r * t * n for s, r in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
    return _polygons(wall.difference(cut)), c, n


def gap_scene(seed: Seed, width: float, vehicle: Vehicle = SMALL, tilt: float = 0.0, open_ends: bool = False,
              name: str | None = None) -> Drawn:
    """A room split by a wall with one gap; start and goal on either side, off the gap's axis.

    Parameters
    ----------
    seed : int or numpy.random.Generator
        Fixes the offsets and headings.
    width : float
        The gap's width (m), e.g. the body's width + 0.1 to 0.4 m.
    vehicle : Vehicle
        The vehicle; the room is 32 x 24 m times `_scale(vehicle)`.
    tilt : float
        The wall's tilt (rad) from the room's y axis: 0 a wall straight across, the gap's axis along x.
    open_ends : bool
        A wall 40% of the room's diagonal long, with room to drive round either end, instead of one running to the
        bounds.
    name : str, optional
        The scene's name (default from the parameters).

    Returns
    -------
    Drawn
        Start and goal 3 to 6 m (scaled) back from the wall on its two sides, displaced 2 to 4 m (scaled) along it
        from the gap's axis, with headings 30 to 135 deg off the axis; the witness drives to a pose on the axis in
        front of the gap, straight through, and on to the goal.
    """
    k = _scale(vehicle)
    bounds = (0.0, 0.0, 32.0 * k, 24.0 * k)
    length = 0.4 * math.hypot(bounds[2], bounds[3]) if open_ends else None
    walls, c, n = gap_world(vehicle, width, tilt, bounds, wall_length=length)
    u = _unit(tilt + math.pi / 2)
    t = 0.5 * vehicle.length
    L, W = vehicle.length, vehicle.width
    kind = "straight" if tilt == 0 else f"diagonal (tilted {_deg(tilt)} deg from across the room)"
    label = name or (f"gap-{vehicle_label(vehicle)}-{width:g}m" if tilt == 0 else
                     f"gap-diag{_deg(tilt)}-{vehicle_label(vehicle)}-{width:g}m" + ("-open" if open_ends else ""))
    approach = t / 2 + L / 2 + 0.5 * k + vehicle.turning_radius  # on the axis, clear of the wall, room to align

    def attempt(rng: np.random.Generator) -> Drawn | None:
        e_s, e_g = rng.uniform(3.0, 6.0, 2) * k
        d_s, d_g = rng.uniform(2.0, 4.0, 2) * k * rng.choice([-1.0, 1.0], 2)
        h_s, h_g = _off(rng, 30 * _DEG, 135 * _DEG), _off(rng, 30 * _DEG, 135 * _DEG)
        start = _pose(c - e_s * n + d_s * u, tilt + h_s)
        goal = _pose(c + e_g * n + d_g * u, tilt + h_g)
        before, after = _pose(c - approach * n, tilt), _pose(c + approach * n, tilt)
        ends = (" with open ends, 40% of the room's diagonal long, that can be driven round" if open_ends
                else " running to the bounds, so the gap is the only way through")
        note = (f"a {width:g} m gap ({100 * (width - W):.0f} cm wider than the {W:g} m body) in a {kind} wall "
                f"{t:g} m thick{ends}; start {abs(d_s):.1f} m and goal {abs(d_g):.1f} m off the gap's axis "
                f"({e_s:.1f} and {e_g:.1f} m from the wall), headings {math.degrees(h_s):.0f} and "
                f"{math.degrees(h_g):.0f} deg off the axis; witness: to the axis, straight through, to the goal")
        return _keep(label, bounds, walls, vehicle, start, goal, note,
                     lambda: chain(vehicle, [start, before, after, goal]))

    return _draw(label, seed, attempt)


# -- bays and dead ends: pockets off a lane or a yard ---------------------------------------------------------

def _pocket_mass(extent_x: float, face_y: float, top: float, x_mouth: float, angle: float, width: float,
                 depth: float) -> list[shapely.Polygon]:
    """The solid block y in [face_y, top] with a pocket `width` wide cut into it along the axis at `angle` from
    the x axis through (x_mouth, face_y), reaching `depth` along the axis from that point."""
    a, p = _unit(angle), _unit(angle + math.pi / 2)
    f = np.array([x_mouth, face_y])
    back = width * abs(math.cos(angle)) / max(math.sin(angle), 1e-9) + 1.0  # below the face, to cut it cleanly
    pocket = shapely.Polygon([f - back * a - width / 2 * p, f + depth * a - width / 2 * p,
                              f + depth * a + width / 2 * p, f - back * a + width / 2 * p])
    return _polygons(shapely.box(0.0, face_y, extent_x, top).difference(pocket))


def _mouth_distance(vehicle: Vehicle, angle: float, clearance: float) -> float:
    """How far back along the pocket's axis from its mouth point the tracking point must be for the body, aligned
    with the axis, to lie wholly below the face (by `clearance`)."""
    L, W = vehicle.length, vehicle.width
    s = math.sin(angle)
    return (L / 2 * s + W / 2 * abs(math.cos(angle)) + clearance) / s


def bay_scene(seed: Seed, vehicle: Vehicle, width: float, angle: float = math.pi / 2, reverse_in: bool = False,
              name: str | None = None) -> Drawn:
    """One free bay off a lane: a pocket `width` wide in the solid row above the lane, at `angle` to it.

    Parameters
    ----------
    seed : int or numpy.random.Generator
        Fixes the start (anywhere in the lane at least 2R + L from the bay, heading along the lane either way
        +-30 deg).
    vehicle : Vehicle
        The vehicle; the lane is 24 m long times `_scale(vehicle)`, wide enough for the witness's single arc.
    width : float
        The bay's width (m), from generous down to a few cm above the body's width.
    angle : float
        The bay's axis against the lane (rad; pi/2 perpendicular, pi/4 angled).
    reverse_in : bool
        The goal faces the lane: the vehicle must reverse in (else it faces into the bay: nose in).
    name : str, optional
        The scene's name.

    Returns
    -------
    Drawn
        The goal on the bay's axis with its front (nose in) or rear 0.1 L from the bay's end; the witness drives
        along the lane, turns onto the axis with one arc of radius R (driven forward for nose in, in reverse after
        a stop for reverse in) and goes straight in.
    """
    k = _scale(vehicle)
    L, W, R = vehicle.length, vehicle.width, vehicle.turning_radius
    gamma = angle
    square = math.isclose(angle, math.pi / 2)
    depth = 1.25 * L
    dip = math.hypot(L / 2, R + W / 2) - R - W / 2  # how far the outer rear corner swings out in the arc
    clear = 0.05 * L
    q = _mouth_distance(vehicle, gamma, clear)
    lane = q * math.sin(gamma) + R * (1 - math.cos(min(gamma, math.pi - gamma))) + W / 2 + dip + 2 * clear + 0.1 * k
    extent = 24.0 * k
    top = lane + depth * math.sin(gamma) + width + 1.0 * k
    x_mouth = extent / 2
    mass = _pocket_mass(extent, lane, top, x_mouth, gamma, width, depth)
    bounds = (0.0, 0.0, extent, top)
    a = _unit(gamma)
    f = np.array([x_mouth, lane])
    inside = depth - L / 2 - 0.1 * L
    goal_heading = gamma + math.pi if reverse_in else gamma
    goal = _pose(f + inside * a, goal_heading)
    entry = _pose(f - q * a, goal_heading)
    how = "reverse in (the goal faces the lane)" if reverse_in else "nose in"
    kind = "perpendicular" if square else f"{_deg(angle)} deg angled"
    label = name or f"bay{'' if square else _deg(angle)}-{vehicle_label(vehicle)}-{width:g}m-" + (
        "reverse" if reverse_in else "nose")

    def attempt(rng: np.random.Generator) -> Drawn | None:
        # the arc onto the axis: turning the smaller way, from a lane heading of 0 (east) or pi (west)
        turn_to_east = gamma if not reverse_in else math.pi - gamma
        east = turn_to_east < math.pi / 2 or (abs(turn_to_east - math.pi / 2) < 1e-9 and rng.uniform() < 0.5)
        if not reverse_in:  # drive forward onto the axis: the arc driven backwards from the entry
            lane_pose = arc(entry, R * (gamma if east else math.pi - gamma), (1 if east else -1) / R, -1).end
        else:  # reverse onto the axis: the arc driven forwards out of the entry, then run backwards
            turn = (math.pi - gamma) if east else gamma
            lane_pose = arc(entry, R * turn, (1 if east else -1) / R, 1).end
        along = _unit(lane_pose.theta)
        pre = _pose(np.array([lane_pose.x, lane_pose.y]) - L * along, lane_pose.theta)
        side = -along[0]  # the start lies behind the pre pose along the lane
        x = x_mouth + side * rng.uniform(2 * R + 2 * L, extent / 2 - L)
        y = rng.uniform(W / 2 + 0.1 * k, lane - W / 2 - 0.1 * k)
        heading = lane_pose.theta if rng.uniform() < 0.65 else lane_pose.theta + math.pi
        start = _pose((x, y), heading + rng.uniform(-30 * _DEG, 30 * _DEG))
        note = (f"{kind} bay {width:g} m wide ({100 * (width - W):.0f} cm wider than the {W:g} m body), "
                f"{depth:g} m deep, off a lane {lane:.2f} m wide; {how}; start in the lane "
                f"{abs(x - x_mouth):.1f} m from the bay, heading {math.degrees(start.theta):.0f} deg; witness: "
                f"along the lane{' past the bay, a stop,' if reverse_in else ','} one arc of radius R onto the "
                f"bay's axis{' in reverse' if reverse_in else ''}, straight in")
        return _keep(label, bounds, mass, vehicle, start, goal, note,
                     lambda: chain(vehicle, [start, pre, lane_pose, entry, goal]))

    return _draw(label, seed, attempt)


def dead_end_scene(seed: Seed, vehicle: Vehicle, width: float, start_inside: bool, name: str | None = None
                   ) -> Drawn:
    """A corridor with a closed end leaving a yard: the start deep in it facing the end, or the goal at the end
    facing out.

    Parameters
    ----------
    seed : int or numpy.random.Generator
        Fixes the corridor's angle to the yard's wall (60 to 120 deg), where it leaves, and the pose in the yard.
    vehicle : Vehicle
        The vehicle; the yard is 20 x 8 m times `_scale(vehicle)`, the corridor 4 L deep.
    width : float
        The corridor's width (m).
    start_inside : bool
        True: the start is in the corridor facing its closed end and the goal in the yard; False: the start is in
        the yard and the goal at the end facing out (the vehicle must arrive reversing).
    name : str, optional
        The scene's name.

    Returns
    -------
    Drawn
        The witness reverses straight out to a pose clear of the corridor (or drives to one and reverses straight
        in) and joins the yard pose with a Reeds-Shepp path.
    """
    k = _scale(vehicle)
    L, W, R = vehicle.length, vehicle.width, vehicle.turning_radius
    extent, yard = 20.0 * k, 8.0 * k
    depth = 4.0 * L
    mode = "start" if start_inside else "goal"
    label = name or f"deadend-{vehicle_label(vehicle)}-{width:g}m-{mode}-inside"

    def attempt(rng: np.random.Generator) -> Drawn | None:
        gamma = rng.uniform(60 * _DEG, 120 * _DEG)
        top = yard + depth * math.sin(gamma) + width + 1.0 * k
        x_mouth = rng.uniform(0.3, 0.7) * extent
        mass = _pocket_mass(extent, yard, top, x_mouth, gamma, width, depth)
        bounds = (0.0, 0.0, extent, top)
        a, f = _unit(gamma), np.array([x_mouth, yard])
        end = _pose(f + (depth - L / 2 - 0.05 * L) * a, gamma if start_inside else gamma + math.pi)
        out = _pose(f - (_mouth_distance(vehicle, gamma, 0.05 * L) + R) * a, end.theta)
        free = _pose((rng.uniform(L, extent - L), rng.uniform(L, yard - L)), rng.uniform(-math.pi, math.pi))
        start, goal = (end, free) if start_inside else (free, end)
        where = ("the start deep in it facing the closed end, the goal in the yard" if start_inside
                 else "the start in the yard, the goal at the closed end facing out")
        note = (f"a dead end {width:g} m wide ({100 * (width - W):.0f} cm wider than the {W:g} m body), "
                f"{depth:g} m deep, leaving the yard's wall at {math.degrees(gamma):.0f} deg; {where}; witness: "
                f"straight along the corridor between the end and a pose clear of it, Reeds-Shepp in the yard")
        poses = [end, out, free] if start_inside else [free, out, end]
        return _keep(label, bounds, mass, vehicle, start, goal, note, lambda: chain(vehicle, poses))

    return _draw(label, seed, attempt)


# -- parallel slots ------------------------------------------------------------------------------------------

def parallel_scene(seed: Seed, vehicle: Vehicle, factor: float, name: str | None = None) -> Drawn:
    """A parallel slot `factor` times the tightest single-S slot (`slot.tightest_parallel_slot`) along a curb.

    Parameters
    ----------
    seed : int or numpy.random.Generator
        Fixes the start: in the lane behind the slot, heading along it +-20 deg.
    vehicle : Vehicle
        The vehicle; the street is 14 m long times `_scale(vehicle)`.
    factor : float
        The slot's length over the tightest slot (1.05 to 1.5 in the suite).
    name : str, optional
        The scene's name.

    Returns
    -------
    Drawn
        Between two parked blocks as deep as `slot.py`'s (the body parks W/4 from the curb), with a further block
        half a body length beyond each; the goal is where the tightest slot's S-manoeuvre ends when the slack is
        split front and back. The witness drives to the S's start beside the front block and reverses the S.
    """
    k = _scale(vehicle)
    L, W = vehicle.length, vehicle.width
    slot = tightest_parallel_slot(vehicle)
    ell = factor * slot.length
    curb_y = 0.5 * k
    depth = slot.block_depth
    lane = max(3.0 * W, 2.0 * vehicle.turning_radius * (1 - math.cos(slot.phi)) + 1.5 * W)
    extent = 14.0 * k + ell
    rear_x = 0.45 * extent - ell / 2
    block = 1.2 * L
    blocks = [shapely.box(rear_x - block, curb_y, rear_x, curb_y + depth),
              shapely.box(rear_x + ell, curb_y, rear_x + ell + block, curb_y + depth),
              shapely.box(rear_x - 2.5 * block, curb_y, rear_x - 1.5 * block, curb_y + depth),
              shapely.box(rear_x + ell + 1.5 * block, curb_y, rear_x + ell + 2.5 * block, curb_y + depth)]
    curb = shapely.box(0.0, 0.0, extent, curb_y)
    top = curb_y + depth + lane
    bounds = (0.0, 0.0, extent, top)
    x_final = L / 2 + (ell - slot.length) / 2
    s_path = slot.manoeuvre(rear_face_x=rear_x, curb_y=curb_y, x_final=x_final)
    goal = s_path.end
    label = name or f"parallel-{vehicle_label(vehicle)}-x{factor:g}"

    def attempt(rng: np.random.Generator) -> Drawn | None:
        x = rng.uniform(L, max(L, rear_x - 2 * block))
        y = rng.uniform(curb_y + depth + W / 2 + 0.1 * k, top - W / 2 - 0.1 * k)
        start = _pose((x, y), rng.uniform(-20 * _DEG, 20 * _DEG))
        note = (f"a parallel slot {ell:.3f} m long = {factor:g} x the tightest slot {slot.length:.4f} m the "
                f"{L:g} x {W:g} m body (R = {vehicle.turning_radius:g}) enters with one reverse S "
                f"(experiments/scenes/slot.py, {slot.method}), between parked blocks {depth:g} m deep along a curb; "
                f"the goal {slot.curb_gap:g} m from the curb where that S ends with the slack split front and back; "
                f"start in the lane behind the slot; witness: to the S's start, then the S (arcs of "
                f"{math.degrees(slot.phi):.1f} deg)")
        return _keep(label, bounds, [curb, *blocks], vehicle, start, goal, note,
                     lambda: chain(vehicle, [start, s_path.start]) + s_path)

    return _draw(label, seed, attempt)


# -- forward-only: the goal behind a wall --------------------------------------------------------------------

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


# -- warehouse racks ------------------------------------------------------------------------------------------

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


# -- dense clutter --------------------------------------------------------------------------------------------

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


# -- the committed instances: fixed seeds ---------------------------------------------------------------------

_GAP_WIDTHS = {SMALL: (0.7, 0.8, 0.9, 1.0), CAR: (1.9, 2.2)}
_SPECS: dict[str, tuple[tuple, ...]] = {
    # (seed, generator, args, kwargs)
    "gaps": tuple((51_000 + 10 * i + r, gap_scene, (w,), {"vehicle": SMALL, "name": f"gap-small-{w:g}m-{r}"})
                  for i, w in enumerate(_GAP_WIDTHS[SMALL]) for r in range(2))
    + tuple((51_100 + i, gap_scene, (w,), {"vehicle": CAR}) for i, w in enumerate(_GAP_WIDTHS[CAR])),
    "diagonal": tuple((52_000 + 10 * i + j, gap_scene, (w,), {"vehicle": SMALL, "tilt": tilt * _DEG})
                      for i, tilt in enumerate((30, 45, 60)) for j, w in enumerate(_GAP_WIDTHS[SMALL]))
    + ((52_100, gap_scene, (0.9,), {"vehicle": SMALL, "tilt": 45 * _DEG, "open_ends": True}),),
    "bays": tuple((53_000 + 100 * vi + 10 * ai + 2 * wi + ri, bay_scene, (v, w),
                   {"angle": angle * _DEG, "reverse_in": bool(ri)})
                  for vi, (v, widths) in enumerate(((SMALL, (1.2, 0.8, 0.65)), (CAR, (3.0, 2.2, 1.85))))
                  for ai, angle in enumerate((90, 45)) for wi, w in enumerate(widths) for ri in range(2)),
    "parallel": tuple((54_000 + 10 * vi + fi, parallel_scene, (v, f), {})
                      for vi, v in enumerate((SMALL, CAR)) for fi, f in enumerate((1.05, 1.1, 1.25, 1.5))),
    "deadends": tuple((55_000 + 100 * vi + 10 * wi + si, dead_end_scene, (v, w, bool(si)), {})
                      for vi, (v, widths) in enumerate(((SMALL, (0.9, 1.6, 2.4)), (CAR, (2.5, 5.0))))
                      for wi, w in enumerate(widths) for si in range(2)),
    "forward": tuple((56_000 + 10 * vi + r, forward_scene, (v,), {"name": f"forward-{vehicle_label(v)}-{r}"})
                     for vi, v in enumerate((SMALL, CAR)) for r in range(2)),
    "racks": tuple((57_000 + 100 * vi + 10 * fi + r, racks_scene, (v, f),
                    {"name": f"racks-{vehicle_label(v)}-x{f:g}-{r}"})
                   for vi, (v, reps) in enumerate(((SMALL, 2), (CAR, 1))) for fi, f in enumerate((1.05, 1.25))
                   for r in range(reps)),
    "clutter": tuple((58_000 + 10 * vi + r, clutter_scene, (v,), {"name": f"clutter-{vehicle_label(v)}-{r}"})
                     for vi, (v, reps) in enumerate(((SMALL, 4), (CAR, 2))) for r in range(reps)),
}
FAMILIES = tuple(_SPECS)


def hard_seeds() -> dict[str, tuple[int, ...]]:
    """The seeds of the committed `hard` instances.

    Returns
    -------
    dict of str to tuple of int
        Per family (`FAMILIES`), the seed of each instance, in suite order.
    """
    return {family: tuple(spec[0] for spec in specs) for family, specs in _SPECS.items()}


@cache
def drawn(family: str) -> tuple[Drawn, ...]:
    """The committed instances of one family, with their witnesses (built once, then cached).

    Parameters
    ----------
    family : str
        One of `FAMILIES`.

    Returns
    -------
    tuple of Drawn
        In suite order.
    """
    return tuple(gen(seed, *args, **kwargs) for seed, gen, args, kwargs in _SPECS[family])


def hard_suite(family: str, n: int) -> list[Scene]:
    """The scenes of the suite `hard-<family>`.

    Parameters
    ----------
    family : str
        One of `FAMILIES`.
    n : int
        At most this many.

    Returns
    -------
    list of Scene
        Headline scenes: every direct path collides.
    """
    return [d.scene for d in drawn(family)][: max(n, 0)]
