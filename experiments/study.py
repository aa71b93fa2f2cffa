"""Comparative studies: planners x scenes x seeds x time budgets, run in isolation, one tidy results table.

Every run happens in a child process (a forkserver child, cheap to start), so a native crash or a hang in
one run is recorded as that run's failure and the study goes on; the parent enforces the time limit from
outside (budget x 1.5 + 10 s) and kills what overruns. Metrics are computed by the framework
(`starplanner.metrics.evaluate`), never by the planner. Results are written atomically after every run,
so an interrupted study loses nothing and `resume=True` skips what is already there.

Executors: `local` (a pool of `workers` slots on this machine) and `dask` (tasks on a Dask cluster: a
scheduler address, or a LocalCluster started here). Workers build their own planners and OMPL objects from
the run spec, a plain dict, so nothing unpicklable crosses the wire.
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing as mp
import os
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from experiments.safekeeping import StudyError, keep_results, read_results  # noqa: F401 (StudyError re-exported)
from starplanner.cli import headless
from starplanner.planner import FAILED, SOLVED, TIMEOUT

# The results table, defined once: each column and its dtype, in table order. A run's spec fills the first
# group; its outcome the rest (the shared metrics and the path only when it solved).
SPEC_DTYPES = {"study": "string", "run_id": "string", "planner": "string", "params": "string", "suite": "string",
               "scene": "string", "seed": "int64", "budget": "float64"}
METRIC_DTYPES = {"length": "float64", "cusps": "Int64", "max_curvature": "float64",
                 "normalized_curvature": "float64", "aol": "float64", "min_clearance": "float64",
                 "mean_clearance": "float64", "collision_free": "boolean", "start_position_error": "float64",
                 "goal_position_error": "float64", "goal_heading_error": "float64", "valid": "boolean"}
OUTCOME_DTYPES = {"status": "string", "reason": "string", "planning_time": "float64", "wall_time": "float64",
                  "validator_rejected": "bool", **METRIC_DTYPES, "path": "string", "convergence": "string",
                  "pa_source": "string"}  # star planners: where PA came from (exact, taha, ...; star/candidates.py)
DTYPES = {**SPEC_DTYPES, **OUTCOME_DTYPES}
COLUMNS = list(DTYPES)
METRIC_COLUMNS = list(METRIC_DTYPES)


def outcome(status: str, reason: str | None, planning_time: float, wall_time: float, **values: Any) -> dict:
    """One run's outcome: every outcome column, None where the run gave nothing."""
    unknown = set(values) - set(OUTCOME_DTYPES)
    if unknown:
        raise KeyError(f"not results columns: {', '.join(sorted(unknown))}")
    row = dict.fromkeys(OUTCOME_DTYPES)
    row.update(status=status, reason=reason, planning_time=planning_time, wall_time=wall_time,
               validator_rejected=False)
    row.update(values)
    return row


@dataclass(frozen=True)
class RunSpec:
    planner: str
    params: dict
    suite: str
    scene: str
    scene_dict: dict
    seed: int
    budget: float
    plugins: tuple[str, ...] = ()  # modules the worker imports first (planners outside the registry)

    @property
    def run_id(self) -> str:
        key = json.dumps([self.planner, self.params, self.suite, self.scene, self.scene_dict, self.seed,
                          self.budget], sort_keys=True)
        return hashlib.sha1(key.encode()).hexdigest()[:16]

    def as_dict(self) -> dict:
        return {"planner": self.planner, "params": self.params, "suite": self.suite, "scene": self.scene,
                "scene_dict": self.scene_dict, "seed": self.seed, "budget": self.budget,
                "plugins": list(self.plugins)}


@dataclass
class StudyConfig:
    name: str
    planners: list[dict]
    suites: list[str]
    scenes_per_suite: int | dict[str, int]
    seeds: list[int]
    budgets: list[float]
    metrics: list[str] = field(default_factory=lambda: list(METRIC_COLUMNS))
    # per suite, planner-name substring -> budget (first match wins), e.g. {bench-mr: {"-rs": 15, "-dubins": 45}}
    suite_budgets: dict[str, dict[str, float]] = field(default_factory=dict)
    plugins: list[str] = field(default_factory=list)


def load_study_config(path: Path, quick: bool = False) -> StudyConfig:
    from starplanner.files import read_mapping

    d = read_mapping(path, ValueError)
    if quick:
        if "quick" not in d:
            raise ValueError(f"{path}: no 'quick' section")
        d = {**d, **d["quick"]}
    d.pop("quick", None)
    known = {"name", "description", "planners", "suites", "scenes_per_suite", "seeds", "budgets", "metrics",
             "suite_budgets", "plugins"}
    unknown = set(d) - known
    if unknown:
        raise ValueError(f"{path}: unknown key(s) {', '.join(sorted(unknown))}")
    for k in ("planners", "suites", "seeds", "budgets"):
        if not d.get(k):
            raise ValueError(f"{path}: '{k}' must be a non-empty list")
    from experiments.configfields import study_field_problem

    if problem := study_field_problem(d):
        raise ValueError(f"{path}: {problem}")
    planners = [p if isinstance(p, dict) else {"name": p} for p in d["planners"]]
    import importlib

    from starplanner import planners as registered

    for mod in d.get("plugins") or []:
        try:
            importlib.import_module(mod)
        except ImportError as exc:
            raise ValueError(f"{path}: plugin {mod!r} cannot be imported ({exc})") from None

    names = set(registered())
    for p in planners:
        if p.get("name") not in names:
            raise ValueError(f"{path}: unknown planner {p.get('name')!r}")
    from experiments.scenes.suites import SUITES

    for s in d["suites"]:
        if s not in SUITES and s != "bench-mr":
            raise ValueError(f"{path}: unknown suite {s!r}; known: {', '.join([*SUITES, 'bench-mr'])}")
    per = d.get("scenes_per_suite", 3)
    per = {str(k): int(v) for k, v in per.items()} if isinstance(per, dict) else int(per)
    return StudyConfig(d.get("name", Path(path).stem), planners, list(d["suites"]), per,
                       [int(s) for s in d["seeds"]], [float(b) for b in d["budgets"]],
                       list(d.get("metrics", METRIC_COLUMNS)),
                       {str(k): {str(a): float(b) for a, b in v.items()}
                        for k, v in (d.get("suite_budgets") or {}).items()},
                       list(d.get("plugins") or []))


def expand(cfg: StudyConfig) -> list[RunSpec]:
    """Every run of the study. Deterministic planners run once per scene and budget (the first seed)."""
    from experiments.scenes.suites import suite
    from starplanner.registry import is_deterministic

    specs = []
    for suite_name in cfg.suites:
        per = cfg.scenes_per_suite
        n = per.get(suite_name, 3) if isinstance(per, dict) else per
        for scene in suite(suite_name, n):
            sd = scene.to_dict()
            for p in cfg.planners:
                seeds = cfg.seeds[:1] if is_deterministic(p["name"]) else cfg.seeds
                overrides = cfg.suite_budgets.get(suite_name, {})
                for budget in cfg.budgets:
                    b = next((v for k, v in overrides.items() if k in p["name"]), budget)
                    for seed in seeds:
                        specs.append(RunSpec(p["name"], dict(p.get("params", {})), suite_name, scene.name, sd,
                                             seed, float(b), tuple(cfg.plugins)))
    return specs


def execute(spec: dict) -> dict:
    """One run, in-process: build the scene and planner from the spec, plan, score with the shared metrics."""
    import importlib

    for mod in spec.get("plugins", ()):
        importlib.import_module(mod)
    from starplanner import get_planner
    from starplanner.metrics import evaluate
    from starplanner.scene import scene_from_dict

    scene = scene_from_dict(spec["scene_dict"])
    planner = get_planner(spec["planner"], **spec["params"])
    t0 = time.perf_counter()
    result = planner.plan(scene, time_limit=spec["budget"], seed=spec["seed"])
    wall = time.perf_counter() - t0
    values: dict[str, Any] = {"validator_rejected": result.validator_rejected}
    if result.solved:
        m = evaluate(result.path, scene).as_dict()
        values.update({k: m[k] for k in METRIC_COLUMNS})
        values["path"] = json.dumps(result.path.to_dict())
    values["convergence"] = json.dumps([list(c) for c in result.convergence]) if result.convergence else None
    values["pa_source"] = result.source if spec["planner"].startswith("star") else None
    return outcome(result.status, result.reason, result.planning_time, wall, **values)


def _child(spec: dict, conn) -> None:
    headless()
    try:
        conn.send(("ok", execute(spec)))
    except Exception:  # the parent records it; the study goes on
        conn.send(("error", traceback.format_exc(limit=4)))
    finally:
        conn.close()


_CTX = None


def _context():
    global _CTX
    if _CTX is None:
        _CTX = mp.get_context("forkserver")
        _CTX.set_forkserver_preload(["experiments.preload"])  # every planner and OMPL, imported once
    return _CTX


def run_isolated(spec: dict) -> dict:
    """One run in its own process, killed from outside if it overruns; crashes become that run's failure.

    A forkserver child where this process may have children; in a daemonic process (a Dask worker started
    with the default `distributed.worker.daemon: true`) a plain subprocess running this module."""
    limit = 1.5 * spec["budget"] + spec.get("grace", 10.0)
    t0 = time.perf_counter()
    if mp.current_process().daemon:
        msg, exitcode, hung = _via_subprocess(spec, limit)
    else:
        msg, exitcode, hung = _via_forkserver(spec, limit)
    wall = time.perf_counter() - t0
    if msg is None:
        if hung:
            why, status = f"hung: killed after {limit:.0f} s (budget {spec['budget']:g} s)", TIMEOUT
        elif exitcode is not None and exitcode < 0:
            why, status = f"crashed: killed by signal {-exitcode}", FAILED
        else:
            why, status = f"crashed: exit code {exitcode}", FAILED
        return outcome(status, why, wall, wall)
    kind, payload = msg
    if kind == "error":
        return outcome(FAILED, "raised: " + payload.strip().splitlines()[-1], wall, wall)
    return payload


def _via_forkserver(spec: dict, limit: float):
    ctx = _context()
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(spec, child), daemon=True)
    proc.start()
    child.close()
    msg, hung = None, False
    if parent.poll(limit):
        try:
            msg = parent.recv()
        except EOFError:
            msg = None
    else:
        hung = True
    proc.join(timeout=0 if hung else 5)
    if proc.is_alive():
        proc.kill()
        proc.join()
    return msg, proc.exitcode, hung


def _via_subprocess(spec: dict, limit: float):
    import subprocess

    try:
        done = subprocess.run([sys.executable, "-m", "experiments.study"], input=json.dumps(spec).encode(),
                              capture_output=True, timeout=limit)
    except subprocess.TimeoutExpired:
        return None, None, True
    if done.returncode != 0 or not done.stdout:
        return None, done.returncode, False
    return tuple(json.loads(done.stdout.decode().strip().splitlines()[-1])), 0, False


def _row(spec: RunSpec, out: dict, study: str) -> dict:
    row = dict(zip(SPEC_DTYPES, (study, spec.run_id, spec.planner, json.dumps(spec.params, sort_keys=True),
                                 spec.suite, spec.scene, spec.seed, spec.budget), strict=True))
    return {**row, **{k: out.get(k) for k in OUTCOME_DTYPES}}


def to_frame(rows: list[dict]) -> pd.DataFrame:
    df = pd.DataFrame(rows, columns=COLUMNS)
    return df.astype(DTYPES)


def write_atomic(df: pd.DataFrame, path: Path) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    df.to_parquet(tmp, index=False)
    os.replace(tmp, path)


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


def run_study(cfg: StudyConfig, out: Path, *, workers: int | None = None, executor: str = "local",
              scheduler: str | None = None, resume: bool = False, progress: bool = True,
              grace: float = 10.0, overwrite: bool = False) -> pd.DataFrame:
    """Run every spec not yet in `out/results.parquet`; returns the full results table."""
    out.mkdir(parents=True, exist_ok=True)
    results_path = out / "results.parquet"
    specs = expand(cfg)
    rows: list[dict] = []
    keep_results(results_path, resume=resume, overwrite=overwrite)  # never deletes: refuses, or moves aside
    if resume and results_path.exists():
        old = read_results(results_path)
        wanted = {s.run_id for s in specs}
        stale = old[~old["run_id"].isin(wanted)]
        if len(stale):  # runs the config no longer asks for: kept aside, so the table matches the config
            aside = out / "results-stale.parquet"
            if aside.exists():
                stale = pd.concat([pd.read_parquet(aside), stale], ignore_index=True)
            write_atomic(stale, aside)
            print(f"{len(stale)} results of runs no longer in the config moved to {aside}", file=sys.stderr)
            old = old[old["run_id"].isin(wanted)]
        rows = old.to_dict("records")
        have = set(old["run_id"])
        specs = [s for s in specs if s.run_id not in have]
    bar = Progress([sp.budget for sp in specs], progress)
    workers = workers or os.cpu_count() or 1

    def record(spec: RunSpec, out_: dict) -> None:
        rows.append(_row(spec, out_, cfg.name))
        write_atomic(to_frame(rows), results_path)
        bar.update(out_.get("status") == SOLVED, spec.budget)

    if executor == "local":
        from concurrent.futures import ThreadPoolExecutor, as_completed

        # threads only wait on child processes; the work happens in the isolated children
        with ThreadPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(run_isolated, {**s.as_dict(), "grace": grace}): s for s in specs}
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
            futures = {client.submit(run_isolated, {**s.as_dict(), "grace": grace}, key=f"run-{s.run_id}",
                                     pure=False): s for s in specs}
            for f in as_completed(futures):
                record(futures[f], f.result())
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    else:
        raise ValueError("executor must be 'local' or 'dask'")
    df = to_frame(rows) if rows else to_frame([])
    df = df.sort_values(["suite", "scene", "planner", "budget", "seed"], kind="stable").reset_index(drop=True)
    write_atomic(df, results_path)
    return df


if __name__ == "__main__":  # one isolated run: spec as JSON on stdin, ("ok"|"error", payload) on stdout
    headless()
    _spec = json.loads(sys.stdin.read())
    try:
        _out = ("ok", execute(_spec))
    except Exception:
        _out = ("error", traceback.format_exc(limit=4))
    sys.stdout.write("\n" + json.dumps(_out) + "\n")
