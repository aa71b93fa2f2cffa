"""The vehicle's footprint: the rectangle from `rear` behind the tracking point to `front` ahead of it and
half the width to either side (`body_box`), its corners at many poses at once, the body's reach, and the margin a
footprint checked at samples must be grown by.

`Vehicle.rear_overhang` (the distance from the rear face to the tracking point; none: the paper's centred body)
places the box, and every kernel of the collision model takes the box, never `length` alone.
"""

from __future__ import annotations

import numpy as np
import shapely

from starplanner.geometry import Pose, Vehicle


def body_box(vehicle: Vehicle) -> tuple[float, float, float]:
    """The body about its tracking point: (front, rear, half_width), what every kernel takes.

    Parameters
    ----------
    vehicle : Vehicle
        Its `front` and `rear` (`Vehicle.rear_overhang`; centred in the paper's model) and width.

    Returns
    -------
    tuple of float
        front, rear and width / 2; for a centred body exactly (L / 2, L / 2, W / 2).

    Examples
    --------
    >>> body_box(Vehicle(1.0, 0.6, 1.0)), body_box(Vehicle(4.7, 1.9, 3.0, rear_overhang=0.93))[1]
    ((0.5, 0.5, 0.3), 0.93)
    """
    return vehicle.front, vehicle.rear, 0.5 * vehicle.width


def body_reach(vehicle: Vehicle) -> float:
    """The farthest body point from the tracking point: `Vehicle.circumradius` (eq. 1's d, generalised).

    >>> round(body_reach(Vehicle(1.0, 0.6, 1.0)), 6), round(body_reach(Vehicle(4.7, 1.9, 3.0, rear_overhang=0.93)), 3)
    (0.583095, 3.888)
    """
    return vehicle.circumradius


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
