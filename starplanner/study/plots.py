"""A study's plots: each scene with every planner's path, box plots, anytime convergence."""

from __future__ import annotations

import json
import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D

from starplanner.path import Path as SPath
from starplanner.planner import SOLVED
from starplanner.plot import draw_path, draw_scene, path_outline, plain_log_axis, planner_color
from starplanner.scene import scene_from_dict
from starplanner.tables import save_figure


def _save_png(fig, path: Path, files: list[Path]) -> None:
    files += save_figure(fig, path.parent, path.stem, dpi=110)


def _seed_text(seed) -> str:
    return "no seed" if seed is None or (isinstance(seed, float) and math.isnan(seed)) else f"seed {int(seed)}"


def plot_overlays(df: pd.DataFrame, scenes: dict[str, dict], out: Path, max_scenes: int = 60) -> list[Path]:
    """All planners' paths drawn over each scene (each planner's first seed at the largest budget, named in the
    legend), one colour per planner (`planner_color`, the same in every figure), reverse pieces dashed. `scenes`:
    scene hash -> scene file form. Each is `paths_<suite>_<scene>.png`."""
    files = []
    sub = df[(df["status"] == SOLVED)]
    for sha in list(scenes)[:max_scenes]:
        scene = scene_from_dict(scenes[sha])
        name = scene.name
        fig, ax = plt.subplots(figsize=(8, 6.5))
        g = sub[sub["scene_sha"] == sha].sort_values(["budget", "seed"], ascending=[False, True])
        drawn = [(planner, pg.iloc[0], SPath.from_dict(json.loads(pg.iloc[0]["path"])))
                 for planner, pg in g.groupby("label")]
        draw_scene(ax, scene, avoid=[path_outline(path) for _, _, path in drawn])  # labels off the paths if room
        handles = []
        for planner, row, path in drawn:
            color = planner_color(planner)
            draw_path(ax, path, color_fwd=color, color_rev=color, lw=1.8, alpha=0.9, cusp_size=3.5)
            handles.append(Line2D([], [], color=color, lw=2, label=f"{planner}: {path.length:.2f} m, "
                                  f"{path.cusps} cusps ({_seed_text(row['seed'])}, {row['budget']:g} s)"))
        if handles:
            handles.append(Line2D([], [], color="#555555", lw=2, ls="--", label="reverse (dashed)"))
            ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8,
                      frameon=False)
        ax.set_title(name if len(g) else f"{name}: no planner solved it")
        suites = df.loc[df["scene_sha"] == sha, "suite"]
        suite = str(suites.iloc[0]) if len(suites) else "scenes"  # two suites may share a scene name
        _save_png(fig, out / f"paths_{suite}_{name}.png", files)
    return files


def plot_boxes(df: pd.DataFrame, out: Path) -> list[Path]:
    """Box plots of planning time, length over the lower bound and cusps, solved runs of every suite, per label."""
    files = []
    planners = sorted(df["label"].unique())
    kinds = (("planning_time", "planning time (s)", True), ("length_ratio", "length / lower bound", False),
             ("cusps", "cusps", False))
    for col, label, log in kinds:
        data = [df[(df["label"] == p) & (df["status"] == SOLVED)][col].astype(float).dropna().to_numpy()
                for p in planners]
        fig, ax = plt.subplots(figsize=(max(6, 0.6 * len(planners)), 4.5))
        box = ax.boxplot([d if len(d) else [np.nan] for d in data], showfliers=True, patch_artist=True,
                         medianprops={"color": "k"})
        for patch, planner in zip(box["boxes"], planners, strict=True):
            patch.set_facecolor(planner_color(planner))
            patch.set_alpha(0.75)
        ax.set_xticks(range(1, len(planners) + 1), planners, rotation=60, ha="right", fontsize=8)
        ax.set_xlabel("planner")
        ax.set_ylabel(label)
        if log and any(len(d) for d in data):  # (no solved run: nothing to put on a log scale)
            ax.set_yscale("log")
            plain_log_axis(ax, "y")
        ax.set_title(f"{label}, solved runs, all suites")
        ax.grid(alpha=0.3)
        _save_png(fig, out / f"box_{col}.png", files)
    return files


_SEED_STYLES = ("-", "--", ":", "-.")


def plot_convergence(df: pd.DataFrame, out: Path, max_scenes: int = 12) -> list[Path]:
    """Best cost against time for the anytime planners (one labelled line per planner and seed: colour by
    planner, line style by seed), with the deterministic planners as points."""
    files = []
    conv = df[df["convergence"].notna()]
    for name in list(dict.fromkeys(conv["scene"]))[:max_scenes]:
        fig, ax = plt.subplots(figsize=(8, 4.5))
        seeds = sorted(conv[conv["scene"] == name]["seed"].dropna().unique())
        for (planner, seed), g in conv[conv["scene"] == name].groupby(["label", "seed"]):
            samples = json.loads(g.iloc[0]["convergence"])
            if len(samples) < 2:
                continue
            t, c = zip(*samples, strict=True)
            style = _SEED_STYLES[seeds.index(seed) % len(_SEED_STYLES)] if seed in seeds else "-"
            ax.step(t, c, where="post", lw=1.3, alpha=0.85, color=planner_color(planner), ls=style,
                    label=f"{planner}, {_seed_text(seed)}")
        for planner, marker in (("star", "*"), ("star-paper", "P"), ("hybrid-astar", "X")):
            s = df[(df["scene"] == name) & (df["label"] == planner) & (df["status"] == SOLVED)]
            if len(s):
                ax.plot(s["planning_time"], s["length"], marker, ms=12, ls="", color=planner_color(planner),
                        markeredgecolor="k", label=planner)
        lb = df[df["scene"] == name]["lower_bound"].iloc[0]
        ax.axhline(lb, color="k", ls=":", lw=1, label="lower bound")
        ax.set_xscale("log")
        plain_log_axis(ax, "x")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("best path length (m)")
        ax.set_title(f"anytime convergence: {name}")
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, frameon=False)
        ax.grid(alpha=0.3)
        _save_png(fig, out / f"convergence_{name}.png", files)
    return files
