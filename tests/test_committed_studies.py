"""The committed study tables are recomputed from the committed per-run tables alone, byte for byte: what a
reviewer does with `python -m experiments.run report --from paper_figures/NAME/runs.csv.gz` on a fresh clone."""

import shutil
from pathlib import Path

import pytest

from experiments.run import main

ROOT = Path(__file__).resolve().parents[1]
TABLES = ("headline.md", "paired.csv", "paired.md", "summary.csv", "summary.md", "summary.tex", "runs.csv.gz")


@pytest.mark.slow
@pytest.mark.parametrize("study", ["compare", "reference", "anytime", "tune"])
def test_every_committed_table_is_recomputed_from_the_committed_runs(study, tmp_path, capsys):
    folder = ROOT / "paper_figures" / study
    alone = tmp_path / "committed"
    alone.mkdir()
    shutil.copy(folder / "runs.csv.gz", alone / "runs.csv.gz")  # no results.parquet, no scenes beside it
    out = tmp_path / "again"
    config = ROOT / "experiments" / "configs" / f"{study}.yaml"
    assert main(["report", "--from", str(alone / "runs.csv.gz"), "--config", str(config), "--out", str(out)]) == 0
    tables = [*TABLES, *sorted(p.name for p in folder.glob("summary_*.md"))]
    if (folder / "quality.md").exists():
        tables.append("quality.md")
    differ = [t for t in tables if (out / t).read_bytes() != (folder / t).read_bytes()]
    assert not differ, f"{study}: {differ} differ from the committed files"
    timed = [t for t in tables if t.endswith(".md")]  # every table of times (and time ratios) says how many
    assert all("runs at once on 2 cores" in (out / t).read_text() for t in timed), timed  # runs shared the cores
    assert (folder / "runs.csv.gz").stat().st_size < 10 * 2**20  # compact: well under 10 MB


@pytest.mark.slow
def test_the_best_known_file_is_recomputed_from_the_committed_runs(tmp_path):
    """Every entry names a run of a committed runs.csv.gz, and those runs alone give the file byte for byte."""
    out = tmp_path / "best_known.json"
    assert main(["best-known", "--out", str(out)]) == 0
    assert out.read_bytes() == (ROOT / "starplanner" / "suites" / "best_known.json").read_bytes()


@pytest.mark.parametrize("study", ["compare", "reference", "anytime", "tune"])
def test_no_committed_solved_run_is_shorter_than_its_scenes_certified_lower_bound(study):
    """The lower bound (`starplanner.lower_bound`) is a bound: every validated path of every committed run is at
    least that long, up to the contact tolerance (1e-7 of the vehicle's smaller side: a path may touch)."""
    import gzip
    import json

    from starplanner.precision import CONTACT_RTOL
    from starplanner.study.store import read_runs

    folder = ROOT / "paper_figures" / study
    runs = read_runs(folder / "runs.csv.gz")
    scenes = json.loads(gzip.decompress((folder / "scenes.json.gz").read_bytes()))
    ok = runs[runs["status"] == "solved"]
    assert len(ok) > 100 and ok["lower_bound_m"].notna().all()
    side = ok["scene_sha"].map(lambda h: min(scenes[h]["vehicle"]["length"], scenes[h]["vehicle"]["width"]))
    short = ok[ok["length_m"] < ok["lower_bound_m"] - CONTACT_RTOL * side]
    assert short.empty, short[["label", "scene", "seed", "length_m", "lower_bound_m"]].to_string()


def test_the_independent_reference_shares_no_code_with_star_plus_and_holds_live_scenes_only():
    """Its config names no star-plus and no `+shortcut` (star-plus's shortener) entry, its committed runs are of
    those entries alone, and every run is of a scene that exists now (a changed scene is a new hash)."""
    from starplanner.study.spec import load_study_config, scene_sha
    from starplanner.study.store import read_runs
    from starplanner.suites import suite, suite_names

    cfg = load_study_config(ROOT / "experiments" / "configs" / "reference.yaml")
    names = {p["name"] for p in cfg.planners}
    assert not {n for n in names if n.startswith("star") or "shortcut" in n}, names
    runs = read_runs(ROOT / "paper_figures" / "reference" / "runs.csv.gz")
    assert set(runs["planner"]) <= names
    live = {scene_sha(s.to_dict()) for name in suite_names() for s in suite(name)}
    assert set(runs["scene_sha"]) <= live
