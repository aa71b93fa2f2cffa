"""Hybrid A* and the Laumond-style planner on the shared interface."""

import math

import pytest
import shapely
from conftest import ROOT, empty_scene, unchecked_scene

from starplanner import get_planner, load_scene
from starplanner.cli import main
from starplanner.metrics import evaluate
from starplanner.scene import Pose, Scene, Vehicle
from starplanner.steering.reeds_shepp import distance as rs_distance
from starplanner.suites.generators import random_scene


@pytest.mark.parametrize("name", ["hybrid-astar", "laumond"])
def test_example_scenes_solved_with_valid_paths(name):
    for f in ("examples/example.json", "starplanner/suites/three_polygons.json", "starplanner/suites/fig9.json"):
        s = load_scene(ROOT / f)
        r = get_planner(name).plan(s, time_limit=10)
        assert r.solved, (f, r.reason)
        m = evaluate(r.path, s)
        assert m.valid and m.goal_position_error < 1e-6
        assert m.length >= rs_distance(s.start, s.goal, s.vehicle.turning_radius) - 1e-9  # RS is a lower bound


@pytest.mark.parametrize("name", ["hybrid-astar", "laumond"])
def test_deterministic(name):
    s = random_scene(3)
    assert get_planner(name).plan(s).path == get_planner(name).plan(s).path


def test_hybrid_astar_in_an_empty_scene_is_the_reeds_shepp_path():
    s = empty_scene(start=(3, 3, 0.3), goal=(14, 9, 2.0))
    r = get_planner("hybrid-astar").plan(s)
    assert r.solved and r.path.length == pytest.approx(rs_distance(s.start, s.goal, 1.0))


def test_hybrid_astar_searches_around_a_wall():
    s = empty_scene(start=(3, 10, 0), goal=(17, 10, 0), obstacles=[shapely.box(9, 3, 11, 17)])
    r = get_planner("hybrid-astar").plan(s)
    assert r.solved and r.stats["expansions"] > 1
    assert evaluate(r.path, s).valid


def test_hybrid_astar_reports_an_unreachable_goal():
    ring = (shapely.box(12, 7, 18, 8), shapely.box(12, 12, 18, 13), shapely.box(12, 7, 13, 13),
            shapely.box(17, 7, 18, 13))
    s = Scene.build("enclosed", (0, 0, 20, 20), ring, Vehicle(1.0, 0.6, 1.0), Pose(2, 2, 0), Pose(15, 10, 0))
    r = get_planner("hybrid-astar", xy_resolution=0.5).plan(s, time_limit=20)
    assert r.status == "failed" and "unreachable" in r.reason  # found without exhausting the search


def test_hybrid_astar_forward_only_uses_dubins_and_never_reverses():
    s = Scene.build("fwd", (0, 0, 20, 20), (shapely.box(9, 3, 11, 17),), Vehicle(1.0, 0.6, 1.0, can_reverse=False),
              Pose(3, 10, 0), Pose(17, 10, math.pi))
    r = get_planner("hybrid-astar").plan(s)
    assert r.solved and all(p.direction == 1 for p in r.path.primitives)


def test_laumond_keeps_fewer_pieces_after_shortcut():
    s = load_scene(ROOT / "starplanner" / "suites" / "three_polygons.json")
    r = get_planner("laumond").plan(s)
    assert r.stats["pieces_after_shortcut"] <= r.stats["pieces_subdivided"]


def test_planners_command_lists_every_planner_with_a_description(capsys):
    assert main(["planners"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    names = [ln.split()[0] for ln in lines]
    for n in ("star", "star-paper", "reeds-shepp", "hybrid-astar", "laumond", "ompl-rrtstar-rs", "ompl-bitstar-dubins"):
        assert n in names
    assert all(len(ln.split(None, 1)) == 2 for ln in lines)


def test_hybrid_astar_heuristic_is_grid_dijkstra():
    # the vectorised relaxation gives Dijkstra's distances: around a wall, the 8-connected detour
    import numpy as np

    from starplanner.grid import Grid, free_cells, grid_distances

    s = empty_scene(start=(1, 1, 0), goal=(1.5, 5.5, 0), bounds=(0, 0, 10, 10), obstacles=[shapely.box(0, 2, 8, 3)])
    grid = Grid.over(s, 1.0)
    free = free_cells(s, grid, 0.0)
    d = grid_distances(free, grid.cell(1.5, 5.5), 1.0)
    assert d[1, 5] == 0 and not free[1, 2] and math.isinf(d[1, 2])
    # from cell (1, 1) round the wall's free end (cell (8, 2)) to (1, 5): 10 straight and 4 diagonal steps
    assert d[1, 1] == pytest.approx(10 + 4 * math.sqrt(2), abs=1e-12)
    assert np.isfinite(d[free]).all()


def test_compiled_grid_distances_are_the_relaxation_fixpoint_bit_for_bit(monkeypatch):
    # Dijkstra's (compiled) and the vectorised Bellman-Ford fixpoint (the plain path) give the same floats: both
    # are the least float path sum (the kernel's docstring); one goal or many sources, odd resolutions, walls
    import numpy as np

    import starplanner.grid as grid

    if grid._gk is None:
        pytest.skip("numba switched off (STARPLANNER_NO_JIT=1): one path only")
    rng = np.random.default_rng(5)
    cases = []
    for t in range(120):
        nx, ny = (int(v) for v in rng.integers(1, 60, 2))
        free = rng.random((nx, ny)) > rng.uniform(0.0, 0.6)
        res = float(rng.choice([1.0, 0.1, 1 / 3, 0.05123]))
        if t % 2:
            cases.append((free, (int(rng.integers(nx)), int(rng.integers(ny))), res, None))
        else:
            cases.append((free, None, res, rng.random((nx, ny)) < 0.02))
    free = rng.random((30, 20)) > 0.2
    cases += [(free, (-1, 7), 1.0, None), (free, (30, 0), 0.5, None)]  # a goal just off the grid: a padding cell
    compiled = [grid.grid_distances(f, g, r, sources=src) for f, g, r, src in cases]
    monkeypatch.setattr(grid, "_gk", None)
    relaxed = [grid.grid_distances(f, g, r, sources=src) for f, g, r, src in cases]
    assert all(np.array_equal(a, b) for a, b in zip(compiled, relaxed, strict=True))
    assert sum(np.isinf(a).any() and np.isfinite(a).sum() > 1 for a in compiled) > 50  # walls, and routes round them
    assert compiled[-2][0, 7] == 1.0 and compiled[-1][29, 0] == 0.5  # a step from the off-grid goal


def test_hybrid_astar_node_costs_are_their_parents_plus_the_motion(monkeypatch):
    # every node's cost is its parent's plus `_cost` of its motion after the parent's motion (the search reads
    # these from a table made once): checked over the whole tree of a search that turns, reverses and switches
    from starplanner_baselines.hybrid_astar import HybridAStar

    trees = []

    def keep(nodes, motions, idx):
        trees.append((list(nodes), motions))
        return chain(nodes, motions, idx)

    chain = HybridAStar._chain
    monkeypatch.setattr(HybridAStar, "_chain", staticmethod(keep))
    s = Scene.build("bay", (0, 0, 12, 8), (shapely.box(4, 0, 5.2, 3), shapely.box(6.8, 0, 8, 3)),
                    Vehicle(1.0, 0.6, 1.0), Pose(2, 6, 0), Pose(6, 1.2, math.pi / 2))
    h = get_planner("hybrid-astar")
    r = h.plan(s, time_limit=10)
    assert r.solved and trees
    nodes, motions = trees[-1]
    R, switch = 1.0, 2.0
    seen = set()
    for node in nodes[1:]:
        parent, m = nodes[node[4]], motions[node[5]]
        before = (motions[parent[5]].direction, motions[parent[5]].curvature) if parent[5] >= 0 else (0, 0.0)
        assert node[3] == parent[3] + h._cost(m, *before, R, switch)
        seen.add((before[0] != 0 and m.direction != before[0], m.curvature != before[1]))
    assert {(True, True), (False, True), (False, False)} <= seen  # switches and steering changes were costed


def test_hybrid_astar_analytic_expansion_from_rows_is_the_python_one_at_unwrapped_headings(monkeypatch):
    # Hybrid A* never wraps a node's heading (th + the motion's turn), so the compiled word kernel sees |theta| > pi:
    # the path it accepts is the Python steering's, primitive for primitive, and it rejects the same ones
    import numpy as np

    import starplanner_baselines.hybrid_astar as ha
    from starplanner.steering import steer

    if steer._wk is None:
        pytest.skip("numba switched off (STARPLANNER_NO_JIT=1): one path only")
    s = empty_scene(start=(3, 3, 0), goal=(14, 9, 2.0), obstacles=[shapely.box(8, 0, 9, 7)])
    rng = np.random.default_rng(8)
    poses = [Pose(float(rng.uniform(1, 19)), float(rng.uniform(1, 19)), float(rng.uniform(-12, 12)))
             for _ in range(300)]
    poses = [p for p in poses if s.checker.pose_valid(p)]
    compiled = [ha.HybridAStar._analytic(p, s.goal, 1.0, True, s.checker) for p in poses]
    monkeypatch.setattr(steer, "_wk", None)
    python = [ha.HybridAStar._analytic(p, s.goal, 1.0, True, s.checker) for p in poses]
    assert [a is None for a in compiled] == [b is None for b in python]
    assert [a.primitives for a in compiled if a] == [b.primitives for b in python if b]
    assert sum(a is not None for a in compiled) > 20 and sum(a is None for a in compiled) > 20
    assert sum(abs(p.theta) > math.pi for p in poses) > 100


def test_hybrid_astar_refuses_grids_above_its_memory_cap():
    # the largest extent and the smallest car a World accepts (5e8 m and 1e-12 m are refused at load)
    big = Scene.build("huge", (0, 0, 1.6e7, 1.6e7), (shapely.box(10, 0, 10.5, 9.75),), Vehicle(1.0, 0.6, 1.0),
                Pose(5, 10, 0), Pose(15, 10, 0))
    r = get_planner("hybrid-astar").plan(big, time_limit=5)
    assert r.status == "failed" and "cap" in r.reason
    tiny = Scene.build("tiny-car", (0, 0, 16, 16), (), Vehicle(1e-6, 6e-7, 1.0), Pose(5, 10, 0), Pose(15, 12, 1.0))
    r = get_planner("hybrid-astar").plan(tiny, time_limit=5)
    assert r.status == "failed" and "cap" in r.reason


def test_hybrid_astar_honours_its_time_limit_on_a_5000_vertex_scene():
    import time

    from starplanner.suites.generators import random_polygon_map

    bounds, polys, start, goal = random_polygon_map(5000, seed=0)
    s = unchecked_scene(bounds, tuple(polys), Vehicle(1.0, 0.6, 1.0), Pose(*start, 0.0), Pose(*goal, 0.0))
    t0 = time.perf_counter()
    r = get_planner("hybrid-astar").plan(s, time_limit=1.0)
    assert time.perf_counter() - t0 < 1.0 + 2.0
    assert r.status in ("solved", "timeout", "failed") and (r.solved or r.reason)


def test_hybrid_astar_analytic_schedule_where_the_heuristic_is_infinite():
    # a node the 2-D grid does not connect to the goal has h = inf: the schedule falls back to its longest
    # interval instead of raising (the default study hit this on Bench-MR's parking1-q0)
    h = get_planner("hybrid-astar")
    assert h._analytic_interval(math.inf, 4.0) == h.analytic_every
    assert h._analytic_interval(0.0, 4.0) == 1 and h._analytic_interval(8.0 * 3 + 1, 4.0) == 3
