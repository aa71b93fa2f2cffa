import json
import math
import os
from pathlib import Path

import matplotlib
import pytest
from hypothesis import settings

from starplanner.scene import Pose, Scene, Vehicle, scene_from_dict

# CI runs the same examples every time (HYPOTHESIS_PROFILE=ci), so a red build is reproducible; a local run
# draws new ones and keeps searching.
matplotlib.use("Agg")  # the tests draw to files, as the entry points do
settings.register_profile("ci", derandomize=True, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = {
    "name": "example",
    "bounds": [0, 0, 25, 20],
    "obstacles": [[[5, 5], [9, 5], [9, 9], [5, 9]], [[14, 2], [18, 3], [16, 8]]],
    "vehicle": {"length": 1.0, "width": 0.6, "turning_radius": 1.0},
    "start": [1, 1, 0],
    "goal": [23, 18, 0],
}


@pytest.fixture
def example_dict():
    return json.loads(json.dumps(EXAMPLE))


@pytest.fixture
def example_scene():
    return scene_from_dict(json.loads(json.dumps(EXAMPLE)))


def empty_scene(start=(2, 2, 0), goal=(10, 6, math.pi / 2), bounds=(0, 0, 20, 20), R=1.0, obstacles=()):
    return Scene.build("empty", bounds, tuple(obstacles), Vehicle(1.0, 0.6, R), Pose(*start), Pose(*goal))


def unchecked_scene(bounds, obstacles, vehicle, start, goal, name="unchecked"):
    """A scene whose world is validated and whose poses are not (tests of checks at colliding poses)."""
    from starplanner.world import World

    s = object.__new__(Scene)
    for key, value in (("world", World(bounds, obstacles, vehicle)), ("start", start), ("goal", goal),
                       ("name", name), ("note", "")):
        object.__setattr__(s, key, value)
    return s


def random_queries(seed: int, n: int):
    """n seeded (R, start, goal) queries for the cross-checks against OMPL: R in [0.3, 3], poses in [-4, 4]^2."""
    import numpy as np

    rng = np.random.default_rng(seed)
    for _ in range(n):
        R = rng.uniform(0.3, 3)
        a = Pose(*rng.uniform(-4, 4, 2), rng.uniform(-math.pi, math.pi))
        b = Pose(*rng.uniform(-4, 4, 2), rng.uniform(-math.pi, math.pi))
        yield R, a, b


def ompl_length(a: Pose, b: Pose, R: float, reverse: bool) -> float:
    """OMPL's Reeds-Shepp (reverse) or Dubins distance between two poses."""
    from starplanner.steering.reeds_shepp import ompl_distance

    return ompl_distance(R, reverse=reverse)((a.x, a.y, a.theta), (b.x, b.y, b.theta))
