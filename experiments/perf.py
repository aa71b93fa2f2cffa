"""Performance studies (`python -m experiments.run perf [--quick]`): each number is measured in one run against
a peer on the same inputs, with the machine and library versions recorded.

1. Shortest-path stage (obstacle polygons -> PA): ours (lazy A* on the reduced visibility graph, what the
   planner uses; and the full reduced graph + Dijkstra) against extremitypathfinder (optional:
   `pip install --no-deps extremitypathfinder numba llvmlite scipy`; its numpy<2 pin conflicts with pandas 3,
   and it runs under numpy 2 with numba, as it is meant to be run; its JIT is warmed up before timing) and a
   brute-force all-pairs visibility check, on seeded random maps; build and query time, peak memory, lengths.
2. The star planner end to end on the comparison suites: median and p95 planning time, split by stage.
   Per scene as well as per suite (a suite's median pools scenes of very different sizes).
3. Time to equal quality: how long RRT*, Informed RRT*, BIT* and Hybrid A* need to reach a path as short as
   the star planner's.
4. Collision checking throughput (medians of repeats): poses per second, vectorised and one at a time.
5. OMPL's motion checks, per-state (OMPL's discrete checks of a grown footprint) against batched (one sweep per
   motion, starplanner.motion) in one run: share of planning time in collision checking (timers inside the
   planner's own callbacks, nothing monkeypatched), motions checked per second, RRT* iterations per second,
   and the length RRT* and BIT* reach at 0.1 / 0.3 / 1 / 3 s; and a per-state RRT* given 20 s as the target
   a batched one given 3 s should reach.
6. The peer's intended use: prepare a map once, then k = 20 random start/goal queries on it (ours reuses its
   corners and segment tester the same way).

The peer is required: without extremitypathfinder (and networkx, which it imports) the study stops with a
message rather than report a NaN speed-up.
"""

from __future__ import annotations

import json
import math
import platform
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pandas as pd
import shapely

from experiments.reporting import markdown_table, save_figure
from starplanner.planner import SOLVED


def random_polygon_map(n_vertices: int, seed: int = 0, verts_per_polygon: int = 8):
    """Disjoint random convex polygons with about `n_vertices` vertices in all, in a square scaled so that
    density stays constant; start and goal at opposite corners. Returns (bounds, polygons, start, goal)."""
    rng = np.random.default_rng(seed)
    n_poly = max(1, n_vertices // verts_per_polygon)
    side = 10.0 * math.sqrt(n_poly)
    polys: list[shapely.Polygon] = []
    tree_geoms: list[shapely.Polygon] = []
    tries = 0
    while len(polys) < n_poly and tries < 50 * n_poly:
        tries += 1
        c = rng.uniform(0.05 * side, 0.95 * side, 2)
        r = rng.uniform(1.0, 3.0)
        ang = np.sort(rng.uniform(0, 2 * math.pi, verts_per_polygon))
        pts = np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang)])
        p = shapely.convex_hull(shapely.multipoints(pts))
        if not isinstance(p, shapely.Polygon) or len(p.exterior.coords) - 1 < 3:
            continue
        if tree_geoms and shapely.STRtree(tree_geoms).query(p.buffer(0.3), predicate="intersects").size:
            continue
        polys.append(shapely.geometry.polygon.orient(p, 1.0))
        tree_geoms.append(p)
    bounds = (0.0, 0.0, side, side)
    return bounds, polys, (0.01 * side, 0.01 * side), (0.99 * side, 0.99 * side)


def ours(bounds, polys, start, goal):
    """What the star planner does: the free region's bendable corners, then lazy A* (no graph is built)."""
    from starplanner.star.shortest import lazy_visibility_astar
    from starplanner.star.visibility import Corners, SegmentTester, free_corners

    t0 = time.perf_counter()
    box = shapely.box(*bounds)
    union = shapely.union_all(polys)
    free = box.difference(union)
    c = free_corners(free)
    k = c.bendable
    corners = Corners(c.xy[k], c.prev[k], c.next[k], k[k])
    tester = SegmentTester(free, box)
    t1 = time.perf_counter()
    sp, _, stats = lazy_visibility_astar(free, corners, start, goal, tester=tester)
    t2 = time.perf_counter()
    return {"build_s": t1 - t0, "query_s": t2 - t1, "length": sp.length, "edges": stats["visibility_checks"]}


def ours_full_graph(bounds, polys, start, goal):
    """The reduced visibility graph built in full (what Yen's alternatives need), then Dijkstra."""
    from starplanner.star.shortest import dijkstra
    from starplanner.star.visibility import connect, corner_graph

    t0 = time.perf_counter()
    free = shapely.box(*bounds).difference(shapely.union_all(polys))
    cg = corner_graph(free, reduced=True)
    t1 = time.perf_counter()
    g = connect(cg, start, goal)
    sp = dijkstra(g.adjacency(), g.start, g.goal)
    t2 = time.perf_counter()
    return {"build_s": t1 - t0, "query_s": t2 - t1, "length": sp.length, "edges": len(g.edges)}


def brute_force(bounds, polys, start, goal):
    from starplanner.star.shortest import dijkstra
    from starplanner.star.visibility import connect, corner_graph

    t0 = time.perf_counter()
    free = shapely.box(*bounds).difference(shapely.union_all(polys))
    g = connect(corner_graph(free, reduced=False), start, goal)
    sp = dijkstra(g.adjacency(), g.start, g.goal)
    return {"build_s": time.perf_counter() - t0, "query_s": 0.0, "length": sp.length, "edges": len(g.edges)}


PEER_INSTALL = "pip install --no-deps extremitypathfinder networkx numba llvmlite scipy (what `make perf` runs)"


def require_peer() -> None:
    """Stop the study with a one-line message (exit status 2) when the peer cannot be imported."""
    try:
        import extremitypathfinder  # noqa: F401
        import networkx  # noqa: F401
    except ImportError as exc:
        print(f"perf: the study's peer extremitypathfinder cannot be imported ({exc}); {PEER_INSTALL}",
              file=sys.stderr)
        raise SystemExit(2) from None


def _peer_env(bounds, polys):
    from extremitypathfinder import PolygonEnvironment

    x0, y0, x1, y1 = bounds
    env = PolygonEnvironment()
    holes = [list(np.asarray(p.exterior.coords)[:-1][::-1]) for p in polys]  # holes clockwise
    env.store([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], holes, validate=False)
    env.prepare()
    return env


def _ours_prepared(bounds, polys):
    from starplanner.star.visibility import Corners, SegmentTester, free_corners

    box = shapely.box(*bounds)
    free = box.difference(shapely.union_all(polys))
    c = free_corners(free)
    k = c.bendable
    return free, Corners(c.xy[k], c.prev[k], c.next[k], k[k]), SegmentTester(free, box)


def random_free_points(bounds, polys, k: int, seed: int) -> list[tuple[float, float]]:
    """k seeded points in the bounds outside every polygon (query ends for the many-queries comparison)."""
    rng = np.random.default_rng(seed)
    union = shapely.union_all(polys)
    shapely.prepare(union)
    x0, y0, x1, y1 = bounds
    out: list[tuple[float, float]] = []
    while len(out) < k:
        p = rng.uniform([x0 + 0.01 * (x1 - x0), y0 + 0.01 * (y1 - y0)], [x1 - 0.01 * (x1 - x0), y1 - 0.01 * (y1 - y0)])
        if not union.intersects(shapely.Point(p).buffer(0.05)):
            out.append((float(p[0]), float(p[1])))
    return out


def many_queries(sizes, k: int = 20, seed: int = 0) -> pd.DataFrame:
    """The peer's intended use: prepare once, then k random start/goal queries on the same map; ours reuses
    its corners and segment tester across the queries in the same way. Times per method: prepare, the k
    queries, and the total; path lengths compared query by query."""
    from starplanner.star.shortest import lazy_visibility_astar

    rows = []
    for n in sizes:
        m = random_polygon_map(n, seed)
        bounds, polys = m[0], m[1]
        nv = sum(len(p.exterior.coords) - 1 for p in polys)
        pts = random_free_points(bounds, polys, 2 * k, seed + 1)
        queries = list(zip(pts[:k], pts[k:], strict=True))
        t0 = time.perf_counter()
        free, corners, tester = _ours_prepared(bounds, polys)
        t1 = time.perf_counter()
        ours_len = [lazy_visibility_astar(free, corners, a, b, tester=tester)[0].length for a, b in queries]
        t2 = time.perf_counter()
        env = _peer_env(bounds, polys)
        t3 = time.perf_counter()
        peer_len = [env.find_shortest_path(a, b)[1] for a, b in queries]
        t4 = time.perf_counter()
        diff = max(abs(a - (b if b is not None else math.inf)) / a for a, b in zip(ours_len, peer_len, strict=True))
        for method, prep, q in (("ours (lazy A*)", t1 - t0, t2 - t1), ("extremitypathfinder", t3 - t2, t4 - t3)):
            rows.append({"vertices": nv, "queries": k, "method": method, "prepare_s": prep, "queries_s": q,
                         "per_query_ms": 1e3 * q / k, "total_s": prep + q, "max_length_rel_diff": diff})
    return pd.DataFrame(rows)


def peer(bounds, polys, start, goal):
    from extremitypathfinder import PolygonEnvironment

    x0, y0, x1, y1 = bounds
    t0 = time.perf_counter()
    env = PolygonEnvironment()
    holes = [list(np.asarray(p.exterior.coords)[:-1][::-1]) for p in polys]  # holes clockwise
    env.store([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], holes, validate=False)
    env.prepare()
    t1 = time.perf_counter()
    _, length = env.find_shortest_path(start, goal)
    t2 = time.perf_counter()
    return {"build_s": t1 - t0, "query_s": t2 - t1, "length": float(length) if length is not None else math.inf}


def _measure(fn, *args) -> dict:
    """Time one call as it is, then peak Python-side memory in a second call under tracemalloc (which slows
    Python code, so it must not be in the timing). Numba's own allocations are not seen by tracemalloc."""
    out = fn(*args)
    tracemalloc.start()
    fn(*args)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    out["peak_mb"] = peak / 2**20
    return out


def shortest_path_stage(sizes, seeds=(0,), brute_max: int = 800, full_max: int = 2000, peer_max: int = 1000
                        ) -> pd.DataFrame:
    """Every method on the same maps. The slower methods are run only up to the sizes they finish in minutes
    (`*_max` vertices); the tables say where a method was not run."""
    require_peer()
    have_peer = True
    peer(*random_polygon_map(40, 99))  # compile its numba functions before anything is timed
    rows = []
    for n in sizes:
        for seed in seeds:
            m = random_polygon_map(n, seed)
            nv = sum(len(p.exterior.coords) - 1 for p in m[1])
            entries = [("ours (lazy A*)", ours)]
            if nv <= full_max:
                entries.append(("ours (full graph)", ours_full_graph))
            if have_peer and nv <= peer_max:
                entries.append(("extremitypathfinder", peer))
            if nv <= brute_max:
                entries.append(("brute force", brute_force))
            res = {name: _measure(fn, *m) for name, fn in entries}
            ref = res["ours (lazy A*)"]["length"]
            for name, r in res.items():
                rows.append({"vertices": nv, "seed": seed, "method": name, **r,
                             "total_s": r["build_s"] + r["query_s"],
                             "length_rel_diff": abs(r["length"] - ref) / ref})
    return pd.DataFrame(rows)


def star_stages(suite_names=("paper", "random-medium", "random-dense", "nonconvex", "warehouse"), n=3, repeat=5):
    from experiments.scenes.suites import suite
    from starplanner import get_planner

    rows = []
    for name in suite_names:
        for s in suite(name, n):
            nv = sum(len(o.exterior.coords) - 1 for o in s.obstacles)
            for _ in range(repeat):
                r = get_planner("star").plan(s)
                t = r.artefacts["star"].timings
                rows.append({"suite": name, "scene": s.name, "vertices": nv, "status": r.status,
                             "total_ms": 1e3 * r.planning_time,
                             **{f"{k}_ms": 1e3 * v for k, v in t.items()}})
    return pd.DataFrame(rows)


def random_scene_timings(n_vertices=(23, 60, 120, 240), n=8):
    """Star planner time against the number of obstacle vertices (for the fitted exponent)."""
    from experiments.scenes.generators import random_scene
    from starplanner import get_planner

    rows = []
    for target in n_vertices:
        k = 0
        seed = 0
        while k < n and seed < 500:
            s = random_scene(10_000 + seed, n_obstacles=max(2, target // 6), nonconvex=0.0, vertices=8,
                             size=30.0 * math.sqrt(max(1, target / 40)))
            seed += 1
            nv = sum(len(o.exterior.coords) - 1 for o in s.obstacles)
            r = min((get_planner("star").plan(s) for _ in range(3)), key=lambda r: r.planning_time)
            rows.append({"target": target, "vertices": nv, "status": r.status, "ms": 1e3 * r.planning_time})
            k += 1
    return pd.DataFrame(rows)


def checker_throughput(n=20000, repeat=5):
    from starplanner.collision import CollisionChecker
    from starplanner.scene import Pose

    s = _scene_pool()["dense-0"]  # the scene this was always measured on (its direct path is free: `direct`)
    c = CollisionChecker(s)
    rng = np.random.default_rng(0)
    poses = np.column_stack([rng.uniform(0, 30, n), rng.uniform(0, 30, n), rng.uniform(-3, 3, n)])
    c.poses_valid(poses[:100])
    vec, single = [], []
    m = 2000
    for _ in range(repeat):
        t0 = time.perf_counter()
        c.poses_valid(poses)
        vec.append(n / (time.perf_counter() - t0))
        t0 = time.perf_counter()
        for x, y, th in poses[:m]:
            c.pose_valid(Pose(x, y, th))
        single.append(m / (time.perf_counter() - t0))
    return {"vectorised_poses_per_s": float(np.median(vec)), "single_poses_per_s": float(np.median(single)),
            "obstacles": len(s.obstacles), "repeats": repeat}


MODES = ("per-state", "batched")


def _fresh(scene):
    """The scene with a world of its own: each OMPL run builds (and pays for) its collision checker's occupancy
    grid, as every run of the study does in its own process, instead of inheriting one an earlier run built."""
    from starplanner.world import World

    return scene.replace(world=World(scene.bounds, scene.obstacles, scene.vehicle))


def ompl_checker_share(budget=1.0, repeat=3, scene_name="medium-0"):
    """Per-state against batched motion checks in one run: the share of the planners' solve time spent in
    collision checking, from timers inside the planner's own callbacks (stats `collision_check_s`), and
    motions checked per second (batched: its motion check's own count and time; per-state: OMPL's motion
    validator's count over the time in the state callback). Medians of `repeat` seeds."""
    from experiments.scenes.suites import suite
    from starplanner import get_planner

    s = next(x for x in suite("random-medium", 3) if x.name == scene_name)
    rows = []
    for name in ("ompl-rrtstar-rs", "ompl-bitstar-rs", "ompl-rrtconnect-rs"):
        for mode in MODES:
            for seed in range(repeat):
                r = get_planner(name, motion_check=mode).plan(_fresh(s), seed=seed, time_limit=budget)
                st = r.stats
                motions = st.get("motions", st.get("ompl_checked_motions", math.nan))
                rows.append({"planner": name, "motion_check": mode, "seed": seed, "status": r.status,
                             "ompl_s": st.get("ompl_time", math.nan), "checker_s": st.get("collision_check_s"),
                             "share": st.get("collision_check_s", math.nan) / st.get("ompl_time", math.nan),
                             "motions": motions, "states": st.get("states_checked"),
                             "motions_per_checker_s": motions / st["collision_check_s"]
                             if st.get("collision_check_s") else math.nan})
    return pd.DataFrame(rows)


def rrtstar_iterations(budget=1.0, repeat=3, scene_name="medium-0"):
    """RRT* iterations per second (termination-condition polls, one per iteration of its main loop) under a
    time budget, per-state against batched; medians of `repeat` seeds."""
    from experiments.scenes.suites import suite
    from starplanner import get_planner

    s = next(x for x in suite("random-medium", 3) if x.name == scene_name)
    rows = []
    for mode in MODES:
        for seed in range(repeat):
            r = get_planner("ompl-rrtstar-rs", motion_check=mode, iterations=10**9, slices=1).plan(
                _fresh(s), seed=seed, time_limit=budget)
            rows.append({"motion_check": mode, "seed": seed, "iterations": r.stats.get("iterations"),
                         "ompl_s": r.stats.get("ompl_time"),
                         "iterations_per_s": r.stats.get("iterations", 0) / r.stats.get("ompl_time", math.nan)})
    return pd.DataFrame(rows)


CHECKPOINTS = (0.1, 0.3, 1.0, 3.0)


def anytime_lengths(scenes=("three-polygons", "medium-0", "dense-0", "warehouse-1"), seeds=(0, 1),
                    checkpoints=CHECKPOINTS, long_budget: float | None = 20.0) -> pd.DataFrame:
    """The length RRT* and BIT* (Reeds-Shepp) have reached at each checkpoint, per-state and batched, in one
    run; with `long_budget`, also a per-state RRT* given that long (the length a batched RRT* at the last
    checkpoint is compared with)."""
    from starplanner import get_planner

    pool = _scene_pool()
    budget = max(checkpoints)
    rows = []
    for sname in scenes:
        s = pool[sname]
        runs = [(n, m, budget) for n in ("ompl-rrtstar-rs", "ompl-bitstar-rs") for m in MODES]
        if long_budget:
            runs.append(("ompl-rrtstar-rs", "per-state", long_budget))
        for name, mode, b in runs:
            for seed in seeds:
                r = get_planner(name, motion_check=mode, slices=max(30, int(b / 0.05))).plan(_fresh(s), seed=seed,
                                                                                               time_limit=b)
                conv = r.artefacts.get("convergence") or []
                row = {"scene": sname, "planner": name, "motion_check": mode, "budget_s": b, "seed": seed}
                for t in checkpoints + ((b,) if b not in checkpoints else ()):
                    row[f"length_at_{t:g}s"] = min((c for tt, c in conv if tt <= t), default=math.nan)
                rows.append(row)
    return pd.DataFrame(rows)


def _suite_counts() -> dict:
    from starplanner.files import read_mapping

    try:
        return dict(read_mapping(Path(__file__).parent / "configs" / "compare.yaml").get("scenes_per_suite", {}))
    except Exception:  # noqa: BLE001 (the counts are a convenience: the suites' defaults then apply)
        return {}


def _scene_pool() -> dict:
    from experiments.scenes.suites import SUITES

    # dense-0 (a free direct path) is in `direct` since the suites keep only scenes that need planning
    names = ("paper", "random-medium", "random-dense", "warehouse", "direct")
    return {s.name: s for name in names for s in SUITES[name](None if name == "direct" else 4)}


def time_to_quality(scenes=("three-polygons", "medium-0", "dense-0", "warehouse-1"), budget=10.0, seeds=(0, 1)):
    """How long each anytime planner needs to reach the star planner's path length (or its best in `budget`)."""
    from starplanner import get_planner

    pool = _scene_pool()
    rows = []
    for sname in scenes:
        s = pool[sname]
        star = get_planner("star").plan(s)
        target = star.path.length if star.solved else math.inf
        rows.append({"scene": sname, "planner": "star", "seed": 0, "time_to_star_length_s": star.planning_time,
                     "best_length": target, "star_length": target})
        h = get_planner("hybrid-astar").plan(s, time_limit=budget)  # deterministic: one run
        rows.append({"scene": sname, "planner": "hybrid-astar", "seed": 0,
                     "time_to_star_length_s": h.planning_time if h.solved and h.path.length <= target else math.nan,
                     "best_length": h.path.length if h.solved else math.nan, "star_length": target})
        for name in ("ompl-rrtstar-rs", "ompl-informedrrtstar-rs", "ompl-bitstar-rs"):
            for seed in seeds:
                r = get_planner(name, slices=100).plan(_fresh(s), seed=seed, time_limit=budget)
                conv = r.artefacts.get("convergence") or []
                hit = next((t for t, c in conv if c <= target + 1e-9), math.nan)
                rows.append({"scene": sname, "planner": name, "seed": seed, "time_to_star_length_s": hit,
                             "best_length": min((c for _, c in conv), default=math.nan), "star_length": target})
    return pd.DataFrame(rows)


def machine() -> dict:
    import matplotlib
    import shapely as sh

    import starplanner

    info = {"python": platform.python_version(), "machine": platform.machine(), "processor": platform.processor(),
            "cpus": __import__("os").cpu_count(), "numpy": np.__version__, "shapely": sh.__version__,
            "pandas": pd.__version__, "matplotlib": matplotlib.__version__, "starplanner": starplanner.__version__}
    import importlib.metadata as md

    for pkg in ("ompl", "extremitypathfinder", "numba"):
        try:
            info[pkg] = md.version(pkg)
        except md.PackageNotFoundError:
            info[pkg] = "not installed"
    return info


def _say(msg: str) -> None:
    print(f"perf: {msg}", file=sys.stderr, flush=True)


def _write(df: pd.DataFrame, out: Path, name: str, md: pd.DataFrame | None = None) -> list[Path]:
    df.to_csv(out / f"{name}.csv", index=False)
    (out / f"{name}.md").write_text(markdown_table((md if md is not None else df).round(4), ".4g"))
    return [out / f"{name}.csv", out / f"{name}.md"]


def run_perf(out: Path, quick: bool = False, sizes: tuple[int, ...] | None = None,
             seeds: tuple[int, ...] | None = None) -> list[Path]:
    """The whole study into `out`; `sizes` and `seeds` of the shortest-path stage can be narrowed (its
    largest maps take most of the time on a busy machine)."""
    require_peer()  # before anything runs: a study without its peer is not this study
    out.mkdir(parents=True, exist_ok=True)
    files = []
    sizes = sizes or ((50, 100, 200, 400) if quick else (50, 100, 200, 400, 1000, 2000, 5000, 10000))
    _say("shortest-path stage, build plus one query")
    sp = shortest_path_stage(sizes, seeds=seeds or ((0,) if quick else (0, 1)))
    sp.to_csv(out / "shortest_path_stage.csv", index=False)
    (out / "shortest_path_stage.md").write_text(markdown_table(sp.round(6), ".4g"))
    files += [out / "shortest_path_stage.csv", out / "shortest_path_stage.md"]
    _say("shortest-path stage, prepare once and query k = 20 times")
    mq = many_queries((100, 400) if quick else (100, 400, 1000), k=5 if quick else 20)
    files += _write(mq, out, "many_queries")
    _say("star planner stages")
    st = star_stages(n=1 if quick else 3, repeat=2 if quick else 5)
    st.to_csv(out / "star_stages.csv", index=False)
    agg = st.groupby("suite").agg(total_median_ms=("total_ms", "median"), total_p95_ms=("total_ms",
                                  lambda x: x.quantile(0.95)),
                                  **{f"{c}_median": (c, "median") for c in st.columns if c.endswith("_ms")
                                     and c != "total_ms"}).reset_index()
    per_scene = st.groupby(["suite", "scene", "vertices"]).agg(
        total_median_ms=("total_ms", "median"), total_min_ms=("total_ms", "min"),
        total_max_ms=("total_ms", "max"), repeats=("total_ms", "size")).reset_index()
    (out / "star_stages.md").write_text("Per suite (pooled over its scenes):\n\n" + markdown_table(agg.round(3), ".4g")
                                        + "\n\nPer scene (median of the repeats):\n\n"
                                        + markdown_table(per_scene.round(3), ".4g"))
    files += [out / "star_stages.csv", out / "star_stages.md"]
    _say("star planner time against map size")
    rt = random_scene_timings(n_vertices=(23, 60) if quick else (23, 60, 120, 240, 480), n=3 if quick else 8)
    ok = rt[rt["status"] == SOLVED]
    slope = float(np.polyfit(np.log(ok["vertices"]), np.log(ok["ms"]), 1)[0]) if len(ok) > 2 else math.nan
    rt.to_csv(out / "star_vs_vertices.csv", index=False)
    files.append(out / "star_vs_vertices.csv")
    _say("checker throughput")
    ct = checker_throughput(5000 if quick else 50000, repeat=3 if quick else 7)
    _say("OMPL: per-state against batched motion checks")
    share = ompl_checker_share(0.3 if quick else 1.0, repeat=1 if quick else 3)
    share.to_csv(out / "ompl_checker_share.csv", index=False)
    share_md = share.groupby(["planner", "motion_check"]).median(numeric_only=True).reset_index()
    (out / "ompl_checker_share.md").write_text(markdown_table(share_md.drop(columns="seed").round(4), ".4g"))
    files += [out / "ompl_checker_share.csv", out / "ompl_checker_share.md"]
    it = rrtstar_iterations(0.3 if quick else 2.0, repeat=1 if quick else 3)
    files += _write(it, out, "rrtstar_iterations")
    _say("OMPL: lengths reached at 0.1 / 0.3 / 1 / 3 s")
    al = anytime_lengths(scenes=("three-polygons",) if quick else ("three-polygons", "medium-0", "dense-0",
                                                                   "warehouse-1"),
                         seeds=(0,) if quick else (0, 1), checkpoints=(0.1, 0.3) if quick else CHECKPOINTS,
                         long_budget=None if quick else 20.0)
    al_md = al.groupby(["planner", "motion_check", "budget_s"]).median(numeric_only=True).reset_index()
    files += _write(al, out, "ompl_anytime_lengths", al_md.drop(columns="seed"))
    _say("time to the star planner's length")
    tq = time_to_quality(scenes=("three-polygons",) if quick else ("three-polygons", "medium-0", "dense-0",
                                                                   "warehouse-1"),
                         budget=1.0 if quick else 10.0, seeds=(0,) if quick else (0, 1))
    tq.to_csv(out / "time_to_quality.csv", index=False)
    (out / "time_to_quality.md").write_text(markdown_table(tq.round(4), ".4g"))
    files += [out / "time_to_quality.csv", out / "time_to_quality.md"]
    summary = _summary(sp, st, slope, ct, share, tq)
    summary.update(_summary_new(mq, per_scene, share, it, al))
    (out / "perf_summary.json").write_text(json.dumps({"machine": machine(), **summary}, indent=1, default=float))
    files.append(out / "perf_summary.json")
    files += _plots(sp, rt, out)
    files += _anytime_plot(al, out)
    return files


def _summary_new(mq, per_scene, share, it, al) -> dict:
    def med(df, col, **where):
        for k, v in where.items():
            df = df[df[k] == v]
        return float(df[col].median()) if len(df) else math.nan

    out: dict = {}
    piv = mq.pivot_table(index="vertices", columns="method", values=["total_s", "per_query_ms"])
    for n in piv.index:
        out[f"many_queries_total_speedup_at_{n}"] = float(piv.loc[n, ("total_s", "extremitypathfinder")]
                                                          / piv.loc[n, ("total_s", "ours (lazy A*)")])
        out[f"many_queries_per_query_speedup_at_{n}"] = float(piv.loc[n, ("per_query_ms", "extremitypathfinder")]
                                                              / piv.loc[n, ("per_query_ms", "ours (lazy A*)")])
    out["many_queries_max_length_rel_diff"] = float(mq["max_length_rel_diff"].max())
    out["star_median_ms_per_scene"] = {r.scene: float(r.total_median_ms) for r in per_scene.itertuples()}
    for mode in MODES:
        key = mode.replace("-", "_")
        out[f"ompl_checker_share_median_{key}"] = med(share, "share", motion_check=mode)
        out[f"ompl_motions_per_checker_s_median_{key}"] = med(share, "motions_per_checker_s", motion_check=mode)
        out[f"rrtstar_iterations_per_s_median_{key}"] = med(it, "iterations_per_s", motion_check=mode)
    out["ompl_motions_per_s_ratio_batched_over_per_state"] = (out["ompl_motions_per_checker_s_median_batched"]
                                                              / out["ompl_motions_per_checker_s_median_per_state"])
    lengths = {}
    for (planner, mode, b), g in al.groupby(["planner", "motion_check", "budget_s"]):
        cols = [c for c in g.columns if c.startswith("length_at_")]
        lengths[f"{planner} {mode} ({b:g} s budget)"] = {c[len("length_at_"):]: float(g[c].median()) for c in cols}
    out["ompl_length_median_at"] = lengths
    if (al["budget_s"] > max(CHECKPOINTS)).any():
        long = al[(al["budget_s"] > max(CHECKPOINTS))].groupby("scene")[f"length_at_{al['budget_s'].max():g}s"]
        batched3 = al[(al["planner"] == "ompl-rrtstar-rs") & (al["motion_check"] == "batched")].groupby("scene")[
            "length_at_3s"]
        ratio = (batched3.median() / long.median()).dropna()
        out["rrtstar_batched_3s_over_per_state_20s_length_median"] = float(ratio.median()) if len(ratio) else math.nan
    return out


def _anytime_plot(al: pd.DataFrame, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = [c for c in al.columns if c.startswith("length_at_")]
    ts = [float(c[len("length_at_"):-1]) for c in cols]
    scenes = list(dict.fromkeys(al["scene"]))
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.5 * len(scenes), 4), squeeze=False)
    for ax, sc in zip(axes[0], scenes, strict=True):
        g = al[al["scene"] == sc]
        for (planner, mode, b), gg in g.groupby(["planner", "motion_check", "budget_s"]):
            m = gg[cols].median()
            keep = [(t, v) for t, v in zip(ts, m.values, strict=True) if t <= b and np.isfinite(v)]
            if keep:
                ax.semilogx(*zip(*keep, strict=True), "o-" if mode == "batched" else "s--",
                            label=f"{planner.split('-')[1]} {mode}" + (f" {b:g}s" if b > max(CHECKPOINTS) else ""))
        ax.set_title(sc)
        ax.set_xlabel("planning time (s)")
        ax.grid(alpha=0.3, which="both")
    axes[0][0].set_ylabel("path length reached (median over seeds)")
    axes[0][-1].legend(fontsize=7)
    f = out / "ompl_anytime_lengths.png"
    fig.savefig(f, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return [f]


def _ratio(sp: pd.DataFrame, n_target: int, other: str) -> float:
    piv = sp.pivot_table(index="vertices", columns="method", values="total_s", aggfunc="median")
    if other not in piv:
        return math.nan
    row = piv.iloc[(np.abs(piv.index - n_target)).argmin()]
    return float(row[other] / row["ours (lazy A*)"])


def _summary(sp, st, slope, ct, share, tq) -> dict:
    ours = sp[sp["method"] == "ours (lazy A*)"]
    big = ours[ours["vertices"] == ours["vertices"].max()]
    paper = st[st["suite"] == "paper"]
    rand = st[st["suite"].str.startswith("random")]
    return {
        "speedup_vs_extremitypathfinder_at_400": _ratio(sp, 400, "extremitypathfinder"),
        "speedup_vs_brute_force_at_400": _ratio(sp, 400, "brute force"),
        "speedup_vs_own_full_graph_at_1000": _ratio(sp, 1000, "ours (full graph)"),
        "largest_map_vertices": int(big["vertices"].max()), "largest_map_total_s": float(big["total_s"].median()),
        "largest_map_peak_mb": float(big["peak_mb"].max()),
        "max_length_rel_diff": float(sp["length_rel_diff"].max()),
        "star_paper_scenes_median_ms": float(paper["total_ms"].median()),
        "star_random_scenes_median_ms": float(rand["total_ms"].median()),
        "star_time_vs_vertices_exponent": slope,
        "checker_vectorised_poses_per_s": ct["vectorised_poses_per_s"],
        "checker_single_poses_per_s": ct["single_poses_per_s"],
        "ompl_checker_share_median": float(share[share["motion_check"] == "batched"]["share"].median()),
        "time_to_star_length_median_s": {p: float(g["time_to_star_length_s"].median())
                                         for p, g in tq.groupby("planner")},
        "reached_star_length_fraction": {p: float(g["time_to_star_length_s"].notna().mean())
                                         for p, g in tq.groupby("planner")},
    }


def _plots(sp: pd.DataFrame, rt: pd.DataFrame, out: Path) -> list[Path]:
    import matplotlib.pyplot as plt

    files = []
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for method, g in sp.groupby("method"):
        m = g.groupby("vertices")["total_s"].median()
        ax.loglog(m.index, m.values, "o-", label=method)
    ax.set_xlabel("obstacle vertices")
    ax.set_ylabel("build + one query (s)")
    ax.set_title("shortest path stage")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    files += save_figure(fig, out, "shortest_path_stage", dpi=120)
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    ok = rt[rt["status"] == SOLVED]
    ax.loglog(ok["vertices"], ok["ms"], "o", alpha=0.6)
    ax.set_xlabel("obstacle vertices")
    ax.set_ylabel("star planner time (ms)")
    ax.set_title("star planner: time against map size")
    ax.grid(alpha=0.3, which="both")
    files += save_figure(fig, out, "star_vs_vertices", dpi=120)
    return files
