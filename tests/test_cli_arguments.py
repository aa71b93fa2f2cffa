"""Every command-line argument is checked before any work starts: one line naming the argument, exit 2, no
traceback, nothing written. And `--param` values are converted and checked by the planner's declarations."""

import json
import math

import pytest

from starplanner.cli import build_parser, main
from starplanner.params import Param, ParameterError, build_planner, choice, flag, number, planner_parameters
from starplanner.pathfile import default_step
from starplanner.scene import Vehicle

SVG = ('<svg xmlns="http://www.w3.org/2000/svg" width="20" height="10">'
       '<rect x="5" y="2" width="4" height="4"/></svg>')


@pytest.fixture
def files(tmp_path, example_dict):
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(example_dict))
    path = tmp_path / "p.json"
    path.write_text(json.dumps({"poses": [[1, 1, 0, 1], [2, 1, 0, 1]]}))
    svg = tmp_path / "d.svg"
    svg.write_text(SVG)
    (tmp_path / "adir").mkdir()
    return tmp_path


# (arguments, text the one-line message must contain); {d} is the test's folder, outputs go to {d}/new*
BAD = [
    (["plan", "{d}/s.json", "--time-limit", "-1", "--out", "{d}/new.json"], "--time-limit"),
    (["plan", "{d}/s.json", "--time-limit", "0", "--out", "{d}/new.json"], "--time-limit"),
    (["plan", "{d}/s.json", "--time-limit", "inf", "--out", "{d}/new.json"], "--time-limit"),
    (["plan", "{d}/s.json", "--time-limit", "nan", "--out", "{d}/new.json"], "--time-limit"),
    (["plan", "{d}/s.json", "--time-limit", "soon", "--out", "{d}/new.json"], "--time-limit"),
    (["plan", "{d}/s.json", "--step", "0", "--out", "{d}/new.json"], "--step"),
    (["plan", "{d}/s.json", "--step", "-0.1", "--out", "{d}/new.json"], "--step"),
    (["plan", "{d}/s.json", "--seed", "1.5", "--out", "{d}/new.json"], "--seed"),
    (["plan", "{d}/s.json", "--seed", "-3", "--out", "{d}/new.json"], "--seed"),
    (["plan", "{d}/s.json", "--out", "{d}/new.json", "--plot", "{d}/new.xyz"], "--plot"),
    (["plan", "{d}/s.json", "--out", "{d}/new.json", "--plot", "{d}/adir"], "--plot"),
    (["plan", "{d}/s.json", "--out", "{d}/adir"], "--out"),
    (["plan", "{d}/s.json", "--out", "{d}/new.json", "--animate", "{d}/new.png"], "--animate"),
    (["plan", "{d}/s.json", "--time-limit", "1e300", "--out", "{d}/new.json"], "in (0, 1e+06]"),
    (["plan", "{d}/s.json", "--step", "33", "--out", "{d}/new.json"], "at most the scene's diagonal, 32.0156 m"),
    (["plan", "{d}/s.json", "--param", "centring=maybe", "--out", "{d}/new.json"], "centring"),
    (["plan", "{d}/s.json", "--param", "centring", "--out", "{d}/new.json"], "NAME=VALUE"),
    (["plan", "{d}/s.json", "--param", "k_path=2", "--out", "{d}/new.json"], "did you mean 'k_paths'"),
    (["plan", "{d}/s.json", "--param", "nope=1", "--out", "{d}/new.json"], "known: centring"),
    (["plan", "{d}/s.json", "--param", "k_paths=2.5", "--out", "{d}/new.json"], "k_paths"),
    (["plan", "{d}/s.json", "--param", "mitre_limit=0", "--out", "{d}/new.json"], "mitre_limit"),
    (["plan", "{d}/s.json", "--param", "search=astar", "--out", "{d}/new.json"], "search"),
    (["plan", "{d}/s.json", "--planner", "laumond", "--param", "max_depth=0", "--out", "{d}/new.json"],
     "max_depth"),
    (["plan", "{d}/s.json", "--planner", "hybrid-astar", "--param", "heading_bins=4", "--out", "{d}/new.json"],
     "heading_bins"),
    (["plan", "{d}/s.json", "--planner", "hybrid-astar", "--param", "xy_resolution=0", "--out", "{d}/new.json"],
     "xy_resolution"),
    (["plan", "{d}/s.json", "--planner", "ompl-rrtstar-rs", "--param", "resolution=0", "--out", "{d}/new.json"],
     "resolution"),
    (["plan", "{d}/s.json", "--planner", "ompl-rrtstar-rs", "--param", "margin=-5", "--out", "{d}/new.json"],
     "margin"),
    (["plan", "{d}/s.json", "--planner", "nope", "--out", "{d}/new.json"], "unknown planner"),
    (["plan", "{d}/missing.json", "--out", "{d}/new.json"], "missing.json"),
    (["show", "{d}/s.json", "--out", "{d}/new.xyz"], "--out"),
    (["show", "{d}/s.json", "--out", "{d}/adir"], "--out"),
    (["show", "{d}/s.json", "--path", "{d}/missing.json", "--out", "{d}/new.png"], "missing.json"),
    (["check", "{d}/s.json", "{d}/missing.json"], "missing.json"),
    (["animate", "{d}/s.json", "{d}/p.json", "--out", "{d}/new.png"], "--out"),
    (["animate", "{d}/s.json", "{d}/p.json", "--out", "{d}/new.gif", "--frames", "1"], "--frames"),
    (["animate", "{d}/s.json", "{d}/p.json", "--out", "{d}/new.gif", "--fps", "0"], "--fps"),
    (["import-svg", "{d}/d.svg", "--out", "{d}/adir"], "--out"),
    (["import-svg", "{d}/d.svg", "--out", "{d}/new.json", "--vehicle", "1,0.6"], "--vehicle"),
    (["import-svg", "{d}/d.svg", "--out", "{d}/new.json", "--vehicle", "1,0.6,-1"], "--vehicle"),
    (["import-svg", "{d}/d.svg", "--out", "{d}/new.json", "--start", "1,2"], "--start"),
    (["import-svg", "{d}/d.svg", "--out", "{d}/new.json", "--goal", "1,2,nan"], "--goal"),
    (["import-svg", "{d}/d.svg", "--out", "{d}/new.json", "--margin", "-1"], "--margin"),
    (["import-svg", "{d}/d.svg", "--out", "{d}/new.json", "--vehicle-svg", "{d}/d.svg", "--turning-radius", "0"],
     "--turning-radius"),
    (["planners", "--params", "nope"], "unknown planner"),
]


@pytest.mark.parametrize(("argv", "needle"), BAD, ids=[" ".join(a[:1] + a[2:4]) for a, _ in BAD])
def test_a_bad_argument_is_one_line_exit_2_and_nothing_written(files, capsys, argv, needle):
    before = sorted(p.name for p in files.rglob("*"))
    assert main([a.format(d=files) for a in argv]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert needle in lines[0]
    assert "Traceback" not in captured.err + captured.out
    assert sorted(p.name for p in files.rglob("*")) == before


def test_plan_without_an_output_prints_the_outcome_and_writes_nothing(files, capsys):
    before = sorted(p.name for p in files.rglob("*"))
    assert main(["plan", str(files / "s.json")]) == 0
    out = capsys.readouterr().out
    assert out.startswith("star: solved in ") and "length 28.488 m, 0 cusps" in out and " -> " not in out
    assert sorted(p.name for p in files.rglob("*")) == before


def test_plot_only_writes_no_path_file_and_creates_folders(files, capsys):
    png = files / "deep" / "er" / "p.png"
    assert main(["plan", str(files / "s.json"), "--plot", str(png)]) == 0
    assert png.stat().st_size > 1000
    assert sorted(p.name for p in files.rglob("*.json")) == ["p.json", "s.json"]  # the fixture's: none written
    assert "length" in capsys.readouterr().out


@pytest.mark.parametrize(("text", "value"), [("true", True), ("YES", True), ("1", True), ("False", False),
                                             ("no", False), ("0", False)])
def test_booleans_accept_the_six_spellings_in_any_case(text, value):
    assert flag("f", False, "a flag").parse(text) is value


@pytest.mark.parametrize("text", ["maybe", "2", "", "on", "t"])
def test_anything_else_is_not_a_boolean(text):
    with pytest.raises(ParameterError, match="boolean"):
        flag("f", False, "a flag").parse(text)


def test_numbers_choices_and_none_follow_the_declaration():
    opt = number("x", None, "a length", low=0.0, low_open=True, optional=True)
    assert opt.parse("none") is None and opt.parse("NULL") is None and opt.parse("2.5") == 2.5
    auto = number("m", "auto", "a margin", low=0.0, also=("auto",))
    assert auto.parse("auto") == "auto" and auto.parse("3") == 3.0 and auto.check(2) == 2.0
    assert Param("n", int, 1, "a count", low=1).parse("7") == 7
    assert choice("c", "a", ("a", "b"), "a choice").parse("b") == "b"
    with pytest.raises(ParameterError, match="one of a, b"):
        choice("c", "a", ("a", "b"), "a choice").parse("c")
    for bad in ("inf", "nan", "x", "0", "-1"):  # 0 is outside (0, inf)
        with pytest.raises(ParameterError):
            opt.parse(bad)
    with pytest.raises(ParameterError):
        number("y", 1.0, "a number").parse("none")  # None only where the declaration allows it
    with pytest.raises(ParameterError, match="an integer"):
        Param("n", int, 1, "a count").check(2.5)


def test_a_declaration_is_what_the_constructor_checks():
    assert build_planner("star", ["centring=no"]).centring is False
    assert build_planner("star", ["centring=False"]).centring is False
    assert build_planner("star-paper", []).rule == "paper" and build_planner("star-paper", []).search == "taha"
    with pytest.raises(ParameterError, match="k_paths"):
        build_planner("star", ["k_paths=0"])
    from starplanner import get_planner

    with pytest.raises(ParameterError, match="expected an integer in"):
        get_planner("star-plus", batch=0)
    with pytest.raises(ParameterError, match="has no parameter 'reverse'"):
        get_planner("star", reverse=True)  # the reverse legs are star-reverse's, beyond the paper


def test_parameters_are_declared_with_type_default_range_and_meaning():
    star = {p.name: p for p in planner_parameters("star")}
    assert star["k_paths"].kind is int and star["k_paths"].default == 8 and star["k_paths"].low == 1
    assert all(p.meaning for p in star.values())
    paper = {p.name: p for p in planner_parameters("star-paper")}
    assert paper["search"].default == "taha" and "k_paths" in paper  # a preset: the same declarations
    ompl = {p.name for p in planner_parameters("ompl-rrtstar-rs")}
    assert "planner" not in ompl and "space" not in ompl  # fixed by the registered class
    assert "motion_check" in ompl and "time_limit" not in ompl  # one time-limit channel: plan(time_limit=...)
    assert planner_parameters("reeds-shepp") == []


def test_planners_params_lists_names_types_and_defaults(capsys):
    assert main(["planners", "--params", "hybrid-astar"]) == 0
    out = capsys.readouterr().out
    assert "heading_bins" in out and "int" in out and "72" in out
    assert "an integer in [8, 3600]" in out and "heading cells per turn" in out  # allowed values and meaning


def test_plan_help_has_text_for_every_option(capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args(["plan", "--help"])
    out = capsys.readouterr().out
    for option in ("--planner", "--time-limit", "--seed", "--step", "--param", "--out", "--plot", "--animate"):
        block = out.split(option, 1)[1].split("\n  -", 1)[0]
        assert len(block.strip()) > 12, option


def test_default_step_follows_the_vehicle():
    assert default_step(Vehicle(1.0, 0.6, 1.0)) == pytest.approx(0.05)
    assert default_step(Vehicle(1e-3, 6e-4, 1e-3)) == pytest.approx(5e-5)  # a scene in millimetres
    assert default_step(Vehicle(4.0, 2.0, 0.2)) == pytest.approx(0.01)  # tight turns: R/20


def test_path_file_poses_follow_a_millimetre_scene(tmp_path, example_dict):
    # the reported bug: poses 7 mm apart on a 34 mm path; now at most R/20 apart, i.e. <= 0.05 rad of heading
    s = 1e-3
    example_dict["obstacles"] = [[[x * s, y * s] for x, y in o] for o in example_dict["obstacles"]]
    example_dict["bounds"] = [b * s for b in example_dict["bounds"]]
    example_dict["vehicle"] = {"length": 1e-3, "width": 6e-4, "turning_radius": 1e-3}
    example_dict["start"], example_dict["goal"] = [1e-3, 1e-3, 0], [23e-3, 18e-3, 0]
    scene = tmp_path / "mm.json"
    scene.write_text(json.dumps(example_dict))
    out = tmp_path / "p.json"
    assert main(["plan", str(scene), "--out", str(out)]) == 0
    d = json.loads(out.read_text())
    assert d["units"]["angle"] == "rad" and d["angle_unit"] == "rad" and d["units"]["length"] == "m"
    assert d["pose_fields"] == ["x", "y", "theta", "direction"]
    poses = d["poses"]
    gaps = [math.dist(a[:2], b[:2]) for a, b in zip(poses, poses[1:], strict=False)]
    turns = [abs((b[2] - a[2] + math.pi) % (2 * math.pi) - math.pi) for a, b in zip(poses, poses[1:], strict=False)]
    assert max(gaps) <= 1e-3 / 20 * (1 + 1e-9)
    assert max(turns) <= 1 / 20 + 1e-9
    assert len(poses) > d["length"] / (1e-3 / 20)


def test_a_coarse_step_still_samples_arcs_finely(tmp_path, example_dict):
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(example_dict))
    out = tmp_path / "p.json"
    assert main(["plan", str(scene), "--step", "5", "--out", str(out)]) == 0
    d = json.loads(out.read_text())
    poses = d["poses"]
    turns = [abs((b[2] - a[2] + math.pi) % (2 * math.pi) - math.pi) for a, b in zip(poses, poses[1:], strict=False)]
    gaps = [math.dist(a[:2], b[:2]) for a, b in zip(poses, poses[1:], strict=False)]
    assert max(turns) <= d["arc_max_turn_rad"] + 1e-9  # R = 1 m: arcs sampled every 0.05 m, not 5 m
    assert max(gaps) > 1.0  # the straight legs keep the asked step
    ends = {(round(p["x"], 9), round(p["y"], 9)) for p in d["primitives"]}
    assert ends <= {(round(p[0], 9), round(p[1], 9)) for p in poses}  # every primitive's start is a pose
