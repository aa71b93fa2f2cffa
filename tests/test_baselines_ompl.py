"""OMPL planners behind the shared interface: valid paths, clear failures, determinism where OMPL gives it."""

import math

import pytest
import shapely
from conftest import ROOT, empty_scene

from starplanner import get_planner, load_scene, planners
from starplanner.baselines.ompl_planners import PLANNERS
from starplanner.metrics import evaluate
from starplanner.scene import Pose, Scene, Vehicle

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


def test_convergence_is_recorded_and_never_worsens():
    r = get_planner("ompl-rrtstar-rs", slices=10, iterations=400).plan(load_scene(EXAMPLE), seed=1, time_limit=60)
    costs = [c for _, c in r.artefacts["convergence"]]
    assert len(costs) >= 3 and all(b <= a + 1e-9 for a, b in zip(costs, costs[1:], strict=False))
    assert r.path.length == pytest.approx(costs[-1], rel=1e-6)  # our exact primitives = OMPL's own length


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
    assert r.status == "failed" and "cannot reverse" in r.reason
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
    assert r.solved
    assert r.stats["simplified_length"] <= r.stats["raw_length"] + 1e-9
    assert r.artefacts["raw_path"].length == pytest.approx(r.stats["raw_length"])


@pytest.mark.slow
@pytest.mark.parametrize("name", [f"ompl-{k}-{s}" for k in PLANNERS for s in ("rs", "dubins")])
def test_all_planners_never_report_an_invalid_path(name):
    # isolated, as studies run them: SORRT* on Dubins can loop forever inside OMPL (OrderedInfSampler)
    import json

    from starplanner.path import Path
    from starplanner.study import run_isolated

    s = load_scene(EXAMPLE)
    row = run_isolated({"planner": name, "params": {}, "scene_dict": s.to_dict(), "seed": 5, "budget": 2.0,
                        "grace": 5.0})
    assert row["status"] in ("solved", "failed", "timeout")
    if row["status"] == "solved":
        assert evaluate(Path.from_dict(json.loads(row["path"])), s).valid
    else:
        assert row["reason"]


# issue 14's 5e8 m scene and 1e-12 m car are now refused at load (World: float64 cannot resolve them); these are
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
    # issue 14: these got stuck in the validity callback (motions of billions of states, sweeps of billions of
    # hulls); a motion check is now bounded and past the deadline every motion is refused at once
    import time

    from starplanner.scene import scene_from_dict

    s = scene_from_dict(scene)
    t0 = time.perf_counter()
    r = get_planner(name, motion_check=motion_check).plan(s, seed=1, time_limit=0.5)
    assert time.perf_counter() - t0 < 0.5 + 2.0
    assert r.status in ("solved", "failed", "timeout") and (r.solved or r.reason)


_PRM_WITH_ITERATIONS = """
import sys
sys.path.insert(0, "tests")
from conftest import empty_scene
from starplanner import get_planner
r = get_planner(sys.argv[1], iterations=10).plan(empty_scene(), seed=1, time_limit=1)
print(r.status)
"""


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="PRM and PRM* never return under an iteration budget (seen: over 120 s "
                   "with time_limit=5; RRT-Connect, FMT*, KPIECE, AORRTC and SORRT* return at once): the poll-counting "
                   "termination condition is never honoured, and plan() cannot interrupt OMPL")
@pytest.mark.parametrize("name", ["ompl-prm-rs", "ompl-prmstar-rs"])
def test_prm_under_an_iteration_budget_returns_within_its_time_limit(name):
    import subprocess
    import sys

    try:  # isolated: in-process, the hang would take the test run with it
        out = subprocess.run([sys.executable, "-c", _PRM_WITH_ITERATIONS, name], capture_output=True, text=True,
                             timeout=20, cwd=ROOT)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{name} with iterations=10 and time_limit=1 had not returned after 20 s")
    assert out.returncode == 0, out.stderr[-2000:]


_BITSTAR_DUBINS_IN_A_BAY = """
from experiments.scenes.suites import suite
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


@pytest.mark.xfail(strict=True, reason="_result labels every run that stops short of its iterations 'time', also one "
                   "that stopped on its own with a solution after a few polls, far inside its time limit")
def test_a_run_that_solves_early_is_not_said_to_have_run_out_of_time():
    s = empty_scene()
    r = get_planner("ompl-rrtconnect-rs", iterations=2000).plan(s, seed=1, time_limit=60)
    assert r.solved and r.stats["iterations"] < 2000 and r.planning_time < 30
    assert r.budget_ended_by != "time"
