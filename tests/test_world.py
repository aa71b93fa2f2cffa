"""World (a map) and Scene (a query in it): one validation path, one field list, one checker per world."""

import math

import pytest
import shapely

from starplanner.scene import Pose, Scene, SceneError, Vehicle, World, scene_from_dict

CAR = Vehicle(1.0, 0.6, 1.0)
BOX = [[4, 4], [6, 4], [6, 6], [4, 6]]


def test_a_world_is_probed_without_a_start_or_goal():
    w = World((0, 0, 10, 10), (BOX,), CAR)
    assert w.pose_problem(Pose(5, 5, 0)) == "footprint collides with obstacle 0"
    assert w.pose_problem(Pose(11, 5, 0)).endswith("is outside the bounds [0.0, 0.0, 10.0, 10.0]")
    assert w.pose_problem(Pose(2, 2, 0)) is None
    assert list(w.checker.poses_valid([[5, 5, 0], [2, 2, 0]])) == [False, True]


def test_the_world_validates_and_orients_its_polygons_once():
    clockwise = BOX[::-1]
    w = World([0, 0, 10, 10], [clockwise], CAR)
    assert w.bounds == (0.0, 0.0, 10.0, 10.0) and w.obstacles[0].exterior.is_ccw
    with pytest.raises(SceneError, match="obstacles: expected a list"):
        World((0, 0, 10, 10), "none", CAR)
    with pytest.raises(SceneError, match="vehicle.can_reverse must be true or false"):
        Vehicle(1.0, 0.6, 1.0, can_reverse="no")


def test_a_query_shares_its_worlds_checker_and_replace_keeps_it():
    w = World((0, 0, 10, 10), (BOX,), CAR)
    q = Scene.of(w, Pose(1, 1, 0), Pose(9, 9, math.pi / 2), name="q")
    assert q.world is w and q.checker is w.checker
    moved = q.replace(goal=Pose(9, 1, 0))
    assert moved.world is w and moved.goal == Pose(9, 1, 0) and moved != q
    assert q.replace(bounds=(0, 0, 12, 10)).world.bounds == (0.0, 0.0, 12.0, 10.0)
    with pytest.raises(SceneError, match="goal: footprint collides with obstacle 0"):
        Scene.of(w, Pose(1, 1, 0), Pose(5, 5, 0))


def test_equality_hash_and_file_form_come_from_the_one_field_list():
    w = World((0, 0, 10, 10), (BOX,), CAR)
    a = Scene.of(w, Pose(1, 1, 0), Pose(9, 9, 0.5), name="a", note="n")
    b = scene_from_dict(a.to_dict())
    assert a == b and hash(a) == hash(b) and b.world is not a.world
    assert list(a.to_dict()) == ["name", "bounds", "obstacles", "vehicle", "start", "goal", "note"]
    other = a.replace(obstacles=(shapely.box(4, 4, 6, 6.5),))
    assert other != a and other.to_dict()["obstacles"] != a.to_dict()["obstacles"]
