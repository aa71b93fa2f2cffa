"""Paired statistics of a study: every pair of planners compared scene by scene on the scenes both solve.

A planner's value on a scene is the median over its solved runs (its seeds) of the path length, and the median
planning time of those runs. For planners a and b, on the scenes both solve: a *wins* where its length is more
than `TIE` (0.5%) shorter, *ties* within it, *loses* otherwise; the *paired ratio* is a's length over b's on
each scene, summarised by its median with every suite weighted equally (each scene of a suite with n common
scenes weighs 1 / n, divided by the number of suites), and a 95% interval from a bootstrap that resamples the
scenes within each suite (stratified, `BOOTSTRAP` resamples, a fixed seed so the table is reproducible). The
same for the planning-time ratio. Unpaired medians (each planner over its own solved set) are not reported.
"""

from __future__ import annotations

import math
from itertools import permutations

import numpy as np
import pandas as pd

from starplanner.planner import NOT_APPLICABLE, SOLVED

TIE = 0.005
BOOTSTRAP = 2000
FEW = 5  # common scenes below which a paired interval is flagged (`flag_few`)
SEED = 20261218
COLUMNS = ["planner_a", "planner_b", "scenes", "suites", "wins", "ties", "losses", "median_ratio", "ci_low",
           "ci_high", "time_median_ratio", "time_ci_low", "time_ci_high"]


def scene_values(df: pd.DataFrame) -> pd.DataFrame:
    """One row per (label, suite, scene): `length` (median over the solved runs; NaN where none solved), `time`
    (median planning time of the solved runs), `runs` and `solved` (counts)."""
    df = df[df["status"] != NOT_APPLICABLE]  # not attempted by construction: no value, no run
    label = df["label"] if "label" in df else df["planner"]
    d = df.assign(label=label, ok=df["status"] == SOLVED)
    solved = d[d["ok"]]
    base = d.groupby(["label", "suite", "scene"], sort=True).agg(runs=("ok", "size"), solved=("ok", "sum"))
    vals = solved.groupby(["label", "suite", "scene"], sort=True).agg(length=("length_m", "median"),
                                                                      time=("planning_time_s", "median"))
    return base.join(vals).reset_index()


def weighted_median(values: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """The weighted median of each row of `values` (B, n) with the same `weights` (n,) for every row (the midpoint
    of the two middle values where the cumulative weight reaches exactly one half)."""
    values = np.atleast_2d(values)
    order = np.argsort(values, axis=1, kind="stable")
    v = np.take_along_axis(values, order, axis=1)
    w = weights[order]
    cum = np.cumsum(w, axis=1) / w.sum(axis=1, keepdims=True)
    i = np.argmax(cum >= 0.5 - 1e-12, axis=1)
    rows = np.arange(len(v))
    exact = np.isclose(cum[rows, i], 0.5, rtol=0, atol=1e-12) & (i + 1 < v.shape[1])
    j = np.minimum(i + 1, v.shape[1] - 1)
    return np.where(exact, 0.5 * (v[rows, i] + v[rows, j]), v[rows, i])


def _summary(ratio: np.ndarray, suites: np.ndarray, rng: np.random.Generator, boot: int) -> tuple[float, ...]:
    """Suite-weighted median of `ratio` and its stratified-bootstrap 95% interval."""
    groups = [np.flatnonzero(suites == s) for s in np.unique(suites)]
    weights = np.empty(len(ratio))
    for g in groups:
        weights[g] = 1.0 / (len(g) * len(groups))
    order = np.concatenate(groups)
    r, w = ratio[order], weights[order]
    med = float(weighted_median(r[None], w)[0])
    if boot <= 0:
        return med, math.nan, math.nan
    # resample within each suite, keeping its size: every drawn scene keeps its suite's weight
    starts = np.cumsum([0] + [len(g) for g in groups[:-1]])
    draws = np.concatenate([s + rng.integers(0, len(g), size=(boot, len(g))) for s, g in zip(starts, groups,
                                                                                               strict=True)], axis=1)
    meds = weighted_median(r[draws], w)
    lo, hi = np.percentile(meds, [2.5, 97.5])
    return med, float(lo), float(hi)


def compare(values: pd.DataFrame, a: str, b: str, boot: int = BOOTSTRAP, seed: int = SEED) -> dict:
    """The paired comparison of labels `a` and `b` on the scenes both solve (see the module's docstring)."""
    va = values[values["label"] == a].set_index(["suite", "scene"])
    vb = values[values["label"] == b].set_index(["suite", "scene"])
    both = va[["length", "time"]].join(vb[["length", "time"]], suffixes=("_a", "_b"), how="inner").dropna()
    row = {"planner_a": a, "planner_b": b, "scenes": len(both), "suites": both.index.get_level_values(0).nunique()}
    if not len(both):
        return {**row, **dict.fromkeys(COLUMNS[4:], math.nan), "wins": 0, "ties": 0, "losses": 0}
    ratio = (both["length_a"] / both["length_b"]).to_numpy()
    suites = both.index.get_level_values(0).to_numpy()
    row.update(wins=int((ratio < 1 - TIE).sum()), ties=int((abs(ratio - 1) <= TIE).sum()),
               losses=int((ratio > 1 + TIE).sum()))
    rng = np.random.default_rng(seed)
    row["median_ratio"], row["ci_low"], row["ci_high"] = _summary(ratio, suites, rng, boot)
    t = (both["time_a"].clip(lower=1e-6) / both["time_b"].clip(lower=1e-6)).to_numpy()
    row["time_median_ratio"], row["time_ci_low"], row["time_ci_high"] = _summary(t, suites, rng, boot)
    return row


def paired_table(df: pd.DataFrame, labels: list[str] | None = None, suites: list[str] | None = None,
                 boot: int = BOOTSTRAP) -> pd.DataFrame:
    """Every ordered pair of labels (a, b), a != b, compared on the scenes of `suites` (default all) that both
    solve: the table `paired.csv` holds (`COLUMNS`)."""
    values = scene_values(df if suites is None else df[df["suite"].isin(suites)])
    labels = labels or sorted(values["label"].unique())
    rows = [compare(values, a, b, boot) for a, b in permutations(labels, 2)]
    return flag_few(pd.DataFrame(rows, columns=COLUMNS))


def flag_few(table: pd.DataFrame) -> pd.DataFrame:
    """`table` with a `note` column flagging each comparison on fewer than `FEW` common scenes (`scenes`): its
    bootstrap interval is then little more than the scenes themselves."""
    return table.assign(note=np.where(table["scenes"] < FEW, f"n < {FEW}: interval unreliable", ""))
