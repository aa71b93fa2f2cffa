import math

import numpy as np
import pytest

from starplanner.path import Path, Primitive, arc, flipped_path, line, transform_for_goal
from starplanner.scene import Pose


def test_line_then_quarter_arc_end_pose_and_length():
    p = Path([line(Pose(0, 0, 0), 2.0), arc(Pose(2, 0, 0), math.pi / 2 * 3.0, 1 / 3.0)])
    assert p.length == pytest.approx(2 + 1.5 * math.pi)
    e = p.end
    assert (e.x, e.y, e.theta) == pytest.approx((5.0, 3.0, math.pi / 2))
    assert p.cusps == 0 and p.max_curvature == pytest.approx(1 / 3)


def test_reverse_arc_turns_the_heading_the_other_way():
    # reversing with left steering: heading decreases, the car moves backwards around the left centre
    p = arc(Pose(0, 0, 0), math.pi / 2, 1.0, direction=-1)
    e = p.end
    assert (e.x, e.y, e.theta) == pytest.approx((-1.0, 1.0, -math.pi / 2))
    assert p.centre == pytest.approx((0.0, 1.0))


def test_three_point_turn_has_two_cusps():
    a = arc(Pose(0, 0, 0), 1.0, 1.0, 1)
    b = arc(a.end, 1.0, -1.0, -1)
    c = arc(b.end, 1.0, 1.0, 1)
    path = Path([a, b, c])
    assert path.cusps == 2
    assert path.junction_errors()[0][1:] == pytest.approx((0.0, 0.0))


def test_zero_length_pieces_do_not_count_as_cusps():
    a = line(Pose(0, 0, 0), 1.0, 1)
    z = line(a.end, 0.0, -1)
    b = line(a.end, 1.0, 1)
    assert Path([a, z, b]).cusps == 0


def test_sampling_keeps_every_primitive_end_and_shows_cusps_twice():
    a = line(Pose(0, 0, 0), 1.03, 1)
    b = line(a.end, 0.5, -1)
    s = Path([a, b]).sample(0.1)
    cusp_rows = s[np.isclose(s[:, 0], 1.03)]
    assert sorted(cusp_rows[:, 3].tolist()) == [-1.0, 1.0]
    assert s[0, :2] == pytest.approx([0, 0]) and s[-1, :2] == pytest.approx([0.53, 0])
    steps = np.hypot(np.diff(s[:, 0]), np.diff(s[:, 1]))
    assert steps.max() <= 0.1 + 1e-12


def test_from_poses_recovers_an_arc_exactly():
    a = arc(Pose(1, 2, 0.3), 2.0, 0.5, 1)
    samples = a.pose_at(np.linspace(0, 2.0, 21))
    p = Path.from_poses(samples)
    assert p.length == pytest.approx(2.0)
    assert p.end.distance(a.end) < 1e-9 and p.end.heading_error(a.end) < 1e-9
    assert p.max_curvature == pytest.approx(0.5)
    assert max(h for _, _, h in p.junction_errors()) < 1e-9


def test_from_poses_infers_reverse_motion():
    a = line(Pose(0, 0, 0), 1.0, -1)
    p = Path.from_poses(a.pose_at(np.linspace(0, 1, 5)))
    assert all(q.direction == -1 for q in p.primitives)


def test_goal_transform_reverses_order_and_keeps_trace():
    m = Path([line(Pose(0, 0, math.pi), 1.0, 1), arc(Pose(-1, 0, math.pi), 1.0, 1.0, 1)])
    t = transform_for_goal(m)
    assert t.end.distance(Pose(0, 0, 0)) < 1e-12 and t.end.heading_error(Pose(0, 0, 0)) < 1e-12
    assert t.start.distance(m.end) < 1e-12
    assert t.length == pytest.approx(m.length)
    assert max(h for _, _, h in t.junction_errors()) < 1e-12


def test_primitive_rejects_bad_values():
    with pytest.raises(ValueError):
        Primitive(Pose(0, 0, 0), -1.0)
    with pytest.raises(ValueError):
        Primitive(Pose(0, 0, 0), 1.0, 0.0, 0)


def test_flipped_path_keeps_the_trace_and_turns_the_body_round():
    m = Path([line(Pose(1, 2, 0.4), 1.5)])
    m = Path([*m.primitives, arc(m.end, 2.0, 0.5, -1)])
    m = Path([*m.primitives, arc(m.end, 1.0, -1.0)])
    f = flipped_path(m)
    a, b = m.sample(0.05), f.sample(0.05)
    assert b[:, :2] == pytest.approx(a[:, :2], abs=1e-12)  # the tracking point moves exactly as before
    assert np.cos(b[:, 2] - a[:, 2]) == pytest.approx(-np.ones(len(a)))  # heading + pi everywhere
    assert [p.direction for p in f.primitives] == [-p.direction for p in m.primitives]
    assert f.length == pytest.approx(m.length) and f.cusps == m.cusps
    assert max(h for _, _, h in f.junction_errors()) < 1e-12
    assert flipped_path(f).sample(0.05) == pytest.approx(a, abs=1e-12)  # flipping twice gives the path back
