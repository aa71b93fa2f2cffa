"""Messages a user can act on: the wall named where the start is too close to it, headings that look like radians,
typo'd keys, units in `check` and a hint where a path file's headings look like degrees, `budget_ended_by`, the
animation's frame cap, `experiments.run --help`; and no traceback once the work is done (a step too fine, a path
of zero length)."""

import json
import math
import warnings

import pytest
from PIL import Image

from experiments.run import main as experiments_main
from starplanner import get_planner
from starplanner.cli import main
from starplanner.scene import SceneWarning, load_scene, radian_like, scene_from_dict


def _write(tmp_path, d, name="s.json"):
    f = tmp_path / name
    f.write_text(json.dumps(d))
    return f


def _one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


# -- the wall, not an offset polygon ------------------------------------------------------------------------------

def test_a_start_too_close_to_the_wall_is_said_to_be_near_the_wall(example_dict):
    example_dict["start"] = [0.51, 10, 90]  # 0.51 m from the wall x = 0; d = 0.583 m for the 1 x 0.6 m body
    scene = scene_from_dict(example_dict)
    for name in ("star", "star-paper", "star-reverse"):
        r = get_planner(name).plan(scene)
        assert not r.solved
        assert "0.51 m from the workspace wall" in r.reason and "d = 0.583 m" in r.reason, (name, r.reason)
        assert "offset polygon" not in r.reason
    from starplanner.plus.guides import no_pa, route

    corners, length = route(scene)
    assert math.isinf(length) and "0.51 m from the workspace wall" in no_pa(scene, corners)


def test_a_start_close_to_an_obstacle_still_names_the_offset_polygon(example_dict):
    example_dict["start"] = [4.5, 7, 90]  # 0.5 m left of obstacle 0, far from every wall
    r = get_planner("star", centring=False).plan(scene_from_dict(example_dict))
    assert not r.solved and "inside an offset polygon (closer than z to an obstacle)" in r.reason


# -- scene files ---------------------------------------------------------------------------------------------------

@pytest.mark.parametrize(("value", "looks"), [(1.5708, True), (0.7854, True), (3.1416, True), (-1.5708, True),
                                              (6.2832, True), (90, False), (0.0, False), (1.0, False), (3.14, False),
                                              (0.5, False), (45.5, False), (0.0004, False)])
def test_which_headings_look_like_radians(value, looks):
    assert radian_like(value) is looks


def test_a_heading_that_looks_like_radians_warns_once_and_is_read_as_degrees(tmp_path, example_dict, capsys):
    example_dict["goal"] = [23, 18, 1.5708]
    f = _write(tmp_path, example_dict)
    with pytest.warns(SceneWarning, match="goal heading 1.5708.*headings in scene files are degrees"):
        s = load_scene(f)
    assert s.goal.theta == pytest.approx(math.radians(1.5708))  # read as degrees: a warning, not an error
    assert main(["plan", str(f), "--planner", "reeds-shepp", "--out", str(tmp_path / "p.json")]) in (0, 1)
    err = capsys.readouterr().err
    assert err.count("warning:") == 1 and "looks like radians" in _one_line(err)
    example_dict["goal"] = [23, 18, 90]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load_scene(_write(tmp_path, example_dict, "ok.json"))  # degrees: no warning


def test_a_typo_d_key_is_named_with_the_key_it_is_like(tmp_path, example_dict, capsys):
    example_dict["start_pose"] = example_dict.pop("start")
    f = _write(tmp_path, example_dict)
    assert main(["plan", str(f), "--out", str(tmp_path / "p.json")]) == 2
    line = _one_line(capsys.readouterr().err)
    assert "unknown key(s) start_pose (did you mean 'start'?)" in line and "missing key(s) start" in line
    example_dict["start"] = example_dict.pop("start_pose")
    example_dict["vehicle"]["turning_radus"] = example_dict["vehicle"].pop("turning_radius")
    assert main(["plan", str(_write(tmp_path, example_dict)), "--out", str(tmp_path / "p.json")]) == 2
    assert "did you mean 'turning_radius'?" in capsys.readouterr().err


# -- check: units, and headings in degrees -------------------------------------------------------------------------

@pytest.fixture
def planned(tmp_path, example_dict):
    scene = _write(tmp_path, example_dict)
    out = tmp_path / "p.json"
    assert main(["plan", str(scene), "--out", str(out)]) == 0
    return scene, out


def test_check_prints_metrics_with_units(planned, capsys):
    scene, out = planned
    capsys.readouterr()
    assert main(["check", str(scene), str(out)]) == 0
    lines = {ln.split()[0]: ln for ln in capsys.readouterr().out.splitlines() if ln.strip()}
    assert lines["length"].endswith(" m") and lines["max_curvature"].endswith(" 1/m")
    assert lines["min_clearance"].endswith(" m") and lines["aol"].endswith(" rad/m")
    assert " rad (" in lines["goal_heading_error"] and lines["goal_heading_error"].endswith(" deg)")
    assert " s (from the path file)" in lines["planning_time_s"]
    assert "hint:" not in " ".join(lines.values())


@pytest.mark.parametrize("which", ["both", "poses", "primitives"])
def test_headings_in_degrees_fail_check_with_a_hint_at_units(planned, capsys, which):
    scene, out = planned
    d = json.loads(out.read_text())
    if which in ("both", "poses"):
        for row in d["poses"]:
            row[2] = math.degrees(row[2])
    if which in ("both", "primitives"):
        for p in d["primitives"]:
            p["theta"] = math.degrees(p["theta"])
    out.write_text(json.dumps(d))
    capsys.readouterr()
    assert main(["check", str(scene), str(out)]) == 1
    said = capsys.readouterr().out
    assert "hint: headings look like degrees" in said and "declares 'rad'" in said and said.endswith("INVALID\n")


def test_poses_only_in_degrees_with_no_unit_get_the_hint(planned, capsys):
    scene, out = planned
    d = json.loads(out.read_text())
    rows = [[x, y, math.degrees(t), s] for x, y, t, s in d["poses"]]
    keep = ("status", "length", "cusps", "step", "pose_fields")  # what check needs; no unit declared, no primitives
    out.write_text(json.dumps({**{k: d[k] for k in keep}, "poses": rows}))
    capsys.readouterr()
    assert main(["check", str(scene), str(out)]) == 1
    said = capsys.readouterr().out
    assert "hint: headings look like degrees" in said and "declares no angle unit" in said


def test_a_colliding_path_in_radians_gets_no_units_hint(tmp_path, example_dict, capsys):
    scene = _write(tmp_path, example_dict)
    path = _write(tmp_path, {"status": "solved", "length": 10.0, "cusps": 0, "step": 10.0,
                             "pose_fields": ["x", "y", "theta", "direction"], "poses": [[1, 7, 0, 1], [11, 7, 0, 1]]},
                  "p.json")
    assert main(["check", str(scene), str(path)]) == 1
    assert "hint:" not in capsys.readouterr().out


# -- plan: budget_ended_by, --step ----------------------------------------------------------------------------------

def test_plan_prints_and_records_budget_ended_by(planned, tmp_path, capsys):
    scene, out = planned
    assert json.loads(out.read_text())["budget_ended_by"] is None  # the key is always there
    capsys.readouterr()
    # RRT* keeps improving until its budget ends: here its 300 iterations, long before the 60 s limit
    assert main(["plan", str(scene), "--planner", "ompl-rrtstar-rs", "--param", "iterations=300", "--seed", "1",
                 "--time-limit", "60", "--out", str(out)]) == 0
    assert "(budget ended by iterations)" in capsys.readouterr().out
    assert json.loads(out.read_text())["budget_ended_by"] == "iterations"


def test_a_step_too_fine_for_any_path_is_refused_before_planning(tmp_path, example_dict, capsys):
    scene = _write(tmp_path, example_dict)
    assert main(["plan", str(scene), "--step", "1e-6", "--out", str(tmp_path / "o.json")]) == 2
    captured = capsys.readouterr()
    line = _one_line(captured.err)
    assert "--step 1e-06" in line and "2.78e+07 poses" in line and captured.out == ""
    assert not (tmp_path / "o.json").exists()


def test_a_step_too_fine_for_this_path_is_raised_and_the_file_still_written(tmp_path, example_dict, capsys,
                                                                           monkeypatch):
    import starplanner.pathfile as pathfile

    s = scene_from_dict(example_dict)
    straight = s.start.distance(s.goal) / 0.05 + 2
    need = pathfile.pose_count(get_planner("star").plan(s).path, 0.05)
    assert need > straight + 10
    cap = int((straight + need) / 2)  # the straight line fits (no refusal up front), the path does not
    monkeypatch.setattr(pathfile, "MAX_POSES", cap)
    scene = _write(tmp_path, example_dict)
    out = tmp_path / "o.json"
    assert main(["plan", str(scene), "--step", "0.05", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "written every" in _one_line(captured.err) and "solved" in captured.out
    d = json.loads(out.read_text())
    assert len(d["poses"]) <= cap and d["step"] > 0.05
    assert main(["check", str(scene), str(out)]) == 0  # the coarser poses still lie on the exact path


def test_capped_step_is_the_smallest_that_fits(example_scene):
    from starplanner.pathfile import capped_step, pose_count

    path = get_planner("star").plan(example_scene).path
    step = capped_step(path, 1e-4, 5000)
    assert pose_count(path, step) <= 5000 < pose_count(path, step * (1 - 1e-6))
    assert capped_step(path, 0.5, 5000) == 0.5
    assert capped_step(path, 1e-4, 10) is None  # the arcs alone need more: primitives only


# -- animations -----------------------------------------------------------------------------------------------------

def test_fps_1000_writes_no_more_than_the_documented_cap(planned, tmp_path, capsys):
    from starplanner import animate, cli

    assert cli.MAX_HOLD == animate.MAX_HOLD
    scene, out = planned
    gif = tmp_path / "fast.gif"
    assert main(["animate", str(scene), str(out), "--out", str(gif), "--fps", "1000", "--frames", "200"]) == 0
    captured = capsys.readouterr()
    n = int(captured.out.split("(")[1].split()[0])
    assert n <= animate.MAX_FRAMES + animate.MAX_HOLD
    assert "a GIF plays at most 50 frames per second" in _one_line(captured.err)
    with Image.open(gif) as im:
        assert im.n_frames <= animate.MAX_FRAMES + animate.MAX_HOLD
        durations = []
        for i in range(im.n_frames):
            im.seek(i)
            durations.append(im.info.get("duration") or 0)
    assert min(durations[1:]) >= 20 and sum(durations) >= 1000 + 199 * 20  # 50 fps, and the one-second hold


def test_a_zero_length_path_animates_as_a_still(tmp_path, example_dict, capsys):
    example_dict["goal"] = example_dict["start"]
    scene = _write(tmp_path, example_dict)
    out, gif = tmp_path / "p.json", tmp_path / "still.gif"
    assert main(["plan", str(scene), "--planner", "reeds-shepp", "--out", str(out), "--animate", str(gif)]) == 0
    said = capsys.readouterr()
    assert "a still" in said.out and "Traceback" not in said.err
    assert json.loads(out.read_text())["length"] == 0.0
    with Image.open(gif) as im:
        assert im.size[0] > 100
    assert main(["animate", str(scene), str(out), "--out", str(tmp_path / "again.gif")]) == 0
    assert "a still" in capsys.readouterr().out


# -- experiments.run --help -----------------------------------------------------------------------------------------

def test_experiments_help_lists_every_studys_options_and_what_all_runs(capsys):
    assert experiments_main(["--help"]) == 0
    out = capsys.readouterr().out
    for needle in ("compare [--quick] [any option of `starplanner compare`", "plus [--random N]", "best-known",
                   "suites [--csv]",
                   "--export DIR", "the six paper figures: fig3, fig4, figA2, fig9, fig10, fig11",
                   "--help` describes them"):
        assert needle in out, needle
    assert experiments_main(["list"]) == 0
    assert "the six paper figures" in capsys.readouterr().out
