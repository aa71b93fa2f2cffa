"""Beyond the paper: legs of PS driven in reverse (`star-reverse`) against the paper's planner, which turns round
on the spot with the Star maneuver: example panels with zooms where cusps cluster, and tables per scene group and
per scene of the `reverse` suite."""

from __future__ import annotations

import math
from pathlib import Path as FilePath

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Rectangle
from matplotlib.patches import Polygon as MplPolygon

from experiments.figures.common import OFFSET_STYLE, Report, checked_metrics, place_notes, report_figure, report_table
from starplanner import get_planner, load_scene
from starplanner.plot import (
    FORWARD_COLOR,
    GOAL_COLOR,
    REVERSE_COLOR,
    START_COLOR,
    draw_path,
    draw_polygon,
    draw_scene,
    path_outline,
)
from starplanner.suites import DATA as SCENES  # where the configs' scene paths start


def _group_scenes(name: str, n: int):
    if name == "random":  # the 200 random scenes of the planner's tests and the Taha report
        from starplanner.suites.generators import random_scene

        return [random_scene(seed) for seed in range(n)]
    from starplanner.suites import suite

    return suite(name, n)


def _draw_reverse_panel(ax, scene, result, title):
    art = result.artefacts["star"]
    if art.env is not None:
        for poly in art.env.merged:
            draw_polygon(ax, poly, **OFFSET_STYLE)
    draw_scene(ax, scene, label_obstacles=False, avoid=[path_outline(result.path)])
    if result.solved:
        draw_path(ax, result.path, scene, footprints=14)
        _draw_reversal(ax, art)
    ax.set_title(title, fontsize=10)


def _draw_reversal(ax, art, ms: float = 12):
    if art.reversal is not None:
        q, prm = art.reversal.point, art.reversal.params
        ax.plot(*q, marker="*", ms=ms, color="#b5179e", zorder=7, ls="")
        ax.add_patch(Circle(q, prm.r_min, fill=False, ls="-.", color="#b5179e", lw=1, zorder=6))
        ax.add_patch(Circle(q, prm.d_min, fill=False, ls="--", color="#777777", lw=0.8, zorder=6))


def reverse_legs(cfg: dict, out: FilePath) -> Report:
    """The reverse-leg option (beyond the paper) against the paper's planner: example panels, a table per
    scene group and one per scene of the `reverse` suite. Every solved path passed the shared validator.

    Parameters
    ----------
    cfg : dict
        The experiment's config: name, planners (exactly two: the paper's, then the option), examples (scene
        files, relative to experiments/) and groups (suite name or "random" -> number of scenes).
    out : pathlib.Path
        The folder: `<name>.png/.pdf`, `<name>_groups.csv/.md` and `<name>_scenes.csv/.md`.

    Returns
    -------
    Report
        The files; per group the solved counts and mean cusps of both.
    """
    rep = Report()
    (la, spec_a), (lb, spec_b) = cfg["planners"].items()
    planners = {la: get_planner(spec_a["name"], **spec_a.get("params", {})),
                lb: get_planner(spec_b["name"], **spec_b.get("params", {}))}

    def run(scene):  # plan() has validated every solved path
        return {label: p.plan(scene) for label, p in planners.items()}

    _reverse_examples([load_scene(SCENES / p) for p in cfg["examples"]], run, out, cfg["name"], rep)
    group_rows, scene_rows = [], []
    for group, n in cfg["groups"].items():
        runs = [(s, run(s)) for s in _group_scenes(group, n)]
        row = _reverse_group_row(group, runs, la, lb)
        group_rows.append(row)
        rep.numbers[f"{group}: solved"] = f"{row[f'{la}: solved']} / {row[f'{lb}: solved']} of {len(runs)}"
        rep.numbers[f"{group}: cusps (mean)"] = (f"{row[f'{la}: cusps (mean, both solved)']:.2f} / "
                                                 f"{row[f'{lb}: cusps (mean, both solved)']:.2f}")
        if group == "reverse":
            scene_rows += [_reverse_scene_row(s, r, la, lb) for s, r in runs]
    notes = [
        f"{la}: the paper's planner (minimal Star rule): PS is always driven forward, and a start or goal heading "
        "that faces against PS is met by an R-geodesic or, without room, by turning round on the spot with the "
        "Star maneuver (eqs. 6-9), or not at all.",
        f"{lb}: the same planner with reverse=True (not in the paper): an end whose heading faces against PS "
        "(more than 90 deg off) has its leg of PS driven in reverse, with one reversal at a point Q of PS where "
        "d_min allows the fewest arcs (two arcs, one cusp, where d_min >= R); with both ends against PS, all of "
        "PS is driven in reverse. Candidates are ranked by cusps, then length, then distance reversed.",
        "The option only adds candidates, so it solves every scene the paper's planner solves. Cusps and the "
        "length ratio are over the scenes both solve; 'paths changed' counts those where the option chose another "
        "path. Times are measured in this run, on this machine, and vary between runs.",
        "Goals inside an offset polygon (parallel parking, Bench-MR bays) stay out of reach of both: the paper's "
        "clearance model keeps the tracking point d from every obstacle, and no choice of direction changes that.",
    ]
    report_table(pd.DataFrame(group_rows), out, f"{cfg['name']}_groups", rep, notes)
    report_table(pd.DataFrame(scene_rows), out, f"{cfg['name']}_scenes", rep)
    return rep


def _reverse_examples(examples: list, run, out: FilePath, stem: str, rep: Report) -> None:
    """The example panels: the paper's planner (top) and the reverse-leg option (bottom), one column a scene;
    under them a zoom of every place where cusps cluster (a turn on the spot), marked A, B, ... in its panel; a
    failed run's reason inside its panel; one legend for the figure."""
    from starplanner.plot import cusp_clusters, cusp_points, draw_zoom, format_time

    ncol = len(examples)
    runs = [run(scene) for scene in examples]
    zooms = []  # (row, column, box) of every cusp cluster
    for j, (scene, results) in enumerate(zip(examples, runs, strict=True)):
        for i, r in enumerate(results.values()):
            if r.solved:
                zooms += [(i, j, box) for box in cusp_clusters(r.path, scene)]
    fig = plt.figure(figsize=(6.0 * ncol, 8.0 + (4.8 if zooms else 0.0)), layout="constrained")
    gs = fig.add_gridspec(3 if zooms else 2, ncol, height_ratios=[1, 1, 1.2] if zooms else [1, 1])
    axes = [[fig.add_subplot(gs[i, j]) for j in range(ncol)] for i in range(2)]
    notes, shown = [], {"reverse": False, "reversal": False, "offsets": False}
    for j, (scene, results) in enumerate(zip(examples, runs, strict=True)):
        for i, (label, r) in enumerate(results.items()):
            ax = axes[i][j]
            art = r.artefacts["star"]
            if r.solved:
                checked_metrics(r, scene)
                cusps = f"{r.path.cusps} cusp" + ("" if r.path.cusps == 1 else "s")
                title = f"{scene.name}, {label}: {r.path.length:.2f} m, {cusps}\n{art.legs.label} legs, planned in " \
                        f"{format_time(r.planning_time)}"
                shown["reverse"] |= any(p.direction < 0 for p in r.path.primitives if p.length > 0)
                shown["reversal"] |= art.reversal is not None
            else:
                title = f"{scene.name}, {label}: {r.status}\nafter {format_time(r.planning_time)} (why: in the panel)"
                notes.append((ax, scene, r.reason, list(art.env.merged) if art.env is not None else []))
            shown["offsets"] |= art.env is not None
            _draw_reverse_panel(ax, scene, r, title)
    if zooms:
        zgs = gs[2, :].subgridspec(1, max(ncol, len(zooms)))
        for k, (i, j, box) in enumerate(zooms):
            scene, (label, r) = examples[j], list(runs[j].items())[i]
            zax = fig.add_subplot(zgs[0, k])
            tag = chr(ord("A") + k)
            art = r.artefacts["star"]
            draw_zoom(zax, scene, r.path, box, tag, host=axes[i][j],
                      offsets=list(art.env.merged) if art.env is not None else None)
            _draw_reversal(zax, art, ms=9)
            pts = cusp_points(r.path)
            inside = int(((pts[:, 0] >= box[0]) & (pts[:, 0] <= box[2]) & (pts[:, 1] >= box[1])
                          & (pts[:, 1] <= box[3])).sum())
            side = zax.get_xlim()[1] - zax.get_xlim()[0]
            zax.set_title(f"{tag}: {scene.name}, {label}\n{inside} cusps in a square {side:.2g} m wide", fontsize=10)
            zax.tick_params(labelsize=8)
            zax.set_xlabel("x (m)", fontsize=9)
            zax.set_ylabel("y (m)", fontsize=9)
    handles = [Line2D([], [], color=START_COLOR, marker="o", lw=1.8, label="start (heading)"),
               Line2D([], [], color=GOAL_COLOR, marker="o", lw=1.8, label="goal (heading)"),
               Line2D([], [], color=FORWARD_COLOR, lw=2, label="forward")]
    if shown["reverse"]:
        handles.append(Line2D([], [], color=REVERSE_COLOR, lw=2, ls="--", label="reverse"))
    handles += [Line2D([], [], color="k", marker="D", ls="", label="cusp"),
                MplPolygon(np.zeros((3, 2)), closed=True, fill=False, edgecolor="#555555", lw=0.6, label="footprint")]
    if shown["reversal"]:
        handles += [Line2D([], [], color="#b5179e", marker="*", ls="", ms=10, label="reversal point Q"),
                    Line2D([], [], color="#b5179e", ls="-.", label="r_min circle at Q"),
                    Line2D([], [], color="#777777", ls="--", label="d_min circle at Q")]
    if shown["offsets"]:
        handles.append(Patch(facecolor=OFFSET_STYLE["facecolor"], edgecolor=OFFSET_STYLE["edgecolor"],
                             label="offset polygons"))
    handles.append(Patch(facecolor="#7a7a7a", edgecolor="#333333", label="obstacle"))
    if zooms:
        handles.append(Rectangle((0, 0), 1, 1, fill=False, edgecolor="k", ls=":", label="zoomed (A, B, ...)"))
    fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 7), fontsize=9, frameon=False)
    fig.suptitle("Beyond the paper: driving a leg of PS in reverse (bottom row, star-reverse) against turning round "
                 "on the spot with the Star maneuver (top row, star)", fontsize=12)
    place_notes(fig, notes)
    report_figure(fig, out, stem, rep)


def _reverse_group_row(group: str, runs: list, la: str, lb: str) -> dict:
    """One scene group's row: solved counts, mean cusps and the median length ratio over the scenes both solve,
    paths changed, the legs the option used and median times."""
    both = [(s, r) for s, r in runs if r[la].solved and r[lb].solved]
    legs: dict[str, int] = {}
    for _, r in runs:
        if r[lb].solved:
            key = r[lb].artefacts["star"].legs.label
            legs[key] = legs.get(key, 0) + 1
    row = {"group": group, "scenes": len(runs)}
    for label in (la, lb):
        row[f"{label}: solved"] = sum(r[label].solved for _, r in runs)
    for label in (la, lb):
        row[f"{label}: cusps (mean, both solved)"] = float(np.mean([r[label].path.cusps for _, r in both])) \
            if both else math.nan
    row["length ratio (median, both solved)"] = float(np.median(
        [r[lb].path.length / r[la].path.length for _, r in both])) if both else math.nan
    row["paths changed"] = sum(r[la].path != r[lb].path for _, r in both)
    row[f"{lb}: legs used"] = ", ".join(f"{k} {v}" for k, v in sorted(legs.items()))
    for label in (la, lb):
        row[f"{label}: median ms"] = float(np.median([r[label].planning_time for _, r in runs])) * 1e3
    return row


def _reverse_scene_row(s, r: dict, la: str, lb: str) -> dict:
    """One scene's row of the `reverse` suite: each planner's status, length, cusps and reason, and the legs and
    reversal arcs of the option."""
    row = {"scene": s.name}
    for label in (la, lb):
        res = r[label]
        row[f"{label}: status"] = res.status
        row[f"{label}: length_m"] = res.path.length if res.solved else math.nan
        row[f"{label}: cusps"] = res.path.cusps if res.solved else None
        row[f"{label}: reason"] = res.reason if not res.solved else ""
    art = r[lb].artefacts["star"]
    row[f"{lb}: legs"] = art.legs.label if r[lb].solved else ""
    row[f"{lb}: reversal arcs"] = art.reversal.params.arcs if art.reversal is not None else None
    return row
