"""A study never deletes results: what `run_study` does with a results table already in its folder.

- `resume`: the table is read (an unreadable or truncated file is a one-line `StudyError` naming it) and only
  the missing runs are run;
- `overwrite`: the table is moved aside to `results-previous.parquet` (replacing an older one there) before
  the first new result is written, so the last finished study survives until the new one is complete;
- neither: `StudyError`, asking for one of the two. Nothing is touched.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pandas as pd

from starplanner.study.spec import COLUMNS, DTYPES, OUTCOME_DTYPES, SPEC_DTYPES, RunSpec, scene_sha


class StudyError(ValueError):
    """A study that cannot start as asked; one line, naming the file."""


def read_results(path: Path) -> pd.DataFrame:
    """The results table at `path`; StudyError (one line, naming it) when it cannot be read."""
    try:
        df = pd.read_parquet(path)
    except Exception as exc:  # pyarrow raises several types for truncated or foreign files
        msg = " ".join(str(exc).split())[:200]
        raise StudyError(f"{path}: unreadable results table ({type(exc).__name__}: {msg}); move it away or "
                         f"pass --overwrite to start again (it is kept as results-previous.parquet)") from None
    if "run_id" not in df.columns:
        raise StudyError(f"{path}: not a results table (no run_id column)")
    return df


def keep_results(path: Path, *, resume: bool, overwrite: bool) -> None:
    """Refuse to run over existing results unless told how; with `overwrite`, move them aside (kept)."""
    if resume and overwrite:
        raise StudyError("--resume and --overwrite exclude each other")
    if not path.exists():
        return
    if overwrite:
        os.replace(path, path.with_name("results-previous.parquet"))
        return
    if not resume:
        raise StudyError(f"{path} already holds results: pass --resume to add the missing runs or --overwrite "
                         f"to start again (the old table is then kept as results-previous.parquet)")


def result_row(spec: RunSpec, out: dict, study: str) -> dict:
    """One row of the results table: the run's spec and its outcome."""
    row = dict(zip(SPEC_DTYPES, (study, spec.run_id, spec.planner, json.dumps(spec.params, sort_keys=True),
                                 spec.label or spec.planner, spec.suite, spec.scene, scene_sha(spec.scene_dict),
                                 spec.seed, spec.budget), strict=True))
    return {**row, **{k: out.get(k) for k in OUTCOME_DTYPES}}


def to_frame(rows: list[dict]) -> pd.DataFrame:
    df = pd.DataFrame(rows, columns=COLUMNS)
    return df.astype(DTYPES)


def write_atomic(df: pd.DataFrame, path: Path) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    df.to_parquet(tmp, index=False)
    os.replace(tmp, path)


