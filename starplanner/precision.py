"""Precision: the tolerances the collision model may use, and whether float64 resolves a scene.

Every tolerance of the collision model is a fixed fraction of the vehicle (never of the scene's extent), so a
large scene cannot shrink the car. That only works while float64 resolves the scene's coordinates to well
below that tolerance: a coordinate of magnitude M carries a rounding error of about M * eps, and the footprint,
the sweep and the poses along arcs each add a few such errors. A scene is therefore refused at load
(`representability_problem`) when its extent over the vehicle's smallest dimension exceeds

    MAX_EXTENT_RATIO = CONTACT_RTOL / (PRECISION_SAFETY * eps)   (about 2.8e7)

i.e. when `PRECISION_SAFETY` roundings at the scene's extent would reach the contact tolerance. Where the scene
lies does not matter: planning happens in a local frame (`starplanner.frame`).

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

    The vehicle's smallest length (its sides and its turning radius) must be at least extent / MAX_EXTENT_RATIO:
    beyond that, rounding at the scene's coordinates is larger than the contact tolerance and could hide a
    collision (a 0.6 m car passing a 0.5 m gap in a scene 5e8 m wide)."""
    extent = max(bounds[2] - bounds[0], bounds[3] - bounds[1])
    smallest = min(vehicle.length, vehicle.width, vehicle.turning_radius)
    ratio = extent / smallest
    if not ratio <= MAX_EXTENT_RATIO:
        return (f"scene extent {extent:.4g} m is {ratio:.3g} times the vehicle's smallest dimension "
                f"{smallest:.4g} m; float64 resolves at most {MAX_EXTENT_RATIO:.3g} (contact tolerance "
                f"{CONTACT_RTOL:g} x the vehicle, safety factor {PRECISION_SAFETY:g}): split or rescale the scene")
    return None


def coordinate_resolution(bounds) -> float:
    """A few units in the last place of the largest caller-frame coordinate of `bounds`: the finest gap a path
    given in the caller's frame can show between two primitives (a floor for continuity checks only)."""
    m = max(abs(float(b)) for b in bounds)
    return 4.0 * math.ulp(m)
