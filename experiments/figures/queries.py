"""A table of many scene files planned by several planners: which each solves, with length, cusps and time
(the Bench-MR queries of `benchmr_parking`)."""

from __future__ import annotations

from pathlib import Path as FilePath

import pandas as pd

from experiments.figures.common import Report, checked_metrics, report_table
from starplanner import get_planner, load_scene
from starplanner.suites import DATA

SCENES = DATA  # where a config's relative scene paths start: the package's scene files


def query_table(spec: dict, out: FilePath, stem: str, rep: Report) -> pd.DataFrame:
    """Every scene file of `spec["scenes"]` (a glob relative to the package's scene files, `starplanner/suites/`)
    planned by each of `spec["planners"]` with its default time limit: one row per scene and planner (status,
    length, cusps, time, reason), then a count of the scenes each solved, written as `out/stem.csv/.md`.

    Parameters
    ----------
    spec : dict
        {"scenes": glob, "planners": [name, ...]}.
    out : pathlib.Path
    stem : str
    rep : Report
        Receives the files and, per planner, "queries, NAME": "solved k of n".

    Returns
    -------
    pandas.DataFrame
        The rows written.
    """
    pattern, planners = spec.get("scenes"), list(spec.get("planners") or [])
    if not pattern or not planners:
        raise ValueError("queries: needs 'scenes' (a glob under starplanner/suites/) and a non-empty 'planners' list")
    if ".." in FilePath(pattern).parts:
        raise ValueError(f"queries: {pattern!r} must stay under {SCENES} (no '..')")
    files = sorted(SCENES.glob(pattern))
    if not files:
        raise ValueError(f"queries: {pattern!r} matches no scene file under {SCENES}")
    rows = []
    for f in files:
        scene = load_scene(f)
        for name in planners:
            r = get_planner(name).plan(scene)
            m = checked_metrics(r, scene)
            rows.append({"query": f.stem, "planner": name, "status": str(r.status),
                         "length_m": m.length if m is not None else None,
                         "cusps": m.cusps if m is not None else None,
                         "time_s": r.planning_time, "reason": None if m is not None else r.reason})
    df = pd.DataFrame(rows)
    solved = df[df["status"] == "solved"].groupby("planner")["query"].count()
    counts = {name: f"solved {int(solved.get(name, 0))} of {len(files)}" for name in planners}
    notes = [f"{name}: {text}" for name, text in counts.items()]
    rep.numbers.update({f"queries, {name}": text for name, text in counts.items()})
    report_table(df, out, stem, rep, notes=notes)
    return df
