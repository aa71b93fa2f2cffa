"""Command line: `starplanner planners | plan | check | show`.

Bad input (scene files, path files, options) prints one line and exits with status 2, never a traceback.
`plan` exits 1 when the planner fails (the path file is still written with the status and reason);
`check` exits 0 for a valid path and 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path as FilePath

from starplanner.scene import SceneError, load_scene


class UsageError(Exception):
    pass


def _write_json(path: str, data: dict) -> None:
    FilePath(path).parent.mkdir(parents=True, exist_ok=True)
    FilePath(path).write_text(json.dumps(data, indent=1) + "\n")


def result_to_dict(result, scene, step: float) -> dict:
    path = result.path if result.solved else None
    d = {
        "status": result.status,
        "reason": result.reason,
        "planner": result.planner,
        "scene": scene.name,
        "planning_time_s": result.planning_time,
        "length": path.length if path else None,
        "cusps": path.cusps if path else None,
        "poses": path.sample(step).tolist() if path else [],
        "primitives": path.to_dict() if path else [],
    }
    for row in d["poses"]:
        row[3] = int(row[3])
    return d


def load_path_file(path: str):
    """A path from a `plan` output file: exact primitives when present, else the sampled poses."""
    from starplanner.pathfile import PathFileError, read_path_file

    try:
        return read_path_file(path).path()
    except PathFileError as exc:
        raise UsageError(str(exc)) from None


def cmd_planners(args) -> int:
    from starplanner.planner import describe_planners

    for name, desc in describe_planners().items():
        print(f"{name:28s} {desc}")
    return 0


def cmd_plan(args) -> int:
    from starplanner.planner import get_planner

    scene = load_scene(args.scene)
    params = {}
    for kv in args.param or []:
        if "=" not in kv:
            raise UsageError(f"--param {kv!r}: expected NAME=VALUE")
        k, v = kv.split("=", 1)
        try:
            params[k] = json.loads(v)
        except json.JSONDecodeError:
            params[k] = v
    try:
        planner = get_planner(args.planner, **params)
    except KeyError as exc:
        raise UsageError(str(exc.args[0])) from None
    except TypeError as exc:
        raise UsageError(f"planner {args.planner!r}: {exc}") from None
    if args.step <= 0 or not math.isfinite(args.step):
        raise UsageError("--step must be > 0")
    result = planner.plan(scene, time_limit=args.time_limit, seed=args.seed)
    _write_json(args.out, result_to_dict(result, scene, args.step))
    if result.solved:
        print(f"{result.planner}: solved in {result.planning_time * 1e3:.1f} ms, length "
              f"{result.path.length:.3f} m, {result.path.cusps} cusps -> {args.out}")
    else:
        print(f"{result.planner}: {result.status}: {result.reason} -> {args.out}")
    if args.plot:
        from starplanner.plot import plot_scene

        plot_scene(scene, result.path if result.solved else None, args.plot,
                   title=f"{scene.name}: {result.planner} ({result.status})")
        print(f"plot -> {args.plot}")
    return 0 if result.solved else 1


def cmd_check(args) -> int:
    from starplanner.pathfile import PathFileError, check_path_file, read_path_file

    scene = load_scene(args.scene)
    try:
        m = check_path_file(read_path_file(args.path), scene)  # the poses and the primitives, and their agreement
    except PathFileError as exc:
        raise UsageError(str(exc)) from None
    for k, v in m.as_dict().items():
        if k == "problems":
            continue
        print(f"{k:26s} {v:.6g}" if isinstance(v, float) else f"{k:26s} {v}")
    for p in m.problems:
        print(f"problem: {p}")
    print("VALID" if m.valid else "INVALID")
    return 0 if m.valid else 1


def cmd_show(args) -> int:
    from starplanner.plot import plot_scene

    scene = load_scene(args.scene)
    path = load_path_file(args.path) if args.path else None
    plot_scene(scene, path, args.out)
    print(f"plot -> {args.out}")
    return 0


def cmd_import_svg(args) -> int:
    from starplanner.scene import Vehicle, save_scene
    from starplanner.svgimport import _parse_pose, scene_from_svg, vehicle_from_svg

    if args.vehicle_svg:
        vehicle = vehicle_from_svg(args.vehicle_svg, args.turning_radius)
    else:
        try:
            length, width, radius = (float(v) for v in args.vehicle.split(","))
        except ValueError:
            raise UsageError(f"--vehicle: expected LENGTH,WIDTH,TURNING_RADIUS, got {args.vehicle!r}") from None
        vehicle = Vehicle(length, width, radius)
    scene = scene_from_svg(args.svg, vehicle, start=_parse_pose(args.start, "--start"),
                           goal=_parse_pose(args.goal, "--goal"), benchmr=args.benchmr,
                           convex_hull=args.convex_hull, margin=args.margin, name=args.name,
                           note=f"imported from {args.svg}")
    save_scene(scene, args.out)
    print(f"{len(scene.obstacles)} obstacles, bounds {list(scene.bounds)} -> {args.out}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="starplanner", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    sub.add_parser("planners", help="list the registered planners").set_defaults(func=cmd_planners)

    pp = sub.add_parser("plan", help="plan a path in a scene file")
    pp.add_argument("scene")
    pp.add_argument("--planner", default="star")
    pp.add_argument("--time-limit", type=float, default=None)
    pp.add_argument("--seed", type=int, default=None)
    pp.add_argument("--step", type=float, default=0.05, help="spacing of the poses written (m)")
    pp.add_argument("--param", action="append", metavar="NAME=VALUE", help="planner parameter (JSON value)")
    pp.add_argument("--out", required=True)
    pp.add_argument("--plot", default=None, metavar="PNG")
    pp.set_defaults(func=cmd_plan)

    pc = sub.add_parser("check", help="score a path file and say whether it is valid")
    pc.add_argument("scene")
    pc.add_argument("path")
    pc.set_defaults(func=cmd_check)

    pi = sub.add_parser("import-svg", help="make a scene file from an SVG drawing of obstacles")
    pi.add_argument("svg")
    pi.add_argument("--out", required=True)
    pi.add_argument("--vehicle", default="1.0,0.6,1.0", metavar="L,W,R", help="length,width,turning radius (m)")
    pi.add_argument("--vehicle-svg", default=None, help="take length and width from this drawing's bounding box")
    pi.add_argument("--turning-radius", type=float, default=4.0, help="with --vehicle-svg (default 4.0)")
    pi.add_argument("--start", default=None, metavar="X,Y,DEG")
    pi.add_argument("--goal", default=None, metavar="X,Y,DEG")
    pi.add_argument("--benchmr", action="store_true", help="Bench-MR's convention: y flipped")
    pi.add_argument("--convex-hull", action="store_true", help="replace each polygon by its convex hull (Bench-MR)")
    pi.add_argument("--margin", type=float, default=0.0, help="grow the obstacles' bounding box by this (m)")
    pi.add_argument("--name", default=None)
    pi.set_defaults(func=cmd_import_svg)

    ps = sub.add_parser("show", help="draw a scene (and a path)")
    ps.add_argument("scene")
    ps.add_argument("--path", default=None)
    ps.add_argument("--out", required=True)
    ps.set_defaults(func=cmd_show)
    return p


def headless() -> None:
    """Draw to files, never to a window: the entry points call this, no module does at import."""
    import matplotlib

    matplotlib.use("Agg")


def main(argv: list[str] | None = None) -> int:
    headless()
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse already printed its message
        return 2 if exc.code else 0
    try:
        code = args.func(args)
    except (SceneError, UsageError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
    return code
