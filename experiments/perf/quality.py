"""Time to equal quality: how long RRT*, Informed RRT*, BIT* and Hybrid A* need to reach a path as short as the
star planner's."""

from __future__ import annotations

import math

import pandas as pd

from experiments.perf.maps import fresh_world, scene_pool
from experiments.perf.ompl import ANYTIME_SCENES

ANYTIME_PLANNERS = ("ompl-rrtstar-rs", "ompl-informedrrtstar-rs", "ompl-bitstar-rs")


def time_to_quality(scenes=ANYTIME_SCENES, budget=10.0, seeds=(0, 1)) -> pd.DataFrame:
    """How long each anytime planner needs to reach the star planner's path length (or its best in `budget`).

    Parameters
    ----------
    scenes : iterable of str
        Names in `maps.scene_pool`.
    budget : float
        Time limit of each run (s).
    seeds : iterable of int
        Seeds of the OMPL planners (the star planner and Hybrid A* are deterministic: one run each).

    Returns
    -------
    pandas.DataFrame
        One row per run: scene, planner, seed, time_to_star_length_s (NaN: not reached), best_length and
        star_length.
    """
    from starplanner import get_planner

    pool = scene_pool()
    rows = []
    for sname in scenes:
        s = pool[sname]
        star = get_planner("star").plan(s)
        target = star.path.length if star.solved else math.inf
        rows.append({"scene": sname, "planner": "star", "seed": 0, "time_to_star_length_s": star.planning_time,
                     "best_length": target, "star_length": target})
        h = get_planner("hybrid-astar").plan(s, time_limit=budget)  # deterministic: one run
        rows.append({"scene": sname, "planner": "hybrid-astar", "seed": 0,
                     "time_to_star_length_s": h.planning_time if h.solved and h.path.length <= target else math.nan,
                     "best_length": h.path.length if h.solved else math.nan, "star_length": target})
        for name in ANYTIME_PLANNERS:
            for seed in seeds:
                r = get_planner(name).plan(fresh_world(s), seed=seed, time_limit=budget)
                conv = r.artefacts.get("convergence") or []
                hit = next((t for t, c in conv if c <= target + 1e-9), math.nan)
                rows.append({"scene": sname, "planner": name, "seed": seed, "time_to_star_length_s": hit,
                             "best_length": min((c for _, c in conv), default=math.nan), "star_length": target})
    return pd.DataFrame(rows)
