"""`starplanner compare SCENE...`: the study's runner on scene files; `--plugin` on plan, compare and planners."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from starplanner.cli import main
from starplanner.study.spec import scene_sha

ROOT = Path(__file__).resolve().parents[1]
TOY = ROOT / "examples" / "toy_planner.py"


@pytest.fixture
def scenes(tmp_path, example_dict):
    """Two scene files in two folders (two suites): the example, and the example without obstacles."""
    (tmp_path / "walls").mkdir()
    (tmp_path / "open").mkdir()
    (tmp_path / "walls" / "example.json").write_text(json.dumps(example_dict))
    example_dict.update(name="open", obstacles=[])
    (tmp_path / "open" / "open.json").write_text(json.dumps(example_dict))
    return tmp_path


@pytest.fixture
def plugin(tmp_path):
    """The example planner as a file of its own, under its own name (the test session imports the example as a
    module too, and one planner name is registered once)."""
    f = tmp_path / "plugins" / "my_planner.py"
    f.parent.mkdir()
    f.write_text(TOY.read_text().replace("toy-straight-or-rs", "my-straight-or-rs"))
    return f


def _tree(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def test_compare_runs_the_study_on_scene_files_and_writes_the_report(scenes, capsys):
    out = scenes / "study"
    argv = ["compare", str(scenes / "*" / "*.json"), "--planners", "star,reeds-shepp", "--time-limit", "2",
            "--seeds", "2", "--workers", "2", "--out", str(out)]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert "4 runs" in captured.out and "suites: open, walls" in captured.out
    assert "4/4 runs" in captured.err  # run_study's progress line
    df = pd.read_parquet(out / "results.parquet")
    assert len(df) == 4  # deterministic planners: one seed each, on 2 scenes
    assert set(df["suite"]) == {"open", "walls"} and set(df["planner"]) == {"star", "reeds-shepp"}
    assert set(df["budget_s"]) == {2.0}
    by = df.set_index(["scene", "planner"])
    assert by.loc[("open", "reeds-shepp"), "status"] == "solved"
    assert by.loc[("example", "reeds-shepp"), "status"] == "failed"  # the obstacles are in the way
    assert by.loc[("example", "star"), "status"] == "solved" and by.loc[("example", "star"), "valid"]
    # scenes are keyed by the hash of their file form, as the built-in study's
    files = {json.dumps(json.loads((scenes / f).read_text())) for f in ("walls/example.json", "open/open.json")}
    assert len(set(df["scene_sha"])) == 2 and len(files) == 2
    from starplanner.scene import load_scene

    assert scene_sha(load_scene(scenes / "open" / "open.json").to_dict()) in set(df["scene_sha"])
    for f in ("summary.md", "paired.csv", "headline.md", "box_planning_time.png", "planner_arena.db"):
        assert (out / f).stat().st_size > 100, f
    assert "star against every other planner" in (out / "headline.md").read_text()  # the first is the reference
    # a second run refuses to touch the results without --resume or --overwrite; --resume adds nothing
    before = (out / "results.parquet").read_bytes()
    assert main(argv) == 2
    assert "--resume" in capsys.readouterr().err and (out / "results.parquet").read_bytes() == before
    assert main([*argv, "--resume"]) == 0
    again = pd.read_parquet(out / "results.parquet")
    pd.testing.assert_frame_equal(again[["run_id", "status", "length_m"]].sort_values("run_id", ignore_index=True),
                                  df[["run_id", "status", "length_m"]].sort_values("run_id", ignore_index=True))
    assert main([*argv, "--overwrite"]) == 0  # starts again, the old table kept aside
    assert (out / "results-previous.parquet").exists() and len(pd.read_parquet(out / "results.parquet")) == 4


def test_compare_takes_a_config_with_scenes_relative_to_it(scenes, tmp_path, monkeypatch, capsys):
    cfg = scenes / "study.yaml"
    cfg.write_text("name: mine\nplanners: [reeds-shepp, {name: star, params: {k_paths: 2}, label: star-k2}]\n"
                   "scenes: ['open/*.json']\nseeds: [0]\nbudgets: [1.0]\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert main(["compare", "--config", str(cfg), "--out", "o", "--no-progress"]) == 0
    df = pd.read_parquet(elsewhere / "o" / "results.parquet")
    assert set(df["label"]) == {"reeds-shepp", "star-k2"} and set(df["scene"]) == {"open"}
    assert set(df["study"]) == {"mine"} and (df["status"] == "solved").all()
    assert "reeds-shepp against every other" in (elsewhere / "o" / "headline.md").read_text()
    capsys.readouterr()


def test_compare_with_a_plugin_file_runs_it_in_every_isolated_run(scenes, plugin, monkeypatch, capsys):
    monkeypatch.chdir(scenes)
    rel = os.path.relpath(plugin, scenes)  # a relative path: the runs must still find it
    out = scenes / "toy"
    assert main(["compare", "open/open.json", "--plugin", rel, "--planners", "my-straight-or-rs,reeds-shepp",
                 "--out", str(out), "--no-progress"]) == 0
    df = pd.read_parquet(out / "results.parquet").set_index("planner")
    assert df.loc["my-straight-or-rs", "status"] == "solved", df.loc["my-straight-or-rs", "reason"]
    assert df.loc["my-straight-or-rs", "length_m"] == pytest.approx(df.loc["reeds-shepp", "length_m"], rel=1e-12)
    capsys.readouterr()


def test_a_study_nothing_solves_still_writes_its_report(tmp_path, example_dict, capsys):
    example_dict["start"] = [0.51, 10, 90]  # closer than d to the wall: neither star planner can start
    (tmp_path / "wall").mkdir()
    (tmp_path / "wall" / "w.json").write_text(json.dumps(example_dict))
    out = tmp_path / "o"
    assert main(["compare", str(tmp_path / "wall" / "w.json"), "--planners", "star,star-paper", "--out", str(out),
                 "--no-progress"]) == 0
    df = pd.read_parquet(out / "results.parquet")
    assert (df["status"] == "failed").all() and df["reason"].str.contains("workspace wall").all()
    for f in ("summary.md", "paired.csv", "headline.md", "box_planning_time.png"):
        assert (out / f).exists(), f
    assert "0 solved" in capsys.readouterr().out


BAD = [
    (["compare", "{d}/open/open.json", "--planners", "star,nope"], "unknown planner 'nope'"),
    (["compare", "{d}/open/open.json", "--planners", "star,hybrid-astr"], "did you mean 'hybrid-astar'"),
    (["compare", "{d}/open/missing.json", "--planners", "star,reeds-shepp"], "matches no scene file"),
    (["compare", "{d}/bad.json", "--planners", "star,reeds-shepp"], "start_pose"),
    (["compare", "{d}/open/open.json", "--out", "{d}/afile/out"], "is a file, not a folder"),
    (["compare", "{d}/open/open.json", "--out", "{d}/afile"], "is a file, not a folder"),
    (["compare", "{d}/open/open.json", "--resume", "--overwrite"], "not allowed with"),
    (["compare", "{d}/open/open.json", "--seeds", "0"], "--seeds"),
    (["compare", "{d}/open/open.json", "--workers", "-1"], "--workers"),
    (["compare", "{d}/open/open.json", "--time-limit", "0"], "--time-limit"),
    (["compare", "{d}/open/open.json", "--plugin", "{d}/nope.py"], "--plugin"),
    (["compare", "{d}/open/open.json", "--plugin", "no_such_module_here"], "No module named"),
    (["compare", "{d}/open/open.json", "--executor", "local", "--scheduler", "tcp://127.0.0.1:1"], "--executor dask"),
    (["compare", "--config", "{d}/missing.yaml"], "missing.yaml"),
    (["compare"], "give scene files"),
    (["plan", "{d}/open/open.json", "--out", "{d}/new.json", "--plugin", "{d}/nope.py"], "--plugin"),
    (["plan", "{d}/open/open.json", "--out", "{d}/new.json", "--plugin", "{d}/broken.py"], "ZeroDivisionError"),
    (["planners", "--plugin", "{d}/broken.py"], "ZeroDivisionError"),
]


@pytest.mark.parametrize(("argv", "needle"), BAD, ids=[" ".join(a[2:4]) or a[0] for a, _ in BAD])
def test_bad_compare_input_is_one_line_exit_2_and_nothing_written(scenes, example_dict, capsys, argv, needle):
    (scenes / "afile").write_text("x")
    (scenes / "broken.py").write_text("1 / 0\n")
    example_dict["start_pose"] = example_dict.pop("start")
    (scenes / "bad.json").write_text(json.dumps(example_dict))
    before = _tree(scenes)
    assert main([a.format(d=scenes) for a in argv]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], captured.err
    assert "Traceback" not in captured.err + captured.out
    assert _tree(scenes) == before


def test_plan_and_planners_load_a_plugin_file(scenes, capsys):
    assert main(["planners", "--plugin", str(TOY), "--params", "toy-straight-or-rs"]) == 0
    assert "heading_tolerance" in capsys.readouterr().out
    out = scenes / "toy.json"
    assert main(["plan", str(scenes / "open" / "open.json"), "--plugin", str(TOY), "--planner",
                 "toy-straight-or-rs", "--param", "heading_tolerance=1e-6", "--out", str(out)]) == 0
    assert json.loads(out.read_text())["planner"] == "toy-straight-or-rs"


def test_compare_through_the_module_entry_point(scenes):
    """`python -m starplanner compare` (what the console script runs), with its progress line on stderr."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-m", "starplanner", "compare", str(scenes / "open" / "open.json"),
                           "--planners", "reeds-shepp,star", "--out", str(scenes / "o")], env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "2/2 runs" in done.stderr and "Traceback" not in done.stderr
    assert (scenes / "o" / "headline.md").exists()


def test_the_report_is_recomputed_from_the_committed_runs_table_alone(scenes, tmp_path, capsys):
    """runs.csv.gz (no paths, no scenes beside it) gives the same tables as the full results table, byte for
    byte, and the same runs give the same runs.csv.gz bytes."""
    out = scenes / "study"
    assert main(["compare", str(scenes / "*" / "*.json"), "--planners", "star,reeds-shepp,hybrid-astar",
                 "--time-limit", "2", "--workers", "2", "--out", str(out), "--no-progress"]) == 0
    runs = out / "runs.csv.gz"
    copy = tmp_path / "committed" / "runs.csv.gz"
    copy.parent.mkdir()
    copy.write_bytes(runs.read_bytes())  # alone: no results.parquet, no scenes.json.gz
    full = pd.read_parquet(out / "results.parquet")
    table = pd.read_csv(copy)
    assert len(table) == len(full) == 6 and "path" not in table and table["lower_bound_m"].gt(0).all()
    assert set(table["turning_radius_m"]) == {1.0}
    assert main(["compare", "--report-from", str(copy), "--planners", "star", "--out", str(tmp_path / "again")]) == 0
    assert "6 runs of" in capsys.readouterr().out
    for f in ("headline.md", "paired.csv", "summary.csv", "summary.tex", "runs.csv.gz"):
        assert (tmp_path / "again" / f).read_bytes() == (out / f).read_bytes(), f
    assert not (tmp_path / "again" / "planner_arena.db").exists()  # it needs the paths a runs table leaves out
    headline = (out / "headline.md").read_text()
    assert "runs_solved" in headline and "n < 5: interval unreliable" in headline  # two scenes: flagged
    assert main(["compare", "--report-from", str(tmp_path / "nothing.csv.gz"), "--out", str(tmp_path / "x")]) == 2
    assert "unreadable runs table" in capsys.readouterr().err
