"""`python -m experiments.animate RESULTS.parquet SCENE --out x.gif`: several planners driving one scene side by
side, from a study's results table (each planner's first solved seed at the largest budget, as in the overlays).

SCENE is a scene name from the table (`--list` shows those with at least one solved path). Bad input prints one
line and exits 2; nothing is written before every argument has been checked.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from starplanner.planner import SOLVED


def solved_paths(df, scene: str, planners: list[str] | None = None) -> dict:
    """{planner: Path} for `scene`: each planner's first solved seed at its largest budget."""
    from starplanner.path import Path as SPath

    sub = df[(df["scene"] == scene) & (df["status"] == SOLVED)]
    sub = sub.sort_values(["budget_s", "seed"], ascending=[False, True])
    out = {}
    for planner, g in sub.groupby("planner", sort=True):
        if planners and planner not in planners:
            continue
        out[planner] = SPath.from_dict(json.loads(g.iloc[0]["path"]))
    return out


def main(argv: list[str] | None = None) -> int:
    from starplanner.animate import MAX_FRAMES
    from starplanner.cli import OneLineParser, animation_file, frame_count, headless, positive_float

    headless()
    p = OneLineParser(prog="python -m experiments.animate", description=__doc__.splitlines()[0])
    p.add_argument("results", type=Path, help="a study's results.parquet")
    p.add_argument("scene", nargs="?", default=None, help="scene name in the table")
    p.add_argument("--out", type=animation_file, default=None, help="animation to write (.gif; .mp4 with ffmpeg)")
    p.add_argument("--planners", default=None, help="comma-separated planner names (default: every solved one)")
    p.add_argument("--frames", type=frame_count, default=120, help=f"number of frames, 2-{MAX_FRAMES} (default 120)")
    p.add_argument("--fps", type=positive_float, default=20.0, help="frames per second (default 20)")
    p.add_argument("--list", action="store_true", help="list the scenes with solved paths and their planners")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return 2 if exc.code else 0

    def fail(msg: str) -> int:
        print(f"error: {msg}", file=sys.stderr)
        return 2

    import pandas as pd

    if not args.results.is_file():
        return fail(f"{args.results}: no such results table")
    try:
        df = pd.read_parquet(args.results)
    except Exception as exc:  # pyarrow raises several types for a file that is not Parquet
        return fail(f"{args.results}: not a results table ({type(exc).__name__})")
    missing = {"scene", "suite", "planner", "status", "path", "budget_s", "seed"} - set(df.columns)
    if missing:
        return fail(f"{args.results}: not a study's results table (no column {', '.join(sorted(missing))})")
    solved = df[df["status"] == SOLVED]
    if args.list:
        for scene, g in solved.groupby("scene"):
            print(f"{scene:28s} {', '.join(sorted(g['planner'].unique()))}")
        return 0
    if args.scene is None or args.out is None:
        return fail("give SCENE and --out (or --list)")
    if args.scene not in set(df["scene"]):
        return fail(f"scene {args.scene!r} is not in {args.results}; see --list")
    planners = [s.strip() for s in args.planners.split(",")] if args.planners else None
    paths = solved_paths(df, args.scene, planners)
    if not paths:
        return fail(f"no solved path for scene {args.scene!r}" + (f" by {args.planners}" if planners else ""))
    scene_dict = _scene_dict(df, args.scene, args.results.parent)
    if scene_dict is None:
        return fail(f"scene {args.scene!r}: its geometry is neither in {args.results.parent / 'scenes.json.gz'} "
                    "nor in a registered suite")
    from starplanner.animate import animate_planners
    from starplanner.scene import scene_from_dict

    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    n = animate_planners(scene_from_dict(scene_dict), paths, args.out, frames=args.frames, fps=args.fps,
                         title=f"{args.scene}: {len(paths)} planners, driven at the same speed")
    print(f"{len(paths)} planners, {n} frames -> {args.out}")
    return 0


def _scene_dict(df, name: str, folder: Path) -> dict | None:
    """The scene named `name`: from the study folder's `scenes.json.gz` (every study writes the geometry of the
    scenes it ran), else rebuilt from its registered suite (a study written before the scenes were kept)."""
    from starplanner.study.store import read_scenes
    from starplanner.suites import suite

    kept = read_scenes(folder)
    for sha in dict.fromkeys(df.loc[df["scene"] == name, "scene_sha"]) if "scene_sha" in df else ():
        if sha in kept:
            return kept[sha]

    for suite_name in dict.fromkeys(df.loc[df["scene"] == name, "suite"]):
        for n in (4, 16, 64):
            try:
                scenes = suite(suite_name, n)
            except KeyError:
                break
            hit = next((s for s in scenes if s.name == name), None)
            if hit is not None:
                return hit.to_dict()
            if len(scenes) < n:
                break
    return None


if __name__ == "__main__":
    raise SystemExit(main())
