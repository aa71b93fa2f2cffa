"""The paper's figures and tables, each a function from a config to files it writes.

Every function returns a `Report`: the files written and the key numbers, which the runner prints.
Every path drawn has passed the shared validator (planners' `plan` guarantees it; `_solve` re-checks).
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass, field
from pathlib import Path as FilePath
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Arc as MplArc
from matplotlib.patches import Circle

from experiments.reporting import save_figure, write_table
from starplanner import get_planner, load_scene
from starplanner.metrics import evaluate
from starplanner.path import Path
from starplanner.plot import FORWARD_COLOR, REVERSE_COLOR, draw_path, draw_polygon, draw_scene
from starplanner.star.offset import offset_environment
from starplanner.star.orientation import star_parameters
from starplanner.star.shortest import dijkstra, taha
from starplanner.star.visibility import paper_graph

OFFSET_STYLE = {"facecolor": "#f4a23a22", "edgecolor": "#e08a00", "linewidth": 1.3, "zorder": 1}


@dataclass
class Report:
    files: list[FilePath] = field(default_factory=list)
    numbers: dict[str, Any] = field(default_factory=dict)


def _save(fig, out: FilePath, stem: str, report: Report) -> None:
    report.files += save_figure(fig, out, stem, ("png", "pdf"), dpi=150)


def _write_table(df: pd.DataFrame, out: FilePath, stem: str, report: Report, notes: list[str] = ()) -> None:
    report.files += write_table(df, out, stem, notes)


def _plan(scene, spec: dict):
    planner = get_planner(spec["name"], **spec.get("params", {}))
    result = planner.plan(scene)
    if not result.solved:
        raise RuntimeError(f"{spec['name']} did not solve {scene.name}: {result.reason}")
    m = evaluate(result.path, scene)
    assert m.valid, m.problems  # plan() already validated; a figure must never show an invalid path
    return result


def _legend(ax, extra=()):
    """Forward, reverse and cusp entries only for what `ax` shows (as drawn by `draw_path`), then `extra`."""
    drawn = {(ln.get_color(), ln.get_linestyle(), ln.get_marker()) for ln in ax.get_lines()}
    handles = [h for h, shown in (
        (Line2D([], [], color=FORWARD_COLOR, lw=2, label="forward"), (FORWARD_COLOR, "-", "None") in drawn),
        (Line2D([], [], color=REVERSE_COLOR, lw=2, ls="--", label="reverse"), (REVERSE_COLOR, "--", "None") in drawn),
        (Line2D([], [], color="k", marker="D", ls="", label="cusp"), any(m == "D" for _, _, m in drawn)))
        if shown] + list(extra)
    ax.legend(handles=handles, loc="best", fontsize=8, framealpha=0.9)


# -- fig. 3: offsets ----------------------------------------------------------------------------------

def offsets(cfg: dict, out: FilePath) -> Report:
    """Fig. 3: the environment with each polygon's offset (eqs. 1-5) and its z."""
    rep = Report()
    scene = load_scene(cfg["scene_path"])
    env = offset_environment(scene, cfg.get("mitre_limit"))
    fig, ax = plt.subplots(figsize=(9, 7.5))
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
    ax.legend(handles=[Line2D([], [], color="#e08a00", lw=1.5, label="offset polygon (eq. 5)")], loc="upper left")
    _save(fig, out, cfg["name"], rep)
    _write_table(pd.DataFrame(rows), out, f"{cfg['name']}_offsets", rep,
                 [f"d = sqrt(L^2 + W^2) / 2 = {env.d:.6f} m (eq. 1); z = R - R sin(alpha) + d sin(alpha) (eq. 5);"
                  " z_used = max(z, d)."])
    rep.numbers.update({f"z[{r['polygon']}]": round(r["z_used_m"], 4) for r in rows})
    return rep


# -- fig. 4 and A2: PA and Taha's labels -----------------------------------------------------------

def preliminary_path(cfg: dict, out: FilePath) -> Report:
    """Fig. 4 (PA) and, with `labels: true`, fig. A2: appendix I's numbering and Taha's label table."""
    rep = Report()
    scene = load_scene(cfg["scene_path"])
    env = offset_environment(scene, cfg.get("mitre_limit"))
    g, owner = paper_graph(env, (scene.start.x, scene.start.y), (scene.goal.x, scene.goal.y))
    M = g.matrix()
    t = taha(M, "paper")
    best = dijkstra(g.adjacency(), g.start, g.goal)
    fig, ax = plt.subplots(figsize=(9, 7.5))
    draw_scene(ax, scene, show_poses=not cfg.get("labels"), label_obstacles=False)
    for op in env.polygons:
        draw_polygon(ax, op.polygon, **OFFSET_STYLE)
    for i, j in g.edges:
        if cfg.get("labels"):
            ax.plot(*g.nodes[[i, j]].T, color="#bbbbbb", lw=0.4, zorder=1)
    pa = g.nodes[list(t.nodes)]
    ax.plot(pa[:, 0], pa[:, 1], "-o", color="#111111", lw=2, ms=4, zorder=6, label="PA (Taha's algorithm)")
    if cfg.get("labels"):
        for k, (x, y) in enumerate(g.nodes):
            ax.annotate(str(k + 1), (x, y), textcoords="offset points", xytext=(3, 3), fontsize=7, zorder=8,
                        color="#003c8f" if owner[k] >= 0 else "#8e2ab3")
        ax.set_title(f"Fig. A2: shortest path between S (1) and T ({len(g.nodes)}); K = {len(g.nodes)} points")
    else:
        ax.set_title(f"Fig. 4: preliminary shortest path PA, length {t.length:.3f} m")
    ax.legend(loc="upper left", fontsize=8)
    _save(fig, out, cfg["name"], rep)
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
        _write_table(pd.DataFrame(rows), out, f"{cfg['name']}_labels", rep, [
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
    """Fig. 9 / fig. 11: offset polygons, PA, PS and the complete path PC."""
    rep = Report()
    scene = load_scene(cfg["scene_path"])
    result = _plan(scene, cfg["planner"])
    art = result.artefacts["star"]
    fig, ax = plt.subplots(figsize=(9, 7.5))
    draw_scene(ax, scene, label_obstacles=False)
    for poly in art.env.merged:
        draw_polygon(ax, poly, **OFFSET_STYLE)
    pa = art.pa_points
    ax.plot(pa[:, 0], pa[:, 1], ":", color="#555555", lw=1.5, zorder=3, alpha=cfg.get("pa_alpha", 0.9))
    if cfg.get("show_ps", True):
        draw_path(ax, Path(art.ps.primitives), color_fwd="#2a9d3a", lw=1.0, zorder=3, alpha=0.8)
    draw_path(ax, result.path, scene, footprints=cfg.get("footprints", 0))
    extra = [Line2D([], [], color="#555555", ls=":", label="PA"), Line2D([], [], color="#e08a00", label="offsets")]
    if cfg.get("show_ps", True):
        extra.append(Line2D([], [], color="#2a9d3a", lw=1, label="PS"))
    _legend(ax, extra)
    m = evaluate(result.path, scene)
    ax.set_title(cfg.get("title", scene.name) + f"\nPC: {m.length:.3f} m, {m.cusps} cusps; "
                 f"start: {art.start.kind}, goal: {art.goal.kind}")
    _save(fig, out, cfg["name"], rep)
    theta_path = math.degrees(math.atan2(*(pa[1] - pa[0])[::-1]))
    rep.numbers.update({"PA length": round(art.pa.length, 4), "PC length": round(m.length, 4), "cusps": m.cusps,
                        "theta_path (PS leaves start) deg": round(theta_path, 4), "start": art.start.kind,
                        "goal": art.goal.kind, "valid": m.valid})
    rows = [{"stage": "PA", "length_m": art.pa.length, "pieces": len(pa) - 1},
            {"stage": "PS", "length_m": Path(art.ps.primitives).length, "pieces": len(art.ps.primitives)},
            {"stage": "PC", "length_m": m.length, "pieces": len(result.path.primitives)}]
    _write_table(pd.DataFrame(rows), out, f"{cfg['name']}_stages", rep)
    return rep


# -- fig. 10: the Star maneuver ----------------------------------------------------------------------

def _draw_star(ax, scene, result, title):
    art = result.artefacts["star"]
    st = art.start.star
    P = np.array([scene.start.x, scene.start.y])
    for poly in art.env.merged:
        draw_polygon(ax, poly, **OFFSET_STYLE)
    draw_scene(ax, scene, show_poses=False, label_obstacles=False)
    n_prims = 1 + st.arcs
    draw_path(ax, Path(result.path.primitives[:n_prims + 2]), scene, step=0.002, lw=2.2)
    ax.add_patch(Circle(P, st.d_min, fill=False, ls="--", color="#777777", lw=1))
    ax.add_patch(Circle(P, st.r_min, fill=False, ls="-.", color="#b5179e", lw=1))
    u = np.array([math.cos(st.theta_path), math.sin(st.theta_path)])
    ax.annotate("", xy=P + 0.95 * u, xytext=P, zorder=2,
                arrowprops={"arrowstyle": "->", "color": "#444", "lw": 1.0, "ls": ":"})
    ax.text(*(P + 0.8 * u + [0.04, 0.0]), f"θ_path = {math.degrees(st.theta_path):.3f}°", fontsize=8)
    ui = np.array([math.cos(st.theta_i), math.sin(st.theta_i)])
    ax.annotate("", xy=P + 0.3 * ui, xytext=P, zorder=2, arrowprops={"arrowstyle": "->", "color": "#2a9d3a", "lw": 1})
    ax.text(*(P + 0.55 * ui + [0.04, 0.0]), f"θ_i = {math.degrees(st.theta_i):.0f}°", fontsize=8, color="#2a9d3a")
    a0, a1 = sorted((math.degrees(st.theta_i), math.degrees(st.theta_i) + st.sense * math.degrees(st.beta)))
    ax.add_patch(MplArc(P, 0.5, 0.5, theta1=a0, theta2=a1, color="#444", lw=0.8, zorder=2))
    mid = math.radians(0.5 * (a0 + a1))
    ax.text(P[0] + 0.29 * math.cos(mid), P[1] + 0.29 * math.sin(mid), "β", fontsize=9, color="#444")
    ax.text(P[0] - 0.95, P[1] + 0.92,
            f"β = {math.degrees(st.beta):.3f}°\nα = {math.degrees(st.alpha):.3f}°\n"
            f"α_min = {math.degrees(st.alpha_min):.3f}°\nd_min = {st.d_min:.3f} m\n"
            f"r_min = {st.r_min:.3f} m\narcs = {st.arcs}" + (f", n = {st.n}" if st.n is not None else ""),
            fontsize=8, va="top", bbox={"fc": "white", "ec": "#999", "alpha": 0.9})
    ax.set_xlim(P[0] - 1.0, P[0] + 1.0)
    ax.set_ylim(P[1] - 1.0, P[1] + 1.0)
    ax.set_title(title, fontsize=10)
    _legend(ax, [Line2D([], [], color="#777777", ls="--", label="d_min circle"),
                 Line2D([], [], color="#b5179e", ls="-.", label="r_min circle")])


def star_detail(cfg: dict, out: FilePath) -> Report:
    """Fig. 10: the start maneuver of fig. 9 enlarged, paper rule beside minimal rule, and the parameter table.

    d_min two ways: as the paper defines it (to the nearest obstacle or the real workspace limit,
    `orientation.d_min_paper`) and as the planner measures it (to the offset polygons and the workspace shrunk by
    d, so that the body stays clear); the table gives the n each one yields under eqs. 6-9."""
    from starplanner.star.orientation import d_min_paper

    rep = Report()
    scene = load_scene(cfg["scene_path"])
    results = {label: _plan(scene, spec) for label, spec in cfg["planners"].items()}
    first = next(iter(results.values())).artefacts["star"].start  # where the maneuver is made (after a centring
    move = first.centring  # move, if the planner made one)
    P = (scene.start.x + move * math.cos(scene.start.theta), scene.start.y + move * math.sin(scene.start.theta))
    dm_paper = d_min_paper(P, scene)
    fig, axes = plt.subplots(1, len(results), figsize=(6.2 * len(results), 6.4))
    for ax, (label, r) in zip(np.atleast_1d(axes), results.items(), strict=True):
        st = r.artefacts["star"].start.star
        _draw_star(ax, scene, r, f"{label} rule: {st.arcs} arcs, {st.cusps} cusps")
        ax.add_patch(Circle(P, dm_paper, fill=False, ls=":", color="#1d3557", lw=1.2))
        handles = ax.get_legend().legend_handles
        for h in handles:
            if h.get_label() == "d_min circle":
                h.set_label(f"planner's d_min = {st.d_min:.3f} m")
        ax.legend(handles=[*handles, Line2D([], [], color="#1d3557", ls=":",
                                            label=f"paper's d_min = {dm_paper:.3f} m")],
                  loc="best", fontsize=8, framealpha=0.9)
    fig.suptitle("Fig. 10: initial orientation maneuver (Star method) of fig. 9", fontsize=12)
    _save(fig, out, cfg["name"], rep)

    printed = cfg["paper"]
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
    notes = [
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
        f"d_min two ways on our scene (experiments/scenes/fig9.json): as the paper defines it, the distance from the "
        f"tracking point to the nearest obstacle or the physical workspace limit, {dm_paper:.4f} m "
        "(orientation.d_min_paper; the 'paper's d_min' columns, and the dotted circle in the figure); and as the "
        "planner measures it, to the offset polygons and the workspace shrunk by d, so that the whole body stays "
        "clear (the 'measured' columns, and the dashed circle). Each column's n is what eqs. 6-9 give on its d_min.",
        "Measured: the planner's own parameters on the reconstructed scene, built so that theta_path = 109.544 deg "
        "and the paper's d_min = 0.82 m (experiments/fig9_scene.py); cusps count the one after the initial straight "
        "move and those between arcs; maneuver_length is the straight move plus the arcs.",
        "The paper calls n the number of arc pairs; under its rule the maneuver has 2^n arcs (4 for n = 2).",
    ]
    _write_table(df, out, f"{cfg['name']}_parameters", rep, notes)
    return rep


def side_by_side(cfg: dict, out: FilePath) -> Report:
    """One scene, several planners, one panel each (their paths validated by the shared checker)."""
    rep = Report()
    scene = load_scene(cfg["scene_path"])
    specs = cfg["planners"]
    fig, axes = plt.subplots(1, len(specs), figsize=(7.5 * len(specs), 6.5))
    rows = []
    for ax, (label, spec) in zip(np.atleast_1d(axes), specs.items(), strict=True):
        planner = get_planner(spec["name"], **spec.get("params", {}))
        r = planner.plan(scene, time_limit=spec.get("time_limit"), seed=spec.get("seed"))
        draw_scene(ax, scene, label_obstacles=False)
        if r.solved:
            m = evaluate(r.path, scene)
            assert m.valid, m.problems
            draw_path(ax, r.path, scene, footprints=cfg.get("footprints", 10))
            title = f"{label}: {m.length:.2f} m, {m.cusps} cusps, {r.planning_time:.2f} s"
            rows.append({"planner": label, "status": r.status, "length_m": m.length, "cusps": m.cusps,
                         "time_s": r.planning_time, "min_clearance_m": m.min_clearance})
        else:
            title = f"{label}: {r.status} ({r.reason[:60]})"
            rows.append({"planner": label, "status": r.status})
        ax.set_title(title, fontsize=10)
        _legend(ax)
        rep.numbers[label] = title.split(": ", 1)[1]
    fig.suptitle(cfg.get("title", scene.name), fontsize=12)
    _save(fig, out, cfg["name"], rep)
    _write_table(pd.DataFrame(rows), out, f"{cfg['name']}_table", rep)
    return rep


# -- beyond the paper: legs of PS driven in reverse ------------------------------------------------------

EXPERIMENTS = FilePath(__file__).resolve().parent


def _group_scenes(name: str, n: int):
    if name == "random":  # the 200 random scenes of the planner's tests and issue 3's report
        from experiments.scenes.generators import random_scene

        return [random_scene(seed) for seed in range(n)]
    from experiments.scenes.suites import suite

    return suite(name, n)


def _draw_reverse_panel(ax, scene, result, title):
    art = result.artefacts["star"]
    if art.env is not None:
        for poly in art.env.merged:
            draw_polygon(ax, poly, **OFFSET_STYLE)
    draw_scene(ax, scene, label_obstacles=False)
    if result.solved:
        draw_path(ax, result.path, scene, footprints=14)
        if art.reversal is not None:
            q, prm = art.reversal.point, art.reversal.params
            ax.plot(*q, marker="*", ms=12, color="#b5179e", zorder=7, ls="")
            ax.add_patch(Circle(q, prm.r_min, fill=False, ls="-.", color="#b5179e", lw=1, zorder=6))
            ax.add_patch(Circle(q, prm.d_min, fill=False, ls="--", color="#777777", lw=0.8, zorder=6))
    ax.set_title(title, fontsize=9)


def reverse_legs(cfg: dict, out: FilePath) -> Report:
    """The reverse-leg option (beyond the paper) against the paper's planner: example panels, a table per
    scene group and one per scene of the `reverse` suite. Every solved path passed the shared validator."""
    rep = Report()
    (la, spec_a), (lb, spec_b) = cfg["planners"].items()
    planners = {la: get_planner(spec_a["name"], **spec_a.get("params", {})),
                lb: get_planner(spec_b["name"], **spec_b.get("params", {}))}

    def run(scene):  # plan() has validated every solved path
        return {label: p.plan(scene) for label, p in planners.items()}

    examples = [load_scene(EXPERIMENTS / p) for p in cfg["examples"]]
    fig, axes = plt.subplots(2, len(examples), figsize=(6.0 * len(examples), 7.4), squeeze=False)
    for j, scene in enumerate(examples):
        for i, (label, r) in enumerate(run(scene).items()):
            if r.solved:
                m = evaluate(r.path, scene)
                assert m.valid, m.problems  # as every figure here: a drawn path is checked once more
                legs = r.artefacts["star"].legs.label
                title = f"{scene.name}, {label}: {r.path.length:.2f} m, {r.path.cusps} cusps ({legs})"
            else:
                title = f"{scene.name}, {label}: {r.status}\n" + textwrap.fill(r.reason, 70, max_lines=2)
            _draw_reverse_panel(axes[i, j], scene, r, title)
    _legend(axes[0, 0], [Line2D([], [], color="#b5179e", marker="*", ls="", label="reversal point Q"),
                         Line2D([], [], color="#b5179e", ls="-.", label="r_min circle"),
                         Line2D([], [], color="#777777", ls="--", label="d_min circle")])
    fig.suptitle("Beyond the paper: driving a leg of PS in reverse (bottom) against turning round on the spot "
                 "with the Star maneuver (top)", fontsize=11)
    fig.tight_layout()
    _save(fig, out, cfg["name"], rep)

    group_rows, scene_rows = [], []
    for group, n in cfg["groups"].items():
        runs = [(s, run(s)) for s in _group_scenes(group, n)]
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
        group_rows.append(row)
        rep.numbers[f"{group}: solved"] = f"{row[f'{la}: solved']} / {row[f'{lb}: solved']} of {len(runs)}"
        rep.numbers[f"{group}: cusps (mean)"] = (f"{row[f'{la}: cusps (mean, both solved)']:.2f} / "
                                                 f"{row[f'{lb}: cusps (mean, both solved)']:.2f}")
        if group == "reverse":
            for s, r in runs:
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
                scene_rows.append(row)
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
    _write_table(pd.DataFrame(group_rows), out, f"{cfg['name']}_groups", rep, notes)
    _write_table(pd.DataFrame(scene_rows), out, f"{cfg['name']}_scenes", rep)
    return rep


KINDS = {"side_by_side": side_by_side, "offsets": offsets, "preliminary_path": preliminary_path,
         "pipeline": pipeline, "star_detail": star_detail, "reverse_legs": reverse_legs}
