"""The headline tables of a study, over a group of suites (every suite weighs the same):

- `solved_table`: per planner, the share of runs solved (the mean over suites of the mean over its scenes);
- `reference_table`: one planner (the reference) against every other, paired on the scenes both solve
  (`paired.compare`: wins, ties, losses, median length ratio and time ratio with 95% intervals);
- `best_table`: per planner, its lengths over the best-known ones on the scenes it solves: the suite-weighted
  median, the share within 1% and within 3%, the worst; and the share of scenes where length + R * cusps is
  within 1% of the best such cost.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from starplanner.planner import NOT_APPLICABLE, SOLVED
from starplanner.study.paired import BOOTSTRAP, COLUMNS, compare, scene_values, weighted_median


def _suite_weights(suites: pd.Series) -> np.ndarray:
    counts = suites.map(suites.value_counts())
    return (1.0 / (counts * suites.nunique())).to_numpy(dtype=float)


def solved_table(df: pd.DataFrame) -> pd.DataFrame:
    """Per label: scenes, runs, the suite-weighted share of runs solved, scenes solved by at least one run, the
    share of claimed solutions the validator accepted, and the median and 95th percentile of the planning time
    pooled over all its runs (solved or not: the time to an answer; not weighted by suite)."""
    rows = []
    df = df[df["status"] != NOT_APPLICABLE]  # a run the planner cannot attempt by construction counts in no share
    for label, g in df.groupby("label", sort=True):
        per_scene = g.assign(ok=g["status"] == SOLVED).groupby(["suite", "scene"])["ok"].mean().reset_index()
        w = _suite_weights(per_scene["suite"])
        claimed = int((g["status"] == SOLVED).sum() + g["validator_rejected"].sum())
        rows.append({"planner": label, "scenes": len(per_scene), "runs": len(g),
                     "solved_%": 100.0 * float((per_scene["ok"] * w).sum()),
                     "scenes_solved": int((per_scene["ok"] > 0).sum()),
                     "valid_%_of_claimed": 100.0 * (g["status"] == SOLVED).sum() / claimed if claimed else math.nan,
                     "time_median_s": float(g["planning_time_s"].median()),
                     "time_p95_s": float(g["planning_time_s"].quantile(0.95))})
    return pd.DataFrame(rows).sort_values("solved_%", ascending=False, kind="stable").reset_index(drop=True)


def reference_table(df: pd.DataFrame, reference: str, boot: int = BOOTSTRAP) -> pd.DataFrame:
    """`reference` against every other label, paired (`paired.compare`), the most commonly solved first."""
    values = scene_values(df)
    others = [x for x in sorted(values["label"].unique()) if x != reference]
    rows = [compare(values, reference, b, boot) for b in others]
    out = pd.DataFrame(rows, columns=COLUMNS)
    return out.sort_values(["scenes", "planner_b"], ascending=[False, True], kind="stable").reset_index(drop=True)


def best_table(df: pd.DataFrame, best_length: dict[str, float], best_cost: dict[str, float],
               radius: dict[str, float]) -> pd.DataFrame:
    """Per label, over the scenes it solves that have a best-known length: ratios to best-known (see module)."""
    d = df[(df["status"] == SOLVED) & df["scene_sha"].isin(best_length)]
    d = d.assign(cost=d["length_m"] + d["scene_sha"].map(radius).astype(float) * d["cusps"].astype(float))
    rows = []
    for label, g in d.groupby("label", sort=True):
        per = g.groupby(["suite", "scene", "scene_sha"]).agg(length=("length_m", "median"), cost=("cost", "median"))
        per = per.reset_index()
        ratio = (per["length"] / per["scene_sha"].map(best_length)).to_numpy(dtype=float)
        cost_ratio = (per["cost"] / per["scene_sha"].map(best_cost)).to_numpy(dtype=float)
        w = _suite_weights(per["suite"])
        rows.append({"planner": label, "scenes": len(per),
                     "ratio_median": float(weighted_median(ratio[None], w)[0]) if len(per) else math.nan,
                     "within_1%": 100.0 * float(np.mean(ratio <= 1.01)) if len(per) else math.nan,
                     "within_3%": 100.0 * float(np.mean(ratio <= 1.03)) if len(per) else math.nan,
                     "ratio_max": float(ratio.max()) if len(per) else math.nan,
                     "cost_within_1%": 100.0 * float(np.nanmean(cost_ratio <= 1.01)) if len(per) else math.nan})
    cols = ["planner", "scenes", "ratio_median", "within_1%", "within_3%", "ratio_max", "cost_within_1%"]
    return pd.DataFrame(rows, columns=cols).sort_values("ratio_median", kind="stable").reset_index(drop=True)
