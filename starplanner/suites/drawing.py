"""What every generator of the `hard` family shares: the drawn scene and its witness, drawing until a scene needs
planning and is solvable, and small geometric helpers (see `hard.py` for the families)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import shapely

from starplanner.collision import CollisionChecker
from starplanner.geometry import Pose, SceneError, Vehicle, wrap_angle
from starplanner.path import Path
from starplanner.scene import Scene
from starplanner.steering import shortest_path
from starplanner.suites.direct import direct_free
from starplanner.suites.vehicles import AXLE_CAR, CAR, SMALL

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
    """How much larger a scene is drawn for this vehicle: 1 for SMALL (R = 1), R / 2 for CAR, L / 2 for a car longer
    than its turning radius (AXLE_CAR)."""
    return max(1.0, vehicle.turning_radius / 2, vehicle.length / 2)


def vehicle_label(vehicle: Vehicle) -> str:
    """The vehicle as scene names give it.

    Parameters
    ----------
    vehicle : Vehicle
        Any vehicle.

    Returns
    -------
    str
        `small`, `car` or `axlecar` for SMALL's, CAR's and AXLE_CAR's sizes, else `LxWrR` (`oX` appended for a
        tracking point X from the rear); `-fwd` appended if it cannot reverse.
    """
    size = (vehicle.length, vehicle.width, vehicle.turning_radius, vehicle.rear_overhang)
    names = {(v.length, v.width, v.turning_radius, v.rear_overhang): label
             for v, label in ((SMALL, "small"), (CAR, "car"), (AXLE_CAR, "axlecar"))}
    base = names.get(size, f"{vehicle.length:g}x{vehicle.width:g}r{vehicle.turning_radius:g}" + (
        "" if vehicle.centred else f"o{vehicle.rear:g}"))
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
    witness collides (or there is none: `witness` gave None)."""
    try:
        scene = _scene(name, bounds, obstacles, vehicle, start, goal, note)
    except SceneError:
        return None
    if direct_free(scene):
        return None
    path = witness() if callable(witness) else witness
    if path is None or CollisionChecker.of(scene).first_collision(path) is not None:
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
