"""Tuning the baselines: each planner's configuration chosen by one rule from the runs of `configs/tune.yaml`.

`python -m experiments.run tune` runs that study (the one door, `starplanner compare --config`, resumable) on the
tuning suites (hard, never held-out) and then `choose`s; `--no-run` only chooses, from `paper_figures/tune/`'s
committed `runs.csv.gz`. It writes `tuning.md` (every configuration's score, the chosen one marked) and
`tuned.json` ({planner: chosen parameters}); the `-tuned` rows of `configs/compare.yaml` carry those parameters,
and a test recomputes the choice from the committed runs and compares.

The rule (`scores`), the same for every planner: per scene, the median over seeds of the length over the shortest
length any tuning run found on that scene (a failed run counts as `FAILED`, and no solved run counts more); the
mean over each suite's scenes; the mean over suites (every suite weighs the same). A failure costs about 1 where
lengths differ by a few hundredths, so the score is in effect the solved share with length as the tie-break:
`tuning.md` shows the median ratio over solved runs beside it, and whether the choice would change with a failure
counting 1.5 or 3. The lowest wins; a tie keeps the earlier configuration in the
config (the default first). Normalising by the tuning runs' own best keeps the choice a function of the committed
runs alone (the best-known file changes whenever it is refreshed).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pandas as pd

FAILED = 2.0  # a failed run's score: twice the shortest length any tuning run found on the scene
ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "experiments" / "configs" / "tune.yaml"
OUT = ROOT / "paper_figures" / "tune"


def configurations(config: Path = CONFIG) -> list[dict]:
    """The config's planner entries in order: {name, params, label}."""
    from starplanner.files import read_mapping

    entries = read_mapping(config, ValueError)["planners"]
    return [{"name": e["name"], "params": dict(e.get("params") or {}), "label": e.get("label") or e["name"]}
            for e in entries]


def scores(runs: pd.DataFrame, configs: list[dict], failed: float = FAILED) -> pd.DataFrame:
    """One row per configuration (in config order): planner, label, params, runs, solved_%, solved_ratio_median
    (the median ratio over its solved runs alone), score (the rule in the module docstring, a failure counting as
    `failed`) and chosen (the lowest score of its planner; ties keep the earlier).

    Parameters
    ----------
    runs : the tuning study's runs (`store.read_runs`): label, suite, scene_sha, seed, status, length_m.
    configs : `configurations(...)`, which fixes the order and each label's parameters; every configuration of a
        planner must have runs on the same (suite, scene, seed) set (ValueError otherwise).
    failed : the score of a failed run (and the cap of a solved one's ratio).

    Returns
    -------
    pandas.DataFrame

    Examples
    --------
    >>> r = pd.DataFrame({"label": ["a", "a", "b", "b"], "suite": ["s"] * 4, "scene_sha": ["x", "y"] * 2,
    ...                   "seed": [0] * 4, "status": ["solved", "failed", "solved", "solved"],
    ...                   "length_m": [10.0, None, 11.0, 5.0]})
    >>> c = [{"name": "p", "params": {}, "label": "a"}, {"name": "p", "params": {"k": 1}, "label": "b"}]
    >>> scores(r, c)[["label", "score", "chosen"]].values.tolist()
    [['a', 1.5, False], ['b', 1.05, True]]
    """
    runs = runs[runs["label"].isin([c["label"] for c in configs]) & runs["status"].ne("n/a")]
    _check_complete(runs, configs)
    solved = runs["status"].eq("solved") & runs["length_m"].notna()
    shortest = runs[solved].groupby("scene_sha")["length_m"].min()
    # a solved path is never scored worse than a failure: the ratio is capped at FAILED
    ratio = (runs["length_m"] / runs["scene_sha"].map(shortest)).clip(upper=failed).where(solved, failed)
    r = runs.assign(ratio=ratio.fillna(failed))
    per_scene = r.groupby(["label", "suite", "scene_sha"])["ratio"].median()
    per_suite = per_scene.groupby(["label", "suite"]).mean()
    score = per_suite.groupby("label").mean()
    solved_ratio = r[solved].groupby("label")["ratio"].median()
    rows = []
    for c in configs:
        mine = r[r["label"] == c["label"]]
        rows.append({"planner": c["name"], "label": c["label"], "params": json.dumps(c["params"], sort_keys=True),
                     "runs": len(mine), "solved_%": 100.0 * float(mine["status"].eq("solved").mean()),
                     "solved_ratio_median": float(solved_ratio.get(c["label"], float("nan"))),
                     "score": float(score[c["label"]])})
    table = pd.DataFrame(rows)
    table["chosen"] = False
    for _, g in table.groupby("planner", sort=False):
        table.loc[g["score"].idxmin(), "chosen"] = True  # idxmin keeps the first of equal scores
    return table


def _check_complete(runs: pd.DataFrame, configs: list[dict]) -> None:
    """ValueError unless every configuration of a planner has runs on the same (suite, scene, seed) set: a score
    over fewer runs would not be comparable (an interrupted tuning study is resumed first)."""
    by_planner: dict[str, list[str]] = {}
    for c in configs:
        by_planner.setdefault(c["name"], []).append(c["label"])
    for planner, labels in by_planner.items():
        sets = {label: set(map(tuple, runs.loc[runs["label"] == label, ["suite", "scene_sha", "seed"]].values))
                for label in labels}
        for c in (c for c in configs if c["name"] == planner and "params" in runs):
            got = set(runs.loc[runs["label"] == c["label"], "params"])
            if got - {json.dumps(c["params"], sort_keys=True)}:
                raise ValueError(f"{c['label']}: runs with parameters {sorted(got)}, the config says {c['params']}")
        first = sets[labels[0]]
        short = [label for label in labels if not sets[label] or sets[label] != first]
        if short:
            raise ValueError(f"{planner}: the configurations {short} do not have the runs {labels[0]!r} has "
                             "(resume the tuning study: `python -m experiments.run tune --resume`)")


def chosen(table: pd.DataFrame) -> dict[str, dict]:
    """{planner: its chosen parameters ({} where the default won)}."""
    return {row.planner: json.loads(row.params) for row in table.itertuples() if row.chosen}


def write(table: pd.DataFrame, out: Path, runs: pd.DataFrame | None = None, configs: list[dict] | None = None
          ) -> list[Path]:
    """`tuning.md` and `tuned.json` in `out` (with `runs` and `configs`, also how the choice moves with FAILED)."""
    from starplanner.tables import markdown_table

    out.mkdir(parents=True, exist_ok=True)
    shown = table.assign(score=table["score"].round(4), **{"solved_%": table["solved_%"].round(1)},
                         solved_ratio_median=table["solved_ratio_median"].round(4),
                         chosen=table["chosen"].map({True: "**chosen**", False: ""}))
    text = ["# Tuning the baselines (`python -m experiments.run tune`)", "",
            "Each configuration on the tuning suites (`experiments/configs/tune.yaml`: three scenes of each hard "
            "suite, two seeds, 2 s, the default study's conditions). Score: per scene the median over seeds of the "
            "length over the shortest any tuning run found there (a failure counts as "
            f"{FAILED:g}), averaged over each suite's scenes, then over suites; lower is better, and the lowest of "
            "each planner is chosen (`experiments/tune.py`). The chosen parameters are the `-tuned` rows of "
            "`experiments/configs/compare.yaml`.", "", markdown_table(shown), ""]
    if runs is not None:
        from starplanner.study.headline import concurrency

        text.insert(-1, concurrency(runs) + "\n")
    md, js = out / "tuning.md", out / "tuned.json"
    if runs is not None and configs is not None:
        base = chosen(table)
        for alt in (1.5, 3.0):
            other = chosen(scores(runs, configs, alt))
            moved = {p: v for p, v in other.items() if v != base[p]}
            text.insert(-1, f"With a failure counting {alt:g}: "
                        + (", ".join(f"{p} would take {v or 'the default'}" for p, v in moved.items()) if moved
                           else "the same choice for every planner.") + "\n")
    md.write_text("\n".join(text))
    js.write_text(json.dumps(chosen(table), indent=1, sort_keys=True) + "\n")
    return [md, js]


def _out(argv: list[str]) -> Path:
    """The study's folder: `--out DIR` / `--out=DIR` if given, else paper_figures/tune."""
    for i, a in enumerate(argv):
        if a == "--out" and i + 1 < len(argv):
            return Path(argv[i + 1])
        if a.startswith("--out="):
            return Path(a.split("=", 1)[1])
    return OUT


def main(argv: list[str]) -> int:
    from experiments.run import compare_main
    from starplanner.study.store import RUNS, read_runs

    no_run = "--no-run" in argv
    argv = [a for a in argv if a != "--no-run"]
    out = _out(argv)
    if not no_run:
        rc = compare_main(argv, CONFIG)  # its --out defaults to paper_figures/tune (OUT), the config's name
        if rc:
            return rc
    src = out / RUNS
    if not src.exists():
        print(f"error: tune: no runs at {src} (run `python -m experiments.run tune` first)", file=sys.stderr)
        return 2
    runs, configs = read_runs(src), configurations()
    try:
        table = scores(runs, configs)
    except ValueError as exc:
        print(f"error: tune: {exc}", file=sys.stderr)
        return 2
    for f in write(table, out, runs, configs):
        print(f"    wrote {f}")
    for planner, params in chosen(table).items():
        print(f"    {planner}: {params or 'default'}")
    return 0
