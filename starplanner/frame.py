"""The local frame: a scene translated so the centre of its bounds is at the origin.

Planning and validation happen in this frame (`LocalFrame`), and paths are translated back for the caller, so a
scene 20 m wide at x = 1e6 is planned with the precision of a scene at the origin (`starplanner.precision`
says which scenes float64 can resolve at all: none whose coordinates it rounds by more than the contact
tolerance, since paths come back, and path files hold them, in the scene's coordinates).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from starplanner.geometry import Pose
from starplanner.path import Path, Primitive
from starplanner.scene import Scene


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
    return Path(Primitive(Pose(p.start.x + dx, p.start.y + dy, p.start.theta), p.length, p.curvature, p.direction)
                for p in path.primitives)


def _translated_scene(scene, dx: float, dy: float):
    def moved(p):
        return Pose(p.x + dx, p.y + dy, p.theta)

    xmin, ymin, xmax, ymax = scene.bounds
    obstacles = tuple(shapely.transform(o, lambda c: c + np.array([dx, dy])) for o in scene.obstacles)
    bounds = (xmin + dx, ymin + dy, xmax + dx, ymax + dy)
    return Scene.build(scene.name, bounds, obstacles, scene.vehicle, moved(scene.start), moved(scene.goal), scene.note)
