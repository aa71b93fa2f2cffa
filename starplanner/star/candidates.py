"""PA candidates (stage 3): the shortest straight-line path first, then the next shortest.

PA: the shortest straight-line path first, then (where PS does not fit: fillets overlapping on a short
segment, or an arc clipping another obstacle) the next shortest by Yen's k shortest paths, up to `k_paths`.
`dijkstra` (the planner `star`): the optimum from lazy A* over the reduced visibility graph without building
it; the graph is built only if a longer candidate is needed. `taha` (`star-paper`): Taha's algorithm as
printed on appendix I's matrix, checked against the exact search (`PASearch`, `PASource`).

"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from starplanner.planner import NEVER, Termination
from starplanner.star.offset import OffsetEnvironment
from starplanner.star.shortest import (
    MAX_HEAP_ENTRIES,
    ShortestPath,
    dijkstra,
    k_shortest,
    lazy_visibility_astar,
    taha,
    unreal_distance,
)
from starplanner.star.visibility import (
    MAX_GRAPH_EDGES,
    Corners,
    GraphTooLarge,
    SegmentTester,
    VisibilityGraph,
    connect,
    corner_graph,
    free_corners,
    paper_graph,
)


class CornerSource:
    """The free region's corners; the corner-to-corner visibility graph is built on first use only."""

    def __init__(self, env: OffsetEnvironment, reduced: bool):
        self.env, self.reduced = env, reduced
        c = free_corners(env.free)
        keep = c.bendable
        self.corners = Corners(c.xy[keep], c.prev[keep], c.next[keep], c.bendable[keep])
        self._graph = None
        self.tester = SegmentTester(env.free, env.workspace) if not env.workspace.is_empty else None
        self._exact: dict = {}

    def exact_pa(self, start: tuple[float, float], goal: tuple[float, float], stop: Termination = NEVER):
        """Lazy A* (the exact shortest PA) from start to goal: (path, its points, stats). A found path is kept,
        so a caller that ranked a route by its PA and then runs the pipeline on the same corners pays once."""
        key = (start, goal)
        if key not in self._exact:
            sp, nodes, stats = lazy_visibility_astar(self.env.free, self.corners, start, goal, tester=self.tester,
                                                     stop=stop)
            if not sp.found:
                return sp, nodes, stats
            self._exact[key] = (sp, nodes, stats)
        sp, nodes, stats = self._exact[key]
        return sp, nodes, dict(stats)

    @property
    def graph(self):
        if self._graph is None:
            self._graph = corner_graph(self.env.free, self.reduced)
        return self._graph

    def graph_within(self, stop: Termination = NEVER):
        """The corner graph, built before `stop` or None (kept once built); GraphTooLarge past MAX_GRAPH_EDGES."""
        if self._graph is None:
            self._graph = corner_graph(self.env.free, self.reduced, stop, MAX_GRAPH_EDGES)
        return self._graph


@dataclass(frozen=True)
class PACandidate:
    """One PA: the path (node indices) and its points."""

    path: ShortestPath
    points: np.ndarray


class PASource(Enum):
    """Where the PA came from. `star` (search `dijkstra`): always `exact`. `star-paper` (search `taha`):
    `taha` where Taha's algorithm as printed found the shortest path; otherwise the exact search took over,
    and the artefacts say so: `taha-longer-than-shortest` (Taha's path was longer) or
    `exact-after-taha-failed` (Taha found no path although one exists)."""

    EXACT = "exact"
    TAHA = "taha"
    TAHA_LONGER = "taha-longer-than-shortest"
    TAHA_FAILED = "exact-after-taha-failed"


#: appendix I's matrix is K x K over every offset vertex: beyond this many nodes `star-paper` refuses
#: (one visibility test per pair: 2000 nodes are 2 million segments) rather than run out of time or memory
MAX_PAPER_NODES = 2000


class TooLarge(Exception):
    pass


@dataclass
class PASearch:
    """PA candidates for one start and goal, shortest first, and what the search found out on the way
    (kept here, copied into the artefacts by the pipeline). Ask for `first()`, then `rest()` only if the
    first ones cannot be used: the longer candidates need the corner graph.

    `dijkstra`: lazy A* over the reduced visibility graph gives the optimum without building it (with
    `reduced=False`, Dijkstra on the full graph). `taha`: Taha's algorithm as printed on M of eq. A2 in
    appendix I's numbering (start = 1, each offset polygon's vertices clockwise polygon by polygon,
    target = K; `visibility.paper_graph`), blocked pairs at the "very high unreal distance"
    (`shortest.unreal_distance`), checked against the exact search: where Taha finds no path or a longer
    one, the exact one is PA and `source` says so. `tol` (m) decides "longer"; the pipeline sets it from
    the vehicle (1e-9 R). The longer candidates (Yen) come from the reduced visibility graph either way."""

    corners: CornerSource
    start: tuple[float, float]
    goal: tuple[float, float]
    search: str
    k: int
    stop: Termination = NEVER
    tol: float = 1e-9
    graph: VisibilityGraph | None = None
    paper_graph: VisibilityGraph | None = None
    stats_lazy: dict = field(default_factory=dict)
    taha_gap: float = 0.0
    source: PASource | None = None
    notes: list[str] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    _first: list[PACandidate] = field(default_factory=list)

    def __post_init__(self):
        if self.search not in ("dijkstra", "taha"):
            raise ValueError(f"unknown search {self.search!r} (dijkstra or taha)")

    def _time(self, key: str, t0: float) -> None:
        self.timings[key] = self.timings.get(key, 0.0) + time.perf_counter() - t0

    def first(self) -> list[PACandidate]:
        """The shortest PA (by the chosen search), or none. Raises `TooLarge` where appendix I's matrix
        would exceed `MAX_PAPER_NODES`."""
        if self.search == "taha":
            self._paper_size()  # before any search: refused at once
        best = self._exact()
        if self.search == "dijkstra":
            self.source = PASource.EXACT if best is not None else None
            self._first = [best] if best is not None else []
            return list(self._first)
        t = time.perf_counter()
        env = self.corners.env
        got = paper_graph(env, self.start, self.goal, self.stop)
        self._time("graph", t)
        if got is None:
            return []  # the deadline passed (the pipeline says so)
        g, _owner = got
        self.paper_graph = g
        t = time.perf_counter()
        M, unreal = unreal_distance(g.matrix())
        found = taha(M, "paper", unreal, stop=self.stop)
        self._time("search", t)
        if self.stop():
            return []
        exact_len = best.path.length if best is not None else math.inf
        self.taha_gap = (found.length if found.found else math.inf) - exact_len if best is not None else 0.0
        if found.found and (best is None or found.length <= exact_len + self.tol):
            self.source = PASource.TAHA
            self._first = [PACandidate(found, g.nodes[list(found.nodes)])]
        elif best is not None:
            self.source = PASource.TAHA_LONGER if found.found else PASource.TAHA_FAILED
            what = (f"a PA {self.taha_gap:.4g} m longer than the shortest" if found.found
                    else "no PA although one exists")
            self.notes.append(f"Taha's algorithm (as printed, appendix I's numbering) gave {what}; "
                              "the exact shortest path is used")
            self._first = [best]
        return list(self._first)

    def _paper_size(self) -> None:
        """TooLarge where appendix I's matrix would have more than MAX_PAPER_NODES nodes."""
        K = 2 + sum(len(op.polygon.exterior.coords) - 1 for op in self.corners.env.polygons)
        if K > MAX_PAPER_NODES:
            raise TooLarge(f"appendix I's matrix would be {K} x {K} (more than {MAX_PAPER_NODES} nodes): "
                           "too large for Taha's algorithm as printed; the planner star searches such maps")

    def _exact(self) -> PACandidate | None:
        """The exact shortest PA: lazy A* without building the graph, or Dijkstra on the full graph."""
        if not self.corners.reduced:
            graph = self._graph()
            if graph is None:
                if self.stop():
                    return None
                raise TooLarge(self.notes[-1])
            t = time.perf_counter()
            sp = dijkstra(graph.adjacency(), graph.start, graph.goal)
            self._time("search", t)
            return PACandidate(sp, graph.nodes[list(sp.nodes)]) if sp.found else None
        t = time.perf_counter()
        sp, nodes, stats = self.corners.exact_pa(self.start, self.goal, self.stop)
        self._time("search", t)
        self.stats_lazy = stats
        if stats.get("too_large"):
            raise TooLarge(f"the visibility search among {len(nodes) - 2} corners needs more than "
                           f"{MAX_HEAP_ENTRIES:,} heap entries (its memory cap)")
        return PACandidate(sp, nodes[list(sp.nodes)]) if sp.found else None

    def _graph(self) -> VisibilityGraph | None:
        """The corner graph with start and goal joined: None when the deadline passed first, or when it is too
        large to hold (a note says so)."""
        if self.graph is None:
            t = time.perf_counter()
            try:
                cg = self.corners.graph_within(self.stop)
            except GraphTooLarge as exc:
                self.notes.append(f"no longer PA candidates: {exc} (MAX_GRAPH_EDGES)")
                cg = None
            if cg is not None:
                self.graph = connect(cg, self.start, self.goal)
            self._time("graph", t)
        return self.graph

    def rest(self) -> list[PACandidate]:
        """The longer candidates after `first()` (Yen's k shortest paths), without the first ones."""
        if not self._first or self.k <= 1:
            return []
        graph = self._graph()
        if graph is None:
            return []
        t = time.perf_counter()
        paths = k_shortest(graph.adjacency(), graph.start, graph.goal, self.k, self.stop)
        self._time("search", t)
        out = []
        for p in paths:
            pts = graph.nodes[list(p.nodes)]
            if not any(_same(pts, c.points, self.tol) for c in self._first):
                out.append(PACandidate(p, pts))
        return out[: self.k - len(self._first)]


def _same(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= tol))
