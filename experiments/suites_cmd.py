"""`python -m experiments.run suites [--csv] [--export DIR]`: every scene suite, its scenes, and whether each
scene's direct path is free.

The listing names each suite with its scene count and whether it counts in the headline tables (every suite
but `direct`), then each scene with its direct-path verdict (computed here, by
`starplanner.suites.direct.direct_free`) and its vehicle. `--csv` prints one row per scene instead, with the
columns `COLUMNS`; `--export DIR` writes every scene as `DIR/SUITE/SCENE.json` in the scene-file format
(`starplanner.scene.save_scene`), so that `starplanner plan DIR/SUITE/SCENE.json` reruns it. Each suite is
listed at its default size (`suite(name)`: all of a fixed list, the first candidates of a generated suite).
Bad arguments print one line on stderr and exit 2.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

COLUMNS = ("suite", "scene", "headline", "direct_free", "vehicle", "bounds", "obstacles", "note")


class _ArgumentError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, not argparse's usage block
        raise _ArgumentError(message)


def rows() -> list[dict]:
    """The listing's table.

    Returns
    -------
    list of dict
        One per scene of every suite, in `suite_names()` order and each suite's order, with the keys of `COLUMNS`
        (`direct_free` computed here) and `scene_obj`, the Scene.
    """
    from starplanner.suites import is_headline, suite, suite_names
    from starplanner.suites.direct import direct_free
    from starplanner.suites.vehicles import describe

    out = []
    for name in suite_names():
        for s in suite(name):
            b = s.bounds
            out.append({"suite": name, "scene": s.name, "headline": is_headline(name), "direct_free": direct_free(s),
                        "vehicle": describe(s.vehicle), "bounds": f"{b[0]:g} {b[1]:g} {b[2]:g} {b[3]:g}",
                        "obstacles": len(s.obstacles), "note": s.note, "scene_obj": s})
    return out


def export(table: list[dict], out: Path) -> int:
    """Write every scene of a listing as a scene file.

    Parameters
    ----------
    table : list of dict
        From `rows`.
    out : Path
        The folder; `out/SUITE/SCENE.json` is written for each row (folders created as needed; names through
        `file_slug`, so none leaves the folder).

    Returns
    -------
    int
        How many files were written.
    """
    from starplanner.scene import save_scene
    from starplanner.study.store import file_slug

    for r in table:
        folder = out / file_slug(r["suite"])
        folder.mkdir(parents=True, exist_ok=True)
        save_scene(r["scene_obj"], folder / f"{file_slug(r['scene'])}.json")
    return len(table)


def _text(table: list[dict]) -> str:
    lines = []
    width = max(len(r["scene"]) for r in table)
    for name in dict.fromkeys(r["suite"] for r in table):
        mine = [r for r in table if r["suite"] == name]
        free = sum(r["direct_free"] for r in mine)
        kind = "headline" if mine[0]["headline"] else "reported apart"
        lines.append(f"{name}: {len(mine)} scenes, {kind}; direct path free in {free}")
        for r in mine:
            verdict = "free" if r["direct_free"] else "collides"
            lines.append(f"  {r['scene']:<{width}}  direct {verdict:<8}  {r['vehicle']}")
    head = [r for r in table if r["headline"]]
    lines.append(f"{len(table)} scenes: {len(head)} headline ({sum(r['direct_free'] for r in head)} with a free "
                 f"direct path), {len(table) - len(head)} reported apart")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Run the command.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after `suites` (default: the process's).

    Returns
    -------
    int
        The exit status: 0, or 2 for bad arguments or an export folder that cannot be written.
    """
    p = _Parser(prog="python -m experiments.run suites",
                description="List every scene suite and its scenes, with whether each direct path is free.")
    p.add_argument("--csv", action="store_true", help=f"print CSV with the columns {', '.join(COLUMNS)}")
    p.add_argument("--export", type=Path, metavar="DIR", help="write every scene as DIR/SUITE/SCENE.json")
    try:
        args = p.parse_args(sys.argv[1:] if argv is None else list(argv))
    except _ArgumentError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except SystemExit as exc:  # --help
        return 2 if exc.code else 0
    if args.export is not None and args.export.exists() and not args.export.is_dir():
        print(f"error: --export {args.export}: not a folder", file=sys.stderr)
        return 2
    table = rows()
    if args.csv:
        w = csv.DictWriter(sys.stdout, fieldnames=COLUMNS, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        for r in table:
            w.writerow({**r, "headline": str(r["headline"]).lower(), "direct_free": str(r["direct_free"]).lower()})
    else:
        print(_text(table))
    if args.export is not None:
        try:
            n = export(table, args.export)
        except OSError as exc:
            print(f"error: --export {args.export}: {exc.strerror or exc}", file=sys.stderr)
            return 2
        print(f"wrote {n} scene files under {args.export}", file=sys.stderr if args.csv else sys.stdout)
    return 0
