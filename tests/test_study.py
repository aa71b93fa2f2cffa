"""Comparative studies: isolation, resume, executors, outputs."""

import dataclasses
import sqlite3
from pathlib import Path

import pandas as pd
import pytest

from starplanner.cli import main
from starplanner.study import StudyConfig, expand, run_study, to_frame, write_atomic

FAULTS = str(Path(__file__).resolve().parent / "plugins" / "faults.py")  # planners that misbehave on purpose

DETERMINISTIC_COLS = ["run_id", "planner", "scene", "seed", "budget_s", "status", "length_m", "cusps", "valid",
                      "path"]


def _cfg(planners, suites=("paper",), per=1, seeds=(0,), budgets=(0.5,), plugins=()):
    return StudyConfig("t", [{"name": p} for p in planners], list(suites), per, list(seeds), list(budgets),
                       plugins=list(plugins))


def _run(cfg, out, **kw):
    return run_study(expand(cfg), out, study=cfg.name, progress=False, **kw)


def test_faults_are_recorded_and_the_study_finishes(tmp_path):
    cfg = _cfg(["fault-segfault", "fault-hang", "fault-raise", "fault-invalid", "star"], plugins=[FAULTS])
    df = _run(cfg, tmp_path, workers=2, grace=1.0).set_index("planner")
    assert df.loc["fault-segfault", "status"] == "failed" and "signal 11" in df.loc["fault-segfault", "reason"]
    assert df.loc["fault-hang", "status"] == "timeout" and "hung" in df.loc["fault-hang", "reason"]
    assert df.loc["fault-raise", "status"] == "failed" and "planner bug" in df.loc["fault-raise", "reason"]
    assert df.loc["fault-invalid", "status"] == "failed" and df.loc["fault-invalid", "validator_rejected"]
    assert df.loc["star", "status"] == "solved" and df.loc["star", "valid"]


def test_resume_skips_done_runs_and_keeps_results(tmp_path):
    # a budget no run gets near (Hybrid A* needs about 0.2 s on fig. 9), so the statuses cannot depend on load
    cfg = _cfg(["star", "hybrid-astar"], suites=("paper", "narrow"), per=1, budgets=(5.0,))
    first = _run(cfg, tmp_path, workers=2)
    # an interrupted study: only some rows were written
    write_atomic(first.iloc[:2].reset_index(drop=True), tmp_path / "results.parquet")
    again = _run(cfg, tmp_path, workers=2, resume=True)
    assert len(again) == len(first) == len(expand(cfg))
    pd.testing.assert_frame_equal(again[DETERMINISTIC_COLS], first[DETERMINISTIC_COLS])


def test_resume_sets_aside_runs_the_config_no_longer_asks_for(tmp_path, capsys):
    first = _run(_cfg(["star", "reeds-shepp", "star-reverse"]), tmp_path, workers=1)
    n = len(first) // 3  # each planner's runs
    again = _run(_cfg(["star", "star-reverse"]), tmp_path, workers=1, resume=True)
    assert set(again["planner"]) == {"star", "star-reverse"}  # the table matches the config ...
    aside = pd.read_parquet(tmp_path / "results-stale.parquet")
    assert set(aside["planner"]) == {"reeds-shepp"}  # ... and nothing is lost
    capsys.readouterr()
    _run(_cfg(["star"]), tmp_path, workers=1, resume=True)  # a second step aside adds to the first
    assert f"{n} results of runs no longer in the config moved" in capsys.readouterr().err  # this step's, alone
    aside = pd.read_parquet(tmp_path / "results-stale.parquet")
    assert sorted(aside["planner"].value_counts().to_dict().items()) == [("reeds-shepp", n), ("star-reverse", n)]


def test_deterministic_planners_run_once_per_scene_and_budget():
    specs = expand(_cfg(["star", "star-reverse", "ompl-rrtconnect-rs"], seeds=(0, 1, 2)))
    count = {n: sum(s.planner == n for s in specs) for n in ("star", "star-reverse", "ompl-rrtconnect-rs")}
    assert count == {"star": 1, "star-reverse": 1, "ompl-rrtconnect-rs": 3}


def test_a_planner_entrys_own_seeds_replace_the_studys_for_it_alone():
    cfg = dataclasses.replace(_cfg(["star"], seeds=(0, 1, 2)), planners=[
        {"name": "ompl-rrtconnect-rs", "seeds": [0], "label": "one"}, {"name": "ompl-rrtconnect-rs", "label": "all"},
        {"name": "star", "seeds": [5, 6]}])
    seeds = {}
    for s in expand(cfg):
        seeds.setdefault(s.label, []).append(s.seed)
    assert seeds == {"one": [0], "all": [0, 1, 2], "star": [5]}  # a deterministic planner runs once, as ever


@pytest.mark.parametrize("value", [[], ["a"], [-1], 3])
def test_a_bad_entry_seed_list_names_the_entry(tmp_path, value):
    import yaml

    from starplanner.study import load_study_config

    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump({"name": "t", "planners": [{"name": "star", "seeds": value}], "suites": ["paper"],
                                 "seeds": [0], "budgets": [1.0]}))
    with pytest.raises(ValueError, match=r"planners\[0\]\.seeds: expected a non-empty list of integers"):
        load_study_config(p)


def test_results_table_reads_back_unchanged(tmp_path):
    df = _run(_cfg(["star", "reeds-shepp"]), tmp_path, workers=1)
    back = pd.read_parquet(tmp_path / "results.parquet")
    pd.testing.assert_frame_equal(back, df)
    pd.testing.assert_frame_equal(to_frame(back.to_dict("records")), df)


def test_dask_local_cluster_gives_the_same_table_as_the_local_executor(tmp_path):
    pytest.importorskip("dask.distributed")
    cfg = _cfg(["star", "hybrid-astar", "ompl-rrtconnect-rs"], suites=("paper",), per=2, seeds=(0, 1),
               budgets=(5.0,))  # no run nears it (see the resume test), so the statuses cannot depend on load
    local = _run(cfg, tmp_path / "local", workers=2)
    dask = _run(cfg, tmp_path / "dask", workers=2, executor="dask")
    pd.testing.assert_frame_equal(local[DETERMINISTIC_COLS], dask[DETERMINISTIC_COLS])


def test_quick_study_writes_tables_plots_and_planner_arena_db(tmp_path, capsys):
    out = tmp_path / "q"
    config = Path(__file__).resolve().parents[1] / "experiments" / "configs" / "compare.yaml"
    assert main(["compare", "--config", str(config), "--quick", "--out", str(out), "--no-progress"]) == 0
    df = pd.read_parquet(out / "results.parquet")
    assert set(df["planner"]) == {"star-plus", "star", "hybrid-astar", "ompl-rrtconnect-rs", "ompl-rrtstar-rs"}
    for f in ("summary.md", "summary.csv", "summary.tex", "box_planning_time.png", "box_length_ratio.png",
              "paired.csv", "headline.md"):
        assert (out / f).stat().st_size > 100
    paired = pd.read_csv(out / "paired.csv")
    assert list(paired.columns[:10]) == ["planner_a", "planner_b", "scenes", "suites", "wins", "ties", "losses",
                                         "median_ratio", "ci_low", "ci_high"]
    assert len(paired) == 5 * 4 and (paired["wins"] + paired["ties"] + paired["losses"] == paired["scenes"]).all()
    mirror = paired.set_index(["planner_a", "planner_b"])
    for (a, b), row in mirror.iterrows():  # a's wins are b's losses
        assert row["wins"] == mirror.loc[(b, a), "losses"]
    assert "star-plus against every other planner" in (out / "headline.md").read_text()
    assert list(out.glob("paths_*.png")) and list(out.glob("convergence_*.png"))
    summ = pd.read_csv(out / "summary.csv")
    assert (summ["length_ratio_median"].dropna() >= 1 - 1e-9).all()  # never below the lower bound
    con = sqlite3.connect(out / "planner_arena.db")
    tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    assert {"experiments", "plannerConfigs", "runs", "progress", "enums"} <= tables
    cols = {r[1] for r in con.execute("PRAGMA table_info(runs)")}
    assert {"id", "experimentid", "plannerid", "time", "solved", "status", "solution_length"} <= cols
    assert con.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == len(df)
    assert con.execute("SELECT COUNT(*) FROM progress").fetchone()[0] > 0
    assert {r[1] for r in con.execute("PRAGMA table_info(experiments)")} >= {"name", "timelimit", "runcount"}


def test_bad_config_exits_2(tmp_path, capsys):
    bad = tmp_path / "c.yaml"
    bad.write_text("planners: [{name: nope}]\nsuites: [paper]\nseeds: [0]\nbudgets: [1]\n")
    assert main(["compare", "--config", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "unknown planner" in capsys.readouterr().err


def test_subprocess_isolation_used_by_daemonic_workers():
    from starplanner.study.execute import _via_subprocess

    spec = expand(_cfg(["star"], plugins=[FAULTS]))[0]
    msg, code, hung = _via_subprocess(spec, 60)
    assert msg[0] == "ok" and msg[1]["status"] == "solved" and code == 0 and not hung
    crash = dataclasses.replace(spec, planner="fault-segfault")
    msg, code, hung = _via_subprocess(crash, 60)
    assert msg is None and code == -11 and not hung
    hang = dataclasses.replace(spec, planner="fault-hang", budget=0.2)
    msg, code, hung = _via_subprocess(hang, 2)
    assert msg is None and hung


def test_a_killed_studys_journal_is_kept_and_a_cut_last_line_run_again(tmp_path, monkeypatch):
    """A study records each run as a line of its journal; the next study in the folder writes the journal into
    the table before anything else: a run whose line the kill cut short is run again, the others are not."""
    import json

    from starplanner.study import store

    cfg = _cfg(["reeds-shepp"], suites=("paper", "narrow"), per=2, budgets=(1.0,))
    first = _run(cfg, tmp_path, workers=1)
    assert len(first) == 4 and not (tmp_path / store.JOURNAL).exists()  # settled at the end
    rows = first.to_dict("records")
    # the state a kill leaves: the table of the study before, two runs journalled, the third's line cut short
    write_atomic(first.iloc[:1].reset_index(drop=True), tmp_path / "results.parquet")
    lines = [json.dumps(_journal_row(r)) for r in rows[1:]]
    (tmp_path / store.JOURNAL).write_text(lines[0] + "\n" + lines[1] + "\n" + lines[2][:len(lines[2]) // 2])
    with pytest.raises(store.StudyError, match="already holds results"):  # neither --resume nor --overwrite
        _run(cfg, tmp_path, workers=1)
    kept = pd.read_parquet(tmp_path / "results.parquet")  # the refusal settled the journal first: nothing lost
    assert sorted(kept["run_id"]) == sorted(r["run_id"] for r in rows[:3])
    assert not (tmp_path / store.JOURNAL).exists()
    ran = []
    from starplanner.study import runner

    real = runner.run_isolated
    monkeypatch.setattr(runner, "run_isolated", lambda spec, grace: ran.append(spec) or real(spec, grace))
    again = _run(cfg, tmp_path, workers=1, resume=True)
    assert [s.run_id for s in ran] == [rows[3]["run_id"]]  # the cut one only
    pd.testing.assert_frame_equal(again[DETERMINISTIC_COLS], first[DETERMINISTIC_COLS])


def _journal_row(row: dict) -> dict:
    """A results-table row as the journal holds it (JSON's values: None for a missing one)."""
    return {k: (None if v is pd.NA or (isinstance(v, float) and v != v) else v.item() if hasattr(v, "item") else v)
            for k, v in row.items()}


def test_a_journal_line_that_is_not_a_row_is_a_one_line_error_naming_it(tmp_path):
    from starplanner.study import store

    _run(_cfg(["reeds-shepp"]), tmp_path, workers=1)
    (tmp_path / store.JOURNAL).write_text("not json\n{}\n")
    with pytest.raises(store.StudyError, match=r"results.journal.jsonl: line 1 is not a results row") as exc:
        _run(_cfg(["reeds-shepp"]), tmp_path, workers=1, resume=True)
    assert "\n" not in str(exc.value)


def test_recording_a_run_does_not_rewrite_the_table(tmp_path, monkeypatch):
    """The study's own process must not take the cores from the runs it times: a run is one journal line, the
    table is written once, at the end."""
    from starplanner.study import runner

    writes = []
    real = runner.write_atomic
    monkeypatch.setattr(runner, "write_atomic", lambda df, path: writes.append(path.name) or real(df, path))
    df = _run(_cfg(["reeds-shepp", "star"], suites=("paper", "narrow"), per=2), tmp_path, workers=2)
    assert len(df) == 8 and writes == ["results.parquet"]


def test_a_study_killed_through_the_console_script_resumes_without_running_its_recorded_runs_again(tmp_path):
    """SIGKILL to `starplanner compare` while a run hangs (the study's process and every child): the recorded
    runs survive in the journal and `--resume` runs only the one never recorded."""
    import json
    import os
    import signal
    import subprocess
    import sys
    import time

    import yaml

    from starplanner.study import store

    out = tmp_path / "out"

    def config(planners):
        f = tmp_path / f"c{len(planners)}.yaml"
        f.write_text(yaml.safe_dump({"name": "t", "planners": planners, "suites": ["paper", "narrow"],
                                     "scenes_per_suite": 2, "seeds": [0], "budgets": [1.0], "plugins": [FAULTS]}))
        return str(f)

    script = Path(sys.executable).parent / "starplanner"
    cli = [str(script)] if script.exists() else [sys.executable, "-m", "starplanner"]
    # scene by scene, one run at a time: Reeds-Shepp on fig9, three-polygons, narrow-3m, then the hang there
    hang = config(["reeds-shepp", {"name": "fault-hang", "suites": ["narrow"]}])
    proc = subprocess.Popen([*cli, "compare", "--config", hang, "--out", str(out), "--workers", "1",
                             "--no-progress"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    journal = out / store.JOURNAL
    try:
        deadline = time.monotonic() + 120
        while not (journal.exists() and journal.read_text().count("\n") >= 3):
            assert proc.poll() is None and time.monotonic() < deadline, "the study ended or stalled before the hang"
            time.sleep(0.1)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    recorded = {r["run_id"]: r["wall_time_s"] for r in map(json.loads, journal.read_text().splitlines())}
    assert len(recorded) == 3 and not (out / "results.parquet").exists()
    done = subprocess.run([*cli, "compare", "--config", config(["reeds-shepp"]), "--out", str(out), "--workers",
                           "1", "--resume", "--no-progress"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    df = pd.read_parquet(out / "results.parquet").set_index("run_id")
    assert len(df) == 4 and set(df["planner"]) == {"reeds-shepp"} and not journal.exists()
    assert {k: df.loc[k, "wall_time_s"] for k in recorded} == recorded  # the recorded runs were not run again
