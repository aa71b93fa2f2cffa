"""The perf study's headline figures (`PerfSummary`, written as perf_summary.json and quoted by the README)
and the machine they were measured on."""

from __future__ import annotations

import dataclasses
import json
import math
import os
import platform
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from experiments.perf.ompl import ALWAYS_VALID, CHECKPOINTS, MODES
from experiments.perf.shortest_path import BRUTE, FULL, LAZY, PEER

# Fields with one value per map of the many-queries comparison; in the JSON, one key `<field>_at_<vertices>` each.
PER_MAP = ("many_queries_total_speedup", "many_queries_per_query_speedup")
_PER_MAP_KEY = re.compile(rf"({'|'.join(PER_MAP)})_at_(\d+)")


@dataclass(frozen=True)
class PerfSummary:
    """The figures of one perf study run. Speed-ups are the peer's time over ours (> 1: ours is faster);
    medians are over seeds, repeats or scenes as each measurement says.

    Attributes
    ----------
    machine : dict
        Python, CPU count and library versions (`machine()`).
    speedup_vs_extremitypathfinder_at_400, speedup_vs_brute_force_at_400, speedup_vs_own_full_graph_at_1000
        Shortest-path stage, build plus one query, on the map nearest that size (NaN: the peer was not run).
    largest_map_vertices, largest_map_total_s, largest_map_peak_mb
        Our lazy A* on the largest map: its size, median time and peak Python-side memory.
    max_length_rel_diff
        The largest relative difference of any method's path length from ours.
    star_paper_scenes_median_ms, star_random_scenes_median_ms
        The star planner's median time on the paper's suite and on the random suites.
    star_time_vs_vertices_exponent
        The fitted exponent of its time against obstacle vertices.
    checker_vectorised_poses_per_s, checker_single_poses_per_s
        Collision checker throughput.
    ompl_checker_share_median
        The share of OMPL's planning time in collision checking, batched motion checks.
    time_to_star_length_median_s, reached_star_length_fraction
        Per planner: median time to reach the star planner's length, and the fraction of runs that reached it.
    many_queries_total_speedup, many_queries_per_query_speedup
        Per map (by its vertex count): the peer's time over ours for prepare plus k queries, and per query.
    many_queries_max_length_rel_diff
        The largest relative difference of the two methods' lengths over all queries.
    star_median_ms_per_scene
        The star planner's median time per scene.
    ompl_checker_share_median_per_state, ompl_checker_share_median_batched
        The share of OMPL's planning time in collision checking, per motion check mode.
    ompl_motions_per_checker_s_median_per_state, ompl_motions_per_checker_s_median_batched
        Motions checked per second of checking.
    rrtstar_iterations_per_s_median_per_state, rrtstar_iterations_per_s_median_batched
        RRT* iterations per second.
    ompl_motions_per_s_ratio_batched_over_per_state
        The ratio of the two motions-per-second medians.
    ompl_length_median_at
        Per "planner mode (budget)" run: checkpoint ("0.1s", ...) -> median length reached.
    rrtstar_batched_3s_over_per_state_20s_length_median
        Batched RRT* at 3 s over per-state RRT* at the long budget (None: the long runs were not made; the
        JSON then has no such key).
    checker_pose_speedup_vs_shapely, checker_motion_in_shapely_poses
        Medians over `checker.SCENES` of the compiled checker's vectorised poses per second over the shapely
        reference's, and of a 3 m Reeds-Shepp motion check's time in vectorised shapely pose tests.
    ompl_checker_share_median_rrtstar_batched, ompl_checker_share_median_bitstar_batched
        The share of RRT*'s and of BIT*'s planning time in the batched collision checks.
    rrtstar_iterations_per_s_median_always_valid, rrtstar_always_valid_over_batched_iterations
        RRT* with always-true Python checks (`ompl.ALWAYS_VALID`): its iterations per second, and their ratio
        to the batched RRT*'s (the most a faster Python checker could still give).
    """

    machine: dict
    speedup_vs_extremitypathfinder_at_400: float
    speedup_vs_brute_force_at_400: float
    speedup_vs_own_full_graph_at_1000: float
    largest_map_vertices: int
    largest_map_total_s: float
    largest_map_peak_mb: float
    max_length_rel_diff: float
    star_paper_scenes_median_ms: float
    star_random_scenes_median_ms: float
    star_time_vs_vertices_exponent: float
    checker_vectorised_poses_per_s: float
    checker_single_poses_per_s: float
    ompl_checker_share_median: float
    time_to_star_length_median_s: Mapping[str, float]
    reached_star_length_fraction: Mapping[str, float]
    many_queries_total_speedup: Mapping[int, float]
    many_queries_per_query_speedup: Mapping[int, float]
    many_queries_max_length_rel_diff: float
    star_median_ms_per_scene: Mapping[str, float]
    ompl_checker_share_median_per_state: float
    ompl_motions_per_checker_s_median_per_state: float
    rrtstar_iterations_per_s_median_per_state: float
    ompl_checker_share_median_batched: float
    ompl_motions_per_checker_s_median_batched: float
    rrtstar_iterations_per_s_median_batched: float
    ompl_motions_per_s_ratio_batched_over_per_state: float
    ompl_length_median_at: Mapping[str, Mapping[str, float]]
    rrtstar_batched_3s_over_per_state_20s_length_median: float | None = None
    checker_pose_speedup_vs_shapely: float = math.nan
    checker_motion_in_shapely_poses: float = math.nan
    ompl_checker_share_median_rrtstar_batched: float = math.nan
    ompl_checker_share_median_bitstar_batched: float = math.nan
    rrtstar_iterations_per_s_median_always_valid: float = math.nan
    rrtstar_always_valid_over_batched_iterations: float = math.nan

    @classmethod
    def from_tables(cls, *, machine: dict, shortest_path: pd.DataFrame, many_queries: pd.DataFrame,
                    star_runs: pd.DataFrame, star_per_scene: pd.DataFrame, star_exponent: float, checker: dict,
                    ompl_share: pd.DataFrame, rrtstar_iterations: pd.DataFrame, anytime: pd.DataFrame,
                    time_to_quality: pd.DataFrame) -> PerfSummary:
        """The summary of one run's measurements.

        Parameters
        ----------
        machine : dict
            `machine()`.
        shortest_path, many_queries : pandas.DataFrame
            `shortest_path.shortest_path_stage`'s and `shortest_path.many_queries`' tables.
        star_runs, star_per_scene : pandas.DataFrame
            `star.star_stages`'s table and its per-scene medians (`star.stage_medians`).
        star_exponent : float
            `star.time_exponent`.
        checker : dict
            `checker.checker_throughput`.
        ompl_share, rrtstar_iterations, anytime : pandas.DataFrame
            The tables of `ompl.ompl_checker_share`, `ompl.rrtstar_iterations` and `ompl.anytime_lengths`.
        time_to_quality : pandas.DataFrame
            `quality.time_to_quality`'s table.

        Returns
        -------
        PerfSummary
        """
        sp, st, tq = shortest_path, star_runs, time_to_quality
        largest = sp[sp["method"] == LAZY]
        largest = largest[largest["vertices"] == largest["vertices"].max()]
        total, per_query = _query_speedups(many_queries)
        per_state, batched = (_mode_medians(ompl_share, rrtstar_iterations, mode) for mode in MODES)
        always = _mode_medians(ompl_share, rrtstar_iterations, ALWAYS_VALID)["iterations_per_s"]
        return cls(
            machine=machine,
            speedup_vs_extremitypathfinder_at_400=_speedup(sp, 400, PEER),
            speedup_vs_brute_force_at_400=_speedup(sp, 400, BRUTE),
            speedup_vs_own_full_graph_at_1000=_speedup(sp, 1000, FULL),
            largest_map_vertices=int(largest["vertices"].max()),
            largest_map_total_s=float(largest["total_s"].median()),
            largest_map_peak_mb=float(largest["peak_mb"].max()),
            max_length_rel_diff=float(sp["length_rel_diff"].max()),
            star_paper_scenes_median_ms=float(st[st["suite"] == "paper"]["total_ms"].median()),
            star_random_scenes_median_ms=float(st[st["suite"].str.startswith("random")]["total_ms"].median()),
            star_time_vs_vertices_exponent=star_exponent,
            checker_vectorised_poses_per_s=checker["vectorised_poses_per_s"],
            checker_single_poses_per_s=checker["single_poses_per_s"],
            ompl_checker_share_median=batched["share"],
            time_to_star_length_median_s={p: float(g["time_to_star_length_s"].median()) for p, g in
                                          tq.groupby("planner")},
            reached_star_length_fraction={p: float(g["time_to_star_length_s"].notna().mean()) for p, g in
                                          tq.groupby("planner")},
            many_queries_total_speedup=total,
            many_queries_per_query_speedup=per_query,
            many_queries_max_length_rel_diff=float(many_queries["max_length_rel_diff"].max()),
            star_median_ms_per_scene={r.scene: float(r.total_median_ms) for r in star_per_scene.itertuples()},
            ompl_checker_share_median_per_state=per_state["share"],
            ompl_motions_per_checker_s_median_per_state=per_state["motions_per_checker_s"],
            rrtstar_iterations_per_s_median_per_state=per_state["iterations_per_s"],
            ompl_checker_share_median_batched=batched["share"],
            ompl_motions_per_checker_s_median_batched=batched["motions_per_checker_s"],
            rrtstar_iterations_per_s_median_batched=batched["iterations_per_s"],
            ompl_motions_per_s_ratio_batched_over_per_state=(batched["motions_per_checker_s"]
                                                             / per_state["motions_per_checker_s"]),
            ompl_length_median_at=_anytime_medians(anytime),
            rrtstar_batched_3s_over_per_state_20s_length_median=_long_budget_ratio(anytime),
            checker_pose_speedup_vs_shapely=checker.get("pose_speedup_median", math.nan),
            checker_motion_in_shapely_poses=checker.get("motion_in_shapely_poses_median", math.nan),
            ompl_checker_share_median_rrtstar_batched=_planner_share(ompl_share, "ompl-rrtstar-rs"),
            ompl_checker_share_median_bitstar_batched=_planner_share(ompl_share, "ompl-bitstar-rs"),
            rrtstar_iterations_per_s_median_always_valid=always,
            rrtstar_always_valid_over_batched_iterations=always / batched["iterations_per_s"],
        )

    def to_json_dict(self) -> dict:
        """The JSON form: `dataclasses.asdict`, with each per-map field spread into one key per map
        (`many_queries_total_speedup_at_400`, ...) and fields that are None left out.

        Returns
        -------
        dict
        """
        out = {}
        for name, value in dataclasses.asdict(self).items():
            if name == PER_MAP[0]:
                for n in value:
                    out.update({f"{field}_at_{n}": getattr(self, field)[n] for field in PER_MAP})
            elif name not in PER_MAP and value is not None:
                out[name] = value
        return out

    def write(self, path: Path) -> Path:
        """Write `to_json_dict()` to `path` (indented JSON; NaN as NaN).

        Parameters
        ----------
        path : pathlib.Path

        Returns
        -------
        pathlib.Path
            `path`.
        """
        path.write_text(json.dumps(self.to_json_dict(), indent=1, default=float))
        return path

    @classmethod
    def from_json(cls, path: Path) -> PerfSummary:
        """The summary a run wrote to `path` (keys this class does not know are ignored).

        Parameters
        ----------
        path : pathlib.Path
            A perf_summary.json.

        Returns
        -------
        PerfSummary
        """
        data = json.loads(Path(path).read_text())
        known = {f.name for f in dataclasses.fields(cls)}
        kwargs: dict = {name: {} for name in PER_MAP}
        for key, value in data.items():
            m = _PER_MAP_KEY.fullmatch(key)
            if m:
                kwargs[m[1]][int(m[2])] = value
            elif key in known:
                kwargs[key] = value
        return cls(**kwargs)


def machine() -> dict:
    """Where the study ran: Python, the machine, CPU count and the versions of the libraries it measures.

    Returns
    -------
    dict
        python, machine, processor, cpus, numpy, shapely, pandas, matplotlib, starplanner, ompl,
        extremitypathfinder and numba (the last three "not installed" where they are not).
    """
    import importlib.metadata as md

    import matplotlib
    import shapely

    import starplanner

    info = {"python": platform.python_version(), "machine": platform.machine(), "processor": platform.processor(),
            "cpus": os.cpu_count(), "numpy": np.__version__, "shapely": shapely.__version__,
            "pandas": pd.__version__, "matplotlib": matplotlib.__version__, "starplanner": starplanner.__version__}
    for pkg in ("ompl", "extremitypathfinder", "numba"):
        try:
            info[pkg] = md.version(pkg)
        except md.PackageNotFoundError:
            info[pkg] = "not installed"
    return info


def _speedup(sp: pd.DataFrame, n_target: int, other: str) -> float:
    """`other`'s median time over our lazy A*'s on the map nearest `n_target` vertices (NaN: `other` never ran)."""
    piv = sp.pivot_table(index="vertices", columns="method", values="total_s", aggfunc="median")
    if other not in piv:
        return math.nan
    row = piv.iloc[(np.abs(piv.index - n_target)).argmin()]
    return float(row[other] / row[LAZY])


def _mode_medians(share: pd.DataFrame, iterations: pd.DataFrame, mode: str) -> dict[str, float]:
    """The medians over the OMPL runs with motion check `mode` (NaN: none) of share, motions_per_checker_s
    (`ompl.ompl_checker_share`) and iterations_per_s (`ompl.rrtstar_iterations`)."""

    def median(df: pd.DataFrame, col: str) -> float:
        df = df[df["motion_check"] == mode]
        return float(df[col].median()) if len(df) else math.nan

    return {"share": median(share, "share"), "motions_per_checker_s": median(share, "motions_per_checker_s"),
            "iterations_per_s": median(iterations, "iterations_per_s")}


def _planner_share(share: pd.DataFrame, planner: str) -> float:
    """The median share of `planner`'s batched runs' time in collision checking (NaN: none)."""
    df = share[(share["planner"] == planner) & (share["motion_check"] == "batched")]
    return float(df["share"].median()) if len(df) else math.nan


def _query_speedups(mq: pd.DataFrame) -> tuple[dict[int, float], dict[int, float]]:
    """Per map of the many-queries table: the peer's total time over ours, and its time per query over ours."""
    piv = mq.pivot_table(index="vertices", columns="method", values=["total_s", "per_query_ms"])
    total, per_query = {}, {}
    for n in piv.index:
        total[int(n)] = float(piv.loc[n, ("total_s", PEER)] / piv.loc[n, ("total_s", LAZY)])
        per_query[int(n)] = float(piv.loc[n, ("per_query_ms", PEER)] / piv.loc[n, ("per_query_ms", LAZY)])
    return total, per_query


def _anytime_medians(al: pd.DataFrame) -> dict[str, dict[str, float]]:
    """Per planner, mode and budget: checkpoint -> the median length reached there."""
    lengths = {}
    for (planner, mode, b), g in al.groupby(["planner", "motion_check", "budget_s"]):
        cols = [c for c in g.columns if c.startswith("length_at_")]
        lengths[f"{planner} {mode} ({b:g} s budget)"] = {c[len("length_at_"):]: float(g[c].median()) for c in cols}
    return lengths


def _long_budget_ratio(al: pd.DataFrame) -> float | None:
    """The median over scenes of batched RRT*'s length at 3 s over the long per-state run's final length (None:
    no run was longer than the last checkpoint)."""
    longer = al["budget_s"] > max(CHECKPOINTS)
    if not longer.any():
        return None
    long = al[longer].groupby("scene")[f"length_at_{al['budget_s'].max():g}s"]
    batched3 = al[(al["planner"] == "ompl-rrtstar-rs") & (al["motion_check"] == "batched")].groupby("scene")[
        "length_at_3s"]
    ratio = (batched3.median() / long.median()).dropna()
    return float(ratio.median()) if len(ratio) else math.nan
