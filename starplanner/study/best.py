"""Best-known lengths: per scene, the shortest valid path any planner has found, kept with how it was found.

A file of them (`starplanner/suites/best_known.json` for the built-in suites) maps a scene's hash (`scene_sha`:
the scene's file form, so a changed scene never inherits an old number) to the shortest length seen in any of the
results tables it was refreshed from (the default study, long runs of the anytime planners), the least
length + R * cusps seen (the cost star-plus ranks by), and which run gave each. Only solved runs count, and a
solved run's path has passed the shared validator. `refresh` keeps an entry's old value where the new tables
have nothing shorter, so the file only ever improves, and drops every entry whose scene no longer exists.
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


def refresh(path: Path, tables: list[pd.DataFrame], radius: dict[str, float], note: str,
            live: set[str] | None = None) -> dict[str, dict]:
    """Merge the tables' best runs into the file at `path` (an entry only ever gets shorter) and write it. With
    `live` (the hashes of every scene that still exists), every other entry is removed, old or new: a scene that
    changed is a new scene, and its old number must not linger."""
    best = load(path)
    for sha, new in candidates(tables, radius).items():
        cur = best.setdefault(sha, {})
        for key in ("length", "cost"):
            if key in new and (key not in cur or new[key]["value"] < cur[key]["value"] - 1e-9):
                cur[key] = new[key]
    if live is not None:
        best = {sha: e for sha, e in best.items() if sha in live}
    doc = {"note": note, "scenes": dict(sorted(best.items(), key=lambda kv: (kv[1]["length"]["suite"],
                                                                             kv[1]["length"]["scene"])))}
    Path(path).write_text(json.dumps(doc, indent=1) + "\n")
    return best


def best_lengths(entries: dict[str, dict]) -> dict[str, float]:
    """{scene_sha: best-known length}."""
    return {sha: e["length"]["value"] for sha, e in entries.items() if "length" in e}


def best_costs(entries: dict[str, dict]) -> dict[str, float]:
    """{scene_sha: best-known length + R * cusps}."""
    return {sha: e["cost"]["value"] for sha, e in entries.items() if "cost" in e and math.isfinite(e["cost"]["value"])}
