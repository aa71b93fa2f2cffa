"""`hard-bays`, `hard-deadends` and `hard-parallel`: pockets off a lane or a yard, and parallel slots along a curb."""

from __future__ import annotations

import math

import numpy as np
import shapely

from starplanner.geometry import Vehicle
from starplanner.path import arc
from starplanner.suites.drawing import (
    _DEG,
    Drawn,
    Seed,
    _deg,
    _draw,
    _keep,
    _polygons,
    _pose,
    _scale,
    _unit,
    chain,
    vehicle_label,
)
from starplanner.suites.slot_search import tightest_parallel_slot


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


def _mouth_distance(vehicle: Vehicle, angle: float, clearance: float, ahead: float | None = None) -> float:
    """How far back along the pocket's axis from its mouth point the tracking point must be for the body, aligned
    with the axis and reaching `ahead` (default half its length) from the tracking point into the pocket, to lie
    wholly below the face (by `clearance`)."""
    W = vehicle.width
    ahead = 0.5 * vehicle.length if ahead is None else ahead
    s = math.sin(angle)
    return (ahead * s + W / 2 * abs(math.cos(angle)) + clearance) / s


def _into(vehicle: Vehicle, facing_in: bool) -> float:
    """How far the body reaches into a pocket from its tracking point when it faces in (front) or out (rear)."""
    return vehicle.front if facing_in else vehicle.rear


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
    dip = math.hypot(max(vehicle.front, vehicle.rear), R + W / 2) - R - W / 2  # how far the outer corner swings out
    clear = 0.05 * L
    into = _into(vehicle, not reverse_in)
    q = _mouth_distance(vehicle, gamma, clear, into)
    lane = q * math.sin(gamma) + R * (1 - math.cos(min(gamma, math.pi - gamma))) + W / 2 + dip + 2 * clear + 0.1 * k
    extent = 24.0 * k
    top = lane + depth * math.sin(gamma) + width + 1.0 * k
    x_mouth = extent / 2
    mass = _pocket_mass(extent, lane, top, x_mouth, gamma, width, depth)
    bounds = (0.0, 0.0, extent, top)
    a = _unit(gamma)
    f = np.array([x_mouth, lane])
    inside = depth - into - 0.1 * L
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
        into = _into(vehicle, start_inside)  # the start faces the closed end; the goal faces out
        end = _pose(f + (depth - into - 0.05 * L) * a, gamma if start_inside else gamma + math.pi)
        out = _pose(f - (_mouth_distance(vehicle, gamma, 0.05 * L, into) + R) * a, end.theta)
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
    x_final = vehicle.rear + (ell - slot.length) / 2
    s_path = slot.manoeuvre(rear_face_x=rear_x, curb_y=curb_y, x_final=x_final)
    goal = s_path.end
    label = name or f"parallel-{vehicle_label(vehicle)}-x{factor:g}"

    def attempt(rng: np.random.Generator) -> Drawn | None:
        x = rng.uniform(L, max(L, rear_x - 2 * block))
        y = rng.uniform(curb_y + depth + W / 2 + 0.1 * k, top - W / 2 - 0.1 * k)
        start = _pose((x, y), rng.uniform(-20 * _DEG, 20 * _DEG))
        note = (f"a parallel slot {ell:.3f} m long = {factor:g} x the tightest slot {slot.length:.4f} m the "
                f"{L:g} x {W:g} m body (R = {vehicle.turning_radius:g}) enters with one reverse S "
                f"(starplanner/suites/slot.py, {slot.method}), between parked blocks {depth:g} m deep along a curb; "
                f"the goal {slot.curb_gap:g} m from the curb where that S ends with the slack split front and back; "
                f"start in the lane behind the slot; witness: to the S's start, then the S (arcs of "
                f"{math.degrees(slot.phi):.1f} deg)")
        return _keep(label, bounds, [curb, *blocks], vehicle, start, goal, note,
                     lambda: chain(vehicle, [start, s_path.start]) + s_path)

    return _draw(label, seed, attempt)
