"""Bench-MR's polygon worlds (Heiden et al. 2021, MIT licence; the SVGs are in bench-mr/svg/) as scenes.

Maps are converted with Bench-MR's convention (y flipped, bounds = the obstacles' bounding box), polygons kept
as drawn. Robots: `car.svg`'s bounding box for the parking maps, `warehouse_robot.svg`'s for the warehouse,
turning radius 4.0 (Bench-MR's default).

Queries. Bench-MR's own notebook queries are checked first and kept where start and goal are free on the
current maps (none is: the maps were rescaled after the notebook was written). The queries used are then
chosen by a fixed procedure, so they can be regenerated and audited:
- free poses are found on a 0.25 m grid (1 m for the warehouse) for headings 0 and 90 deg;
- *lane* poses: along the row of heading-0 free poses with the longest run, its two ends, heading along
  the lane (into the map);
- *bay* poses: each column of heading-90 free poses at least half a vehicle long is a bay (neighbouring
  columns merged, the middle one kept); its free pose farthest from the lane, heading into the bay (nose in)
  or out of it (nose out);
- queries: lane end into each bay nose in and nose out (reversing in), out of each bay (parked either way)
  to the other lane end, bay to bay, and lane end to lane end both ways; the first six valid ones are kept.
"""

from __future__ import annotations

import json
import math
from functools import lru_cache
from pathlib import Path

import numpy as np
import shapely

from starplanner.collision import CollisionChecker
from starplanner.scene import Pose, Scene, SceneError, World, load_scene, save_scene
from starplanner.svgimport import obstacles_from_svg, vehicle_from_svg

HERE = Path(__file__).resolve().parent / "bench-mr"
SVG = HERE / "svg"
MAPS = {"parking1": "car.svg", "parking2": "car.svg", "parking3": "car.svg", "warehouse": "warehouse_robot.svg"}
TURNING_RADIUS = 4.0


def _probe(bounds, obstacles, vehicle) -> CollisionChecker:
    return World(tuple(bounds), tuple(obstacles), vehicle).checker


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Maximal runs of True in a 1-D mask, as (first, last) index pairs."""
    out, start = [], None
    for i, v in enumerate(np.append(mask, False)):
        if v and start is None:
            start = i
        elif not v and start is not None:
            out.append((start, i - 1))
            start = None
    return out


def derive_queries(name: str) -> tuple[list[tuple[Pose, Pose, str]], list[str]]:
    """Queries for one map by the module's procedure, and notes on Bench-MR's own queries."""
    vehicle = vehicle_from_svg(SVG / MAPS[name], TURNING_RADIUS)
    obstacles = obstacles_from_svg(SVG / f"{name}.svg", benchmr=True)
    bounds = shapely.union_all(obstacles).bounds
    checker = _probe(bounds, obstacles, vehicle)
    notes = []
    own = json.loads((SVG / "queries.json").read_text())["queries"].get(name, [])
    kept = []
    for i, (a, b) in enumerate(own):
        pa, pb = Pose(a["x"], a["y"], a["theta"]), Pose(b["x"], b["y"], b["theta"])
        bad = [lbl for lbl, p in (("start", pa), ("goal", pb)) if not checker.pose_valid(p)]
        if bad:
            notes.append(f"Bench-MR query {i}: {' and '.join(bad)} not free on the current map, dropped")
        else:
            kept.append((pa, pb, f"Bench-MR's notebook query {i}"))
    step = 1.0 if name == "warehouse" else 0.25
    xs = np.arange(bounds[0], bounds[2], step)
    ys = np.arange(bounds[1], bounds[3], step)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    pts = np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    horiz = checker.poses_valid(pts).reshape(gx.shape)
    pts[:, 2] = math.pi / 2
    vert = checker.poses_valid(pts).reshape(gx.shape)
    # the lane: the row (fixed y) with the longest run of heading-0 free poses
    best = max(((j, r) for j in range(len(ys)) for r in _runs(horiz[:, j])), key=lambda t: t[1][1] - t[1][0])
    j, (i0, i1) = best
    left, right = Pose(float(xs[i0]), float(ys[j]), 0.0), Pose(float(xs[i1]), float(ys[j]), math.pi)
    lane_y = ys[j]
    # bays: columns of heading-90 free poses at least half a vehicle long; the pose farthest from the lane
    bays = []
    for i in range(len(xs)):
        for a, b in _runs(vert[i, :]):
            if (b - a) * step < 0.5 * vehicle.length:
                continue
            far = a if abs(ys[a] - lane_y) > abs(ys[b] - lane_y) else b
            if abs(ys[far] - lane_y) > 0.25 * vehicle.length:
                bays.append((float(xs[i]), float(ys[far]), 1 if ys[far] > lane_y else -1))
    # one bay per group of neighbouring columns: the middle one
    groups: list[list] = []
    for bay in sorted(bays):
        if groups and bay[0] - groups[-1][-1][0] <= 1.5 * step and bay[2] == groups[-1][-1][2]:
            groups[-1].append(bay)
        else:
            groups.append([bay])
    bay_poses = []
    for g in groups:
        x, y, side = g[len(g) // 2]
        bay_poses.append((Pose(x, y, side * math.pi / 2), Pose(x, y, -side * math.pi / 2)))  # nose in / nose out
    queries = list(kept)
    for k, (nose_in, nose_out) in enumerate(bay_poses):
        queries.append((left, nose_in, f"lane start (left end) into bay {k}, nose in"))
        queries.append((left, nose_out, f"lane start (left end) into bay {k}, nose out (reversing in)"))
        queries.append((nose_out, right, f"out of bay {k} (parked nose out) to the lane's right end"))
        queries.append((nose_in, right, f"out of bay {k} (parked nose in, reversing out) to the lane's right end"))
    for k in range(len(bay_poses) - 1):
        queries.append((bay_poses[k][1], bay_poses[k + 1][0], f"bay {k} to bay {k + 1}"))
    queries.append((left, Pose(right.x, right.y, 0.0), "lane end to lane end"))
    queries.append((right, Pose(left.x, left.y, math.pi), "lane end back to lane end"))
    valid = [(a, b, why) for a, b, why in queries if checker.pose_valid(a) and checker.pose_valid(b)]
    notes.append(f"lane at y = {lane_y:.2f} from x = {left.x:.2f} to {right.x:.2f}; {len(bay_poses)} free bays")
    return valid, notes


def build_scene_files(out: Path = HERE, per_map: int = 6) -> list[Path]:
    """Regenerate the committed scene files (run by hand; the suite reads the files)."""
    files = []
    for name, robot in MAPS.items():
        queries, notes = derive_queries(name)
        if len(queries) < 5:
            raise SceneError(f"{name}: only {len(queries)} valid queries")
        vehicle = vehicle_from_svg(SVG / robot, TURNING_RADIUS)
        obstacles = obstacles_from_svg(SVG / f"{name}.svg", benchmr=True)
        bounds = shapely.union_all(obstacles).bounds
        for k, (a, b, why) in enumerate(queries[:per_map]):
            note = (f"Bench-MR polygon world {name} (MIT licence, see svg/LICENSE), converted with Bench-MR's "
                    f"convention (y flipped, bounds = obstacles' bounding box); robot {robot}'s bounding box, R = "
                    f"{TURNING_RADIUS}. Query: {why}. " + " ".join(notes))
            s = Scene.build(f"{name}-q{k}", bounds, tuple(obstacles), vehicle, a, b, note=note)
            f = out / f"{name}-q{k}.json"
            save_scene(s, f)
            files.append(f)
    return files


@lru_cache(maxsize=1)
def _files() -> tuple[Path, ...]:
    return tuple(sorted(HERE.glob("*-q*.json")))


def bench_mr_scenes() -> list[Scene]:
    """Every query scene, round-robin over the maps (q0 of each map first), so a prefix covers all maps."""
    def order(f: Path):
        stem, q = f.stem.rsplit("-q", 1)
        return int(q), stem

    return [load_scene(f) for f in sorted(_files(), key=order)]


if __name__ == "__main__":
    for f in build_scene_files():
        print(f)
