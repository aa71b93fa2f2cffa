"""The paper's planner end to end: every returned path passes the shared validator."""

import json
import math

import pytest
import shapely
from conftest import ROOT, empty_scene

from experiments.scenes.generators import random_scene
from starplanner import get_planner, load_scene
from starplanner.cli import main
from starplanner.metrics import evaluate
from starplanner.scene import Pose, Scene, Vehicle

FIG9 = ROOT / "experiments" / "scenes" / "fig9.json"


def test_example_scene_via_the_cli_is_accepted_by_check(tmp_path):
    out = tmp_path / "p.json"
    assert main(["plan", str(ROOT / "examples" / "example.json"), "--planner", "star", "--out", str(out)]) == 0
    assert json.loads(out.read_text())["status"] == "solved"
    assert main(["check", str(ROOT / "examples" / "example.json"), str(out)]) == 0


def test_fig9_star_paper_reproduces_eqs_6_to_9():
    s = load_scene(FIG9)
    r = get_planner("star-paper").plan(s)
    assert r.solved, r.reason
    art = r.artefacts["star"]
    st = art.start.star
    assert art.start.kind == "star"
    assert math.degrees(st.theta_path) == pytest.approx(109.544, abs=1e-3)  # PS leaves at 109.544 deg
    assert st.d_min == pytest.approx(0.82, abs=1e-6)
    assert st.n == 2 and st.arcs == 4
    assert math.degrees(st.alpha) == pytest.approx(139.886, abs=1e-3)
    assert st.r_min == pytest.approx(0.365, abs=1e-3)
    assert evaluate(r.path, s).valid


def test_fig9_minimal_rule_on_the_same_ps_uses_three_arcs():
    s = load_scene(FIG9)
    r = get_planner("star", rule="minimal", mitre_limit=None).plan(s)
    assert r.solved, r.reason
    st = r.artefacts["star"].start.star
    assert st.arcs == 3 and st.n is None
    assert math.degrees(st.theta_path) == pytest.approx(109.544, abs=1e-3)
    assert r.path.cusps < get_planner("star-paper").plan(s).path.cusps


def test_r_geodesic_is_used_where_there_is_room():
    s = empty_scene(start=(5, 10, math.pi / 2), goal=(17, 10, 0), obstacles=[shapely.box(10, 5, 12, 15)])
    r = get_planner("star").plan(s)
    assert r.solved, r.reason
    art = r.artefacts["star"]
    assert art.start.kind.startswith("geodesic") and r.path.cusps == 0


def test_aligned_start_and_goal_give_ps_exactly():
    s = empty_scene(start=(2, 10, 0), goal=(18, 10, 0))
    r = get_planner("star").plan(s)
    assert r.solved and r.path.length == pytest.approx(16.0) and r.path.cusps == 0
    assert r.artefacts["star"].start.kind == "aligned"


def test_goal_facing_back_is_met_as_the_reversed_start_problem():
    s = empty_scene(start=(2, 10, 0), goal=(18, 10, math.pi))
    r = get_planner("star").plan(s)
    assert r.solved, r.reason
    assert evaluate(r.path, s).goal_heading_error < 1e-6


def test_start_boxed_in_needs_a_star_maneuver():
    # a pocket 2.6 m wide: no turning circle of R = 1 fits with the body's clearance
    pocket = [shapely.box(0, 0, 9, 3.5), shapely.box(0, 6.1, 9, 20), shapely.box(0, 0, 1.2, 20)]
    s = Scene("pocket", (0, 0, 20, 20), tuple(pocket), Vehicle(1.0, 0.6, 1.0), Pose(3.5, 4.8, math.pi / 2),
              Pose(15, 10, 0))
    r = get_planner("star").plan(s)
    assert r.solved, r.reason
    assert r.artefacts["star"].start.kind == "star" and r.path.cusps >= 1


def test_forward_only_vehicle_is_refused_when_reversing_is_needed():
    fwd = Scene("fwd", (0, 0, 20, 20), (), Vehicle(1.0, 0.6, 1.0, can_reverse=False),
                Pose(3.5, 4.8, math.pi / 2), Pose(15, 10, 0))
    r = get_planner("star").plan(fwd)
    assert r.solved and r.path.cusps == 0 and all(p.direction == 1 for p in r.path.primitives)
    boxed = Scene("fwd-boxed", (0, 0, 20, 20), (shapely.box(0, 0, 9, 3.5), shapely.box(0, 6.1, 9, 20),
                                                shapely.box(0, 0, 1.2, 20)),
                  Vehicle(1.0, 0.6, 1.0, can_reverse=False), Pose(3.5, 4.8, math.pi / 2), Pose(15, 10, 0))
    r = get_planner("star").plan(boxed)
    assert not r.solved and "reverse" in r.reason


def test_enclosed_goal_fails_with_a_reason():
    ring = (shapely.box(12, 7, 18, 8), shapely.box(12, 12, 18, 13), shapely.box(12, 7, 13, 13),
            shapely.box(17, 7, 18, 13))
    s = Scene("enclosed", (0, 0, 20, 20), ring, Vehicle(1.0, 0.6, 1.0), Pose(2, 2, 0), Pose(15, 10, 0))
    r = get_planner("star").plan(s)
    assert r.status == "failed" and r.reason


def test_deterministic():
    s = random_scene(7)
    a, b = get_planner("star").plan(s), get_planner("star").plan(s)
    assert a.path == b.path


@pytest.mark.parametrize("name", ["star", "star-paper"])
def test_random_scenes_every_solved_path_is_valid(name):
    solved = 0
    for seed in range(40):
        r = get_planner(name).plan(random_scene(seed))
        assert r.solved or "validator" not in (r.reason or ""), r.reason
        solved += r.solved
    assert solved >= 36


@pytest.mark.slow
def test_two_hundred_random_scenes_report():
    stats = {"star": 0, "star-paper": 0}
    for seed in range(200):
        s = random_scene(seed)
        for name in stats:
            r = get_planner(name).plan(s)
            assert r.solved or "validator" not in (r.reason or "")
            stats[name] += r.solved
    assert stats["star"] >= 190
