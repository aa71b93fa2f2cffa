"""`python -m experiments.run best-known`: refresh `starplanner/suites/best_known.json`, the shortest valid length
(and the least length + R * cusps) any planner has found on each scene of the built-in suites.

It runs the long runs of `configs/best-known.yaml` (BIT* and Informed RRT*, 30 s, two seeds, on the hard,
held-out and narrow suites; resumable, results in `paper_figures/best-known/`, which git does not keep), then
merges the best solved runs of those results, of the default study's (`paper_figures/compare/results.parquet`,
where present) and of any `--results` tables into the file, by scene hash: an entry only ever gets shorter. The
study's reports read the file for their ratios to best-known lengths.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
FILE = HERE.parent / "starplanner" / "suites" / "best_known.json"
CONFIG = HERE / "configs" / "best-known.yaml"
OUT = HERE.parent / "paper_figures" / "best-known"
STUDY = HERE.parent / "paper_figures" / "compare" / "results.parquet"


def scene_radii() -> dict[str, float]:
    """{scene hash: turning radius} for every scene of every built-in suite."""
    from starplanner.study.spec import scene_sha
    from starplanner.suites import suite, suite_names

    return {scene_sha(s.to_dict()): s.vehicle.turning_radius for name in suite_names() for s in suite(name)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m experiments.run best-known", description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=1, help="parallel long runs (default 1)")
    p.add_argument("--no-run", action="store_true", help="only merge existing results tables into the file")
    p.add_argument("--results", type=Path, action="append", default=[], help="another results table to merge")
    p.add_argument("--out", type=Path, default=OUT, help=f"where the long runs' results go (default {OUT})")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return 2 if exc.code else 0
    from starplanner.study import StudyError, expand, load_study_config, read_results, run_study
    from starplanner.study.best import refresh

    tables = []
    try:
        if not args.no_run:
            cfg = load_study_config(CONFIG)
            resume = (args.out / "results.parquet").exists()
            tables.append(run_study(expand(cfg), args.out, study=cfg.name, workers=args.workers, resume=resume))
        elif (args.out / "results.parquet").exists():
            tables.append(read_results(args.out / "results.parquet"))
        for extra in [STUDY, *args.results]:
            if extra.exists():
                tables.append(read_results(extra))
            elif extra != STUDY:
                raise StudyError(f"{extra}: no such results table")
    except (StudyError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    tables = [t for t in tables if "scene_sha" in t]
    note = ("Per scene (by the hash of its file form): the shortest valid length any planner has found, and the "
            "least length + R * cusps, with the run that gave each. Refreshed by `python -m experiments.run "
            "best-known` from the long runs of experiments/configs/best-known.yaml and the default study.")
    radii = scene_radii()
    best = refresh(FILE, tables, radii, note, live=set(radii))  # keyed by live scene hashes only
    print(f"{len(best)} scenes in {FILE} (from {sum(len(t) for t in tables)} runs in {len(tables)} tables)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

