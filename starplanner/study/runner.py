"""Running a study: every run of its config not yet in the results table, in isolation, on this machine or a
Dask cluster; every finished run recorded at once (a synced line of the journal), so an interrupted study loses
nothing and `resume=True` skips what is already there.

Executors: `local` (a pool of `workers` slots on this machine) and `dask` (tasks on a Dask cluster: a scheduler
address, or a LocalCluster started here). Workers build their own planners and OMPL objects from the run's
`RunSpec` (plain data), so nothing unpicklable crosses the wire; what they run is
`starplanner.study.execute.run_isolated`, in the installed package. Each finished run is one line of the folder's
journal (`store.Journal`); the table is written from it once, at the end (`store.settle` does it for a study that
was killed), so recording a run costs this process about 0.13 ms of CPU, not a rewrite of the table.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import time
from pathlib import Path

import pandas as pd

from starplanner.planner import SOLVED
from starplanner.study.execute import run_isolated
from starplanner.study.spec import RunSpec
from starplanner.study.store import (
    Journal,
    keep_results,
    prepare_out,
    read_results,
    result_row,
    settle,
    to_frame,
    write_atomic,
)


class Progress:
    """A one-line progress bar on stderr: done/total, not solved, and an ETA that weighs the runs still to
    come by their time budgets (the long-budget runs would otherwise make the estimate far too short)."""

    def __init__(self, budgets: list[float], enabled: bool = True):
        self.total, self.done, self.failed, self.t0 = len(budgets), 0, 0, time.perf_counter()
        self.left = float(sum(budgets)) + 0.05 * len(budgets)
        self.spent = 0.0
        self.enabled = enabled and self.total > 0

    def update(self, ok: bool, budget: float) -> None:
        self.done += 1
        self.failed += not ok
        w = budget + 0.05
        self.left -= w
        self.spent += w
        if not self.enabled:
            return
        el = time.perf_counter() - self.t0
        eta = el / self.spent * max(self.left, 0.0) if self.spent else 0.0
        bar = 30
        fill = int(bar * self.done / self.total)
        sys.stderr.write(f"\r[{'#' * fill}{'.' * (bar - fill)}] {self.done}/{self.total} runs, {self.failed} not "
                         f"solved, {el:5.0f} s elapsed, ETA {eta:5.0f} s ")
        sys.stderr.flush()
        if self.done == self.total:
            sys.stderr.write("\n")


def run_study(specs: list[RunSpec], out: Path, *, study: str, workers: int | None = None, executor: str = "local",
              scheduler: str | None = None, resume: bool = False, progress: bool = True,
              grace: float = 10.0, overwrite: bool = False) -> pd.DataFrame:
    """Run every spec (a study's runs, `spec.expand`) not yet in `out/results.parquet`, the rows named `study`;
    returns the full results table."""
    settle(out)  # a killed study's journal into its table first: then kept, resumed, refused or moved aside
    prepare_out(out, specs, resume=resume, overwrite=overwrite)  # refuses a user's folder; manifest, scenes.json
    results_path = out / "results.parquet"
    rows: list[dict] = []
    keep_results(results_path, resume=resume, overwrite=overwrite)  # never deletes: refuses, or moves aside
    if resume and results_path.exists():
        old = read_results(results_path)
        wanted = {s.run_id for s in specs}
        stale = old[~old["run_id"].isin(wanted)]
        if len(stale):  # runs the config no longer asks for: kept aside, so the table matches the config
            aside = out / "results-stale.parquet"
            moved = len(stale)
            if aside.exists():
                stale = pd.concat([pd.read_parquet(aside), stale], ignore_index=True)
            write_atomic(stale, aside)
            print(f"{moved} results of runs no longer in the config moved to {aside} ({len(stale)} there now)",
                  file=sys.stderr)
            old = old[old["run_id"].isin(wanted)]
        rows = old.to_dict("records")
        have = set(old["run_id"])
        specs = [s for s in specs if s.run_id not in have]
    bar = Progress([sp.budget for sp in specs], progress)
    workers = workers or os.cpu_count() or 1

    journal = Journal(out)

    def record(spec: RunSpec, out_: dict) -> None:
        row = result_row(spec, out_, study)
        journal.append(row)
        rows.append(row)
        bar.update(out_.get("status") == SOLVED, spec.budget)

    try:
        _run_all(specs, record, workers, executor, scheduler, grace)
    finally:
        journal.close()
    df = to_frame(rows) if rows else to_frame([])
    df = df.sort_values(["suite", "scene", "planner", "budget_s", "seed"], kind="stable").reset_index(drop=True)
    write_atomic(df, results_path)
    journal.path.unlink()
    return df


def _run_all(specs: list[RunSpec], record, workers: int, executor: str, scheduler: str | None, grace: float) -> None:
    """Every spec, isolated, on the executor; `record` called in this thread as each run finishes."""
    if executor == "local":
        from concurrent.futures import ThreadPoolExecutor, as_completed

        # threads only wait on child processes; the work happens in the isolated children
        with ThreadPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(run_isolated, dataclasses.replace(s, workers=workers), grace): s for s in specs}
            for f in as_completed(futures):
                record(futures[f], f.result())
    elif executor == "dask":
        from dask.distributed import Client, LocalCluster, as_completed

        cluster = None
        if scheduler:
            client = Client(scheduler)
        else:
            import dask

            # non-daemonic workers may start the forkserver children that isolate each run
            with dask.config.set({"distributed.worker.daemon": False}):
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
            client = Client(cluster)
        try:
            slots = sum(client.nthreads().values()) or workers  # runs the cluster's workers take at once
            futures = {client.submit(run_isolated, dataclasses.replace(s, workers=slots), grace, key=f"run-{s.run_id}",
                                     pure=False): s for s in specs}
            for f in as_completed(futures):
                record(futures[f], f.result())
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    else:
        raise ValueError("executor must be 'local' or 'dask'")


