"""Whether a scene is solved by its obstacle-free shortest path: such scenes measure no planning.

`direct_free(scene)` sweeps the obstacle-free shortest path (Reeds-Shepp, or Dubins for a vehicle that cannot
reverse) with the shared collision model, as the `reeds-shepp` planner does. The suites keep only scenes whose
direct path collides; the free ones are reported apart (suite `direct`).
"""

from __future__ import annotations

from starplanner.collision import CollisionChecker
from starplanner.path import Path
from starplanner.scene import Scene
from starplanner.steering import shortest_path


def direct_path(scene: Scene) -> Path:
    """The obstacle-free shortest path from the scene's start to its goal.

    Parameters
    ----------
    scene : Scene
        The query; its vehicle's turning radius and `can_reverse` choose the word set.

    Returns
    -------
    Path
        The shortest Reeds-Shepp path, or the shortest Dubins path when the vehicle cannot reverse.
    """
    return shortest_path(scene.start, scene.goal, scene.vehicle.turning_radius, scene.vehicle.can_reverse)


def direct_free(scene: Scene) -> bool:
    """Whether the obstacle-free shortest path is collision-free in the scene.

    Parameters
    ----------
    scene : Scene
        The query.

    Returns
    -------
    bool
        True when `CollisionChecker.first_collision` finds no collision along `direct_path(scene)` (the swept
        body stays inside the bounds and off every obstacle): the scene is then solved without planning.
    """
    return CollisionChecker.of(scene).first_collision(direct_path(scene)) is None
