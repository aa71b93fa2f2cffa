"""The built-in study's report: the generic one (`starplanner.study.report`) with the groups of suites the README
quotes (held-out first: the headline figures come from scenes no constant was tuned on), star-plus as the
reference planner, and the best-known lengths of `experiments/scenes/best_known.json`."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from experiments.best_known import FILE as BEST_KNOWN
from starplanner.study import report as generic
from starplanner.study.best import load

REFERENCE = "star-plus"


def groups(suites: list[str]) -> dict[str, list[str]]:
    """The suite groups of the headline tables: held-out (never tuned on), hard (star-plus was developed on
    them), and the older suites (the planners were developed on these too), of those the study ran."""
    held = [s for s in suites if s.startswith("heldout-")]
    hard = [s for s in suites if s.startswith("hard-") or s == "narrow"]
    rest = [s for s in suites if s not in held + hard and s != "direct"]
    out = {"held-out suites (no constant tuned on them)": held, "hard suites": hard, "older suites": rest}
    return {k: v for k, v in out.items() if v}


def report(df: pd.DataFrame, scenes: dict[str, dict], out: Path, max_scenes: int = 60,
           reference: str | None = None) -> tuple[pd.DataFrame, list]:
    """The generic report with the built-in groups, reference (the config's, else star-plus) and best-known
    lengths."""
    labels = set(df["label"]) if "label" in df else set(df["planner"])
    reference = reference or (REFERENCE if REFERENCE in labels else None)
    return generic.report(df, scenes, out, groups=groups(sorted(set(df["suite"]))), reference=reference,
                          best=load(BEST_KNOWN), max_scenes=max_scenes)
