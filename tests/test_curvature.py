"""No curvature is rounded to a line: the slightest arcs end where they really end, for the path, the sweep,
the validator and the planners (a turning radius of 1e12 m)."""

import math

import numpy as np
import pytest
import shapely

from starplanner import get_planner
from starplanner.collision import CollisionChecker
from starplanner.collision.sweep import curve_points
from starplanner.metrics import validate
from starplanner.path import Path, arc
from starplanner.scene import Pose, Scene, Vehicle

K, L = 1e-12, 1e7  # lateral deviation k L^2 / 2 = 50 m


def test_an_arc_of_curvature_1e12_and_1e7_m_ends_50_m_to_the_side():
    p = arc(Pose(0.0, 0.0, 0.0), L, K)
    end = p.end
    # exactly: x = sin(kL) / k, y = (1 - cos(kL)) / k = 2 sin^2(kL / 2) / k
    assert end.x == pytest.approx(math.sin(K * L) / K, abs=1e-6)
    assert end.y == pytest.approx(2 * math.sin(K * L / 2) ** 2 / K, abs=1e-9)
    assert end.y == pytest.approx(50.0, abs=1e-6) and end.theta == pytest.approx(1e-5, rel=1e-12)
    mid = p.pose_at(np.array([0.5 * L]))[0]
    assert mid[1] == pytest.approx(12.5, abs=1e-6)  # k t^2 / 2 at t = L / 2
    # reversed, and turning right: the same trace mirrored
    assert arc(Pose(0.0, 0.0, 0.0), L, -K).end.y == pytest.approx(-50.0, abs=1e-6)
    assert arc(Pose(0.0, 0.0, 0.0), L, K, -1).end.x == pytest.approx(-end.x, abs=1e-6)


@pytest.mark.parametrize("k", [1e-300, 5e-324, -1e-200])
def test_the_slightest_curvatures_are_arcs_with_line_like_ends(k):
    p = arc(Pose(1.0, 2.0, 0.3), 5.0, k)
    assert p.is_arc
    e = p.end
    assert (e.x, e.y) == pytest.approx((1.0 + 5 * math.cos(0.3), 2.0 + 5 * math.sin(0.3)), abs=1e-15)
    assert np.isfinite(p.pose_at(np.linspace(0, 5, 7))).all()


def test_poses_agree_with_the_sweep_curve_and_the_end_bit_for_bit():
    p = arc(Pose(0.0, 0.0, 0.2), L, K)
    h = L / 8
    pts = np.array(curve_points([p], h))
    want = p.pose_at(np.arange(9) * (L / 8))[:, :2]
    assert np.array_equal(pts, want)
    assert (float(want[-1, 0]), float(want[-1, 1])) == (p.end.x, p.end.y)


def _long_scene(obstacles=(), goal=None):
    v = Vehicle(1.0, 0.6, 1.0)
    e = arc(Pose(0.0, 0.0, 0.0), L, K).end
    goal = goal or Pose(e.x, e.y, e.theta)
    return Scene.build("long", (-10.0, -100.0, L + 10.0, 100.0), tuple(obstacles), v, Pose(0.0, 0.0, 0.0), goal)


def test_the_validator_sees_the_true_end_of_the_slightest_arc():
    path = Path([arc(Pose(0.0, 0.0, 0.0), L, K)])
    ok, problems = validate(path, _long_scene())
    assert ok, problems
    ok, problems = validate(path, _long_scene(goal=Pose(L, 0.0, 0.0)))  # the end of the line it was rounded to
    assert not ok and "does not reach the goal (off by 50 m" in problems[0]


def test_the_sweep_follows_the_slightest_arc_into_an_obstacle_its_tangent_line_misses():
    wall = shapely.box(0.5 * L - 1.0, 10.0, 0.5 * L + 1.0, 15.0)  # the arc passes at y = 12.5 there
    scene = _long_scene([wall])
    path = Path([arc(Pose(0.0, 0.0, 0.0), L, K)])
    hit = CollisionChecker(scene).first_collision(path)
    assert hit is not None and hit.what == "obstacle 0" and abs(hit.s - 0.5 * L) < 2.0
    ok, problems = validate(path, scene)
    assert not ok and "collides with obstacle 0" in problems[0]


def test_the_sweep_of_a_slight_arc_needs_few_hulls():
    checker = CollisionChecker(_long_scene())
    assert checker._sweep_count(arc(Pose(0.0, 0.0, 0.0), L, K)) < 1000
    assert checker._sweep_count(arc(Pose(0.0, 0.0, 0.0), 1e6, 1e-300)) == 1
    assert checker._sweep_count(arc(Pose(0.0, 0.0, 0.0), 1.0, 1e-20)) == 1


@pytest.mark.parametrize("name", ["reeds-shepp", "laumond"])
def test_planners_whose_arcs_have_a_radius_of_1e12_m_reach_the_goal(name):
    """Rounded to lines, the two arcs of this S (each 1.13e6 m long, 0.64 m to the side) never reached a goal
    2 m to the side: every path was refused by the validator."""
    v = Vehicle(1.0, 1.0, 1e12)
    scene = Scene.build("huge-R", (-10.0, -10.0, 3e6, 10.0), (), v, Pose(0.0, 0.0, 0.0), Pose(2.9e6, 2.0, 0.0))
    r = get_planner(name).plan(scene, time_limit=10)
    assert r.solved, r.reason
    assert any(p.is_arc and abs(p.curvature) <= 1e-12 for p in r.path.primitives)
    assert r.path.end.distance(scene.goal) < 1e-3


@pytest.mark.parametrize("name", ["reeds-shepp", "star", "laumond", "hybrid-astar", "ompl-rrtstar-rs"])
def test_every_planner_answers_at_a_turning_radius_of_1e15_m(name):
    """Arcs of curvature 1e-15 are arcs now: a motion check that divided by a hull angle rounded to 0 raised
    OverflowError (the sweep and the motion check count hulls without 1 - cos's cancellation)."""
    s = Scene.build("huge-R", (0, 0, 100, 100), (), Vehicle(1.0, 1.0, 1e15), Pose(10, 50, 0), Pose(90, 50, 0))
    r = get_planner(name).plan(s, time_limit=1.0, seed=1)
    assert r.solved or r.reason
