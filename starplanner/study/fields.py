"""Field checks of a study config (experiments/configs/compare.yaml), before any value is converted: one line
naming the field.

Seeds are integers (not booleans, not strings), budgets finite numbers > 0, scene counts integers >= 1,
planner entries a name or a mapping with a string `name` and a mapping `params`; lists are lists.
"""

from __future__ import annotations

import math
from typing import Any

MAX_BUDGET = 86_400.0  # s: a day per run; beyond that a budget is a typo (or `inf`)


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _budget_problem(v: Any, where: str) -> str | None:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return f"{where}: expected a number of seconds, got {type(v).__name__}"
    if not (math.isfinite(float(v)) and 0 < float(v) <= MAX_BUDGET):
        return f"{where}: must be a finite number of seconds in (0, {MAX_BUDGET:g}], got {v!r}"
    return None


def _is_seed(x) -> bool:
    """An integer OMPL's and numpy's generators take: in [0, 2^32)."""
    return _is_int(x) and 0 <= x < 2**32


ENTRY_KEYS = {"name", "params", "label", "suites", "seeds"}  # a planner entry's keys


def study_field_problem(d: dict) -> str | None:
    """What is wrong with a study config's fields, or None (keys and names are checked by the loader)."""
    for key in ("planners", "suites", "scenes", "seeds", "budgets", "plugins"):
        if key in d and d[key] is not None and not isinstance(d[key], list):
            return f"{key}: expected a list, got {type(d[key]).__name__}"
    if "name" in d and not isinstance(d["name"], str):
        return "name: expected a string"
    for i, p in enumerate(d.get("planners") or []):
        if isinstance(p, str):
            continue
        if not isinstance(p, dict) or not isinstance(p.get("name"), str):
            return f"planners[{i}]: expected a planner name or a mapping with a string 'name'"
        if not isinstance(p.get("params", {}), dict):
            return f"planners[{i}].params: expected a mapping"
        if set(p) - ENTRY_KEYS:
            return f"planners[{i}]: unknown key(s) {', '.join(sorted(set(p) - ENTRY_KEYS))}"
        if "label" in p and not (isinstance(p["label"], str) and p["label"]):
            return f"planners[{i}].label: expected a non-empty string"
        if "suites" in p and not (isinstance(p["suites"], list) and all(isinstance(x, str) for x in p["suites"])):
            return f"planners[{i}].suites: expected a list of suite names"
        if "seeds" in p and not (isinstance(p["seeds"], list) and p["seeds"]
                                 and all(map(_is_seed, p["seeds"]))):
            return f"planners[{i}].seeds: expected a non-empty list of integers in [0, 2^32)"
    for i, s in enumerate(d.get("suites") or []):
        if not isinstance(s, str):
            return f"suites[{i}]: expected a suite name, got {type(s).__name__}"
    for i, s in enumerate(d.get("scenes") or []):
        if not isinstance(s, str):
            return f"scenes[{i}]: expected a scene file or glob, got {type(s).__name__}"
    for i, s in enumerate(d.get("seeds") or []):
        if not _is_seed(s):
            return f"seeds[{i}]: expected an integer in [0, 2^32), got {s!r}"
    for i, b in enumerate(d.get("budgets") or []):
        if problem := _budget_problem(b, f"budgets[{i}]"):
            return problem
    per = d.get("scenes_per_suite", 3)
    counts = per.items() if isinstance(per, dict) else [(None, per)]
    for k, n in counts:
        where = "scenes_per_suite" + (f".{k}" if k is not None else "")
        if not _is_int(n) or not 1 <= n <= 10_000:
            return f"{where}: expected an integer in [1, 10000], got {n!r}"
    ss = d.get("suite_seeds") or {}
    if not isinstance(ss, dict):
        return "suite_seeds: expected a mapping of suite name to a list of seeds"
    for suite, seeds in ss.items():
        if not isinstance(seeds, list) or not seeds or not all(map(_is_seed, seeds)):
            return f"suite_seeds.{suite}: expected a non-empty list of integers in [0, 2^32)"
    groups = d.get("groups") or {}
    if not isinstance(groups, dict) or not all(isinstance(k, str) and isinstance(v, list) and v and
                                               all(isinstance(x, str) for x in v) for k, v in groups.items()):
        return "groups: expected a mapping of group title to a non-empty list of suite names"
    if "best_known" in d and d["best_known"] is not None and not isinstance(d["best_known"], str):
        return "best_known: expected the path of a best-known lengths file"
    if "independent" in d and d["independent"] is not None and not isinstance(d["independent"], str):
        return "independent: expected the path of a runs table (runs.csv.gz)"
    sb = d.get("suite_budgets") or {}
    if not isinstance(sb, dict):
        return "suite_budgets: expected a mapping"
    for suite, table in sb.items():
        if not isinstance(table, dict):
            return f"suite_budgets.{suite}: expected a mapping of planner-name substring to seconds"
        for k, v in table.items():
            if problem := _budget_problem(v, f"suite_budgets.{suite}.{k}"):
                return problem
    return None
