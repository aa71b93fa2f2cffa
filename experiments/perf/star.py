"""The star planner end to end: its time split by stage on the comparison suites (per suite and per scene, since
a suite's median pools scenes of very different sizes), and its time against the number of obstacle vertices
(for the fitted exponent)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from experiments.perf.maps import vertex_count
from starplanner.planner import SOLVED
from starplanner.tables import save_figure

SUITES = ("paper", "random-medium", "random-dense", "nonconvex", "warehouse")


def star_stages(suite_names=SUITES, n=3, repeat=5) -> pd.DataFrame:
    """The star planner on the first `n` scenes of each suite, `repeat` times each, with its stage timings.

    Parameters
    ----------
    suite_names : iterable of str
        Suites of `starplanner.suites.builtin`.
    n : int
        Scenes per suite.
    repeat : int
        Runs per scene.

    Returns
    -------
    pandas.DataFrame
        One row per run: suite, scene, vertices, status, total_ms and one `<stage>_ms` column per stage.
    """
    from starplanner import get_planner
    from starplanner.suites import suite

    rows = []
    for name in suite_names:
        for s in suite(name, n):
            nv = vertex_count(s.obstacles)
            for _ in range(repeat):
                r = get_planner("star").plan(s)
                t = r.artefacts["star"].timings
                rows.append({"suite": name, "scene": s.name, "vertices": nv, "status": r.status,
                             "total_ms": 1e3 * r.planning_time,
                             **{f"{k}_ms": 1e3 * v for k, v in t.items()}})
    return pd.DataFrame(rows)


def stage_medians(st: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """`star_stages`'s runs summarised per suite (pooled over its scenes) and per scene.

    Parameters
    ----------
    st : pandas.DataFrame
        `star_stages`'s table.

    Returns
    -------
    per_suite : pandas.DataFrame
        suite, total_median_ms, total_p95_ms and each stage's `<stage>_ms_median`.
    per_scene : pandas.DataFrame
        suite, scene, vertices, total_median_ms, total_min_ms, total_max_ms and repeats.
    """
    per_suite = st.groupby("suite").agg(
        total_median_ms=("total_ms", "median"), total_p95_ms=("total_ms", lambda x: x.quantile(0.95)),
        **{f"{c}_median": (c, "median") for c in st.columns if c.endswith("_ms") and c != "total_ms"}).reset_index()
    per_scene = st.groupby(["suite", "scene", "vertices"]).agg(
        total_median_ms=("total_ms", "median"), total_min_ms=("total_ms", "min"),
        total_max_ms=("total_ms", "max"), repeats=("total_ms", "size")).reset_index()
    return per_suite, per_scene


def random_scene_timings(n_vertices=(23, 60, 120, 240), n=8) -> pd.DataFrame:
    """Star planner time against the number of obstacle vertices, on random scenes of growing size.

    Parameters
    ----------
    n_vertices : iterable of int
        The scenes' vertex counts aimed at.
    n : int
        Scenes per target.

    Returns
    -------
    pandas.DataFrame
        One row per scene: target, vertices, status and ms (the best of 3 runs).
    """
    from starplanner import get_planner
    from starplanner.suites.generators import random_scene

    rows = []
    for target in n_vertices:
        k = 0
        seed = 0
        while k < n and seed < 500:
            s = random_scene(10_000 + seed, n_obstacles=max(2, target // 6), nonconvex=0.0, vertices=8,
                             size=30.0 * math.sqrt(max(1, target / 40)))
            seed += 1
            nv = vertex_count(s.obstacles)
            r = min((get_planner("star").plan(s) for _ in range(3)), key=lambda r: r.planning_time)
            rows.append({"target": target, "vertices": nv, "status": r.status, "ms": 1e3 * r.planning_time})
            k += 1
    return pd.DataFrame(rows)


def time_exponent(rt: pd.DataFrame) -> float:
    """The exponent of a power law fitted to the solved runs' time against vertices (NaN under 3 solved runs).

    Parameters
    ----------
    rt : pandas.DataFrame
        `random_scene_timings`'s table.

    Returns
    -------
    float
        The slope of log(ms) against log(vertices).

    Examples
    --------
    >>> rt = pd.DataFrame({"vertices": [10, 100, 1000], "ms": [1.0, 10.0, 100.0], "status": [SOLVED] * 3})
    >>> round(time_exponent(rt), 6)
    1.0
    """
    ok = rt[rt["status"] == SOLVED]
    return float(np.polyfit(np.log(ok["vertices"]), np.log(ok["ms"]), 1)[0]) if len(ok) > 2 else math.nan


def plot_time_against_size(rt: pd.DataFrame, out: Path) -> list[Path]:
    """`out/star_vs_vertices.png`: the solved runs' time against vertices, log-log.

    Parameters
    ----------
    rt : pandas.DataFrame
        `random_scene_timings`'s table.
    out : pathlib.Path
        The folder.

    Returns
    -------
    list of pathlib.Path
        The file written.
    """
    import matplotlib.pyplot as plt

    from starplanner.plot import plain_log_axis, planner_color

    fig, ax = plt.subplots(figsize=(6.5, 4.5), layout="constrained")
    ok = rt[rt["status"] == SOLVED]
    ax.loglog(ok["vertices"], ok["ms"], "o", alpha=0.6, color=planner_color("star"))
    ax.set_xlabel("obstacle vertices in the scene")
    ax.set_ylabel("star planner time (ms), one point a solved scene")
    ax.set_title("star planner: time against map size")
    ax.grid(alpha=0.3, which="both")
    plain_log_axis(ax)
    return save_figure(fig, out, "star_vs_vertices", dpi=120)
