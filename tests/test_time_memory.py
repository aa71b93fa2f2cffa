"""Every stage under the termination condition, memory under its caps: a 20,000-vertex polygon (random spikes,
whose offset GEOS cannot finish in minutes, and gentle waves, whose offset is quick and whose later stages are
not) and a 5,000 m world, at a time limit of 1 s, for every planner family this package bounds; and Hybrid A*'s
parameters checked against the scene before they can run away."""

import json
import subprocess
import sys

import pytest
from conftest import EXAMPLE, ROOT

from starplanner import get_planner
from starplanner.scene import Pose, Scene, Vehicle, scene_from_dict

LIMIT = 1.0
GB = 1 << 30

_RUN = r"""
import json, math, resource, sys, time
import numpy as np, shapely
from starplanner import get_planner
from starplanner.scene import Pose, Scene, Vehicle

def ring(n, cx, cy, r0, radii):
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    return shapely.Polygon(np.column_stack([cx + (r0 + radii(t)) * np.cos(t), cy + (r0 + radii(t)) * np.sin(t)]))

N = 20_000
spikes = np.random.default_rng(0).random(N)
v = Vehicle(1.0, 0.6, 1.0)
scenes = {
    "spiky": Scene.build("spiky", (0, 0, 100, 100), (ring(N, 50, 50, 10, lambda t: spikes),), v,
                         Pose(20, 50, math.pi / 2), Pose(80, 50, -math.pi / 2)),
    "wavy": Scene.build("wavy", (0, 0, 100, 100), (ring(N, 50, 50, 10, lambda t: 0.5 * np.sin(50 * t)),), v,
                        Pose(20, 50, math.pi / 2), Pose(80, 50, -math.pi / 2)),
    "world": Scene.build("world", (0, 0, 5000, 5000),
                         (shapely.box(1000, 1000, 1100, 5000), shapely.box(3900, 0, 4000, 4000),
                          ring(N, 2500, 2500, 1000, lambda t: 5 * np.sin(40 * t))), v,
                         Pose(100, 100, 0), Pose(4900, 4900, 0)),
}
name, params = sys.argv[1], json.loads(sys.argv[2])
out = {}
for label, scene in scenes.items():
    t0 = time.perf_counter()
    r = get_planner(name, **params).plan(scene, time_limit=float(sys.argv[3]))
    out[label] = {"status": str(r.status), "reason": r.reason, "planning_time": r.planning_time,
                  "wall": time.perf_counter() - t0}
kib = 1024
# this process's own peak (VmHWM): ru_maxrss would carry the forking test worker's peak across exec
out["maxrss"] = int(next(l.split()[1] for l in open("/proc/self/status") if l.startswith("VmHWM:"))) * kib
out["children_maxrss"] = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * kib
print(json.dumps(out))
"""

FAMILIES = [("star", {}), ("star-paper", {}), ("star-reverse", {}), ("star-plus", {}), ("laumond", {}),
            ("hybrid-astar", {}), ("hybrid-astar", {"xy_resolution": 5.0})]


@pytest.mark.slow
@pytest.mark.parametrize("name,params", FAMILIES, ids=[f"{n}{'-' + str(p) if p else ''}" for n, p in FAMILIES])
def test_planning_time_and_memory_hold_on_20000_vertices_and_5000_m(name, params):
    out = subprocess.run([sys.executable, "-c", _RUN, name, json.dumps(params), str(LIMIT)], capture_output=True,
                         text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr[-2000:]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    for label in ("spiky", "wavy", "world"):
        r = got[label]
        assert r["planning_time"] <= 1.05 * LIMIT + 0.5, (label, r)
        assert r["wall"] <= 1.05 * LIMIT + 0.5 + 0.5, (label, r)  # building the planner, converting the result
        assert r["status"] == "solved" or r["reason"], (label, r)
    assert got["maxrss"] < 2 * GB and got["children_maxrss"] < 2 * GB, got


# -- Hybrid A*'s parameters against the scene ---------------------------------------------------------------------

def _example():
    import copy

    return scene_from_dict(copy.deepcopy(EXAMPLE))


@pytest.mark.parametrize("params,reason", [
    ({"xy_resolution": 1e4}, "xy_resolution 10000 m is larger than the scene (25 m)"),
    ({"step": 1e4}, "step 10000 m is longer than the scene (25 m)"),
    ({"xy_resolution": 20.0}, "step 42.4264 m is longer than the scene (25 m)"),  # the default step: 2.1 cells
])
def test_hybrid_astar_refuses_a_cell_or_a_motion_larger_than_the_scene(params, reason):
    """Was: xy_resolution=1e4 sampled 141,000 poses a motion and ran 4.7 s at a 2 s limit (1e6: 117 s at 10 s)."""
    r = get_planner("hybrid-astar", **params).plan(_example(), time_limit=LIMIT)
    assert r.status == "failed" and reason in r.reason
    assert r.planning_time < 0.1


def test_hybrid_astar_refuses_more_samples_per_motion_than_its_cap():
    s = Scene.build("wide", (0, 0, 2000, 2000), (), Vehicle(1.0, 0.6, 1.0), Pose(10, 10, 0), Pose(1900, 1900, 0))
    r = get_planner("hybrid-astar", xy_resolution=10.0, step=500.0).plan(s, time_limit=LIMIT)
    assert r.status == "failed" and "step 500 m needs 3,335 samples per motion" in r.reason
    assert "at most 2,000" in r.reason


def test_hybrid_astar_plans_with_coarse_parameters_that_fit_the_scene():
    r = get_planner("hybrid-astar", xy_resolution=2.0).plan(_example(), time_limit=5.0)
    assert r.solved and r.planning_time <= 5.0 * 1.05 + 0.5


def test_hybrid_astar_caps_the_nodes_it_holds(monkeypatch):
    import starplanner_baselines.hybrid_astar as h

    monkeypatch.setattr(h, "MAX_NODES", 50)
    r = get_planner("hybrid-astar").plan(_example(), time_limit=5.0)
    assert r.status == "failed" and "past its memory cap of 50 (about 1 GB)" in r.reason
