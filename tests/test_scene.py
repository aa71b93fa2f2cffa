import json
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from starplanner.cli import main
from starplanner.scene import Pose, SceneError, Vehicle, load_scene, save_scene, scene_from_dict, wrap_angle


def test_issue_example_loads_with_degrees_converted(example_dict):
    s = scene_from_dict(example_dict)
    assert s.name == "example" and s.bounds == (0, 0, 25, 20)
    assert len(s.obstacles) == 2 and s.obstacles[0].area == pytest.approx(16.0)
    assert s.start == Pose(1.0, 1.0, 0.0)
    assert s.vehicle.turning_radius == 1.0


def test_headings_are_degrees_in_files(example_dict):
    example_dict["goal"] = [23, 18, 90]
    assert scene_from_dict(example_dict).goal.theta == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("suffix", [".json", ".yaml"])
def test_round_trip_gives_equal_scene(tmp_path, example_dict, suffix):
    example_dict["start"] = [1, 1, 37.3]
    example_dict["goal"] = [23, 18, -179.99]
    s = scene_from_dict(example_dict)
    f = tmp_path / f"s{suffix}"
    save_scene(s, f)
    assert load_scene(f) == s
    save_scene(load_scene(f), tmp_path / f"t{suffix}")
    assert (tmp_path / f"t{suffix}").read_text() == f.read_text()


def test_clockwise_polygons_are_made_counter_clockwise_keeping_the_first_vertex(example_dict):
    a = scene_from_dict(example_dict)
    example_dict["obstacles"] = [list(reversed(p)) for p in example_dict["obstacles"]]
    b = scene_from_dict(example_dict)
    for pa, pb, raw in zip(a.obstacles, b.obstacles, example_dict["obstacles"], strict=True):
        assert pb.exterior.is_ccw and pa.exterior.is_ccw
        assert pa.equals(pb) and pa.area == pytest.approx(pb.area)
        assert list(pb.exterior.coords[0]) == raw[0]


BAD = [
    (lambda d: d["obstacles"].append([[1, 10], [2, 10]]), "obstacles[2]: a polygon needs at least 3 vertices"),
    (lambda d: d["obstacles"].append([[1, 10], [2, 10], [3, 10]]), "obstacles[2]: polygon has zero area"),
    (lambda d: d["obstacles"].append([[10, 10], [12, 12], [12, 10], [10, 12]]),
     "obstacles[2]: self-intersecting polygon"),
    (lambda d: d["obstacles"][0][1].__setitem__(0, float("nan")), "obstacles[0][1][0]: non-finite"),
    (lambda d: d.pop("goal"), "missing key(s) goal"),
    (lambda d: d.__setitem__("colour", "red"), "unknown key(s) colour"),
    (lambda d: d["vehicle"].__setitem__("turning_radius", 0), "vehicle.turning_radius must be > 0"),
    (lambda d: d["vehicle"].__setitem__("width", -1), "vehicle.width must be > 0"),
    (lambda d: d["vehicle"].__setitem__("wheels", 4), "vehicle: unknown key(s) wheels"),
    (lambda d: d.__setitem__("start", [-3, 1, 0]), "start: (-3, 1) is outside the bounds"),
    (lambda d: d.__setitem__("start", [7, 7, 0]), "start: footprint collides with obstacle 0"),
    (lambda d: d.__setitem__("goal", [16, 4, 0]), "goal: footprint collides with obstacle 1"),
    (lambda d: d.__setitem__("goal", [24.9, 18, 0]), "goal: footprint leaves the bounds"),
    (lambda d: d.__setitem__("start", [1, 1]), "start: expected 3 numbers"),
    (lambda d: d.__setitem__("bounds", [0, 0, -1, 5]), "bounds: need xmin < xmax"),
    (lambda d: d.__setitem__("obstacles", "none"), "obstacles: expected a list"),
    (lambda d: d.__setitem__("start", [1, "a", 0]), "start[1]: expected a number"),
]


@pytest.mark.parametrize("mutate,message", BAD, ids=[m for _, m in BAD])
def test_bad_input_names_the_problem_and_the_cli_exits_2(tmp_path, capsys, example_dict, mutate, message):
    mutate(example_dict)
    with pytest.raises(SceneError) as err:
        scene_from_dict(example_dict)
    assert message in str(err.value)
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(example_dict))
    assert main(["show", str(f), "--out", str(tmp_path / "x.png")]) == 2
    captured = capsys.readouterr()
    assert message in captured.err and "Traceback" not in captured.err


def test_unreadable_and_malformed_files_exit_2(tmp_path, capsys):
    assert main(["show", str(tmp_path / "missing.json"), "--out", "x.png"]) == 2
    (tmp_path / "m.json").write_text("{not json")
    assert main(["show", str(tmp_path / "m.json"), "--out", "x.png"]) == 2
    assert "not valid JSON" in capsys.readouterr().err


def test_vehicle_circumradius_is_eq_1():
    assert Vehicle(3.0, 4.0, 1.0).circumradius == pytest.approx(2.5)


def test_wrap_angle_is_half_open():
    assert wrap_angle(math.pi) == pytest.approx(-math.pi)
    assert -math.pi <= wrap_angle(7.0) < math.pi


@given(st.floats(-180.0, 180.0, allow_nan=False, exclude_max=True), st.floats(-9.0, 9.0, allow_nan=False))
def test_a_heading_from_a_file_and_a_file_form_heading_round_trip_to_the_bit(deg, rad):
    from starplanner.scene import scene_from_dict

    d = {"name": "h", "bounds": [0, 0, 20, 20], "obstacles": [], "vehicle": {"length": 1.0, "width": 0.6,
                                                                          "turning_radius": 1.0},
         "start": [5, 5, deg], "goal": [15, 15, 0]}
    a = scene_from_dict(d)
    assert scene_from_dict(a.to_dict()) == a  # a file's heading in [-180, 180) is always written back exactly
    r = a.replace(start=Pose(5, 5, rad))
    b = r.file_form()  # any heading in radians (or a file's beyond 180): its file form is stable, a few ulps away
    assert scene_from_dict(b.to_dict()) == b
    assert abs(b.start.theta - r.start.theta) <= 4 * math.ulp(math.pi)
