"""How starplanner/suites/fig9.json was built: a documented search, rerun by `python -m experiments.fig9_scene`.

The paper prints fig. 9's start (2, 2, -90 deg), goal (4, 4, 0 deg), R = 1 m, and for fig. 10 theta_path =
109.544 deg and d_min = 0.82 m with d_min "the smallest distance between the tracking point of the mobile and
either the nearest obstacle or the physical limits of the work space" (section 3.3.2), but no obstacle.

The reconstruction: one rectangular obstacle W x H (right angles, so its mitred offset corners stand only
z * sqrt(2) from the rectangle's corners and the offset polygon is a slightly larger rectangle, no spikes),
rotated by ROT degrees and centred at (cx, CY); the workspace's lower side 0.82 m below the start, so that the
paper's d_min (`orientation.d_min_paper`, to the real wall) is the printed 0.82 m; the vehicle 0.6 x 0.4 m.
`choose` walks the grid GRID of (W, H, ROT, CY) in order; for each, cx is bracketed on a 0.25 m grid and found
by bisection so that PA, through star-paper's offset polygon, leaves the start at theta_path = 109.544 deg; the
first combination that meets `acceptable` (offset polygon inside the workspace, star-paper solves with the Star
method at the start, on that PA, and an R-geodesic at the goal, as in fig. 9, and eq. 8 gives n = 2 under the
paper's d_min) is kept. Nothing else was adjusted. Two earlier grids had no acceptable combination: (W in 2.6,
3.0; ROT in -30 ... -45; CY in 3.0 ... 3.4), where the rectangle left no room for the goal's R-geodesic or its
offset crossed the lower wall, and (W in 3.0, 3.6; ROT in -15 ... -25; CY in 2.6 ... 3.0), where the offset
crossed the lower wall; this one adds shorter rectangles.
"""

from __future__ import annotations

import json
import math
from pathlib import Path as FilePath

import shapely

from starplanner import get_planner
from starplanner.scene import Pose, Scene, Vehicle

GRID = [(w, 0.8, rot, cy) for w in (2.2, 2.6, 3.0, 3.6) for rot in (-20.0, -25.0, -30.0) for cy in (2.8, 3.0)]
CHOSEN = (2.2, 0.8, -25.0, 3.0)  # what `choose` keeps, its first acceptable combination (a slow test checks it)
W, H, ROT, CY = CHOSEN
TARGET_DEG = 109.544
D_MIN_PAPER = 0.82
START, GOAL = Pose(2.0, 2.0, -math.pi / 2), Pose(4.0, 4.0, 0.0)
BOUNDS = (0.0, round(START.y - D_MIN_PAPER, 9), 7.0, 7.0)
PATH = FilePath(__file__).resolve().parents[1] / "starplanner" / "suites" / "fig9.json"
NOTE = ("Reconstruction of the paper's fig. 9 (the paper prints no coordinates), rebuilt so that fig. 10 follows "
        "under the paper's own d_min. Start (2, 2, -90 deg), goal (4, 4, 0 deg), R = 1 m as printed. The lower "
        "workspace side is 0.82 m below the start, so d_min as the paper defines it (to the nearest obstacle or the "
        "physical workspace limit, orientation.d_min_paper) is the printed 0.82 m, and eq. 8 gives n = 2. The "
        "obstacle is a 2.2 x 0.8 m rectangle rotated by -25 deg about its centre (cx, 3.0): right angles, so its "
        "offset polygon (eq. 5, every mitre vertex kept) is a slightly larger rectangle inside the workspace; "
        "cx = 3.596778 was found by bisection so that PA leaves the start at theta_path = 109.544 deg (to 1e-5 deg "
        "after rounding the stored corners to 1e-6 m), and the size, rotation and centre height are the first of a "
        "small documented grid that met every condition (experiments/fig9_scene.py reruns the search). The "
        "vehicle (0.6 x 0.4 m, d = 0.3606 m) is ours. Both R-geodesics from the start leave the "
        "workspace, so the Star method is needed, as in fig. 10. The planner's own d_min (to the offset polygon and "
        "the workspace shrunk by d) is smaller, 0.82 - d; the fig. 10 table shows both.")


def obstacle(cx: float) -> shapely.Polygon:
    p = shapely.box(-W / 2, -H / 2, W / 2, H / 2)
    p = shapely.affinity.rotate(p, ROT, origin=(0, 0))
    return shapely.affinity.translate(p, cx, CY)


def scene(cx: float) -> Scene:
    return Scene.build("fig9", BOUNDS, (obstacle(cx),), Vehicle(0.6, 0.4, 1.0), START, GOAL, note=NOTE)


def theta_path_deg(s: Scene) -> float:
    """The heading of PA's first segment: the shortest path from start to goal through the visibility graph of
    the paper's offset polygons (eq. 5, every mitre vertex kept), in appendix I's numbering (stages only, so the
    scene does not depend on how a planner chooses among equal paths or falls back)."""
    from starplanner.star.offset import offset_environment
    from starplanner.star.shortest import dijkstra
    from starplanner.star.visibility import paper_graph

    g, _ = paper_graph(offset_environment(s, None), (s.start.x, s.start.y), (s.goal.x, s.goal.y))
    pa = dijkstra(g.adjacency(), g.start, g.goal)
    if not pa.found:
        raise ValueError("no PA")
    a, b = g.nodes[pa.nodes[0]], g.nodes[pa.nodes[1]]
    return math.degrees(math.atan2(b[1] - a[1], b[0] - a[0]))


def search(lo: float = 3.5, hi: float = 3.75, tol_deg: float = 1e-7, decimals: int = 6) -> float:
    """cx with theta_path = TARGET_DEG: theta_path falls as the rectangle moves right (bisection); an error
    where it jumps across the target instead (PA's first corner changes)."""
    f_lo, f_hi = theta_path_deg(scene(lo)) - TARGET_DEG, theta_path_deg(scene(hi)) - TARGET_DEG
    if not f_lo > 0 > f_hi:
        raise RuntimeError(f"no bracket: theta_path - target = {f_lo:.3f} at {lo}, {f_hi:.3f} at {hi}")
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        f = theta_path_deg(scene(mid)) - TARGET_DEG
        if abs(f) < tol_deg:
            return round(mid, decimals)
        lo, hi = (mid, hi) if f > 0 else (lo, mid)
    raise RuntimeError(f"theta_path jumps across {TARGET_DEG} deg near cx = {mid} (PA changes its first corner)")


def acceptable(s: Scene) -> bool:
    """The conditions the reconstruction must meet besides theta_path."""
    from starplanner.star.offset import offset_environment
    from starplanner.star.orientation import d_min_paper, star_parameters

    env = offset_environment(s, None)
    if not shapely.box(*s.bounds).contains(env.polygons[0].polygon):
        return False
    r = get_planner("star-paper").plan(s)
    art = r.artefacts["star"] if r.solved else None
    if art is None or art.start.kind != "star" or not art.goal.kind.startswith("geodesic"):
        return False
    if abs(math.degrees(art.start.star.theta_path) - TARGET_DEG) > 1e-4:  # the planner kept that PA
        return False
    return star_parameters(START.theta, math.radians(TARGET_DEG), d_min_paper((START.x, START.y), s), 1.0).n == 2


def choose() -> tuple[tuple[float, float, float, float], float]:
    """The first (W, H, ROT, CY) of GRID whose bisected cx gives an acceptable scene, and that cx."""
    global W, H, ROT, CY
    for combo in GRID:
        W, H, ROT, CY = combo
        xs = [2.5 + 0.25 * k for k in range(9)]
        th = []
        for cx in xs:
            try:
                th.append(theta_path_deg(scene(cx)))
            except Exception:  # the goal or start inside the rectangle, or no PA
                th.append(math.nan)
        brackets = [(a, b) for a, b, ta, tb in zip(xs, xs[1:], th, th[1:], strict=False)
                    if 160 > ta > TARGET_DEG > tb]
        for a, b in brackets:
            try:
                cx = search(a, b)
            except RuntimeError:  # a jump, not a crossing
                continue
            if acceptable(scene(cx)):
                return combo, cx
    W, H, ROT, CY = CHOSEN
    raise RuntimeError("no combination of GRID is acceptable")


def write(s: Scene, path: FilePath = PATH) -> None:
    xy = [[round(x, 6), round(y, 6)] for x, y in list(s.obstacles[0].exterior.coords)[:-1]]
    text = (f'{{\n  "name": "fig9",\n  "bounds": {json.dumps(list(s.bounds))},\n  "obstacles": [\n'
            f'    {json.dumps(xy)}\n  ],\n  "vehicle": {{"length": 0.6, "width": 0.4, "turning_radius": 1.0}},\n'
            f'  "start": [2.0, 2.0, -90.0],\n  "goal": [4.0, 4.0, 0.0],\n  "note": {json.dumps(NOTE)}\n}}\n')
    path.write_text(text)


if __name__ == "__main__":
    combo, cx = choose()
    W, H, ROT, CY = combo
    s = scene(cx)
    write(s)
    print(f"(W, H, ROT, CY) = {combo}, cx = {cx}: theta_path = {theta_path_deg(s):.6f} deg; wrote {PATH}")
