"""Stage 2 (section 3.2, appendix I (a)): the visibility graph among the offset polygons.

Nodes are the corners of the free region (the shrunk workspace minus the merged offset polygons), plus the
start and the goal. Two nodes are joined when the closed segment between them lies in the closed free
region: touching a vertex or running along an edge is allowed, crossing an interior is not. Blocked pairs
have the paper's "very high unreal distance": infinity in `matrix()` (eq. A2).

The *reduced* graph keeps only what a shortest path can use: corners where the free region is non-convex
(obstacle corners sticking into it), and between two such corners only bitangent segments (the line
leaves both corners without entering their polygon). It gives the same shortest paths with far fewer
edges; the tests check that against the full graph.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import shapely

from starplanner import _jit
from starplanner.star.offset import OffsetEnvironment


@dataclass(frozen=True)
class Corners:
    """Corners of the free region: coordinates, ring neighbours, and whether a path can bend there."""

    xy: np.ndarray  # (n, 2)
    prev: np.ndarray  # (n, 2) previous vertex on the same ring
    next: np.ndarray  # (n, 2)
    bendable: np.ndarray  # (n,) bool: reflex for the free region = convex corner of an obstacle


def free_corners(free) -> Corners:
    xs, ps, ns, bs = [], [], [], []
    for poly in getattr(free, "geoms", [free]):
        if poly.is_empty:
            continue
        poly = shapely.geometry.polygon.orient(poly, 1.0)  # exterior CCW, holes CW: free side on the left
        for ring in [poly.exterior, *poly.interiors]:
            xy = np.asarray(ring.coords)[:-1]
            if len(xy) < 3:
                continue
            prev = np.roll(xy, 1, axis=0)
            nxt = np.roll(xy, -1, axis=0)
            e1 = xy - prev
            e2 = nxt - xy
            cross = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
            xs.append(xy)
            ps.append(prev)
            ns.append(nxt)
            bs.append(cross < 0)  # a right turn with the free side on the left: the free region is reflex
    if not xs:
        z = np.zeros((0, 2))
        return Corners(z, z, z, np.zeros(0, bool))
    return Corners(np.vstack(xs), np.vstack(ps), np.vstack(ns), np.concatenate(bs))


def _tangent_at(u: np.ndarray, prev: np.ndarray, nxt: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Whether the line u->v leaves corner u without entering its polygon locally (both ring neighbours on
    one side of the line, or on it)."""
    d = v - u
    c1 = d[..., 0] * (prev - u)[..., 1] - d[..., 1] * (prev - u)[..., 0]
    c2 = d[..., 0] * (nxt - u)[..., 1] - d[..., 1] * (nxt - u)[..., 0]
    scale = np.maximum(np.abs(d).sum(-1), 1e-300)
    tol = 1e-12 * scale * scale
    return c1 * c2 >= -tol


@dataclass(frozen=True)
class VisibilityGraph:
    """Nodes 0 = start, 1..n = corners, n+1 = goal (the paper's numbering, appendix I); undirected edges."""

    nodes: np.ndarray  # (K, 2)
    edges: np.ndarray  # (E, 2) int, i < j
    weights: np.ndarray  # (E,)
    reduced: bool

    @property
    def start(self) -> int:
        return 0

    @property
    def goal(self) -> int:
        return len(self.nodes) - 1

    def matrix(self) -> np.ndarray:
        """The distance matrix M of eq. A2, infinity where the segment is blocked."""
        K = len(self.nodes)
        M = np.full((K, K), np.inf)
        np.fill_diagonal(M, 0.0)
        M[self.edges[:, 0], self.edges[:, 1]] = self.weights
        M[self.edges[:, 1], self.edges[:, 0]] = self.weights
        return M

    def adjacency(self) -> list[list[tuple[int, float]]]:
        adj: list[list[tuple[int, float]]] = [[] for _ in range(len(self.nodes))]
        for (i, j), w in zip(self.edges.tolist(), self.weights.tolist(), strict=True):
            adj[i].append((j, w))
            adj[j].append((i, w))
        return adj


def visible_pairs(free, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """For segments a[k] -> b[k], whether each lies in the closed free region."""
    if len(a) == 0:
        return np.zeros(0, bool)
    segs = shapely.linestrings(np.stack([a, b], axis=1))
    return shapely.covered_by(segs, free)


#: the most edges a corner graph may hold (Yen's longer candidates search it as Python adjacency lists, about
#: 100 bytes an edge each way): past it `GraphTooLarge`, and the longer candidates are not searched
MAX_GRAPH_EDGES = 500_000
_PAIR_BLOCK = 1_000_000  # corner pairs generated and filtered at once (about 50 MB of temporaries)
_CHUNK_SECONDS = 0.025  # seconds of visibility tests between two looks at the deadline (about)


class GraphTooLarge(ValueError):
    """A visibility graph with more than MAX_GRAPH_EDGES edges: refused before it is held."""


def visible_within(free, a: np.ndarray, b: np.ndarray, stop=None) -> np.ndarray | None:
    """`visible_pairs` in chunks sized to about 25 ms each (at most doubling from one to the next), looking at
    `stop` between them: None once it is true (the answers are those of one call)."""
    if stop is None:
        return visible_pairs(free, a, b)
    out = np.zeros(len(a), bool)
    i, chunk = 0, 500
    while i < len(a):
        if stop():
            return None
        t0 = time.perf_counter()
        j = min(len(a), i + chunk)
        out[i:j] = visible_pairs(free, a[i:j], b[i:j])
        dt = time.perf_counter() - t0
        chunk = int(min(max(chunk * _CHUNK_SECONDS / max(dt, 1e-4), 50), 2 * chunk, 20_000))
        i = j
    return out


def _pair_blocks(n: int):
    """All pairs i < j of n items, row by row (the order of np.triu_indices), in blocks of about _PAIR_BLOCK."""
    i0 = 0
    while i0 < n - 1:
        r = np.arange(i0, n - 1)
        cnt = n - 1 - r
        i1 = i0 + max(1, int(np.searchsorted(np.cumsum(cnt), _PAIR_BLOCK, side="right")))
        r, cnt = r[:i1 - i0], cnt[:i1 - i0]
        first = np.cumsum(cnt) - cnt
        i = np.repeat(r, cnt)
        yield i, np.arange(int(cnt.sum())) - np.repeat(first, cnt) + np.repeat(r + 1, cnt)
        i0 = i1


@dataclass(frozen=True)
class CornerGraph:
    """Visibility among the free region's corners alone; terminals are joined per query by `connect`."""

    free: object
    xy: np.ndarray
    prev: np.ndarray
    next: np.ndarray
    edges: np.ndarray  # (E, 2) indices into xy
    reduced: bool


def corner_graph(free, reduced: bool = True, stop=None, max_edges: int | None = None) -> CornerGraph | None:
    """The corners of the free region (the bendable ones if `reduced`) and the visible pairs among them. With
    `stop`, None once it is true (pairs are generated and tested in blocks, so memory stays bounded too); with
    `max_edges`, GraphTooLarge past that many edges."""
    shapely.prepare(free)
    c = free_corners(free)
    keep = c.bendable if reduced else np.ones(len(c.xy), bool)
    xy, prev, nxt = c.xy[keep], c.prev[keep], c.next[keep]
    edges, count = [], 0
    for i, j in _pair_blocks(len(xy)):
        if stop is not None and stop():
            return None
        if reduced:
            cand = _tangent_at(xy[i], prev[i], nxt[i], xy[j]) & _tangent_at(xy[j], prev[j], nxt[j], xy[i])
            i, j = i[cand], j[cand]
        ok = visible_within(free, xy[i], xy[j], stop)
        if ok is None:
            return None
        edges.append(np.stack([i[ok], j[ok]], axis=1))
        count += len(edges[-1])
        if max_edges is not None and count > max_edges:
            raise GraphTooLarge(f"the visibility graph among {len(xy)} corners has more than {max_edges:,} edges")
    edges = np.concatenate(edges) if edges else np.zeros((0, 2), dtype=int)
    return CornerGraph(free, xy, prev, nxt, edges, reduced)


def connect(cg: CornerGraph, start_xy, goal_xy) -> VisibilityGraph:
    """The visibility graph with the start (node 0) and goal (node K-1) joined to the corners."""
    s = np.asarray(start_xy, float)
    g = np.asarray(goal_xy, float)
    n = len(cg.xy)
    nodes = np.vstack([s[None], cg.xy, g[None]])
    # terminal -> corner candidates must be tangent at the corner (reduced graph); terminal -> terminal too
    ti = np.concatenate([np.zeros(n, int), np.full(n, n + 1), [0]])
    tj = np.concatenate([np.arange(1, n + 1), np.arange(1, n + 1), [n + 1]])
    cand = np.ones(len(ti), bool)
    if cg.reduced and n:
        corner = tj[:-1] - 1
        cand[:-1] = _tangent_at(cg.xy[corner], cg.prev[corner], cg.next[corner], nodes[ti[:-1]])
    ti, tj = ti[cand], tj[cand]
    ok = visible_pairs(cg.free, nodes[ti], nodes[tj])
    a = np.minimum(ti[ok], tj[ok])
    b = np.maximum(ti[ok], tj[ok])
    edges = np.vstack([cg.edges + 1, np.stack([a, b], axis=1)]) if len(cg.edges) else np.stack([a, b], axis=1)
    edges = edges.astype(int).reshape(-1, 2)
    w = np.hypot(*(nodes[edges[:, 1]] - nodes[edges[:, 0]]).T) if len(edges) else np.zeros(0)
    return VisibilityGraph(nodes, edges, w, cg.reduced)


def visibility_graph(env: OffsetEnvironment, start_xy, goal_xy, reduced: bool = True) -> VisibilityGraph:
    """The (reduced) visibility graph of the free region with the start and goal points."""
    return connect(corner_graph(env.free, reduced), start_xy, goal_xy)


def paper_graph(env: OffsetEnvironment, start_xy, goal_xy, stop=None) -> tuple[VisibilityGraph, list[int]] | None:
    """The full graph in appendix I's numbering: start, then each polygon's offset vertices clockwise from
    the one that grew out of the polygon's first vertex, then the goal; every visible pair is an edge.
    Returns the graph and, per node, the obstacle it belongs to (-1 for start and goal); None once `stop()` is
    true (the pairs are tested in chunks)."""
    nodes = [np.asarray(start_xy, float)]
    owner = [-1]
    for op in env.polygons:
        src = np.asarray(op.source.exterior.coords)[:-1]
        cw_src = np.vstack([src[:1], src[:0:-1]])  # the scene stores CCW keeping the first vertex
        off = np.asarray(shapely.geometry.polygon.orient(op.polygon, -1.0).exterior.coords)[:-1]  # clockwise
        first = int(np.argmin(np.hypot(*(off - cw_src[0]).T)))
        off = np.roll(off, -first, axis=0)
        nodes.extend(off)
        owner.extend([op.index] * len(off))
    nodes.append(np.asarray(goal_xy, float))
    owner.append(-1)
    nodes = np.vstack(nodes)
    i, j = np.triu_indices(len(nodes), k=1)
    free = env.free
    shapely.prepare(free)
    ok = visible_within(free, nodes[i], nodes[j], stop)
    if ok is None:
        return None
    i, j = i[ok], j[ok]
    w = np.hypot(*(nodes[j] - nodes[i]).T)
    return VisibilityGraph(nodes, np.stack([i, j], axis=1), w, reduced=False), owner


_dk = _jit.load("starplanner.collision._distance_kernel")


def _obstacle_edges(obstacles, workspace) -> tuple[np.ndarray, float]:
    """The obstacle pieces' edges (E, 4) for the compiled crossing screen, and its orientation tolerance: 64 eps
    times the largest coordinate, far above the rounding of any orientation of points of the workspace."""
    from starplanner.collision.distance import obstacle_edges

    edges = obstacle_edges(obstacles)[0]
    size = max(float(np.abs(edges).max()) if len(edges) else 0.0, *map(abs, workspace.bounds)) if \
        not workspace.is_empty else 1.0
    return edges, 64.0 * np.finfo(float).eps * max(size, 1.0)


MAX_REMEMBERED = 200_000  # segment verdicts a SegmentTester keeps (about 220 bytes each: 44 MB at most)


class SegmentTester:
    """Exact segment-in-free-region test for large maps.

    The obstacles are taken as the free region's own complement in the workspace, so both share their
    coordinates to the last bit. A segment lies in the closed free region iff it lies in the (convex)
    workspace and its interior meets no obstacle's interior (DE-9IM `T********` against each obstacle piece
    whose box it crosses, found with an STRtree). It answers as `visible_pairs` does (the tests check that),
    at the cost of a few small predicates instead of one against the whole free region."""

    def __init__(self, free, workspace):
        self.workspace = workspace
        self._free = free
        rest = workspace.difference(free)
        self.obstacles = np.asarray([g for g in getattr(rest, "geoms", [rest])
                                     if g.geom_type == "Polygon" and not g.is_empty], dtype=object)
        self.tree = shapely.STRtree(self.obstacles) if len(self.obstacles) else None
        shapely.prepare(workspace)
        for o in self.obstacles:
            shapely.prepare(o)
        self._seen: dict[tuple[float, float, float, float], bool] = {}
        self._edges, self._tau = _obstacle_edges(self.obstacles, workspace) if _dk is not None else (None, 0.0)

    def free_one(self, a, b) -> bool:
        """`free` for one segment, remembered: the lazy A* of every PA search on these corners (the centring
        moves' dozens, the guides' levels) asks about the same corner-to-corner segments again and again. Keyed
        by the exact coordinates, so a remembered verdict is the one `free` gives."""
        key = (float(a[0]), float(a[1]), float(b[0]), float(b[1]))
        seen = self._seen.get(key)
        if seen is None:
            if len(self._seen) >= MAX_REMEMBERED:
                self._seen.clear()
            if self._edges is not None and _dk.segment_crosses(*key, self._edges, self._tau):
                seen = False  # it enters an obstacle's interior for sure: shapely would say the same
            else:
                seen = bool(self.free(np.asarray(a, float), np.asarray(b, float))[0])
            self._seen[key] = seen
        return seen

    def free(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        a, b = np.atleast_2d(a), np.atleast_2d(b)
        segs = shapely.linestrings(np.stack([a, b], axis=1))
        ok = shapely.covered_by(segs, self.workspace)
        if self.tree is None or not ok.any():
            return ok
        idx = np.flatnonzero(ok)
        point = np.all(a[idx] == b[idx], axis=1)  # a zero-length segment is its point
        if point.any():
            pts = shapely.points(a[idx[point]])
            inside = self.tree.query(pts, predicate="within")
            blocked = np.zeros(len(pts), bool)
            if inside.shape[1]:
                blocked[np.unique(inside[0][shapely.contains_properly(self.obstacles[inside[1]],
                                                                     pts[inside[0]])])] = True
            ok[idx[point][blocked]] = False
            idx = idx[~point]
        pairs = self.tree.query(segs[idx], predicate="intersects")
        if pairs.shape[1]:
            hit = shapely.relate_pattern(segs[idx][pairs[0]], self.obstacles[pairs[1]], "T********")
            ok[idx[np.unique(pairs[0][hit])]] = False
        # along the workspace's own edge an obstacle may border it from inside: there the segment is on the
        # obstacle's boundary yet outside the free region; those few go to the exact test against the region
        edge = idx[ok[idx] & shapely.relate_pattern(segs[idx], self.workspace, "*1*******")]
        if len(edge):
            ok[edge] = shapely.covered_by(segs[edge], self._free)
        return ok
