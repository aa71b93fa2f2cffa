"""`python -m experiments.run NAME [--out DIR]`: reproduce a figure or table of the paper.

NAME is an experiment config under experiments/configs/ (`list` shows them, `all` runs every figure).
Unknown names and missing or malformed configs print a message listing the valid names and exit 2.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
CONFIGS = HERE / "configs"
ROOT = HERE.parent
DEFAULT_OUT = ROOT / "paper_figures"
FIGURES = ("fig3", "fig4", "figA2", "fig9", "fig10", "fig11")
_KEYS = {"name", "description", "kind", "scene", "planner", "planners", "paper", "labels", "mitre_limit", "title",
         "footprints", "show_ps", "pa_alpha"}


class ConfigError(Exception):
    pass


def available() -> dict[str, Path]:
    return {p.stem: p for p in sorted(CONFIGS.glob("*.yaml"))}


def load_config(name: str) -> dict:
    from experiments.figures import KINDS

    configs = available()
    if name not in configs:
        raise ConfigError(f"unknown experiment {name!r}; valid names: {', '.join(_valid_names())}")
    path = configs[name]
    try:
        cfg = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: malformed YAML ({exc})") from None
    if not isinstance(cfg, dict):
        raise ConfigError(f"{path}: expected a mapping")
    unknown = set(cfg) - _KEYS
    if unknown:
        raise ConfigError(f"{path}: unknown key(s) {', '.join(sorted(unknown))}")
    for key in ("name", "description", "kind", "scene"):
        if key not in cfg:
            raise ConfigError(f"{path}: missing key {key!r}")
    if cfg["kind"] not in KINDS:
        raise ConfigError(f"{path}: kind must be one of {', '.join(KINDS)}")
    scene = (HERE / cfg["scene"]).resolve()
    if not scene.exists():
        raise ConfigError(f"{path}: scene file {cfg['scene']} not found")
    cfg["scene_path"] = scene
    return cfg


def _valid_names() -> list[str]:
    return [*available(), "all", "list"]


def run_one(name: str, out: Path) -> None:
    from experiments.figures import KINDS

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


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m experiments.run", description=__doc__.splitlines()[0])
    p.add_argument("name", help="experiment name, `all` or `list`")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output folder (default paper_figures/)")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return 2 if exc.code else 0
    try:
        if args.name == "list":
            for name in available():
                print(f"{name:10s} {load_config(name)['description']}")
            print(f"{'all':10s} every figure above: {', '.join(FIGURES)}")
            return 0
        names = [n for n in FIGURES if n in available()] if args.name == "all" else [args.name]
        for name in names:
            run_one(name, args.out)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
