"""The compiled narrow phase against the shapely reference: the same verdicts on random poses and motions over
the study's suites (outside a band of the contact tolerance, where only "collision" may differ), the same
obstacle indices and first collisions, asymmetric bodies, the compiled steering's curves, the batch APIs, and
worlds the grid cannot or can barely hold. The issue's full size is `test_soak_*` (marked soak)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from starplanner.collision import CollisionChecker, body_box, body_reach, footprint_corners
from starplanner.collision.rows import primitives_array
from starplanner.motion import MotionCheck
from starplanner.scene import Pose, Vehicle
from starplanner.steering import motion_path
from starplanner.world import World

SUITES = ("paper", "random-medium", "random-dense", "nonconvex", "narrow", "parking", "warehouse", "bench-mr",
          "hard-racks", "hard-clutter")


def _worlds(per_suite: int):
    from starplanner.suites import suite

    for name in SUITES:
        for s in suite(name, per_suite):
            yield f"{name}/{s.name}", s.world


def _poses(world, n: int, rng) -> np.ndarray:
    b = world.bounds
    return np.column_stack([rng.uniform(b[0], b[2], n), rng.uniform(b[1], b[3], n), rng.uniform(-4, 4, n)])


def agree_on_poses(world, poses: np.ndarray) -> int:
    """Assert the compiled codes equal the reference's, or differ conservatively within the contact tolerance;
    returns how many differ."""
    c, r = CollisionChecker(world), CollisionChecker(world, exact="shapely")
    got, want = c.pose_codes(poses), r.pose_codes(poses)
    differ = np.flatnonzero(got != want)
    if len(differ):
        assert (got[differ] >= 0).all() and (want[differ] == -1).all(), poses[differ[:3]]
        # colliding only: the unshrunk footprint touches (within the band)
        assert not r.poses_valid(poses[differ], grow=c.contact_tolerance).any(), poses[differ[:3]]
    assert np.array_equal(c.poses_valid(poses), got == -1)
    return len(differ)


def _motions(world, n: int, rng):
    b = world.bounds
    R = world.vehicle.turning_radius
    for _ in range(n):
        a = Pose(rng.uniform(b[0], b[2]), rng.uniform(b[1], b[3]), rng.uniform(-math.pi, math.pi))
        d, ang = rng.uniform(0.2, 5.0), rng.uniform(-math.pi, math.pi)
        yield a, Pose(a.x + d * math.cos(ang), a.y + d * math.sin(ang), rng.uniform(-math.pi, math.pi)), R


def agree_on_motions(world, motions, space: str = "rs") -> tuple[int, int]:
    """Assert the compiled sweep's first collision is the reference's (place within the sweep tolerance, the same
    obstacle) and its yes/no verdicts the same; returns (motions, colliding)."""
    c, r = CollisionChecker(world), CollisionChecker(world, exact="shapely")
    paths = [motion_path(a, b, R, space) for a, b, R in motions]
    got, want = c.first_collisions(paths), [r.first_collision(p) for p in paths]
    for p, g, w in zip(paths, got, want, strict=True):
        assert (g is None) == (w is None), (p, g, w)
        if w is not None:
            assert abs(g.s - w.s) <= c.sweep_tolerance and g.what == w.what, (p, g, w)
    assert c.paths_free(paths).tolist() == [w is None for w in want]
    return len(paths), sum(w is not None for w in want)


def test_poses_agree_with_the_reference_over_the_suites():
    rng = np.random.default_rng(1)
    total = 0
    for _, world in _worlds(1):
        total += agree_on_poses(world, _poses(world, 1000, rng)) >= 0
    assert total == len(SUITES)


def test_motions_agree_with_the_reference_over_the_suites():
    rng = np.random.default_rng(2)
    n = colliding = 0
    for _, world in _worlds(1):
        m, k = agree_on_motions(world, list(_motions(world, 100, rng)))
        n, colliding = n + m, colliding + k
    assert n == 100 * len(SUITES) and 0.1 * n < colliding < 0.9 * n


def test_grazing_and_dubins_motions_agree():
    from test_baselines_motion import cluttered, motions

    for k in range(2):
        scene = cluttered(k)
        for space in ("rs", "dubins"):
            agree_on_motions(scene.world, [(a, b, 1.0) for a, b in motions(scene, 150, seed=20 + k)], space)


@pytest.mark.parametrize("rear", [0.1, 0.5, 0.85])
def test_asymmetric_bodies_agree_with_the_reference(rear):
    from test_baselines_motion import cluttered

    car = Vehicle(1.0, 0.6, 1.0, rear_overhang=rear)
    assert body_box(car) == (1.0 - rear, rear, 0.3)
    assert body_reach(car) == pytest.approx(math.hypot(max(1 - rear, rear), 0.3), rel=1e-15)
    world = World.unvalidated(cluttered(3).bounds, cluttered(3).obstacles, car)
    rng = np.random.default_rng(3)
    agree_on_poses(world, _poses(world, 3000, rng))
    agree_on_motions(world, list(_motions(world, 150, rng)))
    corners = footprint_corners(car, np.array([[0.0, 0.0, 0.0]]))[0]
    assert corners.tolist() == [[1 - rear, 0.3], [-rear, 0.3], [-rear, -0.3], [1 - rear, -0.3]]


def test_a_centred_body_box_is_the_half_length_bit_for_bit():
    v = Vehicle(0.937, 0.413, 1.3)
    assert body_box(v) == (0.5 * v.length, 0.5 * v.length, 0.5 * v.width)
    assert body_box(Vehicle(v.length, v.width, 1.3, rear_overhang=0.5 * v.length))[:2] == (0.5 * v.length,) * 2
    assert body_reach(v) == v.circumradius


def test_exact_contacts_are_touching_and_lowest_indices_are_reported():
    v = Vehicle(1.0, 0.6, 1.0)
    boxes = (shapely.box(10, 0, 12, 20), shapely.box(11, 4, 13, 6), shapely.box(10.5, 4.5, 11.5, 5.5))
    c = CollisionChecker(World((0, 0, 20, 20), boxes, v))
    assert c.pose_valid(Pose(9.5, 5, 0)) and c.pose_valid(Pose(9.5, 10, 0))  # front face on the wall
    assert c.pose_valid(Pose(5, 0.3, 0)) and c.pose_valid(Pose(19.5, 19.7, 0))  # on the bounds
    assert not c.pose_valid(Pose(9.51, 5, 0))
    assert c.pose_problem(Pose(11, 5, 0)) == "footprint collides with obstacle 0"  # inside all three
    assert c.pose_problem(Pose(12.6, 5, 0)) == "footprint collides with obstacle 1"
    assert c.pose_problem(Pose(0.45, 5, 0)) == "footprint leaves the bounds"
    assert c.pose_problem(Pose(math.nan, 5, 0)) == "footprint leaves the bounds"  # not finite: invalid


@pytest.mark.parametrize(("space", "symmetric"), [("rs", False), ("dubins", False), ("dubins", True)])
def test_the_compiled_motion_check_is_the_python_one(space, symmetric):
    """MotionCheck's one compiled call per motion (word, primitives, sweep) against the same check on the
    reference: the same verdicts, the same fractions and last valid poses."""
    from test_baselines_motion import cluttered, motions

    scene = cluttered(5)
    fast = MotionCheck(CollisionChecker(scene.world), 1.0, space, symmetric)
    slow = MotionCheck(CollisionChecker(scene.world, exact="shapely"), 1.0, space, symmetric)
    assert fast._compiled and not slow._compiled
    for a, b in motions(scene, 200, seed=4):
        assert fast.check(a, b) is slow.check(a, b)
        ok, frac, last = fast.first_invalid(a, b)
        ok2, frac2, last2 = slow.first_invalid(a, b)
        assert ok is ok2 and (last is None) == (last2 is None)
        length = motion_path(a, b, 1.0, space, symmetric).length
        assert abs(frac - frac2) * length <= fast.checker.sweep_tolerance
    assert fast.stats.invalid == slow.stats.invalid > 50


def test_the_compiled_reeds_shepp_curve_is_motion_path_bit_for_bit():
    from starplanner.steering import _word_kernel as wk

    rng = np.random.default_rng(5)
    out = np.empty((5, 6))
    for i in range(3000):
        R = rng.uniform(0.3, 3)
        a = Pose(*rng.uniform(-5, 5, 2), rng.uniform(-math.pi, math.pi))
        b = Pose(*rng.uniform(-5, 5, 2), rng.uniform(-math.pi, math.pi)) if i % 7 else \
            Pose(a.x + 1e-12 * (i % 2), a.y, a.theta)
        n = wk.rs_primitives(np.array([a.x, a.y, a.theta]), np.array([b.x, b.y, b.theta]), R, out)
        assert np.array_equal(out[:n], primitives_array(motion_path(a, b, R))), (a, b, R)


def test_compiled_primitive_ends_and_words_are_pythons_bit_for_bit():
    """The end planner's stroke ends (`primitive_ends`) are `Primitive.end`'s numbers, and the shortening DAG's
    batch of words (`rs_words`) is `Steer.path`'s rows with `Path.length`, `cusps_of` and the first direction."""
    from starplanner.path import Primitive, cusps_of, first_direction
    from starplanner.steering import Steer
    from starplanner.steering import _word_kernel as wk

    rng = np.random.default_rng(8)
    n = 20_000
    rows = np.column_stack([rng.uniform(-50, 50, n), rng.uniform(-50, 50, n), rng.uniform(-math.pi, math.pi, n),
                            rng.uniform(0, 3, n), rng.choice([0.0, 1.0, -1.0, 0.25, -0.0625, 1 / 3.7], n),
                            rng.choice([1.0, -1.0], n)])
    ends = wk.primitive_ends(rows)
    for r, e in zip(rows, ends, strict=True):
        p = Primitive(Pose(float(r[0]), float(r[1]), float(r[2])), float(r[3]), float(r[4]), int(r[5])).end
        assert (p.x, p.y, p.theta) == tuple(e)
    steer, b = Steer(1.3), Pose(0.4, -0.2, 2.0)
    starts = np.column_stack([rng.uniform(-5, 5, 500), rng.uniform(-5, 5, 500), rng.uniform(-math.pi, math.pi, 500)])
    starts[0] = (b.x, b.y, b.theta)  # a == b: the one zero-length primitive
    out, counts, summary = np.empty((500, 5, 6)), np.empty(500, dtype=np.int64), np.empty((500, 3))
    assert wk.rs_words(starts, np.array([b.x, b.y, b.theta]), 1.3, out, counts, summary) == -1
    for a, w, c, sm in zip(starts, out, counts, summary, strict=True):
        path = steer.path(Pose(*a), b)
        assert np.array_equal(w[:c], primitives_array(path))
        assert (sm[0], sm[1], sm[2]) == (path.length, cusps_of(path.primitives), first_direction(path.primitives))


def test_the_compiled_dubins_curve_is_motion_path_bit_for_bit():
    from starplanner.steering import _dubins_kernel as dk

    rng = np.random.default_rng(13)
    out = np.empty((3, 6))
    for i in range(3000):
        R = rng.uniform(0.3, 3)
        a = Pose(*rng.uniform(-5, 5, 2), rng.uniform(-math.pi, math.pi))
        b = Pose(*rng.uniform(-5, 5, 2), rng.uniform(-math.pi, math.pi)) if i % 7 else \
            Pose(a.x + 1e-9 * (i % 2), a.y, a.theta)
        sym = bool(i % 2)
        n = dk.dubins_primitives(np.array([a.x, a.y, a.theta]), np.array([b.x, b.y, b.theta]),
                                 math.hypot(b.x - a.x, b.y - a.y), R, sym, out)
        assert np.array_equal(out[:n], primitives_array(motion_path(a, b, R, "dubins", sym))), (a, b, R, sym)


def test_batch_apis_give_the_single_answers():
    from test_baselines_motion import cluttered, motions

    from starplanner.path import Path, Primitive

    scene = cluttered(6)
    c = CollisionChecker(scene.world)
    paths = [motion_path(a, b, 1.0) for a, b in motions(scene, 200, seed=6)]
    assert c.paths_free(paths).tolist() == [c.path_free(p) for p in paths]
    assert c.rows_free([primitives_array(p) for p in paths]).tolist() == c.paths_free(paths).tolist()
    assert CollisionChecker(scene.world, exact="shapely").rows_free([primitives_array(p) for p in paths[:40]]
                                                                    ).tolist() == c.paths_free(paths[:40]).tolist()
    assert c.first_collisions(paths) == [c.first_collision(p) for p in paths]
    prims = np.concatenate([primitives_array(p) for p in paths])
    one = [Path([Primitive(Pose(*r[:3]), r[3], r[4], int(r[5]))]) for r in prims]
    assert c.primitives_free(prims).tolist() == [c.path_free(p) for p in one]
    ref = CollisionChecker(scene.world, exact="shapely")
    assert ref.primitives_free(prims[:50]).tolist() == c.primitives_free(prims[:50]).tolist()
    # the first free row of each group of three, its later rows unswept: the answer the single verdicts give
    triples = prims[:len(prims) // 3 * 3]
    free = c.primitives_free(triples).reshape(-1, 3)
    want = [3 * g + int(row.argmax()) if row.any() else -1 for g, row in enumerate(free)]
    assert c.first_free(triples, 3).tolist() == want and ref.first_free(triples[:48], 3).tolist() == want[:16]
    assert -1 in want and len(set(w % 3 for w in want if w >= 0)) == 3  # groups with no, a first, a later free row
    for rows, group in ((triples[:4], 3), (triples[:3], 0), (triples[:3], -3), (triples[:3], 1.5)):
        with pytest.raises(ValueError, match="groups of"):
            c.first_free(rows, group)
    hits = c.primitive_first_hits(prims)  # where each primitive alone first collides, no Path built
    want = [c.first_collision(p) for p in one]
    assert hits.tolist() == [math.inf if h is None else h.s for h in want]
    assert 0 < np.isinf(hits).sum() < len(hits)  # the motions both collide and miss
    sweep = c.sweep_tolerance
    back = ref.primitive_first_hits(prims[:50])  # the reference's answers: the same within the sweep's tolerance
    assert np.array_equal(np.isinf(back), np.isinf(hits[:50]))
    assert np.allclose(back[np.isfinite(back)], hits[:50][np.isfinite(back)], rtol=0, atol=4 * sweep)
    poses = _poses(scene.world, 300, np.random.default_rng(14))
    assert [c.pose_valid_xyt(*p) for p in poses] == c.poses_valid(poses).tolist()


def test_a_polygon_of_100k_vertices_works_within_bounded_time_and_memory():
    import time
    import tracemalloc

    t = np.linspace(0, 2 * math.pi, 100_000, endpoint=False)
    r = 8 + 0.3 * np.sin(37 * t)  # a wavy ring about (15, 15)
    star = shapely.Polygon(np.column_stack([15 + r * np.cos(t), 15 + r * np.sin(t)]))
    world = World((0, 0, 30, 30), (star, shapely.box(1, 1, 2, 2)), Vehicle(1.0, 0.6, 1.0))
    c = CollisionChecker(world)
    tracemalloc.start()
    t0 = time.perf_counter()
    core = c.core
    build_s = time.perf_counter() - t0
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert core is not None and c.core_problem is None
    assert build_s < 5.0 and peak < 200e6, (build_s, peak)
    agree_on_poses(world, _poses(world, 3000, np.random.default_rng(7)))
    agree_on_motions(world, list(_motions(world, 60, np.random.default_rng(8))))


def test_self_touching_and_unrepresentable_polygons_work_or_fall_back_with_one_line():
    v = Vehicle(1.0, 0.6, 1.0)
    # one ring, two squares touching at (10, 10): shapely calls it invalid; the compiled core holds its edges
    bow = shapely.Polygon([(8, 8), (10, 8), (10, 10), (12, 10), (12, 12), (10, 12), (10, 10), (8, 10)])
    c = CollisionChecker(World.unvalidated((0, 0, 20, 20), (bow,), v))
    assert c.core is not None
    assert not c.pose_valid(Pose(9, 9, 0)) and not c.pose_valid(Pose(11, 11, 0))  # in either square
    assert c.pose_valid(Pose(11.0, 8.6, 0)) and c.pose_valid(Pose(9.0, 11.4, 0))  # in the empty quadrants
    bad = shapely.Polygon([(1, 1), (2, 1), (2, 2)])
    bad = shapely.set_coordinates(bad, np.array([[1, 1], [np.inf, 1], [2, 2], [1, 1]]))
    c2 = CollisionChecker(World.unvalidated((0, 0, 20, 20), (shapely.box(5, 5, 6, 6), bad), v))
    assert c2.core is None and c2.core_problem == "obstacle 1: a vertex is not finite"
    assert not c2.pose_valid(Pose(5.5, 5.5, 0)) and c2.pose_valid(Pose(15, 15, 0))  # the reference answers


def test_obstacles_beyond_the_bounds_and_holes():
    v = Vehicle(1.0, 0.6, 1.0)
    huge = shapely.Polygon([(-1e4, -1e4), (1e4, -1e4), (1e4, 1e4), (-1e4, 1e4)],
                           [[(2, 2), (18, 2), (18, 18), (2, 18)]])  # everything but a 16 m square
    world = World.unvalidated((0, 0, 20, 20), (huge, shapely.box(-50, 9, 70, 10)), v)
    agree_on_poses(world, _poses(world, 3000, np.random.default_rng(9)))
    agree_on_motions(world, list(_motions(world, 100, np.random.default_rng(10))))


def test_the_plain_fallback_answers_without_numba():
    """STARPLANNER_NO_JIT=1: no compiled module loads and every answer is the reference's."""
    import os
    import subprocess
    import sys

    code = ("import shapely; from starplanner.collision import CollisionChecker, compiled; "
            "from starplanner.world import World; from starplanner.scene import Pose, Vehicle; "
            "from starplanner.motion import MotionCheck; "
            "w = World((0, 0, 20, 20), (shapely.box(9, 0, 11, 20),), Vehicle(1.0, 0.6, 1.0)); "
            "c = CollisionChecker(w); m = MotionCheck(c, 1.0); "
            "assert compiled._pk is None and c.core is None and not m._compiled; "
            "import sys; assert not [k for k in sys.modules if k.endswith('_kernel')], sys.modules; "
            "assert c.pose_valid(Pose(5, 5, 0)) and not c.pose_valid(Pose(10, 5, 0)); "
            "assert not m.check(Pose(5, 5, 0), Pose(15, 5, 0)) and m.check(Pose(3, 5, 0), Pose(6, 6, 0.5)); "
            "print('plain ok')")
    env = dict(os.environ, STARPLANNER_NO_JIT="1")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and "plain ok" in out.stdout, out.stderr


@pytest.mark.soak
def test_soak_a_million_poses_and_100k_motions_agree():
    """The issue's size: 10^6 random poses and 10^5 random Reeds-Shepp motions over the suites."""
    rng = np.random.default_rng(11)
    worlds = list(_worlds(2))
    poses_each, motions_each = -(-10**6 // len(worlds)), -(-10**5 // len(worlds))
    differ = colliding = 0
    for _, world in worlds:
        differ += agree_on_poses(world, _poses(world, poses_each, rng))
        colliding += agree_on_motions(world, list(_motions(world, motions_each, rng)))[1]
    print(f"soak: {len(worlds)} worlds, {poses_each * len(worlds)} poses ({differ} conservative differences), "
          f"{motions_each * len(worlds)} motions ({colliding} colliding)")


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31), st.sampled_from([0.0, 1e-9, 1e-7, 1e-3]))
def test_property_grazing_poses_agree(seed, gap):
    """Poses placed against an obstacle's vertex or edge (touching, or `gap` off or into it), axis-aligned and
    not: exact contacts must come out as the reference says, or conservatively."""
    rng = np.random.default_rng(seed)
    ang = np.sort(rng.uniform(0, 2 * math.pi, rng.integers(3, 7)))
    poly = shapely.Polygon(np.column_stack([10 + 2 * np.cos(ang), 10 + 2 * np.sin(ang)])).convex_hull
    if rng.random() < 0.3:
        poly = shapely.box(8.0, 8.5, 11.5, 12.0)
    world = World((0, 0, 20, 20), (poly, shapely.box(3, 3, 4, 4)), Vehicle(1.0, 0.6, 1.0))
    poses = []
    for (x, y) in np.asarray(poly.exterior.coords)[:-1]:
        for th in (0.0, math.pi / 2, rng.uniform(-math.pi, math.pi)):
            for sign in (-1.0, 1.0):
                dx = 0.5 + sign * gap
                poses.append((x - dx * math.cos(th), y - dx * math.sin(th), th))  # front face's centre on it
                poses.append((x - dx, y - 0.3 - sign * gap, 0.0))  # front-left corner on it
    agree_on_poses(world, np.array(poses))


def test_the_compiled_hull_is_shapelys():
    from starplanner.collision import _geom_kernel as gk

    rng = np.random.default_rng(12)
    hx, hy = np.empty(9), np.empty(9)
    for _ in range(500):
        pts = rng.uniform(-1, 1, (8, 2))
        if rng.random() < 0.3:
            pts[4:] = pts[:4] + rng.uniform(-1, 1, 2)  # two translated copies, as a line's hull
        m = gk.hull(pts[:, 0].copy(), pts[:, 1].copy(), 8, hx, hy)
        ref = shapely.convex_hull(shapely.multipoints(pts))
        mine = shapely.Polygon(np.column_stack([hx[:m], hy[:m]]))
        assert mine.is_valid and mine.exterior.is_ccw and abs(mine.area - ref.area) <= 1e-12


@pytest.mark.parametrize("exact", ["compiled", "shapely"])
def test_bounds_admit_one_contact_tolerance_not_two(exact):
    """A 1 x 0.6 m body touching the wall is inside; 100 nm beyond it (more than the 60 nm contact tolerance,
    less than twice it) is outside, in the compiled checks and the shapely reference alike."""
    world = World((0.0, 0.0, 10.0, 10.0), [], Vehicle(1.0, 0.6, 1.0))
    c = CollisionChecker(world, exact=exact)
    assert c.contact_tolerance == pytest.approx(6e-8)
    assert c.pose_valid(Pose(0.5, 5.0, 0.0)) and c.pose_valid(Pose(9.5, 5.0, 0.0))  # rear / front face on the wall
    assert not c.pose_valid(Pose(0.5 - 1e-7, 5.0, 0.0)) and not c.pose_valid(Pose(9.5 + 1e-7, 5.0, 0.0))
    assert not c.pose_valid(Pose(5.0, 0.3 - 1e-7, 0.0)) and c.pose_valid(Pose(5.0, 0.3, 0.0))
    assert c.pose_codes(np.array([[0.5 - 1e-7, 5.0, 0.0]]))[0] == -2  # the bounds' code
