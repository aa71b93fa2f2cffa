"""The occupancy grid (starplanner.collision.occupancy) and what the collision checker does with it.

What must hold: its two answers are one-sided (a box called clear holds no obstacle point, a point called inside
lies in an obstacle's interior, a far cell is farther than the reach from every obstacle), and a checker that
has built it gives exactly the verdicts and first collisions of one that has not, on motions that graze."""

import math

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from test_baselines_motion import cluttered, motions

from starplanner.collision import CollisionChecker
from starplanner.collision.occupancy import MAX_CELLS, OccupancyGrid
from starplanner.steering import motion_path


def _obstacles(seed: int, n: int = 8, size: float = 20.0):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        c = rng.uniform(0, size, 2)
        ang = np.sort(rng.uniform(0, 2 * math.pi, int(rng.integers(3, 7))))
        r = rng.uniform(0.2, 3.0)
        out.append(shapely.Polygon(np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang)])))
    return out


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), cell=st.sampled_from([0.05, 0.125, 0.3, 1.0]))
def test_clear_boxes_hold_no_obstacle_and_inside_points_are_inside(seed, cell):
    obs = _obstacles(seed)
    grid = OccupancyGrid.build((0, 0, 20, 20), obs, cell, 1e-6)
    union = shapely.union_all(obs)
    rng = np.random.default_rng(seed + 1)
    lo = rng.uniform(-1, 21, (400, 2))
    boxes = np.concatenate([lo, lo + rng.uniform(0, 2, (400, 2))], axis=1)
    clear = grid.boxes_clear(boxes)
    assert not shapely.intersects(shapely.box(*boxes[clear].T), union).any()
    assert clear.sum() > 0
    # boxes that touch an obstacle within a millionth are never called clear
    near = boxes[shapely.dwithin(shapely.box(*boxes.T), union, 1e-7)]
    assert not grid.boxes_clear(near).any()
    pts = rng.uniform(-1, 21, (2000, 2))
    inside = grid.points_inside(pts)
    assert shapely.contains_properly(union, shapely.points(pts[inside])).all()
    assert inside.sum() > 0 or cell >= 1.0  # coarse cells may be inside no obstacle


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000), reach=st.floats(0.1, 2.0))
def test_far_cells_are_farther_than_the_reach_from_every_obstacle(seed, reach):
    obs = _obstacles(seed)
    grid = OccupancyGrid.build((0, 0, 20, 20), obs, 0.25, 1e-6)
    far = grid.far_cells(reach)
    j, i = np.nonzero(far)
    assert len(i) > 0
    rng = np.random.default_rng(seed)
    # random points in the far cells, corners included
    u = rng.uniform(0, 1, (len(i), 2))
    u[:4] = [[0, 0], [1, 0], [0, 1], [1, 1]][: min(4, len(i))]
    x = grid.x0 + (i + u[:, 0]) * grid.cell
    y = grid.y0 + (j + u[:, 1]) * grid.cell
    d = shapely.distance(shapely.points(x, y), shapely.union_all(obs))
    assert d.min() > reach


def test_huge_scenes_get_coarser_cells_within_the_cap():
    grid = OccupancyGrid.build((0, 0, 1e5, 1e5), [shapely.box(10, 10, 20, 20)], 0.01, 1e-6)
    assert grid.nx * grid.ny <= MAX_CELLS
    assert not grid.boxes_clear(np.array([[15.0, 15.0, 15.1, 15.1]]))[0]
    assert grid.boxes_clear(np.array([[5e4, 5e4, 5e4 + 1, 5e4 + 1]]))[0]


def test_a_checker_with_the_grid_gives_the_same_verdicts_and_first_collisions():
    """Grazing motions (a third end within 1e-6 m of touching) in cluttered scenes, Reeds-Shepp and Dubins."""
    compared = colliding = 0
    for k in range(3):
        scene = cluttered(k)
        plain = CollisionChecker(scene.world)
        gridded = CollisionChecker(scene.world)
        assert gridded.grid.nx > 0  # built: from here on its sweeps and broad phase read it
        for space in ("rs", "dubins"):
            for a, b in motions(scene, 300, seed=50 + k):
                path = motion_path(a, b, 1.0, space)
                assert gridded.collides(path) is plain.collides(path)
                assert gridded.first_collision(path) == plain.first_collision(path)
                assert gridded.broad_phase(path) in (None, plain.first_collision(path) is None)
                compared += 1
                colliding += plain.collides(path)
    assert compared == 1800 and 300 < colliding < 1500


def test_chunked_hulls_are_the_per_primitive_hulls_exactly():
    """`_chunk_hulls` builds a chunk's hulls in one numpy pass; they must be the numbers `_block_hulls` gives
    primitive by primitive (the validator's `sweep_hulls` and `_confirm` use those), bit for bit."""
    scene = cluttered(4)
    checker = CollisionChecker(scene.world)
    n = 0
    for space in ("rs", "dubins"):
        for a, b in motions(scene, 200, seed=9):
            for chunk in checker._chunks(motion_path(a, b, 1.0, space)):
                per_block = np.concatenate([checker._block_hulls(p, t, g) for p, _, t, g in chunk])
                assert np.array_equal(checker._chunk_hulls(chunk), per_block)
                n += len(chunk) > 1
    assert n > 300


def test_the_compiled_broad_phase_gives_the_plain_samples_and_verdicts(monkeypatch):
    """starplanner.collision._sweep_kernel compiles `curve_points` and the grid lookups: it must give the plain
    functions' samples bit for bit and the same broad-phase verdicts (numba is a dependency: no skipping)."""
    from starplanner.collision import broad_phase
    from starplanner.collision.sweep import curve_points

    kernel = broad_phase.SWEEP_KERNEL
    assert kernel is not None, "the compiled broad phase did not load"
    scene = cluttered(5)
    checker = CollisionChecker(scene.world)
    assert checker.grid.nx > 0
    h = 0.25 * scene.vehicle.length
    paths = [motion_path(a, b, 1.0, space) for space in ("rs", "dubins") for a, b in motions(scene, 300, seed=3)]
    compiled = [checker.broad_phase(p) for p in paths]
    for p in paths:
        prims = np.array([(q.start.x, q.start.y, q.start.theta, q.length, q.curvature, q.direction)
                          for q in p.primitives])
        assert np.array_equal(kernel._curve(prims, h, 10**6), np.array(curve_points(p.primitives, h)))
    monkeypatch.setattr(broad_phase, "SWEEP_KERNEL", None)
    assert [checker.broad_phase(p) for p in paths] == compiled
    assert compiled.count(True) > 100 and compiled.count(False) > 100


def test_absurd_paths_get_no_broad_verdict_and_tiny_curvature_lines_do_not_turn():
    """An adversarial pass found these: a primitive too long to sample (its sample count once wrapped an int64
    in the compiled broad phase, which then called a colliding loop free), a sweep the checker refuses as too
    large (`first_collision` reports it colliding, so no broad verdict may say free), and a "line" with
    |curvature| <= 1e-12, which `pose_at` does not turn and the chunked hulls must not either."""
    import shapely as sh

    from starplanner.path import Path, Primitive
    from starplanner.scene import Pose, Vehicle
    from starplanner.world import World

    world = World((0, 0, 20, 20), (sh.box(10, 10, 11, 11),), Vehicle(1.0, 0.6, 1.0))
    for grid in (False, True):
        checker = CollisionChecker(world)
        if grid:
            assert checker.grid.nx > 0
        for length in (2.4e18, 1e19, 1.7e308):
            assert checker.broad_phase(Path([Primitive(Pose(5.0, 5.0, 0.1), length, 0.0, 1)])) is None
        loop = Path([Primitive(Pose(10.5, 9.0, 0.0), 2.4e18, 1.0, 1)])  # circles round through the box
        assert checker.broad_phase(loop) is None and checker.collides(loop)
        free_loops = Path([Primitive(Pose(3.0, 3.0, 0.0), 50_000.0, 1.0, 1)])  # > MAX_SWEEP_HULLS hulls
        assert checker.broad_phase(free_loops) is None and checker.collides(free_loops)
    checker = CollisionChecker(world)
    chunk = [(Primitive(Pose(0.0, 0.0, 0.3), 1500.0, 1e-12, 1), 0.0, np.array([0.0, 1500.0]), 0.0),
             (Primitive(Pose(1.0, 1.0, 0.3), 2.0, 1.0, 1), 1500.0, np.linspace(0, 2.0, 9), 1e-4)]
    per_block = np.concatenate([checker._block_hulls(p, t, g) for p, _, t, g in chunk])
    assert np.array_equal(checker._chunk_hulls(chunk), per_block)
