"""The compiled threshold distance (`collision.distance`, `_distance_kernel`) against shapely's distance to the
obstacles' union: the same verdict outside a band of rounding about the limit, on random polylines among random
obstacles (overlapping, with holes, non-convex), and at exact contacts."""

import math

import numpy as np
import pytest
import shapely

from starplanner import _jit
from starplanner.collision.distance import ObstacleDistance

pytestmark = pytest.mark.skipif(not _jit.enabled(), reason="the compiled kernel is switched off")


def _obstacles(rng):
    obs = []
    for _ in range(rng.integers(1, 7)):
        cx, cy = rng.uniform(0, 10, 2)
        n = rng.integers(3, 9)
        ang = np.sort(rng.uniform(0, 2 * math.pi, n))
        r = rng.uniform(0.3, 2.0, n)
        poly = shapely.Polygon(np.stack([cx + r * np.cos(ang), cy + r * np.sin(ang)], axis=1))
        if not poly.is_valid:
            continue
        if rng.random() < 0.3:
            poly = poly.difference(shapely.Point(cx, cy).buffer(0.2, 4))  # a hole (or a bite)
        obs += list(getattr(poly, "geoms", [poly]))
    return [o for o in obs if o.geom_type == "Polygon" and not o.is_empty]


def test_the_compiled_threshold_distance_is_shapelys_outside_rounding():
    rng = np.random.default_rng(3)
    checked = near = 0
    for _ in range(60):
        obs = _obstacles(rng)
        if not obs:
            continue
        od, union = ObstacleDistance(obs), shapely.union_all(obs)
        lines = []
        for _ in range(200):
            n = int(rng.integers(1, 6))
            p0 = rng.uniform(-1, 11, 2)
            lines.append(p0 + np.cumsum(rng.normal(0, 0.7, (n, 2)), axis=0) * (np.arange(n)[:, None] > 0))
        # exact contacts too: a polyline from an obstacle vertex, one along an edge
        for o in obs[:3]:
            xy = np.asarray(o.exterior.coords)
            lines += [np.array([xy[0], xy[0] + [3.0, 0.1]]), np.array([xy[0], 0.5 * (xy[0] + xy[1])])]
        limits = rng.uniform(0.0, 1.0, len(lines))
        got = od.near(lines, limits)
        dist = shapely.distance(np.array([shapely.LineString(p) if len(p) > 1 else shapely.Point(p[0])
                                          for p in lines], dtype=object), union)
        clear = np.abs(dist - limits) > 1e-9
        assert np.array_equal(got[clear], (dist < limits)[clear])
        checked += int(clear.sum())
        near += int(got.sum())
    assert checked > 10_000 and 0.2 * checked < near < 0.8 * checked


def test_compiled_footprint_clearances_are_the_references():
    """`CollisionChecker.clearances` (compiled) against `ReferenceChecker.clearances` (shapely) on study scenes
    (a rear-axle car among them) and random worlds: within rounding, 0 exactly where the reference says 0."""
    from starplanner.collision import ReferenceChecker
    from starplanner.suites import suite

    rng = np.random.default_rng(11)
    scenes = [suite(name)[0] for name in ("hard-clutter", "hard-slots", "hard-axle", "heldout-bays", "narrow")]
    checked = zero = 0
    for scene in scenes:
        fast, ref = scene.checker, ReferenceChecker(scene.world)
        x0, y0, x1, y1 = scene.bounds
        poses = np.column_stack([rng.uniform(x0, x1, 3000), rng.uniform(y0, y1, 3000),
                                 rng.uniform(-math.pi, math.pi, 3000)])
        got, want = fast.clearances(poses), ref.clearances(poses)
        assert np.allclose(got, want, rtol=0, atol=1e-9)
        assert np.array_equal(got == 0, want == 0)
        checked += len(poses)
        zero += int((want == 0).sum())
    assert checked == 15_000 and 0.05 * checked < zero < 0.9 * checked


def test_the_visibility_screen_only_blocks_what_shapely_blocks():
    """`SegmentTester.free_one` answers "blocked" without shapely where the compiled screen finds a sure proper
    crossing of an obstacle edge (`segment_crosses`): on corner-to-corner and random segments of study scenes'
    free regions every such verdict is shapely's, and the screen decides most blocked corner segments."""
    from starplanner.collision import _distance_kernel as dk
    from starplanner.star.candidates import CornerSource
    from starplanner.star.offset import offset_environment
    from starplanner.suites import suite

    rng = np.random.default_rng(4)
    screened = blocked = 0
    for name in ("hard-clutter", "hard-gaps", "hard-bays", "heldout-clutter", "paper"):
        scene = suite(name)[0]
        src = CornerSource(offset_environment(scene, 2.0), True)
        tester, xy = src.tester, src.corners.xy
        x0, y0, x1, y1 = scene.bounds
        pts = np.vstack([xy, np.column_stack([rng.uniform(x0, x1, 40), rng.uniform(y0, y1, 40)])])
        i, j = rng.integers(0, len(pts), (2, 1500))
        for a, b in zip(pts[i], pts[j], strict=True):
            free = bool(tester.free(a, b)[0])
            if dk.segment_crosses(a[0], a[1], b[0], b[1], tester._edges, tester._tau):
                assert not free, (name, a, b)
                screened += 1
            blocked += not free
    assert blocked > 1000 and screened > 0.7 * blocked
