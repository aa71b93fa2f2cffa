"""Reliability: bad input, degenerate geometry and generated scenes never give a wrong path or a crash."""

import functools
import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from conftest import EXAMPLE, ROOT
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from starplanner import get_planner, planners
from starplanner.cli import main
from starplanner.metrics import evaluate
from starplanner.registry import is_deterministic
from starplanner.scene import Pose, Scene, SceneError, Vehicle, load_scene, scene_from_dict
from starplanner.suites.direct import direct_free

DETERMINISTIC = [n for n in planners() if is_deterministic(n)]  # each held to its claim below
# in-process: AORRTC on the (symmetric) Dubins space can loop inside OMPL past its time limit, as SORRT* can
# (seen here: R = 2, seed 152), and plan() cannot interrupt C++; it runs isolated in the slow all-planner tests
FAST_OMPL = ["ompl-rrtconnect-rs", "ompl-rrtstar-rs", "ompl-bitstar-rs", "ompl-rrt-dubins", "ompl-kpiece1-rs",
             "ompl-prm-rs", "ompl-aorrtc-rs"]


def _check(result, scene):
    """The one property: solved with a valid path, or not solved with a reason and no path."""
    assert result.status in ("solved", "failed", "timeout")
    if result.solved:
        m = evaluate(result.path, scene)
        assert m.valid, m.problems
    else:
        assert result.reason and result.path is None


# -- generated scenes ----------------------------------------------------------------------------------

@st.composite
def scenes(draw):
    size = draw(st.sampled_from([12.0, 20.0, 30.0]))
    n = draw(st.integers(0, 6))
    obstacles = []
    for _ in range(n):
        kind = draw(st.sampled_from(["convex", "L", "box-at-wall"]))
        cx = draw(st.floats(0.1 * size, 0.9 * size))
        cy = draw(st.floats(0.1 * size, 0.9 * size))
        r = draw(st.floats(0.03 * size, 0.15 * size))
        if kind == "convex":
            k = draw(st.integers(3, 7))
            ang = sorted(draw(st.lists(st.floats(0, 2 * math.pi), min_size=k, max_size=k)))
            pts = [(cx + r * math.cos(a), cy + r * math.sin(a)) for a in ang]
            poly = shapely.Polygon(pts).convex_hull
        elif kind == "L":
            w = 0.35 * r
            poly = shapely.Polygon([(cx, cy), (cx + r, cy), (cx + r, cy + w), (cx + w, cy + w), (cx + w, cy + r),
                                    (cx, cy + r)])
        else:  # touching the bounds
            poly = shapely.box(0.0, cy - r / 2, r, cy + r / 2)
        if isinstance(poly, shapely.Polygon) and poly.is_valid and poly.area > 1e-3:
            obstacles.append(poly)
    if draw(st.booleans()) and len(obstacles) >= 1:  # a touching neighbour
        b = obstacles[0].bounds
        obstacles.append(shapely.box(b[2], b[1], b[2] + 0.1 * size, b[3]))
    veh = Vehicle(1.0, 0.6, draw(st.sampled_from([0.5, 1.0, 2.0])))
    start = Pose(draw(st.floats(1, size - 1)), draw(st.floats(1, size - 1)), draw(st.floats(-math.pi, math.pi)))
    goal = Pose(draw(st.floats(1, size - 1)), draw(st.floats(1, size - 1)), draw(st.floats(-math.pi, math.pi)))
    try:
        return Scene.build("generated", (0, 0, size, size), tuple(obstacles), veh, start, goal)
    except SceneError:
        assume(False)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(scene=scenes(), name=st.sampled_from(DETERMINISTIC))
def test_deterministic_planners_on_generated_scenes(scene, name):
    _check(get_planner(name).plan(scene, time_limit=5), scene)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(scene=scenes(), name=st.sampled_from(FAST_OMPL), seed=st.integers(0, 1000))
def test_ompl_planners_on_generated_scenes(scene, name, seed):
    _check(get_planner(name).plan(scene, seed=seed, time_limit=0.2), scene)


# Floors on the solve rate, on scenes drawn as the properties above draw theirs (12-30 m squares, up to 6 convex,
# L or wall-touching obstacles of 3-15 % of the side, R of 0.5, 1 or 2 m, random free poses), from a seeded
# generator (hypothesis's derandomized draws change with what the process has imported), keeping the first
# FLOOR_EXAMPLES whose direct path (the obstacle-free Reeds-Shepp path) collides: those need planning. Most are
# solvable; a floor below what each planner solves today (comments) keeps a planner that stops solving, or a
# test that stops planning, from passing on "never wrong" alone.
FLOOR_EXAMPLES = 40
FLOORS = {"star": 35, "star-paper": 35, "star-reverse": 35, "star-plus": 36, "hybrid-astar": 36, "laumond": 26,
          "reeds-shepp": 0}  # today: 39, 40, 39, 40, 40, 30 of the 40 (and reeds-shepp none, being the direct path)
OMPL_FLOORS = {"ompl-rrtconnect-rs": ({"iterations": 2000}, 36), "ompl-kpiece1-rs": ({"iterations": 2000}, 36),
               "ompl-rrt-dubins": ({"iterations": 2000}, 29)}  # today: 40, 40, 33 (Dubins: forward only)


def _generated_scene(seed: int) -> Scene | None:
    """One scene of `scenes()`'s distribution, drawn with numpy from `seed` (None when a pose is not free)."""
    rng = np.random.default_rng(seed)

    def u(lo, hi):
        return float(rng.uniform(lo, hi))

    size = float(rng.choice([12.0, 20.0, 30.0]))
    obstacles = []
    for _ in range(int(rng.integers(0, 7))):
        kind = ("convex", "L", "box-at-wall")[int(rng.integers(0, 3))]
        cx, cy, r = u(0.1 * size, 0.9 * size), u(0.1 * size, 0.9 * size), u(0.03 * size, 0.15 * size)
        if kind == "convex":
            ang = np.sort(rng.uniform(0, 2 * math.pi, int(rng.integers(3, 8))))
            poly = shapely.Polygon([(cx + r * math.cos(a), cy + r * math.sin(a)) for a in ang]).convex_hull
        elif kind == "L":
            w = 0.35 * r
            poly = shapely.Polygon([(cx, cy), (cx + r, cy), (cx + r, cy + w), (cx + w, cy + w), (cx + w, cy + r),
                                    (cx, cy + r)])
        else:
            poly = shapely.box(0.0, cy - r / 2, r, cy + r / 2)
        if isinstance(poly, shapely.Polygon) and poly.is_valid and poly.area > 1e-3:
            obstacles.append(poly)
    if rng.random() < 0.5 and obstacles:
        b = obstacles[0].bounds
        obstacles.append(shapely.box(b[2], b[1], b[2] + 0.1 * size, b[3]))
    veh = Vehicle(1.0, 0.6, float(rng.choice([0.5, 1.0, 2.0])))
    start = Pose(u(1, size - 1), u(1, size - 1), u(-math.pi, math.pi))
    goal = Pose(u(1, size - 1), u(1, size - 1), u(-math.pi, math.pi))
    try:
        return Scene.build(f"generated-{seed}", (0, 0, size, size), tuple(obstacles), veh, start, goal)
    except SceneError:
        return None


@functools.cache
def _needing_planning() -> tuple[Scene, ...]:
    out = []
    for seed in range(10_000):
        s = _generated_scene(seed)
        if s is not None and not direct_free(s):
            out.append(s)
            if len(out) == FLOOR_EXAMPLES:
                return tuple(out)
    raise AssertionError("the generator gives too few scenes needing planning")


def _solve_rate(planner, params, time_limit):
    """How many of the FLOOR_EXAMPLES scenes needing planning the planner solves (each run `_check`ed)."""
    solved = 0
    for scene in _needing_planning():
        r = get_planner(planner, **params).plan(scene, time_limit=time_limit, seed=1)
        _check(r, scene)
        solved += r.solved
    return solved


@pytest.mark.parametrize("name", sorted(FLOORS))  # the built-in ones (a test's plugin may have registered more)
def test_deterministic_planners_solve_most_generated_scenes(name):
    solved = _solve_rate(name, {}, 5)
    if name == "reeds-shepp":
        assert solved == 0  # it is the direct path, which collides in every one of them
    else:
        assert solved >= FLOORS[name], (name, solved, FLOOR_EXAMPLES)


@pytest.mark.parametrize("name", sorted(OMPL_FLOORS))
def test_ompl_planners_solve_most_generated_scenes(name):
    params, floor = OMPL_FLOORS[name]
    solved = _solve_rate(name, params, 60)  # iteration budgets end the runs: the same on a loaded machine
    assert solved >= floor, (name, solved, FLOOR_EXAMPLES)

@pytest.mark.slow
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(scene=scenes(), data=st.data())
def test_every_registered_planner_on_generated_scenes(scene, data):
    name = data.draw(st.sampled_from([p for p in planners() if not p.startswith("fault-")]))
    if not name.startswith("ompl-"):
        _check(get_planner(name).plan(scene, time_limit=3, seed=1), scene)
        return
    # OMPL planners run isolated, as in studies: some never return from solve() (SORRT* on Dubins loops in
    # OMPL's OrderedInfSampler), which no in-process code can interrupt; isolated, that is a recorded timeout
    from starplanner.path import Path
    from starplanner.study import RunSpec, run_isolated

    row = run_isolated(RunSpec(name, {}, "generated", scene.name, scene.to_dict(), 1, 0.3), grace=5.0)
    assert row["status"] in ("solved", "failed", "timeout") and (row["status"] == "solved" or row["reason"])
    if row["status"] == "solved":
        assert evaluate(Path.from_dict(json.loads(row["path"])), scene).valid


# -- degenerate cases ----------------------------------------------------------------------------------

SMALL = Vehicle(1.0, 0.6, 1.0)


def _scene(obstacles=(), start=(3, 3, 0), goal=(15, 12, 0), bounds=(0, 0, 20, 20), vehicle=SMALL):
    return Scene.build("degenerate", bounds, tuple(obstacles), vehicle, Pose(*start), Pose(*goal))


@pytest.mark.parametrize("name", DETERMINISTIC + ["ompl-rrtconnect-rs"])
def test_start_equal_to_goal(name):
    s = _scene(start=(5, 5, 0.3), goal=(5, 5, 0.3))
    r = get_planner(name).plan(s, seed=1, time_limit=2)
    _check(r, s)
    assert r.solved, r.reason  # the start is the goal: every planner has the empty motion at hand
    assert r.path.length == pytest.approx(0.0, abs=1e-9)


def test_start_heading_already_on_ps_needs_no_maneuver():
    th = math.atan2(9, 12)  # the straight line from the start to the goal, and both headings along it
    s = _scene(start=(3, 3, th), goal=(15, 12, th))
    r = get_planner("star").plan(s)
    assert r.solved and r.artefacts["star"].start.kind == "aligned" and r.artefacts["star"].goal.kind == "aligned"
    assert r.path.cusps == 0 and r.path.length == pytest.approx(15.0)


@pytest.mark.parametrize("rule", ["paper", "minimal"])
def test_beta_exactly_pi(rule):
    # boxed in so that no geodesic fits: the Star maneuver must turn through exactly pi
    box = [shapely.box(0, 0, 20, 3.9), shapely.box(0, 6.1, 20, 20), shapely.box(0, 0, 1.0, 20)]
    s = Scene.build("beta-pi", (0, 0, 30, 20), tuple(box), Vehicle(1.0, 0.6, 1.0), Pose(3.5, 5.0, math.pi),
              Pose(26, 5.0, 0.0))
    r = get_planner("star", rule=rule).plan(s)
    _check(r, s)
    # PS leaves eastwards and the car faces west, so the start maneuver turns it through beta = pi; the corridor
    # (y 3.9 to 6.1) is 2.2 m wide, less than the 2 R + W = 2.6 m a U-turn of radius R sweeps: a Star maneuver
    assert r.solved, r.reason
    assert r.artefacts["star"].start.kind == "star"
    assert r.artefacts["star"].start.star.beta == pytest.approx(math.pi)


def test_repeated_and_collinear_vertices():
    poly = shapely.Polygon([(8, 8), (8, 8), (10, 8), (12, 8), (12, 12), (10, 12), (8, 12)])
    s = _scene(obstacles=[poly])
    for name in DETERMINISTIC:
        _check(get_planner(name).plan(s), s)


def test_path_grazing_a_vertex():
    # two squares touching at a corner, the straight line from start to goal passes exactly through it
    a, b = shapely.box(6, 2, 9, 9), shapely.box(9, 9, 12, 16)
    s = _scene(obstacles=[a, b], start=(2, 16, 0), goal=(18, 2, 0))
    for name in DETERMINISTIC:
        _check(get_planner(name).plan(s), s)


def test_start_and_goal_on_an_offset_boundary():
    from starplanner.star.offset import offset_polygon

    sq = shapely.box(8, 8, 12, 12)
    z = offset_polygon(sq, 1.0, Vehicle(1.0, 0.6, 1.0).circumradius).z
    s = _scene(obstacles=[sq], start=(8 - z, 10, math.pi / 2), goal=(12 + z, 10, -math.pi / 2))
    for name in DETERMINISTIC:
        _check(get_planner(name).plan(s), s)


def test_enclosed_goal_is_a_failure_for_every_deterministic_planner():
    ring = (shapely.box(12, 7, 18, 8), shapely.box(12, 12, 18, 13), shapely.box(12, 7, 13, 13),
            shapely.box(17, 7, 18, 13))
    s = _scene(obstacles=ring, goal=(15, 10, 0))
    for name in DETERMINISTIC:
        r = get_planner(name).plan(s, time_limit=5)
        assert not r.solved and r.reason


def test_room_smaller_than_any_star_maneuver():
    # a 1.4 m wide dead end: the body fits, but no maneuver of R = 1 can turn it round
    walls = (shapely.box(0, 0, 12, 4.3), shapely.box(0, 5.7, 12, 20), shapely.box(0, 0, 1.0, 20))
    s = Scene.build("dead-end", (0, 0, 20, 20), walls, Vehicle(1.0, 0.6, 1.0), Pose(3, 5, math.pi), Pose(17, 10, 0))
    for name in ("star", "star-paper"):
        r = get_planner(name).plan(s)
        _check(r, s)
    # star offsets each wall (right-angled corners, alpha = 45 deg) by eq. 5's z = R (1 - sin a) + d sin a =
    # 0.705 m, more than the 0.7 m from the start to either side wall: the start lies in an offset polygon
    d, a = s.vehicle.circumradius, math.pi / 4
    assert 0.7 < 1.0 - math.sin(a) + d * math.sin(a)
    r = get_planner("star").plan(s)
    assert r.status == "failed" and "start lies inside an offset polygon" in r.reason
    # star-paper measures d_min to the real walls and centres: no Star maneuver fits inside, so it backs straight
    # out along its heading's line past the mouth of the dead end (x = 12), then turns forward: one cusp
    r = get_planner("star-paper").plan(s)
    assert r.solved, r.reason
    assert r.artefacts["star"].start.kind != "star"
    first = r.path.moving()[0]
    assert first.direction == -1 and first.curvature == 0.0 and first.end.x > 12.0
    assert r.path.cusps == 1


# the last: a millimetre car (0.6 mm wide) at 0.9 x the farthest its scene may lie, MAX_EXTENT_RATIO x 0.6 mm
@pytest.mark.parametrize("shift,scale", [(1e6, 1.0), (0.0, 1e-3), (-1.5e4, 1e-3)])
def test_far_from_the_origin_and_millimetre_scenes(shift, scale):
    base = load_scene(ROOT / "examples" / "example.json")

    def tf(p):
        return shapely.affinity.translate(shapely.affinity.scale(p, scale, scale, origin=(0, 0)), shift, shift)

    v = base.vehicle
    s = Scene.build("moved", tuple(np.array(base.bounds) * scale + shift), tuple(tf(o) for o in base.obstacles),
              Vehicle(v.length * scale, v.width * scale, v.turning_radius * scale),
              Pose(base.start.x * scale + shift, base.start.y * scale + shift, 0.0),
              Pose(base.goal.x * scale + shift, base.goal.y * scale + shift, 0.0))
    ref = get_planner("star").plan(base)
    r = get_planner("star").plan(s)
    assert r.solved, r.reason
    assert evaluate(r.path, s).valid
    assert r.path.length == pytest.approx(ref.path.length * scale, rel=1e-6)
    h = get_planner("hybrid-astar").plan(s)
    _check(h, s)


# -- scene file fuzzing --------------------------------------------------------------------------------

json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=5),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=4), children, max_size=3),
    max_leaves=12,
)


def _paths(d, prefix=()):
    yield prefix
    if isinstance(d, dict):
        for k, v in d.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            yield from _paths(v, prefix + (i,))


@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_mutated_scene_files_give_the_documented_error(data):
    d = json.loads(json.dumps(EXAMPLE))
    paths = [p for p in _paths(d) if p]
    for _ in range(data.draw(st.integers(1, 3))):
        path = data.draw(st.sampled_from(paths))
        parent = d
        try:
            for k in path[:-1]:
                parent = parent[k]
            op = data.draw(st.sampled_from(["replace", "delete", "nan", "huge"]))
            if op == "replace":
                parent[path[-1]] = data.draw(json_values)
            elif op == "delete":
                del parent[path[-1]]
            elif op == "nan":
                parent[path[-1]] = float("nan")
            else:
                parent[path[-1]] = [[0.5, 0.5]] * 2000
        except (KeyError, IndexError, TypeError):
            continue
    try:
        scene_from_dict(d)
    except SceneError as exc:
        assert str(exc)


@pytest.mark.parametrize("text", ["", "[]", "null", '{"name": 3}', '{"bounds": "x"}', "{" * 10000,
                                  json.dumps({**EXAMPLE, "obstacles": [[[0, 0]] * 100000]})])
def test_cli_exits_2_on_broken_files(tmp_path, capsys, text):
    f = tmp_path / "s.json"
    f.write_text(text)
    assert main(["plan", str(f), "--out", str(tmp_path / "p.json")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and "Traceback" not in err


# -- determinism -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", DETERMINISTIC)
def test_deterministic_planners_give_the_same_path_bit_for_bit(name):
    from starplanner.suites.generators import random_scene

    solved = 0
    for seed in (2, 9):
        s = random_scene(seed)
        a, b = get_planner(name).plan(s, seed=1), get_planner(name).plan(s, seed=7)  # and the seed is ignored
        assert a.status == b.status
        if a.solved:
            assert a.path.to_dict() == b.path.to_dict()
            solved += 1
        else:
            assert a.reason == b.reason
    assert solved >= 1  # a path is compared: every one solves random_scene(2), all but reeds-shepp scene 9 too


# -- limits ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name,limit", [("star", 0.3), ("hybrid-astar", 0.5), ("ompl-rrtstar-rs", 0.5)])
def test_time_limit_is_respected_within_ten_percent(name, limit):
    from starplanner.suites import suite

    s = suite("random-dense", 1)[0]
    r = get_planner(name).plan(s, time_limit=limit, seed=1)
    assert r.planning_time <= 1.1 * limit + 0.05  # the last term: validating the path after the budget


_BIG = """
import sys
from starplanner import get_planner, validate
from starplanner.scene import Pose, Scene, Vehicle
from starplanner.suites.generators import random_polygon_map
b, polys, s, g = random_polygon_map(10_000, 3)
assert sum(len(p.exterior.coords) - 1 for p in polys) >= 9_000
scene = Scene.build("big", b, tuple(polys), Vehicle(*map(float, sys.argv[1:4])), Pose(*s, 0.0), Pose(*g, 0.0))
r = get_planner("star").plan(scene, time_limit=60)
hwm = [l.split()[1] for l in open("/proc/self/status") if l.startswith("VmHWM:")][0]
print(r.solved, r.path is not None and validate(r.path, scene)[0], hwm)
"""


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads the peak from Linux's /proc")
def test_ten_thousand_vertex_scene_plans_within_memory():
    # in a process of its own: a test worker's peak resident memory holds every test it ran before. The peak is
    # the process's own VmHWM, not getrusage's ru_maxrss: Linux carries ru_maxrss across exec, so a child forked
    # from a 1 GiB test worker reported the worker's peak as its own
    import subprocess
    import sys

    v = (SMALL.length, SMALL.width, SMALL.turning_radius)
    out = subprocess.run([sys.executable, "-c", _BIG, *map(repr, v)], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    solved, valid, rss = out.stdout.split()
    assert solved == "True" and valid == "True"  # solved, with a path the shared validator accepts
    assert int(rss) < 1024 * 1024  # KiB: under 1 GiB resident
