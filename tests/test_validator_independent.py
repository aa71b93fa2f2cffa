"""The validator trusts nothing a planner's checker holds: it sweeps with the world's own validator checker,
which shares no state with the planners' (its own STRtree and its own prepared world)."""

import numpy as np
import shapely

from starplanner.path import Path, line
from starplanner.planner import Planner, solved
from starplanner.scene import Pose, Scene, Vehicle


def _wall_scene():
    return Scene.build("wall", (0, 0, 20, 10), (shapely.box(9, 0, 11, 10),), Vehicle(1.0, 0.6, 1.0),
                       Pose(2, 5, 0), Pose(18, 5, 0))


def corrupt_grid(checker) -> None:
    """Every cell of the checker's prepared world claimed free (its summed-area table of busy cells zeroed): its
    compiled checks then call every pose and sweep inside the bounds free."""
    from starplanner.collision import _narrow_kernel as nk

    w = checker.core
    w.wi[w.wi[nk.SA]:w.wi[nk.SA] + (w.nx + 1) * (w.ny + 1)] = 0


class TrustingPlanner(Planner):
    """Plans the straight line through the wall, checked with its own (corrupted) checker."""

    name = "trusting"

    def _solve(self, scene, stop, seed):
        corrupt_grid(scene.checker)
        path = Path([line(scene.start, scene.start.distance(scene.goal))])
        assert scene.checker.first_collision(path) is None  # the corrupted checker approves it
        assert scene.checker.surely_free(path)
        return solved(path)


def test_a_planner_with_a_corrupted_grid_cannot_get_a_colliding_path_validated():
    scene = _wall_scene()
    r = TrustingPlanner().plan(scene)
    assert not r.solved and r.validator_rejected
    assert "collides with obstacle 0" in r.reason
    assert r.rejected_path is not None and r.path is None


def test_the_validator_checker_is_not_the_planners_and_prepares_its_own_world():
    scene = _wall_scene()
    v, p = scene.world.validator_checker, scene.checker
    assert v is not p and v.tree is not p.tree and v is scene.world.validator_checker  # built once
    path = Path([line(scene.start, 16.0)])
    assert v.first_collision(path) is not None
    assert v.core is not None and p.core is not None and v.core.wi is not p.core.wi  # nothing shared
    corrupt_grid(p)
    assert p.first_collision(path) is None and v.first_collision(path) is not None
    assert np.all(v.poses_valid(np.array([[2.0, 5.0, 0.0], [10.0, 5.0, 0.0]])) == [True, False])
