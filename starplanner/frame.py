"""Precision: the tolerances the collision model may use, whether float64 resolves a scene, the local frame.

Every tolerance of the collision model is a fixed fraction of the vehicle (never of the scene's extent), so a
large scene cannot shrink the car. That only works while float64 resolves the scene's coordinates to well
below that tolerance: a coordinate of magnitude M carries a rounding error of about M * eps, and the footprint,
the sweep and the poses along arcs each add a few such errors. A scene is therefore refused at load
(`representability_problem`) when its extent over the vehicle's smallest dimension exceeds

    MAX_EXTENT_RATIO = CONTACT_RTOL / (PRECISION_SAFETY * eps)   (about 2.8e7)

i.e. when `PRECISION_SAFETY` roundings at the scene's extent would reach the contact tolerance.

Where the scene lies does not matter: planning and validation happen in a *local frame*, the scene translated
so the centre of its bounds is at the origin (`LocalFrame`), and paths are translated back for the caller.
A scene 20 m wide at x = 1e12 is then planned with the precision of a scene at the origin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

EPS = float(np.finfo(float).eps)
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


def coordinate_resolution(scene) -> float:
    """A few units in the last place of the scene's largest caller-frame coordinate: the finest gap a path
    given in the caller's frame can show between two primitives (a floor for continuity checks only)."""
    m = max(abs(float(b)) for b in scene.bounds)
    return 4.0 * math.ulp(m)


@dataclass(frozen=True)
class LocalFrame:
    """local = caller - (dx, dy). The identity when the scene already lies about the origin."""

    dx: float = 0.0
    dy: float = 0.0

    @property
    def is_identity(self) -> bool:
        return self.dx == 0.0 and self.dy == 0.0

    def scene(self, scene):
        """The scene in the local frame (built and validated once, then cached on the scene)."""
        if self.is_identity:
            return scene
        local = scene.__dict__.get("_local_frame_scene")
        if local is None:
            local = _translated_scene(scene, -self.dx, -self.dy)
            object.__setattr__(scene, "_local_frame_scene", local)  # a memo, not a field (scenes are immutable)
        return local

    def path_to_local(self, path):
        return path if self.is_identity else _translated_path(path, -self.dx, -self.dy)

    def path_to_caller(self, path):
        return path if self.is_identity or path is None else _translated_path(path, self.dx, self.dy)


def local_frame(scene) -> LocalFrame:
    """The frame centred on the scene's bounds, when the scene lies farther from the origin than its own
    extent (nearer, translating gains no precision and only changes the last bits of every result)."""
    xmin, ymin, xmax, ymax = scene.bounds
    cx, cy = 0.5 * (xmin + xmax), 0.5 * (ymin + ymax)
    if max(abs(cx), abs(cy)) <= scene.extent:
        return LocalFrame()
    return LocalFrame(cx, cy)


def _translated_path(path, dx: float, dy: float):
    from starplanner.path import Path, Primitive
    from starplanner.scene import Pose

    return Path(Primitive(Pose(p.start.x + dx, p.start.y + dy, p.start.theta), p.length, p.curvature, p.direction)
                for p in path.primitives)


def _translated_scene(scene, dx: float, dy: float):
    import shapely

    from starplanner.scene import Pose, Scene

    def moved(p):
        return Pose(p.x + dx, p.y + dy, p.theta)

    xmin, ymin, xmax, ymax = scene.bounds
    obstacles = tuple(shapely.transform(o, lambda c: c + np.array([dx, dy])) for o in scene.obstacles)
    bounds = (xmin + dx, ymin + dy, xmax + dx, ymax + dy)
    return Scene(scene.name, bounds, obstacles, scene.vehicle, moved(scene.start), moved(scene.goal), scene.note)
