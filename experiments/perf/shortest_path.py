"""The shortest-path stage (obstacle polygons -> PA) against its peer extremitypathfinder.

Build plus one query on each map (`shortest_path_stage`): ours (lazy A* on the reduced visibility graph, what
the planner uses; and the full reduced graph + Dijkstra), the peer (its JIT warmed up before timing) and a
brute-force all-pairs visibility check. And the peer's intended use (`many_queries`): prepare a map once, then
k random start/goal queries on it, ours reusing its corners and segment tester the same way.
"""

from __future__ import annotations

import math
import time
import tracemalloc
from pathlib import Path

import pandas as pd
import shapely

from experiments.perf.maps import (
    peer_environment,
    prepared_free_region,
    random_free_points,
    random_polygon_map,
    require_peer,
    vertex_count,
)
from starplanner.tables import save_figure

LAZY = "ours (lazy A*)"
FULL = "ours (full graph)"
PEER = "extremitypathfinder"
BRUTE = "brute force"


def ours(bounds, polys, start, goal) -> dict:
    """What the star planner does: the free region's bendable corners, then lazy A* (no graph is built).

    Parameters
    ----------
    bounds, polys, start, goal
        A map, as `maps.random_polygon_map` returns it.

    Returns
    -------
    dict
        build_s, query_s, length and edges (the segments checked for visibility).
    """
    from starplanner.star.shortest import lazy_visibility_astar

    t0 = time.perf_counter()
    free, corners, tester = prepared_free_region(bounds, polys)
    t1 = time.perf_counter()
    sp, _, stats = lazy_visibility_astar(free, corners, start, goal, tester=tester)
    t2 = time.perf_counter()
    return {"build_s": t1 - t0, "query_s": t2 - t1, "length": sp.length, "edges": stats["visibility_checks"]}


def ours_full_graph(bounds, polys, start, goal) -> dict:
    """The reduced visibility graph built in full (what Yen's alternatives need), then Dijkstra.

    Parameters
    ----------
    bounds, polys, start, goal
        A map, as `maps.random_polygon_map` returns it.

    Returns
    -------
    dict
        build_s (the graph), query_s (connecting start and goal, then Dijkstra), length and edges (the graph's).
    """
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


def brute_force(bounds, polys, start, goal) -> dict:
    """Every pair of vertices checked for visibility (the full graph), then Dijkstra; all of it counted as build.

    Parameters
    ----------
    bounds, polys, start, goal
        A map, as `maps.random_polygon_map` returns it.

    Returns
    -------
    dict
        build_s (everything), query_s (0), length and edges (the full graph's).
    """
    from starplanner.star.shortest import dijkstra
    from starplanner.star.visibility import connect, corner_graph

    t0 = time.perf_counter()
    free = shapely.box(*bounds).difference(shapely.union_all(polys))
    g = connect(corner_graph(free, reduced=False), start, goal)
    sp = dijkstra(g.adjacency(), g.start, g.goal)
    return {"build_s": time.perf_counter() - t0, "query_s": 0.0, "length": sp.length, "edges": len(g.edges)}


def peer(bounds, polys, start, goal) -> dict:
    """extremitypathfinder: store and prepare the map, then one query.

    Parameters
    ----------
    bounds, polys, start, goal
        A map, as `maps.random_polygon_map` returns it.

    Returns
    -------
    dict
        build_s, query_s and length (infinite where the peer finds no path).
    """
    t0 = time.perf_counter()
    env = peer_environment(bounds, polys)
    t1 = time.perf_counter()
    _, length = env.find_shortest_path(start, goal)
    t2 = time.perf_counter()
    return {"build_s": t1 - t0, "query_s": t2 - t1, "length": float(length) if length is not None else math.inf}


def measure(fn, *args) -> dict:
    """Time one call as it is, then peak Python-side memory in a second call under tracemalloc.

    tracemalloc slows Python code, so it must not be in the timing. Numba's own allocations are not seen by it.

    Parameters
    ----------
    fn : callable
        One of `ours`, `ours_full_graph`, `brute_force`, `peer`.
    *args
        Its arguments.

    Returns
    -------
    dict
        The first call's result with peak_mb added.
    """
    out = fn(*args)
    tracemalloc.start()
    fn(*args)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    out["peak_mb"] = peak / 2**20
    return out


def shortest_path_stage(sizes, seeds=(0,), brute_max: int = 800, full_max: int = 2000, peer_max: int = 1000
                        ) -> pd.DataFrame:
    """Every method on the same maps, build plus one query.

    The slower methods are run only up to the sizes they finish in minutes (`*_max` vertices); the tables say
    where a method was not run.

    Parameters
    ----------
    sizes : iterable of int
        The maps' vertex counts aimed at (`maps.random_polygon_map`).
    seeds : iterable of int
        One map per size and seed.
    brute_max, full_max, peer_max : int
        The largest map (in vertices) the brute force, our full graph and the peer are run on.

    Returns
    -------
    pandas.DataFrame
        One row per map and method: vertices, seed, method, build_s, query_s, length, edges, peak_mb, total_s and
        length_rel_diff (against our lazy A*).
    """
    require_peer()
    peer(*random_polygon_map(40, 99))  # compile its numba functions before anything is timed
    rows = []
    for n in sizes:
        for seed in seeds:
            m = random_polygon_map(n, seed)
            nv = vertex_count(m[1])
            entries = [(LAZY, ours)]
            if nv <= full_max:
                entries.append((FULL, ours_full_graph))
            if nv <= peer_max:
                entries.append((PEER, peer))
            if nv <= brute_max:
                entries.append((BRUTE, brute_force))
            res = {name: measure(fn, *m) for name, fn in entries}
            ref = res[LAZY]["length"]
            for name, r in res.items():
                rows.append({"vertices": nv, "seed": seed, "method": name, **r,
                             "total_s": r["build_s"] + r["query_s"],
                             "length_rel_diff": abs(r["length"] - ref) / ref})
    return pd.DataFrame(rows)


def many_queries(sizes, k: int = 20, seed: int = 0) -> pd.DataFrame:
    """The peer's intended use: prepare once, then k random start/goal queries on the same map.

    Ours reuses its corners and segment tester across the queries in the same way.

    Parameters
    ----------
    sizes : iterable of int
        The maps' vertex counts aimed at.
    k : int
        Queries per map.
    seed : int
        Seed of the maps (and, plus one, of the query points).

    Returns
    -------
    pandas.DataFrame
        Per map and method: vertices, queries, method, prepare_s, queries_s (the k queries), per_query_ms,
        total_s and max_length_rel_diff (the largest relative difference of the two methods' lengths, query by
        query).
    """
    from starplanner.star.shortest import lazy_visibility_astar

    rows = []
    for n in sizes:
        bounds, polys, *_ = random_polygon_map(n, seed)
        nv = vertex_count(polys)
        pts = random_free_points(bounds, polys, 2 * k, seed + 1)
        queries = list(zip(pts[:k], pts[k:], strict=True))
        t0 = time.perf_counter()
        free, corners, tester = prepared_free_region(bounds, polys)
        t1 = time.perf_counter()
        ours_len = [lazy_visibility_astar(free, corners, a, b, tester=tester)[0].length for a, b in queries]
        t2 = time.perf_counter()
        env = peer_environment(bounds, polys)
        t3 = time.perf_counter()
        peer_len = [env.find_shortest_path(a, b)[1] for a, b in queries]
        t4 = time.perf_counter()
        diff = max(abs(a - (b if b is not None else math.inf)) / a for a, b in zip(ours_len, peer_len, strict=True))
        for method, prep, q in ((LAZY, t1 - t0, t2 - t1), (PEER, t3 - t2, t4 - t3)):
            rows.append({"vertices": nv, "queries": k, "method": method, "prepare_s": prep, "queries_s": q,
                         "per_query_ms": 1e3 * q / k, "total_s": prep + q, "max_length_rel_diff": diff})
    return pd.DataFrame(rows)


def plot_shortest_path_stage(sp: pd.DataFrame, out: Path) -> list[Path]:
    """`out/shortest_path_stage.png`: build plus one query against map size, one line per method.

    Parameters
    ----------
    sp : pandas.DataFrame
        `shortest_path_stage`'s table.
    out : pathlib.Path
        The folder.

    Returns
    -------
    list of pathlib.Path
        The file written.
    """
    import matplotlib.pyplot as plt

    from starplanner.plot import OKABE_ITO, plain_log_axis

    styles = {"ours (lazy A*)": (OKABE_ITO["blue"], "o", "-"), "ours (full graph)": (OKABE_ITO["sky blue"], "s", "-"),
              "extremitypathfinder": (OKABE_ITO["orange"], "^", "--"), "brute force": (OKABE_ITO["black"], "D", ":")}
    fig, ax = plt.subplots(figsize=(7.2, 4.5), layout="constrained")
    for method, g in sp.groupby("method"):
        m = g.groupby("vertices")["total_s"].median()
        colour, marker, ls = styles.get(method, (OKABE_ITO["reddish purple"], "v", "-."))
        ax.loglog(m.index, m.values, marker=marker, ls=ls, color=colour, label=method)
    ax.set_xlabel("obstacle vertices in the map")
    ax.set_ylabel("build + one query (s), median over seeds")
    ax.set_title("shortest path stage: time against map size")
    ax.grid(alpha=0.3, which="both")
    plain_log_axis(ax)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=9, frameon=False)
    return save_figure(fig, out, "shortest_path_stage", dpi=120)
