"""The paper's figures of the planner's stages: fig. 3 (offset polygons), fig. 4 and A2 (the preliminary path PA
and Taha's labels) and figs. 9 and 11 (offsets, PA, PS and the complete path PC), each a function from a config
to the files it writes."""

from __future__ import annotations

import math
from pathlib import Path as FilePath

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon as MplPolygon
from matplotlib.patches import Rectangle
from shapely.geometry import LineString

from experiments.figures.common import (
    OFFSET_STYLE,
    Report,
    legend_below,
    plan_checked,
    report_figure,
    report_table,
    scene_handles,
)
from starplanner import load_scene
from starplanner.metrics import evaluate
from starplanner.path import Path
from starplanner.plot import (
    FORWARD_COLOR,
    REVERSE_COLOR,
    cusp_clusters,
    cusp_count,
    draw_path,
    draw_polygon,
    draw_scene,
    draw_zoom,
    path_outline,
)
from starplanner.star.offset import offset_environment
from starplanner.star.shortest import dijkstra, taha
from starplanner.star.visibility import paper_graph

# -- fig. 3: offsets ----------------------------------------------------------------------------------

def offsets(cfg: dict, out: FilePath) -> Report:
    """Fig. 3: the environment with each polygon's offset (eqs. 1-5) and its z.

    Parameters
    ----------
    cfg : dict
        The experiment's config: name, scene_path and mitre_limit (optional).
    out : pathlib.Path
        The folder: `<name>.png/.pdf` and the table `<name>_offsets.csv/.md` (d, alpha, z per polygon).

    Returns
    -------
    Report
        The files and each polygon's z.
    """
    rep = Report()
    scene = load_scene(cfg["scene_path"])
    env = offset_environment(scene, cfg.get("mitre_limit"))
    fig, ax = plt.subplots(figsize=(9, 7.9), layout="constrained")
    draw_scene(ax, scene, show_poses=False, label_obstacles=False)
    rows = []
    for op in env.polygons:
        draw_polygon(ax, op.polygon, **OFFSET_STYLE)
        c = op.source.centroid
        ax.annotate(f"z = {op.z:.3f} m\n2α = {math.degrees(2 * op.alpha):.1f}°", (c.x, c.y - 0.2),
                    ha="center", va="top", fontsize=8, color="#7a4a00", zorder=7,
                    bbox={"boxstyle": "round", "fc": "white", "ec": "#e08a00", "alpha": 0.85})
        rows.append({"polygon": op.index + 1, "vertices": len(op.source.exterior.coords) - 1,
                     "sharpest_vertex_deg": math.degrees(2 * op.alpha), "alpha_deg": math.degrees(op.alpha),
                     "z_eq5_m": op.z_eq5, "z_used_m": op.z})
    ax.set_title(f"Fig. 3: offset polygons (R = {env.R:g} m, d = {env.d:.4f} m)")
    legend_below(fig, scene_handles(poses=False, offsets="offset polygon (eq. 5)"))
    report_figure(fig, out, cfg["name"], rep)
    report_table(pd.DataFrame(rows), out, f"{cfg['name']}_offsets", rep,
                  [f"d = sqrt(L^2 + W^2) / 2 = {env.d:.6f} m (eq. 1); z = R - R sin(alpha) + d sin(alpha) (eq. 5);"
                   " z_used = max(z, d)."])
    rep.numbers.update({f"z[{r['polygon']}]": round(r["z_used_m"], 4) for r in rows})
    return rep


# -- fig. 4 and A2: PA and Taha's labels -----------------------------------------------------------

def preliminary_path(cfg: dict, out: FilePath) -> Report:
    """Fig. 4 (PA) and, with `labels: true`, fig. A2: appendix I's numbering and Taha's label table.

    Parameters
    ----------
    cfg : dict
        The experiment's config: name, scene_path, mitre_limit (optional) and labels (optional).
    out : pathlib.Path
        The folder: `<name>.png/.pdf` and, with labels, `<name>_labels.csv/.md`.

    Returns
    -------
    Report
        The files; K, PA's length by Taha and by Dijkstra, PA's nodes (and how many labels are shortest).
    """
    rep = Report()
    scene = load_scene(cfg["scene_path"])
    env = offset_environment(scene, cfg.get("mitre_limit"))
    g, owner = paper_graph(env, (scene.start.x, scene.start.y), (scene.goal.x, scene.goal.y))
    M = g.matrix()
    t = taha(M, "paper")
    best = dijkstra(g.adjacency(), g.start, g.goal)
    pa = g.nodes[list(t.nodes)]
    fig, ax = plt.subplots(figsize=(9, 7.9), layout="constrained")
    draw_scene(ax, scene, show_poses=not cfg.get("labels"), label_obstacles=False,
               avoid=[LineString(pa)] if len(pa) > 1 else [])
    for op in env.polygons:
        draw_polygon(ax, op.polygon, **OFFSET_STYLE)
    for i, j in g.edges:
        if cfg.get("labels"):
            ax.plot(*g.nodes[[i, j]].T, color="#bbbbbb", lw=0.4, zorder=1)
    ax.plot(pa[:, 0], pa[:, 1], "-o", color="#111111", lw=2, ms=4, zorder=6)
    if cfg.get("labels"):
        for k, (x, y) in enumerate(g.nodes):
            ax.annotate(str(k + 1), (x, y), textcoords="offset points", xytext=(3, 3), fontsize=7, zorder=8,
                        color="#003c8f" if owner[k] >= 0 else "#8e2ab3")
        ax.set_title(f"Fig. A2: shortest path between S (1) and T ({len(g.nodes)}); K = {len(g.nodes)} points")
    else:
        ax.set_title(f"Fig. 4: preliminary shortest path PA, length {t.length:.3f} m")
    handles = [Line2D([], [], color="#111111", marker="o", ms=4, lw=2, label="PA (Taha's algorithm)"),
               *scene_handles(poses=not cfg.get("labels"), offsets="offset polygons")]
    if cfg.get("labels"):
        handles[1:1] = [Line2D([], [], color="#bbbbbb", lw=0.8, label="visibility graph edges"),
                        Line2D([], [], color="#003c8f", marker="$7$", ls="", label="offset vertex (its number)"),
                        Line2D([], [], color="#8e2ab3", marker="$1$", ls="", label="start (1) and target (K)")]
    legend_below(fig, handles)
    report_figure(fig, out, cfg["name"], rep)
    rep.numbers.update({"K": len(g.nodes), "PA length (Taha)": round(t.length, 4),
                        "PA length (Dijkstra)": round(best.length, 4),
                        "PA nodes": "-".join(str(n + 1) for n in t.nodes)})
    if cfg.get("labels"):
        exact = taha(M, "exact").labels
        rows = []
        for k, ((u, j), (ue, _)) in enumerate(zip(t.labels, exact, strict=True)):
            rows.append({"point": k + 1, "polygon": owner[k] + 1 if owner[k] >= 0 else "S" if k == 0 else "T",
                         "x": g.nodes[k, 0], "y": g.nodes[k, 1], "u_i": u, "predecessor": j + 1,
                         "label": f"[{u:.4f}, {j + 1}]", "shortest_u_i": ue,
                         "paper_label_is_shortest": bool(abs(u - ue) < 1e-9)})
        report_table(pd.DataFrame(rows), out, f"{cfg['name']}_labels", rep, [
            "Labels [u_i, j] (eqs. A5-A6) from Taha's algorithm exactly as appendix I prints it (forward pass eq. A3,"
            " backward correction eq. A4 stopping at the first unchanged label); numbering as fig. A1: start = 1, "
            "each offset polygon's vertices clockwise, target = K. Predecessor 0 marks the start ([0, 0]).",
            "shortest_u_i is the true shortest distance (the same recursion iterated to a fixed point); where "
            "paper_label_is_shortest is false the early stop left a label too long.",
        ])
        rep.numbers["labels equal to shortest"] = f"{sum(r['paper_label_is_shortest'] for r in rows)}/{len(rows)}"
    return rep


# -- fig. 9 and 11: the pipeline's stages ------------------------------------------------------------

def pipeline(cfg: dict, out: FilePath) -> Report:
    """Fig. 9 / fig. 11: offset polygons, PA, PS and the complete path PC.

    Parameters
    ----------
    cfg : dict
        The experiment's config: name, scene_path, planner ({name, params}) and the drawing's title, show_ps,
        pa_alpha and footprints (optional).
    out : pathlib.Path
        The folder: `<name>.png/.pdf` and `<name>_stages.csv/.md` (length and pieces of PA, PS and PC).

    Returns
    -------
    Report
        The files; lengths, cusps, theta_path and how each end was met.
    """
    rep = Report()
    scene = load_scene(cfg["scene_path"])
    result = plan_checked(scene, cfg["planner"])
    art = result.artefacts["star"]
    pa = art.pa_points
    boxes = cusp_clusters(result.path, scene)  # a turn on the spot: zoomed beside the scene
    fig = plt.figure(figsize=(9 + (4.6 if boxes else 0.0), 8.0), layout="constrained")
    gs = fig.add_gridspec(1, 2 if boxes else 1, width_ratios=[9, 4.6] if boxes else [1])
    ax = fig.add_subplot(gs[0, 0])
    side_gs = gs[0, 1].subgridspec(len(boxes) + 1, 1, height_ratios=[1] * len(boxes) + [0.5]) if boxes else None
    draw_scene(ax, scene, label_obstacles=False, avoid=[path_outline(result.path), LineString(pa)])
    _draw_stages(ax, cfg, scene, result)
    for k, box in enumerate(boxes):
        _draw_stage_zoom(fig.add_subplot(side_gs[k, 0]), chr(ord("A") + k), box, ax, cfg, scene, result)
    handles = _pipeline_handles(cfg, result, zoomed=bool(boxes))
    if boxes:  # the legend under the zooms, beside the scene
        lax = fig.add_subplot(side_gs[-1, 0])
        lax.axis("off")
        lax.legend(handles=handles, loc="upper center", ncol=2, fontsize=9, frameon=False)
    else:
        legend_below(fig, handles, ncol=min(len(handles), 6))
    m = evaluate(result.path, scene)
    ax.set_title(cfg.get("title", scene.name) + f"\nPC: {m.length:.3f} m, {m.cusps} cusps; "
                 f"start: {art.start.kind}, goal: {art.goal.kind}")
    report_figure(fig, out, cfg["name"], rep)
    theta_path = math.degrees(math.atan2(*(pa[1] - pa[0])[::-1]))
    rep.numbers.update({"PA length": round(art.pa.length, 4), "PC length": round(m.length, 4), "cusps": m.cusps,
                        "theta_path (PS leaves start) deg": round(theta_path, 4), "start": art.start.kind,
                        "goal": art.goal.kind, "valid": m.valid})
    rows = [{"stage": "PA", "length_m": art.pa.length, "pieces": len(pa) - 1},
            {"stage": "PS", "length_m": Path(art.ps.primitives).length, "pieces": len(art.ps.primitives)},
            {"stage": "PC", "length_m": m.length, "pieces": len(result.path.primitives)}]
    report_table(pd.DataFrame(rows), out, f"{cfg['name']}_stages", rep)
    return rep


def _draw_stages(a, cfg: dict, scene, result, zoom: bool = False) -> None:
    """The pipeline's stages on `a`: offset polygons, PA (dotted), PS (with the config's `show_ps`) and PC (with
    the config's footprints, except in a zoom)."""
    art = result.artefacts["star"]
    pa = art.pa_points
    for poly in art.env.merged:
        draw_polygon(a, poly, **OFFSET_STYLE)
    a.plot(pa[:, 0], pa[:, 1], ":", color="#555555", lw=1.5, zorder=3, alpha=cfg.get("pa_alpha", 0.9))
    if cfg.get("show_ps", True):
        draw_path(a, Path(art.ps.primitives), color_fwd="#2a9d3a", lw=1.0, zorder=3, alpha=0.8)
    draw_path(a, result.path, scene, footprints=0 if zoom else cfg.get("footprints", 0),
              step=0.002 if zoom else None, cusp_size=4 if zoom else 5)


def _draw_stage_zoom(zax, tag: str, box, host, cfg: dict, scene, result) -> None:
    """Zoom `tag` of the stages: the square around `box` on `zax`, marked in `host`, titled with its cusps."""
    draw_zoom(zax, scene, None, box, tag, host=host)
    _draw_stages(zax, cfg, scene, result, zoom=True)
    side = zax.get_xlim()[1] - zax.get_xlim()[0]
    zax.set_title(f"{tag}: {cusp_count(result.path, box)} cusps, a square {side:.2g} m wide", fontsize=10)
    zax.tick_params(labelsize=8)
    zax.set_xlabel("x (m)", fontsize=9)
    zax.set_ylabel("y (m)", fontsize=9)


def _pipeline_handles(cfg: dict, result, zoomed: bool) -> list:
    """The legend of fig. 9 / 11: start and goal, the stages drawn, PC's directions and cusps, footprints, the
    scene's obstacles and, if `zoomed`, the zoom's square."""
    dirs = {p.direction for p in result.path.primitives if p.length > 0}
    handles = [*scene_handles(poses=True, offsets="offset polygons")[:2],
               Line2D([], [], color="#555555", ls=":", lw=1.5, label="PA")]
    if cfg.get("show_ps", True):
        handles.append(Line2D([], [], color="#2a9d3a", lw=1, label="PS"))
    handles.append(Line2D([], [], color=FORWARD_COLOR, lw=2, label="PC, forward"))
    if -1 in dirs:
        handles.append(Line2D([], [], color=REVERSE_COLOR, lw=2, ls="--", label="PC, reverse"))
    if result.path.cusps:
        handles.append(Line2D([], [], color="k", marker="D", ls="", label="cusp"))
    if cfg.get("footprints", 0):
        handles.append(MplPolygon(np.zeros((3, 2)), closed=True, fill=False, edgecolor="#555555", lw=0.6,
                                  label="footprint"))
    handles += scene_handles(poses=False, offsets="offset polygons")
    if zoomed:
        handles.append(Rectangle((0, 0), 1, 1, fill=False, edgecolor="k", ls=":", label="zoomed (A)"))
    return handles
