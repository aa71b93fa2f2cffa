"""`starplanner compare`: the one door into a study, for scene files, registered suites or a study config.

Every planner on every scene (scene files and globs, whose suite is their folder's name; registered suites by
name, `--suite`; or a config, `--config`, which `python -m experiments.run compare` passes for the built-in study),
randomised planners once per seed, each run in an isolated child process killed from outside when it overruns, on
this machine or a Dask cluster. Each finished run is a line of `results.journal.jsonl` at once, `results.parquet` is
written when the study ends (`--resume` continues an interrupted study from both), then the report: `summary.md`,
`paired.csv`, `headline.md`, plots and `planner_arena.db`.

Everything is checked before any run starts (planners and their parameters, suites and scene files, the output
folder, an existing results table, the Dask scheduler); a problem is one line, exit 2, and nothing is written.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from starplanner.cli.args import count, count_at_most, name_list, output_folder, time_limit
from starplanner.cli.commands import UsageError

#: The planners `compare` runs without `--planners`: the paper's planner, its near-optimal successor, Hybrid A*
#: and OMPL's quickest feasibility planner (the first is the reference of the paired tables).
DEFAULT_PLANNERS = ("star-plus", "star", "hybrid-astar", "ompl-rrtconnect-rs")
DEFAULT_TIME_LIMIT = 2.0
DEFAULT_SEEDS = 3
DEFAULT_OUT = "compare"
MAX_SEEDS = 100_000  # compare --seeds: runs per scene and randomised planner
MAX_WORKERS = 4096  # compare --workers: runs at once


def add_compare_parser(sub) -> argparse.ArgumentParser:
    """The `compare` subcommand's parser (returned, so the caller adds the shared `--plugin` option)."""
    pc = sub.add_parser(
        "compare", help="run planners on scenes: a comparative study (tables, paired statistics, plots)",
        description="Every planner on every scene (files, registered suites or a study config), each run isolated "
                    "in a child process killed from outside when it overruns (a crash or a hang is that run's "
                    "failure), on this machine or a Dask cluster. Records every run at once in results.journal.jsonl "
                    "and writes results.parquet at the end (--resume continues an interrupted study), then "
                    "summary.md, paired.csv, headline.md (the first planner against every other, "
                    "paired), plots and planner_arena.db.")
    pc.add_argument("scenes", nargs="*", metavar="SCENE",
                    help="scene files or quoted globs ('scenes/**/*.json'); a file's suite is its folder's name")
    pc.add_argument("--suite", type=name_list, action="extend", default=None, metavar="NAME[,NAME...]",
                    help="registered suites (built-in or a plugin's; `starplanner suites` lists them)")
    pc.add_argument("--scenes-per-suite", type=count, default=None, metavar="N",
                    help="at most N scenes of each --suite (default 3)")
    pc.add_argument("--planners", type=name_list, default=None, metavar="A,B,...",
                    help=f"registered planner names, the reference of the paired tables first (default "
                         f"{','.join(DEFAULT_PLANNERS)})")
    pc.add_argument("--time-limit", type=time_limit, default=None, metavar="S",
                    help=f"each run's budget in seconds, in (0, 1e6] (default {DEFAULT_TIME_LIMIT:g})")
    pc.add_argument("--seeds", type=count_at_most(MAX_SEEDS), default=None, metavar="N",
                    help=f"seeds 0..N-1 for randomised planners; deterministic ones run once (default "
                         f"{DEFAULT_SEEDS})")
    pc.add_argument("--workers", type=count_at_most(MAX_WORKERS), default=None, metavar="N",
                    help="runs at once (default: the CPU count; with --executor dask and no --scheduler, the "
                         "LocalCluster's workers)")
    pc.add_argument("--executor", choices=("local", "dask"), default=None,
                    help="local child processes (default), or a Dask cluster (--scheduler, else a LocalCluster)")
    pc.add_argument("--scheduler", default=None, metavar="ADDR",
                    help="a running Dask scheduler, tcp://HOST:8786 (implies --executor dask); its workers need "
                         "only the installed starplanner")
    pc.add_argument("--out", type=output_folder, default=None, metavar="DIR",
                    help=f"output folder (default ./{DEFAULT_OUT}); a folder holding files no study wrote is refused")
    pc.add_argument("--config", type=str, default=None, metavar="FILE",
                    help="a study config (YAML/JSON: planners with params, suites, scenes as files/globs relative to "
                         "it, seeds, budgets, groups, best_known, plugins); the options above override its fields")
    pc.add_argument("--quick", action="store_true", help="the config's `quick` section laid over it")
    again = pc.add_mutually_exclusive_group()
    again.add_argument("--resume", action="store_true", help="add only the runs missing from DIR/results.parquet")
    again.add_argument("--overwrite", action="store_true",
                       help="start again: what an earlier study wrote there is replaced (its results table kept as "
                            "results-previous.parquet); nothing else in DIR is touched")
    again.add_argument("--report-from", type=str, default=None, metavar="FILE",
                       help="no runs: recompute the report (tables, plots) from a study's runs.csv.gz or "
                            "results.parquet, into --out (default the file's folder); --config gives its groups")
    pc.add_argument("--no-progress", action="store_true", help="no progress line on stderr")
    pc.set_defaults(func=cmd_compare)
    return pc


def add_suites_parser(sub) -> argparse.ArgumentParser:
    """The `suites` subcommand: the registered suites (built-in and plugins') with their descriptions."""
    ps = sub.add_parser("suites", help="list the registered scene suites (for compare --suite)")
    ps.set_defaults(func=cmd_suites)
    return ps


def cmd_suites(args) -> int:
    from starplanner.suites import suite_info, suite_names

    for name in suite_names():
        info = suite_info(name)
        print(f"{name:18s} {'' if info.headline else '(reported apart) '}{info.description}")
    return 0


def plugin_spec(spec: str) -> str:
    """How a plugin is named to the workers: a file by its absolute path (a worker's working folder is its own),
    a module by its name (it must be importable there)."""
    path = Path(spec)
    return str(path.resolve()) if spec.endswith(".py") or path.is_file() else spec


def _config_mapping(args) -> tuple[dict, str, Path]:
    """The study's mapping form from `--config` (with `--quick`) or the defaults, and where its paths start."""
    from starplanner.files import read_mapping

    if args.config:
        d = read_mapping(args.config, UsageError)
        if args.quick:
            if not isinstance(d.get("quick"), dict):
                raise UsageError(f"--quick: {args.config} has no 'quick' section")
            d = {**d, **d["quick"]}
        d.pop("quick", None)
        return d, str(args.config), Path(args.config).resolve().parent
    if args.quick:
        raise UsageError("--quick needs --config (it lays the config's `quick` section over it)")
    if not args.scenes and not args.suite:
        raise UsageError("compare: give scene files (or globs), --suite NAME, or --config FILE")
    d = {"name": "compare", "planners": list(DEFAULT_PLANNERS), "seeds": list(range(DEFAULT_SEEDS)),
         "budgets": [DEFAULT_TIME_LIMIT]}
    return d, "compare", Path.cwd()


def build_config(args):
    """The checked `StudyConfig` of the arguments.

    Parameters
    ----------
    args : argparse.Namespace
        `compare`'s arguments: `scenes`, `suite`, `scenes_per_suite`, `config`, `quick`, `planners`,
        `time_limit`, `seeds`, `plugin`.

    Returns
    -------
    StudyConfig

    Raises
    ------
    UsageError
        One line naming what is wrong (an unknown planner or suite, a pattern matching no file, a bad field).
    """
    from starplanner.study.spec import study_config

    d, source, base = _config_mapping(args)
    if args.scenes or args.suite:  # scenes or suites on the command line replace the config's
        d["scenes"], d["suites"] = list(args.scenes), list(args.suite or [])
        if args.scenes:
            base = Path.cwd()
    if args.scenes_per_suite is not None:
        d["scenes_per_suite"] = args.scenes_per_suite
    if args.planners is not None:
        d["planners"] = args.planners
        d.pop("reference", None)  # the first of --planners is the reference
    if args.time_limit is not None:
        d["budgets"] = [args.time_limit]
        d.pop("suite_budgets", None)
    if args.seeds is not None:
        d["seeds"] = list(range(args.seeds))
    plugins = [plugin_spec(p) for p in getattr(args, "plugin", None) or []]
    if plugins and isinstance(d.get("plugins") or [], list):  # (a config's malformed `plugins` is reported below)
        d["plugins"] = [*(d.get("plugins") or []), *plugins]
    try:
        return study_config(d, source, base)
    except ValueError as exc:
        raise UsageError(str(exc)) from None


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


def _executor(args) -> str:
    executor = args.executor or ("dask" if args.scheduler else "local")
    if args.scheduler and executor != "dask":
        raise UsageError("--scheduler needs --executor dask")
    if executor == "dask":
        try:
            import dask.distributed  # noqa: F401
        except ImportError:
            raise UsageError("--executor dask needs dask's distributed scheduler: pip install "
                             "'starplanner[cluster]'") from None
    return executor


def cmd_compare(args) -> int:
    """Run the study the arguments describe and write its results and report into `--out`."""
    from starplanner.scene import SceneError
    from starplanner.study import StudyError, expand, prepare_out, report_study, run_study

    if args.report_from:
        from types import SimpleNamespace

        first = args.planners[0] if args.planners else None  # the reference, as in a study of --planners
        bare = SimpleNamespace(reference=first, planners=[], groups={}, best_known=None)
        return _report_from(args, build_config(args) if args.config else bare)
    cfg = build_config(args)
    executor = _executor(args)
    try:
        specs = expand(cfg)  # loads and checks every scene; the one expansion of the study
    except (SceneError, ValueError, KeyError) as exc:
        raise UsageError(str(exc.args[0] if isinstance(exc, KeyError) else exc)) from None
    if not specs:
        raise UsageError(f"{cfg.name}: no runs (every planner entry is restricted to suites the study does not run)")
    out = Path(args.out or DEFAULT_OUT)
    try:
        prepare_out(out, specs, resume=args.resume, overwrite=args.overwrite, check_only=True)
    except StudyError as exc:
        raise UsageError(str(exc)) from None
    if args.scheduler:
        _check_scheduler(args.scheduler)
    scenes = {(s.suite, s.scene) for s in specs}
    suites = sorted({s.suite for s in specs})
    print(f"{cfg.name}: {_n(len(specs), 'run')} ({_n(len(cfg.planners), 'planner')}, {_n(len(scenes), 'scene')} "
          f"in {_n(len(suites), 'suite')}: {', '.join(suites)}; seeds {cfg.seeds}, budgets {cfg.budgets} s) -> {out}",
          flush=True)
    t0 = time.perf_counter()
    try:
        df = run_study(specs, out, study=cfg.name, workers=args.workers, executor=executor, scheduler=args.scheduler,
                       resume=args.resume, overwrite=args.overwrite, progress=not args.no_progress)
    except StudyError as exc:
        raise UsageError(str(exc)) from None
    summ, files, reference = report_study(df, specs, cfg, out)
    solved = int((df["status"] == "solved").sum())
    print(f"{len(df)} runs in {time.perf_counter() - t0:.0f} s; {solved} solved")
    cols = ["suite", "planner", "runs", "success_%", "time_median_s", "length_ratio_median", "cusps_median"]
    if summ["suite"].nunique() > 6 and (summ["planner"] == reference).any():
        summ = summ[summ["planner"] == reference]  # one row a suite; all of them are in summary.md
    print(summ[cols].to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    print(f"wrote {out / 'results.parquet'} and {len(files)} tables, plots and planner_arena.db: every planner "
          f"and suite in {out / 'summary.md'}" + (f"; {reference} against every other, paired, in "
                                                  f"{out / 'headline.md'}" if len(cfg.planners) > 1 else ""))
    return 0


def _report_from(args, cfg) -> int:
    """`--report-from FILE`: the report of a finished study recomputed from its runs table, no run started;
    `cfg` (from --config, else one group and the first of --planners the reference) gives its groups."""
    from starplanner.study import StudyError, prepare_out, report_study
    from starplanner.study.store import read_runs, read_scenes

    src = Path(args.report_from)
    out = Path(args.out) if args.out else src.parent
    try:
        prepare_out(out, [], resume=True, overwrite=False, check_only=True)
        df = read_runs(src)
    except StudyError as exc:
        raise UsageError(str(exc)) from None
    out.mkdir(parents=True, exist_ok=True)
    summ, files, reference = report_study(df, [], cfg, out, scenes=read_scenes(src.parent))
    print(f"{len(df)} runs of {', '.join(sorted(set(df['study'].dropna())))} from {src}: {len(files)} files "
          f"in {out} ({reference} against every other in {out / 'headline.md'})")
    return 0
