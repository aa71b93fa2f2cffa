"""OMPL's motion checks, per-state (OMPL's discrete checks of a grown footprint) against batched (one compiled
sweep per motion, starplanner.motion), in one run: the share of planning time in collision checking (timers inside
the planner's own callbacks, nothing monkeypatched), motions checked per second, RRT* iterations per second beside
the same planner with always-true Python checks (the ceiling any Python checker can reach), and the length RRT*
and BIT* reach at 0.1 / 0.3 / 1 / 3 s; and a per-state RRT* given 20 s as the target a batched one given 3 s should
reach."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from experiments.perf.maps import fresh_world, scene_by_name, scene_pool

MODES = ("per-state", "batched")
ALWAYS_VALID = "always-valid"  # the peer of `rrtstar_iterations`: the same planner, every check a Python True
CHECKPOINTS = (0.1, 0.3, 1.0, 3.0)
ANYTIME_SCENES = ("three-polygons", "medium-0", "dense-0", "warehouse-1")


def ompl_checker_share(budget=1.0, repeat=3, scene_name="medium-0") -> pd.DataFrame:
    """Per-state against batched motion checks in one run, for RRT*, BIT* and RRT-Connect (Reeds-Shepp).

    The share of the planners' solve time spent in collision checking comes from timers inside the planner's
    own callbacks (stats `collision_check_s`); motions checked per second from the batched motion check's own
    count and time, or OMPL's motion validator's count over the time in the state callback (per-state).

    Parameters
    ----------
    budget : float
        Time limit of each run (s).
    repeat : int
        Seeds per planner and mode.
    scene_name : str
        A scene of the random-medium suite.

    Returns
    -------
    pandas.DataFrame
        One row per run: planner, motion_check, seed, status, ompl_s, checker_s, share, motions, states and
        motions_per_checker_s.
    """
    from starplanner import get_planner

    s = scene_by_name("random-medium", scene_name)
    rows = []
    for name in ("ompl-rrtstar-rs", "ompl-bitstar-rs", "ompl-rrtconnect-rs"):
        for mode in MODES:
            for seed in range(repeat):
                r = get_planner(name, motion_check=mode).plan(fresh_world(s), seed=seed, time_limit=budget)
                st = r.stats
                motions = st.get("motions", st.get("ompl_checked_motions", math.nan))
                rows.append({"planner": name, "motion_check": mode, "seed": seed, "status": r.status,
                             "ompl_s": st.get("ompl_time", math.nan), "checker_s": st.get("collision_check_s"),
                             "share": st.get("collision_check_s", math.nan) / st.get("ompl_time", math.nan),
                             "motions": motions, "states": st.get("states_checked"),
                             "motions_per_checker_s": motions / st["collision_check_s"]
                             if st.get("collision_check_s") else math.nan})
    return pd.DataFrame(rows)


def _always_valid_planner(**params):
    """RRT* (Reeds-Shepp) exactly as the registry builds it, with the state and motion checks replaced by Python
    callbacks that return True at once: the most iterations per second any Python checker can give it."""
    from ompl import base as ob

    from starplanner.registry import planner_factory

    base = planner_factory("ompl-rrtstar-rs")

    class AlwaysValid(ob.MotionValidator):
        def checkMotion(self, s1, s2, lastValid=None):  # noqa: N802 (OMPL's name)
            return True

    class AlwaysValidRRTstar(base):
        def _problem(self, scene, stop):
            prob = super()._problem(scene, stop)
            prob.ss.setStateValidityChecker(lambda state: True)
            prob.validator = AlwaysValid(prob.si)
            prob.si.setMotionValidator(prob.validator)
            return prob

    return AlwaysValidRRTstar(**params)


def rrtstar_iterations(budget=1.0, repeat=3, scene_name="medium-0") -> pd.DataFrame:
    """RRT* iterations per second under a time budget: per-state, batched, and the same planner with every check
    an always-true Python callback (`ALWAYS_VALID`, the ceiling of a Python checker), one after the other.

    Iterations are termination-condition polls, one per iteration of RRT*'s main loop.

    Parameters
    ----------
    budget : float
        Time limit of each run (s).
    repeat : int
        Seeds per mode.
    scene_name : str
        A scene of the random-medium suite.

    Returns
    -------
    pandas.DataFrame
        One row per run: motion_check (or ALWAYS_VALID), seed, iterations, ompl_s and iterations_per_s.
    """
    from starplanner import get_planner

    s = scene_by_name("random-medium", scene_name)
    rows = []
    for mode in (*MODES, ALWAYS_VALID):
        for seed in range(repeat):
            planner = _always_valid_planner(iterations=10**9) if mode == ALWAYS_VALID else get_planner(
                "ompl-rrtstar-rs", motion_check=mode, iterations=10**9)
            r = planner.plan(fresh_world(s), seed=seed, time_limit=budget)
            rows.append({"motion_check": mode, "seed": seed, "iterations": r.stats.get("iterations"),
                         "ompl_s": r.stats.get("ompl_time"),
                         "iterations_per_s": r.stats.get("iterations", 0) / r.stats.get("ompl_time", math.nan)})
    return pd.DataFrame(rows)


def anytime_lengths(scenes=ANYTIME_SCENES, seeds=(0, 1), checkpoints=CHECKPOINTS,
                    long_budget: float | None = 20.0) -> pd.DataFrame:
    """The length RRT* and BIT* (Reeds-Shepp) have reached at each checkpoint, per-state and batched, in one run.

    Parameters
    ----------
    scenes : iterable of str
        Names in `maps.scene_pool`.
    seeds : iterable of int
        Seeds per planner, mode and scene.
    checkpoints : tuple of float
        The times (s) at which the best length so far is read; the last is the runs' budget.
    long_budget : float, optional
        If given, also a per-state RRT* given that long (the length a batched RRT* at the last checkpoint is
        compared with).

    Returns
    -------
    pandas.DataFrame
        One row per run: scene, planner, motion_check, budget_s, seed and `length_at_<t>s` per checkpoint (and
        at the run's budget); NaN before the first solution.
    """
    from starplanner import get_planner

    pool = scene_pool()
    budget = max(checkpoints)
    rows = []
    for sname in scenes:
        s = pool[sname]
        runs = [(n, m, budget) for n in ("ompl-rrtstar-rs", "ompl-bitstar-rs") for m in MODES]
        if long_budget:
            runs.append(("ompl-rrtstar-rs", "per-state", long_budget))
        for name, mode, b in runs:
            for seed in seeds:
                r = get_planner(name, motion_check=mode).plan(
                    fresh_world(s), seed=seed, time_limit=b)
                conv = r.artefacts.get("convergence") or []
                row = {"scene": sname, "planner": name, "motion_check": mode, "budget_s": b, "seed": seed}
                for t in checkpoints + ((b,) if b not in checkpoints else ()):
                    row[f"length_at_{t:g}s"] = min((c for tt, c in conv if tt <= t), default=math.nan)
                rows.append(row)
    return pd.DataFrame(rows)


def plot_anytime_lengths(al: pd.DataFrame, out: Path) -> list[Path]:
    """`out/ompl_anytime_lengths.png`: one panel per scene, the median length reached against time.

    Parameters
    ----------
    al : pandas.DataFrame
        `anytime_lengths`'s table.
    out : pathlib.Path
        The folder.

    Returns
    -------
    list of pathlib.Path
        The file written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    from starplanner.plot import plain_log_axis, planner_color

    cols = [c for c in al.columns if c.startswith("length_at_")]
    ts = [float(c[len("length_at_"):-1]) for c in cols]
    scenes = list(dict.fromkeys(al["scene"]))
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.5 * len(scenes), 4.3), squeeze=False, layout="constrained")
    shown = {}
    for ax, sc in zip(axes[0], scenes, strict=True):
        g = al[al["scene"] == sc]
        for (planner, mode, b), gg in g.groupby(["planner", "motion_check", "budget_s"]):
            m = gg[cols].median()
            keep = [(t, v) for t, v in zip(ts, m.values, strict=True) if t <= b and np.isfinite(v)]
            if not keep:
                continue
            long = b > max(CHECKPOINTS)
            style = {"color": planner_color(planner), "marker": "o" if mode == "batched" else "s",
                     "ls": "-" if mode == "batched" else ":" if long else "--", "mfc": "white" if long else None}
            ax.semilogx(*zip(*keep, strict=True), **style)
            label = f"{planner.split('-')[1]}, {mode} checks" + (f", {b:g} s budget" if long else "")
            shown.setdefault(label, Line2D([], [], label=label, **style))
        ax.set_title(sc)
        ax.set_xlabel("planning time (s)")
        ax.grid(alpha=0.3, which="both")
        plain_log_axis(ax, "x")
    axes[0][0].set_ylabel("path length reached (m), median over seeds")
    fig.legend(handles=list(shown.values()), loc="outside lower center", ncol=len(shown), fontsize=9, frameon=False)
    f = out / "ompl_anytime_lengths.png"
    fig.savefig(f, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return [f]
