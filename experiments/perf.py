"""Performance studies (`python -m experiments.run perf [--quick]`): each number is measured in one run against
a peer on the same inputs, with the machine and library versions recorded.

1. Shortest-path stage (obstacle polygons -> PA): ours (lazy A* on the reduced visibility graph, what the
   planner uses; and the full reduced graph + Dijkstra) against extremitypathfinder (optional:
   `pip install --no-deps extremitypathfinder numba llvmlite scipy`; its numpy<2 pin conflicts with pandas 3,
   and it runs under numpy 2 with numba, as it is meant to be run; its JIT is warmed up before timing) and a
   brute-force all-pairs visibility check, on seeded random maps; build and query time, peak memory, lengths.
2. The star planner end to end on the comparison suites: median and p95 planning time, split by stage.
3. Time to equal quality: how long RRT*, Informed RRT*, BIT* and Hybrid A* need to reach a path as short as
   the star planner's.
4. Collision checking throughput: poses per second, vectorised and one at a time (as OMPL calls it), and the
   share of OMPL planners' time spent in the checker.
"""

from __future__ import annotations

import json
import math
import platform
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
    try:
        import extremitypathfinder  # noqa: F401

        have_peer = True
        peer(*random_polygon_map(40, 99))  # compile its numba functions before anything is timed
    except ImportError:
        have_peer = False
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


def checker_throughput(n=20000):
    from experiments.scenes.suites import suite
    from starplanner.collision import CollisionChecker
    from starplanner.scene import Pose

    s = suite("random-dense", 1)[0]
    c = CollisionChecker(s)
    rng = np.random.default_rng(0)
    poses = np.column_stack([rng.uniform(0, 30, n), rng.uniform(0, 30, n), rng.uniform(-3, 3, n)])
    c.poses_valid(poses[:100])
    t0 = time.perf_counter()
    c.poses_valid(poses)
    vec = n / (time.perf_counter() - t0)
    m = 2000
    t0 = time.perf_counter()
    for x, y, th in poses[:m]:
        c.pose_valid(Pose(x, y, th))
    single = m / (time.perf_counter() - t0)
    return {"vectorised_poses_per_s": vec, "single_poses_per_s": single, "obstacles": len(s.obstacles)}


def ompl_checker_share(budget=1.0):
    """Fraction of an OMPL solve spent inside the shared validity checker (wrapped with a timer)."""
    from experiments.scenes.suites import suite
    from starplanner import get_planner
    from starplanner.baselines import ompl_planners
    from starplanner.collision import CollisionChecker

    rows = []
    orig = CollisionChecker.pose_valid
    spent = [0.0, 0]

    def timed(self, pose, grow=0.0):
        t = time.perf_counter()
        out = orig(self, pose, grow)
        spent[0] += time.perf_counter() - t
        spent[1] += 1
        return out

    CollisionChecker.pose_valid = timed
    try:
        s = suite("random-medium", 1)[0]
        for name in ("ompl-rrtstar-rs", "ompl-bitstar-rs", "ompl-rrtconnect-rs"):
            spent[0], spent[1] = 0.0, 0
            r = get_planner(name, time_limit=budget).plan(s, seed=1)
            rows.append({"planner": name, "checks": spent[1], "checker_s": spent[0],
                         "ompl_s": r.stats.get("ompl_time", math.nan),
                         "share": spent[0] / r.stats.get("ompl_time", math.nan)})
    finally:
        CollisionChecker.pose_valid = orig
    del ompl_planners
    return pd.DataFrame(rows)


def time_to_quality(scenes=("three-polygons", "medium-0", "dense-0", "warehouse-1"), budget=10.0, seeds=(0, 1)):
    """How long each anytime planner needs to reach the star planner's path length (or its best in `budget`)."""
    from experiments.scenes.suites import SUITES
    from starplanner import get_planner

    pool = {s.name: s for name in ("paper", "random-medium", "random-dense", "warehouse")
            for s in SUITES[name](4)}
    rows = []
    for sname in scenes:
        s = pool[sname]
        star = get_planner("star").plan(s)
        target = star.path.length if star.solved else math.inf
        rows.append({"scene": sname, "planner": "star", "seed": 0, "time_to_star_length_s": star.planning_time,
                     "best_length": target, "star_length": target})
        h = get_planner("hybrid-astar").plan(s, time_limit=budget)
        rows.append({"scene": sname, "planner": "hybrid-astar", "seed": 0,
                     "time_to_star_length_s": h.planning_time if h.solved and h.path.length <= target else math.nan,
                     "best_length": h.path.length if h.solved else math.nan, "star_length": target})
        for name in ("ompl-rrtstar-rs", "ompl-informedrrtstar-rs", "ompl-bitstar-rs"):
            for seed in seeds:
                r = get_planner(name, time_limit=budget, slices=100).plan(s, seed=seed)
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


def run_perf(out: Path, quick: bool = False) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    files = []
    sizes = (50, 100, 200, 400) if quick else (50, 100, 200, 400, 1000, 2000, 5000, 10000)
    sp = shortest_path_stage(sizes, seeds=(0,) if quick else (0, 1))
    sp.to_csv(out / "shortest_path_stage.csv", index=False)
    (out / "shortest_path_stage.md").write_text(markdown_table(sp.round(6), ".4g"))
    files += [out / "shortest_path_stage.csv", out / "shortest_path_stage.md"]
    st = star_stages(n=1 if quick else 3, repeat=2 if quick else 5)
    st.to_csv(out / "star_stages.csv", index=False)
    agg = st.groupby("suite").agg(total_median_ms=("total_ms", "median"), total_p95_ms=("total_ms",
                                  lambda x: x.quantile(0.95)),
                                  **{f"{c}_median": (c, "median") for c in st.columns if c.endswith("_ms")
                                     and c != "total_ms"}).reset_index()
    (out / "star_stages.md").write_text(markdown_table(agg.round(3), ".4g"))
    files += [out / "star_stages.csv", out / "star_stages.md"]
    rt = random_scene_timings(n_vertices=(23, 60) if quick else (23, 60, 120, 240, 480), n=3 if quick else 8)
    ok = rt[rt["status"] == SOLVED]
    slope = float(np.polyfit(np.log(ok["vertices"]), np.log(ok["ms"]), 1)[0]) if len(ok) > 2 else math.nan
    rt.to_csv(out / "star_vs_vertices.csv", index=False)
    files.append(out / "star_vs_vertices.csv")
    ct = checker_throughput(5000 if quick else 50000)
    share = ompl_checker_share(0.3 if quick else 1.0)
    share.to_csv(out / "ompl_checker_share.csv", index=False)
    files.append(out / "ompl_checker_share.csv")
    tq = time_to_quality(scenes=("three-polygons",) if quick else ("three-polygons", "medium-0", "dense-0",
                                                                   "warehouse-1"),
                         budget=1.0 if quick else 20.0, seeds=(0,) if quick else (0, 1))
    tq.to_csv(out / "time_to_quality.csv", index=False)
    (out / "time_to_quality.md").write_text(markdown_table(tq.round(4), ".4g"))
    files += [out / "time_to_quality.csv", out / "time_to_quality.md"]
    summary = _summary(sp, st, slope, ct, share, tq)
    (out / "perf_summary.json").write_text(json.dumps({"machine": machine(), **summary}, indent=1, default=float))
    files.append(out / "perf_summary.json")
    files += _plots(sp, rt, out)
    return files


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
        "ompl_checker_share_median": float(share["share"].median()),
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
