"""`check` reads the whole path file: the poses walk the primitives in order, at most `step` apart along the
curve (and within the arc bound), from the start to the end; the metadata agrees with the geometry; units and
fields are what `plan` writes. Edited files are never accepted."""

import copy
import json
import math
import random
import re

import numpy as np
import pytest
from conftest import EXAMPLE, empty_scene
from hypothesis import given, settings
from hypothesis import strategies as st

from starplanner import get_planner
from starplanner.cli import main
from starplanner.path import Path, arc
from starplanner.pathcheck import check_path_file
from starplanner.pathfile import PathFileError, read_path_file, result_to_dict
from starplanner.scene import Pose, Scene, Vehicle, scene_from_dict


def _plan(scene, name, step):
    r = get_planner(name).plan(scene)
    assert r.solved
    return result_to_dict(r, scene, step)


@pytest.fixture(scope="module")
def cases():
    """(scene, written file) for the example planned by star at the default step and at a coarse one (arcs then
    spaced by the arc bound), and a Reeds-Shepp path with two cusps (poses twice at each, once per direction)."""
    example = scene_from_dict(copy.deepcopy(EXAMPLE))
    cusps = empty_scene(start=(5, 5, 0), goal=(5, 6.5, 0))
    return {"fine": (example, _plan(example, "star", 0.05)), "coarse": (example, _plan(example, "star", 5.0)),
            "cusps": (cusps, _plan(cusps, "reeds-shepp", 0.05))}


def verdict(tmp_path, scene, d) -> str:
    """VALID, INVALID or ERROR (a bad file, exit 2) for the file `d` checked against `scene`."""
    p = tmp_path / "p.json"
    p.write_text(json.dumps(d))
    try:
        m = check_path_file(read_path_file(p), scene)
    except PathFileError:
        return "ERROR"
    return "VALID" if m.valid else "INVALID"


def problems(tmp_path, scene, d) -> str:
    p = tmp_path / "p.json"
    p.write_text(json.dumps(d))
    return " | ".join(check_path_file(read_path_file(p), scene).problems)


def poses_only(d):
    return {**d, "primitives": []}


@pytest.mark.parametrize("case", ["fine", "coarse", "cusps"])
@pytest.mark.parametrize("alone", [False, True])
def test_the_written_file_is_valid(cases, tmp_path, case, alone):
    scene, d = cases[case]
    assert verdict(tmp_path, scene, poses_only(d) if alone else d) == "VALID"


@pytest.mark.parametrize("alone", [False, True])
@pytest.mark.parametrize("edit", ["reversed", "shuffled", "ends only", "every other", "last dropped"])
def test_poses_out_of_order_or_too_far_apart_are_invalid(cases, tmp_path, edit, alone):
    for case in ("fine", "coarse", "cusps"):
        scene, d = cases[case]
        e = copy.deepcopy(d)
        n = len(e["poses"])
        if edit == "reversed":
            e["poses"][3:n - 3] = e["poses"][3:n - 3][::-1]
        elif edit == "shuffled":
            mid = e["poses"][1:-1]
            random.Random(3).shuffle(mid)
            e["poses"][1:-1] = mid
        elif edit == "ends only":
            e["poses"] = [e["poses"][0], e["poses"][-1]]
        elif edit == "every other":
            e["poses"] = e["poses"][:-1:2] + [e["poses"][-1]]
        else:
            e["poses"] = e["poses"][:-1]
        assert verdict(tmp_path, scene, poses_only(e) if alone else e) == "INVALID", (case, edit)


def test_the_messages_say_what_is_wrong(cases, tmp_path):
    scene, d = cases["fine"]
    e = copy.deepcopy(d)
    e["poses"][10:30] = e["poses"][10:30][::-1]
    assert "out of order along the path (first: pose 11" in problems(tmp_path, scene, e)
    e = copy.deepcopy(d)
    e["poses"] = [e["poses"][0], e["poses"][-1]]
    assert "farther along the path than the file's spacing allows (first: pose 1, 28.48" in problems(tmp_path, scene, e)
    e = copy.deepcopy(d)
    e["poses"] = e["poses"][: len(e["poses"]) // 2]
    text = problems(tmp_path, scene, e)
    assert "the poses stop" in text and "before the path's end" in text and "is not the path's end" in text


def test_the_arc_bound_is_the_files_own(cases, tmp_path):
    """With a coarse step the arcs are sampled by `arc_max_turn_rad`: every other pose dropped breaks it on the
    arcs; a file that gives no arc bound is held to its step alone."""
    scene, d = cases["coarse"]
    e = copy.deepcopy(d)
    arcs = {round(p["x"], 9) for p in d["primitives"] if p["curvature"] != 0}
    assert arcs
    e["poses"] = e["poses"][:-1:2] + [e["poses"][-1]]
    assert "more than 0.05 m" in problems(tmp_path, scene, e)
    del e["arc_max_turn_rad"]
    text = problems(tmp_path, scene, e)
    assert "more than 0.05 m" not in text
    e["step"] = 20.0
    assert verdict(tmp_path, scene, e) == "VALID"


@pytest.mark.parametrize("key,value,what", [
    ("status", "failed", "the file says it did not solve (status 'failed')"),
    ("status", "timeout", "the file says it did not solve"),
    ("length", "+0.05", "length: the file says"), ("length", "-0.05", "length: the file says"),
    ("length", None, "length: the file says None"), ("cusps", "+1", "cusps: the file says"),
    ("cusps", None, "cusps: the file says None"), ("step", "/3", "spacing allows"),
    ("arc_max_turn_rad", "/3", "spacing allows"),
])
def test_metadata_that_disagrees_with_the_geometry_is_invalid(cases, tmp_path, key, value, what):
    scene, d = cases["coarse"] if key == "arc_max_turn_rad" else cases["fine"]
    e = copy.deepcopy(d)
    if isinstance(value, str) and value[0] in "+-/":
        e[key] = e[key] / 3 if value[0] == "/" else e[key] + type(e[key])(float(value))
    else:
        e[key] = value
    assert what in problems(tmp_path, scene, e)
    assert main(["check", str(_scene_file(tmp_path, scene)), str(tmp_path / "p.json")]) == 1


def test_the_length_is_compared_within_a_fraction_of_the_vehicle(cases, tmp_path):
    scene, d = cases["fine"]
    assert verdict(tmp_path, scene, {**d, "length": d["length"] + 1e-6}) == "VALID"
    assert verdict(tmp_path, scene, {**d, "length": d["length"] + 0.011}) == "INVALID"  # 1 cm for a 0.6 m car


def _scene_file(tmp_path, scene):
    p = tmp_path / "scene.json"
    p.write_text(json.dumps(scene.to_dict()))
    return p


@pytest.mark.parametrize("key,value,match", [
    ("status", "done", "status: unknown status 'done'"), ("status", None, "unknown status None"),
    ("step", 0, "step: must be > 0"), ("step", -1.0, "step: must be > 0"),
    ("step", 1e300, "step: must be > 0 and at most 1e+15 m"),
    ("step", "fine", "step: expected a number"), ("arc_max_turn_rad", 0, "arc_max_turn_rad: must be > 0"),
    ("angle_unit", "deg", "angle_unit: 'deg' is refused: path files hold angles in radians"),
    ("angle_unit", "grad", "angle_unit: expected 'rad'"),
    ("units", {"length": "m", "angle": "deg"}, "units.angle: 'deg' is refused"),
    ("units", {"length": "mm"}, "units.length: expected 'm'"),
    ("pose_fields", ["x", "y", "heading", "direction"], "pose_fields: must be [x, y, theta]"),
    ("pose_fields", ["x", "y", "theta"], "pose_fields: 3 fields, but the poses have 4 values"),
    ("poses", None, "poses: expected a list, got null"), ("primitives", None, "primitives: expected a list, got null"),
    ("cusps", 1.5, "cusps: expected an integer"), ("cusps", -1, "cusps: expected an integer"),
    ("planning_time_s", -5, "planning_time_s: must be in [0, 1e+07] s, got -5"),
    ("length", -1.0, "length: must be in [0, 1e+15] m"), ("arc_max_turn_rad", 4.0, "at most 3.14159 rad"),
    ("length", "28", "length: expected a number"), ("poses_count", 3, "unknown key(s) poses_count"),
])
def test_bad_metadata_is_a_one_line_error(cases, tmp_path, capsys, key, value, match):
    scene, d = cases["fine"]
    e = {**d, key: value}
    p = tmp_path / "p.json"
    p.write_text(json.dumps(e))
    with pytest.raises(PathFileError, match=re.escape(match)):
        read_path_file(p)
    assert main(["check", str(_scene_file(tmp_path, scene)), str(p)]) == 2
    assert capsys.readouterr().err.count("\n") == 1


@pytest.mark.parametrize("key", ["status", "length", "cusps", "step", "pose_fields"])
def test_check_needs_the_metadata_plan_writes(cases, tmp_path, key):
    scene, d = cases["fine"]
    e = {k: v for k, v in d.items() if k != key}
    p = tmp_path / "p.json"
    p.write_text(json.dumps(e))
    read_path_file(p)  # show and animate need only the geometry
    with pytest.raises(PathFileError, match=f"missing key\\(s\\) {key}"):
        check_path_file(read_path_file(p), scene)


def test_a_file_with_primitives_and_no_poses_is_invalid(cases, tmp_path):
    scene, d = cases["fine"]
    assert "the file has no poses" in problems(tmp_path, scene, {**d, "poses": []})


# -- 0 wrong accepts: every edit below changes what the file says beyond the tolerances ------------------------

def _moving_pose(d, i):
    """A pose index in 1..n-2 that is not at a cusp (its neighbours are elsewhere)."""
    poses = d["poses"]
    i = 1 + i % (len(poses) - 2)
    while poses[i - 1][:2] == poses[i][:2] or poses[i + 1][:2] == poses[i][:2]:
        i = 1 + (i + 1) % (len(poses) - 2)
    return i


def edit(d, kind: str, i: int, j: int):
    e = copy.deepcopy(d)
    poses, prims = e["poses"], e["primitives"]
    if kind == "lateral":  # off the curve by 2 cm: on an arc, radially
        k = _moving_pose(d, i)
        side = 1 if j % 2 else -1
        poses[k][0] -= side * 0.02 * math.sin(poses[k][2])
        poses[k][1] += side * 0.02 * math.cos(poses[k][2])
    elif kind == "heading":
        poses[_moving_pose(d, i)][2] += math.radians(1.0) * (1 if j % 2 else -1)
    elif kind == "direction":
        k = _moving_pose(d, i)
        poses[k][3] = -poses[k][3]
    elif kind == "swap":  # two poses at least two steps apart along the path
        a = _moving_pose(d, i)
        b = min(len(poses) - 2, a + 2 + j % 40)
        if b - a < 2:  # near the end: the other pose lies behind (swapping a pose with itself is no edit)
            a, b = max(1, a - 2 - j % 40), a
        poses[a], poses[b] = poses[b], poses[a]
    elif kind == "drop two":
        k = _moving_pose(d, i)
        del poses[k:k + 2]
    elif kind == "duplicate ahead":  # a pose repeated further along: out of order after it
        k = _moving_pose(d, i)
        poses.insert(k, poses[min(len(poses) - 1, k + 3 + j % 20)])
    elif kind in ("x", "y", "theta", "length"):
        p = prims[i % len(prims)]
        p[kind] += (0.05 if kind != "theta" else 0.05) * (1 if j % 2 else -1)
    elif kind == "curvature":
        long = [p for p in prims if p["length"] >= 0.1]
        p = long[i % len(long)]
        p["curvature"] += 0.2 * (1 if j % 2 else -1)
    elif kind == "primitive direction":
        prims[i % len(prims)]["direction"] *= -1
    elif kind == "primitive dropped":
        del prims[i % len(prims)]
    elif kind == "status":
        e["status"] = ["failed", "timeout"][j % 2]
    elif kind == "length meta":
        e["length"] += (0.02 + 0.01 * (j % 5)) * (1 if j % 2 else -1)
    elif kind == "cusps meta":
        e["cusps"] = max(0, e["cusps"] + (1 if j % 2 or e["cusps"] == 0 else -1))
    elif kind == "step meta":
        e["step"] /= 2.5
    return e


EDITS = ["lateral", "heading", "direction", "swap", "drop two", "duplicate ahead", "x", "y", "theta", "length",
         "curvature", "primitive direction", "primitive dropped", "status", "length meta", "cusps meta", "step meta"]


@settings(max_examples=300, deadline=None)
@given(case=st.sampled_from(["fine", "coarse", "cusps"]), kind=st.sampled_from(EDITS),
       alone=st.booleans(), i=st.integers(0, 10_000), j=st.integers(0, 10_000))
def test_no_edited_file_is_accepted(cases, tmp_path_factory, case, kind, alone, i, j):
    scene, d = cases[case]
    if alone and kind in ("x", "y", "theta", "length", "curvature", "primitive direction", "primitive dropped"):
        return  # a poses-only file has no primitives to edit
    if case == "coarse" and kind == "step meta":
        return  # its arcs are spaced by the arc bound, its lines by a step its few lines may not fill
    e = edit(d, kind, i, j)
    assert verdict(tmp_path_factory.mktemp("e"), scene, poses_only(e) if alone else e) != "VALID", (kind, i, j)


def test_harmless_edits_are_accepted(cases, tmp_path):
    scene, d = cases["fine"]
    for e in ({**d, "reason": "a note"}, {**d, "planning_time_s": 99.0}, {**d, "planner": "elsewhere"},
              {**d, "step": d["step"] * 2}, {k: v for k, v in d.items() if k not in ("units", "angle_unit")}):
        assert verdict(tmp_path, scene, e) == "VALID"


# -- the slightest arcs, as the file's primitives -------------------------------------------------------------

def test_a_file_whose_poses_follow_the_tangent_line_of_a_slight_arc_is_invalid(tmp_path):
    v = Vehicle(1.0, 0.6, 1.0)
    prim = arc(Pose(0.0, 0.0, 0.0), 1e7, 1e-12)
    e = prim.end
    scene = Scene.build("long", (-10.0, -100.0, 1e7 + 10.0, 100.0), (), v, Pose(0.0, 0.0, 0.0), Pose(e.x, e.y, e.theta))
    path = Path([prim])
    d = {"status": "solved", "length": 1e7, "cusps": 0, "step": 1e5, "pose_fields": ["x", "y", "theta", "direction"],
         "poses": path.sample(1e5).tolist(), "primitives": path.to_dict()}
    assert verdict(tmp_path, scene, d) == "VALID"
    t = np.linspace(0, 1e7, 101)
    d["poses"] = [[float(x), 0.0, 0.0, 1] for x in t]  # where the arc rounded to a line would be
    assert "are not on the primitives' curve" in problems(tmp_path, scene, d)
