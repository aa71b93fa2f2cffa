"""Comparative studies: planners x scenes x seeds x time budgets, run in isolation, one tidy results table.

- `spec`: the config (`StudyConfig`, `load_study_config`), its runs (`RunSpec`, `expand`) and the table's columns;
- `execute`: one run in isolation (`run_isolated`), what a worker runs;
- `runner`: `run_study`, on this machine or a Dask cluster, resumable, nothing lost;
- `store`: the results table on disk, never deleted;
- `report`: tables (summary, paired statistics), plots and the Planner Arena database (`report_study`: as a
  config asks for them).

`starplanner compare` (`starplanner.cli.compare`) is the one door into a study: scene files, registered suites or a
config (`python -m experiments.run compare` passes the built-in study's) -> `expand` -> `run_study` ->
`report_study`.
"""

from starplanner.study.execute import execute, run_isolated
from starplanner.study.report import report_study
from starplanner.study.runner import run_study
from starplanner.study.spec import COLUMNS, DTYPES, METRIC_COLUMNS, RunSpec, StudyConfig, expand, load_study_config
from starplanner.study.store import StudyError, prepare_out, read_results, to_frame, write_atomic

__all__ = ["COLUMNS", "DTYPES", "METRIC_COLUMNS", "RunSpec", "StudyConfig", "StudyError", "execute", "expand",
           "load_study_config", "prepare_out", "read_results", "report_study", "run_isolated", "run_study",
           "to_frame", "write_atomic"]
