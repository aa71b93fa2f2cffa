"""Stage 3 (appendix I (b)): the preliminary shortest path PA through the visibility graph.

`taha` is the paper's label-correcting algorithm exactly as printed: labels [u_i, j] (eqs. A5-A6), a forward
pass u_i = min_{j<i} (u_j + d_ij) over nodes in index order (eq. A3), and, whenever u_i < u_{i-1}, a backward
correction u_h = min(u_h, min_{i>=l>h} (u_l + d_hl)) for h = i-1, i-2, ... (eq. A4) that stops at the first
label that does not change. That early stop is a heuristic: the tests keep a 5-node graph on which it finds
no path at all although one exists, and random graphs on which it returns a longer one. Variants
`full-backward` (no early stop; still one sweep, still inexact) and `exact` are there to compare.

`dijkstra` is the provably optimal search the planner uses by default; `k_shortest` (Yen) gives the next
shortest PAs when a PA cannot be smoothed.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ShortestPath:
    nodes: tuple[int, ...]  # node indices from source to target ((): unreachable)
    length: float
    labels: tuple[tuple[float, int], ...] = ()  # Taha's [u_i, predecessor] (0-based; -1 for the source)

    @property
    def found(self) -> bool:
        return bool(self.nodes)


def _trace(pred: list[int], target: int, source: int) -> tuple[int, ...]:
    out = [target]
    seen = {target}
    while out[-1] != source:
        p = pred[out[-1]]
        if p < 0 or p in seen:
            return ()
        out.append(p)
        seen.add(p)
    return tuple(reversed(out))


TAHA_VARIANTS = ("paper", "full-backward", "exact")


def unreal_distance(M: np.ndarray) -> tuple[np.ndarray, float]:
    """Eq. A2 as printed: where "the union between two points [is] not possible ... a very high unreal
    distance is assigned". Returns M with every blocked pair (infinite entry off the diagonal) set to
    U = 2 K max d_ij, and U. A simple path has at most K - 1 steps, so any path with one unreal step is
    longer than every path of real ones; Taha's u_K >= U then means that no path was found."""
    M = np.array(M, dtype=float)
    K = len(M)
    real = M[np.isfinite(M)]
    dmax = float(real.max()) if len(real) else 0.0
    U = 2.0 * K * dmax if dmax > 0 else 1.0
    M[~np.isfinite(M)] = U
    return M, U


@dataclass(frozen=True)
class TahaStep:
    """The labels right after one step of `taha`: the forward step at `node` (eq. A3) and, if it was triggered,
    its backward pass (eq. A4). Nodes are 0-based (node 0 is the paper's point 1); pred -1 marks the start."""

    node: int
    u: tuple[float, ...]
    pred: tuple[int, ...]
    backward: tuple[int, ...]  # nodes visited by the backward pass, in order (empty: not triggered)
    relabelled: tuple[int, ...]  # nodes whose label the backward pass changed


def taha(M: np.ndarray, variant: str = "paper", unreal: float = math.inf,
         on_step: Callable[[TahaStep], None] | None = None, stop: Callable[[], bool] | None = None) -> ShortestPath:
    """Appendix I's label-correcting algorithm (after Taha, *Operations Research*) on the distance matrix M.

    Parameters
    ----------
    M : (K, K) array
        Eq. A2's matrix; node 0 is the start, node K-1 the target; blocked pairs infinite or `unreal`.
    variant : {"paper", "full-backward", "exact"}
        `paper`: as printed (trigger u_i < u_{i-1}, backward pass stops at the first unchanged label);
        `full-backward`: same trigger, backward pass always down to node 2; `exact`: backward pass after every
        node, sweeps repeated until no label changes (a Gauss-Seidel Bellman-Ford, exact on every graph).
    unreal : float
        The "very high unreal distance" M holds for blocked pairs (`unreal_distance`); a target label at or
        above it is no path. With infinity (the default) no label is ever set through a blocked pair.
    on_step : callable, optional
        Called after every step (a forward step and its backward pass) with a `TahaStep`, the labels as they
        are then: how Tables I and II are read (a visitor, as networkx's algorithms take).
    stop : callable, optional
        Looked at before every node's step (a sweep is O(K^2)): once true, no path (ask `stop()` to tell why).

    Returns
    -------
    ShortestPath
        The path (empty where none was found), its length and every label [u_i, predecessor].

    Examples
    --------
    >>> inf = math.inf
    >>> M = np.array([[0, 1, 4], [1, 0, 1], [4, 1, 0]], dtype=float)
    >>> taha(M).nodes, taha(M).length
    ((0, 1, 2), 2.0)
    """
    if variant not in TAHA_VARIANTS:
        raise ValueError(f"unknown Taha variant {variant!r}; one of {', '.join(TAHA_VARIANTS)}")
    M = np.asarray(M, dtype=float)
    K = len(M)
    u = np.full(K, math.inf)
    pred = [-1] * K
    u[0] = 0.0
    stopped = False

    def sweep() -> bool:
        nonlocal stopped
        changed = False
        for i in range(1, K):
            if stop is not None and stop():
                stopped = True
                return False
            cand = u[:i] + M[i, :i]  # eq. A3
            j = int(np.argmin(cand))
            if cand[j] < u[i]:
                u[i], pred[i] = cand[j], j
                changed = True
            visited, relabelled = [], []
            if variant == "exact" or (i >= 2 and u[i] < u[i - 1]):  # the paper's trigger
                for h in range(i - 1, 0, -1):  # eq. A4, h = i-1, ..., 2 in the paper's 1-based numbering
                    visited.append(h)
                    ls = np.arange(h + 1, i + 1)
                    c = u[ls] + M[h, ls]
                    k = int(np.argmin(c))
                    if c[k] < u[h]:
                        u[h], pred[h] = c[k], int(ls[k])
                        relabelled.append(h)
                        changed = True
                    elif variant == "paper":
                        break  # "when arriving at a point that doesn't change ... the inverse loop is finished"
            if on_step is not None:
                on_step(TahaStep(i, tuple(float(x) for x in u), tuple(pred), tuple(visited), tuple(relabelled)))
        return changed

    sweep()
    for _ in range(K + 1 if variant == "exact" else 0):
        if stopped or not sweep():
            break
    reached = not stopped and math.isfinite(u[K - 1]) and u[K - 1] < unreal
    nodes = _trace(pred, K - 1, 0) if reached else ()
    labels = tuple((float(a), b) for a, b in zip(u, pred, strict=True))
    return ShortestPath(nodes, float(u[K - 1]) if reached else math.inf, labels)


def dijkstra(adj: list[list[tuple[int, float]]], source: int, target: int,
             banned_nodes: frozenset[int] = frozenset(), banned_edges: frozenset[tuple[int, int]] = frozenset()
             ) -> ShortestPath:
    """Dijkstra's algorithm (Dijkstra 1959) on an adjacency list; banned nodes/edges support Yen's k shortest
    paths."""
    dist = [math.inf] * len(adj)
    pred = [-1] * len(adj)
    dist[source] = 0.0
    heap = [(0.0, source)]
    while heap:
        d, v = heapq.heappop(heap)
        if d > dist[v]:
            continue
        if v == target:
            break
        for w, c in adj[v]:
            if w in banned_nodes or (v, w) in banned_edges:
                continue
            nd = d + c
            if nd < dist[w]:
                dist[w], pred[w] = nd, v
                heapq.heappush(heap, (nd, w))
    if not math.isfinite(dist[target]):
        return ShortestPath((), math.inf)
    return ShortestPath(_trace(pred, target, source), dist[target])


def k_shortest(adj: list[list[tuple[int, float]]], source: int, target: int, k: int,
               stop: Callable[[], bool] | None = None) -> list[ShortestPath]:
    """Yen's algorithm (Yen 1971, "Finding the k shortest loopless paths in a network"): up to k loopless paths
    in order of length. Once `stop()` is true it returns the paths found so far."""
    first = dijkstra(adj, source, target)
    if not first.found:
        return []
    weight = {(v, w): c for v in range(len(adj)) for w, c in adj[v]}
    found = [first]
    candidates: list[tuple[float, tuple[int, ...]]] = []
    seen = {first.nodes}
    while len(found) < k:
        last = found[-1].nodes
        for i in range(len(last) - 1):
            if stop is not None and stop():
                return found
            spur, root = last[i], last[: i + 1]
            banned_edges = set()
            for p in found:
                if p.nodes[: i + 1] == root and len(p.nodes) > i + 1:
                    banned_edges.add((p.nodes[i], p.nodes[i + 1]))
                    banned_edges.add((p.nodes[i + 1], p.nodes[i]))
            sp = dijkstra(adj, spur, target, frozenset(root[:-1]), frozenset(banned_edges))
            if not sp.found:
                continue
            nodes = root[:-1] + sp.nodes
            if nodes in seen:
                continue
            seen.add(nodes)
            length = sum(weight[(a, b)] for a, b in zip(nodes, nodes[1:], strict=False))
            heapq.heappush(candidates, (length, nodes))
        if not candidates:
            break
        length, nodes = heapq.heappop(candidates)
        found.append(ShortestPath(nodes, length))
    return found


#: entries the lazy A* heap may hold (about 120 bytes each: under 1 GB); past it the search stops with
#: stats["too_large"] set
MAX_HEAP_ENTRIES = 8_000_000


def lazy_visibility_astar(free, corners, start, goal, max_pops: int | None = None, tester=None,
                          stop: Callable[[], bool] | None = None) -> tuple[ShortestPath, np.ndarray, dict]:
    """A* over the reduced visibility graph without building it: exact, for maps too large for all pairs.

    From each settled node, every corner that passes the bitangent test (vectorised) is pushed with its
    straight-line cost, a lower bound of the edge's true cost (equal if the segment is free, infinite if not);
    the segment is checked against the free region only when that entry is popped. Settled nodes are popped
    in order of g + h with h the Euclidean distance to the goal (consistent), so the first time the goal is
    popped its cost is optimal, and only the edges cheaper than the optimum are ever checked.
    `tester` (a visibility.SegmentTester) makes each check cheap on large maps; without it, the segment is
    tested against the free region itself. Once `stop()` is true it stops: no path, and stats["timed_out"] is
    True; past MAX_HEAP_ENTRIES entries on its heap likewise, with stats["too_large"].
    Returns the path (node indices: 0 start, 1..n corners, n+1 goal), the node coordinates, and counters."""
    import shapely

    from starplanner.star.visibility import _tangent_at, visible_pairs

    xy = np.asarray(corners.xy, float)
    prev, nxt = np.asarray(corners.prev, float), np.asarray(corners.next, float)
    n = len(xy)
    s, g = np.asarray(start, float), np.asarray(goal, float)
    nodes = np.vstack([s[None], xy, g[None]])
    K = n + 2
    h = np.hypot(*(nodes - g).T)
    shapely.prepare(free)
    best = np.full(K, math.inf)
    pred = np.full(K, -1)
    settled = np.zeros(K, bool)
    heap: list[tuple[float, float, int, int]] = [(h[0], 0.0, 0, -1)]
    checks = pops = 0
    timed_out = too_large = False
    while heap:
        if stop is not None and stop():
            timed_out = True
            break
        if len(heap) > MAX_HEAP_ENTRIES:
            too_large = True
            break
        f, gu, v, u = heapq.heappop(heap)
        pops += 1
        if settled[v]:
            continue
        if u >= 0:
            checks += 1
            seen = tester.free_one(nodes[u], nodes[v]) if tester is not None else \
                visible_pairs(free, nodes[u][None], nodes[v][None])[0]
            if not seen:
                continue
        settled[v] = True
        best[v], pred[v] = gu, u
        if v == K - 1:
            break
        if max_pops is not None and pops > max_pops:
            break
        # candidates: unsettled corners tangent at their end (and at v if v is a corner), plus the goal
        cand = np.flatnonzero(~settled[1:-1]) + 1
        if len(cand):
            c = cand - 1
            ok = _tangent_at(xy[c], prev[c], nxt[c], np.broadcast_to(nodes[v], (len(c), 2)))
            if 1 <= v <= n:
                ok &= _tangent_at(np.broadcast_to(nodes[v], (len(c), 2)), np.broadcast_to(prev[v - 1], (len(c), 2)),
                                  np.broadcast_to(nxt[v - 1], (len(c), 2)), xy[c])
            cand = cand[ok]
        targets = np.append(cand, K - 1) if not settled[K - 1] else cand
        d = np.hypot(*(nodes[targets] - nodes[v]).T)
        for w, dw, fw in zip(targets.tolist(), (gu + d).tolist(), (gu + d + h[targets]).tolist(), strict=True):
            if dw < best[w]:
                heapq.heappush(heap, (fw, dw, w, v))
    stats = {"pops": pops, "visibility_checks": checks, "settled": int(settled.sum()), "nodes": K,
             "timed_out": timed_out, "too_large": too_large}
    if not settled[K - 1]:
        return ShortestPath((), math.inf), nodes, stats
    return ShortestPath(_trace(pred.tolist(), K - 1, 0), float(best[K - 1])), nodes, stats
