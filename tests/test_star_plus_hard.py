"""`star-plus` where planning is hard: gaps entered at an angle, forward-only cars, racks, and the anytime mode.

The scenes are the hard suites star-plus was developed on (never the held-out ones); the numbers asserted are
fixed by geometry: a path shorter than the paper level's PA cannot have gone round the wall, a path from a
deterministic planner is the same bytes twice, an anytime answer never costs more than the one-shot answer.
"""

import json
import math

import pytest

from starplanner import get_planner
from starplanner.path import Path, line
from starplanner.plus.guides import route_length
from starplanner.plus.shortcut import NO_EXTRA, ShortcutOptions, _guide_graph
from starplanner.scene import Pose
from starplanner.steering import Steer
from starplanner.suites import suite


def _scene(suite_name: str, name: str):
    return next(s for s in suite(suite_name) if s.name == name)


def _bytes(result) -> str:
    return json.dumps(result.path.to_dict())


def test_a_polyline_guide_never_joins_its_vertex_headings_by_an_empty_piece():
    # PA as a polyline turns 90 degrees at (5, 0): the two nodes there share a point, not a heading, so no fixed
    # edge may join them (an empty piece would be a heading jump the validator rejects)
    guide = Path([line(Pose(0, 0, 0), 5.0), line(Pose(5, 0, math.pi / 2), 5.0)])
    opts = ShortcutOptions(step=0.5, cusp_cost=1.0)
    nodes, fixed = _guide_graph(guide, guide.start, guide.end, Steer(1.0), opts, False, NO_EXTRA)
    assert sum(1 for nd in nodes if nd.pose.distance(Pose(5, 0, 0)) < 1e-12) == 2
    edges = [(i, j, prims) for j, into in enumerate(fixed) for i, prims, _ in into]
    assert edges
    for i, j, prims in edges:
        assert prims, (i, j)
        assert prims[0].start.distance(nodes[i].pose) < 1e-9 and prims[0].start.heading_error(nodes[i].pose) < 1e-9
        assert prims[-1].end.distance(nodes[j].pose) < 1e-9 and prims[-1].end.heading_error(nodes[j].pose) < 1e-9


@pytest.mark.parametrize("name", ["gap-diag45-small-0.9m", "gap-diag30-small-0.7m", "gap-diag60-small-1m"])
def test_a_gap_entered_at_an_angle_is_driven_through(name):
    # the gap is narrower than the paper's 2z: the paper level's PA goes round the wall, and a path shorter than
    # that PA cannot have gone round
    s = _scene("hard-diagonal", name)
    round_the_wall = route_length(s)
    r = get_planner("star-plus").plan(s)
    assert r.solved, r.reason
    assert r.path.length < round_the_wall, (r.path.length, round_the_wall)


@pytest.mark.parametrize("name", ["forward-car-0", "forward-car-1"])
def test_a_forward_only_car_facing_away_gets_the_search_where_the_guides_detour(name):
    # the car cannot reverse and faces away from its route: the guides' best costs more than `detour` times their
    # PA, so the end planner's search to the goal runs too and its shorter answer is taken
    s = _scene("hard-forward", name)
    guides_only = get_planner("star-plus", search_expansions=0).plan(s)
    r = get_planner("star-plus").plan(s)
    assert r.solved and guides_only.solved and r.path.cusps == 0, r.reason
    assert "search" in r.stats["phases"] and r.source == "search"
    assert r.path.length < guides_only.path.length - 0.5, (r.path.length, guides_only.path.length)


@pytest.mark.parametrize("to_root", [True, False])
def test_the_end_planner_gives_a_car_that_cannot_reverse_only_forward_paths(to_root):
    # the end planner itself, at the goal (paths traced back to it) and at the start (paths leaving it)
    from starplanner.plus.ends import EndBudget, end_exits

    s = _scene("hard-forward", "forward-small-0")
    root = s.goal if to_root else s.start
    found, _ = end_exits(s.checker, root, to_root, s.vehicle.turning_radius, EndBudget(expansions=200))
    assert found, "the end planner found no pose out of the tight spot"
    for e in found:
        pose, prims = e.pose, e.path
        assert prims and {p.direction for p in prims} == {1}
        path = Path(list(prims))
        near, far = (path.end, path.start) if to_root else (path.start, path.end)
        assert near.distance(root) < 1e-9 and far.distance(pose) < 1e-9


@pytest.mark.parametrize("name", ["forward-small-0", "forward-small-1"])
def test_the_goal_end_drives_a_forward_only_car_forward_into_its_goal(name):
    # anytime mode runs the end planner at both ends; at the goal it searches backwards in time, so for a car that
    # cannot reverse it must use the strokes that, traced back, drive forward (a reversing last piece is
    # rejected by the validator)
    s = _scene("hard-forward", name)
    assert not s.vehicle.can_reverse
    r = get_planner("star-plus", anytime=True, rounds=1).plan(s, time_limit=30)
    assert r.solved and not r.validator_rejected, r.reason
    assert {p.direction for p in r.path.primitives} == {1}


def test_a_rack_slot_the_close_guides_miss_is_found_with_more_room():
    s = _scene("hard-racks", "racks-small-x1.05-0")
    r = get_planner("star-plus").plan(s)
    assert r.solved, r.reason


def test_the_exit_search_stops_once_no_new_exit_comes_with_the_whole_budget_s_exits():
    # a rack slot's goal: the way out is one corridor, so the exits crowd (none apart from the earlier ones) and
    # the eight spread exits never come; patience ends the search well inside its budget, with the same exits
    from starplanner.plus.ends import EndBudget, end_exits

    s = _scene("hard-racks", "racks-small-x1.05-0")
    R = s.vehicle.turning_radius
    patient, st = end_exits(s.checker, s.goal, True, R, EndBudget(patience=1000))
    whole, st_whole = end_exits(s.checker, s.goal, True, R, EndBudget(patience=10**6))
    assert st_whole.why_stopped == "expansions" and st_whole.expansions == 3000
    assert st.why_stopped == "patience" and st.expansions < 0.75 * st_whole.expansions
    assert [(e.pose, e.cost) for e in patient] == [(e.pose, e.cost) for e in whole]


def test_anytime_side_nodes_move_the_path_sideways_to_a_cheaper_one():
    # the car through a 2.3 m gap: its path follows the guide's offset through the gap, and a DAG over the path's
    # own poses can only cut across it; nodes beside it (0.05 R and 0.2 R either side, 0.7 times that in the third
    # round) let the same three rounds take a cheaper line (2.9% here)
    s = _scene("hard-axle", "gap-axlecar-2.3m")
    R = s.vehicle.turning_radius
    along = get_planner("star-plus", anytime=True, rounds=3, sideways=False).plan(s, time_limit=30)
    beside = get_planner("star-plus", anytime=True, rounds=3).plan(s, time_limit=30)
    assert along.solved and beside.solved, (along.reason, beside.reason)
    cost = [r.path.length + R * r.path.cusps for r in (along, beside)]
    assert cost[1] < 0.99 * cost[0], cost


def test_anytime_side_nodes_nearer_the_path_each_round_give_a_cheaper_path(monkeypatch):
    # a 2% slot's rear goal: by the fourth round the path lies near its best line, and side nodes as far out as in
    # the second round (0.05 R and 0.2 R) only cross it; 0.7 times nearer each round, the same four rounds reach
    # a path at least 1% cheaper (2.7% here)
    from starplanner.plus import improve

    s = _scene("hard-slots", "slot-small-x1.25-gap2pc-rear")
    R = s.vehicle.turning_radius
    nearer = get_planner("star-plus", anytime=True, rounds=4).plan(s, time_limit=30)
    monkeypatch.setattr(improve, "SIDE_SHRINK", 1.0)
    kept = get_planner("star-plus", anytime=True, rounds=4).plan(s, time_limit=30)
    assert nearer.solved and kept.solved, (nearer.reason, kept.reason)
    cost = [r.path.length + R * r.path.cusps for r in (kept, nearer)]
    assert cost[1] < 0.99 * cost[0], cost


@pytest.mark.parametrize("suite_name,name", [("hard-bays", "bay-small-0.8m-reverse"),
                                             ("hard-diagonal", "gap-diag45-small-0.8m")])
def test_anytime_rounds_are_deterministic_and_never_worse(suite_name, name):
    s = _scene(suite_name, name)
    R = s.vehicle.turning_radius
    once = get_planner("star-plus").plan(s)
    a = get_planner("star-plus", anytime=True, rounds=3).plan(s)
    b = get_planner("star-plus", anytime=True, rounds=3).plan(s)
    assert a.solved and once.solved
    assert _bytes(a) == _bytes(b)  # counted rounds: the same bytes whatever the machine's speed
    assert a.path.length + R * a.path.cusps <= once.path.length + R * once.path.cusps + 1e-9
    times = [t for t, _ in a.convergence]
    lengths = [x for _, x in a.convergence]
    assert times == sorted(times) and a.convergence[-1][1] == pytest.approx(a.path.length)
    assert len(lengths) >= 1 and a.stats["anytime_rounds"] == 3


def test_where_star_solves_star_plus_solves_and_is_no_costlier():
    for s in suite("narrow"):
        star = get_planner("star").plan(s)
        if not star.solved:
            continue
        plus = get_planner("star-plus").plan(s)
        R = s.vehicle.turning_radius
        assert plus.solved, (s.name, plus.reason)
        assert plus.path.length + R * plus.path.cusps <= star.path.length + R * star.path.cusps + 1e-6, s.name
