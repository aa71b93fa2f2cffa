"""Command line: `starplanner planners | plan | check | show | animate | import-svg`.

Every option is checked before any work starts: bad input (scene files, path files, options, planner
parameters) prints one line naming the argument and exits with status 2, with nothing written and no traceback.
`plan` exits 1 when the planner fails (the path file is still written with the status and reason);
`check` exits 0 for a valid path and 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import textwrap
from pathlib import Path as FilePath

from starplanner.files import read_mapping
from starplanner.params import ParameterError
from starplanner.scene import SceneError, load_scene

MAX_FRAMES = 200  # starplanner.animate.MAX_FRAMES (not imported here: it brings matplotlib); a test ties them

#: Written into every path file: what the numbers in it mean.
UNITS = {"length": "m", "angle": "rad", "time": "s", "curvature": "1/m"}
POSE_FIELDS = ["x", "y", "theta", "direction"]


class UsageError(Exception):
    pass


def default_step(vehicle) -> float:
    """Spacing of the written poses when `--step` is not given: min(0.05 m, R/20, L/10), so that a consumer
    sees the curve (at most 1/20 rad of heading between poses on an arc) whatever the vehicle's size."""
    return min(0.05, vehicle.turning_radius / 20.0, vehicle.length / 10.0)


def _write_json(path: str, data: dict) -> None:
    FilePath(path).parent.mkdir(parents=True, exist_ok=True)
    FilePath(path).write_text(json.dumps(data, indent=1) + "\n")


#: Most heading change between consecutive written poses on an arc (rad), whatever `--step` asks for.
ARC_MAX_TURN = 0.05


def result_to_dict(result, scene, step: float) -> dict:
    path = result.path if result.solved else None
    d = {
        "status": result.status,
        "reason": result.reason,
        "planner": result.planner,
        "scene": scene.name,
        "units": UNITS,
        "angle_unit": "rad",
        "planning_time_s": result.planning_time,
        "length": path.length if path else None,
        "cusps": path.cusps if path else None,
        "step": step,
        "arc_max_turn_rad": ARC_MAX_TURN,
        "pose_fields": POSE_FIELDS,
        "poses": path.sample(step, ARC_MAX_TURN).tolist() if path else [],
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
    from starplanner.params import planner_parameters
    from starplanner.registry import describe_planners

    if args.params:
        for prm in planner_parameters(args.params):
            print(f"{prm.name:22s} {prm.type_name:18s} default {prm.default!r:10s} {prm.meaning}; {prm.allowed()}")
        return 0
    for name, desc in describe_planners().items():
        print(f"{name:28s} {desc}")
    return 0


def plot_title(scene, result) -> str:
    """Planner, length, cusps and planning time (or the failure) for a plot of one result."""
    head = f"{scene.name}: {result.planner}"
    if result.solved:
        return (f"{head}\nlength {result.path.length:.2f} m, {result.path.cusps} cusps, "
                f"{result.planning_time * 1e3:.0f} ms")
    return f"{head}\n" + textwrap.shorten(f"{result.status}: {result.reason}", 200, placeholder=" [...]").replace(
        "; ", ";\n", 2)


def cmd_plan(args) -> int:
    from starplanner.params import build_planner

    scene = load_scene(args.scene)
    planner = build_planner(args.planner, args.param or [])
    step = args.step if args.step is not None else default_step(scene.vehicle)
    result = planner.plan(scene, time_limit=args.time_limit, seed=args.seed)
    target = f" -> {args.out}" if args.out else ""
    if args.out:
        _write_json(args.out, result_to_dict(result, scene, step))
    if result.solved:
        print(f"{result.planner}: solved in {result.planning_time * 1e3:.1f} ms, length "
              f"{result.path.length:.3f} m, {result.path.cusps} cusps{target}")
    else:
        print(f"{result.planner}: {result.status}: {result.reason}{target}")
    if args.plot:
        from starplanner.plot import plot_scene

        _make_parent(args.plot)
        plot_scene(scene, result.path if result.solved else None, args.plot, title=plot_title(scene, result))
        print(f"plot -> {args.plot}")
    if args.animate:
        if result.solved:
            from starplanner.animate import animate_path

            _make_parent(args.animate)
            frames = animate_path(scene, result.path, args.animate, title=plot_title(scene, result))
            print(f"animation ({frames} frames) -> {args.animate}")
        else:
            print("no animation: the planner found no path")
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
    _make_parent(args.out)
    plot_scene(scene, path, args.out, title=_path_file_title(scene, path, args.path))
    print(f"plot -> {args.out}")
    return 0


def _path_file_title(scene, path, filename: str | None) -> str:
    """The scene name, and for a path: planner, length, cusps and planning time as the path file gives them."""
    if path is None:
        return scene.name
    meta = read_mapping(filename, UsageError)
    t = meta.get("planning_time_s")
    time_text = f", {t * 1e3:.0f} ms" if isinstance(t, (int, float)) else ""
    return (f"{scene.name}: {meta.get('planner') or FilePath(filename).name}\n"
            f"length {path.length:.2f} m, {path.cusps} cusps{time_text}")


def cmd_animate(args) -> int:
    from starplanner.animate import animate_path

    scene = load_scene(args.scene)
    path = load_path_file(args.path)
    _make_parent(args.out)
    frames = animate_path(scene, path, args.out, frames=args.frames, fps=args.fps,
                          title=_path_file_title(scene, path, args.path))
    print(f"animation ({frames} frames) -> {args.out}")
    return 0


def cmd_import_svg(args) -> int:
    from starplanner.scene import save_scene
    from starplanner.svgimport import scene_from_svg, vehicle_from_svg

    vehicle = vehicle_from_svg(args.vehicle_svg, args.turning_radius) if args.vehicle_svg else args.vehicle
    scene = scene_from_svg(args.svg, vehicle, start=args.start, goal=args.goal, benchmr=args.benchmr,
                           convex_hull=args.convex_hull, margin=args.margin, name=args.name,
                           note=f"imported from {args.svg}")
    _make_parent(args.out)
    save_scene(scene, args.out)
    print(f"{len(scene.obstacles)} obstacles, bounds {list(scene.bounds)} -> {args.out}")
    return 0


# -- argument types: each checks its value at parse time and names the problem --------------------------------


def _make_parent(path: str) -> None:
    FilePath(path).parent.mkdir(parents=True, exist_ok=True)


def _converted(text: str, convert, what: str):
    """`convert(text)`, or the one-line argparse error naming `what` was expected."""
    try:
        return convert(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None


def positive_float(text: str) -> float:
    v = _converted(text, float, "a number")
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return v


def nonnegative_float(text: str) -> float:
    v = _converted(text, float, "a number")
    if not (math.isfinite(v) and v >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text!r}")
    return v


def seed_int(text: str) -> int:
    v = _converted(text, int, "an integer")
    if not 0 <= v < 2**32:
        raise argparse.ArgumentTypeError(f"must be an integer in [0, 2**32), got {text!r}")
    return v


def frame_count(text: str) -> int:
    v = _converted(text, int, "an integer")
    if not 2 <= v <= MAX_FRAMES:  # the animation's own cap: more would be dropped silently
        raise argparse.ArgumentTypeError(f"must be between 2 and {MAX_FRAMES}, got {text!r}")
    return v


def _not_a_directory(text: str) -> str:
    if not text:
        raise argparse.ArgumentTypeError("empty file name")
    if FilePath(text).is_dir() or text.endswith(("/", "\\")):
        raise argparse.ArgumentTypeError(f"{text!r} is a directory; give a file name")
    return text


def output_file(text: str) -> str:
    """A file to write (JSON, YAML): not a directory; its parent folders are created when it is written."""
    return _not_a_directory(text)


def figure_file(text: str) -> str:
    """A figure to write: an extension matplotlib can write (.png, .pdf, .svg, ...), not a directory."""
    _not_a_directory(text)
    from starplanner.plot import figure_formats

    ext = FilePath(text).suffix.lower().lstrip(".")
    if ext not in figure_formats():
        raise argparse.ArgumentTypeError(f"{text!r}: cannot write a figure as {'.' + ext if ext else 'no extension'}"
                                         f"; use one of {', '.join('.' + e for e in figure_formats())}")
    return text


def animation_file(text: str) -> str:
    """An animation to write: .gif (Pillow), or .mp4 when ffmpeg is installed."""
    _not_a_directory(text)
    ext = FilePath(text).suffix.lower()
    if ext == ".mp4":
        from matplotlib import animation

        if not animation.writers.is_available("ffmpeg"):
            raise argparse.ArgumentTypeError(f"{text!r}: MP4 needs ffmpeg, which is not installed; write a .gif")
    elif ext != ".gif":
        raise argparse.ArgumentTypeError(f"{text!r}: an animation is written as .gif (or .mp4 with ffmpeg)")
    return text


def vehicle_spec(text: str):
    from starplanner.scene import Vehicle

    try:
        length, width, radius = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected LENGTH,WIDTH,TURNING_RADIUS, got {text!r}") from None
    if not all(math.isfinite(v) and v > 0 for v in (length, width, radius)):
        raise argparse.ArgumentTypeError(f"length, width and turning radius must be finite and > 0, got {text!r}")
    try:
        return Vehicle(length, width, radius)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def pose_spec(text: str):
    from starplanner.scene import Pose

    try:
        x, y, deg = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y,HEADING_DEG, got {text!r}") from None
    if not all(math.isfinite(v) for v in (x, y, deg)):
        raise argparse.ArgumentTypeError(f"x, y and heading must be finite, got {text!r}")
    return Pose(x, y, math.radians(deg))


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error (no usage block): `starplanner plan: error: argument --step: ...`."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="starplanner", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    pl = sub.add_parser("planners", help="list the registered planners (or one planner's parameters)")
    pl.add_argument("--params", metavar="PLANNER", default=None,
                    help="list this planner's parameters: name, type, default, meaning and allowed values (for "
                         "plan --param)")
    pl.set_defaults(func=cmd_planners)

    pp = sub.add_parser("plan", help="plan a path in a scene file",
                        description="Plan a path in SCENE and write it as a path file (--out), a figure (--plot) "
                                    "and/or an animation (--animate); at least one of the three is needed.")
    pp.add_argument("scene", help="scene file (.json, .yaml)")
    pp.add_argument("--planner", default="star", help="registered planner name (see `starplanner planners`; "
                                                       "default star)")
    pp.add_argument("--time-limit", type=positive_float, default=None, metavar="S",
                    help="planning budget in seconds, > 0 (default: the planner's own, see the README)")
    pp.add_argument("--seed", type=seed_int, default=None, help="random seed for sampling planners (integer >= 0)")
    pp.add_argument("--step", type=positive_float, default=None, metavar="M",
                    help="spacing of the poses written, in metres (default min(0.05, R/20, L/10) for the "
                         "scene's vehicle: turning radius R, length L)")
    pp.add_argument("--param", action="append", metavar="NAME=VALUE",
                    help="planner constructor parameter, converted by its type (repeatable; "
                         "`starplanner planners --params NAME` lists them)")
    pp.add_argument("--out", type=output_file, default=None, metavar="PATH.json",
                    help="path file to write (poses in m and rad, exact primitives, status and reason)")
    pp.add_argument("--plot", type=figure_file, default=None, metavar="FIG",
                    help="draw the scene and path to this figure (.png, .pdf, .svg, ...)")
    pp.add_argument("--animate", type=animation_file, default=None, metavar="ANIM",
                    help="animate the vehicle driving the path (.gif; .mp4 with ffmpeg)")
    pp.set_defaults(func=cmd_plan)

    pc = sub.add_parser("check", help="score a path file and say whether it is valid")
    pc.add_argument("scene", help="scene file (.json, .yaml)")
    pc.add_argument("path", help="path file written by `plan` (or any JSON with poses [[x, y, theta, dir], ...])")
    pc.set_defaults(func=cmd_check)

    pi = sub.add_parser("import-svg", help="make a scene file from an SVG drawing of obstacles")
    pi.add_argument("svg", help="SVG drawing; every closed shape is an obstacle")
    pi.add_argument("--out", type=output_file, required=True, help="scene file to write (.json, .yaml)")
    pi.add_argument("--vehicle", type=vehicle_spec, default="1.0,0.6,1.0", metavar="L,W,R",
                    help="length,width,turning radius in metres (default 1.0,0.6,1.0)")
    pi.add_argument("--vehicle-svg", default=None, help="take length and width from this drawing's bounding box")
    pi.add_argument("--turning-radius", type=positive_float, default=4.0, metavar="M",
                    help="turning radius with --vehicle-svg, in metres (default 4.0)")
    pi.add_argument("--start", type=pose_spec, default=None, metavar="X,Y,DEG",
                    help="start pose (default: a free pose near the lower-left corner)")
    pi.add_argument("--goal", type=pose_spec, default=None, metavar="X,Y,DEG",
                    help="goal pose (default: a free pose near the upper-right corner)")
    pi.add_argument("--benchmr", action="store_true", help="Bench-MR's convention: y flipped")
    pi.add_argument("--convex-hull", action="store_true", help="replace each polygon by its convex hull (Bench-MR)")
    pi.add_argument("--margin", type=nonnegative_float, default=0.0, metavar="M",
                    help="grow the obstacles' bounding box by this, in metres (default 0)")
    pi.add_argument("--name", default=None, help="scene name (default: the SVG file's name)")
    pi.set_defaults(func=cmd_import_svg)

    ps = sub.add_parser("show", help="draw a scene (and a path)")
    ps.add_argument("scene", help="scene file (.json, .yaml)")
    ps.add_argument("--path", default=None, help="path file to draw on the scene")
    ps.add_argument("--out", type=figure_file, required=True, metavar="FIG",
                    help="figure to write (.png, .pdf, .svg, ...)")
    ps.set_defaults(func=cmd_show)

    pa = sub.add_parser("animate", help="animate the vehicle driving a path file")
    pa.add_argument("scene", help="scene file (.json, .yaml)")
    pa.add_argument("path", help="path file written by `plan`")
    pa.add_argument("--out", type=animation_file, required=True, metavar="ANIM",
                    help="animation to write (.gif; .mp4 with ffmpeg)")
    pa.add_argument("--frames", type=frame_count, default=120, help=f"number of frames, 2-{MAX_FRAMES} (default 120)")
    pa.add_argument("--fps", type=positive_float, default=20.0, help="frames per second (default 20)")
    pa.set_defaults(func=cmd_animate)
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
        if args.command == "plan" and not (args.out or args.plot or args.animate):
            raise UsageError("plan: give --out, --plot or --animate (otherwise nothing is written)")
    except SystemExit as exc:  # argparse already printed its message
        return 2 if exc.code else 0
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        code = args.func(args)
    except (SceneError, UsageError, ParameterError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
    return code
