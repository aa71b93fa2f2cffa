"""Precision: the tolerances the collision model may use, and whether float64 resolves a scene.

Every tolerance of the collision model is a fixed fraction of the vehicle (never of the scene's extent), so a
large scene cannot shrink the car. That only works while float64 resolves the scene's coordinates to well
below that tolerance: a coordinate of magnitude M carries a rounding error of about M * eps, and the footprint,
the sweep and the poses along arcs each add a few such errors. A scene is therefore refused at load
(`representability_problem`) when its extent, or its offset (the largest |coordinate| of its bounds), over the
vehicle's smallest dimension exceeds

    MAX_EXTENT_RATIO = CONTACT_RTOL / (PRECISION_SAFETY * eps)   (about 2.8e7)

i.e. when `PRECISION_SAFETY` roundings at the scene's extent, or at its coordinates, would reach the contact
tolerance. The offset counts because paths leave the planner, and path files hold them, in the scene's own
coordinates: at x = 1e13 a coordinate is stored to 2 mm, so a path planned exactly in a local frame
(`starplanner.frame`) comes back with kinks and steps that no check could tell from a car sliding sideways.
Within the limit (17,000 km from the origin for a 0.6 m wide car) a path written in the scene's coordinates is
rounded by less than the contact tolerance, and the local frame still plans it with the precision of a scene at
the origin.

This module imports nothing of starplanner's, so that every other module can use it.
"""

from __future__ import annotations

import math

EPS = 2.0 ** -52  # float64's machine epsilon (numpy.finfo(float).eps)
CONTACT_RTOL = 1e-7  # contact tolerance as a fraction of the vehicle's smaller side (60 nm for a 0.6 m car)
PRECISION_SAFETY = 16.0  # roundings at the scene's extent the contact tolerance must absorb
MAX_EXTENT_RATIO = CONTACT_RTOL / (PRECISION_SAFETY * EPS)


def vehicle_size(vehicle) -> float:
    """The vehicle's smaller side: the length every collision tolerance is a fraction of."""
    return min(vehicle.length, vehicle.width)


def contact_tolerance(vehicle) -> float:
    """How far the footprint is shrunk at exact contacts to absorb rounding: CONTACT_RTOL x the smaller side."""
    return CONTACT_RTOL * vehicle_size(vehicle)


def representability_problem(bounds, vehicle) -> str | None:
    """Why float64 cannot hold this scene to the precision its vehicle needs, or None.

    The vehicle's smallest length (its sides and its turning radius) must be at least extent / MAX_EXTENT_RATIO
    and at least offset / MAX_EXTENT_RATIO (the offset: the largest |coordinate| of the bounds): beyond either,
    rounding at the scene's coordinates is larger than the contact tolerance and could hide a collision (a 0.6 m
    car passing a 0.5 m gap in a scene 5e8 m wide), or a path given in them could not show the car's motion (a
    scene at 1e13 m stores coordinates to 2 mm)."""
    extent = max(bounds[2] - bounds[0], bounds[3] - bounds[1])
    smallest = min(vehicle.length, vehicle.width, vehicle.turning_radius)
    if not extent / smallest <= MAX_EXTENT_RATIO:
        return (f"scene extent {extent:.4g} m is {extent / smallest:.3g} times the vehicle's smallest dimension "
                f"{smallest:.4g} m; {_RESOLVES}: split or rescale the scene")
    return offset_problem(max(abs(b) for b in bounds), vehicle, "bounds: the scene")


_RESOLVES = (f"float64 resolves at most {MAX_EXTENT_RATIO:.3g} (contact tolerance {CONTACT_RTOL:g} x the vehicle, "
             f"safety factor {PRECISION_SAFETY:g})")


def offset_problem(offset: float, vehicle, what: str) -> str | None:
    """Why coordinates as far as `offset` from the origin are too far for this vehicle (`what` lies there: "bounds:
    the scene", "obstacles[3]"), or None: see `representability_problem`."""
    smallest = min(vehicle.length, vehicle.width, vehicle.turning_radius)
    if offset / smallest <= MAX_EXTENT_RATIO:
        return None
    return (f"{what} lies {offset:.4g} m from the origin, {offset / smallest:.3g} times the vehicle's smallest "
            f"dimension {smallest:.4g} m; {_RESOLVES}, and coordinates there are rounded to "
            f"{math.ulp(offset):.2g} m: keep the scene within {MAX_EXTENT_RATIO * smallest:.3g} m of the origin")


def coordinate_resolution(bounds) -> float:
    """A few units in the last place of the largest caller-frame coordinate of `bounds`: the finest gap a path
    given in the caller's frame can show between two primitives (a floor for continuity checks only)."""
    m = max(abs(float(b)) for b in bounds)
    return 4.0 * math.ulp(m)
