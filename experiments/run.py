"""`python -m experiments.run NAME [--out DIR]`: reproduce a figure or table of the paper.

NAME is an experiment config under experiments/configs/ (`list` shows them, `all` runs the six paper figures,
fig3, fig4, figA2, fig9, fig10 and fig11), or a study with options of its own (`--help` lists them).
Unknown names and missing or malformed configs print a message listing the valid names and exit 2.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from starplanner.cli import OneLineParser, headless
from starplanner.files import read_mapping
from starplanner.suites import DATA as SUITE_DATA

HERE = Path(__file__).resolve().parent
CONFIGS = HERE / "configs"
ROOT = HERE.parent
SCENES = SUITE_DATA  # where the configs' scene paths start: the package's scene files (starplanner/suites/)
DEFAULT_OUT = ROOT / "paper_figures"
FIGURES = ("fig3", "fig4", "figA2", "fig9", "fig10", "fig11")  # `all`; other configs run by name
_KEYS = {"name", "description", "kind", "scene", "planner", "planners", "paper", "labels", "mitre_limit", "title",
         "footprints", "show_ps", "pa_alpha", "examples", "groups", "scenes", "figA3", "ns", "queries"}


def _kinds() -> dict:
    """Every experiment kind: the figures' and the appendices' (experiments/appendix.py)."""
    from experiments.appendix import KINDS as APPENDIX
    from experiments.figures import KINDS

    return {**KINDS, **APPENDIX}


class ConfigError(Exception):
    pass


def _folder(text: str) -> Path:
    """An output folder that can be created (not a file, not in a folder this process may not write in)."""
    from starplanner.cli.args import output_folder

    return Path(output_folder(text))


STUDIES = {"compare": "Comparative study: every planner on the scene suites (tables, plots, Planner Arena db)",
           "perf": "Performance: shortest-path stage vs peers, star stages, time to equal quality, checker",
           "plus": "Beyond the paper: star-plus against star, star-reverse and Hybrid A* (figure, table per suite)",
           "suites": "Every scene suite and its scenes, direct path free or not ([--csv] [--export DIR])",
           "anytime": "Time to quality: star-plus's anytime mode against OMPL's anytime planners (quality.md)",
           "best-known": "The best-known length of every scene, rebuilt from the committed runs (best_known.json)",
           "report": "A finished study's tables recomputed from its committed runs.csv.gz (--from FILE), no run",
           "reference": "The optimum reference not our own: long runs of OMPL and a fine Hybrid A* (no star-plus code)",
           "tune": "The baselines' parameters chosen on the tuning suites by one rule (tuning.md, tuned.json)"}


def available() -> dict[str, Path]:
    """The figure experiments (study configs such as compare.yaml are run by their own command)."""
    return {p.stem: p for p in sorted(CONFIGS.glob("*.yaml")) if p.stem not in STUDIES}


def load_config(name: str) -> dict:
    from experiments.appendix import NO_SCENE

    KINDS = _kinds()
    configs = available()
    if name not in configs:
        raise ConfigError(f"unknown experiment {name!r}; valid names: {', '.join(_valid_names())}")
    path = configs[name]
    cfg = read_mapping(path, ConfigError)
    unknown = set(cfg) - _KEYS
    if unknown:
        raise ConfigError(f"{path}: unknown key(s) {', '.join(sorted(unknown))}")
    for key in ("name", "description", "kind", "scene"):
        if key not in cfg and not (key == "scene" and cfg.get("kind") in NO_SCENE):
            raise ConfigError(f"{path}: missing key {key!r}")
    if cfg["kind"] not in KINDS:
        raise ConfigError(f"{path}: kind must be one of {', '.join(KINDS)}")
    if "scene" in cfg:
        scene = (SCENES / cfg["scene"]).resolve()
        if not scene.exists():
            raise ConfigError(f"{path}: scene file {cfg['scene']} not found")
        cfg["scene_path"] = scene
    return cfg


def _valid_names() -> list[str]:
    return [*available(), *STUDIES, "all", "list"]


def run_one(name: str, out: Path) -> None:
    KINDS = _kinds()
    cfg = load_config(name)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    report = KINDS[cfg["kind"]](cfg, out)
    dt = time.perf_counter() - t0
    print(f"{name}: {cfg['description']} ({dt:.2f} s)")
    for k, v in report.numbers.items():
        print(f"    {k}: {v}")
    for f in report.files:
        try:
            shown = f.relative_to(Path.cwd())
        except ValueError:
            shown = f
        print(f"    wrote {shown}")


def compare_main(argv: list[str], config: Path = CONFIGS / "compare.yaml") -> int:
    """The built-in study through the one door, `starplanner compare --config CONFIG`: its own options, with
    `--out` defaulting to paper_figures/NAME (NAME-quick with --quick)."""
    from starplanner.cli import main as cli_main
    from starplanner.files import read_mapping

    argv = list(argv)
    if "--config" not in argv:
        argv = ["--config", str(config), *argv]
    if not any(a == "--out" or a.startswith("--out=") for a in argv):
        cfg = Path(argv[argv.index("--config") + 1])
        try:
            name = str(read_mapping(cfg, ConfigError).get("name") or cfg.stem)
        except ConfigError:
            name = cfg.stem  # the door reports the config's problem in its own words
        argv += ["--out", str(DEFAULT_OUT / (name + ("-quick" if "--quick" in argv else "")))]
    return cli_main(["compare", *argv])


def perf_main(argv: list[str]) -> int:
    p = OneLineParser(prog="python -m experiments.run perf", description=STUDIES["perf"])
    p.add_argument("--quick", action="store_true", help="small sizes and short budgets (a few minutes)")
    p.add_argument("--out", type=_folder, default=None, help="output folder (default paper_figures/perf/)")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return 2 if exc.code else 0
    import json

    from experiments.perf import run_perf

    out = args.out or (DEFAULT_OUT / ("perf-quick" if args.quick else "perf"))
    t0 = time.perf_counter()
    files = run_perf(out, quick=args.quick)
    summary = json.loads((out / "perf_summary.json").read_text())
    for k, v in summary.items():
        if k != "machine":
            print(f"    {k}: {v}")
    print(f"perf: {len(files)} files in {out} ({time.perf_counter() - t0:.0f} s)")
    return 0


def plus_main(argv: list[str]) -> int:
    p = OneLineParser(prog="python -m experiments.run plus", description=STUDIES["plus"])
    p.add_argument("--out", type=_folder, default=DEFAULT_OUT, help="output folder (default paper_figures/)")
    p.add_argument("--random", type=int, default=0, metavar="N",
                   help="instead: the off-line check of star-plus on N random scenes (validity, determinism)")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return 2 if exc.code else 0
    if args.random < 0:
        print("error: --random must be >= 0", file=sys.stderr)
        return 2
    from experiments.plus_study import random_check, run_plus

    t0 = time.perf_counter()
    rep = random_check(args.random, args.out) if args.random else run_plus(args.out)
    for k, v in rep.numbers.items():
        print(f"    {k}: {v}")
    for f in rep.files:
        print(f"    wrote {f}")
    print(f"plus: {time.perf_counter() - t0:.0f} s")
    return 0


_EPILOG = f"""\
names:
  list                 every experiment with its description (figures, tables, appendices, studies)
  all                  the six paper figures: {', '.join(FIGURES)} (the others run by name)
  fig3 ... figA3, tables, taha, reverse, benchmr_parking
                       one figure or table each (configs in experiments/configs/NAME.yaml) [--out DIR]

studies (each has its own options; `python -m experiments.run NAME --help` describes them):
  compare [--quick] [any option of `starplanner compare`: --config FILE, --workers N, --scheduler ADDR,
          --out DIR, --resume | --overwrite, ...]
                       {STUDIES['compare']} (`starplanner compare --config experiments/configs/compare.yaml`)
  plus [--random N] [--out DIR]
                       {STUDIES['plus']}
  perf [--quick] [--out DIR]
                       {STUDIES['perf']}
  suites [--csv] [--export DIR]
                       {STUDIES['suites'].split(' ([')[0]}
  best-known [--out FILE]
                       {STUDIES['best-known']}
  report --from FILE [--config FILE] [--out DIR]
                       {STUDIES['report']} (default config compare.yaml)
  reference [any option of `starplanner compare`]
                       {STUDIES['reference']}
  tune [--no-run] [any option of `starplanner compare`]
                       {STUDIES['tune']}

a study of your own scene files: `starplanner compare SCENE... --planners A,B` (see `starplanner compare --help`)
"""


def main(argv: list[str] | None = None) -> int:
    headless()
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] == "plus":
        return plus_main(argv[1:])
    if argv and argv[0] == "compare":
        return compare_main(argv[1:])
    if argv and argv[0] == "anytime":  # a comparative study with its own config
        return compare_main(argv[1:], CONFIGS / "anytime.yaml")
    if argv and argv[0] == "report":  # `report --from FILE [--config FILE] [--out DIR]`: the one door, no runs
        rest = ["--report-from" if a == "--from" else a.replace("--from=", "--report-from=") for a in argv[1:]]
        if not any(a.startswith("--report-from") for a in rest):
            print("error: report: give --from FILE (a study's runs.csv.gz or results.parquet)", file=sys.stderr)
            return 2
        if "--config" not in rest and not any(a.startswith("--config=") for a in rest):
            rest = ["--config", str(CONFIGS / "compare.yaml"), *rest]  # the built-in study's groups and references
        from starplanner.cli import main as cli_main
        return cli_main(["compare", *rest])
    if argv and argv[0] == "reference":  # the independent optimum reference, a study with its own config
        return compare_main(argv[1:], CONFIGS / "reference.yaml")
    if argv and argv[0] == "tune":  # the baselines' tuning: a study with its own config, then the choice
        from experiments.tune import main as tune_main
        return tune_main(argv[1:])
    if argv and argv[0] == "perf":
        return perf_main(argv[1:])
    if argv and argv[0] == "suites":
        from experiments.suites_cmd import main as suites_main
        return suites_main(argv[1:])
    if argv and argv[0] == "best-known":
        from experiments.best_known import main as best_main
        return best_main(argv[1:])
    import argparse

    p = OneLineParser(prog="python -m experiments.run", description=__doc__.splitlines()[0], epilog=_EPILOG,
                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("name", help="an experiment (`list` shows every one), `all` (the six paper figures: "
                                f"{', '.join(FIGURES)}), or one of the studies below")
    p.add_argument("--out", type=_folder, default=DEFAULT_OUT, help="output folder (default paper_figures/)")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return 2 if exc.code else 0
    try:
        if args.name == "list":
            for name in available():
                print(f"{name:10s} {load_config(name)['description']}")
            for name, desc in STUDIES.items():
                print(f"{name:10s} {desc}")
            print(f"{'all':10s} the six paper figures: {', '.join(FIGURES)}")
            return 0
        names = [n for n in FIGURES if n in available()] if args.name == "all" else [args.name]
        for name in names:
            run_one(name, args.out)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # an output the pre-flight check of --out could not foresee
        print(f"error: cannot write {exc.filename or args.out}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
