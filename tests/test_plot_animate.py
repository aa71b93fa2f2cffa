"""Plots a reader can use (legend lists what is drawn, arrows inside the axes, zooms where cusps cluster,
one stable colour per planner) and animations with frames."""

import json
import math

import matplotlib.colors
import pytest
from conftest import empty_scene
from PIL import Image

from starplanner.animate import MAX_FRAMES, _frame_arcs, animate_path, animate_planners
from starplanner.cli import main
from starplanner.path import Path, Primitive
from starplanner.plot import (
    _clip_arrow,
    cusp_clusters,
    path_legend_handles,
    planner_color,
    plot_scene,
)
from starplanner.scene import Pose


def _shuffle(pose: Pose, n: int, R: float = 1.0) -> Path:
    """n short arcs alternating forward and reverse at one place: a turn on the spot with n - 1 cusps."""
    prims, p = [], pose
    for i in range(n):
        prim = Primitive(p, 0.1, 1.0 / R, 1 if i % 2 == 0 else -1)
        prims.append(prim)
        p = prim.end
    return Path(tuple(prims))


def _labels(handles):
    return [h.get_label() for h in handles]


def test_legend_lists_only_what_is_drawn():
    scene = empty_scene()
    fwd = Path((Primitive(scene.start, 3.0, 0.0, 1),))
    assert _labels(path_legend_handles(fwd)) == ["forward"]
    shuffle = _shuffle(scene.start, 5)
    assert _labels(path_legend_handles(shuffle)) == ["forward", "reverse", "cusp (4)"]
    back = Path((Primitive(scene.start, 3.0, 0.0, -1),))
    assert _labels(path_legend_handles(back)) == ["reverse"]


def test_heading_arrow_is_shortened_to_stay_inside_the_bounds():
    bounds = (0, 0, 10, 10)
    assert _clip_arrow(Pose(5, 5, 0), 1.2, bounds) == pytest.approx(1.2)
    assert _clip_arrow(Pose(9.5, 5, 0), 1.2, bounds) == pytest.approx(0.5)
    assert _clip_arrow(Pose(5, 9.8, math.pi / 2), 1.2, bounds) == pytest.approx(0.2)
    t = _clip_arrow(Pose(9.5, 9.5, math.pi / 4), 2.0, bounds)
    assert t == pytest.approx(0.5 * math.sqrt(2))


def test_a_turn_on_the_spot_gets_a_zoom_and_a_plain_path_none():
    scene = empty_scene(bounds=(0, 0, 40, 40))
    shuffle = _shuffle(Pose(10, 10, 0), 9)
    boxes = cusp_clusters(shuffle, scene)
    assert len(boxes) == 1
    x0, y0, x1, y1 = boxes[0]
    assert x0 < 10 < x1 and y0 < 10 < y1 and x1 - x0 < 0.15 * scene.extent
    assert cusp_clusters(Path((Primitive(scene.start, 3.0, 0.0, 1),)), scene) == []
    fig = plot_scene(scene, shuffle)
    assert len(fig.axes) == 2  # the scene and one zoom
    assert fig.axes[0].get_xlabel() == "x (m)" and fig.axes[0].get_ylabel() == "y (m)"


def test_a_failure_plot_draws_the_rejected_path_and_the_offsets(tmp_path):
    from shapely.geometry import box

    from starplanner.plot import OFFSET_STYLE

    wall = box(8, 0, 9, 14)
    scene = empty_scene(start=(2, 8, 0), goal=(16, 8, 0), obstacles=[wall])
    rejected = Path((Primitive(scene.start, 14.0, 0.0, 1),))  # straight through the wall
    offsets = [wall.buffer(1.2, join_style="mitre")]
    fig = plot_scene(scene, None, rejected=rejected, offsets=offsets)
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["start (heading)", "goal (heading)", "rejected path (14.00 m)", "its first collision",
                      "offset polygons"]
    assert any(ln.get_linestyle() == ":" and ln.get_color() == "#000000" and len(ln.get_xdata()) > 2
               for ln in ax.get_lines())  # the rejected path, dotted
    hit = [ln for ln in ax.get_lines() if ln.get_marker() == "X"]
    assert len(hit) == 1 and 6.5 < hit[0].get_xdata()[0] < 8.1  # where the body first touches the wall
    edge = OFFSET_STYLE["edgecolor"]
    assert any(getattr(p, "get_edgecolor", None) and matplotlib.colors.to_hex(p.get_edgecolor()) == edge
               for p in ax.patches)
    # neither given: the plain plot of before, nothing of a failure in the legend
    plain = plot_scene(scene, None)
    assert [t.get_text() for t in plain.axes[0].get_legend().get_texts()] == ["start (heading)", "goal (heading)"]
    plot_scene(scene, None, tmp_path / "f.png", rejected=rejected, offsets=offsets[0])  # one geometry also does
    assert (tmp_path / "f.png").stat().st_size > 5000


def test_star_offsets_are_drawn_where_the_scene_is():
    from shapely.geometry import box

    from starplanner.plot import star_offsets
    from starplanner.registry import get_planner

    far = 1e4  # planned in a frame centred on the scene; the offsets come back to the scene's own
    scene = empty_scene(start=(far + 2, far + 8, 0), goal=(far + 16, far + 8, 0), bounds=(far, far, far + 20, far + 20),
                        obstacles=[box(far + 8, far + 6, far + 9, far + 10)])
    result = get_planner("star").plan(scene)
    offsets = star_offsets(result, scene)
    assert len(offsets) == 1 and offsets[0].contains(scene.obstacles[0])
    assert star_offsets(get_planner("reeds-shepp").plan(scene), scene) == []


def test_pose_labels_stay_off_obstacles_and_walls():
    from shapely.geometry import box

    from starplanner.plot import PlacedLabel

    kerb = box(0, 0, 20, 0.6)  # right under the goal, as in a parallel slot
    bay = [box(8, 12, 9.4, 20), box(10.6, 12, 12, 20)]  # a bay 1.2 m wide, too narrow for the label "start"
    scene = empty_scene(start=(10, 18, -math.pi / 2), goal=(10, 1.2, 0), obstacles=[kerb, *bay])
    fig = plot_scene(scene, None)
    fig.canvas.draw()  # the labels pick their spots when drawn, once the layout is final
    labels = [t for t in fig.axes[0].texts if isinstance(t, PlacedLabel)]
    assert sorted(t.get_text() for t in labels) == ["goal", "start"]
    for t in labels:
        assert t.box is not None and box(*scene.bounds).contains(t.box)
        assert not any(t.box.intersects(o) for o in scene.obstacles), t.get_text()
    start = next(t for t in labels if t.get_text() == "start")
    assert start.arrow_patch.get_visible()  # moved out of the bay: a leader line back to the start


def test_planner_colours_are_stable_and_distinct_for_the_study():
    from experiments.run import CONFIGS
    from starplanner.files import read_mapping

    study = [p.get("label", p["name"]) for p in read_mapping(CONFIGS / "compare.yaml", ValueError)["planners"]]
    assert len(study) >= 17 and "star-plus" in study
    colours = [planner_color(n) for n in study]
    assert len(set(colours)) == len(study)
    assert planner_color("some-new-planner") == planner_color("some-new-planner")


def test_animation_gif_has_frames_and_is_bounded(tmp_path):
    scene = empty_scene()
    path = Path((Primitive(scene.start, 2.0, 0.5, 1), Primitive(Primitive(scene.start, 2.0, 0.5, 1).end, 1.0,
                                                                     0.0, -1)))
    out = tmp_path / "a.gif"
    n = animate_path(scene, path, out, frames=12, fps=10)
    with Image.open(out) as im:
        assert im.n_frames >= 12 and im.n_frames <= n
    assert len(_frame_arcs(path.length, 10_000)) == MAX_FRAMES  # a GIF takes seconds, whatever is asked
    m = animate_planners(scene, {"star": path, "reeds-shepp": path, "failed": None}, tmp_path / "c.gif", frames=6,
                         fps=5)
    with Image.open(tmp_path / "c.gif") as im:
        assert im.n_frames >= 6 and m >= 6


def test_cli_animate_and_plan_animate(tmp_path, example_dict, capsys):
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(example_dict))
    gif = tmp_path / "anim" / "p.gif"
    assert main(["plan", str(scene), "--animate", str(gif)]) == 0
    with Image.open(gif) as im:
        assert im.n_frames > 10
    out = tmp_path / "p.json"
    assert main(["plan", str(scene), "--out", str(out)]) == 0
    assert main(["animate", str(scene), str(out), "--out", str(tmp_path / "q.gif"), "--frames", "8"]) == 0
    assert "frames" in capsys.readouterr().out


def test_study_animation_of_several_planners_on_one_scene(tmp_path, capsys):
    import pandas as pd

    from experiments.animate import main as animate_main
    from starplanner.registry import get_planner
    from starplanner.suites import suite

    scene = next(s for s in suite("paper", 4) if s.name == "fig9")
    rows = []
    for name in ("star", "star-paper"):
        r = get_planner(name).plan(scene)
        rows.append({"scene": "fig9", "suite": "paper", "planner": name, "status": r.status, "seed": 0,
                     "budget_s": 1.0, "path": json.dumps(r.path.to_dict())})
    rows.append({"scene": "fig9", "suite": "paper", "planner": "laumond", "status": "failed", "seed": 0,
                 "budget_s": 1.0, "path": None})
    table = tmp_path / "results.parquet"
    pd.DataFrame(rows).to_parquet(table)
    gif = tmp_path / "study.gif"
    assert animate_main([str(table), "fig9", "--out", str(gif), "--frames", "6"]) == 0
    with Image.open(gif) as im:
        assert im.n_frames >= 6
    assert "2 planners" in capsys.readouterr().out
    assert animate_main([str(table), "nope", "--out", str(tmp_path / "x.gif")]) == 2
    assert animate_main([str(table), "fig9", "--out", str(tmp_path / "x.png")]) == 2
    assert "error" in capsys.readouterr().err and not (tmp_path / "x.gif").exists()


def test_a_study_of_your_own_scene_files_animates_from_its_folder(tmp_path, example_dict, capsys):
    from experiments.animate import main as animate_main
    from starplanner.cli import main as cli_main

    d = {**example_dict, "name": "my-yard"}  # a scene no registered suite holds
    (tmp_path / "yard").mkdir()
    (tmp_path / "yard" / "y.json").write_text(json.dumps(d))
    out = tmp_path / "study"
    assert cli_main(["compare", str(tmp_path / "yard" / "y.json"), "--planners", "star,star-reverse", "--out",
                     str(out), "--no-progress"]) == 0
    gif = tmp_path / "yard.gif"
    assert animate_main([str(out / "results.parquet"), "my-yard", "--out", str(gif), "--frames", "4"]) == 0
    assert gif.stat().st_size > 0 and "2 planners" in capsys.readouterr().out


def test_the_cli_frame_limit_is_the_animations_cap():
    # --frames above the cap would be dropped silently by the animation: the CLI refuses them instead
    from starplanner import animate, cli

    assert cli.MAX_FRAMES == animate.MAX_FRAMES
    assert cli.main(["animate", "x.json", "p.json", "--out", "a.gif", "--frames", str(animate.MAX_FRAMES + 1)]) == 2


def test_log_axes_read_as_plain_numbers_and_times_keep_their_precision(tmp_path, monkeypatch):
    import matplotlib.figure
    import matplotlib.pyplot as plt
    import pandas as pd

    from experiments.perf.shortest_path import plot_shortest_path_stage
    from starplanner.plot import format_time, plain_log_axis, plain_number

    assert [plain_number(v) for v in (0.001, 0.25, 1, 60, 2000)] == ["0.001", "0.25", "1", "60", "2000"]
    assert [format_time(t) for t in (0.00043, 0.0038, 0.076, 1.2449, 15.04)] == \
        ["0.43 ms", "3.8 ms", "76 ms", "1.24 s", "15.0 s"]
    fig, ax = plt.subplots()
    ax.loglog([45, 2100], [0.0015, 12.0])
    plain_log_axis(ax)
    fig.canvas.draw()
    xs = [t.get_text() for t in ax.get_xticklabels(minor=True) + ax.get_xticklabels() if t.get_text()]
    ys = [t.get_text() for t in ax.get_yticklabels() if t.get_text()]
    assert "100" in xs and "1000" in xs and "50" in xs  # under three decades: 2 and 5 times them too
    assert "0.01" in ys and "10" in ys and not any("10^" in t or "$" in t or "times" in t for t in xs + ys)
    plt.close(fig)
    saved = []  # the perf plot's figure, as it is saved
    real_save = matplotlib.figure.Figure.savefig
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", lambda self, *a, **k: (saved.append(self),
                                                                                     real_save(self, *a, **k)))
    sp = pd.DataFrame({"method": ["ours (lazy A*)"] * 2 + ["brute force"] * 2, "vertices": [50, 400] * 2,
                       "total_s": [0.002, 0.008, 0.01, 1.6]})
    plot_shortest_path_stage(sp, tmp_path)
    ax = saved[0].axes[0]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["brute force", "ours (lazy A*)"]
    assert "(s)" in ax.get_ylabel() and ax.get_xlabel()
