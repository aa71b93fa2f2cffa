"""Command line: `starplanner planners | plan | check | show | animate | import-svg | compare | suites`.

Every option is checked before any work starts: bad input (scene files, path files, options, planner
parameters) prints one line naming the argument and exits with status 2, with nothing written and no traceback.
`plan` exits 1 when the planner fails (the path file is still written with the status and reason);
`check` exits 0 for a valid path and 1 otherwise. Whatever else goes wrong is one line too: an error of a
library or of ours is `error: ...`, exit 2 (STARPLANNER_TRACEBACK=1 prints the traceback as well); Ctrl-C is
`interrupted`, exit 130, and SIGTERM `terminated`, exit 143, either way after the command's children are killed.
"""

from __future__ import annotations

import argparse
import sys

from starplanner.cli.args import (
    MAX_FRAMES,
    MAX_HOLD,
    animation_file,
    figure_file,
    frame_count,
    nonnegative_float,
    output_file,
    pose_spec,
    positive_float,
    seed_int,
    time_limit,
    vehicle_spec,
)
from starplanner.cli.check import cmd_check
from starplanner.cli.commands import UsageError, cmd_animate, cmd_import_svg, cmd_plan, cmd_planners, cmd_show
from starplanner.headless import headless
from starplanner.params import ParameterError
from starplanner.scene import SceneError

# experiments/ builds its own parsers from these (OneLineParser, animation_file, frame_count, positive_float)
__all__ = ["MAX_FRAMES", "OneLineParser", "UsageError", "animation_file", "build_parser", "frame_count", "headless",
           "main", "positive_float"]




class OneLineParser(argparse.ArgumentParser):
    """argparse with a one-line error (no usage block): `starplanner plan: error: argument --step: ...`."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message}\n")




def build_parser() -> argparse.ArgumentParser:
    p = OneLineParser(prog="starplanner", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    pl = sub.add_parser("planners", help="list the registered planners (or one planner's parameters)")
    pl.add_argument("--params", metavar="PLANNER", default=None,
                    help="list this planner's parameters: name, type, default, meaning and allowed values (for "
                         "plan --param)")
    _plugin_option(pl)
    pl.set_defaults(func=cmd_planners)

    _plan_parser(sub)
    pc = sub.add_parser("check", help="score a path file and say whether it is valid")
    pc.add_argument("scene", help="scene file (.json, .yaml)")
    pc.add_argument("path", help="path file written by `plan` (or any JSON with poses [[x, y, theta, dir], ...])")
    pc.set_defaults(func=cmd_check)

    _import_svg_parser(sub)
    _view_parsers(sub)
    _compare_parser(sub)
    return p


def _plan_parser(sub) -> None:
    pp = sub.add_parser("plan", help="plan a path in a scene file",
                        description="Plan a path in SCENE, print the outcome, and write it as a path file (--out), "
                                    "a figure (--plot) and/or an animation (--animate). The planner runs in a child "
                                    "process killed 1.05 x the time limit + 0.3 s after it began; a solved path whose "
                                    "file check would reject is a failure.")
    pp.add_argument("scene", help="scene file (.json, .yaml)")
    pp.add_argument("--planner", default="star", help="registered planner name (see `starplanner planners`; "
                                                       "default star)")
    pp.add_argument("--time-limit", type=time_limit, default=None, metavar="S",
                    help="planning budget in seconds, in (0, 1e6] (default: the planner's own, see the README); "
                         "the planner is killed 1.05 S + 0.3 s after it began")
    pp.add_argument("--seed", type=seed_int, default=None, help="random seed for sampling planners (integer >= 0)")
    pp.add_argument("--step", type=positive_float, default=None, metavar="M",
                    help="spacing of the poses written, in metres, at most the scene's diagonal (default "
                         "min(0.05, R/20, L/10) for the scene's vehicle: turning radius R, length L)")
    pp.add_argument("--param", action="append", metavar="NAME=VALUE",
                    help="planner constructor parameter, converted by its type (repeatable; "
                         "`starplanner planners --params NAME` lists them)")
    pp.add_argument("--out", type=output_file, default=None, metavar="PATH.json",
                    help="path file to write (poses in m and rad, exact primitives, status and reason)")
    pp.add_argument("--plot", type=figure_file, default=None, metavar="FIG",
                    help="draw the scene and path to this figure (.png, .pdf, .svg, ...)")
    pp.add_argument("--animate", type=animation_file, default=None, metavar="ANIM",
                    help="animate the vehicle driving the path (.gif; .mp4 with ffmpeg)")
    _plugin_option(pp)
    pp.set_defaults(func=cmd_plan)


def _import_svg_parser(sub) -> None:
    pi = sub.add_parser("import-svg", help="make a scene file from an SVG drawing of obstacles",
                        description="A scene from an SVG drawing, in the drawing's frame: bounds from its viewBox "
                                    "(else its width and height), y mirrored inside it so the scene looks like the "
                                    "drawing (x, y from its lower-left corner, in user units), every filled closed "
                                    "shape an obstacle (unfilled ones, fill=\"none\", are left out, with a note). "
                                    "--benchmr keeps Bench-MR's own convention instead.")
    pi.add_argument("svg", help="SVG drawing; every filled closed shape is an obstacle")
    pi.add_argument("--out", type=output_file, required=True, help="scene file to write (.json, .yaml)")
    pi.add_argument("--vehicle", type=vehicle_spec, default="1.0,0.6,1.0", metavar="L,W,R",
                    help="length,width,turning radius in metres (default 1.0,0.6,1.0)")
    pi.add_argument("--vehicle-svg", default=None, help="take length and width from this drawing's bounding box")
    pi.add_argument("--turning-radius", type=positive_float, default=4.0, metavar="M",
                    help="turning radius with --vehicle-svg, in metres (default 4.0)")
    pi.add_argument("--rear-overhang", type=nonnegative_float, default=None, metavar="M",
                    help="poses of the rear axle: metres from the body's rear face to the tracking point, in "
                         "[0, length] (default: the body's centre, the paper's model)")
    pi.add_argument("--start", type=pose_spec, default=None, metavar="X,Y,DEG",
                    help="start pose in the scene's frame (default: near the lower-left corner, where the star "
                         "planners can start: more than z from every obstacle, more than d from the walls)")
    pi.add_argument("--goal", type=pose_spec, default=None, metavar="X,Y,DEG",
                    help="goal pose (default: as the start, near the upper-right corner, in the start's piece of "
                         "free space)")
    pi.add_argument("--benchmr", action="store_true",
                    help="Bench-MR's convention: y -> -y, every shape an obstacle, bounds the obstacles' bounding "
                         "box, default poses the free ones nearest two corners")
    pi.add_argument("--convex-hull", action="store_true", help="replace each polygon by its convex hull (Bench-MR)")
    pi.add_argument("--margin", type=nonnegative_float, default=0.0, metavar="M",
                    help="grow the bounds (the drawing's frame; with --benchmr the obstacles' bounding box) by "
                         "this on every side, in metres (default 0)")
    pi.add_argument("--name", default=None, help="scene name (default: the output file's name, without extension)")
    pi.set_defaults(func=cmd_import_svg)


def _view_parsers(sub) -> None:
    """`show` and `animate`."""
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
    pa.add_argument("--frames", type=frame_count, default=120,
                    help=f"frames driving the path, 2-{MAX_FRAMES} (default 120); the last pose is then held one "
                         f"second, in at most {MAX_HOLD} more frames")
    pa.add_argument("--fps", type=positive_float, default=20.0,
                    help="frames per second (default 20; a GIF plays at most 50, an MP4 any rate)")
    pa.set_defaults(func=cmd_animate)


def _plugin_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--plugin", action="append", metavar="MODULE_OR_FILE",
                   help="import this module (my_pkg.planners) or Python file (my_planner.py) first, so that the "
                        "planners it registers can be used (repeatable)")


def _compare_parser(sub) -> None:
    from starplanner.cli.compare import add_compare_parser, add_suites_parser

    _plugin_option(add_compare_parser(sub))
    _plugin_option(add_suites_parser(sub))


def _already_imported(spec: str) -> bool:
    """Whether `spec` is a Python file some imported module already came from (a plugin imported by its module
    name too: loading the file again would register its planners a second time)."""
    from pathlib import Path

    if not spec.endswith(".py"):
        return False
    try:
        target = Path(spec).resolve()
    except OSError:
        return False
    for mod in list(sys.modules.values()):
        f = getattr(mod, "__file__", None)
        if f and f.endswith(".py") and Path(f).resolve() == target:
            return True
    return False


def _load_plugins(specs: list[str]) -> None:
    """`--plugin`s, imported before anything else; a bad one is a one-line UsageError."""
    from starplanner.registry import load_plugin

    for spec in specs:
        if _already_imported(spec):
            continue
        try:
            load_plugin(spec)
        except ValueError as exc:
            msg = str(exc)
            raise UsageError(f"--{msg}" if msg.startswith(f"plugin {spec}") else f"--plugin {spec}: {msg}") from None


def _one_line_warnings() -> None:
    """Warnings (a scene heading that looks like radians) as `warning: ...` on stderr, one line each."""
    import warnings

    def show(message, category, filename, lineno, file=None, line=None):
        print(f"warning: {message}", file=sys.stderr)

    warnings.showwarning = show


_MAIN_PID: list[int] = []  # the process that installed the handlers (a forked child inherits them)


def _on_signal(signum, frame):
    """Ctrl-C (SIGINT) or SIGTERM: kill every child of the command (a planner's, a study's forkserver and its
    runs), remove its half-written outputs, say so in one line, and leave at once with 128 + the signal's number
    (130, 143); in a forked child, only leave. At once: a study's threads would otherwise wait for every run."""
    import os
    import signal

    if not _MAIN_PID or os.getpid() != _MAIN_PID[0]:
        os._exit(128 + signum)
    from starplanner.bounded import kill_descendants
    from starplanner.cli.commands import remove_partial_outputs

    kill_descendants()
    remove_partial_outputs()
    try:
        sys.stdout.flush()
    except (OSError, ValueError):
        pass
    print("interrupted" if signum == signal.SIGINT else "terminated", file=sys.stderr, flush=True)
    os._exit(128 + signum)


_INPUTS = {"plan": ("scene",), "show": ("scene", "path"), "animate": ("scene", "path"),
           "import-svg": ("svg", "vehicle_svg")}
_OUTPUTS = {"plan": ("out", "plot", "animate"), "show": ("out",), "animate": ("out",), "import-svg": ("out",)}


def _output_over_input(args) -> str | None:
    """Why an output would be written over one of the command's own inputs (`plan s.json --out s.json`), or
    None."""
    from pathlib import Path

    def same(a: str, b: str) -> bool:
        try:
            return Path(a).resolve() == Path(b).resolve() or (Path(a).exists() and Path(b).exists()
                                                              and Path(a).samefile(b))
        except OSError:
            return False

    for out in _OUTPUTS.get(args.command, ()):
        for src in _INPUTS.get(args.command, ()):
            o, i = getattr(args, out, None), getattr(args, src, None)
            if o and i and same(o, i):
                flag = "--animate" if out == "animate" else f"--{out}"
                return f"{flag} {o}: that is the {src.replace('_', '-')} file read; give another file to write"
    return None


def _one_line(exc: BaseException) -> str:
    """An unexpected exception as one line: its type and its message's lines joined."""
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _run(args) -> int:
    """The command, every way it can end as one line on stderr and an exit status."""
    import os

    try:
        if problem := _output_over_input(args):
            raise UsageError(problem)
        _load_plugins(getattr(args, "plugin", None) or [])
        return args.func(args)
    except (SceneError, UsageError, ParameterError) as exc:
        print(f"error: {exc}", file=sys.stderr)
    except BrokenPipeError:  # `starplanner planners | head -1`: nothing more to say, and nothing to flush
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:  # an output no pre-flight check could foresee (the writes name their file themselves)
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"error: {where}{exc.strerror or exc}", file=sys.stderr)
    except KeyboardInterrupt:  # where the handler was not installed (not the main thread)
        print("interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a library's error, or ours: one line all the same
        if os.environ.get("STARPLANNER_TRACEBACK"):
            import traceback

            traceback.print_exc()
        print(f"error: {args.command}: {_one_line(exc)}", file=sys.stderr)
    return 2


def main(argv: list[str] | None = None) -> int:
    """Run the command line on `argv` (default sys.argv[1:]); the exit status (see the module's docstring)."""
    import os
    import signal
    import threading

    headless()
    _one_line_warnings()
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse already printed its message
        return 2 if exc.code else 0
    if threading.current_thread() is not threading.main_thread():
        return _run(args)
    _MAIN_PID[:] = [os.getpid()]
    previous = {sig: signal.signal(sig, _on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        return _run(args)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
