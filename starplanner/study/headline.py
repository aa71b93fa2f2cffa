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
from starplanner.study.paired import BOOTSTRAP, COLUMNS, TIE, compare, flag_few, scene_values, weighted_median


def seed_pairs_won(df: pd.DataFrame, a: str, b: str) -> float:
    """The share (%) of seed pairs on which `a` beats `b`: on each scene both solve, every solved run of `a`
    against every solved run of `b`, a win where a's length is more than `paired.TIE` shorter; the scene's share
    of won pairs, averaged with every suite weighing the same. NaN where no scene is solved by both."""
    solved = df[(df["status"] == SOLVED) & df["label"].isin([a, b])]
    shares, suites = [], []
    for (suite, _scene), g in solved.groupby(["suite", "scene"], sort=True):
        la = g.loc[g["label"] == a, "length_m"].to_numpy(dtype=float)
        lb = g.loc[g["label"] == b, "length_m"].to_numpy(dtype=float)
        if len(la) and len(lb):
            shares.append(float(np.mean(la[:, None] < lb[None, :] * (1 - TIE))))
            suites.append(suite)
    if not shares:
        return math.nan
    return 100.0 * float(np.dot(shares, _suite_weights(pd.Series(suites))))


def _suite_weights(suites: pd.Series) -> np.ndarray:
    counts = suites.map(suites.value_counts())
    return (1.0 / (counts * suites.nunique())).to_numpy(dtype=float)


def solved_table(df: pd.DataFrame) -> pd.DataFrame:
    """Per label: scenes, runs, the suite-weighted share of runs solved, the runs solved (a count, unweighted),
    scenes solved by at least one run, the
    share of claimed solutions the validator accepted, the median and 95th percentile of the planning time
    pooled over all its runs (solved or not: the time to an answer; not weighted by suite) and the median CPU
    time of the run's process beside it."""
    rows = []
    df = df[df["status"] != NOT_APPLICABLE]  # a run the planner cannot attempt by construction counts in no share
    for label, g in df.groupby("label", sort=True):
        per_scene = g.assign(ok=g["status"] == SOLVED).groupby(["suite", "scene"])["ok"].mean().reset_index()
        w = _suite_weights(per_scene["suite"])
        claimed = int((g["status"] == SOLVED).sum() + g["validator_rejected"].sum())
        rows.append({"planner": label, "scenes": len(per_scene), "runs": len(g),
                     "solved_%": 100.0 * float((per_scene["ok"] * w).sum()),
                     "runs_solved": int((g["status"] == SOLVED).sum()),
                     "scenes_solved": int((per_scene["ok"] > 0).sum()),
                     "valid_%_of_claimed": 100.0 * (g["status"] == SOLVED).sum() / claimed if claimed else math.nan,
                     "time_median_s": float(g["planning_time_s"].median()),
                     "time_p95_s": float(g["planning_time_s"].quantile(0.95)),
                     "cpu_median_s": float(g["cpu_time_s"].median()) if "cpu_time_s" in g else math.nan})
    return pd.DataFrame(rows).sort_values("solved_%", ascending=False, kind="stable").reset_index(drop=True)


def reference_table(df: pd.DataFrame, reference: str, boot: int = BOOTSTRAP) -> pd.DataFrame:
    """`reference` against every other label, paired (`paired.compare`), the most commonly solved first, with the
    spread across seeds beside the median (`seed_pairs_won`); `note` (`paired.flag_few`) flags a comparison on
    fewer than `FEW` common scenes."""
    values = scene_values(df)
    others = [x for x in sorted(values["label"].unique()) if x != reference]
    rows = [{**compare(values, reference, b, boot), "seed_pairs_won_%": seed_pairs_won(df, reference, b)}
            for b in others]
    out = flag_few(pd.DataFrame(rows, columns=[*COLUMNS, "seed_pairs_won_%"]))
    return out.sort_values(["scenes", "planner_b"], ascending=[False, True], kind="stable").reset_index(drop=True)


def independent_lengths(runs: pd.DataFrame) -> dict[str, float]:
    """{scene hash: the shortest validated length} of a runs table (the independent reference's runs)."""
    solved = runs[runs["status"] == SOLVED]
    return {str(k): float(v) for k, v in solved.groupby("scene_sha")["length_m"].min().items()}


def _bounds(df: pd.DataFrame) -> pd.Series:
    """Each scene's lower bound (`lower_bound_m`) by scene hash; empty where the table has none."""
    if "lower_bound_m" not in df:
        return pd.Series(dtype=float)
    return df.drop_duplicates("scene_sha").set_index("scene_sha")["lower_bound_m"].astype(float)


def bound_gap(df: pd.DataFrame, best_length: dict[str, float]) -> str:
    """One sentence: the certified gap, best-known length over the scene's lower bound (`lower_bound_m`), over the
    scenes of `df` that have both."""
    gap = np.array([best_length[k] / b for k, b in _bounds(df).items() if k in best_length and b > 0])
    if not len(gap):
        return "No scene has both a best-known length and a lower bound."
    return (f"Certified gap, best-known length over the lower bound (`starplanner.lower_bound`), on {len(gap)} "
            f"scenes: median {np.median(gap):.3g}, max {gap.max():.3g} (the optimum lies between the two).")


def _wmedian(ratio: pd.Series, suites: pd.Series) -> float:
    """The suite-weighted median of `ratio` (NaN where empty)."""
    if not len(ratio):
        return math.nan
    return float(weighted_median(ratio.to_numpy(dtype=float)[None], _suite_weights(suites.reset_index(drop=True)))[0])


def best_table(df: pd.DataFrame, best_length: dict[str, float], best_cost: dict[str, float],
               radius: dict[str, float], independent: dict[str, float] | None = None) -> pd.DataFrame:
    """Per label, over the scenes it solves that have a best-known length: ratios to best-known (see module);
    `bound_ratio_median` its lengths over the scenes' lower bounds; with `independent` (scene hash -> the shortest
    length of planners sharing no code with star-plus), `indep_scenes` and `indep_ratio_median`, its lengths
    over those on the scenes the reference solved."""
    bound = _bounds(df)
    d = df[(df["status"] == SOLVED) & df["scene_sha"].isin(best_length)]
    d = d.assign(cost=d["length_m"] + d["scene_sha"].map(radius).astype(float) * d["cusps"].astype(float))
    rows = []
    for label, g in d.groupby("label", sort=True):
        per = g.groupby(["suite", "scene", "scene_sha"]).agg(length=("length_m", "median"), cost=("cost", "median"))
        per = per.reset_index()
        ratio = (per["length"] / per["scene_sha"].map(best_length).astype(float)).to_numpy(dtype=float)
        cost_ratio = (per["cost"] / per["scene_sha"].map(best_cost).astype(float)).to_numpy(dtype=float)
        w = _suite_weights(per["suite"])
        rows.append({"planner": label, "scenes": len(per),
                     "ratio_median": float(weighted_median(ratio[None], w)[0]) if len(per) else math.nan,
                     "within_1%": 100.0 * float(np.mean(ratio <= 1.01)) if len(per) else math.nan,
                     "within_3%": 100.0 * float(np.mean(ratio <= 1.03)) if len(per) else math.nan,
                     "ratio_max": float(ratio.max()) if len(per) else math.nan,
                     "cost_within_1%": 100.0 * float(np.nanmean(cost_ratio <= 1.01)) if len(per) else math.nan,
                     "bound_ratio_median": _wmedian(per["length"] / per["scene_sha"].map(bound).astype(float),
                                                    per["suite"])})
        if independent is not None:
            ind = per[per["scene_sha"].isin(independent)]
            rows[-1].update(indep_scenes=len(ind),
                            indep_ratio_median=_wmedian(ind["length"] / ind["scene_sha"].map(independent).astype(float),
                                                        ind["suite"]))
    cols = ["planner", "scenes", "ratio_median", "within_1%", "within_3%", "ratio_max", "cost_within_1%",
            "bound_ratio_median", *(["indep_scenes", "indep_ratio_median"] if independent is not None else [])]
    return pd.DataFrame(rows, columns=cols).sort_values("ratio_median", kind="stable").reset_index(drop=True)


def concurrency(df: pd.DataFrame) -> str:
    """One sentence: how many runs shared how many cores while these were timed (the runs' `workers`, `cores`,
    `cpu_model`), and the CPU time against the wall clock (a run starved of its core shows CPU well below)."""
    if "workers" not in df or df["workers"].isna().all():
        return "Timings: the runs do not record how many ran at once."
    w = sorted({int(x) for x in df["workers"].dropna()})
    c = sorted({int(x) for x in df["cores"].dropna()}) if "cores" in df else []
    cpu = sorted(set(df["cpu_model"].dropna())) if "cpu_model" in df else []
    ratio = ""
    if "cpu_time_s" in df and df["cpu_time_s"].notna().any():
        t = df[df["planning_time_s"] > 0.1]
        if len(t):
            r = t["cpu_time_s"] / t["wall_time_s"]
            ratio = (f"; over runs longer than 0.1 s, CPU time / wall clock median {float(r.median()):.2f}, "
                     f"below 0.8 (a run that lost a fifth of its core) in {100.0 * float((r < 0.8).mean()):.0f}%")
    return (f"Timings (wall clock, `planning_time_s`): {' or '.join(map(str, w))} runs at once on "
            f"{' or '.join(map(str, c)) or '?'} cores" + (f" ({'; '.join(cpu)})" if cpu else "") + ratio + ".")
