"""The vehicle's footprint: the rectangle from `rear` behind the tracking point to `front` ahead of it and
`half_width` to either side (`body_box`), its corners at many poses at once, the body's reach, and the margin a
footprint checked at samples must be grown by.

Today's `Vehicle` is centred on its tracking point (front = rear = length / 2); a vehicle with a
`rear_overhang` (the distance from the rear face to the tracking point) gets the asymmetric box, and every
kernel of the collision model takes the box, never `length` alone.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from starplanner.geometry import Pose, Vehicle


def body_box(vehicle) -> tuple[float, float, float]:
    """The body about its tracking point: (front, rear, half_width), all > 0 for a valid vehicle.

    Parameters
    ----------
    vehicle : Vehicle
        Anything with `length` and `width`, and optionally `rear_overhang` (rear face to tracking point; None or
        absent: the centred body, rear = length / 2).

    Returns
    -------
    tuple of float
        front = length - rear, rear, and width / 2; for a centred body exactly (L / 2, L / 2, W / 2).

    Examples
    --------
    >>> body_box(Vehicle(1.0, 0.6, 1.0))
    (0.5, 0.5, 0.3)
    """
    rear = getattr(vehicle, "rear_overhang", None)
    if rear is None:
        return 0.5 * vehicle.length, 0.5 * vehicle.length, 0.5 * vehicle.width
    return vehicle.length - float(rear), float(rear), 0.5 * vehicle.width


def body_reach(vehicle) -> float:
    """The farthest body point from the tracking point: hypot(max(front, rear), half_width).

    Parameters
    ----------
    vehicle : Vehicle
        As for `body_box`.

    Returns
    -------
    float
        For a centred body, `vehicle.circumradius` (the same number).

    Examples
    --------
    >>> body_reach(Vehicle(1.0, 0.6, 1.0)) == Vehicle(1.0, 0.6, 1.0).circumradius
    True
    """
    front, rear, hw = body_box(vehicle)
    if front == rear:
        return 0.5 * math.hypot(vehicle.length, vehicle.width)  # `Vehicle.circumradius`, bit for bit
    return math.hypot(max(front, rear), hw)


def footprint_corners(vehicle: Vehicle, poses: np.ndarray, grow: float | np.ndarray = 0.0) -> np.ndarray:
    """Corners (N, 4, 2) of the footprints at poses (N, >=3), counter-clockwise from the front left, each side
    pushed out by `grow`.

    Parameters
    ----------
    vehicle : Vehicle
        Its `body_box` is the footprint.
    poses : numpy.ndarray
        (N, >=3) x, y, theta.
    grow : float or numpy.ndarray
        Added to every side (negative: shrunk), one value or one per pose.

    Returns
    -------
    numpy.ndarray
        (N, 4, 2): front left, rear left, rear right, front right.

    Examples
    --------
    >>> footprint_corners(Vehicle(1.0, 0.6, 1.0), np.array([[0.0, 0.0, 0.0]]))[0].tolist()
    [[0.5, 0.3], [-0.5, 0.3], [-0.5, -0.3], [0.5, -0.3]]
    """
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    grow = np.broadcast_to(np.asarray(grow, dtype=float), (len(poses),))
    front, rear, hw = body_box(vehicle)
    fl, rl, w = front + grow, rear + grow, hw + grow
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    lx = np.stack([fl, -rl, -rl, fl], axis=1)
    ly = np.stack([w, w, -w, -w], axis=1)
    x = poses[:, 0:1] + lx * c[:, None] - ly * s[:, None]
    y = poses[:, 1:2] + lx * s[:, None] + ly * c[:, None]
    return np.stack([x, y], axis=-1)


def footprint(vehicle: Vehicle, pose: Pose) -> shapely.Polygon:
    """The footprint at `pose` as a shapely polygon.

    Parameters
    ----------
    vehicle : Vehicle
        The body.
    pose : Pose
        Where it stands.

    Returns
    -------
    shapely.Polygon
        The rectangle of `footprint_corners`.

    Examples
    --------
    >>> footprint(Vehicle(1.0, 0.6, 1.0), Pose(0, 0, 0)).area
    0.6
    """
    corners = footprint_corners(vehicle, np.array([[pose.x, pose.y, pose.theta]]))[0]
    return shapely.Polygon(corners)


def sampling_margin(checker, spacing: float) -> float:
    """How much a footprint checked at poses `spacing` apart along a motion of curvature at most 1/R must be grown
    so that the check covers the swept body as the validator sees it: between two samples no body point moves
    more than spacing / 2 * (1 + d / R) (d the body's reach), plus the validator's own conservative slack (its
    sweep tolerance) and the contact tolerance. Used by every planner that checks motions at samples."""
    v = checker.vehicle
    return 0.5 * spacing * (1 + body_reach(v) / v.turning_radius) + checker.sweep_tolerance + \
        checker.contact_tolerance
