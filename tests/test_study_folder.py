"""A study's folder: registered suites from any folder, a single planner, scene names as file names, and a user's
files never written over."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from conftest import EXAMPLE

from starplanner.cli import main
from starplanner.study.store import MANIFEST, file_slug

STARPLANNER = str(Path(sys.executable).with_name("starplanner"))


def _scene_file(folder: Path, name: str, stem: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    d = {**json.loads(json.dumps(EXAMPLE)), "name": name, "obstacles": []}
    f = folder / f"{stem}.json"
    f.write_text(json.dumps(d))
    return f


@pytest.mark.parametrize("name", ["a/../../../pwned", "../x", "a\x00b", "x" * 300, ".hidden", "a b:c*?"])
def test_slugs_stay_in_the_folder_and_tell_names_apart(name):
    slug = file_slug(name)
    assert "/" not in slug and "\x00" not in slug and not slug.startswith(".") and len(slug) <= 89
    assert slug != file_slug(name + "!")  # different names, different slugs
    assert file_slug("heldout-gap-0.9m") == "heldout-gap-0.9m"  # a plain name is kept as it is


def test_hostile_scene_names_are_written_inside_out_and_kept_in_the_files(tmp_path):
    scenes = tmp_path / "s"
    names = ["a/../../../pwned", "a:b", "a/b", "y" * 300]
    files = [str(_scene_file(scenes, n, f"s{i}")) for i, n in enumerate(names)]
    out = tmp_path / "deep" / "out"
    (out / "paths_s_a").mkdir(parents=True)  # the folder the old name would have climbed out of
    (out / MANIFEST).write_text(json.dumps({"files": []}))
    assert main(["compare", *files, "--planners", "reeds-shepp", "--out", str(out), "--no-progress",
                 "--resume"]) == 0
    written = {p.resolve() for p in tmp_path.rglob("*") if p.is_file()}
    assert all(out.resolve() in p.parents or p.parent == scenes.resolve() for p in written)
    overlays = sorted(p.name for p in out.glob("paths_*.png"))
    assert len(overlays) == len(names)  # four names, four files, none lost to a shared slug
    df = pd.read_parquet(out / "results.parquet")
    assert sorted(df["scene"]) == sorted(names)  # the original names stay in the table


def test_a_folder_of_the_users_files_is_refused_and_untouched(tmp_path, capsys):
    scene = _scene_file(tmp_path / "s", "open", "open")
    out = tmp_path / "mine"
    out.mkdir()
    (out / "summary.md").write_text("my notes")
    for extra in ([], ["--overwrite"]):
        assert main(["compare", str(scene), "--planners", "reeds-shepp", "--out", str(out), *extra]) == 2
        assert "no study wrote (summary.md)" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == ["summary.md"] and (out / "summary.md").read_text() == "my notes"


def test_overwrite_removes_only_what_the_study_wrote(tmp_path):
    a, b = _scene_file(tmp_path / "s", "one", "one"), _scene_file(tmp_path / "s", "two", "two")
    out = tmp_path / "out"
    assert main(["compare", str(a), str(b), "--planners", "reeds-shepp", "--out", str(out), "--no-progress"]) == 0
    assert (out / "paths_s_two.png").exists()
    (out / "notes.txt").write_text("mine, added later")
    assert main(["compare", str(a), "--planners", "reeds-shepp", "--out", str(out), "--no-progress",
                 "--overwrite"]) == 0
    assert not (out / "paths_s_two.png").exists()  # the earlier study's overlay of a scene no longer run
    assert (out / "notes.txt").read_text() == "mine, added later"
    assert set(pd.read_parquet(out / "results.parquet")["scene"]) == {"one"}


def test_a_registered_suite_runs_from_a_folder_outside_the_repository(tmp_path):
    """The installed console script, run elsewhere, finds the built-in suites through their entry point; one planner
    is a study too (no paired tables)."""
    done = subprocess.run([STARPLANNER, "compare", "--suite", "paper", "--scenes-per-suite", "1", "--planners",
                           "star", "--time-limit", "1", "--out", "o", "--no-progress"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    df = pd.read_parquet(tmp_path / "o" / "results.parquet")
    assert list(df["suite"]) == ["paper"] and list(df["status"]) == ["solved"]
    assert (tmp_path / "o" / "scenes.json.gz").exists()  # the geometry travels with the results


def test_a_plugins_suite_is_registered_like_a_planner(tmp_path):
    plugin = tmp_path / "my_suites.py"
    plugin.write_text(
        "import json\nfrom starplanner.scene import scene_from_dict\nfrom starplanner.suites import register_suite\n"
        f"D = {json.dumps({**EXAMPLE, 'obstacles': []})!r}\n"
        "@register_suite('my-open')\n"
        "def my_open(n=None):\n"
        "    '''One open square.'''\n"
        "    return [scene_from_dict({**json.loads(D), 'name': f'open-{i}'}) for i in range(min(n or 2, 2))]\n")
    out = tmp_path / "o"  # through the console script: the plugin's suite stays out of this process's registry
    done = subprocess.run([STARPLANNER, "compare", "--suite", "my-open", "--planners", "reeds-shepp,star", "--out",
                           str(out), "--plugin", str(plugin), "--no-progress"], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    df = pd.read_parquet(out / "results.parquet")
    assert set(df["suite"]) == {"my-open"} and set(df["scene"]) == {"open-0", "open-1"}


def test_an_unknown_suite_is_one_line_naming_the_closest(capsys):
    assert main(["compare", "--suite", "heldout-gap", "--planners", "star"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "unknown suite 'heldout-gap'" in err


def test_latex_table_is_booktabs_with_numbers_right_aligned_and_readable_headers():
    from starplanner.study.report import latex_table

    df = pd.DataFrame({"suite": ["hard_bays"], "planner": ["star-plus"], "runs": [4], "success_%": [75.0],
                       "time_median_s": [0.01234]})
    tex = latex_table(df, "Comparison")
    assert "\\begin{tabular}{llrrr}" in tex and "\\toprule" in tex and "\\midrule" in tex and "\\bottomrule" in tex
    assert "\\hline" not in tex
    assert "Suite & Planner & Runs & Solved (\\%) & Time, median (s) \\\\" in tex
    assert "hard\\_bays & star-plus & 4 & 75 & 0.0123 \\\\" in tex


def _captured(monkeypatch):
    """The study plots' figures as they are saved (legend texts), nothing written."""
    from starplanner.study import plots

    figs = []

    def keep(fig, path, files):
        legend = fig.axes[0].get_legend()
        figs.append((path.name, [t.get_text() for t in legend.get_texts()] if legend else []))

    monkeypatch.setattr(plots, "_save", keep)
    return figs


def _rows(tmp_path):
    """A two-planner study of one scene where one planner fails: its rows and scenes."""
    scene = _scene_file(tmp_path / "s", "open", "open")
    out = tmp_path / "o"
    assert main(["compare", str(scene), "--planners", "reeds-shepp,star", "--out", str(out), "--no-progress"]) == 0
    from starplanner.study.report import add_lower_bounds, scene_facts
    from starplanner.study.store import read_scenes

    scenes = read_scenes(out)
    df = add_lower_bounds(pd.read_parquet(out / "results.parquet"), scene_facts(scenes)[0])
    return df, scenes


def test_overlay_legend_lists_the_planners_that_failed_and_only_the_styles_drawn(tmp_path, monkeypatch):
    from starplanner.study.plots import plot_overlays

    df, scenes = _rows(tmp_path)
    df.loc[df["planner"] == "star", "status"] = "failed"  # as if star had failed there
    figs = _captured(monkeypatch)
    plot_overlays(df, scenes, tmp_path)
    (name, texts), = figs
    assert name == "paths_s_open.png"
    assert texts[0].startswith("reeds-shepp: ") and texts[-1] == "not solved: star"
    assert not any("reverse" in t for t in texts)  # the open square's path is driven forward only


def test_convergence_plot_shows_every_solved_planner_one_sample_as_a_marker(tmp_path, monkeypatch):
    from starplanner.study.plots import plot_convergence

    df, _ = _rows(tmp_path)
    df.loc[df["planner"] == "star", "convergence"] = "[[0.001, 30.0], [0.002, 29.0]]"
    figs = _captured(monkeypatch)
    plot_convergence(df, tmp_path)
    (_, texts), = figs
    assert any(t.startswith("star, ") and "one answer" not in t for t in texts)  # a line
    assert any(t.startswith("reeds-shepp, ") and t.endswith("(one answer)") for t in texts)  # a marker


def test_a_summary_shows_a_planner_that_cannot_attempt_a_suite_as_n_a_with_no_share():
    from starplanner.study.report import summary

    def run(planner, suite, status, length=None):
        return {"suite": suite, "label": planner, "status": status, "validator_rejected": False,
                "planning_time_s": 0.1, "length_m": length, "length_ratio": length, "cusps": 0,
                "max_curvature_per_m": 1.0, "min_clearance_m": 0.1}

    df = pd.DataFrame([run("rs", "fwd", "n/a"), run("rs", "fwd", "n/a"), run("rs", "open", "solved", 2.0),
                       run("rs", "open", "failed"), run("dubins", "fwd", "solved", 3.0), run("dubins", "fwd", "n/a")])
    s = summary(df).set_index(["suite", "planner"])
    assert s.loc[("fwd", "rs"), "runs"] == 0 and s.loc[("fwd", "rs"), "runs_n/a"] == 2  # listed, not dropped
    assert math.isnan(s.loc[("fwd", "rs"), "success_%"])  # no share: nothing was attempted
    assert s.loc[("fwd", "dubins"), "success_%"] == 100.0 and s.loc[("fwd", "dubins"), "runs_n/a"] == 1
    assert s.loc[("open", "rs"), "success_%"] == 50.0
