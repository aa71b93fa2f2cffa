import math

import pytest
from conftest import empty_scene

from starplanner.metrics import evaluate
from starplanner.path import Path, arc, line
from starplanner.scene import Pose


def test_quarter_circle_of_radius_R():
    R = 2.0
    s = empty_scene(start=(5, 5, 0), goal=(7, 7, math.pi / 2), R=R)
    p = Path([arc(Pose(5, 5, 0), math.pi * R / 2, 1 / R)])
    m = evaluate(p, s)
    assert m.valid, m.problems
    assert m.length == pytest.approx(math.pi * R / 2)
    assert m.max_curvature == pytest.approx(1 / R)
    assert m.normalized_curvature == pytest.approx(math.pi / 2)
    assert m.aol == pytest.approx(1 / R)
    assert m.goal_position_error < 1e-12


def test_too_tight_turn_is_invalid():
    s = empty_scene(start=(5, 5, 0), goal=(6, 6, math.pi / 2), R=2.0)
    m = evaluate(Path([arc(Pose(5, 5, 0), math.pi / 2, 1.0)]), s)
    assert not m.valid and any("curvature" in p for p in m.problems)


def test_kink_and_missed_goal_are_invalid():
    s = empty_scene(start=(2, 2, 0), goal=(6, 2, 0.5))
    p = Path([line(Pose(2, 2, 0), 2.0), line(Pose(4, 2, 0.5), 2.0)])
    m = evaluate(p, s)
    assert not m.valid
    assert any("heading jumps" in q for q in m.problems)
    assert any("does not reach the goal" in q for q in m.problems)


def test_collision_and_clearance(example_scene):
    p = Path([line(Pose(1, 7, 0), 10.0)])
    m = evaluate(p, example_scene)
    assert not m.collision_free and m.first_collision_what == "obstacle 0"
    assert m.first_collision_s == pytest.approx(5 - 1 - 0.5, abs=1e-3)
    assert m.min_clearance == 0.0


def test_cusps_counted():
    s = empty_scene(start=(5, 5, 0), goal=(5, 5, 0))
    p = Path([line(Pose(5, 5, 0), 1.0, 1), line(Pose(6, 5, 0), 1.0, -1)])
    m = evaluate(p, s)
    assert m.valid and m.cusps == 1 and m.length == pytest.approx(2.0)
