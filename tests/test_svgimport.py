"""`import-svg` in the drawing's frame: bounds from the viewBox (or width and height), y mirrored so the scene
looks like the drawing, unfilled shapes left out, default poses where the star planners can start; Bench-MR's
maps exactly as before."""

import glob
from pathlib import Path

import pytest

from starplanner import get_planner
from starplanner.cli import main
from starplanner.scene import SceneError, Vehicle, load_scene
from starplanner.star.offset import offset_environment
from starplanner.star.orientation import d_min_at
from starplanner.suites.benchmr import SVG
from starplanner.svgimport import scene_from_svg, svg_frame, vehicle_from_svg

ROOT = Path(__file__).resolve().parents[1]
NS = 'xmlns="http://www.w3.org/2000/svg"'
# a 30 x 20 drawing: a stroked frame (unfilled), a box near the top, a triangle near the bottom
DRAWING = (f'<svg {NS} width="300" height="200" viewBox="0 0 30 20">'
           '<rect x="0.5" y="0.5" width="29" height="19" fill="none" stroke="black"/>'
           '<rect x="5" y="2" width="4" height="6"/>'
           '<path d="M 15 12 L 20 12 L 20 18 Z" style="fill:#c7c7c7"/></svg>')


def _svg(tmp_path, text, name="d.svg"):
    f = tmp_path / name
    f.write_text(text)
    return f


def test_bounds_are_the_drawings_frame_and_y_is_mirrored_inside_it(tmp_path):
    f = _svg(tmp_path, DRAWING)
    s = scene_from_svg(f, Vehicle(1.0, 0.6, 1.0))
    assert s.bounds == (0.0, 0.0, 30.0, 20.0)  # the viewBox, not the obstacles' box (5..20 x 2..18)
    box, tri = s.obstacles
    assert box.bounds == pytest.approx((5, 12, 9, 18))  # drawn near the top (svg y 2..8): near the top here too
    assert tri.bounds == pytest.approx((15, 2, 20, 8))
    assert "1 unfilled shape(s) (rect; fill none) left out" in s.note
    grown = scene_from_svg(f, Vehicle(1.0, 0.6, 1.0), margin=2.0)
    assert grown.bounds == (-2.0, -2.0, 32.0, 22.0)  # --margin grows the frame
    assert grown.obstacles[0].bounds == pytest.approx((5, 12, 9, 18))


def test_a_frame_from_width_and_height_and_none_without_either(tmp_path):
    sized = _svg(tmp_path, f'<svg {NS} width="40" height="10"><rect x="5" y="1" width="4" height="2"/></svg>')
    assert svg_frame(sized) == (0.0, 0.0, 40.0, 10.0)
    s = scene_from_svg(sized, Vehicle(1.0, 0.6, 1.0))
    assert s.bounds == (0.0, 0.0, 40.0, 10.0) and s.obstacles[0].bounds == pytest.approx((5, 7, 9, 9))
    bare = _svg(tmp_path, f'<svg {NS}><rect x="5" y="1" width="4" height="2"/></svg>', "bare.svg")
    assert svg_frame(bare) is None
    s = scene_from_svg(bare, Vehicle(0.5, 0.3, 0.5), margin=3.0)
    assert s.bounds == pytest.approx((2, -6, 12, 2)) and "no viewBox or size" in s.note


def test_only_unfilled_shapes_is_a_clear_message(tmp_path, capsys):
    f = _svg(tmp_path, f'<svg {NS} viewBox="0 0 10 10"><rect x="1" y="1" width="3" height="3" fill="none" '
                       'stroke="red"/><g fill="none"><rect x="5" y="5" width="2" height="2"/></g></svg>')
    with pytest.raises(SceneError, match="every shape is unfilled"):
        scene_from_svg(f, Vehicle(1.0, 0.6, 1.0))
    assert main(["import-svg", str(f), "--out", str(tmp_path / "o.json")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "fill the obstacles" in err[0] and not (tmp_path / "o.json").exists()


def test_default_poses_are_where_the_star_planner_can_start(tmp_path, capsys):
    f = _svg(tmp_path, DRAWING)
    out = tmp_path / "d.json"
    assert main(["import-svg", str(f), "--out", str(out)]) == 0
    said = capsys.readouterr().out
    assert "note: 1 unfilled shape(s)" in said and "start (1, 1, 0 deg)" in said  # a readable pose
    s = load_scene(out)
    env = offset_environment(s)
    for p in (s.start, s.goal):
        assert d_min_at((p.x, p.y), env) > 0  # in the free region: > z from obstacles, > d from the walls
    assert s.goal.x > 25 and s.goal.y > 15  # near the upper-right corner
    assert "far side" not in said and s.name == "d"  # named after the scene file
    r = get_planner("star").plan(s)
    assert r.solved, r.reason
    # a bigger vehicle: the offsets cut the map in two; the goal stays in the start's piece, so it is reachable,
    # and the import says that the free space nearest the upper-right corner is not
    out = tmp_path / "maps" / "big-car.yaml"
    assert main(["import-svg", str(f), "--out", str(out), "--vehicle", "4,2,4", "--margin", "1"]) == 0
    said = capsys.readouterr().out
    assert "The far side of the drawing cannot be reached from the start: the free space nearest the " \
           "upper-right corner, at (" in said
    s = load_scene(out)
    assert s.name == "big-car" and "cannot be reached" in s.note
    assert s.goal.x < 25 or s.goal.y < 15  # not near the upper-right corner: nearer it the start cannot go
    assert get_planner("star").plan(s).solved


def test_no_free_region_is_one_line_saying_why(tmp_path, capsys):
    f = _svg(tmp_path, DRAWING)
    assert main(["import-svg", str(f), "--out", str(tmp_path / "o.json"), "--vehicle", "12,9,4"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no default start" in err[0] and "from the walls" in err[0]
    assert not (tmp_path / "o.json").exists()
    # given poses are kept as given
    assert main(["import-svg", str(f), "--out", str(tmp_path / "o.json"), "--start", "2,2,0",
                 "--goal", "28,18,90"]) == 0
    s = load_scene(tmp_path / "o.json")
    assert (s.start.x, s.start.y, s.goal.y) == (2.0, 2.0, 18.0)


@pytest.mark.parametrize("query", sorted(glob.glob(str(ROOT / "starplanner/suites/bench-mr/*-q0.json"))))
def test_bench_mr_maps_import_exactly_as_before(query):
    # the shipped query files were made by the Bench-MR convention (y -> -y, bounds = the obstacles' box)
    shipped = load_scene(query)
    name = Path(query).name.split("-q")[0]
    s = scene_from_svg(SVG / f"{name}.svg", shipped.vehicle, benchmr=True, start=shipped.start, goal=shipped.goal)
    assert s.to_dict()["bounds"] == shipped.to_dict()["bounds"]
    assert s.to_dict()["obstacles"] == shipped.to_dict()["obstacles"]


def test_bench_mr_default_poses_are_unchanged():
    s = scene_from_svg(SVG / "parking2.svg", vehicle_from_svg(SVG / "car.svg", 4.0), benchmr=True)
    d = s.to_dict()  # what the import gave before the drawing-frame convention existed (the same bytes)
    assert d["start"] == [2.297437966101676, -8.008484593220329, 0.0]
    assert d["goal"] == [17.027982033898304, -6.553531576271176, 0.0]
    assert d["note"] == "Start/goal not given: the free poses nearest two corners were used."
