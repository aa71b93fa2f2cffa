"""Bench-MR's polygon worlds: SVG import, the converted maps and the query scenes."""

import json
import math

import numpy as np
import pytest

from starplanner.cli import main
from starplanner.collision import CollisionChecker
from starplanner.scene import load_scene
from starplanner.suites.benchmr import MAPS, SVG, bench_mr_scenes, derive_queries
from starplanner.svgimport import obstacles_from_svg, scene_from_svg, svg_polygons, vehicle_from_svg

SVGS = ["parking1", "parking2", "parking3", "warehouse", "warehouse2"]


@pytest.mark.parametrize("name", SVGS)
def test_every_shipped_svg_converts(name):
    obs = obstacles_from_svg(SVG / f"{name}.svg", benchmr=True)
    assert len(obs) >= 10 and all(o.is_valid and o.area > 0 for o in obs)
    ys = np.concatenate([np.asarray(o.exterior.coords)[:, 1] for o in obs])
    assert ys.max() <= 0.0 + 1e-6  # Bench-MR's convention puts the maps at negative y


def test_first_vertex_matches_the_raw_svg_through_the_group_translate():
    # parking1's first path starts "m 168.54641,60.16482" inside <g transform="translate(-165.58946,-46.679786)">
    expected = (168.54641 - 165.58946, -(60.16482 - 46.679786))
    first = svg_polygons(SVG / "parking1.svg", flip_y=True)[0][0]
    assert tuple(first) == pytest.approx(expected, abs=1e-9)
    plain = svg_polygons(SVG / "parking1.svg", flip_y=False)[0][0]
    assert tuple(plain) == pytest.approx((expected[0], -expected[1]), abs=1e-9)


def test_robot_footprints_are_the_drawings_bounding_boxes():
    car = vehicle_from_svg(SVG / "car.svg", 4.0)
    assert car.length == pytest.approx(4.2534, abs=1e-3) and car.width == pytest.approx(2.4339, abs=1e-3)
    robot = vehicle_from_svg(SVG / "warehouse_robot.svg", 4.0)
    assert robot.length == pytest.approx(3.778, abs=2e-3) and robot.width == pytest.approx(3.607, abs=2e-3)


def test_convex_hull_option_as_bench_mr():
    kept = obstacles_from_svg(SVG / "parking3.svg", benchmr=True)  # parking3 has two non-convex outlines
    hull = obstacles_from_svg(SVG / "parking3.svg", benchmr=True, convex_hull=True)
    assert all(h.area >= k.area - 1e-9 for h, k in zip(hull, kept, strict=True))
    assert sum(h.area > k.area + 1e-3 for h, k in zip(hull, kept, strict=True)) == 2  # kept as drawn by default


def test_query_scenes_have_free_start_and_goal_and_at_least_five_per_map():
    scenes = bench_mr_scenes()
    for m in MAPS:
        mine = [s for s in scenes if s.name.startswith(m + "-q")]
        assert len(mine) >= 5
        for s in mine:
            c = CollisionChecker(s)
            assert c.pose_valid(s.start) and c.pose_valid(s.goal)
            assert s.vehicle.turning_radius == 4.0 and "Query:" in s.note


def test_bench_mr_own_queries_are_checked_and_reported():
    _, notes = derive_queries("parking1")
    own = json.loads((SVG / "queries.json").read_text())["queries"]["parking1"]
    dropped = [n for n in notes if n.startswith("Bench-MR query")]
    assert len(dropped) == len(own)  # on the current maps none of the notebook's queries is free
    assert all("not free on the current map" in n for n in dropped)


def test_svg_scene_round_trip_plot_draws_the_obstacles_where_the_svg_has_them(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from starplanner.plot import draw_scene

    out = tmp_path / "p1.json"
    code = main(["import-svg", str(SVG / "parking1.svg"), "--out", str(out), "--vehicle-svg", str(SVG / "car.svg"),
                 "--benchmr", "--start", "10.26,-12.16,-90", "--goal", "2.26,-8.16,0"])
    assert code == 0
    scene = load_scene(out)
    raw = svg_polygons(SVG / "parking1.svg", flip_y=True)
    fig, ax = plt.subplots()
    draw_scene(ax, scene)
    patches = [np.asarray(p.get_xy()) for p in ax.patches[: len(scene.obstacles)]]
    for ring, patch in zip(raw[:4], patches[:4], strict=True):
        drawn = {tuple(np.round(v, 6)) for v in patch}
        for v in ring[:5]:
            assert tuple(np.round(v, 6)) in drawn
    plt.close(fig)
    assert math.isclose(scene.start.theta, -math.pi / 2)


def test_scene_from_svg_without_poses_picks_free_ones():
    s = scene_from_svg(SVG / "parking2.svg", vehicle_from_svg(SVG / "car.svg", 4.0), benchmr=True)
    c = CollisionChecker(s)
    assert c.pose_valid(s.start) and c.pose_valid(s.goal) and "not given" in s.note


def test_import_svg_bad_input_exits_2(tmp_path, capsys):
    bad = tmp_path / "x.svg"
    bad.write_text("<svg><g><path d='M 0 0 L 1 0'/></g></svg>")
    assert main(["import-svg", str(bad), "--out", str(tmp_path / "o.json")]) == 2
    assert main(["import-svg", str(tmp_path / "missing.svg"), "--out", str(tmp_path / "o.json")]) == 2
    assert main(["import-svg", str(SVG / "parking1.svg"), "--out", str(tmp_path / "o.json"), "--start", "1,2"]) == 2
    assert "error:" in capsys.readouterr().err


def test_import_svg_gives_the_rear_axle_car_its_overhang(tmp_path, capsys):
    """--rear-overhang puts the tracking point on the rear axle (the body reaches that far behind it); beyond
    the body's length it is a one-line error."""
    out = tmp_path / "p1.json"
    args = ["import-svg", str(SVG / "parking2.svg"), "--out", str(out), "--vehicle-svg", str(SVG / "car.svg"),
            "--benchmr"]  # poses: free ones, for this body
    assert main([*args, "--rear-overhang", "0.93"]) == 0
    v = load_scene(out).vehicle
    assert v.rear_overhang == 0.93 and json.loads(out.read_text())["vehicle"]["rear_overhang"] == 0.93
    capsys.readouterr()
    assert main([*args, "--out", str(tmp_path / "bad.json"), "--rear-overhang", str(v.length + 1)]) == 2
    err = capsys.readouterr().err
    assert "rear_overhang" in err and "Traceback" not in err and not (tmp_path / "bad.json").exists()
