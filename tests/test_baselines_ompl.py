"""OMPL planners behind the shared interface: valid paths, clear failures, determinism where OMPL gives it."""

import math
import time

import pytest
import shapely
from conftest import ROOT, empty_scene

from starplanner import get_planner, load_scene, planners
from starplanner.metrics import evaluate
from starplanner.params import ParameterError
from starplanner.scene import Pose, Scene, Vehicle
from starplanner_baselines.ompl_planners import PLANNERS

EXAMPLE = ROOT / "examples" / "example.json"


def test_every_planner_is_registered_on_both_spaces():
    names = set(planners())
    for key in PLANNERS:
        assert f"ompl-{key}-rs" in names and f"ompl-{key}-dubins" in names


@pytest.mark.parametrize("name", ["ompl-rrtstar-rs", "ompl-rrtconnect-rs", "ompl-bitstar-rs", "ompl-rrtstar-dubins",
                                  "ompl-aorrtc-rs"])
def test_representative_planners_solve_the_example_with_valid_paths(name):
    s = load_scene(EXAMPLE)
    r = get_planner(name, iterations=400).plan(s, seed=3, time_limit=60)  # load cannot fail it
    assert r.solved, r.reason
    m = evaluate(r.path, s)
    assert m.valid and m.goal_position_error < 1e-6
    assert r.path.length >= math.dist((1, 1), (23, 18)) - 1e-9


@pytest.mark.parametrize("name", ["ompl-rrtstar-rs", "ompl-informedrrtstar-rs", "ompl-bitstar-rs"])
def test_convergence_is_every_improvement_at_its_time_and_never_worsens(name):
    # one solve for the whole budget; each improvement recorded as it is polled, its path checked afterwards
    r = get_planner(name, iterations=400).plan(load_scene(EXAMPLE), seed=1, time_limit=60)
    assert r.solved, r.reason
    times, costs = zip(*r.convergence, strict=True)
    assert len(costs) >= 2 and all(b < a for a, b in zip(costs, costs[1:], strict=False))
    assert all(0 < a < b for a, b in zip(times, times[1:], strict=False)) and times[-1] <= r.planning_time
    assert r.path.length == pytest.approx(costs[-1], rel=1e-9)  # the last point is the path handed out
    assert r.stats["convergence_recorded"] >= len(costs) - 1 and r.stats["convergence_rejected"] == 0
    assert list(r.convergence) == r.artefacts["convergence"]


def test_convergence_of_a_first_solution_planner_is_its_solution():
    r = get_planner("ompl-rrtconnect-rs", iterations=5000).plan(load_scene(EXAMPLE), seed=1, time_limit=60)
    assert len(r.convergence) == 1 and r.convergence[0][1] == pytest.approx(r.path.length, rel=1e-12)
    assert 0 < r.convergence[0][0] <= r.planning_time


def test_same_seed_same_path_for_a_first_solution_planner():
    s = load_scene(EXAMPLE)
    a = get_planner("ompl-rrtconnect-rs", iterations=5000).plan(s, seed=11, time_limit=60)
    b = get_planner("ompl-rrtconnect-rs", iterations=5000).plan(s, seed=11, time_limit=60)
    c = get_planner("ompl-rrtconnect-rs", iterations=5000).plan(s, seed=12, time_limit=60)
    assert a.path == b.path and a.path != c.path


def test_seeds_zero_and_one_are_different_runs():
    s = load_scene(EXAMPLE)
    a = get_planner("ompl-rrtconnect-rs", iterations=5000).plan(s, seed=0, time_limit=60)
    b = get_planner("ompl-rrtconnect-rs", iterations=5000).plan(s, seed=1, time_limit=60)
    assert a.path != b.path


def test_goal_heading_pi_is_normalised_before_ompl_sees_it():
    s = empty_scene(start=(3, 10, 0), goal=(15, 10, math.pi))
    r = get_planner("ompl-rrtconnect-rs", iterations=5000).plan(s, seed=1, time_limit=60)
    assert r.solved, r.reason


def test_unreachable_goal_is_a_timeout_with_a_reason():
    ring = (shapely.box(12, 7, 18, 8), shapely.box(12, 12, 18, 13), shapely.box(12, 7, 13, 13),
            shapely.box(17, 7, 18, 13))
    s = Scene.build("enclosed", (0, 0, 20, 20), ring, Vehicle(1.0, 0.6, 1.0), Pose(2, 2, 0), Pose(15, 10, 0))
    r = get_planner("ompl-rrtconnect-rs").plan(s, seed=1, time_limit=0.3)
    assert r.status in ("timeout", "failed") and r.reason and r.path is None


def test_reeds_shepp_space_refuses_a_forward_only_vehicle():
    s = Scene.build("fwd", (0, 0, 20, 20), (), Vehicle(1.0, 0.6, 1.0, can_reverse=False), Pose(2, 2, 0),
                    Pose(15, 10, 0))
    r = get_planner("ompl-rrtconnect-rs").plan(s)
    assert r.status == "n/a" and "cannot reverse" in r.reason and r.path is None  # not attempted: no share counts it
    d = get_planner("ompl-rrt-dubins", iterations=20_000).plan(s, seed=1, time_limit=60)
    assert d.solved and all(p.direction == 1 for p in d.path.primitives)


def test_bad_parameters_are_refused():
    with pytest.raises(ValueError):
        get_planner("ompl-rrtstar-rs", resolution=-1)
    with pytest.raises(ValueError):
        get_planner("ompl-rrtstar-rs", motion_check="sometimes")
    with pytest.raises(ValueError):
        get_planner("ompl-rrtstar-rs", iterations=0)
    with pytest.raises(ValueError, match="no parameter 'time_limit'"):  # one channel: plan(time_limit=...)
        get_planner("ompl-rrtstar-rs", time_limit=1.0)


def test_simplify_reports_raw_and_simplified_lengths():
    r = get_planner("ompl-rrtconnect-rs", simplify=True, iterations=5000).plan(load_scene(EXAMPLE), seed=2,
                                                                            time_limit=60)
    assert r.solved and r.stats["simplify_result"] == "simplified"
    assert r.path.length == r.stats["simplified_length"] <= r.stats["raw_length"] + 1e-9
    assert r.artefacts["raw_path"].length == pytest.approx(r.stats["raw_length"])
    assert r.convergence[-1] == (pytest.approx(r.convergence[-1][0]), r.path.length)  # the simplified path, last


@pytest.mark.parametrize("name,kw,time_limit,at_least", [
    ("ompl-rrtconnect-rs", {"iterations": 5000}, 60, 8),
    ("ompl-rrtconnect-dubins", {"iterations": 5000}, 60, 8),
    # per-state checks under a time budget: the simplifier often runs out of time (and has made longer paths)
    ("ompl-kpiece1-rs", {"motion_check": "per-state"}, 0.3, 0)])
def test_simplified_path_is_never_longer_than_the_raw_one_nor_invalid(name, kw, time_limit, at_least):
    s = load_scene(EXAMPLE)
    verdicts = []
    for seed in range(10):
        r = get_planner(name, simplify=True, **kw).plan(s, seed=seed, time_limit=time_limit)
        if not r.solved:
            assert not r.validator_rejected, r.reason
            continue
        assert r.path.length <= r.stats["raw_length"] + 1e-9
        assert evaluate(r.path, s).valid
        verdicts.append(r.stats["simplify_result"])
        assert r.stats["simplify_result"] == "simplified" or r.path.length == r.stats["raw_length"]
    assert verdicts.count("simplified") >= at_least, verdicts


def test_simplification_is_inside_the_time_limit():
    # the solve gets the budget minus the reserve (a fifth, at least 0.05 s); post-processing is planning time
    import time

    from starplanner_baselines.ompl_budget import simplify_reserve

    assert simplify_reserve(5.0) == 1.0 and simplify_reserve(0.1) == 0.05 and simplify_reserve(0.04) == 0.02
    t0 = time.perf_counter()
    r = get_planner("ompl-rrtstar-rs", simplify=True).plan(load_scene(EXAMPLE), seed=3, time_limit=1.0)
    wall = time.perf_counter() - t0
    assert r.solved and r.stats["ompl_time"] < 0.8 + 0.05  # the solve ended at the budget minus 0.2 s
    assert r.planning_time <= wall < 1.0 + 0.5
    assert r.path.length <= r.stats["raw_length"] + 1e-9


def _python(code: str, timeout: float):
    import subprocess
    import sys

    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout, cwd=ROOT)


_PRM_TWICE = """
import json, sys, time
from starplanner import get_planner, load_scene
s = load_scene("examples/example.json")
out = []
for _ in range(2):
    t = time.perf_counter()
    r = get_planner(sys.argv[1], iterations=300).plan(s, seed=4, time_limit=30)
    out.append({"status": r.status.value, "path": json.dumps(r.path.to_dict()) if r.path else None,
                "ended_by": r.budget_ended_by, "seconds": time.perf_counter() - t})
print(json.dumps(out))
"""


@pytest.mark.parametrize("name", ["ompl-prm-rs", "ompl-prmstar-rs", "ompl-prm-dubins"])
def test_roadmaps_answer_an_iteration_budget_deterministically(name):
    # PRM's solve() joins its solution thread holding the GIL: a Python condition used to hang it for good
    import json

    out = _python(_PRM_TWICE.replace("sys.argv[1]", repr(name)), timeout=60)
    assert out.returncode == 0, out.stderr[-2000:]
    a, b = json.loads(out.stdout)
    assert a["status"] == "solved" and a["ended_by"] == "iterations" and a["seconds"] < 20
    assert a["path"] == b["path"]  # the same bytes


def test_roadmaps_answer_a_time_budget():
    import time

    t0 = time.perf_counter()
    r = get_planner("ompl-prmstar-rs").plan(load_scene(EXAMPLE), seed=1, time_limit=0.5)
    assert time.perf_counter() - t0 < 0.5 + 1.0 and r.solved, r.reason
    assert len(r.convergence) == 1


_LEAKS = """
from starplanner import get_planner, load_scene
s = load_scene("examples/example.json")
for name, kw in (("ompl-rrtstar-rs", {}), ("ompl-bitstar-rs", {"simplify": True}), ("ompl-prm-rs", {}),
                 ("ompl-rrtconnect-dubins", {"motion_check": "per-state"})):
    r = get_planner(name, **kw).plan(s, seed=1, time_limit=0.3)
    print(name, r.status.value)
"""


def test_no_nanobind_leak_report_at_exit():
    # the Python motion validator and the space information hold each other through C++: released after
    # each run; BIT*'s planner data is never read (OMPL pins what it lists in a static set)
    out = _python(_LEAKS, timeout=60)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.count("solved") >= 3, out.stdout
    assert "nanobind: leaked" not in out.stderr, out.stderr[:2000]


@pytest.mark.slow
@pytest.mark.parametrize("algorithm", list(PLANNERS))
def test_every_planner_answers_an_iteration_budget_within_its_time_limit(algorithm):
    # a budget of polls larger than the time allows: the time limit ends every planner that does not stop first
    code = f"""
import time
from starplanner import get_planner, load_scene
s = load_scene("examples/example.json")
for it in (200, 10**8):
    t = time.perf_counter()
    r = get_planner("ompl-{algorithm}-rs", iterations=it).plan(s, seed=2, time_limit=1.0)
    print(it, r.status.value, r.budget_ended_by, round(time.perf_counter() - t, 3))
"""
    out = _python(code, timeout=1.0 + 1.0 + 2 * 3.0 + 5.0)  # the interpreter's start, two runs, a few seconds
    assert out.returncode == 0, out.stderr[-2000:]
    for line in out.stdout.split("\n")[:2]:
        it, status, ended_by, seconds = line.split()
        assert status in ("solved", "failed", "timeout") and float(seconds) < 1.0 + 3.0, out.stdout
        if int(it) > 200:  # never the poll count: the time limit, or the planner stopped on its own (solved)
            assert ended_by == "time" or (ended_by == "None" and status in ("solved", "failed")), out.stdout


def test_forward_only_vehicles_plan_forward_on_the_dubins_space():
    fwd = Vehicle(1.0, 0.6, 1.0, can_reverse=False)
    s = Scene.build("fwd", (0, 0, 20, 20), (shapely.box(8, 0, 9, 12),), fwd, Pose(2, 2, 0), Pose(15, 10, 0))
    for name in ("ompl-rrtconnect-dubins", "ompl-bfmt-dubins", "ompl-prm-dubins", "ompl-aorrtc-dubins"):
        r = get_planner(name).plan(s, seed=1, time_limit=5)
        assert r.status == "n/a" and "needs a symmetric space" in r.reason and "cannot reverse" in r.reason
        assert r.planning_time == 0.0  # not attempted
    r = get_planner("ompl-bitstar-dubins", iterations=2000).plan(s, seed=1, time_limit=60)
    assert r.solved and not r.stats["symmetric"] and all(p.direction == 1 for p in r.path.primitives)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_tiny_forward_only_car_gets_no_reverse_pieces_from_rrtstar(seed):
    # RRT* ran on the symmetric Dubins space, whose curves OMPL drives backwards: every path was rejected
    # ("cannot reverse"). 20 x 8 cm, R = 1.95 m
    car = Vehicle(0.20, 0.08, 1.95, can_reverse=False)
    s = Scene.build("tiny-fwd", (0, 0, 12, 10), (shapely.box(5, 3, 6, 7), shapely.box(8.5, 0, 9, 2.5)), car,
                    Pose(1, 5, 0), Pose(11, 5, math.pi / 2))
    r = get_planner("ompl-rrtstar-dubins", iterations=700).plan(s, seed=seed, time_limit=60)
    assert r.solved, r.reason
    assert not r.stats["symmetric"] and all(p.direction == 1 for p in r.path.primitives)


@pytest.mark.slow
@pytest.mark.parametrize("name", [f"ompl-{k}-{s}" for k in PLANNERS for s in ("rs", "dubins")])
def test_all_planners_never_report_an_invalid_path(name):
    # isolated, as studies run them: SORRT* on Dubins can loop forever inside OMPL (OrderedInfSampler)
    import json

    from starplanner.path import Path
    from starplanner.study import RunSpec, run_isolated

    s = load_scene(EXAMPLE)
    row = run_isolated(RunSpec(name, {}, "example", s.name, s.to_dict(), 5, 2.0), grace=5.0)
    assert row["status"] in ("solved", "failed", "timeout")
    if row["status"] == "solved":
        assert evaluate(Path.from_dict(json.loads(row["path"])), s).valid
    else:
        assert row["reason"]


# a 5e8 m scene and a 1e-12 m car are refused at load (World: float64 cannot resolve them); these are
# the largest extent and the smallest car a World still accepts for them (ratio about 2.7e7, the limit 2.8e7)
HUGE = {"name": "huge", "bounds": [0, 0, 1.6e7, 1.6e7],
        "obstacles": [[[10, 0], [10.5, 0], [10.5, 9.75], [10, 9.75]],
                      [[10, 10.25], [10.5, 10.25], [10.5, 30], [10, 30]]],
        "vehicle": {"length": 1.0, "width": 0.6, "turning_radius": 1.0}, "start": [5, 10, 0], "goal": [15, 10, 0]}
TINY_CAR = {"name": "tiny-car", "bounds": [0, 0, 16, 16], "obstacles": [[[10, 0], [10.5, 0], [10.5, 9.75], [10, 9.75]]],
            "vehicle": {"length": 1e-6, "width": 6e-7, "turning_radius": 1.0}, "start": [5, 10, 0],
            "goal": [15, 12, 1]}


@pytest.mark.parametrize("scene", [HUGE, TINY_CAR], ids=["extent-1.6e7", "tiny-car"])
@pytest.mark.parametrize("name", ["ompl-rrtstar-rs", "ompl-bitstar-rs"])
@pytest.mark.parametrize("motion_check", ["batched", "per-state"])
def test_time_limit_is_honoured_on_huge_scenes_and_tiny_cars(scene, name, motion_check):
    # these could get stuck in the validity callback (motions of billions of states, sweeps of billions of
    # hulls); a motion check is bounded and past the deadline every motion is refused at once
    import time

    from starplanner.scene import scene_from_dict

    s = scene_from_dict(scene)
    t0 = time.perf_counter()
    r = get_planner(name, motion_check=motion_check).plan(s, seed=1, time_limit=0.5)
    assert time.perf_counter() - t0 < 0.5 + 2.0
    assert r.status in ("solved", "failed", "timeout") and (r.solved or r.reason)


_PRM_WITH_ITERATIONS = """
import sys
from starplanner.suites import suite
from starplanner import get_planner
s = next(x for x in suite("hard-bays", 8) if x.name == "bay-small-1.2m-reverse")
for it in (10, 200):
    print(get_planner(sys.argv[1], iterations=it).plan(s, seed=1, time_limit=5).status)
"""


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ompl-prm-rs", "ompl-prmstar-rs"])
def test_prm_under_an_iteration_budget_returns_within_its_time_limit(name):
    import subprocess
    import sys

    try:  # isolated: in-process, the hang would take the test run with it
        out = subprocess.run([sys.executable, "-c", _PRM_WITH_ITERATIONS, name], capture_output=True, text=True,
                             timeout=20, cwd=ROOT)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{name} with iterations=10 and 200 (time_limit=5) had not returned after 20 s")
    assert out.returncode == 0, out.stderr[-2000:]


_BITSTAR_DUBINS_IN_A_BAY = """
from starplanner.suites import suite
from starplanner import get_planner
s = next(x for x in suite("hard-bays", 8) if x.name == "bay-small-1.2m-reverse")
print(get_planner("ompl-bitstar-dubins", iterations=300).plan(s, seed=1, time_limit=60).status)
"""


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="BIT* on the Dubins space crashes the interpreter (SIGSEGV inside ss.solve) "
                   "on hard-bays' bay-small-1.2m-reverse, with seeds 1 and 2, iterations=300 or a 1 s time limit")
def test_bitstar_on_dubins_returns_on_a_small_bay():
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", _BITSTAR_DUBINS_IN_A_BAY], capture_output=True, text=True,
                         timeout=120, cwd=ROOT)  # isolated: a crash in-process would end the test run
    assert out.returncode == 0, (out.returncode, out.stderr[-2000:])


def test_a_run_that_solves_early_is_not_said_to_have_run_out_of_time():
    s = empty_scene()
    r = get_planner("ompl-rrtconnect-rs", iterations=2000).plan(s, seed=1, time_limit=60)
    assert r.solved and r.stats["iterations"] < 2000 and r.planning_time < 30
    assert r.budget_ended_by != "time"


def test_the_tuned_parameters_reach_the_planner_and_a_planner_without_one_refuses_it():
    s = load_scene(EXAMPLE)
    default = get_planner("ompl-rrtstar-rs", iterations=300).plan(s, seed=2, time_limit=60)
    biased = get_planner("ompl-rrtstar-rs", iterations=300, goal_bias=0.5, rewire_factor=2.0).plan(s, seed=2,
                                                                                               time_limit=60)
    # the same seed, another tree: the motions checked differ
    assert default.solved and biased.solved and default.stats["motions"] != biased.stats["motions"]
    with pytest.raises(ParameterError, match="rewire_factor: OMPL's RRTConnect has no setRewireFactor"):
        get_planner("ompl-rrtconnect-rs", rewire_factor=1.5)


def test_range_scale_is_a_factor_of_ompls_own_default_range():
    from starplanner.planner import Termination

    s = load_scene(EXAMPLE)
    ranges = {}
    for planner in ("ompl-rrtconnect-rs", "ompl-rrtstar-rs", "ompl-informedrrtstar-rs"):
        for scale in (None, 1.0, 2.5):
            p = get_planner(planner, **({} if scale is None else {"range_scale": scale}))
            prob = p._problem(s, Termination.until(time.perf_counter() + 5))
            prob.planner.setup()  # OMPL configures its default range here
            ranges[planner, scale] = prob.planner.getRange()
        assert ranges[planner, None] > 0 and ranges[planner, 1.0] == pytest.approx(ranges[planner, None], rel=1e-12)
        assert ranges[planner, 2.5] == pytest.approx(2.5 * ranges[planner, None], rel=1e-12)
    with pytest.raises(ParameterError, match="range_scale: give range or range_scale, not both"):
        get_planner("ompl-rrtstar-rs", range=3.0, range_scale=2.0)
    with pytest.raises(ParameterError, match="range_scale: OMPL's BITstar has no setRange"):
        get_planner("ompl-bitstar-rs", range_scale=2.0)
