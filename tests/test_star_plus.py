"""`star-plus`: direct connection, shortening, footprint-exact phases, cusps, determinism, validation."""

import json
import math

import pytest
import shapely
from conftest import empty_scene
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from starplanner import get_planner
from starplanner.collision import CollisionChecker
from starplanner.path import Path, arc, line
from starplanner.plus.shortcut import ShortcutOptions, shortcut
from starplanner.scene import Pose, Scene, SceneError, Vehicle
from starplanner.steering import Steer, dubins, reeds_shepp
from starplanner.suites import suite
from starplanner.suites.builtin import narrow, tight
from starplanner.suites.builtin import reverse as reverse_suite
from starplanner.suites.generators import random_scene


def _bytes(result) -> str:
    return json.dumps(result.path.to_dict() if result.path else None)


def test_empty_scene_gives_the_cheapest_obstacle_free_word():
    # the shortest Reeds-Shepp path here has a cusp: at the default cusp cost (one R) the forward Dubins path,
    # 2.5 cm longer, is cheaper and nothing can beat it (every path with a cusp costs at least RS + R); without a
    # cusp cost the Reeds-Shepp path is the answer, exactly
    s = empty_scene(start=(2, 2, 0.3), goal=(9, 5, 2.0))
    rs = reeds_shepp.shortest_path(s.start, s.goal, 1.0)
    assert rs.cusps == 1
    r = get_planner("star-plus").plan(s)
    assert r.solved and r.source == "direct" and r.stats["phases"] == ["direct"] and r.path.cusps == 0
    assert r.path.length == pytest.approx(dubins.distance(s.start, s.goal, 1.0), abs=1e-12)
    assert rs.length < r.path.length < rs.length + 1.0
    free = get_planner("star-plus", cusp_cost=0.0).plan(s)
    assert free.solved and free.path.primitives == rs.primitives


def test_a_vehicle_that_cannot_reverse_gets_the_dubins_path():
    v = Vehicle(1.0, 0.6, 1.0, can_reverse=False)
    s = Scene.build("dubins", (0, 0, 20, 20), (), v, Pose(3, 3, 0), Pose(9, 4, math.pi))
    r = get_planner("star-plus").plan(s)
    assert r.solved and r.path.cusps == 0
    assert r.path.length == pytest.approx(dubins.distance(s.start, s.goal, 1.0), abs=1e-9)


def _corridor(top):
    # a corridor from y = 1 to top - 1 with a wall across the direct line from y = 1 to 2.4
    walls = (shapely.box(0, 0, 30, 1), shapely.box(0, top - 1, 30, top), shapely.box(14, 1, 15, 2.4))
    return Scene.build("corridor", (0, 0, 30, top), walls, Vehicle(1.0, 0.6, 1.0), Pose(2, 2.2, 0), Pose(28, 2.2, 0))


def test_straight_corridor_no_longer_than_star():
    # 2.4 m wide, the gap beside the wall 1 m: both must go round, star-plus never longer. Star cannot here (its
    # offsets, z = 0.705 m about each wall, close the 1 m gap), so the comparison is made in the corridor 3.4 m
    # wide (a 2 m gap), where both solve
    s = _corridor(4.4)
    star = get_planner("star").plan(s)
    plus = get_planner("star-plus").plan(s)
    assert plus.solved
    assert not star.solved and "among the offset polygons" in star.reason
    wide = _corridor(5.4)
    star, plus = get_planner("star").plan(wide), get_planner("star-plus").plan(wide)
    assert star.solved and plus.solved
    assert plus.path.length <= star.path.length + 1e-9


def test_narrow_gaps_star_cannot_enter_are_solved():
    # every gap of the narrow suite leaves at least 5 cm each side of the 0.6 m body; star solves 2 of 6
    scenes = narrow(6)
    assert len(scenes) == 6
    for s in scenes:
        r = get_planner("star-plus").plan(s)
        assert r.solved, (s.name, r.reason)


@pytest.mark.parametrize("name,max_cusps", [("bay-0.84", 1), ("parallel-2.2", 2)])
def test_bay_and_parallel_slot_solved_with_few_cusps(name, max_cusps):
    s = next(sc for sc in tight(10) if sc.name == name)
    r = get_planner("star-plus").plan(s)
    assert r.solved, r.reason
    assert r.path.cusps <= max_cusps
    # no shorter than the obstacle-free Reeds-Shepp distance, the lower bound
    assert r.path.length >= reeds_shepp.distance(s.start, s.goal, s.vehicle.turning_radius) - 1e-9


def test_parallel_slot_star_refuses_is_solved():
    s = next(sc for sc in tight(10) if sc.name == "parallel-2.2")
    assert not get_planner("star").plan(s).solved  # the goal lies inside an offset polygon
    assert get_planner("star-plus").plan(s).solved


def test_deterministic_byte_for_byte():
    s = random_scene(7, n_obstacles=10)
    a = get_planner("star-plus").plan(s, seed=1)
    b = get_planner("star-plus").plan(s, seed=2)
    assert a.solved  # the bytes compared are a path's, not two Nones
    assert a.status == b.status and _bytes(a) == _bytes(b)


def test_cusp_cost_trades_length_for_cusps():
    s = next(sc for sc in tight(10) if sc.name == "bay-0.84-out")
    cheap = get_planner("star-plus", cusp_cost=0.0).plan(s)
    dear = get_planner("star-plus", cusp_cost=10.0).plan(s)
    assert cheap.solved and dear.solved
    assert dear.path.cusps <= cheap.path.cusps


def test_shortcut_replaces_a_detour_by_the_exact_connection():
    # a guide that wiggles in an empty room: the DAG's edge from start to goal is the Reeds-Shepp path
    s = empty_scene(start=(2, 5, 0), goal=(12, 5, 0))
    R = 1.0
    p0 = Pose(2, 5, 0)
    a1 = arc(p0, R * math.pi / 4, 1 / R)
    a2 = arc(a1.end, R * math.pi / 4, -1 / R)
    a3 = arc(a2.end, R * math.pi / 4, -1 / R)
    a4 = arc(a3.end, R * math.pi / 4, 1 / R)
    end = a4.end
    guide = Path([a1, a2, a3, a4, line(end, 12 - end.x)])
    assert guide.end.distance(s.goal) < 1e-9
    path, stats = shortcut(guide, s.start, s.goal, CollisionChecker.of(s), Steer(R),
                           ShortcutOptions(step=0.5, cusp_cost=1.0), guide_free=True)
    assert path.length == pytest.approx(10.0, abs=1e-9) and path.cusps == 0
    assert stats.sweeps >= 1


@settings(max_examples=30, deadline=None)
@given(st.floats(-10, 10), st.floats(-10, 10), st.floats(-math.pi, math.pi), st.floats(-math.pi, math.pi),
       st.booleans())
def test_steer_words_match_the_modules_shortest(x, y, th0, th1, rev):
    a, b = Pose(0.0, 0.0, th0), Pose(x, y, th1)
    p = Steer(1.3, rev).path(a, b)
    ref = reeds_shepp.shortest_path(a, b, 1.3) if rev else dubins.shortest_word(a, b, 1.3).to_path(a, 1.3)
    assert p.length == pytest.approx(ref.length, abs=1e-9)
    assert p.end.distance(b) < 1e-6


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.integers(3, 10))
def test_never_invalid_on_random_scenes(seed, n):
    try:
        s = random_scene(seed, n_obstacles=n)
    except SceneError:
        assume(False)  # not an example: hypothesis draws another, so max_examples scenes are planned
    r = get_planner("star-plus").plan(s)
    assert not r.validator_rejected, r.reason
    assert r.status in ("solved", "failed", "timeout")


@pytest.mark.parametrize("kw,name", [({"cusp_cost": -1}, "cusp_cost"), ({"step": 0}, "step"),
                                     ({"batch": 0}, "batch"), ({"k_paths": 1.5}, "k_paths"),
                                     ({"margin": float("nan")}, "margin"), ({"refine_step": 0}, "refine_step"),
                                     ({"gates": "yes"}, "gates"), ({"end_expansions": -1}, "end_expansions"),
                                     ({"refine_top": 0}, "refine_top"), ({"lattice": True}, "lattice"),
                                     ({"cusp_cost": True}, "cusp_cost"), ({"route_gain": -1}, "route_gain"),
                                     ({"refine": 1}, "refine"),
                                     ({"flip": "no"}, "flip"), ({"refine_passes": 0}, "refine_passes")])
def test_bad_parameters_name_themselves(kw, name):
    with pytest.raises(ValueError, match=name):
        get_planner("star-plus", **kw)


# What a run may take past its limit: the direct check before the first poll of the clock, the validation of
# what is returned, and a first call's warm-up of the grid and compiled kernels (2 ms and 70 ms here): a quarter
# of a second, for a loaded machine.
LATE = 0.25


def test_time_limit_is_honoured():
    s = next(sc for sc in tight(10) if sc.name == "parallel-2.2")
    r = get_planner("star-plus").plan(s, time_limit=1e-4)
    assert r.status in ("timeout", "solved")  # the direct check may finish first; never a late search
    assert r.planning_time <= 1e-4 + LATE, r.planning_time
    assert get_planner("star-plus").deterministic and get_planner("star-plus").default_time_limit == 10.0
    # mid-search: in this slot (the car's goal 2% of its width from the curb) star-plus searches for seconds
    # before anything is found, so 0.5 s must cut it
    slot = next(sc for sc in suite("hard-slots") if sc.name == "slot-car-x1.05-gap2pc-centre")
    r = get_planner("star-plus").plan(slot, time_limit=0.5)
    assert r.status == "timeout" and "time limit" in r.reason
    assert 0.5 <= r.planning_time <= 0.5 + LATE, r.planning_time


def test_route_length_is_the_straight_line_in_the_open_and_inf_inside_an_offset():
    from starplanner.plus.guides import route_length

    s = empty_scene(start=(2, 2, 0), goal=(10, 8, 1.0))
    assert route_length(s) == pytest.approx(10.0, abs=1e-9)  # a 6-8-10 triangle
    slot = next(sc for sc in tight(10) if sc.name == "parallel-2.2")
    assert route_length(slot) == math.inf  # the paper's offsets swallow the goal in its slot


def test_the_end_planners_search_alone_reaches_the_slot_exactly_and_free():
    from starplanner.plus.ends import end_search

    s = next(sc for sc in tight(10) if sc.name == "parallel-2.2")
    checker = CollisionChecker.of(s)
    path, stats = end_search(s, checker, Steer(1.0), 1.0, 5000)
    assert path is not None, stats
    assert path.end.distance(s.goal) < 1e-6 and path.end.heading_error(s.goal) < 1e-6
    assert checker.first_collision(path) is None
    assert path.max_curvature <= 1.0 + 1e-9


def test_star_plus_solves_at_least_20_of_the_24_bench_mr_queries():
    # the floor on every derived Bench-MR query (starplanner/suites/bench-mr/*.json); plan() validates
    import glob

    from conftest import ROOT

    from starplanner import load_scene

    files = sorted(glob.glob(str(ROOT / "starplanner" / "suites" / "bench-mr" / "*.json")))
    assert len(files) == 24
    solved = sum(get_planner("star-plus").plan(load_scene(f)).solved for f in files)
    assert solved >= 20


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.integers(3, 10))
def test_shortening_never_costs_more_than_its_guide_and_stays_free(seed, n):
    # star's PC as the guide (free for the real footprint): the cheapest chain can always take the guide's own
    # pieces, so it costs at most the guide (length + cusp cost) and is free and exact at both ends
    try:
        s = random_scene(seed, n_obstacles=n)
    except SceneError:
        assume(False)
    pc = get_planner("star").plan(s)
    assume(pc.solved)  # without a guide there is nothing to shorten: hypothesis draws another scene
    checker, R = CollisionChecker.of(s), s.vehicle.turning_radius
    path, _ = shortcut(pc.path, s.start, s.goal, checker, Steer(R), ShortcutOptions(step=R, cusp_cost=R),
                       guide_free=True)
    assert path is not None
    assert path.length + R * path.cusps <= pc.path.length + R * pc.path.cusps + 1e-9
    assert checker.first_collision(path) is None
    assert path.start.distance(s.start) < 1e-9 and path.end.distance(s.goal) < 1e-6
    assert max((e for _, e, _ in path.junction_errors()), default=0.0) < 1e-6


def test_a_guide_with_other_end_headings_is_joined_to_the_true_start_and_goal():
    # a straight guide (PS-like) along y = 5 whose headings are east, from a start facing north to a goal facing
    # south: its first and last pieces cannot be driven, so the chain must begin and end with exact connections
    s = empty_scene(start=(2, 5, math.pi / 2), goal=(14, 5, -math.pi / 2))
    guide = Path([line(Pose(2, 5, 0), 12.0)])
    path, _ = shortcut(guide, s.start, s.goal, CollisionChecker.of(s), Steer(1.0),
                       ShortcutOptions(step=1.0, cusp_cost=1.0), guide_free=True)
    assert path is not None
    assert path.start.distance(s.start) < 1e-9 and path.start.heading_error(s.start) < 1e-9
    assert path.end.distance(s.goal) < 1e-6 and path.end.heading_error(s.goal) < 1e-6
    assert max((e for _, e, h in path.junction_errors()), default=0.0) < 1e-6
    # no shorter than the obstacle-free optimum between the two poses
    assert path.length >= reeds_shepp.distance(s.start, s.goal, 1.0) - 1e-9


def test_a_flipped_piece_is_the_same_trace_driven_backwards():
    from starplanner.plus.shortcut import _flipped

    for p in (arc(Pose(1, 2, 0.3), 1.2, 1.0), arc(Pose(1, 2, 0.3), 0.7, -0.5, -1), line(Pose(0, 0, 2.0), 3.0)):
        q = _flipped(p)
        a, b = p.pose_at([0.0, 0.4, p.length]), q.pose_at([0.0, 0.4, q.length])
        assert q.direction == -p.direction and q.length == p.length
        assert abs(a[:, :2] - b[:, :2]).max() < 1e-12  # the same points at the same distances
        errors = [Pose(0, 0, x).heading_error(Pose(0, 0, y + math.pi)) for x, y in zip(a[:, 2], b[:, 2], strict=True)]
        assert max(errors) < 1e-12


def test_a_start_facing_away_is_driven_back_along_the_guide():
    # dead-end-to-bay (reverse suite): the car faces the dead end and its goal is reached backwards, so the
    # route's guide (PS, driven forward) is best followed in reverse all the way; the reversed twins let the DAG
    # do that (no cusp), where without them it must turn round (cusps, and longer)
    s = next(sc for sc in reverse_suite(12) if sc.name == "dead-end-to-bay")
    with_twins = get_planner("star-plus").plan(s)
    without = get_planner("star-plus", flip=False).plan(s)
    assert with_twins.solved and without.solved
    assert with_twins.path.cusps == 0 and all(p.direction == -1 for p in with_twins.path.moving())
    R = s.vehicle.turning_radius
    assert with_twins.path.length + R * with_twins.path.cusps < without.path.length + R * without.path.cusps
    assert _bytes(get_planner("star-plus").plan(s)) == _bytes(with_twins)


def test_a_cusp_that_saves_less_than_it_costs_gives_way_to_the_forward_connection():
    # b lies just behind a: the shortest Reeds-Shepp word backs up (cusps); at 10 R a cusp, the forward-only
    # (Dubins) loop is the cheaper connection, and it is the one kept, exact at b
    from starplanner.plus.connections import forward_instead, word_cost

    a, b = Pose(0, 0, 0), Pose(-0.5, 0.3, 0.2)
    rs = list(Steer(1.0).path(a, b).primitives)
    assert Path(rs).cusps >= 1
    c_rs = word_cost(rs, 0, 10.0)
    w, c = forward_instead(Steer(1.0, reverse=False), a, b, rs, c_rs, 0.0, 0, 10.0)
    assert Path(w).cusps == 0 and c < c_rs and c == pytest.approx(dubins.distance(a, b, 1.0), abs=1e-9)
    assert Path(w).end.distance(b) < 1e-6 and Path(w).end.heading_error(b) < 1e-6
    # at no cost per cusp the shortest word stays
    assert forward_instead(Steer(1.0, reverse=False), a, b, rs, word_cost(rs, 0, 0.0), 0.0, 0, 0.0)[0] is rs


@pytest.mark.parametrize("scene_name", ["paper", "narrow"])
def test_a_planner_plus_shortcut_is_its_path_through_star_plus_own_shortener(scene_name):
    """`X+shortcut` (`plus/post.py`): X's own path, then the same shortener star-plus runs on its guides (gates and
    refinement included), kept where it costs less (length + R per cusp). On fig. 9 it is shorter; on the 3 m
    narrow passage it drops Hybrid A*'s cusp for a longer, cheaper path."""
    from starplanner.planner import Termination
    from starplanner.plus.post import shorten

    s = suite(scene_name, 1)[0]
    raw = get_planner("hybrid-astar").plan(s, time_limit=10)
    post = get_planner("hybrid-astar+shortcut").plan(s, time_limit=10)
    assert raw.solved and post.solved and post.stats["shortened"]
    assert post.stats["raw_length"] == raw.path.length and post.stats["raw_cusps"] == raw.path.cusps
    R = s.vehicle.turning_radius
    assert post.path.length + R * post.path.cusps < raw.path.length + R * raw.path.cusps - 1e-6
    again, improved = shorten(raw.path, s, Termination(None))  # the same code, called directly
    assert improved and again.primitives == post.path.primitives
    if scene_name == "paper":
        assert post.path.length < raw.path.length - 1e-3
    else:
        assert raw.path.cusps == 1 and post.path.cusps == 0 and post.path.length > raw.path.length


@pytest.mark.parametrize("scene_name", ["bay-small-0.8m-reverse", "gap-diag45-small-1m", "clutter-small-1",
                                        "parallel-car-x1.5", "deadend-car-2.5m-goal-inside"])
def test_the_compiled_ranking_of_a_nodes_predecessors_is_the_python_one(scene_name, monkeypatch):
    """Every ranking star-plus's DAG passes ask for on a hard scene, compiled (`_rank_kernel.ranked`) and in
    Python with OMPL's distance (`ranked_connections`): the same predecessors in the same order, the same number
    of exact lengths, costs equal to rounding."""
    from starplanner.plus import connections, shortcut
    from starplanner.plus.shortcut import ShortcutStats

    if not connections.compiled_ranking_available(Steer(1.0)):
        pytest.skip("numba is off")
    scene = next(s for n in ("hard-bays", "hard-diagonal", "hard-clutter", "hard-parallel", "hard-deadends")
                 for s in suite(n) if s.name == scene_name)
    seen = []
    real = connections.compiled_ranking

    def both(dp, j, bound, m):
        before = dp.stats.distances
        got = real(dp, j, bound, m)
        stats = ShortcutStats()
        want = connections.ranked_connections(
            j, dp.nodes, dp.xy, dp.cost, dp.steer, bound, m, stats, dp.gain, dp.chords,
            lambda i: dp.opts.cusp_cost * connections.cusps_guess(dp.nodes[i].pose, dp.nodes[j].pose, dp.arrive[i]))
        seen.append((got, want, dp.stats.distances - before, stats.distances))
        return got

    monkeypatch.setattr(shortcut, "compiled_ranking", both)
    assert get_planner("star-plus").plan(scene, time_limit=30).solved
    assert len(seen) > 20 and sum(len(w) for _, w, _, _ in seen) > 40
    for got, want, n_got, n_want in seen:
        assert [i for _, i in got] == [i for _, i in want] and n_got == n_want
        assert all(abs(a - b) <= 1e-9 * max(1.0, b) for (a, _), (b, _) in zip(got, want, strict=True))
