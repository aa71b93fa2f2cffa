"""What `report` writes from a study's results table: summary tables, paired statistics, the headline tables,
plots and the Planner Arena database."""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from starplanner.lower_bound import lower_bound
from starplanner.planner import NOT_APPLICABLE, SOLVED
from starplanner.scene import scene_from_dict
from starplanner.study.anytime import CHECKPOINTS, quality_table
from starplanner.study.arena import export_planner_arena
from starplanner.study.best import best_costs, best_lengths, candidates
from starplanner.study.headline import best_table, bound_gap, concurrency, reference_table, solved_table
from starplanner.study.paired import BOOTSTRAP, paired_table
from starplanner.study.plots import plot_boxes, plot_convergence, plot_overlays
from starplanner.study.store import write_runs
from starplanner.tables import markdown_table, write_table


def _iqr(x: pd.Series) -> float:
    x = x.dropna()
    return float(x.quantile(0.75) - x.quantile(0.25)) if len(x) else math.nan


def summary(df: pd.DataFrame) -> pd.DataFrame:
    """Per suite and planner: runs it could attempt (and those it could not by construction, `n/a`, which no share
    counts), success, validity, times, lengths and their ratio to the lower bound, cusps, curvature and clearance
    (each planner over its own solved runs: descriptive, not paired)."""
    rows = []
    for (suite, planner), every in df.groupby(["suite", "label"], sort=True):
        g = every[every["status"] != NOT_APPLICABLE]  # runs the planner could attempt: the shares' denominator
        if not len(g):  # a planner that cannot attempt this suite's scenes: shown as such, no share
            rows.append({"suite": suite, "planner": planner, "runs": 0, "runs_n/a": len(every)})
            continue
        solved = g[g["status"] == SOLVED]
        claimed = len(solved) + int(g["validator_rejected"].sum())  # what planners reported as solved
        rows.append({
            "suite": suite, "planner": planner, "runs": len(g), "runs_n/a": len(every) - len(g),
            "success_%": 100.0 * len(solved) / len(g),
            "valid_%_of_solved": 100.0 * len(solved) / claimed if claimed else math.nan,
            "time_median_s": float(g["planning_time_s"].median()), "time_iqr_s": _iqr(g["planning_time_s"]),
            "time_p95_s": float(g["planning_time_s"].quantile(0.95)),
            "length_median_m": float(solved["length_m"].median()) if len(solved) else math.nan,
            "length_ratio_median": float(solved["length_ratio"].median()) if len(solved) else math.nan,
            "cusps_median": float(solved["cusps"].astype(float).median()) if len(solved) else math.nan,
            "max_curvature_per_m": float(solved["max_curvature_per_m"].max()) if len(solved) else math.nan,
            "min_clearance_median_m": float(solved["min_clearance_m"].median()) if len(solved) else math.nan,
        })
    return pd.DataFrame(rows)


HEADERS = {"suite": "Suite", "planner": "Planner", "runs": "Runs", "runs_n/a": "Runs n/a", "success_%": "Solved (\\%)",
           "valid_%_of_solved": "Valid (\\% of claimed)", "time_median_s": "Time, median (s)",
           "time_iqr_s": "Time, IQR (s)", "time_p95_s": "Time, p95 (s)", "length_median_m": "Length, median (m)",
           "length_ratio_median": "Length / lower bound", "cusps_median": "Cusps, median",
           "max_curvature_per_m": "Max. curvature (1/m)", "min_clearance_median_m": "Clearance, median (m)"}


def latex_table(df: pd.DataFrame, caption: str, label: str = "tab:summary") -> str:
    """`df` as a LaTeX table a paper can include: booktabs rules (`\\usepackage{booktabs}`), text columns left and
    numeric columns right-aligned, readable headers with units (`HEADERS`, else the column name), numbers to three
    significant digits, `--` for none.

    >>> print(latex_table(pd.DataFrame({"planner": ["a_b"], "runs": [3]}), "T").splitlines()[4])
    \\begin{tabular}{lr}
    """
    def cell(v):
        if isinstance(v, float):
            return "--" if math.isnan(v) else f"{v:.3g}"
        return str(v).replace("\\", r"\textbackslash{}").replace("_", r"\_").replace("%", r"\%").replace(
            "&", r"\&").replace("#", r"\#")

    numeric = [pd.api.types.is_numeric_dtype(df[c]) and not pd.api.types.is_bool_dtype(df[c]) for c in df.columns]
    align = "".join("r" if n else "l" for n in numeric)
    head = " & ".join(HEADERS.get(str(c), cell(str(c))) for c in df.columns)
    body = "\n".join(" & ".join(cell(v) for v in row) + r" \\" for row in df.itertuples(index=False))
    return (f"\\begin{{table}}\n\\centering\n\\caption{{{caption}}}\n\\label{{{label}}}\n"
            f"\\begin{{tabular}}{{{align}}}\n\\toprule\n{head} \\\\\n\\midrule\n{body}\n\\bottomrule\n"
            f"\\end{{tabular}}\n\\end{{table}}\n")


def write_tables(summ: pd.DataFrame, out: Path, runs: pd.DataFrame | None = None) -> list[Path]:
    """`summary.{csv,md,tex}` and `summary_<suite>.md` of `summ` (`summary`); with `runs`, each markdown table is
    followed by how many runs shared the cores while its times were taken (`headline.concurrency`)."""
    def timing(suite: str | None = None) -> str:
        if runs is None:
            return ""
        return "\n" + concurrency(runs if suite is None else runs[runs["suite"] == suite]) + "\n"

    files = write_table(summ, out, "summary", floatfmt=".4g")
    (out / "summary.md").write_text((out / "summary.md").read_text() + timing())
    (out / "summary.tex").write_text(latex_table(summ, "Planner comparison by scene suite"))
    files.append(out / "summary.tex")
    for suite, g in summ.groupby("suite"):
        p = out / f"summary_{suite}.md"
        p.write_text(markdown_table(g.drop(columns="suite"), ".4g") + timing(suite))
        files.append(p)
    return files


def scene_facts(scenes: dict[str, dict]) -> tuple[dict[str, float], dict[str, float]]:
    """{scene_sha: lower bound} and {scene_sha: turning radius} of the scenes (file forms by hash)."""
    bounds, radius = {}, {}
    for sha, sd in scenes.items():
        scene = scene_from_dict(sd)
        bounds[sha] = lower_bound(scene)[0]
        radius[sha] = scene.vehicle.turning_radius
    return bounds, radius


def add_lower_bounds(df: pd.DataFrame, bounds: dict[str, float]) -> pd.DataFrame:
    """`lower_bound` and `length_ratio` (length over it) columns, by scene hash."""
    df = df.copy()
    df["lower_bound_m"] = df["scene_sha"].map(bounds).astype("float64")
    df["length_ratio"] = df["length_m"] / df["lower_bound_m"]
    return df


def _quality(df: pd.DataFrame, groups: dict[str, list[str]], reference: str, best: dict[str, float],
             radius: dict[str, float], out: Path, boot: int) -> list[Path]:
    """`quality.md`: time to quality per group (`anytime.quality_table`) at the checkpoints within the study's
    largest budget, where some run recorded its convergence; nothing otherwise."""
    checkpoints = [t for t in CHECKPOINTS if t <= float(df["budget_s"].max()) + 1e-9]
    if not checkpoints or not df["convergence"].notna().any():
        return []
    lines = ["Time to quality: every run as if stopped at t (the validated path it had then; "
             "`starplanner.study.anytime`).", ""]
    for group, suites in groups.items():
        g = df[df["suite"].isin(suites)]
        if len(g):
            lines += [f"## {group}", "", markdown_table(quality_table(g, best, radius, reference, checkpoints, boot),
                                                        ".3g"), concurrency(g), ""]
    (out / "quality.md").write_text("\n".join(lines))
    return [out / "quality.md"]


def report(df: pd.DataFrame, scenes: dict[str, dict], out: Path, *, groups: dict[str, list[str]] | None = None,
           reference: str | None = None, best: dict[str, dict] | None = None, apart: tuple[str, ...] = ("direct",),
           max_scenes: int = 60, boot: int = BOOTSTRAP,
           independent: dict[str, float] | None = None) -> tuple[pd.DataFrame, list]:
    """Every table and plot of a study's results into `out`. Returns (summary, files).

    - `runs.csv.gz`: the compact per-run table every other file can be recomputed from (`store.write_runs`);
      where `df` is such a table (it has `lower_bound_m`), its bounds are used and nothing needs the scenes but
      the overlays, which, like `planner_arena.db`, need the paths a runs table does not keep;
    - `summary.{md,csv,tex}` and `summary_<suite>.md`: per suite and planner, unpaired descriptive figures;
    - `paired.csv`: every pair of planners, paired on the headline suites (all but `apart`; `paired.py`);
    - `headline.md`: per group of suites (`groups`, default the headline suites): the share solved, the
      `reference` planner (default the first label) against every other, paired, and the ratios to best-known
      lengths (`best`: a best-known file's entries, merged with this table's own best runs) and, with
      `independent` (scene hash -> length), to an independent reference's; the certified gap to the lower bounds;
    - `quality.md`: time to quality at 0.1, 0.3, 1 and 3 s where runs recorded their convergence (`anytime.py`);
    - path overlays, box plots, convergence plots and `planner_arena.db`.
    `scenes`: scene hash -> scene file form."""
    df = df if "label" in df else df.assign(label=df["planner"])
    if {"lower_bound_m", "turning_radius_m"} <= set(df.columns):  # a runs table (`store.write_runs`) holds them
        df = df.assign(length_ratio=df["length_m"] / df["lower_bound_m"])
    else:
        bounds, radius_of = scene_facts(scenes)
        df = add_lower_bounds(df, bounds).assign(turning_radius_m=df["scene_sha"].map(radius_of).astype("float64"))
    radius = dict(zip(df["scene_sha"], df["turning_radius_m"], strict=True))
    summ = summary(df)
    files = [write_runs(df, out), *write_tables(summ, out, df)]
    headline_df = df[~df["suite"].isin(apart)]
    files += write_table(paired_table(headline_df, boot=boot), out, "paired", notes=[concurrency(headline_df)],
                         floatfmt=".4g")
    groups = groups or {"headline suites": sorted(headline_df["suite"].unique())}
    reference = reference or str(df["label"].iloc[0])
    entries = candidates([df], radius)
    for sha, e in (best or {}).items():  # the file's, where shorter than this table's own
        for key in ("length", "cost"):
            if key in e and (key not in entries.get(sha, {}) or e[key]["value"] < entries[sha][key]["value"]):
                entries.setdefault(sha, {})[key] = e[key]
    lengths = best_lengths(entries)
    lines = []
    for group, suites in groups.items():
        g = df[df["suite"].isin(suites)]
        if not len(g):
            continue
        lines += [f"## {group}: {', '.join(suites)}", "",
                  "Share of runs solved (every suite weighs the same), planning time pooled over all runs:", "",
                  markdown_table(solved_table(g), ".3g"), concurrency(g), "",
                  f"{reference} against every other planner, paired on "
                  "the scenes both solve (ratio: its length over the other's; < 1 is shorter):", "",
                  markdown_table(reference_table(g, reference, boot), ".3g"),
                  "Lengths over the best-known lengths (of every run, this study's and the files'), scenes each "
                  "planner solves" + (", and over the independent reference's (runs sharing no code with "
                                      "star-plus; `indep_`)" if independent is not None else "") + ":", "",
                  markdown_table(best_table(g, lengths, best_costs(entries), radius, independent), ".3g"),
                  bound_gap(g, lengths), ""]
    (out / "headline.md").write_text("\n".join(lines))
    files.append(out / "headline.md")
    files += _quality(df, groups, reference, lengths, radius, out, boot)
    if "path" in df.columns:  # a runs table has no paths: no overlays, no Planner Arena database
        files += plot_overlays(df, scenes, out, max_scenes)
    files += plot_boxes(df, out)
    files += plot_convergence(df, out)
    if "path" in df.columns:
        files.append(export_planner_arena(df, out / "planner_arena.db"))
    return summ, files


def report_study(df: pd.DataFrame, specs, cfg, out: Path, *, max_scenes: int = 60, boot: int = BOOTSTRAP,
                 scenes: dict[str, dict] | None = None) -> tuple[pd.DataFrame, list, str]:
    """`report` as a study config asks for it: its groups, reference (default the first planner), best-known file
    and the suites registered as reported apart; the study's manifest updated with what was written. `scenes`
    (hash -> file form) adds to the scenes of `specs` and of `out` (a report recomputed from a runs table).

    Returns
    -------
    (summary, files, reference)
    """
    from starplanner.study.best import load
    from starplanner.study.spec import planner_label, scene_sha
    from starplanner.study.store import read_scenes, write_manifest
    from starplanner.suites import suite_info, suite_names

    scenes = {**(scenes or {}), **read_scenes(out), **{scene_sha(s.scene_dict): s.scene_dict for s in specs}}
    known = set(suite_names())
    apart = tuple(s for s in sorted(set(df["suite"])) if s in known and not suite_info(s).headline)
    reference = cfg.reference or (planner_label(cfg.planners[0]) if cfg.planners else None)
    if reference not in set(df["label"]):  # a runs table reported without a reference: its first run's
        reference = str(df.sort_values("run_id")["label"].iloc[0])
    groups = {k: [s for s in v if s in set(df["suite"])] for k, v in cfg.groups.items()} or None
    best = load(Path(cfg.best_known)) if cfg.best_known else None
    independent = None
    if getattr(cfg, "independent", None):
        from starplanner.study.headline import independent_lengths
        from starplanner.study.store import read_runs

        independent = independent_lengths(read_runs(Path(cfg.independent)))
    summ, files = report(df, scenes, out, groups={k: v for k, v in (groups or {}).items() if v} or None,
                         reference=reference, best=best, apart=apart, max_scenes=max_scenes, boot=boot,
                         independent=independent)
    write_manifest(out, files)
    return summ, files, reference
