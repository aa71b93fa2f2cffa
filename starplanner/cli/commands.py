"""The commands of the command line: `planners`, `plan`, `show`, `animate`, `import-svg` (`check`: check.py).

`plan` runs the planner in a forked child (`starplanner.bounded.run_forked`) that it kills from outside
1.05 x the time limit + OUTSIDE_GRACE seconds after planning began, whatever the planner is doing (a C++ loop
inside OMPL that no `Termination` reaches), and where it crashes (a segfault) that is the run's failure; the
child also holds the path file it would write to what `check` says (`starplanner.pathcheck`), so a `solved`
file is never one `check` rejects. `import-svg` reads the drawing in a child whose memory is capped.
"""

from __future__ import annotations

import math
import os
import sys
import textwrap
import time
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path as FilePath

from starplanner.files import read_mapping
from starplanner.pathfile import MAX_POSES, capped_step, default_step, pose_count
from starplanner.scene import load_scene

#: `plan --time-limit T` returns within (1 + OUTSIDE_RTOL) T + OUTSIDE_GRACE s of the start of planning, plus
#: the write of its outputs: the child planning is killed then (0.3 s; the 0.2 s left to 0.5 s are for
#: reporting and leaving).
OUTSIDE_RTOL = 0.05
OUTSIDE_GRACE = 0.3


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


def write_file(what: str, path: str | FilePath, write) -> None:
    """`write(tmp)` into a hidden file beside `path` (same extension, so writers that go by it write the same
    format), then renamed over `path`: a failed write (a full disk, a figure that cannot be drawn) leaves the file
    that was there untouched and nothing partial behind. Where `path` is not a plain file (a device such as
    /dev/stdout, a symbolic link), it is written in place: a rename would replace the device or the link."""
    path = FilePath(path)
    with writing(what, path):
        if path.is_symlink() or (path.exists() and not path.is_file()):
            write(path)
            return
        tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
        _PARTIAL.add(tmp)
        try:
            write(tmp)
            os.replace(tmp, path)
        finally:
            tmp.unlink(missing_ok=True)
            _PARTIAL.discard(tmp)


_PARTIAL: set[FilePath] = set()  # the hidden files being written now


def remove_partial_outputs() -> None:
    """Remove the hidden files `write_file` is writing now (the command is being interrupted)."""
    for tmp in list(_PARTIAL):
        try:
            tmp.unlink(missing_ok=True)
        except OSError:
            pass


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
    more than MAX_POSES poses at the step asked for, or where it is longer than the scene's diagonal (the
    longest line a path in it holds: beyond, `check` would not take the file's step for its poses' spacing)."""
    if args.step is None:
        return default_step(scene.vehicle)
    xmin, ymin, xmax, ymax = scene.bounds
    diagonal = math.hypot(xmax - xmin, ymax - ymin)
    if args.step > diagonal:
        raise UsageError(f"--step {args.step:g}: must be at most the scene's diagonal, {diagonal:.6g} m (no line of "
                         "a path in it is longer)")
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


def held_to_check(result, scene, step: float):
    """`result`, or where it is solved and its path file (poses every `step`, raised as `plan` raises it) would
    fail `check`, the failure saying why (the path kept as `rejected_path`)."""
    from starplanner.pathcheck import check_path_file
    from starplanner.pathfile import path_file_from_data, result_to_dict
    from starplanner.planner import FAILED

    if not result.solved:
        return result
    data = result_to_dict(result, scene, capped_step(result.path, step))
    m = check_path_file(path_file_from_data(data, "the path file"), scene, with_clearance=False)
    if m.valid:
        return result
    return replace(result, status=FAILED, path=None, rejected_path=result.path,
                   reason="its path file would fail check: " + "; ".join(m.problems))


def _plan_here(planner, scene, time_limit, seed, step: float, keep_artefacts: bool):
    """The child's work: plan, hold the result to `check`, and drop what the parent does not need."""
    result = held_to_check(planner.plan(scene, time_limit=time_limit, seed=seed), scene, step)
    return result if keep_artefacts else replace(result, artefacts={}, stats={})


def plan_bounded(planner, scene, time_limit: float | None, seed, step: float, keep_artefacts: bool = False):
    """`planner.plan(scene)` held to `check` (`held_to_check`), in a forked child killed (1 + OUTSIDE_RTOL) x the
    time limit + OUTSIDE_GRACE s after it began (the planner's default limit where `time_limit` is None; never,
    where that is None too); a kill is a timeout, a crash a failure, each with its reason."""
    from starplanner.bounded import TIMED_OUT, ChildDied, can_bound, run_forked
    from starplanner.planner import PlanResult, Status

    limit = planner.default_time_limit if time_limit is None else time_limit
    if not can_bound():
        return _plan_here(planner, scene, time_limit, seed, step, keep_artefacts)
    t0 = time.perf_counter()
    deadline = None if limit is None else t0 + (1 + OUTSIDE_RTOL) * limit + OUTSIDE_GRACE
    try:
        got = run_forked(_plan_here, planner, scene, time_limit, seed, step, keep_artefacts, deadline=deadline,
                         memory_cap=None)
    except ChildDied as exc:
        how = f"signal {exc.signal}" if exc.signal else f"exit code {exc.exitcode}"
        return PlanResult(Status.FAILED, reason=f"the planner crashed ({how})",
                          planning_time=time.perf_counter() - t0, planner=planner.name)
    if got is TIMED_OUT:
        took = time.perf_counter() - t0
        return PlanResult(Status.TIMEOUT, reason=f"killed from outside after {took:.3g} s: the planner (or the check "
                          f"of its path file) had not returned at its time limit of {limit:g} s x "
                          f"{1 + OUTSIDE_RTOL:g} + {OUTSIDE_GRACE:g} s", planning_time=took, planner=planner.name)
    return got


def cmd_plan(args) -> int:
    from starplanner.params import build_planner
    from starplanner.pathfile import path_file_text, result_to_dict

    scene = load_scene(args.scene)
    planner = build_planner(args.planner, args.param or [])
    step = _step_for_scene(args, scene)
    result = plan_bounded(planner, scene, args.time_limit, args.seed, step, keep_artefacts=bool(args.plot))
    target = f" -> {args.out}" if args.out else ""
    ended = f" (budget ended by {result.budget_ended_by})" if result.budget_ended_by else ""
    if result.solved:
        print(f"{result.planner}: solved in {result.planning_time * 1e3:.1f} ms, length "
              f"{result.path.length:.3f} m, {result.path.cusps} cusps{ended}{target}", flush=True)
    else:
        print(f"{result.planner}: {result.status}: {result.reason}{ended}{target}", flush=True)
    if args.out:  # the planning happened: the path file is written whatever comes after it
        text = path_file_text(result_to_dict(result, scene, _path_file_step(result, step)))
        write_file("path file", args.out, lambda tmp: tmp.write_text(text))
    if args.plot:
        from starplanner.plot import plot_scene, star_offsets

        write_file("figure", args.plot, lambda tmp: plot_scene(
            scene, result.path if result.solved else None, tmp, title=plot_title(scene, result),
            rejected=result.rejected_path, offsets=star_offsets(result, scene)))
        print(f"plot -> {args.plot}")
    if args.animate:
        if result.solved:
            from starplanner.animate import animate_path

            frames = []
            write_file("animation", args.animate, lambda tmp: frames.append(
                animate_path(scene, result.path, tmp, title=plot_title(scene, result))))
            print(_animation_done(result.path, frames[0], args.animate))
        else:
            print("no animation: the planner found no path")
    return 0 if result.solved else 1


def cmd_show(args) -> int:
    from starplanner.plot import plot_scene

    scene = load_scene(args.scene)
    path = load_path_file(args.path) if args.path else None
    write_file("figure", args.out, lambda tmp: plot_scene(scene, path, tmp,
                                                          title=_path_file_title(scene, path, args.path)))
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
    frames = []
    write_file("animation", args.out, lambda tmp: frames.append(animate_path(
        scene, path, tmp, frames=args.frames, fps=args.fps, title=_path_file_title(scene, path, args.path))))
    print(_animation_done(path, frames[0], args.out))
    return 0


def _pose_text(p) -> str:
    return f"({p.x:g}, {p.y:g}, {math.degrees(p.theta):g} deg)"


def _import_svg(args, name: str, note: str) -> tuple[dict, str]:
    """The child's work for `import-svg`: the scene's file form and what its note adds to `note`."""
    from starplanner.svgimport import scene_from_svg, vehicle_from_svg

    vehicle = vehicle_from_svg(args.vehicle_svg, args.turning_radius) if args.vehicle_svg else args.vehicle
    if args.rear_overhang is not None:
        vehicle = replace(vehicle, rear_overhang=args.rear_overhang)  # checked: in [0, length]
    scene = scene_from_svg(args.svg, vehicle, start=args.start, goal=args.goal, benchmr=args.benchmr,
                           convex_hull=args.convex_hull, margin=args.margin, name=name, note=note)
    return scene.to_dict(), scene.note[len(note):].strip()


def cmd_import_svg(args) -> int:
    from starplanner.bounded import OutOfMemory, can_bound, run_forked
    from starplanner.scene import save_scene, scene_from_dict

    name = args.name or FilePath(args.out).stem  # the scene is named after its file
    note = f"Imported from {args.svg}."
    try:
        d, said = run_forked(_import_svg, args, name, note) if can_bound() else _import_svg(args, name, note)
    except OutOfMemory:
        from starplanner.bounded import CHILD_MEMORY_CAP

        raise UsageError(f"{args.svg}: reading the drawing needs more than {CHILD_MEMORY_CAP / (1 << 30):g} GiB of "
                         "memory (the cap of an import): refused; simplify the drawing") from None
    scene = scene_from_dict(d, args.out)
    if said:  # what the import left out or chose (also in the scene's note)
        print(f"note: {said}")
    write_file("scene file", args.out, lambda tmp: save_scene(scene, tmp))
    print(f"{len(scene.obstacles)} obstacles, bounds {list(scene.bounds)}, start {_pose_text(scene.start)}, goal "
          f"{_pose_text(scene.goal)} -> {args.out}")
    return 0
