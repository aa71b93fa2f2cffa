"""`starplanner compare SCENE...`: the study's runner on scene files of your own.

Every planner on every scene file (globs accepted; a file's suite is its folder's name), randomised planners once
per seed, each run in an isolated child process killed from outside when it overruns, on this machine or a Dask
cluster; `results.parquet` is written after every run (`--resume` continues an interrupted study), then the
report: `summary.md`, `paired.csv`, `headline.md`, plots and `planner_arena.db`. It is the built-in study's
machinery (`starplanner.study`) with a config built from the arguments (`study_config`) or read from `--config`.

Everything is checked before any run starts (planners and their parameters, scene files, the output folder, an
existing results table, the Dask scheduler); a problem is one line, exit 2, and nothing is written.
"""

from __future__ import annotations

import time
from pathlib import Path

from starplanner.cli.commands import UsageError

#: The planners `compare` runs without `--planners`: the paper's planner, its near-optimal successor, Hybrid A*
#: and OMPL's quickest feasibility planner (the first is the reference of the paired tables).
DEFAULT_PLANNERS = ("star-plus", "star", "hybrid-astar", "ompl-rrtconnect-rs")
DEFAULT_TIME_LIMIT = 2.0
DEFAULT_SEEDS = 3
DEFAULT_OUT = "compare"


def plugin_spec(spec: str) -> str:
    """How a plugin is named to the workers: a file by its absolute path (a worker's working folder is its own),
    a module by its name (it must be importable there)."""
    path = Path(spec)
    return str(path.resolve()) if spec.endswith(".py") or path.is_file() else spec


def _suite_source(names: list[str]):
    """(known suite names, suite source) of the repository's experiments package, for a config naming built-in
    suites; UsageError where that package cannot be imported (an installed starplanner has only scene files)."""
    if not names:
        return None, None
    try:
        from experiments.scenes.suites import ALL_SUITES, suite
    except ImportError:
        raise UsageError(f"--config: the built-in suites ({', '.join(names)}) need the repository's experiments "
                         "package (run from the repository's root); give scene files instead") from None
    return ALL_SUITES, suite


def build_config(args):
    """The checked `StudyConfig` of the arguments, and the suite source its built-in suites need (or None).

    Parameters
    ----------
    args : argparse.Namespace
        `compare`'s arguments: `scenes`, `config`, `planners`, `time_limit`, `seeds`, `plugin`.

    Returns
    -------
    tuple
        (StudyConfig, suite source or None).

    Raises
    ------
    UsageError
        One line naming what is wrong (an unknown planner, a pattern matching no file, a bad config field).
    """
    from starplanner.files import read_mapping
    from starplanner.study.spec import planner_label, study_config

    plugins = [plugin_spec(p) for p in args.plugin or []]
    if args.config:
        d = read_mapping(args.config, UsageError)
        d.pop("quick", None)  # the built-in study's short form; not an option here
        source, base = str(args.config), Path(args.config).resolve().parent
    else:
        if not args.scenes:
            raise UsageError("compare: give scene files (or globs), or --config FILE")
        d = {"name": "compare", "planners": list(DEFAULT_PLANNERS), "seeds": list(range(DEFAULT_SEEDS)),
             "budgets": [DEFAULT_TIME_LIMIT]}
        source, base = "compare", Path.cwd()
    if args.scenes:  # scene files on the command line replace the config's scenes and suites
        d["scenes"], base = list(args.scenes), Path.cwd()
        d.pop("suites", None)
    if args.planners is not None:
        d["planners"] = args.planners
    if args.time_limit is not None:
        d["budgets"] = [args.time_limit]
        d.pop("suite_budgets", None)
    if args.seeds is not None:
        d["seeds"] = list(range(args.seeds))
    if plugins and isinstance(d.get("plugins") or [], list):  # (a config's malformed `plugins` is reported below)
        d["plugins"] = [*(d.get("plugins") or []), *plugins]
    suites = d.get("suites") or []
    known, source_fn = _suite_source(list(suites) if isinstance(suites, list) else [])
    try:
        cfg = study_config(d, source, base, known)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if len(cfg.planners) < 2:
        raise UsageError(f"{source}: a comparison needs at least two planners (the report pairs the first against "
                         f"every other); got {', '.join(planner_label(p) for p in cfg.planners)}")
    return cfg, source_fn


def _n(k: int, what: str) -> str:
    return f"{k} {what}{'' if k == 1 else 's'}"


def _check_scheduler(address: str) -> None:
    """UsageError unless a Dask scheduler answers at `address` (before anything is written)."""
    from dask.distributed import Client

    try:
        Client(address, timeout=10).close()
    except (OSError, TimeoutError) as exc:
        raise UsageError(f"--scheduler {address}: no Dask scheduler answers there ({exc})") from None
    except ValueError as exc:  # a malformed address
        raise UsageError(f"--scheduler {address}: {exc}") from None


def cmd_compare(args) -> int:
    """Run the study the arguments describe and write its results and report into `--out`."""
    from starplanner.scene import SceneError
    from starplanner.study.report import report
    from starplanner.study.runner import run_study
    from starplanner.study.spec import expand, planner_label, scene_sha
    from starplanner.study.store import StudyError, keep_results

    cfg, suite_source = build_config(args)
    executor = args.executor or ("dask" if args.scheduler else "local")
    if args.scheduler and executor != "dask":
        raise UsageError("--scheduler needs --executor dask")
    if executor == "dask":
        try:
            import dask.distributed  # noqa: F401
        except ImportError:
            raise UsageError("--executor dask needs dask's distributed scheduler: pip install "
                             "'starplanner[cluster]'") from None
    try:
        specs = expand(cfg, suite_source)  # loads and checks every scene file
    except (SceneError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    out = Path(args.out)
    if not args.overwrite:  # results already there without --resume: refused before anything is written
        try:
            keep_results(out / "results.parquet", resume=args.resume, overwrite=False)  # only checks, never moves
        except StudyError as exc:
            raise UsageError(str(exc)) from None
    if args.scheduler:
        _check_scheduler(args.scheduler)
    scenes = {scene_sha(s.scene_dict): s.scene_dict for s in specs}
    suites = sorted({s.suite for s in specs})
    print(f"{cfg.name}: {_n(len(specs), 'run')} ({_n(len(cfg.planners), 'planner')}, {_n(len(scenes), 'scene')} "
          f"in {_n(len(suites), 'suite')}: {', '.join(suites)}; seeds {cfg.seeds}, budgets {cfg.budgets} s) -> {out}",
          flush=True)
    t0 = time.perf_counter()
    try:
        df = run_study(cfg, out, workers=args.workers, executor=executor, scheduler=args.scheduler,
                       resume=args.resume, overwrite=args.overwrite, progress=not args.no_progress,
                       suite_source=suite_source)
    except StudyError as exc:
        raise UsageError(str(exc)) from None
    reference = planner_label(cfg.planners[0])
    summ, files = report(df, scenes, out, reference=reference, apart=())
    solved = int((df["status"] == "solved").sum())
    print(f"{len(df)} runs in {time.perf_counter() - t0:.0f} s; {solved} solved")
    cols = ["suite", "planner", "runs", "success_%", "time_median_s", "length_ratio_median", "cusps_median"]
    print(summ[cols].to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    print(f"wrote {out / 'results.parquet'} and {len(files)} tables, plots and planner_arena.db: every planner "
          f"and suite in {out / 'summary.md'}; {reference} against every other, paired, in {out / 'headline.md'}")
    return 0
