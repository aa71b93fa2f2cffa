"""The pieces that keep every stage under its deadline and its memory cap: forked GEOS calls with a capped
address space, visibility tests in chunks, Taha's sweeps and the lazy A* heap under their bounds."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import shapely
from conftest import ROOT

from starplanner import get_planner
from starplanner.bounded import HEAVY_WORK, OutOfMemory, call_within, polygon_work
from starplanner.planner import Termination
from starplanner.scene import Pose, Scene, Vehicle
from starplanner.star import shortest
from starplanner.star.offset import offset_environment
from starplanner.star.pipeline import offset_within
from starplanner.star.visibility import GraphTooLarge, corner_graph, paper_graph


def spiky(n: int, seed: int = 0) -> shapely.Polygon:
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    r = 10 + np.random.default_rng(seed).random(n)
    return shapely.Polygon(np.column_stack([50 + r * np.cos(t), 50 + r * np.sin(t)]))


def spiky_scene(n: int) -> Scene:
    return Scene.build("spiky", (0, 0, 100, 100), (spiky(n),), Vehicle(1.0, 0.6, 1.0), Pose(20, 50, math.pi / 2),
                       Pose(80, 50, -math.pi / 2))


def _alloc(gib: float) -> float:
    return float(np.ones(int(gib * (1 << 30)) // 8).sum())


def test_a_forked_call_past_its_memory_cap_is_refused_in_one_line():
    with pytest.raises(OutOfMemory, match=r"_alloc needs more than 0.25 GiB of memory .*: refused"):
        call_within(Termination(30), _alloc, 0.5, memory_cap=1 << 28)
    assert call_within(Termination(30), _alloc, 0.01, memory_cap=1 << 28) > 0


def test_geos_running_out_of_memory_in_the_child_is_refused_too():
    with pytest.raises(OutOfMemory, match="needs more than"):
        call_within(Termination(60), lambda: spiky(20_000).buffer(1.5, join_style="mitre", mitre_limit=2.0),
                    memory_cap=150 << 20)


def test_the_estimate_forks_spiky_polygons_and_keeps_small_scenes_in_process():
    assert polygon_work([spiky(300)]) < HEAVY_WORK < polygon_work([spiky(1000)])
    assert polygon_work([shapely.box(0, 0, 1, 1)] * 500) < HEAVY_WORK  # the study's scenes: no fork


def test_offset_within_bounds_a_mitre_buffer_that_ran_in_process():
    """4,000 random spikes were offset in process (below the old 5,000-vertex threshold): 3 s at a 0.5 s limit."""
    import time

    scene = spiky_scene(4000)
    t0 = time.perf_counter()
    assert offset_within(scene, 2.0, Termination(0.5)) is None
    assert time.perf_counter() - t0 < 0.5 * 1.05 + 0.5
    small = spiky_scene(200)
    assert offset_within(small, 2.0, Termination(5.0)).free.equals(offset_environment(small, 2.0).free)


def test_star_paper_builds_appendix_i_matrix_within_the_time_limit():
    """Was: 41 s at a 1 s limit (the 1,000-vertex map's paper graph, every visible pair in one GEOS call)."""
    from starplanner.suites.generators import random_polygon_map

    b, polys, s, g = random_polygon_map(1000, 3)
    scene = Scene.build("map", b, tuple(polys), Vehicle(1.0, 0.6, 1.0), Pose(*s, 0.0), Pose(*g, 0.0))
    r = get_planner("star-paper").plan(scene, time_limit=1.0)
    assert r.planning_time <= 1.05 + 0.5 and (r.solved or "time limit" in r.reason)


def test_visibility_graphs_stop_at_their_deadline_and_refuse_past_their_edge_cap():
    env = offset_environment(spiky_scene(200), 2.0)
    late = Termination(0.0)
    assert corner_graph(env.free, True, late) is None
    assert paper_graph(env, (20, 50), (80, 50), late) is None
    full = corner_graph(env.free, True)
    assert np.array_equal(corner_graph(env.free, True, Termination(60)).edges, full.edges)  # chunked = one call
    with pytest.raises(GraphTooLarge, match="more than 3 edges"):
        corner_graph(env.free, True, Termination(60), max_edges=3)


def test_taha_looks_at_its_deadline():
    rng = np.random.default_rng(1)
    M = rng.uniform(1, 10, (300, 300))
    M = np.minimum(M, M.T)
    np.fill_diagonal(M, 0)
    assert shortest.taha(M, "exact").found
    calls = []

    def stop():
        calls.append(1)
        return len(calls) > 5

    got = shortest.taha(M, "exact", stop=stop)
    assert not got.found and len(calls) == 6


def test_the_lazy_astar_heap_is_capped(monkeypatch):
    from starplanner.star.candidates import CornerSource

    monkeypatch.setattr(shortest, "MAX_HEAP_ENTRIES", 5)
    env = offset_environment(spiky_scene(200), 2.0)
    sp, _, stats = CornerSource(env, True).exact_pa((20.0, 50.0), (80.0, 50.0))
    assert not sp.found and stats["too_large"]


_WAVY = """
import json, math, time
import numpy as np, shapely
from starplanner import get_planner
from starplanner.scene import Pose, Scene, Vehicle
t = np.linspace(0, 2 * math.pi, 20_000, endpoint=False)
r = 10 + 0.5 * np.sin(50 * t)
poly = shapely.Polygon(np.column_stack([50 + r * np.cos(t), 50 + r * np.sin(t)]))
s = Scene.build("wavy", (0, 0, 100, 100), (poly,), Vehicle(1.0, 0.6, 1.0), Pose(20, 50, math.pi / 2),
                Pose(80, 50, -math.pi / 2))
res = get_planner("star").plan(s, time_limit=10)
print(json.dumps({"t": res.planning_time, "reason": res.reason,
                  "rss": int(next(l.split()[1] for l in open("/proc/self/status") if l.startswith("VmHWM:"))) * 1024}))
"""


@pytest.mark.slow
def test_yens_corner_graph_is_built_under_the_deadline():
    """Was: 14.7 s at a 10 s limit and 1.9 GB (5,000 bendable corners: 12 million pairs in one call).

    The peak is the child's VmHWM: getrusage's ru_maxrss carries the forking test worker's peak across exec."""
    out = subprocess.run([sys.executable, "-c", _WAVY], capture_output=True, text=True, timeout=120, cwd=ROOT)
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["t"] <= 10 * 1.05 + 0.5 and got["rss"] < 1 << 30, got


def _bounded_sleep(q) -> None:
    import time

    from starplanner.bounded import TIMED_OUT

    t0 = time.perf_counter()
    got = call_within(Termination(0.3), time.sleep, 5.0)
    q.put((got is TIMED_OUT, time.perf_counter() - t0))


def test_a_daemonic_process_bounds_its_calls_too():
    """A study's run is a daemonic child, which multiprocessing forbids children: the call ran unbounded there."""
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    q = ctx.Queue()
    p = ctx.Process(target=_bounded_sleep, args=(q,), daemon=True)
    p.start()
    timed_out, elapsed = q.get(timeout=30)
    p.join()
    assert timed_out and elapsed < 1.5
