"""The independent oracle (tests/oracle.py) on solved paths of every planner family, the oracle's own tests
(it rejects known-bad paths, accepts known-good ones, and never misses what dense sampling finds), and
star-plus's determinism across two fresh processes."""

import functools
import json
import math
import os
import subprocess
import sys

import numpy as np
import oracle
import pytest
import shapely
from conftest import ROOT, unchecked_scene
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from starplanner import get_planner
from starplanner.metrics import validate
from starplanner.path import Path, arc, line
from starplanner.scene import Pose, Scene, SceneError, Vehicle
from starplanner.suites import suite

CAR = Vehicle(1.0, 0.6, 1.0)


def _room(obstacles=(), start=None, goal=None, vehicle=CAR, bounds=(0, 0, 20, 10)):
    return Scene.build("oracle", bounds, tuple(obstacles), vehicle, start or Pose(2, 5, 0), goal or Pose(18, 5, 0))


def _line_scene(path, obstacles=(), vehicle=CAR, bounds=(0, 0, 20, 10)):
    """A scene whose start and goal are the path's own ends (so only the sweep can be wrong)."""
    return Scene(_room(obstacles, vehicle=vehicle, bounds=bounds).world, path.start, path.end, "oracle")


def _both_reject(path, scene, what):
    rep = oracle.check(path, scene)
    assert not rep.ok and any(what in p for p in rep.problems), rep.problems
    assert not validate(path, scene)[0]  # the shared validator agrees: the fixture is really bad


# -- the oracle itself: known-bad paths are rejected, known-good ones accepted ---------------------------

def test_a_path_through_an_obstacle_is_rejected():
    p = Path([line(Pose(2, 5, 0), 16.0)])
    _both_reject(p, _line_scene(p, [shapely.box(9, 4, 11, 6)]), "overlaps obstacle 0")


def test_a_line_grazing_a_wall_by_one_millimetre_is_rejected():
    # the body's left side at y = 5.3 runs 1 mm into a wall whose face is at y = 5.299
    p = Path([line(Pose(2, 5, 0), 16.0)])
    _both_reject(p, _line_scene(p, [shapely.box(8, 5.3 - 1e-3, 12, 8)]), "overlaps obstacle 0")


def test_an_arc_grazing_between_its_ends_by_one_millimetre_is_rejected():
    # a quarter turn left about (5, 6): the body's outer corners sweep the circle of radius hypot(0.5, 1.3);
    # a small square's vertex pokes 1 mm inside that circle at -45 deg, where no end footprint comes near it
    c, far = np.array([5.0, 6.0]), math.hypot(0.5, 1.3)
    u = np.array([math.cos(-math.pi / 4), math.sin(-math.pi / 4)])
    tip = c + (far - 1e-3) * u
    square = shapely.affinity.rotate(shapely.box(tip[0], tip[1] - 0.1, tip[0] + 0.2, tip[1] + 0.1), -45,
                                     origin=(tip[0], tip[1]))
    p = Path([arc(Pose(5, 5, 0), math.pi / 2, 1.0)])
    s = _line_scene(p, [square])
    _both_reject(p, s, "overlaps obstacle 0")
    # the same square moved 1 mm outwards (tip on the circle + 1 mm): nothing touches it
    clear = shapely.affinity.translate(square, *(2e-3 * u))
    assert oracle.check(p, _line_scene(p, [clear])).ok and validate(p, _line_scene(p, [clear]))[0]


def test_leaving_the_bounds_by_one_millimetre_is_rejected():
    p = Path([line(Pose(2, 9.701, 0), 16.0)])  # the left side at y = 10.001
    s = Scene(_room(bounds=(0, 0, 20, 10.0)).world, Pose(2, 9.69, 0), Pose(18, 9.69, 0), "oracle")
    rep = oracle.check(p, s)
    assert not rep.ok and any("leaves the bounds" in q for q in rep.problems)


def test_a_kinked_path_is_rejected():
    a = line(Pose(2, 5, 0), 6.0)
    b = line(Pose(8, 5, 0.01), 6.0)  # same point, heading jumps by 0.01 rad
    p = Path([a, b])
    rep = oracle.check(p, _line_scene(p))
    assert not rep.ok and any("junction 0" in q and "heading gap" in q for q in rep.problems), rep.problems
    gap = Path([a, line(Pose(8.001, 5, 0), 6.0)])  # a 1 mm jump in position
    rep = oracle.check(gap, _line_scene(gap))
    assert not rep.ok and any("position gap 0.001" in q for q in rep.problems), rep.problems


def test_a_too_tight_arc_is_rejected():
    p = Path([arc(Pose(5, 5, 0), 1.0, 1.01)])
    rep = oracle.check(p, _line_scene(p))
    assert not rep.ok and any("curvature" in q for q in rep.problems), rep.problems
    ok = Path([arc(Pose(5, 5, 0), 1.0, 1.0 + 1e-7)])  # within the 1e-6 relative tolerance
    assert oracle.check(ok, _line_scene(ok)).ok


def test_missing_the_goal_or_reversing_a_forward_only_car_is_rejected():
    s = _room()
    short = Path([line(s.start, 15.98)])
    assert any("does not reach the goal" in q for q in oracle.check(short, s).problems)
    fwd = Vehicle(1.0, 0.6, 1.0, can_reverse=False)
    back = Path([line(Pose(18, 5, 0), 16.0, -1)])
    rep = oracle.check(back, _line_scene(back, vehicle=fwd))
    assert any("cannot" in q for q in rep.problems)
    assert not oracle.check(Path([]), s).ok


def test_known_good_paths_touching_walls_are_accepted():
    # a corridor exactly 0.6 m wide: the body touches both walls along all of its length (touching is allowed)
    walls = [shapely.box(0, 0, 20, 4.7), shapely.box(0, 5.3, 20, 10)]
    p = Path([line(Pose(2, 5, 0), 16.0)])
    s = _line_scene(p, walls)
    rep = oracle.check(p, s)
    assert rep.ok, rep.problems
    assert validate(p, s)[0]
    # a turn, a cusp and a reverse arc in the open, exact at the scene's start and goal
    a1 = arc(Pose(4, 4, 0), math.pi / 2, 1.0)
    a2 = line(a1.end, 2.0)
    a3 = arc(a2.end, math.pi / 3, -1.0, -1)
    q = Path([a1, a2, a3])
    s2 = _line_scene(q)
    rep = oracle.check(q, s2)
    assert rep.ok and rep.hulls > 100, rep
    assert validate(q, s2)[0]


def test_the_oracle_computes_poses_of_its_own_that_agree_with_pose_at():
    for prim in (arc(Pose(1, 2, 0.3), 2.5, 0.7, -1), line(Pose(-3, 1, 2.0), 4.0), arc(Pose(0, 0, 1), 3, -1e-13)):
        t = np.linspace(0, prim.length, 7)
        mine = oracle.poses(prim.start.x, prim.start.y, prim.start.theta, prim.curvature, prim.direction, t)
        assert np.abs(mine - prim.pose_at(t)).max() < 1e-9


def test_a_path_far_from_the_origin_is_checked_like_one_at_it():
    # 1.5e7 m out, near the farthest offset a scene of this car may lie at (2.8e7 x its 0.6 m side), a coordinate
    # carries 2e-9 m of rounding: the oracle's own centred frame absorbs it; at 1e12 the scene is refused at load
    with pytest.raises(SceneError, match="from the origin"):
        Scene.build("too-far", (1e12, 1e12, 1e12 + 20, 1e12 + 10), (), CAR, Pose(1e12 + 2, 1e12 + 5, 0),
                    Pose(1e12 + 18, 1e12 + 5, 0))
    o = 1.5e7
    walls = [shapely.box(o, o, o + 20, o + 4.699), shapely.box(o, o + 5.301, o + 20, o + 10)]  # 1 mm each side
    p = Path([line(Pose(o + 2, o + 5, 0), 16.0)])
    s = Scene.build("far", (o, o, o + 20, o + 10), tuple(walls), CAR, p.start, p.end)
    assert oracle.check(p, s).ok
    bad = Path([line(Pose(o + 2, o + 5.002, 0), 16.0)])  # 1 mm into the upper wall
    assert any("overlaps obstacle 1" in q for q in oracle.check(bad, s).problems)


@st.composite
def _near_misses(draw):
    """One to three primitives from (5, 5) and a small square whose corner is put within 3 mm of the body's
    boundary at a random instant (inside or outside it), opening away from the body."""
    prims, pose = [], Pose(5.0, 5.0, draw(st.floats(-math.pi, math.pi)))
    for _ in range(draw(st.integers(1, 3))):
        k = draw(st.sampled_from([0.0, 1.0, -1.0, 0.5, -0.7]))
        p = arc(pose, draw(st.floats(0.2, 2.5)), k, draw(st.sampled_from([1, -1])))
        prims.append(p)
        pose = p.end
    prim = draw(st.sampled_from(prims))
    x, y, th = prim.pose_at(draw(st.floats(0, 1)) * prim.length)
    u, side = draw(st.floats(-1, 1)), draw(st.integers(0, 3))
    hl, hw = CAR.length / 2, CAR.width / 2
    local, normal = [((hl, u * hw), 0.0), ((u * hl, hw), 90.0), ((-hl, u * hw), 180.0), ((u * hl, -hw), 270.0)][side]
    delta = draw(st.floats(-3e-3, 3e-3))
    nang = math.radians(normal) + th
    bx = x + local[0] * math.cos(th) - local[1] * math.sin(th) + delta * math.cos(nang)
    by = y + local[0] * math.sin(th) + local[1] * math.cos(th) + delta * math.sin(nang)
    size = draw(st.floats(0.02, 0.4))
    phi = math.degrees(nang) - draw(st.floats(0, 90))  # the corner's wedge [phi, phi + 90] opens outwards
    sq = shapely.affinity.rotate(shapely.box(bx, by, bx + size, by + size), phi, origin=(bx, by))
    return Path(prims), sq


def _dense_verdicts(path, square, eps, clear_by=5e-4):
    """Brute force, for the property test: footprints every 0.5 mm of the body's motion. Returns (deep, clear):
    deep, some sampled footprint eroded by eps overlaps the square's interior (so the true path overlaps it by
    more than eps); clear, every sampled full footprint is more than `clear_by` (>= 0.5 mm) from it (so the true
    sweep, whose points are within 0.25 mm of a sample's, stays clear_by - 0.25 mm from it)."""
    v, step = CAR, 5e-4
    d = math.hypot(v.length / 2, v.width / 2)
    deep, gap = False, math.inf
    for p in path.primitives:
        ds = step / (1 + abs(p.curvature) * d)  # no body point moves more than `step` between samples
        t = np.linspace(0, p.length, max(2, math.ceil(p.length / ds) + 1))
        poses = p.pose_at(t)
        c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])

        def rects(hl, hw, poses=poses, c=c, s=s):
            u, w = np.array([1, -1, -1, 1]) * hl, np.array([1, 1, -1, -1]) * hw
            return shapely.polygons(np.stack([poses[:, :1] + u * c[:, None] - w * s[:, None],
                                              poses[:, 1:2] + u * s[:, None] + w * c[:, None]], axis=-1))

        eroded = rects(v.length / 2 - eps, v.width / 2 - eps)
        deep = deep or bool(shapely.relate_pattern(eroded, square, "2********").any())
        gap = min(gap, float(shapely.distance(rects(v.length / 2, v.width / 2), square).min()))
    return deep, gap > clear_by


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_near_misses())
def test_the_oracle_never_misses_what_dense_sampling_finds(case):
    path, square = case
    s = unchecked_scene((-20, -20, 30, 30), (square,), CAR, path.start, path.end)  # ends may overlap it too
    rep = oracle.check(path, s)
    deep, clear = _dense_verdicts(path, square, rep.eps)
    event(f"deep={deep} clear={clear} oracle={rep.ok}")
    if deep:
        assert not rep.ok, "dense sampling finds an overlap deeper than eps that the oracle misses"
    if clear:
        assert rep.ok, rep.problems  # not conservative beyond its tolerance


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_near_misses())
def test_the_shared_sweep_agrees_with_dense_sampling_beyond_its_tolerance(case):
    # what the validator sweeps with: an overlap deeper than the oracle's eps is always found, and a sweep clear
    # by more than twice the sweep tolerance (plus dense sampling's own 0.25 mm) is never called a collision
    path, square = case
    s = unchecked_scene((-20, -20, 30, 30), (square,), CAR, path.start, path.end)
    checker = s.world.validator_checker
    deep, clear = _dense_verdicts(path, square, 1e-4 * min(CAR.length, CAR.width),
                                  clear_by=2 * checker.sweep_tolerance + 2.5e-4)
    hit = checker.first_collision(path)
    event(f"deep={deep} clear={clear} hit={hit is not None}")
    if deep:
        assert hit is not None
    if clear:
        assert hit is None, hit


def test_the_validator_is_conservative_by_at_most_its_sweep_tolerance():
    # a quarter turn left about c = (5, 6): no body point comes nearer c than the near side's midpoint, 0.7 m
    # from it, so a vertex 5 mm nearer (0.695 m, at -45 deg) is clear of the swept body by 5 mm; the oracle and
    # dense sampling agree, the shared validator reports a collision
    c = np.array([5.0, 6.0])
    u = np.array([math.cos(-math.pi / 4), math.sin(-math.pi / 4)])
    n = np.array([-u[1], u[0]])
    tip = c + 0.695 * u
    kite = shapely.Polygon([tip, tip - 0.1 * u + 0.05 * n, tip - 0.15 * u, tip - 0.1 * u - 0.05 * n])
    p = Path([arc(Pose(5, 5, 0), math.pi / 2, 1.0)])
    s = _line_scene(p, [kite])
    assert oracle.check(p, s).ok and _dense_verdicts(p, kite, 6e-5)[1]
    assert validate(p, s)[0]


# -- every planner family's solved paths, held to the oracle ---------------------------------------------

# Scenes that need planning (every direct path collides), a few from each hard family: (suite, scene name).
SCENES = [("narrow", "narrow-3m"), ("narrow", "narrow-1.4m"), ("hard-gaps", "gap-small-0.7m-1"),
          ("hard-bays", "bay-small-1.2m-reverse"), ("hard-bays", "bay-small-0.8m-nose"),
          ("hard-parallel", "parallel-small-x1.1"), ("hard-deadends", "deadend-small-1.6m-goal-inside"),
          ("reverse", "bay-out-1.6x4"), ("reverse", "bay-out-2.2x2.5"), ("bench-mr", "parking3-q0"),
          ("bench-mr", "parking2-q0"), ("random-dense", "dense-1"), ("random-dense", "dense-2")]

# name -> (planner, parameters, floor of solved scenes of SCENES). The OMPL planners run on iteration budgets
# (with a time limit far beyond them) and a fixed seed, so their runs are the same on a loaded machine; the
# floors are what each solves here less a margin (star's family cannot enter gaps or slots its offsets close,
# Laumond's PA needs room round every obstacle).
FAMILIES = {
    "star": ("star", {}, 6),  # 7 today: not the 1.4 m gap, the small gap, the slot, the dead end, bench-mr's bays
    "star-paper": ("star-paper", {}, 7),  # 8: and the dead end
    "star-reverse": ("star-reverse", {}, 7),  # 8: and the dead end
    "star-plus": ("star-plus", {}, 12),  # all 13
    "hybrid-astar": ("hybrid-astar", {}, 11),  # 12: not the small gap
    "laumond": ("laumond", {}, 2),  # 3: the 3 m gap, the wide bay, dense-2
    "ompl-rrtconnect-rs": ("ompl-rrtconnect-rs", {"iterations": 2000}, 11),  # 12
    "ompl-rrtstar-rs": ("ompl-rrtstar-rs", {"iterations": 300}, 5),  # 6
    "ompl-bitstar-rs": ("ompl-bitstar-rs", {"iterations": 300}, 10),  # 11
    "ompl-rrtconnect-dubins": ("ompl-rrtconnect-dubins", {"iterations": 2000}, 11),  # 12 (forward only)
}
SEED = 1


@functools.cache
def _scene(suite_name, name):
    return next(s for s in suite(suite_name, 12) if s.name == name)


def _run(planner, params, scene, seed):
    is_ompl = planner.startswith("ompl-")
    # OMPL: the iterations end the run, never the clock; the others: generous limits for what they solve here
    return get_planner(planner, **params).plan(scene, seed=seed, time_limit=60 if is_ompl else 3)


def _held_to_the_oracle(planner, params, scenes, seed):
    """(solved, invalid): how many of `scenes` the planner solved, and the oracle's complaints about them."""
    solved, invalid = 0, []
    for scene in scenes:
        r = _run(planner, params, scene, seed)
        if not r.solved:
            assert r.reason and r.path is None
            continue
        solved += 1
        rep = oracle.check(r.path, scene)
        if not rep.ok:
            invalid.append(f"{scene.name} / {planner} / seed {seed}: {'; '.join(rep.problems)}")
    return solved, invalid


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_every_solved_path_passes_the_independent_oracle(family):
    planner, params, floor = FAMILIES[family]
    solved, invalid = _held_to_the_oracle(planner, params, [_scene(*k) for k in SCENES], SEED)
    assert not invalid, "\n".join(invalid)
    assert solved >= floor, f"{family} solved {solved} of {len(SCENES)} (floor {floor})"


# -- star-plus: the same bytes from two fresh processes ---------------------------------------------------

# the end planner's search (a Bench-MR bay, a parallel slot), its exits (a slot with the goal 12 mm from the curb),
# a narrow gap, a dense field, a reversed start
DETERMINISM_SCENES = [("bench-mr", "parking3-q0"), ("hard-parallel", "parallel-small-x1.1"),
                      ("hard-slots", "slot-small-x1.05-gap2pc-centre"), ("hard-gaps", "gap-small-0.7m-1"),
                      ("random-dense", "dense-1"), ("reverse", "dead-end-to-bay")]

_PLAN_IN_A_FRESH_PROCESS = """
import json, sys
from starplanner.suites import suite
from starplanner import get_planner
for suite_name, name in json.loads(sys.argv[1]):
    scene = next(s for s in suite(suite_name, 12) if s.name == name)
    r = get_planner("star-plus").plan(scene)
    print(json.dumps({"scene": name, "status": str(r.status), "source": r.source,
                      "path": json.dumps(r.path.to_dict() if r.path else None)}))
"""


def _fresh_processes(*hash_seeds: str) -> list[list[dict]]:
    """The lines `_PLAN_IN_A_FRESH_PROCESS` prints, from one new interpreter per hash seed (run side by side)."""
    procs = []
    for hash_seed in hash_seeds:
        env = {**os.environ, "PYTHONPATH": str(ROOT), "PYTHONHASHSEED": hash_seed}  # set and dict orders differ
        procs.append(subprocess.Popen([sys.executable, "-c", _PLAN_IN_A_FRESH_PROCESS, json.dumps(DETERMINISM_SCENES)],
                                      stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT, env=env))
    outs = []
    for p in procs:
        out, err = p.communicate(timeout=300)
        assert p.returncode == 0, err[-2000:]
        outs.append([json.loads(line) for line in out.splitlines() if line.startswith("{")])
    return outs


def test_star_plus_gives_the_same_path_bytes_in_two_fresh_processes():
    a, b = _fresh_processes("1", "2")
    assert [r["scene"] for r in a] == [name for _, name in DETERMINISM_SCENES] == [r["scene"] for r in b]
    for ra, rb in zip(a, b, strict=True):
        assert ra["status"] == "solved", ra  # the comparison is of real paths, not of two Nones
        assert ra == rb, f"{ra['scene']}: the two processes disagree"
    sources = [r["source"] for r in a]
    assert "search" in sources and any(x.endswith("+ends") for x in sources), sources  # both end-planner modes


# The larger sweep: every scene of eight suites (60), two seeds for the OMPL planners, more OMPL planners (not
# PRM and PRM*, which never return under an iteration budget, nor BIT* on Dubins, which crashes the interpreter
# on a small bay: see test_baselines_ompl.py). Floors about 90 % of what each solves today (comments, of 60).
SLOW_SUITES = {"narrow": 6, "hard-gaps": 4, "hard-bays": 8, "hard-parallel": 8, "hard-deadends": 6, "reverse": 8,
               "bench-mr": 12, "random-dense": 8}
SLOW_FAMILIES = {
    "star": ("star", {}, 21),  # 24
    "star-paper": ("star-paper", {}, 26),  # 29
    "star-reverse": ("star-reverse", {}, 24),  # 27
    "star-plus": ("star-plus", {}, 54),  # 58
    "hybrid-astar": ("hybrid-astar", {}, 48),  # 53
    "laumond": ("laumond", {}, 10),  # 12
    "ompl-rrtconnect-rs": ("ompl-rrtconnect-rs", {"iterations": 2000}, 46),  # 51, 51
    "ompl-rrtstar-rs": ("ompl-rrtstar-rs", {"iterations": 300}, 28),  # 32, 32
    "ompl-informedrrtstar-rs": ("ompl-informedrrtstar-rs", {"iterations": 300}, 28),  # 34, 32
    "ompl-bitstar-rs": ("ompl-bitstar-rs", {"iterations": 300}, 38),  # 42, 42
    "ompl-kpiece1-rs": ("ompl-kpiece1-rs", {"iterations": 2000}, 41),  # 46, 51
    "ompl-aorrtc-rs": ("ompl-aorrtc-rs", {"iterations": 300}, 35),  # 39, 41
    "ompl-rrtconnect-dubins": ("ompl-rrtconnect-dubins", {"iterations": 2000}, 47),  # 53, 52
    "ompl-rrt-dubins": ("ompl-rrt-dubins", {"iterations": 2000}, 13),  # 17, 15 (forward only, unidirectional)
}


@pytest.mark.soak  # minutes; test_every_solved_path_passes_the_independent_oracle is its default-run form
@pytest.mark.parametrize("family", sorted(SLOW_FAMILIES))
def test_every_solved_path_of_the_larger_sweep_passes_the_independent_oracle(family):
    planner, params, floor = SLOW_FAMILIES[family]
    scenes = [s for name, n in SLOW_SUITES.items() for s in suite(name, n)]
    assert len(scenes) == 60
    for seed in (1, 2) if planner.startswith("ompl-") else (SEED,):
        solved, invalid = _held_to_the_oracle(planner, params, scenes, seed)
        assert not invalid, "\n".join(invalid)
        assert solved >= floor, f"{family} seed {seed} solved {solved} of {len(scenes)} (floor {floor})"
