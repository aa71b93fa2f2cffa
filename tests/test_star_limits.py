"""The star planners' tolerances follow the vehicle, never the scene; they return within their time limit."""

import json
import math
import subprocess
import sys

import pytest
import shapely
from conftest import ROOT

from starplanner import get_planner
from starplanner.path import Primitive
from starplanner.plus.reverse import StarReversePlanner
from starplanner.scene import Pose, Scene, Vehicle
from starplanner.star.clearance import DiskClearance
from starplanner.star.presets import StarPaperPlanner, StarPlanner
from starplanner.star.shortest import k_shortest, lazy_visibility_astar
from starplanner.star.visibility import free_corners


@pytest.mark.parametrize("size", [20.0, 1e7])  # 1e7: about the largest extent a World accepts for this car
def test_disk_clearance_tolerance_is_a_fraction_of_the_vehicle_not_of_the_scene(size):
    wall = shapely.box(10, 0, 10.5, 9.75)
    s = Scene.build("w", (0, 0, size, size), (wall,), Vehicle(1.0, 0.6, 1.0), Pose(5, 10, 0), Pose(15, 15, 0))
    dc = DiskClearance(s, 0.5)
    assert dc.tol == pytest.approx(1e-9 * min(s.vehicle.length, s.vehicle.width))  # the smaller side, not R
    # a line 1 mm closer than d to the wall is refused in a 20 m scene and in a 1e7 m one alike
    near = Primitive(Pose(10 - 0.5 + 1e-3, 1.0, math.pi / 2), 5.0, 0.0, 1)
    clear = Primitive(Pose(10 - 0.5 - 1e-3, 1.0, math.pi / 2), 5.0, 0.0, 1)
    assert dc.first_violation([near]) == 0 and dc.first_violation([clear]) is None


def test_star_planners_have_a_default_time_limit():
    for cls in (StarPlanner, StarPaperPlanner, StarReversePlanner):
        assert cls.default_time_limit == 10.0


def test_searches_stop_at_their_deadline():
    # a stop that has already come: Yen returns what it has (the first path), lazy A* nothing, and says why
    adj = [[(1, 1.0), (2, 1.0)], [(0, 1.0), (3, 1.0)], [(0, 1.0), (3, 1.5)], [(1, 1.0), (2, 1.5)]]
    assert len(k_shortest(adj, 0, 3, 4)) == 2
    assert len(k_shortest(adj, 0, 3, 4, stop=lambda: True)) == 1
    free = shapely.box(0, 0, 10, 10).difference(shapely.box(4, 2, 6, 8))
    sp, _, stats = lazy_visibility_astar(free, free_corners(free), (1, 5), (9, 5), stop=lambda: True)
    assert not sp.found and stats["timed_out"]
    sp, _, stats = lazy_visibility_astar(free, free_corners(free), (1, 5), (9, 5))
    assert sp.found and not stats["timed_out"]


def test_a_passed_deadline_is_a_timeout_with_a_reason():
    s = Scene.build("w", (0, 0, 20, 20), (shapely.box(8, 5, 12, 15),), Vehicle(1.0, 0.6, 1.0), Pose(2, 10, 0),
              Pose(18, 10, 0))
    r = get_planner("star").plan(s, time_limit=1e-9)
    assert r.status == "timeout" and "time limit" in r.reason
    assert r.artefacts["star"].failure.kind.value == "time-limit"


_BIG = """
import json, math, sys, time
import numpy as np, shapely
from starplanner import get_planner
from starplanner.scene import Pose, Scene, Vehicle
n = 100_000
t = np.linspace(0, 2 * math.pi, n, endpoint=False)
r = 10 + np.random.default_rng(0).random(n)  # 100,000 random spikes: GEOS's buffer alone takes minutes
poly = shapely.Polygon(np.column_stack([50 + r * np.cos(t), 50 + r * np.sin(t)]))
s = Scene.build("big", (0, 0, 100, 100), (poly,), Vehicle(1.0, 0.6, 1.0), Pose(20, 50, math.pi / 2),
          Pose(80, 50, -math.pi / 2))
t0 = time.perf_counter()
res = get_planner("star").plan(s, time_limit=10)
print(json.dumps({"status": res.status, "reason": res.reason, "elapsed": time.perf_counter() - t0}))
"""


@pytest.mark.slow
def test_star_on_a_100000_vertex_polygon_returns_within_its_time_limit():
    out = subprocess.run([sys.executable, "-c", _BIG], capture_output=True, text=True, timeout=120, cwd=ROOT)
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["status"] in ("solved", "failed", "timeout") and got["elapsed"] < 10 + 5, got  # generous bound
    assert got["status"] != "timeout" or "time limit" in got["reason"]

