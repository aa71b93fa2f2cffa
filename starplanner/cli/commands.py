"""The commands of the command line: `planners`, `plan`, `show`, `animate`, `import-svg` (`check`: check.py)."""

from __future__ import annotations

import math
import sys
import textwrap
from contextlib import contextmanager
from pathlib import Path as FilePath

from starplanner.files import read_mapping
from starplanner.pathfile import MAX_POSES, capped_step, default_step, path_file_text, pose_count, result_to_dict
from starplanner.scene import load_scene


class UsageError(Exception):
    pass


@contextmanager
def writing(what: str, path: str | FilePath):
    """Write `what` to `path` inside this block: its parent folders are created first, and an OS error (a full
    disk, a folder that refuses files, a name too long) becomes a one-line `UsageError` naming the file.

    Parameters
    ----------
    what : str
        What is written, for the message ("path file", "figure", ...).
    path : str or pathlib.Path
        Where it is written.
    """
    try:
        FilePath(path).parent.mkdir(parents=True, exist_ok=True)
        yield
    except OSError as exc:
        raise UsageError(f"cannot write the {what} {str(path)!r}: {exc.strerror or exc}") from None


def _write_json(path: str, data: dict, what: str = "path file") -> None:
    with writing(what, path):
        FilePath(path).write_text(path_file_text(data))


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


def _step_for_scene(args, scene) -> float:
    """`--step`, or the vehicle's default; UsageError where even the straight line from start to goal would need
    more than MAX_POSES poses at the step asked for (known before planning)."""
    if args.step is None:
        return default_step(scene.vehicle)
    straight = scene.start.distance(scene.goal)
    need = straight / args.step + 2.0
    if need > MAX_POSES:
        raise UsageError(f"--step {args.step:g}: even the straight line from start to goal ({straight:.4g} m) would "
                         f"need {need:.3g} poses, more than a path file holds ({MAX_POSES:,}); use --step "
                         f"{straight / (MAX_POSES - 2):.2g} or more")
    return args.step


def _path_file_step(result, step: float) -> float | None:
    """The spacing the path file's poses are written at: `step`, raised (with a note on stderr) where this path
    would need more than MAX_POSES poses; None (primitives only) where no spacing is coarse enough."""
    if not result.solved:
        return step
    used = capped_step(result.path, step)
    if used is None:
        print(f"note: the path's arcs alone need {pose_count(result.path, result.path.length):.3g} poses, more than "
              f"a path file holds ({MAX_POSES:,}): only the exact primitives are written", file=sys.stderr)
    elif used != step:
        print(f"note: poses every {step:g} m would be {pose_count(result.path, step):.3g} for this "
              f"{result.path.length:.4g} m path, more than a path file holds ({MAX_POSES:,}): written every "
              f"{used:.3g} m instead (the exact primitives are written too)", file=sys.stderr)
    return used


def cmd_plan(args) -> int:
    from starplanner.params import build_planner

    scene = load_scene(args.scene)
    planner = build_planner(args.planner, args.param or [])
    step = _step_for_scene(args, scene)
    result = planner.plan(scene, time_limit=args.time_limit, seed=args.seed)
    target = f" -> {args.out}" if args.out else ""
    ended = f" (budget ended by {result.budget_ended_by})" if result.budget_ended_by else ""
    if result.solved:
        print(f"{result.planner}: solved in {result.planning_time * 1e3:.1f} ms, length "
              f"{result.path.length:.3f} m, {result.path.cusps} cusps{ended}{target}", flush=True)
    else:
        print(f"{result.planner}: {result.status}: {result.reason}{ended}{target}", flush=True)
    if args.out:  # the planning happened: the path file is written whatever comes after it
        _write_json(args.out, result_to_dict(result, scene, _path_file_step(result, step)))
    if args.plot:
        from starplanner.plot import plot_scene, star_offsets

        with writing("figure", args.plot):
            plot_scene(scene, result.path if result.solved else None, args.plot, title=plot_title(scene, result),
                       rejected=result.rejected_path, offsets=star_offsets(result, scene))
        print(f"plot -> {args.plot}")
    if args.animate:
        if result.solved:
            from starplanner.animate import animate_path

            with writing("animation", args.animate):
                frames = animate_path(scene, result.path, args.animate, title=plot_title(scene, result))
            print(_animation_done(result.path, frames, args.animate))
        else:
            print("no animation: the planner found no path")
    return 0 if result.solved else 1


def cmd_show(args) -> int:
    from starplanner.plot import plot_scene

    scene = load_scene(args.scene)
    path = load_path_file(args.path) if args.path else None
    with writing("figure", args.out):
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


def _animation_done(path, frames: int, out: str) -> str:
    """What `plan --animate` and `animate` print once the animation is written."""
    if path is None or not path.length > 0:
        return f"animation (a still: the path has zero length, start and goal are one pose) -> {out}"
    return f"animation ({frames} frames) -> {out}"


def cmd_animate(args) -> int:
    from starplanner.animate import GIF_MAX_FPS, animate_path

    scene = load_scene(args.scene)
    path = load_path_file(args.path)
    if args.fps > GIF_MAX_FPS and FilePath(args.out).suffix.lower() == ".gif":
        print(f"note: a GIF plays at most {GIF_MAX_FPS:g} frames per second (its delays are hundredths of a second, "
              f"and viewers show shorter ones as 100 ms): written at {GIF_MAX_FPS:g}; write an .mp4 for "
              f"{args.fps:g}", file=sys.stderr)
    with writing("animation", args.out):
        frames = animate_path(scene, path, args.out, frames=args.frames, fps=args.fps,
                              title=_path_file_title(scene, path, args.path))
    print(_animation_done(path, frames, args.out))
    return 0


def _pose_text(p) -> str:
    return f"({p.x:g}, {p.y:g}, {math.degrees(p.theta):g} deg)"


def cmd_import_svg(args) -> int:
    from starplanner.scene import save_scene
    from starplanner.svgimport import scene_from_svg, vehicle_from_svg

    vehicle = vehicle_from_svg(args.vehicle_svg, args.turning_radius) if args.vehicle_svg else args.vehicle
    note = f"Imported from {args.svg}."
    scene = scene_from_svg(args.svg, vehicle, start=args.start, goal=args.goal, benchmr=args.benchmr,
                           convex_hull=args.convex_hull, margin=args.margin, name=args.name, note=note)
    if said := scene.note[len(note):].strip():  # what the import left out or chose (also in the scene's note)
        print(f"note: {said}")
    with writing("scene file", args.out):
        save_scene(scene, args.out)
    print(f"{len(scene.obstacles)} obstacles, bounds {list(scene.bounds)}, start {_pose_text(scene.start)}, goal "
          f"{_pose_text(scene.goal)} -> {args.out}")
    return 0


