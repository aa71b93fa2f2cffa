"""The vehicle's footprint: the `length x width` rectangle reaching `front` ahead of the tracking point and `rear`
behind it (centred on it in the paper's model), its corners at many poses at once, and the margin a footprint
checked at samples must be grown by."""

from __future__ import annotations

import numpy as np
import shapely

from starplanner.geometry import Pose, Vehicle


def footprint_corners(vehicle: Vehicle, poses: np.ndarray, grow: float | np.ndarray = 0.0) -> np.ndarray:
    """Corners (N, 4, 2) of the footprints at poses (N, >=3), each side pushed out by `grow`."""
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    grow = np.broadcast_to(np.asarray(grow, dtype=float), (len(poses),))
    hw = 0.5 * vehicle.width + grow
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)  # CCW
    if vehicle.centred:
        hl = 0.5 * vehicle.length + grow
        lx = local[None, :, 0] * hl[:, None]
    else:  # ahead of the tracking point `front`, behind it `rear`
        lx = np.where(local[None, :, 0] > 0, vehicle.front + grow[:, None], -(vehicle.rear + grow[:, None]))
    ly = local[None, :, 1] * hw[:, None]
    x = poses[:, 0:1] + lx * c[:, None] - ly * s[:, None]
    y = poses[:, 1:2] + lx * s[:, None] + ly * c[:, None]
    return np.stack([x, y], axis=-1)


def footprint(vehicle: Vehicle, pose: Pose) -> shapely.Polygon:
    corners = footprint_corners(vehicle, np.array([[pose.x, pose.y, pose.theta]]))[0]
    return shapely.Polygon(corners)


def sampling_margin(checker, spacing: float) -> float:
    """How much a footprint checked at poses `spacing` apart along a motion of curvature at most 1/R must be grown
    so that the check covers the swept body as the validator sees it: between two samples no body point moves
    more than spacing / 2 * (1 + d / R) (d the circumradius), plus the validator's own conservative slack (its
    sweep tolerance) and the contact tolerance. Used by every planner that checks motions at samples."""
    v = checker.vehicle
    return 0.5 * spacing * (1 + v.circumradius / v.turning_radius) + checker.sweep_tolerance + \
        checker.contact_tolerance
