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
from starplanner.study.store import file_slug
from starplanner.tables import save_figure


def _save(fig, path: Path, files: list[Path]) -> None:
    """The figure as PDF (vector, for a paper) and as a 300-dpi PNG."""
    files += save_figure(fig, path.parent, path.stem, ("png", "pdf"), dpi=300)


def _seed_text(seed) -> str:
    return "no seed" if seed is None or (isinstance(seed, float) and math.isnan(seed)) else f"seed {int(seed)}"


def plot_overlays(df: pd.DataFrame, scenes: dict[str, dict], out: Path, max_scenes: int = 60) -> list[Path]:
    """All planners' paths drawn over each scene (each planner's first seed at the largest budget, named in the
    legend), one colour per planner (`planner_color`, the same in every figure), reverse pieces dashed; the
    legend lists the planners that solved none of their runs there, and only the line styles drawn. `scenes`:
    scene hash -> scene file form. Each is `paths_<suite>_<scene>.{png,pdf}` (names through `file_slug`)."""
    files = []
    sub = df[(df["status"] == SOLVED)]
    for sha in [s for s in scenes if (df["scene_sha"] == s).any()][:max_scenes]:
        scene = scene_from_dict(scenes[sha])
        name = scene.name
        fig, ax = plt.subplots(figsize=(8, 6.5))
        g = sub[sub["scene_sha"] == sha].sort_values(["budget_s", "seed"], ascending=[False, True])
        drawn = [(planner, pg.iloc[0], SPath.from_dict(json.loads(pg.iloc[0]["path"])))
                 for planner, pg in g.groupby("label")]
        failed = sorted(set(df.loc[df["scene_sha"] == sha, "label"]) - {p for p, _, _ in drawn})
        draw_scene(ax, scene, avoid=[path_outline(path) for _, _, path in drawn])  # labels off the paths if room
        handles = []
        for planner, row, path in drawn:
            color = planner_color(planner)
            draw_path(ax, path, color_fwd=color, color_rev=color, lw=1.8, alpha=0.9, cusp_size=3.5)
            handles.append(Line2D([], [], color=color, lw=2, label=f"{planner}: {path.length:.2f} m, "
                                  f"{path.cusps} cusps ({_seed_text(row['seed'])}, {row['budget_s']:g} s)"))
        if any(p.direction < 0 and p.length > 0 for _, _, path in drawn for p in path.primitives):
            handles.append(Line2D([], [], color="#555555", lw=2, ls="--", label="reverse (dashed)"))
        if failed:
            handles.append(Line2D([], [], ls="", label="not solved: " + ", ".join(failed)))
        if handles:
            ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8,
                      frameon=False)
        ax.set_title(name if len(g) else f"{name}: no planner solved it")
        suites = df.loc[df["scene_sha"] == sha, "suite"]
        suite = str(suites.iloc[0]) if len(suites) else "scenes"  # two suites may share a scene name
        _save(fig, out / f"paths_{file_slug(suite)}_{file_slug(name)}.png", files)
    return files


def plot_boxes(df: pd.DataFrame, out: Path) -> list[Path]:
    """Box plots of planning time, length over the lower bound and cusps, solved runs of every suite, per label."""
    files = []
    planners = sorted(df["label"].unique())
    kinds = (("planning_time_s", "planning time (s)", True, "planning_time"),
             ("length_ratio", "length / lower bound", False, "length_ratio"), ("cusps", "cusps", False, "cusps"))
    for col, label, log, stem in kinds:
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
        _save(fig, out / f"box_{stem}.png", files)
    return files


_SEED_STYLES = ("-", "--", ":", "-.")


def plot_convergence(df: pd.DataFrame, out: Path, max_scenes: int = 12) -> list[Path]:
    """Best cost against time on the scenes where some run recorded its convergence: every planner that solved
    the scene, a line per planner and seed where it recorded improvements (colour by planner, line style by
    seed), a marker at (planning time, length) where it has a single answer (a one-shot planner, or an anytime
    run that improved nothing)."""
    files = []
    conv = df[df["convergence"].notna()]
    for sha in list(dict.fromkeys(conv["scene_sha"]))[:max_scenes]:
        here = df[(df["scene_sha"] == sha) & (df["status"] == SOLVED)]
        name = str(here["scene"].iloc[0]) if len(here) else str(conv.loc[conv["scene_sha"] == sha, "scene"].iloc[0])
        fig, ax = plt.subplots(figsize=(8, 4.5))
        seeds = sorted(here["seed"].dropna().unique())
        for (planner, seed), g in here.groupby(["label", "seed"], dropna=False):
            row = g.iloc[0]
            samples = json.loads(row["convergence"]) if isinstance(row["convergence"], str) else []
            color = planner_color(planner)
            if len(samples) >= 2:
                t, c = zip(*samples, strict=True)
                style = _SEED_STYLES[seeds.index(seed) % len(_SEED_STYLES)] if seed in seeds else "-"
                ax.step(t, c, where="post", lw=1.3, alpha=0.85, color=color, ls=style,
                        label=f"{planner}, {_seed_text(seed)}")
            else:
                ax.plot([row["planning_time_s"]], [row["length_m"]], "o", ms=7, ls="", color=color,
                        markeredgecolor="k", label=f"{planner}, {_seed_text(seed)} (one answer)")
        lb = df[df["scene_sha"] == sha]["lower_bound_m"].iloc[0]
        ax.axhline(lb, color="k", ls=":", lw=1, label="lower bound")
        ax.set_xscale("log")
        plain_log_axis(ax, "x")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("best path length (m)")
        ax.set_title(f"anytime convergence: {name}")
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, frameon=False)
        ax.grid(alpha=0.3)
        _save(fig, out / f"convergence_{file_slug(name)}.png", files)
    return files
