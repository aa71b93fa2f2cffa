"""The commands of the command line: `planners`, `plan`, `check`, `show`, `animate`, `import-svg`."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path as FilePath

from starplanner.files import read_mapping
from starplanner.scene import load_scene

#: Written into every path file: what the numbers in it mean.
UNITS = {"length": "m", "angle": "rad", "time": "s", "curvature": "1/m"}
POSE_FIELDS = ["x", "y", "theta", "direction"]


class UsageError(Exception):
    pass


def _make_parent(path: str) -> None:
    FilePath(path).parent.mkdir(parents=True, exist_ok=True)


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


