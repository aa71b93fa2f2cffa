"""Tables, plots and the Planner Arena database of a study's results table (what `report` writes)."""

from __future__ import annotations

import json
import math
import platform
import sqlite3
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D

from starplanner.lower_bound import lower_bound
from starplanner.path import Path as SPath
from starplanner.planner import SOLVED, Status
from starplanner.plot import draw_path, draw_scene, planner_color
from starplanner.scene import scene_from_dict
from starplanner.tables import markdown_table, save_figure, write_table


def _iqr(x: pd.Series) -> float:
    x = x.dropna()
    return float(x.quantile(0.75) - x.quantile(0.25)) if len(x) else math.nan


def add_lower_bounds(df: pd.DataFrame, scenes: dict[str, dict]) -> pd.DataFrame:
    bounds = {name: lower_bound(scene_from_dict(sd))[0] for name, sd in scenes.items()}
    df = df.copy()
    df["lower_bound"] = df["scene"].map(bounds).astype("float64")
    df["length_ratio"] = df["length"] / df["lower_bound"]
    return df


def summary(df: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for (suite, planner), g in df.groupby(["suite", "planner"], sort=True):
        solved = g[g["status"] == SOLVED]
        claimed = len(solved) + int(g["validator_rejected"].sum())  # what planners reported as solved
        rows.append({
            "suite": suite, "planner": planner, "runs": len(g),
            "success_%": 100.0 * len(solved) / len(g),
            "valid_%_of_solved": 100.0 * len(solved) / claimed if claimed else math.nan,
            "time_median_s": float(g["planning_time"].median()), "time_iqr_s": _iqr(g["planning_time"]),
            "time_p95_s": float(g["planning_time"].quantile(0.95)),
            "length_median_m": float(solved["length"].median()) if len(solved) else math.nan,
            "length_ratio_median": float(solved["length_ratio"].median()) if len(solved) else math.nan,
            "cusps_median": float(solved["cusps"].astype(float).median()) if len(solved) else math.nan,
            "max_curvature": float(solved["max_curvature"].max()) if len(solved) else math.nan,
            "min_clearance_median_m": float(solved["min_clearance"].median()) if len(solved) else math.nan,
        })
    return pd.DataFrame(rows)


def headline(df: pd.DataFrame) -> pd.DataFrame:
    """All suites pooled, one row per planner: the table the README quotes."""
    rows = []
    for planner, g in df.groupby("planner", sort=True):
        solved = g[g["status"] == SOLVED]
        claimed = len(solved) + int(g["validator_rejected"].sum())
        rows.append({"planner": planner, "runs": len(g), "success_%": 100.0 * len(solved) / len(g),
                     "valid_%_of_solved": 100.0 * len(solved) / claimed if claimed else math.nan,
                     "time_median_s": float(g["planning_time"].median()),
                     "length_ratio_median": float(solved["length_ratio"].median()) if len(solved) else math.nan,
                     "cusps_median": float(solved["cusps"].astype(float).median()) if len(solved) else math.nan,
                     "suites_all_solved": int(sum((gg["status"] == SOLVED).all() for _, gg in g.groupby("suite")))})
    return pd.DataFrame(rows).sort_values("success_%", ascending=False, kind="stable")


def latex_table(df: pd.DataFrame, caption: str) -> str:
    def cell(v):
        if isinstance(v, float):
            return "--" if math.isnan(v) else f"{v:.3g}"
        return str(v).replace("_", r"\_").replace("%", r"\%")

    cols = " & ".join(cell(c) for c in df.columns)
    body = "\n".join(" & ".join(cell(v) for v in row) + r" \\" for row in df.itertuples(index=False))
    return (f"\\begin{{table}}\n\\centering\n\\caption{{{caption}}}\n\\begin{{tabular}}{{{'l' * len(df.columns)}}}\n"
            f"\\hline\n{cols} \\\\\n\\hline\n{body}\n\\hline\n\\end{{tabular}}\n\\end{{table}}\n")


def write_tables(summ: pd.DataFrame, out: Path) -> list[Path]:
    files = write_table(summ, out, "summary", floatfmt=".4g")
    (out / "summary.tex").write_text(latex_table(summ, "Planner comparison by scene suite"))
    files.append(out / "summary.tex")
    for suite, g in summ.groupby("suite"):
        p = out / f"summary_{suite}.md"
        p.write_text(markdown_table(g.drop(columns="suite"), ".4g"))
        files.append(p)
    return files


def _save_png(fig, path: Path, files: list[Path]) -> None:
    files += save_figure(fig, path.parent, path.stem, dpi=110)


def _seed_text(seed) -> str:
    return "no seed" if seed is None or (isinstance(seed, float) and math.isnan(seed)) else f"seed {int(seed)}"


def plot_overlays(df: pd.DataFrame, scenes: dict[str, dict], out: Path, max_scenes: int = 60) -> list[Path]:
    """All planners' paths drawn over each scene (each planner's first seed at the largest budget, named in the
    legend), one colour per planner (`planner_color`, the same in every figure), reverse pieces dashed."""
    files = []
    sub = df[(df["status"] == SOLVED)]
    for name in list(scenes)[:max_scenes]:
        scene = scene_from_dict(scenes[name])
        fig, ax = plt.subplots(figsize=(8, 6.5))
        draw_scene(ax, scene)
        g = sub[sub["scene"] == name].sort_values(["budget", "seed"], ascending=[False, True])
        handles = []
        for planner, pg in g.groupby("planner"):
            row = pg.iloc[0]
            path = SPath.from_dict(json.loads(row["path"]))
            color = planner_color(planner)
            draw_path(ax, path, color_fwd=color, color_rev=color, lw=1.8, alpha=0.9, cusp_size=3.5)
            handles.append(Line2D([], [], color=color, lw=2, label=f"{planner}: {path.length:.2f} m, "
                                  f"{path.cusps} cusps ({_seed_text(row['seed'])}, {row['budget']:g} s)"))
        if handles:
            handles.append(Line2D([], [], color="#555555", lw=2, ls="--", label="reverse (dashed)"))
            ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8,
                      frameon=False)
        ax.set_title(name if len(g) else f"{name}: no planner solved it")
        _save_png(fig, out / f"paths_{name}.png", files)
    return files


def plot_boxes(df: pd.DataFrame, out: Path) -> list[Path]:
    files = []
    planners = sorted(df["planner"].unique())
    kinds = (("planning_time", "planning time (s)", True), ("length_ratio", "length / lower bound", False),
             ("cusps", "cusps", False))
    for col, label, log in kinds:
        data = [df[(df["planner"] == p) & (df["status"] == SOLVED)][col].astype(float).dropna().to_numpy()
                for p in planners]
        fig, ax = plt.subplots(figsize=(max(6, 0.6 * len(planners)), 4.5))
        box = ax.boxplot([d if len(d) else [np.nan] for d in data], showfliers=True, patch_artist=True,
                         medianprops={"color": "k"})
        for patch, planner in zip(box["boxes"], planners, strict=True):
            patch.set_facecolor(planner_color(planner))
            patch.set_alpha(0.75)
        ax.set_xticks(range(1, len(planners) + 1), planners, rotation=60, ha="right", fontsize=8)
        ax.set_ylabel(label)
        if log:
            ax.set_yscale("log")
        ax.set_title(f"{label}, solved runs, all suites")
        ax.grid(alpha=0.3)
        _save_png(fig, out / f"box_{col}.png", files)
    return files


_SEED_STYLES = ("-", "--", ":", "-.")


def plot_convergence(df: pd.DataFrame, out: Path, max_scenes: int = 12) -> list[Path]:
    """Best cost against time for anytime OMPL planners (one labelled line per planner and seed: colour by
    planner, line style by seed), with the deterministic planners as points."""
    files = []
    conv = df[df["convergence"].notna() & df["planner"].str.startswith("ompl-")]
    for name in list(dict.fromkeys(conv["scene"]))[:max_scenes]:
        fig, ax = plt.subplots(figsize=(8, 4.5))
        seeds = sorted(conv[conv["scene"] == name]["seed"].dropna().unique())
        for (planner, seed), g in conv[conv["scene"] == name].groupby(["planner", "seed"]):
            samples = json.loads(g.iloc[0]["convergence"])
            if len(samples) < 2:
                continue
            t, c = zip(*samples, strict=True)
            style = _SEED_STYLES[seeds.index(seed) % len(_SEED_STYLES)] if seed in seeds else "-"
            ax.step(t, c, where="post", lw=1.3, alpha=0.85, color=planner_color(planner), ls=style,
                    label=f"{planner}, {_seed_text(seed)}")
        for planner, marker in (("star", "*"), ("star-paper", "P"), ("hybrid-astar", "X")):
            s = df[(df["scene"] == name) & (df["planner"] == planner) & (df["status"] == SOLVED)]
            if len(s):
                ax.plot(s["planning_time"], s["length"], marker, ms=12, ls="", color=planner_color(planner),
                        markeredgecolor="k", label=planner)
        lb = df[df["scene"] == name]["lower_bound"].iloc[0]
        ax.axhline(lb, color="k", ls=":", lw=1, label="lower bound")
        ax.set_xscale("log")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("best path length (m)")
        ax.set_title(f"anytime convergence: {name}")
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, frameon=False)
        ax.grid(alpha=0.3)
        _save_png(fig, out / f"convergence_{name}.png", files)
    return files


def export_planner_arena(df: pd.DataFrame, path: Path) -> Path:
    """An SQLite database in OMPL's benchmark schema (what ompl_benchmark_statistics writes), one experiment
    per scene and budget, one row in `runs` per run, convergence samples in `progress`."""
    if path.exists():
        path.unlink()
    conn = sqlite3.connect(path)
    c = conn.cursor()
    c.executescript("""
        CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL,
            timelimit REAL, memorylimit REAL, runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024),
            cpuinfo TEXT, date DATETIME, seed VARCHAR(24), setup TEXT);
        CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL,
            settings TEXT);
        CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
        CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
            time REAL, solved BOOLEAN, status ENUM, approximate_solution BOOLEAN, correct_solution BOOLEAN,
            solution_length REAL, solution_clearance REAL, solution_segments INTEGER, cusps INTEGER,
            max_curvature REAL, normalized_curvature REAL, aol REAL, length_ratio REAL, seed INTEGER,
            FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
            FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
        CREATE TABLE progress (runid INTEGER, time REAL, best_cost REAL, PRIMARY KEY (runid, time),
            FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
    """)
    statuses = [s.value for s in Status]
    c.executemany("INSERT INTO enums VALUES (?,?,?)", [("status", i, s) for i, s in enumerate(statuses)])
    planner_ids = {}
    for (planner, params), _ in df.groupby(["planner", "params"], sort=True):
        c.execute("INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)", (planner, params))
        planner_ids[(planner, params)] = c.lastrowid
    import starplanner

    for (scene, budget), g in df.groupby(["scene", "budget"], sort=True):
        c.execute("INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname,"
                  " cpuinfo, date, seed, setup) VALUES (?,?,?,?,?,?,?,?,datetime('now'),?,?)",
                  (f"{g['suite'].iloc[0]}/{scene}", float(g["wall_time"].sum()), float(budget), 0.0, len(g),
                   f"starplanner {starplanner.__version__}", platform.node(),
                   platform.processor() or platform.machine(),
                   ",".join(map(str, sorted(set(g["seed"])))), json.dumps({"suite": g["suite"].iloc[0]})))
        exp = c.lastrowid
        for r in g.itertuples(index=False):
            ok = r.status == SOLVED
            segs = len(json.loads(r.path)) if ok and isinstance(r.path, str) else None
            c.execute("INSERT INTO runs (experimentid, plannerid, time, solved, status, approximate_solution,"
                      " correct_solution, solution_length, solution_clearance, solution_segments, cusps,"
                      " max_curvature, normalized_curvature, aol, length_ratio, seed) VALUES"
                      " (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                      (exp, planner_ids[(r.planner, r.params)], float(r.planning_time), int(ok),
                       statuses.index(r.status), 0, int(bool(ok and r.valid)), _num(r.length),
                       _num(r.min_clearance), segs, None if pd.isna(r.cusps) else int(r.cusps),
                       _num(r.max_curvature), _num(r.normalized_curvature), _num(r.aol),
                       _num(getattr(r, "length_ratio", None)), int(r.seed)))
            run = c.lastrowid
            if isinstance(r.convergence, str):
                seen = set()
                for t, cost in json.loads(r.convergence):
                    if t not in seen:
                        seen.add(t)
                        c.execute("INSERT INTO progress VALUES (?,?,?)", (run, float(t), float(cost)))
    conn.commit()
    conn.close()
    return path


def _num(v):
    return None if v is None or (isinstance(v, float) and math.isnan(v)) or pd.isna(v) else float(v)


def report(df: pd.DataFrame, scenes: dict[str, dict], out: Path, max_scenes: int = 60) -> tuple[pd.DataFrame, list]:
    """Every table and plot of a study's results into `out`: the summary per suite, the pooled headline, path
    overlays, box plots, convergence plots and the Planner Arena database. Returns (summary, files)."""
    df = add_lower_bounds(df, scenes)
    summ = summary(df)
    files = write_tables(summ, out)
    head = headline(df)
    files += write_table(head, out, "headline", floatfmt=".3g")
    files += plot_overlays(df, scenes, out, max_scenes)
    files += plot_boxes(df, out)
    files += plot_convergence(df, out)
    files.append(export_planner_arena(df, out / "planner_arena.db"))
    return summ, files
