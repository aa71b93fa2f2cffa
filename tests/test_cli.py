import json

from starplanner.cli import main


def test_planners_lists_reeds_shepp(capsys):
    assert main(["planners"]) == 0
    assert "reeds-shepp" in capsys.readouterr().out


def test_plan_writes_the_documented_file_and_check_accepts_it(tmp_path, example_dict, capsys):
    example_dict["obstacles"] = []
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(example_dict))
    out = tmp_path / "p.json"
    png = tmp_path / "p.png"
    assert main(["plan", str(scene), "--planner", "reeds-shepp", "--out", str(out), "--plot", str(png)]) == 0
    d = json.loads(out.read_text())
    for key in ("status", "reason", "planner", "scene", "planning_time_s", "length", "cusps", "poses"):
        assert key in d
    assert d["status"] == "solved" and d["planner"] == "reeds-shepp" and d["scene"] == "example"
    assert d["poses"][0][:3] == [1.0, 1.0, 0.0] and d["poses"][0][3] in (1, -1)
    assert png.stat().st_size > 1000
    assert main(["check", str(scene), str(out)]) == 0
    assert "VALID" in capsys.readouterr().out
    # a file with only poses (no exact primitives) is checked too
    d.pop("primitives")
    (tmp_path / "q.json").write_text(json.dumps(d))
    main(["check", str(scene), str(tmp_path / "q.json")])


def test_failed_plan_still_writes_the_file_and_exits_1(tmp_path, example_dict):
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(example_dict))
    out = tmp_path / "p.json"
    assert main(["plan", str(scene), "--planner", "reeds-shepp", "--out", str(out)]) == 1
    d = json.loads(out.read_text())
    assert d["status"] == "failed" and "collides" in d["reason"] and d["poses"] == []


def test_check_rejects_a_colliding_path_with_exit_1(tmp_path, example_dict, capsys):
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(example_dict))
    path = tmp_path / "p.json"
    meta = {"status": "solved", "length": 10.0, "cusps": 0, "step": 10.0,
            "pose_fields": ["x", "y", "theta", "direction"]}
    path.write_text(json.dumps({**meta, "poses": [[1, 7, 0, 1], [11, 7, 0, 1]]}))
    assert main(["check", str(scene), str(path)]) == 1
    assert "collides with obstacle 0" in capsys.readouterr().out
    path.write_text(json.dumps({"poses": [[1, 7, 0, 1], [11, 7, 0, 1]]}))  # check reads what plan writes
    assert main(["check", str(scene), str(path)]) == 2
    assert "missing key(s) status, length, cusps, step, pose_fields" in capsys.readouterr().err


def test_unknown_planner_exits_2(tmp_path, example_dict, capsys):
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(example_dict))
    assert main(["plan", str(scene), "--planner", "nope", "--out", str(tmp_path / "p.json")]) == 2
    assert "unknown planner" in capsys.readouterr().err
