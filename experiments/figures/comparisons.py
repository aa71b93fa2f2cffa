"""Figures that set two things side by side: fig. 10 (the Star maneuver of fig. 9 under the paper's rule and the
minimal one, at two d_mins where they differ, with its parameter tables) and several planners on one scene (legs
of PS driven in reverse against the paper's planner, beyond the paper, are `experiments.figures.reverse`'s)."""

from __future__ import annotations

import math
from pathlib import Path as FilePath

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Arc as MplArc
from matplotlib.patches import Circle, Patch, Rectangle
from matplotlib.patches import Polygon as MplPolygon

from experiments.figures.common import (
    OFFSET_STYLE,
    Report,
    checked_metrics,
    place_notes,
    plan_checked,
    report_figure,
    report_table,
)
from experiments.figures.queries import query_table
from starplanner import get_planner, load_scene
from starplanner.metrics import evaluate
from starplanner.path import Path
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
from starplanner.star.orientation import star_maneuver, star_parameters

# -- fig. 10: the Star maneuver ----------------------------------------------------------------------

D_MIN_STYLE = {"fill": False, "ls": ":", "color": "#1d3557", "lw": 1.3}  # the d_min a panel is drawn with
PLANNER_D_MIN_STYLE = {"fill": False, "ls": "--", "color": "#777777", "lw": 1.0}  # the planner's, on the scene
R_MIN_STYLE = {"fill": False, "ls": "-.", "color": "#b5179e", "lw": 1.0}


def contrast_d_min(beta: float, R: float) -> float:
    """The d_min (to 0.01 m) where the two Star rules differ most for a turn of `beta`: the middle of the
    interval in which the minimal rule needs 5 arcs and the paper's rule 2^3 = 8 (three more). One arc turns the
    heading by at most pi - alpha_min = 2 atan(d_min / R), so k arcs suffice from d_min = R tan(beta / 2k)."""
    lo, hi = R * math.tan(beta / 10), R * math.tan(beta / 8)
    return round(0.5 * (lo + hi), 2)


def fig10_d_mins(theta_i: float, theta_path: float, R: float, dm_paper: float) -> list[tuple[float, str]]:
    """The d_mins fig. 10 draws, each with why: the paper's d_min at fig. 9's start (the paper's fig. 10, where
    the rules differ by one arc) and `contrast_d_min` (a tighter start, where they differ by three)."""
    beta = star_parameters(theta_i, theta_path, 1.0, R).beta
    return [(dm_paper, "the paper's d_min at fig. 9's start (to the wall)"),
            (contrast_d_min(beta, R), "a tighter start, no scene, where the rules differ most")]


def _draw_maneuver(ax, P, p, half, scene=None, env=None, planner_d_min=None):
    """One panel of fig. 10: the Star maneuver of `p` about P (a square `2 half` wide), its d_min and r_min
    circles, theta_i, theta_path and beta; with `scene`, the scene and `env`'s offset polygons underneath."""
    if scene is not None:
        for poly in env.merged:
            draw_polygon(ax, poly, **OFFSET_STYLE)
        draw_scene(ax, scene, show_poses=False, label_obstacles=False)
    draw_path(ax, star_maneuver(P, p), None, step=0.002, lw=2.2)
    ax.add_patch(Circle(P, p.d_min, **D_MIN_STYLE))
    ax.add_patch(Circle(P, p.r_min, **R_MIN_STYLE))
    if planner_d_min is not None:
        ax.add_patch(Circle(P, planner_d_min, **PLANNER_D_MIN_STYLE))
    ax.plot(*P, "k+", ms=9, zorder=6)
    inner = max(p.r_min, planner_d_min or 0.0)  # beta is marked where no path runs: beyond r_min (and the
    rb = 0.5 * (inner + p.d_min) if p.d_min - inner > 0.25 * half else p.d_min + 0.07 * half  # planner's d_min)
    u = np.array([math.cos(p.theta_path), math.sin(p.theta_path)])
    tip = P + max(0.72 * half, rb + 0.1 * half) * u  # the label beyond beta's arc
    ax.annotate("", xy=tip, xytext=P, zorder=3, arrowprops={"arrowstyle": "->", "color": "#444", "lw": 1.0, "ls": ":"})
    ax.annotate(f"θ_path = {math.degrees(p.theta_path):.3f}°", tip, textcoords="offset points",
                xytext=(-4, 2), ha="right", va="bottom", fontsize=8, color="#444", zorder=8,
                bbox={"fc": "white", "ec": "none", "alpha": 0.85, "pad": 1})
    ui = np.array([math.cos(p.theta_i), math.sin(p.theta_i)])
    ax.annotate("", xy=P + rb * ui, xytext=P, zorder=3, arrowprops={"arrowstyle": "->", "color": "#2a9d3a", "lw": 1})
    a0, a1 = sorted((math.degrees(p.theta_i), math.degrees(p.theta_i) + p.sense * math.degrees(p.beta)))
    ax.add_patch(MplArc(P, 2 * rb, 2 * rb, theta1=a0, theta2=a1, color="#444", lw=1.0, zorder=3))  # outside r_min
    mid = math.radians(0.5 * (a0 + a1))
    ax.annotate("β", P + rb * np.array([math.cos(mid), math.sin(mid)]), textcoords="offset points",
                xytext=(8 * math.cos(mid), 8 * math.sin(mid)), fontsize=10, color="#444", ha="center",
                va="center", zorder=8)
    ax.set_aspect("equal")
    ax.set_xlim(P[0] - half, P[0] + half)
    ax.set_ylim(P[1] - half, P[1] + half)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.tick_params(labelsize=8)


def _fig10_legend(fig, planner_d_min, show_scene):
    handles = [Line2D([], [], color=FORWARD_COLOR, lw=2, label="forward arc"),
               Line2D([], [], color=REVERSE_COLOR, lw=2, ls="--", label="reverse arc"),
               Line2D([], [], color="k", marker="D", ls="", label="cusp"),
               Line2D([], [], color=D_MIN_STYLE["color"], ls=":", label="d_min circle (the panel's d_min)"),
               Line2D([], [], color=R_MIN_STYLE["color"], ls="-.", label="r_min circle (eq. 9)"),
               Line2D([], [], color="#444", ls=":", label="θ_path (PS leaves the start)"),
               Line2D([], [], color="#2a9d3a", label="θ_i (start heading)")]
    if show_scene:
        handles += [Line2D([], [], color=PLANNER_D_MIN_STYLE["color"], ls="--",
                           label=f"planner's d_min = {planner_d_min:.3f} m (both rules: 4 arcs)"),
                    Patch(facecolor=OFFSET_STYLE["facecolor"], edgecolor=OFFSET_STYLE["edgecolor"],
                          label="offset polygon (eq. 5)"),
                    Patch(facecolor="#7a7a7a", edgecolor="#333333", label="obstacle"),
                    Line2D([], [], color="k", lw=1.2, label="workspace wall")]
    fig.legend(handles=handles, loc="outside lower center", ncol=4, fontsize=8, frameon=False)


def star_detail(cfg: dict, out: FilePath) -> Report:
    """Fig. 10: the start maneuver of fig. 9 enlarged, paper rule beside minimal rule, and the parameter tables.

    The figure draws the maneuver of eqs. 6-9 under both rules (columns) at two d_mins where the rules differ
    (rows, `fig10_d_mins`): the paper's d_min at fig. 9's start, on the scene, and a tighter one. On the planner's
    own d_min (to the offset polygons and the workspace shrunk by d, so that the body stays clear) both rules
    give the same four arcs, so the planners' paths would show two identical panels; their numbers are in the
    parameter table, which gives the n each d_min yields.

    Parameters
    ----------
    cfg : dict
        The experiment's config: name, scene_path, planners (label -> {name, params}; their rules are the
        columns) and paper (the values printed for fig. 10).
    out : pathlib.Path
        The folder: `<name>.png/.pdf`, `<name>_parameters.csv/.md` (the paper's numbers against eqs. 6-9 and
        the planners') and `<name>_drawn.csv/.md` (each panel's d_min, why it is drawn and its maneuver).

    Returns
    -------
    Report
        The files; per planner its arcs, alpha, r_min, n and both d_min; per panel its arcs.
    """
    from starplanner.star.orientation import d_min_paper

    rep = Report()
    scene = load_scene(cfg["scene_path"])
    results = {label: plan_checked(scene, spec) for label, spec in cfg["planners"].items()}
    art = next(iter(results.values())).artefacts["star"]
    first = art.start  # where the maneuver is made (after a centring move, if the planner made one)
    move = first.centring
    P = np.array([scene.start.x + move * math.cos(scene.start.theta),
                  scene.start.y + move * math.sin(scene.start.theta)])
    dm_paper = d_min_paper(P, scene)
    st0 = first.star
    rules = {label: r.artefacts["star"].start.star.rule for label, r in results.items()}
    rows = _fig10_figure(scene, art.env, P, st0, dm_paper, list(rules.values()), out, cfg["name"], rep)
    rows += _planner_d_min_rows(P, st0, list(rules.values()))
    report_table(pd.DataFrame(rows), out, f"{cfg['name']}_drawn", rep, [
        "The maneuvers fig. 10 draws: eqs. 6-9 (orientation.star_parameters, then star_maneuver) at fig. 9's start"
        " pose and theta_path, under the paper's rule (2^n arcs) and the minimal rule (the fewest arcs that fit), "
        "at two d_mins where the rules differ. On the planner's own d_min both give four arcs, so the planners' "
        "paths would be two identical panels; fig10_parameters.md has the planners' measured numbers.",
        "min_clearance_on_scene_m: the body's smallest clearance to fig. 9's scene along the maneuver (shared "
        "collision model), for the panels drawn on the scene; the tighter d_min is drawn without a scene.",
    ])
    df, notes = _star_parameters_table(cfg["paper"], results, dm_paper, rep)
    report_table(df, out, f"{cfg['name']}_parameters", rep, notes)
    return rep


def _fig10_figure(scene, env, P, st0, dm_paper: float, rules: list, out: FilePath, name: str, rep: Report
                  ) -> list[dict]:
    """Fig. 10 itself: one row of panels per d_min of `fig10_d_mins`, one column per rule in `rules`, the maneuver
    about P from the planner's start parameters `st0`; the d_min `dm_paper` on `scene` (with `env`'s offset
    polygons). Writes `<name>.png/.pdf` into `rep`, adds each row's arcs to its numbers and returns the panels'
    rows of the `_drawn` table."""
    d_mins = fig10_d_mins(st0.theta_i, st0.theta_path, st0.R, dm_paper)
    fig, grid = plt.subplots(len(d_mins), len(rules), figsize=(5.4 * len(rules), 5.5 * len(d_mins) + 1.2),
                             layout="constrained", squeeze=False)
    rows = []
    for axes, (dm, why) in zip(grid, d_mins, strict=True):
        on_scene = dm == dm_paper
        arcs = {}
        for ax, rule in zip(axes, rules, strict=True):
            row = _fig10_panel(ax, P, st0, dm, why, rule, scene if on_scene else None, env)
            arcs[rule] = row["arcs"]
            rows.append(row)
        rep.numbers[f"drawn at d_min {dm:.3f} m: arcs"] = " / ".join(f"{r} {a}" for r, a in arcs.items())
    _fig10_legend(fig, st0.d_min, any(dm == dm_paper for dm, _ in d_mins))
    (_, w1), (_, w2) = d_mins[0], d_mins[-1]
    fig.suptitle(f"Fig. 10: the Star maneuver at fig. 9's start, θ_i = {math.degrees(st0.theta_i):.0f}° to θ_path = "
                 f"{math.degrees(st0.theta_path):.3f}° (β = {math.degrees(st0.beta):.3f}°, R = {st0.R:g} m)\n"
                 f"top: {w1}; bottom: {w2}", fontsize=11)
    report_figure(fig, out, name, rep)
    return rows


def _fig10_panel(ax, P, st0, dm: float, why: str, rule: str, scene, env) -> dict:
    """One panel of fig. 10: the maneuver under `rule` at d_min `dm`, on `scene` (then checked collision-free, as
    every path drawn here) or without one (None), drawn and titled. Returns its row of the `_drawn` table."""
    p = star_parameters(st0.theta_i, st0.theta_path, dm, st0.R, rule)
    maneuver = star_maneuver(P, p)
    clearance = math.nan
    if scene is not None:  # drawn on the scene: the body must stay clear of it, as on every path drawn here
        m = evaluate(maneuver, scene)
        assert m.collision_free, f"{rule} rule at d_min {dm}: {m.first_collision_what}"
        clearance = m.min_clearance
    half = 1.0 if scene is not None else 1.35 * dm
    _draw_maneuver(ax, P, p, half, scene, env, st0.d_min if scene is not None else None)
    head = f"paper rule (2^n arcs), n = {p.n}" if rule == "paper" else "minimal rule (fewest arcs)"
    ax.set_title(f"{head}, d_min = {dm:.2f} m: {p.arcs} arcs, {p.cusps} cusps\nα_min = "
                 f"{math.degrees(p.alpha_min):.3f}°, α = {math.degrees(p.alpha):.3f}°, r_min = {p.r_min:.3f} m,"
                 f" {maneuver.length:.3f} m long", fontsize=10)
    return {"d_min_m": dm, "why drawn": why, "rule": rule, "n": p.n, "arcs": p.arcs,
            "cusps": p.cusps, "alpha_min_deg": math.degrees(p.alpha_min),
            "alpha_deg": math.degrees(p.alpha), "r_min_m": p.r_min, "maneuver_length_m": maneuver.length,
            "min_clearance_on_scene_m": clearance}


def _planner_d_min_rows(P, st0, rules: list) -> list[dict]:
    """The `_drawn` table's rows for the planner's own d_min, not drawn: both rules agree there."""
    rows = []
    for rule in rules:
        p = star_parameters(st0.theta_i, st0.theta_path, st0.d_min, st0.R, rule)
        rows.append({"d_min_m": st0.d_min, "why drawn": "not drawn: the planner's d_min (to the offset polygon and "
                     "the shrunk wall), where both rules give the same maneuver", "rule": rule, "n": p.n,
                     "arcs": p.arcs, "cusps": p.cusps, "alpha_min_deg": math.degrees(p.alpha_min),
                     "alpha_deg": math.degrees(p.alpha), "r_min_m": p.r_min,
                     "maneuver_length_m": star_maneuver(P, p).length, "min_clearance_on_scene_m": math.nan})
    return rows


def _star_parameters_table(printed: dict, results: dict, dm_paper: float, rep: Report
                           ) -> tuple[pd.DataFrame, list[str]]:
    """Fig. 10's parameter table: eqs. 6-9 on the printed inputs, on our scene with the paper's d_min, and as the
    planner measured them, one set of columns per planner; and its notes. Adds each planner's key numbers to
    `rep`."""
    deg = math.radians
    theta_i, theta_path = deg(printed["theta_i"]), deg(printed["theta_path"])
    quantities = ["theta_path", "theta_i", "beta", "alpha_i", "d_min", "R", "alpha_min", "n", "alpha", "r_min",
                  "arcs", "cusps", "maneuver_length"]
    cols = {"quantity": quantities, "unit": ["deg", "deg", "deg", "deg", "m", "m", "deg", "", "deg", "m", "", "",
                                             "m"],
            "paper (printed)": [printed.get(q) for q in quantities]}

    def column(p, length=None):
        return [math.degrees(p.theta_path), math.degrees(p.theta_i), math.degrees(p.beta), math.degrees(p.alpha_i),
                p.d_min, p.R, math.degrees(p.alpha_min), p.n, math.degrees(p.alpha), p.r_min, p.arcs, p.cusps, length]

    on_printed = {}
    for label, r in results.items():
        st = r.artefacts["star"].start.star
        rule = st.rule
        on_printed[label] = eq = star_parameters(theta_i, theta_path, printed["d_min"], printed["R"], rule)
        cols[f"{label}: eqs. 6-9 on printed inputs"] = column(eq)
        ours = star_parameters(st.theta_i, st.theta_path, dm_paper, st.R, rule)
        cols[f"{label}: eqs. 6-9, paper's d_min on our scene"] = column(ours)
        cols[f"{label}: measured on our scene"] = column(st, Path(r.path.primitives[: 1 + st.arcs]).length)
        rep.numbers[f"{label}: arcs"] = st.arcs
        rep.numbers[f"{label}: alpha deg"] = round(math.degrees(st.alpha), 3)
        rep.numbers[f"{label}: r_min m"] = round(st.r_min, 4)
        rep.numbers[f"{label}: n"] = st.n
        rep.numbers[f"{label}: d_min paper / planner m"] = f"{dm_paper:.4f} / {st.d_min:.4f}"
        if rule == "paper":
            rep.numbers["n under the paper's d_min / the planner's"] = f"{ours.n} / {st.n}"
    df = pd.DataFrame(cols)
    for c in df.columns[2:]:
        df[c] = df[c].astype(object)
    eq = on_printed.get("paper", next(iter(on_printed.values())))
    R = printed["R"]
    paper_alpha = deg(printed["alpha"])
    return df, [
        "Printed: the values in the paper's text for fig. 10. eqs. 6-9 (orientation.star_parameters): alpha_min = "
        "2 atan(R / d_min); n = log2(beta / (pi - alpha_min)) rounded up; alpha = alpha_i + (2^n - 1)/2^n beta; "
        "r_min = R / tan(alpha / 2); the minimal rule uses k = ceil(beta / (pi - alpha_min)) arcs of beta / k each "
        "(alpha = pi - beta / k). alpha_i = pi - beta: the paper calls it the complement of beta; it is the "
        "supplement.",
        f"The paper prints alpha = {printed['alpha']} deg and r_min = {printed['r_min']} m, but its own eq. 7 on its "
        f"own inputs gives alpha = {math.degrees(eq.alpha):.3f} deg (n = {eq.n}) and eq. 9 then r_min = "
        f"{eq.r_min:.3f} m. {printed['alpha']} deg would give r_min = {R / math.tan(paper_alpha / 2):.3f} m, and "
        f"{printed['r_min']} m would need alpha of about {math.degrees(2 * math.atan(R / printed['r_min'])):.1f} deg: "
        "the printed pair is consistent with neither the equations nor each other. This table reports both and "
        "does not fit the scene to the printed values.",
        f"d_min two ways on our scene (starplanner/suites/fig9.json): as the paper defines it, the distance from the "
        f"tracking point to the nearest obstacle or the physical workspace limit, {dm_paper:.4f} m "
        "(orientation.d_min_paper; the 'paper's d_min' columns, and the dotted circle in the figure); and as the "
        "planner measures it, to the offset polygons and the workspace shrunk by d, so that the whole body stays "
        "clear (the 'measured' columns, and the dashed circle). Each column's n is what eqs. 6-9 give on its d_min.",
        "Measured: the planner's own parameters on the reconstructed scene, built so that theta_path = 109.544 deg "
        "and the paper's d_min = 0.82 m (experiments/fig9_scene.py); cusps count the one after the initial straight "
        "move and those between arcs; maneuver_length is the straight move plus the arcs.",
        "The paper calls n the number of arc pairs; under its rule the maneuver has 2^n arcs (4 for n = 2).",
    ]


def side_by_side(cfg: dict, out: FilePath) -> Report:
    """One scene, several planners, one panel each (their paths validated by the shared checker), one legend
    for all under them, and a zoom of every place where a path's cusps cluster (a turn on the spot).

    Parameters
    ----------
    cfg : dict
        The experiment's config: name, scene_path, planners (label -> {name, params, time_limit, seed}),
        title and footprints (optional), and `queries` (optional: {scenes: glob, planners: [...]}, every
        matching scene file planned by each planner, `queries.query_table`).
    out : pathlib.Path
        The folder: `<name>.png/.pdf` and `<name>_table.csv/.md` (status, length, cusps, time, clearance);
        with `queries`, `<name>_queries.csv/.md` too.

    Returns
    -------
    Report
        The files; each panel's title.
    """
    from starplanner.plot import cusp_clusters, draw_zoom, format_time

    rep = Report()
    scene = load_scene(cfg["scene_path"])
    specs = cfg["planners"]
    results = {}
    for label, spec in specs.items():
        planner = get_planner(spec["name"], **spec.get("params", {}))
        results[label] = planner.plan(scene, time_limit=spec.get("time_limit"), seed=spec.get("seed"))
    zooms = [(k, box) for k, r in enumerate(results.values()) if r.solved for box in cusp_clusters(r.path, scene)]
    n = len(specs)
    fig = plt.figure(figsize=(7.0 * n + (4.4 if zooms else 0.0), 6.6), layout="constrained")
    gs = fig.add_gridspec(1, n + (1 if zooms else 0), width_ratios=[1] * n + ([0.62] if zooms else []))
    axes = [fig.add_subplot(gs[0, k]) for k in range(n)]
    rows, notes, dirs, cusps = [], [], set(), False
    for ax, (label, r) in zip(axes, results.items(), strict=True):
        draw_scene(ax, scene, label_obstacles=False, avoid=[path_outline(r.path)])
        if r.solved:
            m = checked_metrics(r, scene)
            draw_path(ax, r.path, scene, footprints=cfg.get("footprints", 10))
            dirs |= {p.direction for p in r.path.primitives if p.length > 0}
            cusps |= m.cusps > 0
            title = f"{label}\n{m.length:.2f} m, {m.cusps} cusps, planned in {format_time(r.planning_time)}"
            rows.append({"planner": label, "status": r.status, "length_m": m.length, "cusps": m.cusps,
                         "time_s": r.planning_time, "min_clearance_m": m.min_clearance})
        else:
            title = f"{label}\n{r.status} after {format_time(r.planning_time)} (why: in the panel)"
            notes.append((ax, scene, r.reason or "no reason given", []))
            rows.append({"planner": label, "status": r.status})
        ax.set_title(title, fontsize=11)
        rep.numbers[label] = title.split("\n", 1)[1]
    if zooms:
        zgs = gs[0, n].subgridspec(len(zooms), 1)
        for z, (k, box) in enumerate(zooms):
            label, r = list(results.items())[k]
            tag = chr(ord("A") + z)
            zax = fig.add_subplot(zgs[z, 0])
            draw_zoom(zax, scene, r.path, box, tag, host=axes[k])
            zax.set_title(f"{tag}: {label} ({zax.get_xlim()[1] - zax.get_xlim()[0]:.2g} m wide)", fontsize=10)
    handles = [Line2D([], [], color=START_COLOR, marker="o", lw=1.8, label="start (heading)"),
               Line2D([], [], color=GOAL_COLOR, marker="o", lw=1.8, label="goal (heading)")]
    handles += [h for h, shown in (
        (Line2D([], [], color=FORWARD_COLOR, lw=2, label="forward"), 1 in dirs),
        (Line2D([], [], color=REVERSE_COLOR, lw=2, ls="--", label="reverse"), -1 in dirs),
        (Line2D([], [], color="k", marker="D", ls="", label="cusp"), cusps),
        (MplPolygon(np.zeros((3, 2)), closed=True, fill=False, edgecolor="#555555", lw=0.6, label="footprint"),
         bool(dirs) and cfg.get("footprints", 10) > 0),
        (Rectangle((0, 0), 1, 1, fill=False, edgecolor="k", ls=":", label="zoomed (A, B, ...)"), bool(zooms)))
        if shown]
    handles.append(Patch(facecolor="#7a7a7a", edgecolor="#333333", label="obstacle"))
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), fontsize=10, frameon=False)
    fig.suptitle(cfg.get("title", scene.name), fontsize=12)
    place_notes(fig, notes)
    report_figure(fig, out, cfg["name"], rep)
    report_table(pd.DataFrame(rows), out, f"{cfg['name']}_table", rep)
    if "queries" in cfg:
        query_table(cfg["queries"], out, f"{cfg['name']}_queries", rep)
    return rep
