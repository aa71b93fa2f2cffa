import math

import pytest
from conftest import ompl_length, random_queries

from starplanner.scene import Pose
from starplanner.steering import dubins


def _ompl(a, b, R):
    return ompl_length(a, b, R, reverse=False)


def test_lengths_equal_ompl_on_random_queries():
    for R, a, b in random_queries(4, 400):
        w = dubins.shortest_word(a, b, R)
        assert w.length * R == pytest.approx(_ompl(a, b, R), rel=1e-9)
        p = w.to_path(a, R)
        assert all(q.direction == 1 for q in p.primitives)


def test_nearly_aligned_poses_get_no_spurious_loop():
    # a state pair from an OMPL solution: turn 0.1018 rad left, then straight; rounding once made it a full loop
    a, b = Pose(1.0, 1.0, 0.0), Pose(7.682876025972154, 1.677298555093906, 0.10177383224808079)
    assert dubins.distance(a, b, 1.0) == pytest.approx(_ompl(a, b, 1.0))
    assert dubins.distance(a, b, 1.0) < 6.72


def test_straight_ahead_and_u_turn():
    assert dubins.distance(Pose(0, 0, 0), Pose(5, 0, 0), 1.0) == pytest.approx(5.0)
    assert dubins.distance(Pose(0, 0, 0), Pose(0, 2, math.pi), 1.0) == pytest.approx(math.pi)


def test_identical_poses_up_to_rounding_are_a_zero_length_path():
    a = Pose(5.81, 4.49, 0.5020606)
    b = Pose(5.81 + 1e-9, 4.49, 0.5020606 - 1e-9)
    assert dubins.distance(a, b, 1.0) == pytest.approx(_ompl(a, b, 1.0)) and dubins.distance(a, b, 1.0) < 1e-6
