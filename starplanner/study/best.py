"""Best-known lengths: per scene, the shortest valid path any planner has found, kept with how it was found.

A file of them (`starplanner/suites/best_known.json` for the built-in suites) maps a scene's hash (`scene_sha`:
the scene's file form, so a changed scene never inherits an old number) to the shortest length seen in the runs
tables it is built from (the committed per-run tables of the repository's studies), the least length + R * cusps
seen (the cost star-plus ranks by), and which run gave each. Only solved runs count, and a solved run's path has
passed the shared validator. `rebuild` computes the entries from the tables alone, never from an older file, so
every entry can be recomputed from the runs it names; `write` writes them, sorted, so the same runs give the same
bytes.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd

from starplanner.planner import SOLVED


def _entry(row, value: float, suite: str, scene: str) -> dict:
    return {"value": float(value), "suite": suite, "scene": scene, "label": str(row["label"]),
            "seed": int(row["seed"]), "budget": float(row["budget_s"]), "study": str(row["study"])}


def candidates(tables: list[pd.DataFrame], radius: dict[str, float]) -> dict[str, dict]:
    """{scene_sha: {"length": entry, "cost": entry}} from the solved runs of `tables` (`radius`: the turning
    radius of each scene's vehicle, by hash, for the cost length + R * cusps)."""
    out: dict[str, dict] = {}
    for df in tables:
        ok = df[(df["status"] == SOLVED) & df["length_m"].notna()]
        if "label" not in ok:
            ok = ok.assign(label=ok["planner"])
        for sha, g in ok.groupby("scene_sha"):
            suite, scene = str(g["suite"].iloc[0]), str(g["scene"].iloc[0])
            i = g["length_m"].idxmin()
            cur = out.setdefault(sha, {})
            if "length" not in cur or g.at[i, "length_m"] < cur["length"]["value"]:
                cur["length"] = _entry(g.loc[i], g.at[i, "length_m"], suite, scene)
            if sha in radius:
                cost = g["length_m"] + radius[sha] * g["cusps"].astype(float)
                j = cost.idxmin()
                if "cost" not in cur or cost[j] < cur["cost"]["value"]:
                    cur["cost"] = _entry(g.loc[j], cost[j], suite, scene)
    return out


def load(path: Path) -> dict[str, dict]:
    """The entries of a best-known file ({} where there is none)."""
    path = Path(path)
    if not path.exists():
        return {}
    return json.loads(path.read_text())["scenes"]


def rebuild(tables: list[pd.DataFrame], radius: dict[str, float], live: set[str]) -> dict[str, dict]:
    """The entries of `tables` (`candidates`) for the scenes whose hash is in `live` (every scene that still
    exists: a scene that changed is a new scene, and an old number of it must not linger).

    Examples
    --------
    >>> import pandas as pd
    >>> runs = pd.DataFrame({"scene_sha": ["a", "a", "b"], "suite": "s", "scene": ["x", "x", "y"],
    ...                      "label": ["p", "q", "p"], "seed": 0, "budget_s": 2.0, "study": "t",
    ...                      "status": "solved", "length_m": [10.0, 9.0, 5.0], "cusps": [0, 1, 0]})
    >>> e = rebuild([runs], {"a": 1.0, "b": 1.0}, live={"a"})
    >>> list(e), e["a"]["length"]["label"], e["a"]["cost"]["label"]  # q is shorter; p costs less (one cusp: +R)
    (['a'], 'q', 'p')
    """
    return {sha: e for sha, e in candidates(tables, radius).items() if sha in live}


def write(path: Path, entries: dict[str, dict], note: str) -> None:
    """Write `entries` to the best-known file at `path`, sorted by suite and scene, with `note` on top."""
    doc = {"note": note, "scenes": dict(sorted(entries.items(), key=lambda kv: (kv[1]["length"]["suite"],
                                                                                kv[1]["length"]["scene"])))}
    Path(path).write_text(json.dumps(doc, indent=1) + "\n")


def best_lengths(entries: dict[str, dict]) -> dict[str, float]:
    """{scene_sha: best-known length}."""
    return {sha: e["length"]["value"] for sha, e in entries.items() if "length" in e}


def best_costs(entries: dict[str, dict]) -> dict[str, float]:
    """{scene_sha: best-known length + R * cusps}."""
    return {sha: e["cost"]["value"] for sha, e in entries.items() if "cost" in e and math.isfinite(e["cost"]["value"])}
