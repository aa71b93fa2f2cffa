"""Appendices I and II as printed: the Taha report, Tables I-III and fig. A3.

- `taha_report` (`python -m experiments.run taha`): Taha's algorithm as printed, with a full backward pass, and
  Dijkstra, on appendix I's full matrix M (eq. A2, numbering of `visibility.paper_graph`) of the 200 random
  scenes, each against the exact shortest length.
- `tables` (`python -m experiments.run tables`): Tables I and II from Taha's own passes on the reconstructed
  fig. A1 scene (`scenes/figA1.json`), and Table III (eq. A7) on fig. A3's numbers.
- `reorientation` (`python -m experiments.run figA3`): fig. A3, the -90 deg to 45 deg reorientation for n = 1
  and n = 2 side by side.

`taha_trace` collects the labels `starplanner.star.shortest.taha` hands its `on_step` visitor after every step,
so that Tables I and II can be read between two steps of the algorithm itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path as FilePath

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Arc as MplArc
from matplotlib.patches import Circle

from experiments.figures.common import OFFSET_STYLE, Report, report_figure, report_table
from starplanner import load_scene
from starplanner.plot import FORWARD_COLOR, REVERSE_COLOR, draw_path, draw_polygon, draw_scene
from starplanner.star.offset import offset_environment
from starplanner.star.orientation import star_maneuver, star_parameters
from starplanner.star.shortest import ShortestPath, TahaStep, dijkstra, taha
from starplanner.star.visibility import paper_graph

# -- Taha's passes, step by step ---------------------------------------------------------------------------


@dataclass(frozen=True)
class TahaTrace:
    """`shortest.taha`'s labels after every step, and its result.

    Attributes
    ----------
    steps : tuple of TahaStep
        Every step of every sweep, in order (what `taha` hands its `on_step` visitor).
    result : ShortestPath
        What `taha` returned.
    """

    steps: tuple[TahaStep, ...]
    result: ShortestPath

    def after(self, node: int) -> TahaStep:
        """The labels once the first sweep has processed `node` (0-based), backward pass included.

        Parameters
        ----------
        node : int
            A node after the start (1 .. K-1).

        Returns
        -------
        TahaStep
        """
        return next(s for s in self.steps if s.node == node)


def taha_trace(M: np.ndarray, variant: str = "paper") -> TahaTrace:
    """Appendix I's passes as `shortest.taha` runs them, with the labels recorded after every step.

    Parameters
    ----------
    M : (K, K) array
        Eq. A2's matrix (node 0 the start, node K-1 the target; blocked pairs infinite).
    variant : {"paper", "full-backward", "exact"}
        As `shortest.taha`.

    Returns
    -------
    TahaTrace
        The steps and `taha`'s own result.

    Examples
    --------
    >>> M = np.array([[0, 1, 4], [1, 0, 1], [4, 1, 0]], dtype=float)
    >>> trace = taha_trace(M)
    >>> trace.result.nodes, [s.node for s in trace.steps], trace.after(2).pred
    ((0, 1, 2), [1, 2], (-1, 0, 1))
    """
    steps: list[TahaStep] = []
    result = taha(M, variant, on_step=steps.append)
    return TahaTrace(tuple(steps), result)


# -- the Taha report ------------------------------------------------------------------------------------

_REL = 1e-9  # relative: two lengths equal to rounding


def _outcome(length: float, shortest: float) -> tuple[str, float]:
    if not math.isfinite(length):
        return "none found", math.nan
    excess = (length - shortest) / shortest
    return ("exact" if excess <= _REL else "longer"), max(excess, 0.0)


def taha_outcomes(seeds, mitre_limit: float | None = None) -> pd.DataFrame:
    """Per random scene: K, the exact shortest length (Taha's `exact` variant, a Bellman-Ford), and each
    method's length and outcome on appendix I's matrix of the offset environment."""
    from starplanner.suites.generators import random_scene

    rows = []
    for seed in seeds:
        scene = random_scene(seed)
        env = offset_environment(scene, mitre_limit)
        g, _ = paper_graph(env, (scene.start.x, scene.start.y), (scene.goal.x, scene.goal.y))
        M = g.matrix()
        shortest = taha(M, "exact").length
        row = {"seed": seed, "K": len(g.nodes), "shortest_m": shortest}
        lengths = {"Taha as printed": taha(M, "paper").length,
                   "Taha, full backward pass": taha(M, "full-backward").length,
                   "Dijkstra": dijkstra(g.adjacency(), g.start, g.goal).length}
        for name, length in lengths.items():
            row[f"{name}: length_m"] = length
            row[f"{name}: outcome"], row[f"{name}: excess"] = (_outcome(length, shortest) if math.isfinite(shortest)
                                                               else ("no path exists", math.nan))
        rows.append(row)
    return pd.DataFrame(rows)


TAHA_METHODS = ("Taha as printed", "Taha, full backward pass", "Dijkstra")


def taha_summary(df: pd.DataFrame) -> pd.DataFrame:
    solvable = df[np.isfinite(df["shortest_m"])]
    rows = []
    for name in TAHA_METHODS:
        out = solvable[f"{name}: outcome"]
        longer = solvable.loc[out == "longer", f"{name}: excess"]
        rows.append({"method": name, "solvable scenes": len(solvable), "exact": int((out == "exact").sum()),
                     "longer": int((out == "longer").sum()), "none found": int((out == "none found").sum()),
                     "longer: median excess %": 100 * float(longer.median()) if len(longer) else math.nan,
                     "longer: max excess %": 100 * float(longer.max()) if len(longer) else math.nan})
    return pd.DataFrame(rows)


def taha_report(cfg: dict, out: FilePath) -> Report:
    """The Taha report: how often each method is exact, longer or finds nothing on the random scenes."""
    rep = Report()
    n = int(cfg.get("scenes", 200))
    mitre = cfg.get("mitre_limit")
    df = taha_outcomes(range(n), mitre)
    summ = taha_summary(df)
    unsolvable = int((~np.isfinite(df["shortest_m"])).sum())
    notes = [
        f"The {n} random scenes random_scene(seed), seeds 0..{n - 1} (those the star tests use), offset as "
        f"star-paper offsets them (eq. 5, mitre_limit = {mitre}: every mitre vertex kept). Each scene's matrix M "
        "(eq. A2) is the full visibility graph in appendix I's numbering (visibility.paper_graph: start = 1, each "
        "offset polygon's vertices clockwise, target = K), infinity for blocked pairs.",
        f"{unsolvable} scenes have no path at all in that graph (the offset polygons cut start from goal) and are "
        "left out. The reference length is the exact one (the same recursion repeated until no label changes, a "
        "Bellman-Ford); 'exact' means equal to it to 1e-9 relative.",
        "Taha as printed: forward pass (eq. A3), backward pass (eq. A4) when u_i < u_{i-1}, stopped at the first "
        "unchanged label. Full backward pass: the same trigger, the backward pass always run down to point 2. "
        "Excess = (length - shortest) / shortest over the scenes where the method's path is longer.",
    ]
    report_table(summ, out, cfg["name"], rep, notes)
    report_table(df, out, f"{cfg['name']}_scenes", rep)
    for r in summ.itertuples(index=False):
        rep.numbers[r.method] = (f"exact {r.exact}, longer {r.longer}, none found {r._4} of {r._1}; "
                                 f"median excess {r._5:.2f}%, max {r._6:.2f}%")
    return rep


# -- Tables I and II --------------------------------------------------------------------------------------

# The paper's tables (appendix I): vertex -> (printed u_i expression, printed label's predecessor)
PAPER_TABLE_I = {1: ("0", 0), 2: ("d_21", 1), 3: ("d_31", 1), 4: ("u_3+d_43", 3), 5: ("u_4+d_54", 4),
                 6: ("u_5+d_65", 5), 7: ("u_6+d_76", 6), 8: ("u_7+d_87", 7)}
PAPER_TABLE_II = {**{k: v for k, v in PAPER_TABLE_I.items() if k <= 5}, 6: ("u_7+d_67", 7), 7: ("u_8+d_78", 8),
                  8: ("u_9+d_89", 9), 9: ("d_91", 1)}


def _expression(vertex: int, pred: int) -> str:
    """u_i as the paper writes it, from the 1-based vertex and its 1-based predecessor (0: the start itself)."""
    if pred == 0:
        return "0"
    if pred == 1:
        return f"d_{vertex}1"
    return f"u_{pred}+d_{vertex}{pred}"


def label_table(step: TahaStep, paper: dict[int, tuple[str, int]]) -> pd.DataFrame:
    rows = []
    for v, (pu, pl) in paper.items():
        cl = step.pred[v - 1] + 1  # 1-based; the start's -1 becomes 0, the paper's [0, 0]
        rows.append({"vertex": v, "paper_u": pu, "paper_label": pl, "computed_u": _expression(v, cl),
                     "computed_label": cl, "u_m": step.u[v - 1]})
    return pd.DataFrame(rows)


def _write_labels(df: pd.DataFrame, out: FilePath, stem: str, rep: Report, notes: list[str]) -> None:
    csv = out / f"{stem}.csv"
    df.drop(columns="u_m").to_csv(csv, index=False)
    from starplanner.tables import markdown_table

    md = out / f"{stem}.md"
    md.write_text(markdown_table(df) + "\n" + "\n".join(f"- {n}" for n in notes) + "\n")
    rep.files += [csv, md]


# -- Table III ---------------------------------------------------------------------------------------------

FIG_A3 = {"theta_i": -90.0, "theta_path": 45.0, "R": 1.0}  # appendix II's example; R is not printed (1 m)


def n_range(beta: float, R: float, n: int) -> tuple[float, float]:
    """The d_min interval [lo, hi) in which eq. 8 (rounded up) picks n: with alpha_n = pi - beta / 2^n
    (eq. A7 with alpha_i = pi - beta), n is picked when r_min(alpha_n) <= d_min < r_min(alpha_{n-1}), where
    r_min(alpha) = R / tan(alpha / 2) (eq. 9) = R tan(beta / 2^(n+1)). n = 0 has no upper end."""
    lo = R * math.tan(beta / 2 ** (n + 1))
    hi = math.inf if n == 0 else R * math.tan(beta / 2**n)
    return lo, hi


def table_iii(theta_i: float, theta_path: float, R: float, ns=range(4)) -> pd.DataFrame:
    printed = {0: "alpha_i", 1: "alpha_i + beta/2", 2: "alpha_i + 3 beta/4", 3: "alpha_i + 7 beta/8"}
    rows = []
    for n in ns:
        p = star_parameters(theta_i, theta_path, 1.0, R)  # for beta and alpha_i only
        beta, alpha_i = p.beta, p.alpha_i
        alpha_n = alpha_i + (2**n - 1) / 2**n * beta  # eq. A7
        lo, hi = n_range(beta, R, n)
        inside = lo * (1.5 if n == 0 else math.sqrt(hi / lo))  # a d_min well inside the interval
        sp = star_parameters(theta_i, theta_path, inside, R)
        at_lo = star_parameters(theta_i, theta_path, lo, R).n
        below_lo = star_parameters(theta_i, theta_path, lo * (1 - 1e-6), R).n
        rows.append({"n": n, "alpha_n (printed)": printed.get(n, f"alpha_i + {2**n - 1} beta/{2**n}"),
                     "alpha_n_deg": math.degrees(alpha_n), "arcs (2^n)": 2**n,
                     "r_min_m": R / math.tan(alpha_n / 2), "d_min from_m": lo, "d_min below_m": hi,
                     "star_parameters: n at d_min in range": sp.n,
                     "star_parameters: alpha_deg": math.degrees(sp.alpha),
                     "star_parameters: n at d_min from / just below": f"{at_lo} / {below_lo}"})
    return pd.DataFrame(rows)


def tables(cfg: dict, out: FilePath) -> Report:
    """Tables I-III: Taha's labels on the fig. A1 scene after vertex 8 and after vertex 9; eq. A7's alpha_n."""
    rep = Report()
    scene = load_scene(cfg["scene_path"])
    env = offset_environment(scene, cfg.get("mitre_limit"))
    g, owner = paper_graph(env, (scene.start.x, scene.start.y), (scene.goal.x, scene.goal.y))
    trace = taha_trace(g.matrix(), "paper")
    common = (f"Taha's passes exactly as appendix I prints them (experiments.appendix.taha_trace, which ends where "
              f"shortest.taha does) on the reconstructed fig. A1 scene {cfg['scene']} (K = {len(g.nodes)} points, "
              f"N = {len(env.polygons)} polygons; its note says how it was built). paper_u / paper_label: as printed; "
              "a label is its predecessor's vertex number (0 for the start's [0, 0]). u_m: the computed u_i in m.")
    t1 = label_table(trace.after(7), PAPER_TABLE_I)
    s9 = trace.after(8)
    t2 = label_table(s9, PAPER_TABLE_II)
    _write_labels(t1, out, "table1", rep, [common, "Table I: the labels once the forward pass (eq. A3) has "
                                                   "processed vertex 8, before vertex 9."])
    _write_labels(t2, out, "table2", rep, [
        common, "Table II: the labels once vertex 9 and its backward pass (eq. A4) are done. The backward pass "
        f"visited vertices {', '.join(str(h + 1) for h in s9.backward)} and relabelled "
        f"{', '.join(str(h + 1) for h in s9.relabelled) or 'none'}; it stopped at the first unchanged label."])
    for name, t in (("Table I", t1), ("Table II", t2)):
        same = int((t["paper_label"] == t["computed_label"]).sum())
        rep.numbers[f"{name}: labels as printed"] = f"{same}/{len(t)}"
    rep.numbers["vertex 9: backward pass relabelled"] = [h + 1 for h in s9.relabelled]

    a3 = cfg.get("figA3", FIG_A3)
    t3 = table_iii(math.radians(a3["theta_i"]), math.radians(a3["theta_path"]), a3["R"])
    p = star_parameters(math.radians(a3["theta_i"]), math.radians(a3["theta_path"]), 1.0, a3["R"])
    report_table(t3, out, "table3", rep, [
        f"Eq. A7: alpha_n = alpha_i + (2^n - 1)/2^n beta, on fig. A3's example: theta_i = {a3['theta_i']:g} deg, "
        f"theta_path = {a3['theta_path']:g} deg, so beta = {math.degrees(p.beta):g} deg and alpha_i = pi - beta = "
        f"{math.degrees(p.alpha_i):g} deg (the paper calls alpha_i the complement of beta; it is the supplement). "
        f"R = {a3['R']:g} m (not printed). r_min = R / tan(alpha_n / 2) (eq. 9).",
        "Eq. 8 rounded up picks n for d_min in [d_min from, d_min below): since alpha_n = pi - beta/2^n, the "
        "interval runs from r_min(alpha_n) = R tan(beta/2^(n+1)) up to r_min(alpha_{n-1}). The star_parameters "
        "columns check it: n and alpha at a d_min inside the interval, and n at its lower end and just below it.",
        "Under this rule the maneuver has 2^n arcs: the paper's 'n arc pairs' holds for n = 1 and 2 only.",
    ])
    rep.numbers["Table III alpha_n deg"] = [round(a, 3) for a in t3["alpha_n_deg"]]
    rep.numbers["Table III r_min m"] = [round(r, 4) for r in t3["r_min_m"]]
    _draw_a1(scene, env, g, owner, trace, out, rep)
    return rep


def _draw_a1(scene, env, g, owner, trace, out, rep) -> None:
    """Fig. A1/A2 for the reconstruction: the numbering, the labels of Table II and the final path."""
    fig, ax = plt.subplots(figsize=(9, 7.5))
    draw_scene(ax, scene, show_poses=False, label_obstacles=False)
    for op in env.polygons:
        draw_polygon(ax, op.polygon, **OFFSET_STYLE)
    s9 = trace.after(8)
    for v in range(1, 9):
        j = s9.pred[v]
        ax.plot(*g.nodes[[v, j]].T, color="#2a9d3a" if v in s9.relabelled else "#1f5fbf", lw=1.4, zorder=4)
    pa = g.nodes[list(trace.result.nodes)]
    ax.plot(pa[:, 0], pa[:, 1], "-", color="#111111", lw=2.2, zorder=5, alpha=0.6)
    for k, (x, y) in enumerate(g.nodes):
        ax.annotate(str(k + 1), (x, y), textcoords="offset points", xytext=(3, 3), fontsize=8, zorder=8,
                    color="#003c8f" if owner[k] >= 0 else "#8e2ab3")
    ax.legend(handles=[Line2D([], [], color="#1f5fbf", lw=1.4, label="labels kept from Table I"),
                       Line2D([], [], color="#2a9d3a", lw=1.4, label="relabelled by vertex 9's backward pass"),
                       Line2D([], [], color="#111111", lw=2.2, alpha=0.6, label="final path (fig. A2)")],
              loc="upper left", fontsize=8)
    ax.set_title(f"Fig. A1 (reconstructed): K = {len(g.nodes)} points, N = {len(env.polygons)} polygons; "
                 "Table II's labels")
    report_figure(fig, out, "figA1", rep)


# -- fig. A3 -----------------------------------------------------------------------------------------------


def _mark_alpha(ax, P, p, prim0_end, first_start):
    """Mark alpha at P: the angle between the rays to the first arc's two ends, its value outside the r_min
    circle (where no path runs) with a thin line back to the angle."""
    a0 = math.degrees(math.atan2(*(first_start - P)[::-1]))
    a1 = math.degrees(math.atan2(*(prim0_end - P)[::-1]))
    lo, hi = (a0, a1) if (a1 - a0) % 360 <= 180 else (a1, a0)
    r = 0.35 * p.r_min
    ax.add_patch(MplArc(P, 2 * r, 2 * r, theta1=lo, theta2=hi, color="#d62828", lw=1.4, zorder=6))
    for q in (first_start, prim0_end):
        ax.plot(*np.stack([P, q]).T, color="#d62828", lw=0.8, ls=":", zorder=5)
    mid = math.radians(lo + ((hi - lo) % 360) / 2)
    u = np.array([math.cos(mid), math.sin(mid)])
    at = P + 0.5 * (p.r_min + p.d_min) * u  # between the r_min and d_min circles: clear of every arc
    ax.annotate(f"α_{p.n} = {math.degrees(p.alpha):.3f}°", P + r * u, xytext=at, color="#d62828", fontsize=9,
                ha="center", va="center", zorder=8, bbox={"fc": "white", "ec": "#d62828", "alpha": 0.9, "lw": 0.6},
                arrowprops={"arrowstyle": "-", "color": "#d62828", "lw": 0.7, "shrinkA": 0, "shrinkB": 2})


def reorientation(cfg: dict, out: FilePath) -> Report:
    """Fig. A3: theta_i -> theta_path on the spot for n = 1 and n = 2, each with d_min inside its range of eq. 8,
    alpha_n marked and the free circle (radius d_min) drawn."""
    rep = Report()
    a3 = cfg.get("figA3", FIG_A3)
    ti, tp, R = math.radians(a3["theta_i"]), math.radians(a3["theta_path"]), float(a3["R"])
    ns = cfg.get("ns", [1, 2])
    fig, axes = plt.subplots(1, len(ns), figsize=(6.2 * len(ns), 6.9), layout="constrained")
    P = np.zeros(2)
    rows = []
    for ax, n in zip(np.atleast_1d(axes), ns, strict=True):
        beta = star_parameters(ti, tp, 1.0, R).beta
        lo, hi = n_range(beta, R, n)
        d_min = math.sqrt(lo * hi) if math.isfinite(hi) else 1.5 * lo
        p = star_parameters(ti, tp, d_min, R)
        if p.n != n:
            raise RuntimeError(f"eq. 8 picks n = {p.n}, not {n}, at d_min = {d_min}")
        path = star_maneuver(P, p)
        ax.add_patch(Circle(P, d_min, facecolor="#2a9d3a14", edgecolor="#2a9d3a", lw=1.2, ls="--", zorder=1))
        ax.add_patch(Circle(P, p.r_min, fill=False, ls="-.", color="#b5179e", lw=1, zorder=2))
        draw_path(ax, path, None, step=0.002, lw=2.2)
        first = path.primitives[1]
        _mark_alpha(ax, P, p, np.array((first.end.x, first.end.y)), np.array((first.start.x, first.start.y)))
        for th, colour, lab in ((ti, "#2a9d3a", "θ_i"), (tp, "#444444", "θ_path")):
            u = np.array([math.cos(th), math.sin(th)])
            ax.annotate("", xy=P + 0.9 * d_min * u, xytext=P, arrowprops={"arrowstyle": "->", "color": colour})
            ax.text(*(P + 0.95 * d_min * u), f"{lab} = {math.degrees(th):.0f}°", color=colour, fontsize=8)
        ax.plot(*P, "k+", ms=10)
        ax.set_aspect("equal")
        m = 1.15 * d_min
        ax.set_xlim(-m, m)
        ax.set_ylim(-m, m)
        ax.set_xlabel("x from the start (m)")
        ax.set_ylabel("y from the start (m)")
        ax.set_title(f"n = {n}: {p.arcs} arcs, {p.cusps} cusps; d_min = {d_min:.3f} m in [{lo:.3f}, {hi:.3f}) m\n"
                     f"α_{n} = {math.degrees(p.alpha):.3f}°, r_min = {p.r_min:.3f} m", fontsize=10)
        rows.append({"n": n, "d_min_m": d_min, "d_min from_m": lo, "d_min below_m": hi,
                     "alpha_n_deg": math.degrees(p.alpha), "r_min_m": p.r_min, "arcs": p.arcs, "cusps": p.cusps,
                     "maneuver_length_m": path.length})
        rep.numbers[f"n = {n}"] = (f"d_min {d_min:.3f} m, alpha {math.degrees(p.alpha):.3f} deg, r_min "
                                   f"{p.r_min:.4f} m, {p.arcs} arcs")
    fig.legend(handles=[Line2D([], [], color=FORWARD_COLOR, lw=2, label="forward arc"),
                        Line2D([], [], color=REVERSE_COLOR, lw=2, ls="--", label="reverse arc"),
                        Line2D([], [], color="k", marker="D", ls="", label="cusp"),
                        Line2D([], [], color="#2a9d3a", ls="--", label="free circle (radius d_min)"),
                        Line2D([], [], color="#b5179e", ls="-.", label="r_min circle (eq. 9)"),
                        Line2D([], [], color="#d62828", lw=1.4, label="α_n (eq. 7) at the start")],
               loc="outside lower center", ncol=6, fontsize=9, frameon=False)
    fig.suptitle(f"Fig. A3: reorientation from θ_i = {a3['theta_i']:g}° to θ_path = {a3['theta_path']:g}° "
                 f"(β = {math.degrees(beta):g}°, R = {R:g} m)", fontsize=12)
    report_figure(fig, out, cfg["name"], rep)
    report_table(pd.DataFrame(rows), out, f"{cfg['name']}_maneuvers", rep, [
        "d_min for each n is the geometric middle of the interval in which eq. 8 picks that n (Table III). The "
        "maneuver is star_maneuver's: a straight move of r_min along theta_i, then 2^n arcs of radius R, each the "
        "fillet of a corner at P with interior angle alpha_n, so every cusp lies on the r_min circle.",
    ])
    return rep


KINDS = {"taha_report": taha_report, "tables": tables, "reorientation": reorientation}
NO_SCENE = ("taha_report", "reorientation")  # kinds whose config names no scene
