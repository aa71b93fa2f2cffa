"""`run_perf`: every measurement of the perf study in turn, its tables and plots, and perf_summary.json."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pandas as pd

from experiments.perf.checker import checker_throughput
from experiments.perf.maps import require_peer
from experiments.perf.ompl import (
    ANYTIME_SCENES,
    CHECKPOINTS,
    anytime_lengths,
    ompl_checker_share,
    plot_anytime_lengths,
    rrtstar_iterations,
)
from experiments.perf.quality import time_to_quality
from experiments.perf.shortest_path import many_queries, plot_shortest_path_stage, shortest_path_stage
from experiments.perf.star import (
    plot_time_against_size,
    random_scene_timings,
    stage_medians,
    star_stages,
    time_exponent,
)
from experiments.perf.summary import PerfSummary, machine
from starplanner.tables import markdown_table


def say(msg: str) -> None:
    """Progress on stderr, prefixed "perf:".

    Parameters
    ----------
    msg : str
        What the study is about to measure.
    """
    print(f"perf: {msg}", file=sys.stderr, flush=True)


def write_tables(df: pd.DataFrame, out: Path, name: str, md: pd.DataFrame | None = None, digits: int = 4
                 ) -> list[Path]:
    """`out/name.csv` (the whole table) and `out/name.md` (`md`, or the table, rounded to `digits`).

    Parameters
    ----------
    df : pandas.DataFrame
        The table, written in full precision.
    out : pathlib.Path
        The folder.
    name : str
        The files' stem.
    md : pandas.DataFrame, optional
        What the markdown shows instead of `df` (a summary of it).
    digits : int
        Decimals kept in the markdown (before formatting to 4 significant digits).

    Returns
    -------
    list of pathlib.Path
        The two files.
    """
    df.to_csv(out / f"{name}.csv", index=False)
    (out / f"{name}.md").write_text(markdown_table((md if md is not None else df).round(digits), ".4g"))
    return [out / f"{name}.csv", out / f"{name}.md"]


def _star_files(st: pd.DataFrame, rt: pd.DataFrame, out: Path) -> tuple[pd.DataFrame, list[Path]]:
    """star_stages.csv/.md (per suite and per scene) and star_vs_vertices.csv; returns the per-scene medians."""
    st.to_csv(out / "star_stages.csv", index=False)
    per_suite, per_scene = stage_medians(st)
    (out / "star_stages.md").write_text("Per suite (pooled over its scenes):\n\n"
                                        + markdown_table(per_suite.round(3), ".4g")
                                        + "\n\nPer scene (median of the repeats):\n\n"
                                        + markdown_table(per_scene.round(3), ".4g"))
    rt.to_csv(out / "star_vs_vertices.csv", index=False)
    return per_scene, [out / "star_stages.csv", out / "star_stages.md", out / "star_vs_vertices.csv"]


def run_perf(out: Path, quick: bool = False, sizes: tuple[int, ...] | None = None,
             seeds: tuple[int, ...] | None = None) -> list[Path]:
    """The whole perf study into `out`: tables (CSV + markdown), plots and perf_summary.json.

    Parameters
    ----------
    out : pathlib.Path
        The folder (created).
    quick : bool
        Small sizes, few repeats and short budgets (a few minutes, what the tests run).
    sizes, seeds : tuple of int, optional
        Narrow the maps of the shortest-path stage (its largest maps take most of the time on a busy machine).

    Returns
    -------
    list of pathlib.Path
        Every file written.

    Raises
    ------
    SystemExit
        With status 2 before anything runs when the peer extremitypathfinder cannot be imported (a study
        without its peer is not this study).
    """
    require_peer()
    out.mkdir(parents=True, exist_ok=True)
    load_before = os.getloadavg()[0]  # what else was running: the perf study measures one thing at a time
    sizes = sizes or ((50, 100, 200, 400) if quick else (50, 100, 200, 400, 1000, 2000, 5000, 10000))
    anytime_scenes = ("three-polygons",) if quick else ANYTIME_SCENES
    say("shortest-path stage, build plus one query")
    sp = shortest_path_stage(sizes, seeds=seeds or ((0,) if quick else (0, 1)))
    files = write_tables(sp, out, "shortest_path_stage", digits=6)
    say("shortest-path stage, prepare once and query k = 20 times")
    mq = many_queries((100, 400) if quick else (100, 400, 1000), k=5 if quick else 20)
    files += write_tables(mq, out, "many_queries")
    say("star planner stages")
    st = star_stages(n=1 if quick else 3, repeat=2 if quick else 5)
    say("star planner time against map size")
    rt = random_scene_timings(n_vertices=(23, 60) if quick else (23, 60, 120, 240, 480), n=3 if quick else 8)
    per_scene, star_files = _star_files(st, rt, out)
    files += star_files
    say("checker throughput")
    ct = checker_throughput(5000 if quick else 50000, repeat=3 if quick else 7)
    files += write_tables(ct["table"], out, "checker_throughput")
    say("OMPL: per-state against batched motion checks")
    share = ompl_checker_share(0.3 if quick else 1.0, repeat=1 if quick else 3)
    share_md = share.groupby(["planner", "motion_check"]).median(numeric_only=True).reset_index()
    files += write_tables(share, out, "ompl_checker_share", share_md.drop(columns="seed"))
    it = rrtstar_iterations(0.3 if quick else 2.0, repeat=1 if quick else 3)
    files += write_tables(it, out, "rrtstar_iterations")
    say("OMPL: lengths reached at 0.1 / 0.3 / 1 / 3 s")
    al = anytime_lengths(scenes=anytime_scenes, seeds=(0,) if quick else (0, 1),
                         checkpoints=(0.1, 0.3) if quick else CHECKPOINTS, long_budget=None if quick else 20.0)
    al_md = al.groupby(["planner", "motion_check", "budget_s"]).median(numeric_only=True).reset_index()
    files += write_tables(al, out, "ompl_anytime_lengths", al_md.drop(columns="seed"))
    say("time to the star planner's length")
    tq = time_to_quality(scenes=anytime_scenes, budget=1.0 if quick else 10.0, seeds=(0,) if quick else (0, 1))
    files += write_tables(tq, out, "time_to_quality")
    load = {"load_average_1min_at_start": round(load_before, 2),
            "load_average_1min_at_end": round(os.getloadavg()[0], 2)}
    summary = PerfSummary.from_tables(
        machine={**machine(), **load}, shortest_path=sp, many_queries=mq, star_runs=st,
        star_per_scene=per_scene,
        star_exponent=time_exponent(rt), checker=ct, ompl_share=share, rrtstar_iterations=it, anytime=al,
        time_to_quality=tq)
    files.append(summary.write(out / "perf_summary.json"))
    files += plot_shortest_path_stage(sp, out)
    files += plot_time_against_size(rt, out)
    files += plot_anytime_lengths(al, out)
    return files
