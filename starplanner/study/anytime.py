"""Time to quality: a study's results as if every run had been stopped at a checkpoint t.

A run's answer at t is the path it would have returned then: its final path where it ended by t; else, for a run
that records its convergence (the time and length of every validated improvement of its best answer: OMPL's anytime
planners, star-plus), the last length sampled at or before t (the last, not the least: star-plus ranks by length
plus cusps, so its best can get longer while it gets cheaper); else nothing. `cut_at` turns the results table into
that table, so the headline tables (`headline.py`) apply to it unchanged: the share solved by t, the paired ratios
against a reference at t, the lengths over the best-known ones at t. Cusps are not known for the intermediate
answers (the samples hold lengths), so the cut table has none.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd

from starplanner.planner import SOLVED
from starplanner.study.headline import best_table, reference_table, solved_table
from starplanner.study.paired import BOOTSTRAP

CHECKPOINTS = (0.1, 0.3, 1.0, 3.0)


def length_at(row: pd.Series, t: float) -> float:
    """The length of the run's answer at time t (inf where it had none; see the module)."""
    if row["status"] == SOLVED and float(row["planning_time_s"]) <= t and math.isfinite(float(row["length_m"])):
        return float(row["length_m"])
    samples = row.get("convergence")
    if isinstance(samples, str) and samples:
        return next((float(c) for s, c in reversed(json.loads(samples)) if float(s) <= t), math.inf)
    return math.inf


def cut_at(df: pd.DataFrame, t: float) -> pd.DataFrame:
    """The results table as if every run had stopped at t: solved where it had a path by then, with its length
    then (`length_at`), planning time min(its time, t), cusps unknown; runs whose budget was under t keep their
    own outcome (they were stopped earlier anyway)."""
    lengths = np.array([length_at(r, t) for _, r in df.iterrows()], dtype=float)
    ok = np.isfinite(lengths)
    out = df.copy()
    out["status"] = np.where(ok, SOLVED, "timeout")
    out["length_m"] = np.where(ok, lengths, np.nan)
    out["cusps"] = np.nan
    out["planning_time_s"] = np.minimum(df["planning_time_s"].astype(float), t)
    out["validator_rejected"] = False
    return out


def quality_table(df: pd.DataFrame, best_length: dict[str, float], radius: dict[str, float],
                  reference: str | None = None, checkpoints=CHECKPOINTS, boot: int = BOOTSTRAP) -> pd.DataFrame:
    """Per label and checkpoint t: the suite-weighted share of runs solved by t (beside it the unweighted counts,
    solved and attempted), the suite-weighted median of the length over the best-known one at t (scenes it solves
    by then) and the share within 3% of it, and, against `reference` (when given), the paired median length ratio
    at t with its 95% interval (< 1: the reference is shorter) on the scenes both solve by t, flagged where fewer
    than `paired.FEW` (`note`)."""
    rows = []
    for t in checkpoints:
        cut = cut_at(df, t)
        solved = solved_table(cut).set_index("planner")
        best = best_table(cut, best_length, {}, radius).set_index("planner")
        ref = reference_table(cut, reference, boot).set_index("planner_b") if reference else None
        for label in sorted(cut["label"].unique()):
            row = {"planner": label, "t_s": t, "solved_%": float(solved.at[label, "solved_%"]),
                   "runs_solved": int(solved.at[label, "runs_solved"]), "runs": int(solved.at[label, "runs"])}
            row["ratio_to_best_median"] = float(best.at[label, "ratio_median"]) if label in best.index else math.nan
            row["within_3%"] = float(best.at[label, "within_3%"]) if label in best.index else math.nan
            if ref is not None and label in ref.index:
                row.update({f"{reference}_ratio": float(ref.at[label, "median_ratio"]),
                            "ci_low": float(ref.at[label, "ci_low"]), "ci_high": float(ref.at[label, "ci_high"]),
                            "scenes_paired": int(ref.at[label, "scenes"]), "note": str(ref.at[label, "note"])})
            rows.append(row)
    return pd.DataFrame(rows).sort_values(["planner", "t_s"], kind="stable").reset_index(drop=True)
