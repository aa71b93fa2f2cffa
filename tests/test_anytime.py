"""Time to quality: a results table cut at a checkpoint, numbers fixed by construction."""

import json
import math

import pandas as pd
import pytest

from starplanner.study.anytime import cut_at, length_at, quality_table


def _runs(rows):
    """A results table from (label, scene, status, final length, planning time, convergence samples or None)."""
    df = pd.DataFrame(rows, columns=["label", "scene", "status", "length_m", "planning_time_s", "convergence"])
    df["convergence"] = [json.dumps(c) if c is not None else None for c in df["convergence"]]
    return df.assign(planner=df["label"], suite="a", scene_sha="a/" + df["scene"], budget=3.0, study="t", seed=0,
                     cusps=0, validator_rejected=False)


ANYTIME = ("any", "s0", "solved", 10.0, 3.0, [[0.05, 14.0], [0.2, 12.0], [2.5, 10.5]])  # final path 10.0 at 3 s
ONCE = ("once", "s0", "solved", 11.0, 0.25, None)  # no samples: its final path from 0.25 s on


def test_a_run_has_at_t_its_last_improvement_before_t():
    rows = _runs([ANYTIME, ONCE])
    a, o = rows.iloc[0], rows.iloc[1]
    assert [length_at(a, t) for t in (0.01, 0.1, 0.3, 1.0, 2.9, 3.0)] == [math.inf, 14.0, 12.0, 12.0, 10.5, 10.0]
    assert [length_at(o, t) for t in (0.1, 0.25, 3.0)] == [math.inf, 11.0, 11.0]
    # a planner ranking by length + cusps may answer longer later (a cusp traded for length): the last counts
    cheaper = _runs([("plus", "s0", "solved", 11.0, 3.0, [[0.1, 10.0], [0.2, 11.0]])]).iloc[0]
    assert length_at(cheaper, 0.15) == 10.0 and length_at(cheaper, 0.3) == 11.0


def test_a_failed_run_never_counts_and_cut_tables_stay_results_tables():
    rows = _runs([ANYTIME, ("any", "s1", "timeout", None, 3.0, [[1.0, 20.0]]), ("once", "s1", "failed", None, 0.1,
                                                                              None)])
    cut = cut_at(rows, 0.5)
    assert list(cut["status"]) == ["solved", "timeout", "timeout"]
    assert cut["length_m"].iloc[0] == 12.0 and math.isnan(cut["length_m"].iloc[1])
    # the timed-out run's sampled path is its answer at 1 s: a path it found and validated, then ran out of time
    assert cut_at(rows, 1.0)["length_m"].iloc[1] == 20.0
    assert list(cut_at(rows, 1.0)["planning_time_s"]) == [1.0, 1.0, 0.1]


def test_quality_table_shares_ratios_and_the_paired_reference():
    rows = _runs([ANYTIME, ONCE])
    q = quality_table(rows, {"a/s0": 10.0}, {"a/s0": 1.0}, reference="any", checkpoints=(0.1, 0.3, 3.0), boot=0)
    at = q.set_index(["planner", "t_s"])
    assert at.loc[("any", 0.1), "solved_%"] == 100.0 and at.loc[("once", 0.1), "solved_%"] == 0.0
    assert at.loc[("any", 0.3), "ratio_to_best_median"] == pytest.approx(1.2)
    assert at.loc[("once", 0.3), "any_ratio"] == pytest.approx(12.0 / 11.0)  # paired at 0.3 s: once is shorter
    assert at.loc[("once", 3.0), "any_ratio"] == pytest.approx(10.0 / 11.0)
    assert at.loc[("any", 3.0), "within_3%"] == 100.0 and at.loc[("once", 3.0), "within_3%"] == 0.0
    assert (at.loc[("once", 0.1), "runs_solved"], at.loc[("once", 0.3), "runs_solved"]) == (0, 1)  # counts too
    assert at.loc[("once", 3.0), "runs"] == 1 and at.loc[("once", 3.0), "note"].startswith("n < 5")
