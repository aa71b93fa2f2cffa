"""`python -m experiments.run best-known`: rebuild `starplanner/suites/best_known.json`, the shortest valid length
(and the least length + R * cusps) any planner has found on each scene of the built-in suites.

It reads the committed per-run tables of the repository's studies (`RUNS`: the default study, the independent
reference, the anytime study and the baselines' tuning) and nothing else, so every entry names a run a reader can
find in a committed `runs.csv.gz`, and a fresh clone recomputes the file byte for byte (a test does). The long
runs behind it are the independent reference's (`python -m experiments.run reference`: BIT* and Informed RRT* +
simplify at 60 s on the held-out scenes, 30 s on the hard ones, a fine Hybrid A*); run this after any of the
studies, then `report` (the studies' ratios to best-known read the file).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
FILE = HERE.parent / "starplanner" / "suites" / "best_known.json"
FIGURES = HERE.parent / "paper_figures"
RUNS = tuple(FIGURES / name / "runs.csv.gz" for name in ("compare", "reference", "anytime", "tune"))
NOTE = ("Per scene (by the hash of its file form): the shortest valid length any planner has found, and the least "
        "length + R * cusps, with the run that gave each. Rebuilt by `python -m experiments.run best-known` from "
        "the committed per-run tables paper_figures/{compare,reference,anytime,tune}/runs.csv.gz alone.")


def scene_radii() -> dict[str, float]:
    """{scene hash: turning radius} for every scene of every built-in suite."""
    from starplanner.study.spec import scene_sha
    from starplanner.suites import suite, suite_names

    return {scene_sha(s.to_dict()): s.vehicle.turning_radius for name in suite_names() for s in suite(name)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m experiments.run best-known", description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=FILE, help=f"the file to write (default {FILE})")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return 2 if exc.code else 0
    from starplanner.study import StudyError
    from starplanner.study.best import rebuild, write
    from starplanner.study.store import read_runs

    try:
        tables = [read_runs(f) for f in RUNS]
    except StudyError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    radii = scene_radii()
    best = rebuild(tables, radii, live=set(radii))  # keyed by live scene hashes only
    write(args.out, best, NOTE)
    print(f"{len(best)} scenes in {args.out} (from {sum(len(t) for t in tables)} runs in {len(tables)} tables)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
