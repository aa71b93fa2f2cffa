"""star-plus at the ends: slots, touching starts, star's own answer and the refinement of more than one option.

Each phase of `plus/run.py` that works at the ends has a test here that fails without it, on a scene whose geometry
says why the phase is needed (a goal a few centimetres from a curb in a slot barely longer than a shuffle needs, a
start against an obstacle's side), and the property the redesign promises: where `star` solves, star-plus solves,
at no higher cost (length + cusp_cost x R per cusp, cusp_cost = 1 by default).
"""

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import starplanner.plus.direct as direct_phase
import starplanner.plus.endphase as endphase
from starplanner import get_planner
from starplanner.metrics import evaluate
from starplanner.scene import Pose, Scene, SceneError, Vehicle
from starplanner.suites import suite


def _slot(name: str) -> Scene:
    return next(s for s in suite("hard-slots") if s.name == name)


def _cost(result, scene) -> float:
    return result.path.length + scene.vehicle.turning_radius * result.path.cusps


def touching_start(seed: int) -> Scene | None:
    """A 20 m square with 1-4 boxes; the start parallel to a side of the first box, its body 0-6 mm off it (a
    touching start: inside the paper's offset polygon, where no guide begins), either heading; the goal anywhere
    free. None where a pose is not free."""
    rng = np.random.default_rng(seed)
    boxes = []
    for _ in range(int(rng.integers(1, 5))):
        (cx, cy), (w, h) = rng.uniform(3, 17, 2), rng.uniform(1, 5, 2)
        boxes.append(shapely.box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2))
    veh = Vehicle(1.0, 0.6, float(rng.choice([0.5, 1.0, 2.0])))
    x0, y0, x1, y1 = boxes[0].bounds
    side, off = int(rng.integers(0, 4)), veh.width / 2 + float(rng.uniform(0, 0.006))
    along = rng.uniform(x0, x1) if side < 2 else rng.uniform(y0, y1)
    x, y, th = [(along, y0 - off, 0.0), (along, y1 + off, 0.0), (x0 - off, along, math.pi / 2),
                (x1 + off, along, math.pi / 2)][side]
    if rng.random() < 0.5:
        th = th - math.pi if th > 0 else -math.pi
    goal = Pose(float(rng.uniform(1, 19)), float(rng.uniform(1, 19)), float(rng.uniform(-math.pi, math.pi)))
    try:
        return Scene.build(f"touching-{seed}", (0, 0, 20, 20), tuple(boxes), veh, Pose(float(x), float(y), th),
                           goal)
    except SceneError:
        return None


def test_a_goal_two_centimetres_from_the_curb_needs_the_end_planner():
    # the slot is 1.05 times the tightest a greedy shuffle of five cusps leaves, the goal 2% of the width (12 mm)
    # from the curb: inside every offset polygon, so no guide ends there; only the end planner's exits reach it
    s = _slot("slot-small-x1.05-gap2pc-centre")
    without = get_planner("star-plus", end_expansions=0).plan(s, time_limit=20)
    assert not without.solved and "the goal lies inside an offset polygon" in without.reason
    r = get_planner("star-plus").plan(s, time_limit=20)
    assert r.solved, r.reason
    assert "ends" in r.stats["phases"] and r.source.endswith("+ends")
    assert evaluate(r.path, s).valid


def test_where_nothing_else_gave_a_path_the_search_runs_before_the_exits():
    # the tightest hard parallel slot (1.05 x the one-S bound): no guide reaches either end; the short search to
    # the goal finds the manoeuvre in tens of expansions, before the exits' thousands, and no later phase beats it
    s = next(x for x in suite("hard-parallel", 100) if x.name == "parallel-small-x1.05")
    r = get_planner("star-plus").plan(s, time_limit=30)
    assert r.solved and r.source == "search" and evaluate(r.path, s).valid
    phases = r.stats["phases"]
    assert phases.index("search") < phases.index("ends") and phases.count("search") == 1
    assert r.stats["search"]["why_stopped"] == "found"
    assert r.stats["search"]["expansions"] < 5000 // endphase.SHORT_SHARE < r.stats["ends"]["expansions"]


def test_a_touching_start_is_searched_from_where_no_guide_begins():
    # the start's body is within 6 mm of the box (inside the paper's offset polygon): the paper's planner plans
    # from outside it and detours, the guides planned from the end planner's exits do better, and the search
    # from the start does better still (tests/test_star_plus_ends.py documents the ends phase's order)
    s = touching_start(6)
    star = get_planner("star").plan(s)
    r = get_planner("star-plus").plan(s, time_limit=20)
    assert star.solved and r.solved, (star.reason, r.reason)
    assert r.source == "search" and {"ends", "search"} <= set(r.stats["phases"])
    exits = [cost for source, cost in r.artefacts["star-plus"]["candidates"] if source.endswith("+exits")]
    assert exits and _cost(r, s) < min(exits) < _cost(star, s)


def test_a_tight_goal_only_the_exits_reach_gets_one_short_search_only():
    # the goal 2% of the width from the curb, inside every offset polygon: only guides planned to its exits reach
    # it, and the search to the goal, which reaches it by exact words, seldom finds one free into the slot (its
    # whole budget of 5,000 expansions found none here); the short search is all it gets, and once: it ran
    # before the exits and found none, and the same search finds none again
    s = _slot("slot-axlecar-x1.25-gap2pc-rear")
    r = get_planner("star-plus").plan(s, time_limit=20)
    assert r.solved and r.source.endswith("+exits"), r.reason
    assert r.stats["phases"].count("search") == 1
    assert r.stats["search"]["expansions"] <= 5000 // endphase.SHORT_SHARE


def test_a_touching_start_with_a_goal_outside_the_offsets_gets_the_whole_search():
    # the goal faces a box, its nose 0.2 m off it: tight (within half a width of the box), yet outside the offset
    # polygons, so a guide may end there; only the exits' guides leave the touching start, and the search to the
    # goal, with its whole budget as for an open goal, finds a cheaper path than they do (3.4% here; a 25th of
    # the budget finds none)
    s = touching_start(17)
    x0, y0, _, y1 = s.obstacles[-1].bounds
    s = Scene.build("touching-17-facing", s.bounds, tuple(s.obstacles), s.vehicle, s.start,
                    Pose(x0 - 0.2 - s.vehicle.length / 2, (y0 + y1) / 2, 0.0))
    r = get_planner("star-plus").plan(s, time_limit=20)
    assert r.solved and r.source == "search", (r.reason, r.source)
    assert r.stats["search"]["expansions"] > 5000 // endphase.SHORT_SHARE
    exits = [cost for source, cost in r.artefacts["star-plus"]["candidates"] if source.endswith("+exits")]
    assert exits and _cost(r, s) < 0.98 * min(exits)


def test_star_s_own_answer_is_a_candidate_so_star_plus_is_never_weaker(monkeypatch):
    # on this touching start every phase of star-plus's own finds a costlier path than the paper's planner; star's
    # PC taken as a candidate makes star-plus exactly as good (the same path), and without it star-plus is weaker
    s = touching_start(57)
    star = get_planner("star").plan(s)
    r = get_planner("star-plus").plan(s, time_limit=20)
    assert r.solved and r.source == "star"
    assert r.path.to_dict() == star.path.to_dict()
    monkeypatch.setattr(direct_phase, "star_answer", lambda run, stop: None)
    weaker = get_planner("star-plus").plan(s, time_limit=20)
    assert not weaker.solved or _cost(weaker, s) > _cost(star, s) + 1e-6


def test_refining_the_two_cheapest_sources_beats_refining_the_cheapest_only():
    # before refinement the search's path is the cheapest; refined, a guide's from the exits is cheaper still
    s = touching_start(55)
    one = get_planner("star-plus", refine_top=1).plan(s, time_limit=20)
    two = get_planner("star-plus").plan(s, time_limit=20)
    assert one.solved and two.solved
    assert _cost(two, s) < _cost(one, s) - 1e-6


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(seed=st.integers(0, 10**6))
def test_where_star_solves_a_touching_start_star_plus_solves_it_at_no_higher_cost(seed):
    s = touching_start(seed)
    if s is None:
        return
    star = get_planner("star").plan(s, time_limit=20)
    r = get_planner("star-plus").plan(s, time_limit=20)
    if star.solved:
        assert r.solved, r.reason
        assert _cost(r, s) <= _cost(star, s) + 1e-9 * s.vehicle.turning_radius
    if r.solved:
        assert evaluate(r.path, s).valid


@pytest.mark.slow
@pytest.mark.parametrize("name", [s.name for s in suite("hard-slots")])
def test_every_hard_slot_is_solved(name):
    s = _slot(name)
    r = get_planner("star-plus").plan(s, time_limit=30)
    assert r.solved, r.reason
    assert evaluate(r.path, s).valid


def test_the_compiled_strokes_are_the_python_ones_in_order(monkeypatch):
    """`strokes` in one compiled call (`plus._strokes_kernel`) gives the Python path's strokes (two compiled sweeps
    a group, numpy between), in the same order, with `Primitive.end`'s end poses and the same sweep count: in
    slots, parallel slots, racks and bays, at poses near the curb where strokes are cut short. The sweep compiled
    inside another kernel may round a determinant differently (numba optimises the caller and the callee
    together), so a first hit may land one refinement sub-hull apart: lengths agree to within the backoff of 4
    sweep tolerances, and all but a few poses' strokes agree to the bit."""
    from starplanner.plus import strokes as st_mod
    from starplanner.plus.ends import EndStats, lattice_spacing

    rng = np.random.default_rng(21)
    checked = exact = cut = 0
    for name in ("hard-slots", "hard-parallel", "hard-racks", "hard-bays"):
        for scene in suite(name)[:2]:
            c, v = scene.checker, scene.vehicle
            motions = st_mod.motion_set(v, False)
            stroke = lattice_spacing(v)[1]
            for end in (scene.start, scene.goal):
                for _ in range(25):
                    p = Pose(end.x + float(rng.normal(0, 0.05)), end.y + float(rng.normal(0, 0.05)),
                             end.theta + float(rng.normal(0, 0.1)))
                    if not c.pose_valid(p):
                        continue
                    fast_stats, slow_stats = EndStats(), EndStats()
                    fast = st_mod.strokes(c, p, motions, stroke, fast_stats)
                    with monkeypatch.context() as m:
                        m.setattr(st_mod, "_sk", None)
                        slow = st_mod.strokes(c, p, motions, stroke, slow_stats)
                    assert [(a.curvature, a.direction) for a, _ in fast] == \
                        [(b.curvature, b.direction) for b, _ in slow] and fast_stats.sweeps == slow_stats.sweeps
                    assert all(abs(a.length - b.length) <= 4 * c.sweep_tolerance
                               for (a, _), (b, _) in zip(fast, slow, strict=True))
                    assert all(e == prim.end for prim, e in fast)
                    checked += 1
                    exact += fast == slow
                    cut += sum(prim.length < stroke for prim, _ in fast)
    assert checked > 150 and cut > 150  # near the curb most strokes are cut short
    assert exact >= 0.97 * checked


def test_the_compiled_exit_search_finds_the_python_one_s_exits(monkeypatch):
    """The exit search's compiled scores (`strokes.ExitExpander`: cells packed in one integer, the heuristic's lookup
    and the clearances in one call a pose) give the Python expander's exits (tuple cells, `to_open`, the
    checker's clearances), pose for pose and cost for cost, at the tight goals and starts of slots, parallel
    slots and bays; and the packed cells tell apart what the tuple cells tell apart."""
    from starplanner.plus import ends
    from starplanner.plus import strokes as st_mod

    checked = 0
    for name in ("hard-slots", "hard-parallel", "hard-bays"):
        for scene in suite(name)[:3]:
            c = scene.checker
            for root, to_root in ((scene.goal, True), (scene.start, False)):
                budget = ends.EndBudget(expansions=400)
                fast, fs = ends.end_exits(c, root, to_root, scene.vehicle.turning_radius, budget)
                with monkeypatch.context() as m:
                    m.setattr(ends, "_sk", None)
                    slow, ss = ends.end_exits(c, root, to_root, scene.vehicle.turning_radius, budget)
                assert (fs.expansions, fs.sweeps) == (ss.expansions, ss.sweeps)
                assert [(e.pose, e.cost, e.path) for e in fast] == [(e.pose, e.cost, e.path) for e in slow]
                checked += fs.expansions > 1
    assert checked >= 9
    rng, q = np.random.default_rng(5), 0.09
    poses = [(float(x), float(y), float(t)) for x, y, t in zip(rng.normal(0, 3, 400), rng.normal(0, 3, 400),
                                                                rng.uniform(-7, 7, 400), strict=True)]
    poses += [(x, 0.3, t) for x in (-q, -1e-12, 0.0, q - 1e-12, q) for t in (-math.pi, -0.0087, 0.0, 0.0088, 3.1415)]
    key = st_mod.cells(q, 360)
    pairs = {(key(Pose(*p)), st_mod.pack_cell(*p, q, 360)) for p in poses}
    assert len({k for k, _ in pairs}) == len({k for _, k in pairs}) == len(pairs)  # one-to-one
    assert all(st_mod._sk.pack_cell(*p, q, 360) == st_mod.pack_cell(*p, q, 360) for p in poses)


def test_poses_whose_sweep_the_kernel_refuses_take_the_python_strokes_with_the_same_cells(monkeypatch):
    """Where the strokes kernel refuses a pose's sweep (too many hulls), the compiled exit search drives that pose
    through the Python strokes and still keys it by packed cells: with a third of the poses refused (chosen by
    the pose, so both searches refuse the same ones) its exits are the Python expander's, and the refused poses
    are not handed to the kernel twice."""
    from starplanner.plus import ends
    from starplanner.plus import strokes as st_mod

    real, calls = st_mod.stroke_rows, []

    def refusing(checker, pose, motions, stroke, stats):
        calls.append(pose)
        return None if hash((pose.x, pose.y, pose.theta)) % 3 == 0 else real(checker, pose, motions, stroke, stats)

    monkeypatch.setattr(st_mod, "stroke_rows", refusing)
    refused = 0
    for scene in (suite("hard-slots")[0], suite("hard-bays")[0]):
        c, budget = scene.checker, ends.EndBudget(expansions=300)
        calls.clear()
        fast, fs = ends.end_exits(c, scene.goal, True, scene.vehicle.turning_radius, budget)
        assert len(calls) == len(set(calls)) <= fs.expansions  # one kernel try for each pose expanded
        refused += sum(hash((p.x, p.y, p.theta)) % 3 == 0 for p in calls)
        with monkeypatch.context() as m:
            m.setattr(ends, "_sk", None)
            slow, ss = ends.end_exits(c, scene.goal, True, scene.vehicle.turning_radius, budget)
        assert (fs.expansions, fs.sweeps) == (ss.expansions, ss.sweeps)
        assert [(e.pose, e.cost, e.path) for e in fast] == [(e.pose, e.cost, e.path) for e in slow]
    assert refused > 50
