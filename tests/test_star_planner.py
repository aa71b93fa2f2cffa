"""The paper's planner end to end: every returned path passes the shared validator."""

import json
import math

import pytest
import shapely
from conftest import ROOT, empty_scene

from starplanner import get_planner, load_scene
from starplanner.cli import main
from starplanner.metrics import evaluate
from starplanner.scene import Pose, Scene, Vehicle
from starplanner.star.orientation import d_min_paper, star_parameters
from starplanner.suites.generators import random_scene

FIG9 = ROOT / "starplanner" / "suites" / "fig9.json"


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
    assert d_min_paper((2, 2), s) == pytest.approx(0.82, abs=1e-6)  # the paper's d_min, to the real wall
    assert st.d_min == pytest.approx(0.82 - s.vehicle.circumradius, abs=1e-6)  # the planner's, to the wall shrunk by d
    assert st.n == 2 and st.arcs == 4
    assert math.degrees(st.alpha) == pytest.approx(139.886, abs=1e-3)
    assert st.r_min == pytest.approx(0.365, abs=1e-3)
    assert evaluate(r.path, s).valid


def test_fig9_minimal_rule_on_the_same_ps():
    s = load_scene(FIG9)
    r = get_planner("star", rule="minimal", mitre_limit=None).plan(s)
    assert r.solved, r.reason
    st = r.artefacts["star"].start.star
    assert st.arcs == math.ceil(st.beta / (math.pi - st.alpha_min)) == 4 and st.n is None
    assert math.degrees(st.theta_path) == pytest.approx(109.544, abs=1e-3)
    assert r.path.cusps <= get_planner("star-paper").plan(s).path.cusps
    # under the paper's d_min (0.82 m) the minimal rule needs three arcs where the paper's needs four
    assert star_parameters(st.theta_i, st.theta_path, d_min_paper((2, 2), s), 1.0, "minimal").arcs == 3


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
    s = Scene.build("pocket", (0, 0, 20, 20), tuple(pocket), Vehicle(1.0, 0.6, 1.0), Pose(3.5, 4.8, math.pi / 2),
              Pose(15, 10, 0))
    r = get_planner("star").plan(s)
    assert r.solved, r.reason
    assert r.artefacts["star"].start.kind == "star" and r.path.cusps >= 1


def test_forward_only_vehicle_is_refused_when_reversing_is_needed():
    fwd = Scene.build("fwd", (0, 0, 20, 20), (), Vehicle(1.0, 0.6, 1.0, can_reverse=False),
                Pose(3.5, 4.8, math.pi / 2), Pose(15, 10, 0))
    r = get_planner("star").plan(fwd)
    assert r.solved and r.path.cusps == 0 and all(p.direction == 1 for p in r.path.primitives)
    boxed = Scene.build("fwd-boxed", (0, 0, 20, 20), (shapely.box(0, 0, 9, 3.5), shapely.box(0, 6.1, 9, 20),
                                                shapely.box(0, 0, 1.2, 20)),
                  Vehicle(1.0, 0.6, 1.0, can_reverse=False), Pose(3.5, 4.8, math.pi / 2), Pose(15, 10, 0))
    r = get_planner("star").plan(boxed)
    assert not r.solved and "reverse" in r.reason


def test_enclosed_goal_fails_with_a_reason():
    ring = (shapely.box(12, 7, 18, 8), shapely.box(12, 12, 18, 13), shapely.box(12, 7, 13, 13),
            shapely.box(17, 7, 18, 13))
    s = Scene.build("enclosed", (0, 0, 20, 20), ring, Vehicle(1.0, 0.6, 1.0), Pose(2, 2, 0), Pose(15, 10, 0))
    r = get_planner("star").plan(s)
    assert r.status == "failed" and r.reason


def test_deterministic():
    s = random_scene(7)
    a, b = get_planner("star").plan(s), get_planner("star").plan(s)
    assert a.solved and a.path == b.path  # two paths, not two Nones


@pytest.mark.parametrize("name", ["star", "star-paper", "star-reverse"])
def test_random_scenes_every_solved_path_is_valid(name):
    solved = 0
    for seed in range(40):
        r = get_planner(name).plan(random_scene(seed))
        assert r.solved or "validator" not in (r.reason or ""), r.reason
        solved += r.solved
    assert solved >= 36


@pytest.mark.soak  # a minute; the 40-scene test above is its default-run form
def test_two_hundred_random_scenes_report():
    stats = {"star": 0, "star-paper": 0, "star-reverse": 0}
    cusps = {"star": 0, "star-reverse": 0}
    for seed in range(200):
        s = random_scene(seed)
        res = {}
        for name in stats:
            r = res[name] = get_planner(name).plan(s)
            assert r.solved or "validator" not in (r.reason or "")
            stats[name] += r.solved
        assert res["star-reverse"].solved or not res["star"].solved  # the option only adds candidates
        if res["star"].solved:
            for name in cusps:
                cusps[name] += res[name].path.cusps
    assert stats["star"] >= 190
    assert cusps["star-reverse"] < cusps["star"]  # the paper's Star maneuvers cost cusps the option saves


# -- beyond the paper: legs of PS driven in reverse ------------------------------------------------------

def _reverse_scene(name):
    from starplanner.suites.builtin import reverse

    return next(s for s in reverse(50) if s.name == name)


@pytest.mark.parametrize("name", ["bay-out-2.2x2.5", "bay-out-3x4", "bay-out-1.6x4"])
def test_goal_facing_out_of_its_bay_is_reached_reversing_after_one_reversal(name):
    s = _reverse_scene(name)
    paper, rev = get_planner("star").plan(s), get_planner("star-reverse").plan(s)
    assert paper.solved and rev.solved, (paper.reason, rev.reason)
    art = rev.artefacts["star"]
    assert art.legs.label == "forward-then-reverse" and art.goal.direction == -1
    # the paper turns round at the goal: a Star maneuver of beta = pi in d_min < R, eight or more cusps
    assert paper.artefacts["star"].goal.kind == "star" and paper.path.cusps >= 8
    # the option: one reversal where there is room, two arcs of radius R turning the body by beta (pi less
    # the small bend the start's R-geodesic puts at Q): r_min = R tan(beta / 4) <= d_min; one cusp
    q = art.reversal.params
    assert q.arcs == 2 and abs(math.degrees(q.beta) - 180) < 2
    assert q.r_min == pytest.approx(math.tan(q.beta / 4)) and q.r_min <= q.d_min
    assert rev.path.cusps == 1 and rev.path.length < paper.path.length
    dirs = [p.direction for p in rev.path.moving()]
    assert dirs == sorted(dirs, reverse=True)  # forward up to the reversal, reverse from it to the goal
    assert evaluate(rev.path, s).valid


def test_start_facing_a_dead_end_reverses_out_where_the_paper_has_no_room():
    s = _reverse_scene("dead-end-1.6")
    paper, rev = get_planner("star").plan(s), get_planner("star-reverse").plan(s)
    assert not paper.solved and "no room for a Star maneuver" in paper.reason
    assert rev.solved, rev.reason
    art = rev.artefacts["star"]
    assert art.legs.label == "reverse-then-forward" and art.start.direction == -1
    assert rev.path.moving()[0].direction == -1 and rev.path.cusps == art.reversal.params.arcs - 1 == 1
    assert evaluate(rev.path, s).valid


def test_both_ends_against_ps_drive_all_of_it_in_reverse():
    # hand-solvable: both headings face back along the straight PA, so PC is the 16 m line driven in reverse
    s = empty_scene(start=(2, 10, math.pi), goal=(18, 10, math.pi))
    r = get_planner("star-reverse").plan(s)
    assert r.solved and r.path.length == pytest.approx(16.0) and r.path.cusps == 0
    assert all(p.direction == -1 for p in r.path.moving()) and r.artefacts["star"].legs.label == "reverse"
    paper = get_planner("star").plan(s)
    # the paper turns round at both ends: two R-geodesic U-turns (pi R each) around a 16 m line
    assert paper.solved and paper.path.cusps == 0 and paper.path.length == pytest.approx(16 + 2 * math.pi)


def test_reverse_option_does_nothing_for_a_forward_only_vehicle():
    s = Scene.build("fwd", (0, 0, 20, 20), (), Vehicle(1.0, 0.6, 1.0, can_reverse=False), Pose(3.5, 4.8, math.pi / 2),
              Pose(15, 10, 0))
    a, b = get_planner("star").plan(s), get_planner("star-reverse").plan(s)
    assert a.solved and b.solved and a.path == b.path
    assert all(p.direction == 1 for p in b.path.primitives)


def test_reverse_option_only_adds_candidates_on_random_scenes():
    star_solved = 0
    for seed in range(30):
        s = random_scene(seed)
        a, b = get_planner("star").plan(s), get_planner("star-reverse").plan(s)
        assert b.solved or not a.solved, (seed, b.reason)
        star_solved += a.solved
    assert star_solved >= 26  # so the implication is tested on solved scenes (star solves all 30 today)


@pytest.mark.parametrize("bad", [{"k_paths": 0}, {"k_paths": -3}, {"max_arcs": 0}, {"k_paths": 2.5},
                                 {"max_arcs": True}])
def test_star_counts_must_be_positive_integers(bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        get_planner("star", **bad)
