"""A study's folder: its results table, the scenes it ran, its manifest, and the rules that keep a user's files safe.

While a study runs, each finished run is one line appended to `results.journal.jsonl` (`Journal`: flushed and
synced, about 0.13 ms of CPU and 0.3 ms of wall clock a run, measured); the table `results.parquet` is written
once, when the study ends, from the table it started with and the journal (`settle`). Rewriting the whole table
after every run, as this module once did, cost the study's own process about 0.1 s of CPU a run at 6,000 rows: on
a machine whose cores the runs fill, that time was taken from the runs being timed. A study that was killed leaves
its journal; the next study in the folder settles it into the table first, so `--resume` skips those runs and
nothing is lost (a last line cut short by the kill is the run that did not finish, and is run again).

A study writes only into a folder that is new, empty or a study's own (`prepare_out`): one holding its manifest
`.study.json` (the files the study wrote) or a results table. A folder holding anything else is refused before any
run starts, so no user's `summary.md` is ever replaced. A study never deletes results:
- `resume`: the table is read (an unreadable or truncated file is a one-line `StudyError` naming it) and only
  the missing runs are run;
- `overwrite`: the table is moved aside to `results-previous.parquet` (replacing an older one there) before
  the first new result is written, so the last finished study survives until the new one is complete, and the
  other files the manifest lists are removed (nothing it does not list);
- neither: `StudyError`, asking for one of the two. Nothing is touched.

`runs.csv.gz` (`write_runs`) is the compact per-run table a repository keeps: every run's spec and outcome with its
scene's lower bound and turning radius, no paths, written byte-identically from the same runs; the report is
recomputed from it alone (`starplanner compare --report-from FILE`).

Scene names become file names (overlays) only through `file_slug`, which keeps them inside the folder.
`scenes.json.gz` holds every scene the study ran (file form, by hash), so overlays and animations of any study can be
drawn from its folder alone.
"""

from __future__ import annotations

import gzip
import hashlib
import json
import os
import re
from pathlib import Path

import pandas as pd

from starplanner.study.spec import COLUMNS, DTYPES, OUTCOME_DTYPES, SPEC_DTYPES, RunSpec, scene_sha

MANIFEST = ".study.json"  # hidden: a glob over the folder for scene files (`*.json`) never picks it up
SCENES = "scenes.json.gz"  # (not *.json: a scene-file glob over the folder must not match it)
RUNS = "runs.csv.gz"  # the compact per-run table git keeps (`write_runs`): every column but the paths
JOURNAL = "results.journal.jsonl"  # a running study's finished runs, one JSON line each (`Journal`, `settle`)
_OWN = {"results.parquet", "results-previous.parquet", "results-stale.parquet", MANIFEST, SCENES, JOURNAL}
MAX_SLUG = 80  # characters of a scene or suite name kept in a file name (the hash tells longer ones apart)


class StudyError(ValueError):
    """A study that cannot start as asked; one line, naming the file."""


def file_slug(name: str) -> str:
    """A file-name part for a scene or suite name: the name itself where it is made of letters, digits, `.`, `_`
    and `-` (not starting with a dot) and at most MAX_SLUG long; otherwise those characters (others as `-`, cut
    to MAX_SLUG) and 8 hex digits of the name's hash, so two names never share a slug and no slug leaves the
    folder.

    >>> file_slug("heldout-gap-0.9m"), file_slug("a/../../pwned")
    ('heldout-gap-0.9m', 'a-..-..-pwned-fccd3f0a')
    """
    safe = re.sub(r"[^A-Za-z0-9._-]", "-", name)[:MAX_SLUG].lstrip(".") or "scene"
    if safe == name:
        return name
    return f"{safe}-{hashlib.sha1(name.encode('utf-8', 'surrogatepass')).hexdigest()[:8]}"


def _manifest(out: Path) -> dict | None:
    try:
        d = json.loads((out / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    return d if isinstance(d, dict) and isinstance(d.get("files"), list) else None


def prepare_out(out: Path, specs, *, resume: bool, overwrite: bool, check_only: bool = False) -> None:
    """Make `out` ready for a study of `specs`, or StudyError (one line) before anything is written.

    A new or empty folder, or a study's own (a manifest or a results table in it); anything else is refused.
    With `check_only`, only the checks (the runs have not been expanded into a folder yet); otherwise the folder
    is created, on `overwrite` the files of the previous study's manifest are removed, and the new manifest and
    `scenes.json.gz` are written."""
    if resume and overwrite:
        raise StudyError("--resume and --overwrite exclude each other")
    manifest = _manifest(out) if out.is_dir() else None
    if out.is_dir() and manifest is None and not (out / "results.parquet").exists():
        theirs = sorted(p.name for p in out.iterdir())
        if theirs:
            shown = ", ".join(theirs[:3]) + (f" and {len(theirs) - 3} more" if len(theirs) > 3 else "")
            raise StudyError(f"{out} holds files no study wrote ({shown}): give a new or empty folder with --out")
    if not overwrite:
        keep_results(out / "results.parquet", resume=resume, overwrite=False)  # checks only: never moves here
    names = [(s.suite, s.scene) for s in specs]
    slugs: dict[str, tuple[str, str]] = {}
    for suite, scene in names:
        key = f"{file_slug(suite)}_{file_slug(scene)}"
        if slugs.setdefault(key, (suite, scene)) != (suite, scene):
            raise StudyError(f"scenes {slugs[key]} and {(suite, scene)} would share the file name paths_{key}.png: "
                             "rename one")
    if check_only:
        return
    out.mkdir(parents=True, exist_ok=True)
    if overwrite and manifest is not None:
        for name in manifest["files"]:
            f = out / name
            if name not in _OWN and f.parent == out and f.is_file():
                f.unlink()
    scenes = read_scenes(out) if resume else {}
    scenes.update({scene_sha(s.scene_dict): s.scene_dict for s in specs})
    tmp = out / (SCENES + ".tmp")
    tmp.write_bytes(gzip.compress(json.dumps(scenes, sort_keys=True).encode(), mtime=0))
    os.replace(tmp, out / SCENES)
    write_manifest(out, manifest["files"] if resume and manifest else [])


def write_manifest(out: Path, files) -> None:
    """`.study.json`: the files (names inside `out`) this study wrote, so `overwrite` removes them and no other."""
    names = sorted({Path(f).name for f in files} | {"results.parquet", SCENES})
    _write_text_atomic(out / MANIFEST, json.dumps({"files": names}, indent=1) + "\n")


def read_scenes(out: Path) -> dict[str, dict]:
    """{scene hash: scene file form} of every scene a study in `out` ran (empty where it wrote none)."""
    try:
        d = json.loads(gzip.decompress((out / SCENES).read_bytes()))
    except (OSError, ValueError, EOFError):
        return {}
    return d if isinstance(d, dict) else {}


def _write_text_atomic(path: Path, text: str) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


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


def _plain(value):
    """A numpy scalar as the Python value JSON writes (the rows' other values are JSON's own)."""
    if hasattr(value, "item"):
        return value.item()
    raise TypeError(f"a results row holds a {type(value).__name__}, which the journal cannot write")


class Journal:
    """The finished runs of a study that is running: one JSON line a run (a `result_row`), appended to
    `folder/results.journal.jsonl`, flushed and synced before the next run is recorded, so a study killed at
    any moment keeps every run it recorded. `settle` turns the journal into the results table."""

    def __init__(self, folder: Path):
        self.path = folder / JOURNAL
        self._file = open(self.path, "a", encoding="utf-8")  # noqa: SIM115 (closed by `close`)

    def append(self, row: dict) -> None:
        self._file.write(json.dumps(row, default=_plain) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self) -> None:
        self._file.close()


def read_journal(path: Path) -> list[dict]:
    """The rows of a journal (`Journal`). A last line cut short (the study was killed while writing it) is left
    out: that run is not recorded and is run again. Any other line that is not a row is a StudyError naming the
    file and the line."""
    lines = path.read_text(encoding="utf-8").split("\n")  # a whole file ends with a newline: lines[-1] == ""
    rows = []
    for k, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except ValueError:
            if k == len(lines):  # no newline after it: the write the kill cut short
                break
            row = None
        if not isinstance(row, dict) or "run_id" not in row:
            raise StudyError(f"{path}: line {k} is not a results row; move the file away to start again")
        rows.append(row)
    return rows


def settle(folder: Path) -> int:
    """Write the journal a study left in `folder` (`Journal`) into its results table, then remove the journal;
    how many runs it held (0, and nothing touched, where there is no journal or the folder is not a study's). A
    run in both (a study killed between writing the table and removing the journal) is kept once, as the journal
    has it."""
    path, results = folder / JOURNAL, folder / "results.parquet"
    if not path.exists() or (_manifest(folder) is None and not results.exists()):  # not a study's folder: untouched
        return 0
    new = read_journal(path)
    old = read_results(results).to_dict("records") if results.exists() else []
    ids = {r["run_id"] for r in new}
    write_atomic(to_frame([r for r in old if r["run_id"] not in ids] + new), results)
    path.unlink()
    return len(new)




RUN_COLUMNS_EXTRA = {"lower_bound_m": "float64", "turning_radius_m": "float64"}


def write_runs(df: pd.DataFrame, out: Path) -> Path:
    """`out/runs.csv.gz`: every run of `df` (sorted by run id) with every results column but `path`, and the
    columns the report derives from each scene (`lower_bound_m`, `turning_radius_m`); floats in full precision
    (they read back exactly), gzip without a time stamp, so the same runs give the same bytes. A few hundred
    bytes a run: what git keeps of a study, and all its tables need (`read_runs`)."""
    cols = [c for c in [*COLUMNS, *RUN_COLUMNS_EXTRA] if c in df.columns and c != "path"]
    text = df[cols].sort_values("run_id", kind="stable").to_csv(index=False, lineterminator="\n")
    path = out / RUNS
    tmp = path.with_suffix(".tmp")
    tmp.write_bytes(gzip.compress(text.encode(), mtime=0))
    os.replace(tmp, path)
    return path


def read_runs(path: Path) -> pd.DataFrame:
    """A study's runs from `runs.csv.gz` (`write_runs`) or `results.parquet`, typed as the results table;
    StudyError (one line, naming the file) when it is neither."""
    if path.suffix == ".parquet":
        return read_results(path)
    try:
        df = pd.read_csv(path, dtype=str, keep_default_na=False, na_values=[""])
    except Exception as exc:  # a missing, truncated or foreign file
        msg = " ".join(str(exc).split())[:200]
        raise StudyError(f"{path}: unreadable runs table ({type(exc).__name__}: {msg})") from None
    missing = [c for c in ("run_id", "label", "suite", "scene", "scene_sha", "status", "length_m") if c not in df]
    if missing:
        raise StudyError(f"{path}: not a study's runs table (no column {', '.join(missing)})")
    types = {**DTYPES, **RUN_COLUMNS_EXTRA}
    for c in df.columns:
        kind = types.get(c, "string")
        if kind in ("bool", "boolean"):
            df[c] = df[c].map({"True": True, "False": False}).astype("boolean" if kind == "boolean" else bool)
        elif kind in ("int64", "Int64"):
            df[c] = pd.to_numeric(df[c]).astype(kind)
        elif kind == "float64":
            df[c] = pd.to_numeric(df[c]).astype(kind)
        else:
            df[c] = df[c].astype(kind)
    return df
