"""`python -m experiments.run plus`: `star-plus` (beyond the paper) against the star planners and Hybrid A*.

Writes, into the output folder:
- `plus.png` / `.pdf`: `star` (top) beside `star-plus` (bottom) on three scenes: one open, one narrow passage,
  one parking slot;
- `plus_suites.{md,csv}`: per suite and pooled, for star, star-reverse, star-plus and hybrid-astar: success,
  median length ratio to the study's lower bound (`starplanner.lower_bound.lower_bound`), median cusps, median and
  95th-percentile planning time; `plus_scenes.csv` one row per scene and planner.

Everything runs in this process, one planner after another on the same scenes (the study's suites and scene
counts from `configs/compare.yaml`, plus the `tight` suite), with the study's budgets. Times are wall-clock on
this machine in this run: compare planners within the table, not across runs.

`--random N` (off-line, not part of the default run) checks `star-plus` on N random scenes instead: every path
passed the validator, and planning each scene twice gives the same bytes; written to `plus_random.md`.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path as FilePath

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from experiments.figures.common import OFFSET_STYLE, Report, checked_metrics, place_notes, report_figure, report_table
from starplanner import get_planner
from starplanner.files import read_mapping
from starplanner.lower_bound import lower_bound
from starplanner.planner import SOLVED
from starplanner.plot import (
    FORWARD_COLOR,
    GOAL_COLOR,
    REVERSE_COLOR,
    START_COLOR,
    draw_path,
    draw_polygon,
    draw_scene,
    format_time,
    path_outline,
)
from starplanner.suites import suite

HERE = FilePath(__file__).resolve().parent
PLANNERS = ("star", "star-reverse", "star-plus", "hybrid-astar")
EXAMPLES = (("direct", "dense-0", "open: the obstacle-free Reeds-Shepp path is free"),
            ("narrow", "narrow-0.8m", "narrow: a gap 0.8 m wide"),
            ("tight", "parallel-2.2", "parking: a parallel slot 2.2 m long"))


def _suites() -> tuple[dict[str, int], dict[str, float]]:
    cfg = read_mapping(HERE / "configs" / "compare.yaml", ValueError)
    counts = {s: int(cfg["scenes_per_suite"].get(s, 100)) for s in cfg["suites"]}
    counts.setdefault("tight", 6)
    budget = float(cfg["budgets"][0])
    per_suite = {s: float(v.get("", budget)) for s, v in cfg.get("suite_budgets", {}).items()}
    return counts, {s: per_suite.get(s, budget) for s in counts}


def _bytes(result) -> str:
    return json.dumps(result.path.to_dict() if result.path is not None else result.reason)


def run_plus(out: FilePath, progress: bool = True) -> Report:
    out.mkdir(parents=True, exist_ok=True)
    rep = Report()
    planners = {n: get_planner(n) for n in PLANNERS}
    counts, budgets = _suites()
    rows = []
    for name, n in counts.items():
        scenes = suite(name, n)
        for k, scene in enumerate(scenes):
            lb = lower_bound(scene)[0]
            for pname, planner in planners.items():
                r = planner.plan(scene, time_limit=budgets[name])
                rows.append({"suite": name, "scene": scene.name, "planner": pname, "status": r.status,
                             "length_m": r.path.length if r.solved else math.nan,
                             "length_ratio": r.path.length / lb if r.solved and lb > 0 else math.nan,
                             "cusps": r.path.cusps if r.solved else math.nan, "time_s": r.planning_time,
                             "source": (r.source or "") if pname == "star-plus" else "",
                             "reason": "" if r.solved else r.reason})
            if progress:
                print(f"  {name} {k + 1}/{len(scenes)} {scene.name}", flush=True)
    df = pd.DataFrame(rows)
    df.to_csv(out / "plus_scenes.csv", index=False)
    rep.files.append(out / "plus_scenes.csv")
    table = summarise(df)
    pooled = table[table["suite"] == "all"].set_index("planner")
    for p in PLANNERS:
        r = pooled.loc[p]
        rep.numbers[p] = (f"solved {r['solved']}/{r['scenes']}, length ratio {r['length_ratio_median']:.3f}, "
                          f"median {r['time_median_ms']:.1f} ms, p95 {r['time_p95_ms']:.0f} ms")
    solved = df[df["status"] == SOLVED].pivot_table(index="scene", columns="planner", values="length_m",
                                                       aggfunc="first")
    ha = set(solved.index[solved["hybrid-astar"].notna()]) if "hybrid-astar" in solved else set()
    sp = set(solved.index[solved["star-plus"].notna()]) if "star-plus" in solved else set()
    missed = sorted(ha - sp)
    rep.numbers["hybrid-astar solves, star-plus does not"] = ", ".join(missed) or "none"
    rep.numbers["star-plus solves, hybrid-astar does not"] = ", ".join(sorted(sp - ha)) or "none"
    notes = [
        "One run, in this process, on this machine: every planner on the same scenes one after another, with "
        "the study's budget (2 s). Scenes: the study's suites and counts (configs/compare.yaml, which leaves "
        "Bench-MR's worlds to benchmr_parking) and the `tight` suite (scenes a new user tried on `star`).",
        "length_ratio: path length over `starplanner.lower_bound.lower_bound` (the larger of the obstacle-free "
        "Reeds-Shepp distance and the shortest path among the obstacles inflated by the inner radius), median "
        "over solved scenes; cusps: median over solved scenes; times: median and 95th percentile over all runs.",
        "Every solved path passed the shared validator (Planner.plan).",
        f"Scenes Hybrid A* solves and star-plus does not: {rep.numbers['hybrid-astar solves, star-plus does not']}.",
    ]
    report_table(table, out, "plus_suites", rep, notes)
    figure(out, rep)
    return rep


def summarise(df: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for (su, p), g in [*df.groupby(["suite", "planner"], sort=False), *[(("all", p), g) for p, g in
                                                                         df.groupby("planner", sort=False)]]:
        ok = g[g["status"] == SOLVED]
        rows.append({"suite": su, "planner": p, "scenes": len(g), "solved": len(ok),
                     "success_%": 100.0 * len(ok) / len(g),
                     "length_ratio_median": float(ok["length_ratio"].median()) if len(ok) else math.nan,
                     "cusps_median": float(ok["cusps"].median()) if len(ok) else math.nan,
                     "time_median_ms": 1e3 * float(g["time_s"].median()),
                     "time_p95_ms": 1e3 * float(np.percentile(g["time_s"], 95))})
    return pd.DataFrame(rows)


def figure(out: FilePath, rep: Report) -> None:
    """`plus.png`: star (top) beside star-plus (bottom) on EXAMPLES, one column a scene; where star fails its
    offset polygons are drawn (what it failed on) with its reason in the panel. One legend for all panels."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from matplotlib.patches import Polygon as MplPolygon

    fig, axes = plt.subplots(2, len(EXAMPLES), figsize=(6.0 * len(EXAMPLES), 7.4), squeeze=False,
                             layout="constrained")
    drawn = {"forward": False, "reverse": False, "cusp": False, "offsets": False, "footprint": False}
    notes = []
    for j, (su, name, what) in enumerate(EXAMPLES):
        scene = next(s for s in suite(su, 100) if s.name == name)
        for i, pname in enumerate(("star", "star-plus")):
            ax = axes[i, j]
            r = get_planner(pname).plan(scene)
            env = getattr(r.artefacts.get("star"), "env", None)
            if not r.solved and env is not None:  # what the paper's planner failed on
                for poly in env.merged:
                    draw_polygon(ax, poly, **OFFSET_STYLE)
                drawn["offsets"] = True
            draw_scene(ax, scene, label_obstacles=False, avoid=[path_outline(r.path)])
            if su == "tight" and name == "parallel-2.2":
                ax.set_xlim(0, 14)
            if r.solved:
                checked_metrics(r, scene)
                draw_path(ax, r.path, scene, footprints=14)
                dirs = {p.direction for p in r.path.primitives if p.length > 0}
                drawn["forward"] |= 1 in dirs
                drawn["reverse"] |= -1 in dirs
                drawn["cusp"] |= r.path.cusps > 0
                drawn["footprint"] = True
                cusps = f"{r.path.cusps} cusp" + ("" if r.path.cusps == 1 else "s")
                result = f"{pname}: {r.path.length:.2f} m, {cusps}, {format_time(r.planning_time)}"
            else:
                result = f"{pname}: {r.status} after {format_time(r.planning_time)}"
                notes.append((ax, scene, r.reason or "no reason given", list(env.merged) if env else []))
            ax.set_title(f"{what}\n{result}", fontsize=10)
    handles = [Line2D([], [], color=START_COLOR, marker="o", lw=1.8, label="start (heading)"),
               Line2D([], [], color=GOAL_COLOR, marker="o", lw=1.8, label="goal (heading)")]
    handles += [h for h, shown in (
        (Line2D([], [], color=FORWARD_COLOR, lw=2, label="forward"), drawn["forward"]),
        (Line2D([], [], color=REVERSE_COLOR, lw=2, ls="--", label="reverse"), drawn["reverse"]),
        (Line2D([], [], color="k", marker="D", ls="", label="cusp"), drawn["cusp"]),
        (MplPolygon(np.zeros((3, 2)), closed=True, fill=False, edgecolor="#555555", lw=0.6, label="footprint"),
         drawn["footprint"]),
        (Patch(facecolor=OFFSET_STYLE["facecolor"], edgecolor=OFFSET_STYLE["edgecolor"],
               label="star's offset polygons (where it failed)"), drawn["offsets"])) if shown]
    handles.append(Patch(facecolor="#7a7a7a", edgecolor="#333333", label="obstacle"))
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), fontsize=9, frameon=False)
    fig.suptitle("Beyond the paper: star (top row) and star-plus (bottom row) on three scenes", fontsize=12)
    place_notes(fig, notes)
    report_figure(fig, out, "plus", rep)


def random_check(n: int, out: FilePath, progress: bool = True) -> Report:
    """Off-line: star-plus on random scenes 0..n-1 (random_scene(seed), 3 to 14 obstacles), each planned
    twice: validator rejections, determinism (the same bytes), solved count and times, and the median length over
    the lower bound, on all scenes and on those whose direct path collides (where planning is needed)."""
    from starplanner.lower_bound import lower_bound
    from starplanner.scene import SceneError
    from starplanner.suites.direct import direct_free
    from starplanner.suites.generators import random_scene

    out.mkdir(parents=True, exist_ok=True)
    rep = Report()
    planner = get_planner("star-plus")
    times, solved, rejected, differ, scenes = [], 0, [], [], 0
    ratios, planned = [], []  # length over the lower bound: every solved scene; those whose direct path collides
    t0 = time.perf_counter()
    for seed in range(n):
        try:
            scene = random_scene(seed, n_obstacles=3 + seed % 12)
        except SceneError:
            continue
        scenes += 1
        a = planner.plan(scene, seed=0)
        b = planner.plan(scene, seed=1)
        times.append(a.planning_time)
        solved += a.solved
        if a.validator_rejected or b.validator_rejected:
            rejected.append(seed)
        if a.status != b.status or _bytes(a) != _bytes(b):
            differ.append(seed)
        bound = lower_bound(scene)[0] if a.solved else 0.0
        if a.solved and bound > 0:  # a start on its goal has no ratio
            ratios.append(a.path.length / bound)
            if not direct_free(scene):
                planned.append(ratios[-1])
        if progress and (seed + 1) % 50 == 0:
            print(f"  {seed + 1}/{n} ({time.perf_counter() - t0:.0f} s)", flush=True)
    rep.numbers.update({"scenes": scenes, "solved": solved, "validator rejections": len(rejected),
                        "not byte-identical": len(differ), "time median ms": 1e3 * float(np.median(times)),
                        "time p95 ms": 1e3 * float(np.percentile(times, 95)),
                        "length over lower bound, median (solved)": float(np.median(ratios)) if ratios else None,
                        "scenes whose direct path collides, solved": len(planned),
                        "length over lower bound, median (those)": float(np.median(planned)) if planned else None})
    text = "\n".join(f"- {k}: {v}" for k, v in rep.numbers.items())
    text += f"\n- rejected seeds: {rejected}\n- non-deterministic seeds: {differ}\n"
    f = out / "plus_random.md"
    f.write_text("star-plus on random_scene(seed, n_obstacles=3 + seed % 12), seeds 0..n-1, each planned "
                 "twice (with seeds 0 and 1)\n\n" + text)
    rep.files.append(f)
    return rep
