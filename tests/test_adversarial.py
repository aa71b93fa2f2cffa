"""Adversarial inputs (one fixture per defect), and an independent shapely check of every path
the validator accepts here: the union of dense footprints along the path must not overlap an obstacle."""

import copy
import json
import math
import tracemalloc

import numpy as np
import oracle
import pandas as pd
import pytest
import shapely
from conftest import EXAMPLE, ROOT
from hypothesis import given, settings
from hypothesis import strategies as st

from starplanner import get_planner
from starplanner.cli import main
from starplanner.collision import CollisionChecker, footprint_corners
from starplanner.frame import local_frame
from starplanner.metrics import evaluate, validate
from starplanner.path import Path, arc, line
from starplanner.pathcheck import check_path_file
from starplanner.pathfile import PathFileError, read_path_file, result_to_dict
from starplanner.precision import MAX_EXTENT_RATIO
from starplanner.scene import Pose, Scene, SceneError, Vehicle, scene_from_dict

DATA = ROOT / "tests" / "data"


def gap_scene(extent: float, gap: float = 0.5) -> dict:
    """The fixture: a 0.5 m gap in a wall, the 0.6 m car in front of it, in a scene `extent` wide."""
    d = json.loads((DATA / "gap-5e8.json").read_text())
    d["bounds"] = [0, 0, extent, extent]
    d["obstacles"][0][2][1] = d["obstacles"][0][3][1] = 10 - gap / 2
    d["obstacles"][1][0][1] = d["obstacles"][1][1][1] = 10 + gap / 2
    return d


def shapely_collides(path: Path, scene: Scene, step_frac: float = 0.05) -> bool:
    """Independent of collision.py: footprints every `step_frac` of the vehicle's smaller side (and at each
    primitive's end), united, intersected with the obstacles; outside the bounds counts too. Overlap areas
    below 1e-6 of the vehicle's smaller side squared are contacts."""
    frame = local_frame(scene)
    path, scene = frame.path_to_local(path), frame.scene(scene)
    size = min(scene.vehicle.length, scene.vehicle.width)
    poses = path.sample(step_frac * size)[:, :3]
    feet = shapely.union_all(shapely.polygons(footprint_corners(scene.vehicle, poses)))
    area_tol = 1e-6 * size * size
    obstacles = shapely.union_all(list(scene.obstacles)) if scene.obstacles else shapely.Polygon()
    return bool(feet.intersection(obstacles).area > area_tol
                or feet.difference(shapely.box(*scene.bounds)).area > area_tol)


def _assert_honest(result, scene):
    """Solved: validator, the dense spot check and the sound oracle (tests/oracle.py) agree it is free. Not
    solved: a reason, no path."""
    if result.solved:
        assert validate(result.path, scene)[0]
        assert not shapely_collides(result.path, scene)
        report = oracle.check(result.path, scene)
        assert report.ok, report.problems
    else:
        assert result.reason and result.path is None


# -- tolerances relative to the vehicle; unrepresentable scenes refused ------------------------

def test_issue_example_5e8_scene_is_refused_at_load_and_by_check(tmp_path, capsys):
    with pytest.raises(SceneError, match="float64 resolves"):
        scene_from_dict(gap_scene(5e8))
    path = tmp_path / "p.json"
    path.write_text(json.dumps({"primitives": [{"x": 5, "y": 10, "theta": 0, "length": 10, "curvature": 0,
                                                "direction": 1}]}))
    assert main(["check", str(DATA / "gap-5e8.json"), str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "float64" in err


def test_contact_tolerance_is_the_same_in_a_small_and_a_huge_scene():
    small, huge = scene_from_dict(gap_scene(40)), scene_from_dict(gap_scene(5e6))
    assert CollisionChecker.of(small).contact_tolerance == CollisionChecker.of(huge).contact_tolerance
    assert CollisionChecker.of(huge).contact_tolerance <= 1e-6 * 0.6


@pytest.mark.parametrize("name", ["reeds-shepp", "star", "star-reverse", "laumond"])
def test_no_planner_passes_a_too_narrow_gap_in_a_5e6_scene(name):
    """0.595 m for the 0.6 m car: the old tolerance (1e-9 x extent = 5 mm a side) let it through."""
    scene = scene_from_dict(gap_scene(5e6, 0.595))  # representable: 5e6 / 0.6 < MAX_EXTENT_RATIO
    straight = Path([line(scene.start, 10.0)])
    assert not validate(straight, scene)[0] and shapely_collides(straight, scene)
    r = get_planner(name).plan(scene, time_limit=10)
    _assert_honest(r, scene)


def test_a_start_overlapping_an_obstacle_is_refused_in_a_large_scene():
    d = gap_scene(5e6)
    d["start"] = [9.8, 5, 0]  # the body's front half inside the wall
    with pytest.raises(SceneError, match="start: footprint collides"):
        scene_from_dict(d)


def test_the_ratio_limit_is_what_float64_resolves():
    assert 1e7 < MAX_EXTENT_RATIO < 1e8
    d = gap_scene(0.5 * MAX_EXTENT_RATIO * 0.6)
    scene_from_dict(d)
    d["bounds"] = [0, 0, 2 * MAX_EXTENT_RATIO * 0.6, 40]
    with pytest.raises(SceneError):
        scene_from_dict(d)


def _example_at(o: float) -> dict:
    d = copy.deepcopy(EXAMPLE)
    d["bounds"] = [o, o, o + 25, o + 20]
    d["obstacles"] = [[[x + o, y + o] for x, y in p] for p in d["obstacles"]]
    d["start"], d["goal"] = [o + 1, o + 1, 0], [o + 23, o + 18, 0]
    return d


@pytest.mark.parametrize("o", [1e12, 1e13, -1e15, 2 * MAX_EXTENT_RATIO * 0.6])
def test_a_scene_whose_offset_float64_cannot_resolve_is_refused_at_load(o):
    """Its extent is 25 m; its coordinates at o are rounded to ulp(o) (2 mm at 1e13): a path given in them can
    hide a car sliding sideways, so the offset is held to the extent's limit (MAX_EXTENT_RATIO x the car's 0.6 m)."""
    with pytest.raises(SceneError, match=r"bounds: the scene lies .* m from the origin"):
        scene_from_dict(_example_at(o))


def test_an_offset_scene_within_the_limit_plans_like_the_scene_at_the_origin(tmp_path):
    """At 0.9 x the limit (1.5e7 m for the 0.6 m car) coordinates are stored to 2 nm: the planners plan as at
    the origin, and `check` accepts the file `plan` writes. (Was at 1e12: "no Reeds-Shepp word reaches", and
    the star planners failed on a 1.2e-4 junction gap.)"""
    base = scene_from_dict(copy.deepcopy(EXAMPLE))
    o = 0.9 * MAX_EXTENT_RATIO * 0.6
    far = scene_from_dict(_example_at(o))
    for name in ("reeds-shepp", "star"):
        a, b = get_planner(name).plan(base), get_planner(name).plan(far)
        assert a.status == b.status, (a.reason, b.reason)
        if b.solved:
            assert b.path.length == pytest.approx(a.path.length, rel=1e-9)
            assert b.path.start.x == pytest.approx(o + 1, abs=1e-6)  # the caller's frame
            _assert_honest(b, far)
            pf = read_path_file(_write(tmp_path, result_to_dict(b, far, 0.05)))
            m = check_path_file(pf, far)
            assert m.valid, m.problems
        else:
            assert "no Reeds-Shepp word" not in b.reason


# -- `check` reads the poses and the primitives ------------------------------------------------

@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    """The example planned by star, written as `plan` writes it."""
    tmp = tmp_path_factory.mktemp("planned")
    scene_file = tmp / "scene.json"
    scene_file.write_text(json.dumps(EXAMPLE))
    scene = scene_from_dict(copy.deepcopy(EXAMPLE))
    r = get_planner("star").plan(scene)
    assert r.solved
    return scene_file, scene, result_to_dict(r, scene, 0.05)


def _write(tmp_path, d, name="p.json"):
    p = tmp_path / name
    p.write_text(json.dumps(d))
    return p


def _check_code(scene_file, path_file):
    return main(["check", str(scene_file), str(path_file)])


def test_check_accepts_the_written_file_with_and_without_primitives(planned, tmp_path):
    scene_file, scene, d = planned
    assert _check_code(scene_file, _write(tmp_path, d)) == 0
    poses_only = {**d, "primitives": []}
    assert _check_code(scene_file, _write(tmp_path, poses_only)) == 0


@pytest.mark.parametrize("change", [math.pi, 0.3])
def test_poses_only_file_is_checked_for_the_goal_heading(planned, tmp_path, change, capsys):
    scene_file, _, d = planned
    e = copy.deepcopy({**d, "primitives": []})
    e["poses"][-1][2] += change
    assert _check_code(scene_file, _write(tmp_path, e)) == 1
    assert "does not reach the goal" in capsys.readouterr().out


def test_nan_heading_in_a_pose_is_a_bad_file(planned, tmp_path):
    scene_file, _, d = planned
    e = copy.deepcopy({**d, "primitives": []})
    e["poses"][-1][2] = float("nan")
    assert _check_code(scene_file, _write(tmp_path, e)) == 2


@pytest.mark.parametrize("what", ["moved", "heading", "direction", "truncated"])
def test_poses_must_agree_with_the_primitives(planned, tmp_path, what, capsys):
    scene_file, _, d = planned
    e = copy.deepcopy(d)
    if what == "moved":
        e["poses"][10][0] += 5.0
    elif what == "heading":
        e["poses"][10][2] += 0.3
    elif what == "direction":
        e["poses"][10][3] = -e["poses"][10][3]
    else:
        e["poses"] = e["poses"][: len(e["poses"]) // 2]
    assert _check_code(scene_file, _write(tmp_path, e)) == 1
    out = capsys.readouterr().out
    assert "not on the primitives' curve" in out or "is not the path's end" in out


def test_every_pose_reversed_is_refused_in_bounded_memory(planned, tmp_path):
    """Was: 11.7 GB for a 573-pose file (and 600 TiB asked for a flipped heading)."""
    scene_file, scene, d = planned
    e = copy.deepcopy({**d, "primitives": []})
    for row in e["poses"]:
        row[3] = -1
    e["poses"][5][2] += math.pi
    pf = read_path_file(_write(tmp_path, e))
    tracemalloc.start()
    m = check_path_file(pf, scene)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert not m.valid and peak < 200e6
    assert any("hulls" in p for p in m.problems)


def test_thousands_of_primitives_at_one_spot_are_refused_in_bounded_time_and_memory(planned, tmp_path):
    """4,400 zero-length primitives at the start, turning by 1e-7 rad each, and a pose on each: every pose lies on
    every primitive (19 million matches), which took minutes and gigabytes to walk."""
    from starplanner.path import Primitive

    scene_file, scene, d = planned
    a = scene.start
    spot = [Primitive(Pose(a.x, a.y, a.theta + k * 1e-7), 0.0) for k in range(4400)]
    e = {**d, "primitives": Path(spot).to_dict() + d["primitives"],
         "poses": [[a.x, a.y, a.theta + k * 1e-7, 1] for k in range(4400)] + d["poses"]}
    pf = read_path_file(_write(tmp_path, e))
    tracemalloc.start()
    m = check_path_file(pf, scene, with_clearance=False)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert not m.valid and peak < 600e6
    assert any("matches (a pose on a primitive's curve): too many to walk" in p for p in m.problems)


# -- every field validated: one line, exit 2 ---------------------------------------------------

def _prim_file(planned, tmp_path, field, value):
    _, _, d = planned
    e = copy.deepcopy(d)
    e["primitives"][1][field] = value
    return _write(tmp_path, e)


@pytest.mark.parametrize("field,value,match", [
    ("curvature", None, "expected a number, got null"), ("curvature", "x", "got str"),
    ("curvature", float("nan"), "non-finite"), ("length", 1e308, "length: must be in"),
    ("length", -1.0, "length: must be in"), ("direction", 0, "direction must be 1 or -1"),
    ("theta", True, "got bool"),
])
def test_bad_primitive_fields_are_one_line_errors(planned, tmp_path, capsys, field, value, match):
    scene_file = planned[0]
    p = _prim_file(planned, tmp_path, field, value)
    with pytest.raises(PathFileError, match=match):
        read_path_file(p)
    assert _check_code(scene_file, p) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and match.split(":")[0] in err


def test_a_400_digit_integer_is_a_one_line_error(planned, tmp_path, capsys):
    scene_file, _, d = planned
    text = json.dumps(d).replace('"curvature": 0.0', '"curvature": ' + "9" * 400, 1)
    p = tmp_path / "big.json"
    p.write_text(text)
    assert _check_code(scene_file, p) == 2
    scene_big = tmp_path / "scene.json"
    scene_big.write_text(json.dumps(EXAMPLE).replace('"length": 1.0', '"length": ' + "9" * 400))
    assert _check_code(scene_big, p) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 2 and "400 digits" in err


def test_non_utf8_files_are_one_line_errors(planned, tmp_path, capsys):
    scene_file, _, d = planned
    bad = tmp_path / "latin1.json"
    bad.write_bytes(json.dumps(EXAMPLE).encode().replace(b'"example"', b'"exampl\xe9"'))
    assert _check_code(bad, _write(tmp_path, d)) == 2
    assert _check_code(scene_file, bad) == 2
    err = capsys.readouterr().err
    assert err.count("not UTF-8") == 2 and err.count("\n") == 2


def test_yaml_errors_are_one_line(tmp_path, capsys):
    bad = tmp_path / "s.yaml"
    bad.write_text("name: x\nbounds: [0, 0\nobstacles: {\n")
    assert main(["check", str(bad), str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not valid YAML" in err


@pytest.mark.parametrize("field,value", [("seeds", ["a"]), ("seeds", [True]), ("budgets", [float("nan")]),
                                         ("budgets", [-1]), ("budgets", [float("inf")]), ("budgets", ["2"]),
                                         ("scenes_per_suite", 0), ("planners", [{"name": "star", "params": 3}]),
                                         ("reference", "star-plux")])
def test_bad_study_config_fields_name_the_field(tmp_path, field, value):
    import yaml

    from starplanner.study import load_study_config

    cfg = {"name": "t", "planners": [{"name": "star"}], "suites": ["paper"], "seeds": [0], "budgets": [1.0],
           "scenes_per_suite": 1, field: value}
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump(cfg))
    with pytest.raises(ValueError, match=field):
        load_study_config(p)


# -- bounded sweeps, bisection that stops -----------------------------------------------------

def test_tiny_car_and_tiny_radius_scenes_are_refused_at_load():
    for v in ({"length": 1e-12, "width": 1e-12, "turning_radius": 1.0},
              {"length": 1.0, "width": 0.6, "turning_radius": 1e-12}):
        d = {**copy.deepcopy(EXAMPLE), "vehicle": v}
        with pytest.raises(SceneError, match="float64 resolves"):
            scene_from_dict(d)


def _raw_scene(bounds, obstacles, vehicle, pose):
    """What the checker and the validator read, without World's validation (which refuses these vehicles)."""
    from types import SimpleNamespace

    b = tuple(float(v) for v in bounds)
    raw = SimpleNamespace(bounds=b, obstacles=tuple(obstacles), vehicle=vehicle, start=pose, goal=pose,
                          extent=max(b[2] - b[0], b[3] - b[1]))
    raw.checker = CollisionChecker(raw)
    return raw


def test_a_sweep_too_large_is_refused_before_allocating():
    """Was: 22 GB in sweep_hulls for a 1e-12 m car with R = 1 (built raw here: such a world is refused)."""
    v = Vehicle(1e-9, 1e-9, 1.0)
    scene = _raw_scene((0, 0, 20, 20), (), v, Pose(10, 5, 0))
    path = Path([arc(Pose(10, 5, 0), 2 * math.pi, 1.0)])
    tracemalloc.start()
    hit = CollisionChecker(scene).first_collision(path)
    m = evaluate(path, scene)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert hit is not None and "unbounded sweep" in hit.what
    assert not m.valid and any("hulls" in p for p in m.problems) and peak < 100e6


def test_bisection_on_a_tiny_arc_terminates():
    """Was: the bisection in first_collision looping below float spacing with R = 1e-12."""
    v = Vehicle(1.0, 0.6, 1e-12)
    box = shapely.box(10.4, 9, 11, 11)
    scene = _raw_scene((0, 0, 20, 20), (box,), v, Pose(10, 10, 0))
    path = Path([arc(Pose(10, 10, 0), 2 * math.pi * 1e-12, 1e12)])
    hit = CollisionChecker(scene).first_collision(path)
    assert hit is not None and hit.what == "obstacle 0"


# -- studies never delete results -------------------------------------------------------------

def _study_specs():
    from starplanner.study import StudyConfig, expand

    return expand(StudyConfig("t", [{"name": "reeds-shepp"}], ["paper"], 1, [0], [1.0]))


def test_a_study_refuses_a_folder_holding_results_and_keeps_them(tmp_path):
    from starplanner.study import StudyError, run_study, to_frame

    results = tmp_path / "results.parquet"
    to_frame([{"study": "old", "run_id": "x", "seed": 0, "budget_s": 1.0, "validator_rejected": False}]).to_parquet(
        results)
    before = results.read_bytes()
    with pytest.raises(StudyError, match="--resume.*--overwrite"):
        run_study(_study_specs(), tmp_path, study="t", workers=1, progress=False)
    assert results.read_bytes() == before
    df = run_study(_study_specs(), tmp_path, study="t", workers=1, progress=False, overwrite=True)
    assert len(df) == 1 and (tmp_path / "results-previous.parquet").read_bytes() == before


def test_a_truncated_results_file_is_a_one_line_error_naming_it(tmp_path):
    from starplanner.study import StudyError, run_study, to_frame

    results = tmp_path / "results.parquet"
    to_frame([{"study": "old", "run_id": "x", "seed": 0, "budget_s": 1.0, "validator_rejected": False}]).to_parquet(
        results)
    results.write_bytes(results.read_bytes()[:100])
    with pytest.raises(StudyError, match="results.parquet: unreadable") as exc:
        run_study(_study_specs(), tmp_path, study="t", workers=1, progress=False, resume=True)
    assert "\n" not in str(exc.value) and results.stat().st_size == 100


def test_compare_without_resume_exits_2_and_keeps_the_table(tmp_path, capsys):
    import yaml

    from starplanner.cli import main
    from starplanner.study import to_frame

    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"name": "t", "planners": ["reeds-shepp"], "suites": ["paper"], "seeds": [0],
                                   "budgets": [1.0], "scenes_per_suite": 1}))
    results = tmp_path / "out" / "results.parquet"
    results.parent.mkdir()
    to_frame([{"study": "old", "run_id": "x", "seed": 0, "budget_s": 1.0, "validator_rejected": False}]).to_parquet(
        results)
    assert main(["compare", "--config", str(cfg), "--out", str(results.parent), "--no-progress"]) == 2
    assert "already holds results" in capsys.readouterr().err
    assert len(pd.read_parquet(results)) == 1


# -- the verdict does not change when a scene is scaled and translated -------------------------

_BASE = scene_from_dict(copy.deepcopy(EXAMPLE))
_BASE_RESULTS = {}


def _base(name):
    if name not in _BASE_RESULTS:
        _BASE_RESULTS[name] = get_planner(name).plan(_BASE)
    return _BASE_RESULTS[name]


def _transformed(scale: float, ox: float, oy: float) -> Scene:
    def pt(x, y):
        return x * scale + ox, y * scale + oy

    v = _BASE.vehicle
    obstacles = tuple(shapely.Polygon([pt(*c) for c in o.exterior.coords[:-1]]) for o in _BASE.obstacles)
    b = _BASE.bounds
    return Scene.build("moved", (*pt(b[0], b[1]), *pt(b[2], b[3])), obstacles,
                 Vehicle(v.length * scale, v.width * scale, v.turning_radius * scale),
                 Pose(*pt(_BASE.start.x, _BASE.start.y), _BASE.start.theta),
                 Pose(*pt(_BASE.goal.x, _BASE.goal.y), _BASE.goal.theta))


def _transformed_path(path: Path, scale: float, ox: float, oy: float) -> Path:
    from starplanner.path import Primitive

    return Path(Primitive(Pose(p.start.x * scale + ox, p.start.y * scale + oy, p.start.theta), p.length * scale,
                          p.curvature / scale, p.direction) for p in path.primitives)


def _same_verdict(scale, ox, oy):
    scene = _transformed(scale, ox, oy)
    for name in ("reeds-shepp", "star"):
        base, r = _base(name), get_planner(name).plan(scene)
        assert r.status == base.status, (name, scale, ox, r.reason, base.reason)
        if r.solved:
            # the moved scene's vertices are rounded to the offset's float spacing: lengths agree to that
            rounding = 10 * math.ulp(max(abs(ox), abs(oy)))
            assert r.path.length == pytest.approx(base.path.length * scale, rel=1e-6, abs=rounding)
            assert validate(r.path, scene)[0]
    # the validator on the moved base paths: the star path stays valid, the straight line stays colliding
    star = _base("star").path
    assert validate(_transformed_path(star, scale, ox, oy), scene)[0]
    straight = Path([line(_BASE.start, 22.0)])
    assert not validate(_transformed_path(straight, scale, ox, oy), scene)[0]


_scales = st.floats(-3, 6).map(lambda e: 10.0 ** e)
_offsets = st.floats(-0.9, 0.9)  # of the farthest a scene may lie: MAX_EXTENT_RATIO x its car's 0.6 m width


def _offset(scale: float, fraction: float) -> float:
    return fraction * MAX_EXTENT_RATIO * 0.6 * scale


@settings(max_examples=3, deadline=None)
@given(scale=_scales, fx=_offsets, fy=_offsets)
def test_scaling_and_translating_keeps_the_verdict(scale, fx, fy):
    _same_verdict(scale, _offset(scale, fx), _offset(scale, fy))


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(scale=_scales, fx=_offsets, fy=_offsets)
def test_scaling_and_translating_keeps_the_verdict_many(scale, fx, fy):
    _same_verdict(scale, _offset(scale, fx), _offset(scale, fy))


@pytest.mark.parametrize("scale,fraction", [(1e-3, 0.9), (1e6, 0.9), (1e-3, -0.9)])
def test_the_extreme_corners_keep_the_verdict(scale, fraction):
    _same_verdict(scale, _offset(scale, fraction), _offset(scale, fraction))


def test_validator_and_independent_check_agree_on_the_planned_fixtures(planned):
    _, scene, d = planned
    path = Path.from_dict(d["primitives"])
    assert validate(path, scene)[0] and not shapely_collides(path, scene)
    assert np.isfinite(evaluate(path, scene).min_clearance)


_json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**400, 10**400) | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=5),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=4), children, max_size=3),
    max_leaves=8,
)


@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_mutated_path_files_are_checked_or_refused_in_one_line(planned, tmp_path_factory, data):
    """Any value in any field of a path file: exit 0/1 with a verdict, or 2 with one line; never a traceback."""
    scene_file, _, d = planned
    e = copy.deepcopy({**d, "poses": d["poses"][::40]})
    for _ in range(data.draw(st.integers(1, 3))):
        key = data.draw(st.sampled_from(["primitives", "poses"]))
        rows = e[key]
        if not isinstance(rows, list) or not rows:
            e[key] = data.draw(_json_values)
            continue
        i = data.draw(st.integers(0, len(rows) - 1))
        if isinstance(rows[i], dict):
            rows[i][data.draw(st.sampled_from(sorted(rows[i])))] = data.draw(_json_values)
        elif isinstance(rows[i], list) and rows[i]:
            rows[i][data.draw(st.integers(0, len(rows[i]) - 1))] = data.draw(_json_values)
        else:
            rows[i] = data.draw(_json_values)
    p = tmp_path_factory.mktemp("mut") / "p.json"
    p.write_text(json.dumps(e))
    import contextlib
    import io

    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["check", str(scene_file), str(p)])
    assert code in (0, 1, 2)
    if code == 2:
        assert err.getvalue().count("\n") == 1


def test_sampling_a_long_path_finely_is_refused_not_allocated():
    path = Path([line(Pose(0, 0, 0), 1e12)])
    with pytest.raises(ValueError, match="use a larger step"):
        path.sample(0.05)
    assert len(path.sample(1e6)) == 1_000_001


@pytest.mark.slow
@pytest.mark.parametrize("suite_name,floor", [("narrow", 5), ("parking", 1), ("bugtrap", 4)])
def test_independent_check_accepts_every_validated_path_on_tight_suites(suite_name, floor):
    # 3, 1 and 2 scenes needing planning; star, star-reverse and laumond solve 6, 2 and 6 of their runs today
    # (not the 1.4 m gap; laumond not the bay), reeds-shepp none: its path is the direct one, which collides
    from starplanner.suites import suite

    scenes = suite(suite_name, 3)
    assert scenes
    solved = 0
    for scene in scenes:
        for name in ("star", "star-reverse", "reeds-shepp", "laumond"):
            r = get_planner(name).plan(scene, time_limit=10)
            _assert_honest(r, scene)
            assert not (name == "reeds-shepp" and r.solved)
            solved += r.solved
    assert solved >= floor, (suite_name, solved)
