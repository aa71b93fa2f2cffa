"""The shapely reference's own invariants, which the compiled sweep is held to (its chunked hulls are the
per-primitive hulls bit for bit), and absurd paths: no broad verdict for what the sweep refuses, in both
implementations."""

import numpy as np
import pytest
import shapely
from test_baselines_motion import cluttered, motions

from starplanner.collision import CollisionChecker
from starplanner.path import Path, Primitive
from starplanner.scene import Pose, Vehicle
from starplanner.steering import motion_path
from starplanner.world import World


def test_chunked_hulls_are_the_per_primitive_hulls_exactly():
    """`_chunk_hulls` builds a chunk's hulls in one numpy pass; they must be the numbers `_block_hulls` gives
    primitive by primitive (the validator's `sweep_hulls` and `_confirm` use those), bit for bit."""
    scene = cluttered(4)
    checker = CollisionChecker(scene.world, exact="shapely")
    n = 0
    for space in ("rs", "dubins"):
        for a, b in motions(scene, 200, seed=9):
            for chunk in checker._chunks(motion_path(a, b, 1.0, space)):
                per_block = np.concatenate([checker._block_hulls(p, t, g) for p, _, t, g in chunk])
                assert np.array_equal(checker._chunk_hulls(chunk), per_block)
                n += len(chunk) > 1
    assert n > 300


@pytest.mark.parametrize("exact", ["compiled", "shapely"])
def test_absurd_paths_get_no_broad_verdict_and_tiny_curvature_lines_do_not_turn(exact):
    """An adversarial pass found these: a primitive too long to sample (its sample count once wrapped an int64
    in a compiled broad phase, which then called a colliding loop free), a sweep the checker refuses as too
    large (`first_collision` reports it colliding, so no broad verdict may say free), and a "line" with
    |curvature| <= 1e-12, which `pose_at` does not turn and the chunked hulls must not either."""
    world = World((0, 0, 20, 20), (shapely.box(10, 10, 11, 11),), Vehicle(1.0, 0.6, 1.0))
    checker = CollisionChecker(world, exact=exact)
    for length in (2.4e18, 1e19, 1.7e308):
        assert checker.broad_phase(Path([Primitive(Pose(5.0, 5.0, 0.1), length, 0.0, 1)])) in (None, False)
    loop = Path([Primitive(Pose(10.5, 9.0, 0.0), 2.4e18, 1.0, 1)])  # circles round through the box
    assert checker.broad_phase(loop) is None and checker.collides(loop)
    free_loops = Path([Primitive(Pose(3.0, 3.0, 0.0), 50_000.0, 1.0, 1)])  # > MAX_SWEEP_HULLS hulls
    assert checker.broad_phase(free_loops) is None and checker.collides(free_loops)
    assert "unbounded sweep" in checker.first_collision(free_loops).what
    ref = CollisionChecker(world, exact="shapely")
    chunk = [(Primitive(Pose(0.0, 0.0, 0.3), 1500.0, 1e-12, 1), 0.0, np.array([0.0, 1500.0]), 0.0),
             (Primitive(Pose(1.0, 1.0, 0.3), 2.0, 1.0, 1), 1500.0, np.linspace(0, 2.0, 9), 1e-4)]
    per_block = np.concatenate([ref._block_hulls(p, t, g) for p, _, t, g in chunk])
    assert np.array_equal(ref._chunk_hulls(chunk), per_block)
    tiny = Path([Primitive(Pose(2.0, 2.0, 0.3), 15.0, 1e-12, 1)])
    assert checker.first_collision(tiny) == ref.first_collision(tiny)
