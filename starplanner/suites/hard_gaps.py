"""`hard-gaps` and `hard-diagonal`: a gap of body width + 10 to 40 cm in a straight or tilted wall, entered off-axis."""

from __future__ import annotations

import math

import numpy as np
import shapely

from starplanner.geometry import Vehicle
from starplanner.suites.drawing import (
    _DEG,
    Drawn,
    Seed,
    _deg,
    _draw,
    _keep,
    _off,
    _polygons,
    _pose,
    _scale,
    _unit,
    chain,
    vehicle_label,
)
from starplanner.suites.vehicles import SMALL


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
