"""The built-in study's own tables, beside the generic report (`starplanner.study.report`): `beyond`, the paper's
planner, its variants, star-plus and the strongest peers, suite by suite (the README quotes it)."""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from starplanner.planner import SOLVED
from starplanner.study import report as generic
from starplanner.tables import write_table

BEYOND_PLANNERS = ("star-paper", "star", "star-reverse", "star-plus", "hybrid-astar", "ompl-bitstar-rs",
                   "ompl-rrtstar-rs")


def beyond(df: pd.DataFrame, planners=BEYOND_PLANNERS) -> pd.DataFrame:
    """Per suite and over all suites: success, median length ratio and cusps, median and p95 planning time."""
    df = df[df["planner"].isin(planners)]
    pooled = df.assign(suite="all suites")
    rows = []
    for (suite, planner), g in pd.concat([df, pooled]).groupby(["suite", "planner"], sort=False):
        solved = g[g["status"] == SOLVED]
        rows.append({"suite": suite, "planner": planner, "runs": len(g),
                     "success_%": 100.0 * len(solved) / len(g),
                     "length_ratio_median": float(solved["length_ratio"].median()) if len(solved) else math.nan,
                     "cusps_median": float(solved["cusps"].astype(float).median()) if len(solved) else math.nan,
                     "time_median_s": float(g["planning_time"].median()),
                     "time_p95_s": float(g["planning_time"].quantile(0.95))})
    out = pd.DataFrame(rows)
    order = {p: i for i, p in enumerate(planners)}
    suites = [*sorted(set(df["suite"])), "all suites"]
    out["_s"] = out["suite"].map({s: i for i, s in enumerate(suites)})
    out["_p"] = out["planner"].map(order)
    return out.sort_values(["_s", "_p"]).drop(columns=["_s", "_p"]).reset_index(drop=True)



def report(df: pd.DataFrame, scenes: dict[str, dict], out: Path, max_scenes: int = 60) -> tuple[pd.DataFrame, list]:
    """The generic report and `beyond.md`."""
    summ, files = generic.report(df, scenes, out, max_scenes)
    files += write_table(beyond(generic.add_lower_bounds(df, scenes)), out, "beyond", floatfmt=".3g")
    return summ, files
