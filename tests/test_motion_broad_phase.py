"""The broad phase (`CollisionChecker.broad_phase`, `surely_free`) and the motion check built on the sweep: a
broad verdict may only ever say "free" where the exact sweep says free (and "colliding" only where it says
colliding); the reference's (shapely) takes motions far from everything and motions whose tracking point runs
through an obstacle and leaves grazing ones to the exact sweep, the compiled one is the exact sweep."""

import math

import numpy as np
import pytest
import shapely
from conftest import unchecked_scene
from test_baselines_motion import cluttered, motions

from starplanner.collision import CollisionChecker
from starplanner.motion import MotionCheck
from starplanner.scene import Pose, Scene, Vehicle
from starplanner.steering import motion_path

CAR = Vehicle(1.0, 0.6, 1.0)


def _box_scene() -> Scene:
    """One 2 x 2 box at (14..16, 9..11) in a 20 x 20 square."""
    return unchecked_scene((0, 0, 20, 20), (shapely.box(14, 9, 16, 11),), CAR, Pose(1, 1, 0), Pose(19, 19, 0))


@pytest.mark.parametrize("exact", ["compiled", "shapely"])
def test_far_grazing_and_colliding_motions_get_the_sweeps_verdicts(exact):
    scene = _box_scene()
    check = MotionCheck(CollisionChecker(scene.world, exact=exact), 1.0)
    assert check.check(Pose(3, 3, 0), Pose(6, 4, 1.0))  # metres from the box and the bounds
    half_w = 0.5 * CAR.width
    for gap, free in ((1e-6, True), (-1e-6, False)):  # passing below the box, 1e-6 clear of it or into it
        y = 9 - half_w - gap
        assert check.check(Pose(11, y, 0), Pose(19, y, 0)) is free
    assert check.check(Pose(3, half_w + 1e-6, 0), Pose(8, half_w + 1e-6, 0))  # along the bounds' lower side
    assert not check.check(Pose(12, 10, 0), Pose(18, 10, 0))  # straight through the box
    assert not check.check(Pose(3, 3, 0), Pose(3, -1, 0))  # out through the lower side
    assert check.first_invalid(Pose(3, 3, 0), Pose(6, 4, 1.0)) == (True, 1.0, Pose(6, 4, 1.0))
    assert check.stats.motions == 7 and check.stats.invalid == 3


@pytest.mark.parametrize("impl", ["compiled", "shapely"])
def test_the_fast_path_only_accepts_what_the_sweep_accepts_and_rejects_what_it_rejects(impl):
    fast = rejected = 0
    for k in range(2):
        scene = cluttered(k)
        checker = CollisionChecker(scene.world, exact=impl)
        for space in ("rs", "dubins"):
            for a, b in motions(scene, 150, seed=7 + k):
                path = motion_path(a, b, 1.0, space)
                exact = checker.first_collision(path) is None
                assert checker.collides(path) is not exact
                verdict = checker.broad_phase(path)
                assert verdict is None or verdict is exact, (space, a, b, verdict)
                rejected += verdict is False
                if checker.surely_free(path):
                    fast += 1
                    assert exact, (space, a, b)
                    if impl == "shapely":  # and the body's sampled poses keep clear of every obstacle, as the
                        # reference's bound says (the compiled verdict is the sweep's: a free motion may touch)
                        poses = np.concatenate([p.pose_at(np.linspace(0, p.length, 50)) for p in path.primitives])
                        assert checker.clearances(poses).min() > 0
    assert fast > 50 and rejected > 50, (fast, rejected)


def test_the_bound_covers_the_grown_hulls():
    """Every corner of every hull the sweep builds lies within the broad phase's reach of the tracking curve."""
    checker = CollisionChecker.of(_box_scene())
    v, tol = CAR, checker.sweep_tolerance
    path = motion_path(Pose(3, 3, 0), Pose(5, 6, 2.5), 1.0)
    corners, _, _ = checker.sweep_hulls(path)
    curve = np.concatenate([p.pose_at(np.linspace(0, p.length, 2000))[:, :2] for p in path.primitives])
    d = np.min(np.linalg.norm(corners.reshape(-1, 1, 2) - curve[None], axis=-1), axis=1)
    assert d.max() <= math.hypot(0.5 * v.length + tol, 0.5 * v.width + tol) + tol + 1e-3
