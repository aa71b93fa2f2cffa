"""The baselines' tuning (`experiments/tune.py`): the rule that chooses a configuration, and that the default
study's `-tuned` rows carry what the committed tuning runs choose."""

import doctest
import json
from pathlib import Path

import pandas as pd
import pytest

from experiments import tune
from starplanner.files import read_mapping
from starplanner.study.store import read_runs

ROOT = Path(__file__).resolve().parents[1]


def _runs(rows):
    return pd.DataFrame(rows, columns=["label", "suite", "scene_sha", "seed", "status", "length_m"])


def test_the_rule_counts_failures_as_twice_the_best_and_weighs_every_suite_the_same():
    c = [{"name": "p", "params": {}, "label": "a"}, {"name": "p", "params": {"k": 1}, "label": "b"}]
    # suite s1 has three scenes, s2 one: a is better on all three of s1, b on s2 by more. Weighing scenes, a
    # would win ((1.0 * 3 + 2.0) / 4 = 1.25 against (1.4 * 3 + 1.0) / 4 = 1.3); weighing suites, b does
    rows = []
    for sha in ("x", "y", "z"):
        rows += [("a", "s1", sha, 0, "solved", 10.0), ("b", "s1", sha, 0, "solved", 14.0)]
    rows += [("a", "s2", "w", 0, "timeout", None), ("b", "s2", "w", 0, "solved", 7.0)]
    t = tune.scores(_runs(rows), c)
    assert t["score"].tolist() == pytest.approx([(1.0 + 2.0) / 2, (1.4 + 1.0) / 2])
    assert t["chosen"].tolist() == [False, True] and tune.chosen(t) == {"p": {"k": 1}}
    assert t["solved_%"].tolist() == pytest.approx([75.0, 100.0])
    by_scene = {label: g["ratio"].mean() for label, g in _ratios(rows).groupby("label")}
    assert by_scene["a"] < by_scene["b"]  # what scene weighting would have chosen instead


def _ratios(rows):
    r = _runs(rows)
    best = r[r.status == "solved"].groupby("scene_sha")["length_m"].min()
    return r.assign(ratio=(r["length_m"] / r["scene_sha"].map(best)).where(r.status == "solved", tune.FAILED))


def test_no_solved_path_scores_worse_than_a_failure():
    c = [{"name": "p", "params": {}, "label": "a"}, {"name": "p", "params": {"k": 1}, "label": "b"}]
    rows = [("a", "s", "x", 0, "solved", 10.0), ("b", "s", "x", 0, "solved", 35.0),
            ("a", "s", "y", 0, "solved", 4.0), ("b", "s", "y", 0, "failed", None)]
    t = tune.scores(_runs(rows), c)
    assert t["score"].tolist() == pytest.approx([1.0, 2.0])  # 3.5 x the best is capped at a failure's 2
    assert t["solved_ratio_median"].tolist() == pytest.approx([1.0, 2.0])


def test_the_rule_takes_the_median_over_seeds_and_a_tie_keeps_the_earlier_configuration():
    c = [{"name": "p", "params": {}, "label": "a"}, {"name": "p", "params": {"k": 1}, "label": "b"},
         {"name": "q", "params": {}, "label": "c"}]
    rows = [("a", "s", "x", s, "solved", 10.0) for s in range(3)]
    rows += [("b", "s", "x", 0, "solved", 10.0), ("b", "s", "x", 1, "solved", 10.0), ("b", "s", "x", 2, "failed", None)]
    rows += [("c", "s", "x", s, "failed", None) for s in range(3)]
    t = tune.scores(_runs(rows), c)
    assert t["score"].tolist() == pytest.approx([1.0, 1.0, 2.0])  # b's median over seeds ignores its one failure
    assert tune.chosen(t) == {"p": {}, "q": {}}  # the tie goes to the default, listed first


def test_configurations_with_missing_runs_are_refused_not_scored_on_fewer():
    c = [{"name": "p", "params": {}, "label": "a"}, {"name": "p", "params": {"k": 1}, "label": "b"}]
    rows = [("a", "s", "x", 0, "solved", 10.0), ("a", "s", "y", 0, "solved", 10.0), ("b", "s", "x", 0, "solved", 9.0)]
    with pytest.raises(ValueError, match=r"p: the configurations \['b'\] do not have the runs 'a' has"):
        tune.scores(_runs(rows), c)
    with pytest.raises(ValueError, match=r"p: the configurations \['b'\]"):
        tune.scores(_runs(rows[:2]), c)  # no runs at all


@pytest.mark.parametrize("study", ["compare", "anytime"])
def test_the_studies_tuned_rows_carry_what_the_committed_tuning_runs_choose(study):
    folder = ROOT / "paper_figures" / "tune"
    table = tune.scores(read_runs(folder / "runs.csv.gz"), tune.configurations())
    choice = tune.chosen(table)
    assert json.loads((folder / "tuned.json").read_text()) == choice
    assert set(choice) == {c["name"] for c in tune.configurations()}  # every tuned planner has a choice
    config = read_mapping(ROOT / "experiments" / "configs" / f"{study}.yaml")
    rows = {e.get("label") or e["name"]: e for e in config["planners"]}
    tuned = {label: e for label, e in rows.items() if "-tuned" in label}
    assert tuned, f"{study}.yaml has no -tuned row"
    for label, e in tuned.items():  # each carries its planner's choice (OMPL's simplifier may come on top)
        planner = label.split("-tuned")[0]
        assert e["name"] == planner and choice.get(planner), label
        assert {k: v for k, v in (e.get("params") or {}).items() if k != "simplify"} == choice[planner], label
    if study == "compare":  # the default study has a tuned row of every planner whose default lost
        assert {label.split("-tuned")[0] for label in tuned} == {p for p, v in choice.items() if v}


def test_the_rules_docstring_example_gives_what_it_says():
    assert doctest.testmod(tune, verbose=False).failed == 0


def test_the_committed_tuning_table_is_recomputed_from_the_committed_runs_byte_for_byte(tmp_path):
    folder = ROOT / "paper_figures" / "tune"
    runs, configs = read_runs(folder / "runs.csv.gz"), tune.configurations()
    tune.write(tune.scores(runs, configs), tmp_path, runs, configs)
    for name in ("tuning.md", "tuned.json"):
        assert (tmp_path / name).read_bytes() == (folder / name).read_bytes(), name
