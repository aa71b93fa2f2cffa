import math

import numpy as np
import pytest
import shapely
from conftest import empty_scene

from starplanner.collision import CollisionChecker, footprint
from starplanner.path import Path, arc, line
from starplanner.scene import Pose


def test_footprint_is_the_centred_rectangle():
    s = empty_scene()
    fp = footprint(s.vehicle, Pose(5, 5, math.pi / 2))
    assert fp.bounds == pytest.approx((4.7, 4.5, 5.3, 5.5))


def test_touching_is_allowed_overlap_is_not():
    box = shapely.box(10, 0, 12, 20)
    s = empty_scene(obstacles=[box], goal=(5, 15, 0))
    c = CollisionChecker(s)
    assert c.pose_valid(Pose(9.5, 5, 0))  # front edge exactly on the obstacle's side
    assert not c.pose_valid(Pose(9.51, 5, 0))
    assert c.pose_problem(Pose(9.6, 5, 0)) == "footprint collides with obstacle 0"
    assert c.pose_problem(Pose(0.4, 5, 0)) == "footprint leaves the bounds"


def test_thin_obstacle_between_samples_is_caught():
    # A wall 1 mm thick across a straight run; samples every 1.5 m would jump straight over it.
    wall = shapely.box(7.0, 0.0, 7.001, 20.0)
    s = empty_scene(obstacles=[wall], start=(2, 2, 0), goal=(3, 2, 0))
    path = Path([line(Pose(2, 10, 0), 10.0)])
    c = CollisionChecker(s)
    coarse = path.sample(1.5)
    assert c.poses_valid(coarse[:, :3]).all(), "the premise: spot checks miss the wall"
    hit = c.first_collision(path)
    assert hit is not None and hit.what == "obstacle 0"
    assert hit.s == pytest.approx(7.0 - 2 - 0.5, abs=2 * c.sweep_tolerance)


def test_thin_obstacle_on_an_arc_is_caught():
    wall = shapely.box(9.999, 12.0, 10.0, 20.0)  # a thin sliver across the top of the circle
    s = empty_scene(obstacles=[wall])
    # most of a circle of radius 5 about (10, 10), counter-clockwise from (5, 10) through (10, 15)
    p = Path([arc(Pose(5, 10, -math.pi / 2), 5 * 1.7 * math.pi, 1 / 5.0)])
    c = CollisionChecker(s)
    spots = p.primitives[0].pose_at(np.linspace(0, p.length, 12))
    assert c.poses_valid(spots).all(), "the premise: spot checks miss the sliver"
    hit = c.first_collision(p)
    assert hit is not None and hit.what == "obstacle 0"
    assert hit.pose.y > 14


def test_sweep_is_tight_beside_a_wall():
    # driving parallel to a wall 1 mm away from the body: no false collision
    s = empty_scene(obstacles=[shapely.box(0, 10.301, 20, 12)])
    p = Path([line(Pose(2, 10, 0), 10.0)])
    assert CollisionChecker(s).first_collision(p) is None


def test_vectorised_check_of_ten_thousand_poses(example_scene):
    c = CollisionChecker(example_scene)
    rng = np.random.default_rng(0)
    poses = np.column_stack([rng.uniform(0, 25, 10000), rng.uniform(0, 20, 10000), rng.uniform(-3, 3, 10000)])
    ok = c.poses_valid(poses)
    for i in range(0, 10000, 997):
        assert ok[i] == c.pose_valid(Pose(*poses[i]))
    assert 0 < ok.sum() < 10000


def test_clearance_of_a_pose_beside_a_box():
    s = empty_scene(obstacles=[shapely.box(10, 0, 12, 20)], goal=(5, 15, 0))
    d = CollisionChecker(s).clearances(np.array([[8.0, 5.0, 0.0]]))
    assert d[0] == pytest.approx(1.5)
