import math

import pytest
import shapely
from conftest import empty_scene, ompl_length, random_queries

from starplanner import get_planner, planners
from starplanner.reeds_shepp_planner import ompl_distance as scene_ompl_distance
from starplanner.scene import Pose
from starplanner.steering.reeds_shepp import shortest_path, words


def _ompl(a, b, R):
    return ompl_length(a, b, R, reverse=True)


def test_lengths_equal_ompl_on_random_queries():
    for R, a, b in random_queries(3, 400):
        p = shortest_path(a, b, R)
        assert p.length == pytest.approx(_ompl(a, b, R), rel=1e-9, abs=1e-9)
        assert p.end.distance(b) < 1e-7 and p.end.heading_error(b) < 1e-7
        assert p.max_curvature <= 1 / R + 1e-12


def test_hand_cases():
    # straight ahead; straight behind; a half circle to the left
    assert shortest_path(Pose(0, 0, 0), Pose(3, 0, 0), 1).length == pytest.approx(3)
    back = shortest_path(Pose(0, 0, 0), Pose(-2, 0, 0), 1)
    assert back.length == pytest.approx(2) and back.primitives[0].direction == -1
    assert shortest_path(Pose(0, 0, 0), Pose(0, 2, math.pi), 1).length == pytest.approx(math.pi)


def test_every_word_reaches_the_goal():
    a, b = Pose(0, 0, 0), Pose(0.3, 0.2, 2.5)
    ws = words(a, b, 1.0)
    assert len(ws) >= 2
    for w in ws:
        assert w.to_path(a, 1.0).end.distance(b) < 1e-7


def test_planner_solves_an_empty_scene_with_ompls_length():
    assert "reeds-shepp" in planners()
    s = empty_scene(start=(3, 3, 0.4), goal=(12, 9, -2.0))
    r = get_planner("reeds-shepp").plan(s)
    assert r.solved and r.planning_time > 0
    assert r.path.length == pytest.approx(scene_ompl_distance(s), rel=1e-9)


def test_planner_fails_cleanly_when_blocked():
    s = empty_scene(start=(3, 10, 0), goal=(15, 10, 0), obstacles=[shapely.box(8, 5, 10, 15)])
    r = get_planner("reeds-shepp").plan(s)
    assert r.status == "failed" and r.path is None
    assert "collides with obstacle 0" in r.reason
    assert r.rejected_path.length == pytest.approx(12.0) and r.path is None


def test_the_compiled_enumeration_gives_the_plain_python_words_bit_for_bit():
    """starplanner._rs_kernel compiles reeds_shepp's own base words; with numba present, every candidate (types
    and signed lengths, in order) and the shortest word must equal the plain-Python loop's exactly."""
    import math

    import numpy as np

    from starplanner.scene import Pose
    from starplanner.steering import reeds_shepp as rs

    assert rs._kernel is not None, "the compiled Reeds-Shepp search did not load (numba is a dependency)"
    rng = np.random.default_rng(11)
    for i in range(3000):
        x, y = (float(v) for v in rng.normal(size=2) * [0.01, 0.3, 3.0, 30.0][i % 4])
        phi = float(rng.uniform(-math.pi, math.pi)) if i % 7 else [0.0, math.pi, -math.pi, 1e-12][i % 4]
        assert rs._candidates(x, y, phi) == rs._python_candidates(x, y, phi)
        a, b = Pose(0.0, 0.0, 0.0), Pose(x, y, phi)
        rel = rs._relative(a, b, 1.0)  # the heading wrapped to [-pi, pi)
        assert rs.shortest_word(a, b, 1.0) == rs.shortest_verified(rs._python_candidates(*rel), a, b, 1.0)
