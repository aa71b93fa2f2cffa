"""Paired statistics and best-known lengths: numbers fixed by construction."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from starplanner.study.best import rebuild, write
from starplanner.study.paired import compare, paired_table, scene_values, weighted_median


def _runs(rows):
    """A results table from (label, suite, scene, seed, status, length, time)."""
    df = pd.DataFrame(rows, columns=["label", "suite", "scene", "seed", "status", "length_m", "planning_time_s"])
    return df.assign(planner=df["label"], scene_sha=df["suite"] + "/" + df["scene"], budget_s=1.0, study="t",
                     cusps=0, validator_rejected=False)


@given(st.lists(st.floats(0.5, 2.0), min_size=1, max_size=40))
def test_equal_weights_give_numpys_median(values):
    v = np.array(values)
    assert weighted_median(v[None], np.ones(len(v)))[0] == pytest.approx(np.median(v))


def test_every_suite_weighs_the_same():
    # suite a: 9 scenes where a is 10% shorter; suite b: 1 scene where it is 10% longer. Pooled, the median would
    # be 0.9; with each suite weighing a half the two halves meet, and the midpoint is 1.0
    rows = []
    for k in range(9):
        rows += [("x", "a", f"s{k}", 0, "solved", 9.0, 1.0), ("y", "a", f"s{k}", 0, "solved", 10.0, 2.0)]
    rows += [("x", "b", "t", 0, "solved", 11.0, 1.0), ("y", "b", "t", 0, "solved", 10.0, 2.0)]
    r = compare(scene_values(_runs(rows)), "x", "y", boot=500)
    assert (r["scenes"], r["suites"], r["wins"], r["ties"], r["losses"]) == (10, 2, 9, 0, 1)
    assert r["median_ratio"] == pytest.approx(1.0)
    assert r["time_median_ratio"] == pytest.approx(0.5) and r["time_ci_low"] == r["time_ci_high"] == 0.5
    assert r["ci_low"] <= r["median_ratio"] <= r["ci_high"]


def test_pairs_use_only_scenes_both_solve_and_seeds_are_medians():
    rows = [("x", "a", "s0", 0, "solved", 10.0, 1.0), ("x", "a", "s0", 1, "solved", 12.0, 1.0),
            ("x", "a", "s0", 2, "failed", None, 5.0), ("y", "a", "s0", 0, "solved", 11.0, 1.0),
            ("x", "a", "s1", 0, "solved", 5.0, 1.0), ("y", "a", "s1", 0, "timeout", None, 1.0)]
    t = paired_table(_runs(rows), boot=0)
    xy = t[(t["planner_a"] == "x") & (t["planner_b"] == "y")].iloc[0]
    assert xy["scenes"] == 1 and xy["ties"] == 1 and xy["median_ratio"] == pytest.approx(11.0 / 11.0)
    assert len(t) == 2  # both orders
    assert xy["note"] == "n < 5: interval unreliable"  # one common scene: its interval is flagged


@settings(max_examples=20)
@given(st.lists(st.floats(0.8, 1.25), min_size=3, max_size=30), st.integers(0, 2**31))
def test_the_bootstrap_interval_holds_the_median(ratios, seed):
    rows = []
    for k, r in enumerate(ratios):
        rows += [("x", "a" if k % 2 else "b", f"s{k}", 0, "solved", 10.0 * r, 1.0),
                 ("y", "a" if k % 2 else "b", f"s{k}", 0, "solved", 10.0, 1.0)]
    r = compare(scene_values(_runs(rows)), "x", "y", boot=200, seed=seed)
    assert r["ci_low"] - 1e-12 <= r["median_ratio"] <= r["ci_high"] + 1e-12
    assert r["wins"] + r["ties"] + r["losses"] == len(ratios)


def test_best_known_is_the_shortest_solved_run_of_the_tables_alone(tmp_path):
    first = _runs([("x", "a", "s0", 0, "solved", 10.0, 1.0), ("y", "a", "s0", 0, "solved", 12.0, 1.0)])
    worse = _runs([("z", "a", "s0", 3, "solved", 11.0, 1.0)])
    best = rebuild([first, worse], {"a/s0": 1.0}, live={"a/s0"})
    assert best["a/s0"]["length"]["value"] == 10.0 and best["a/s0"]["length"]["label"] == "x"
    better = _runs([("z", "a", "s0", 3, "solved", 9.5, 1.0), ("z", "a", "s1", 3, "failed", None, 1.0)])
    best = rebuild([first, worse, better], {"a/s0": 1.0}, live={"a/s0", "a/s1"})
    assert best["a/s0"]["length"] == {"value": 9.5, "suite": "a", "scene": "s0", "label": "z", "seed": 3,
                                      "budget": 1.0, "study": "t"}
    assert "a/s1" not in best  # a failed run sets nothing
    # the tables alone: without the run that set it, an entry is the next best, never an older file's number
    assert rebuild([first, worse], {"a/s0": 1.0}, live={"a/s0"})["a/s0"]["length"]["value"] == 10.0
    # a scene that no longer exists (its hash not live) has no entry, however short
    other = _runs([("z", "b", "s9", 0, "solved", 1.0, 1.0)])
    assert set(rebuild([first, other], {}, live={"b/s9"})) == {"b/s9"}
    f = tmp_path / "best.json"
    write(f, rebuild([other, first], {}, live={"a/s0", "b/s9"}), "note")
    doc = json.loads(f.read_text())
    assert doc["note"] == "note" and list(doc["scenes"]) == ["a/s0", "b/s9"]  # sorted by suite and scene


def test_the_committed_best_known_file_holds_live_scenes_only():
    from starplanner.study.best import load
    from starplanner.study.spec import scene_sha
    from starplanner.suites import suite, suite_names

    live = {scene_sha(s.to_dict()) for name in suite_names() for s in suite(name)}
    stale = set(load(Path(__file__).resolve().parents[1] / "starplanner" / "suites" / "best_known.json")) - live
    assert not stale, f"{len(stale)} entries without a live scene: run `python -m experiments.run best-known`"


def test_the_solved_table_times_every_run_failures_included():
    from starplanner.study.headline import solved_table

    # x: 19 quick solutions and one failure that used its whole 2 s budget; its p95 sits between them
    rows = [("x", "a", f"s{k}", 0, "solved", 10.0, 0.01 * (k + 1)) for k in range(19)]
    rows += [("x", "a", "s19", 0, "failed", None, 2.0)]
    t = solved_table(_runs(rows)).set_index("planner")
    times = [0.01 * (k + 1) for k in range(19)] + [2.0]
    assert t.at["x", "time_median_s"] == pytest.approx(np.median(times))
    assert t.at["x", "time_p95_s"] == pytest.approx(np.quantile(times, 0.95))
    assert 0.19 < t.at["x", "time_p95_s"] < 2.0 and t.at["x", "solved_%"] == pytest.approx(95.0)
    assert t.at["x", "runs_solved"] == 19 and t.at["x", "runs"] == 20  # the count beside the weighted share


def test_seed_pairs_won_counts_every_seed_against_every_seed():
    from starplanner.study.headline import seed_pairs_won

    # suite s: a's seeds 1.0 and 2.0 against b's 1.5 and 1.5 (a wins 2 of 4 pairs); suite t: a tie (0 of 1);
    # the suites weigh the same: (50 + 0) / 2
    rows = [("a", "s", "x", 0, "solved", 1.0, 0.1), ("a", "s", "x", 1, "solved", 2.0, 0.1),
            ("b", "s", "x", 0, "solved", 1.5, 0.1), ("b", "s", "x", 1, "solved", 1.5, 0.1),
            ("a", "t", "y", 0, "solved", 1.0, 0.1), ("b", "t", "y", 0, "solved", 1.0 * (1 + 0.004), 0.1)]
    df = _runs(rows)
    assert seed_pairs_won(df, "a", "b") == pytest.approx(25.0)
    assert seed_pairs_won(df, "b", "a") == pytest.approx(25.0)  # b's two 1.5s beat a's 2.0 in s
    assert np.isnan(seed_pairs_won(df[df["label"] == "a"], "a", "b"))


def test_best_table_reads_the_lower_bound_and_the_independent_reference_beside_best_known():
    from starplanner.study.headline import best_table, bound_gap, independent_lengths

    rows = [("a", "s", "x", 0, "solved", 12.0, 0.1), ("a", "s", "y", 0, "solved", 22.0, 0.1),
            ("ref", "s", "x", 0, "solved", 11.0, 9.0), ("ref", "s", "x", 1, "solved", 13.0, 9.0),
            ("ref", "s", "y", 0, "failed", None, 9.0)]
    df = _runs(rows)
    df = df.assign(lower_bound_m=df["scene"].map({"x": 10.0, "y": 20.0}))
    indep = independent_lengths(df[df["label"] == "ref"])
    assert indep == {"s/x": 11.0}  # the shortest validated run; y has none
    best = {"s/x": 11.0, "s/y": 22.0}
    t = best_table(df[df["label"] == "a"], best, {}, {"s/x": 1.0, "s/y": 1.0}, indep).set_index("planner")
    assert t.at["a", "bound_ratio_median"] == pytest.approx(1.15)  # 12/10 and 22/20: 1.2 and 1.1, the midpoint
    assert t.at["a", "indep_scenes"] == 1 and t.at["a", "indep_ratio_median"] == pytest.approx(12.0 / 11.0)
    assert "median 1.1, max 1.1" in bound_gap(df, best)  # 11/10 and 22/20


def test_the_timing_sentence_names_the_runs_at_once_and_the_runs_that_lost_their_core():
    from starplanner.study.headline import concurrency

    df = pd.DataFrame({"workers": 2, "cores": 2, "cpu_model": "X", "planning_time_s": [1.0, 1.0, 1.0, 1.0, 0.01],
                       "wall_time_s": [1.0, 1.0, 1.0, 1.0, 0.01], "cpu_time_s": [1.0, 0.99, 0.97, 0.5, 0.001]})
    s = concurrency(df)
    assert s.startswith("Timings (wall clock, `planning_time_s`): 2 runs at once on 2 cores (X)")
    # over the four runs longer than 0.1 s: the median of 1, 0.99, 0.97 and 0.5, and one of the four below 0.8
    assert "CPU time / wall clock median 0.98, below 0.8 (a run that lost a fifth of its core) in 25%." in s
    assert concurrency(df.drop(columns="workers")) == "Timings: the runs do not record how many ran at once."
