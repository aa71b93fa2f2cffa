"""Candidates and their ranking: PA candidates (stage 3) and PC candidates (stages 5-6).

PA: the shortest straight-line path first, then (where PS does not fit: fillets overlapping on a short
segment, or an arc clipping another obstacle) the next shortest by Yen's k shortest paths, up to `k_paths`.
`dijkstra` (the planner `star`): the optimum from lazy A* over the reduced visibility graph without building
it; the graph is built only if a longer candidate is needed. `taha` (`star-paper`): Taha's algorithm.

PC: `Candidate` carries its ranking key (`rank_key`); `assemble.join_headings` tries them in that order.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from starplanner.path import Path
from starplanner.star.offset import OffsetEnvironment
from starplanner.star.shortest import ShortestPath, dijkstra, k_shortest, lazy_visibility_astar, taha
from starplanner.star.visibility import Corners, SegmentTester, VisibilityGraph, connect, corner_graph, free_corners

if TYPE_CHECKING:
    from starplanner.star.assemble import EndManeuver, Reversal
    from starplanner.star.reverse import Legs


class CornerSource:
    """The free region's corners; the corner-to-corner visibility graph is built on first use only."""

    def __init__(self, env: OffsetEnvironment, reduced: bool):
        self.env, self.reduced = env, reduced
        c = free_corners(env.free)
        keep = c.bendable
        self.corners = Corners(c.xy[keep], c.prev[keep], c.next[keep], c.bendable[keep])
        self._graph = None
        self.tester = SegmentTester(env.free, env.workspace) if not env.workspace.is_empty else None

    @property
    def graph(self):
        if self._graph is None:
            self._graph = corner_graph(self.env, self.reduced)
        return self._graph


@dataclass(frozen=True)
class PACandidate:
    """One PA: the path (node indices) and its points."""

    path: ShortestPath
    points: np.ndarray


@dataclass
class PASearch:
    """PA candidates for one start and goal, shortest first, and what the search found out on the way
    (kept here, copied into the artefacts by the pipeline). Ask for `first()`, then `rest()` only if the
    first ones cannot be used: the longer candidates need the full graph."""

    corners: CornerSource
    start: tuple[float, float]
    goal: tuple[float, float]
    search: str
    k: int
    deadline: float | None = None
    graph: VisibilityGraph | None = None
    stats_lazy: dict = field(default_factory=dict)
    taha_gap: float = 0.0
    notes: list[str] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    _first: tuple[int, ...] | None = None

    def __post_init__(self):
        if self.search not in ("dijkstra", "taha"):
            raise ValueError(f"unknown search {self.search!r} (dijkstra or taha)")

    def _time(self, key: str, t0: float) -> None:
        self.timings[key] = self.timings.get(key, 0.0) + time.perf_counter() - t0

    @property
    def lazy(self) -> bool:
        return self.search == "dijkstra" and self.corners.reduced

    def first(self) -> list[PACandidate]:
        """The first candidates: lazy A*'s optimum (no graph built), or, where the graph is needed anyway,
        every candidate."""
        if not self.lazy:
            return self._from_graph()
        t = time.perf_counter()
        sp, nodes, stats = lazy_visibility_astar(self.corners.env.free, self.corners.corners, self.start, self.goal,
                                                 tester=self.corners.tester)
        self._time("search", t)
        self.stats_lazy = stats
        if not sp.found:
            return []
        self._first = sp.nodes
        return [PACandidate(sp, nodes[list(sp.nodes)])]

    def rest(self) -> list[PACandidate]:
        """The longer candidates after `first()` (Yen), if there are any to ask for."""
        if not self.lazy or self._first is None or self.k <= 1:
            return []
        return self._from_graph()

    def _from_graph(self) -> list[PACandidate]:
        t = time.perf_counter()
        graph = connect(self.corners.graph, self.start, self.goal)
        self.graph = graph
        self._time("graph", t)
        t = time.perf_counter()
        adj = graph.adjacency()
        if self.search == "taha":
            first = taha(graph.matrix())
            best = dijkstra(adj, graph.start, graph.goal)
            self.taha_gap = (first.length if first.found else math.inf) - best.length if best.found else 0.0
            if self.taha_gap > 1e-9:
                self.notes.append(f"Taha's algorithm (as printed) gave a PA {self.taha_gap:.4g} m longer than the "
                                  "shortest; the next candidates come from Yen's k shortest paths")
            rest = [p for p in k_shortest(adj, graph.start, graph.goal, self.k) if p.nodes != first.nodes]
            cands = ([first] if first.found else []) + rest[: self.k - 1]
        else:
            cands = [p for p in k_shortest(adj, graph.start, graph.goal, self.k) if p.nodes != self._first]
        self._time("search", t)
        return [PACandidate(p, graph.nodes[list(p.nodes)]) for p in cands]


# -- PC candidates -----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Candidate:
    """One assembled PC, with the key it is ranked by (`rank_key`) and the order it was built in (ties)."""

    key: tuple
    order: int
    pc: Path  # as assembled from PS and the end maneuvers
    full: Path  # with the centring moves, if any
    start: EndManeuver
    goal: EndManeuver
    legs: Legs
    reversal: Reversal | None

    @property
    def order_key(self) -> tuple:
        return (self.key, self.order)


def rank_key(pc: Path, full: Path, start: EndManeuver, goal: EndManeuver, reverse: bool) -> tuple:
    """The paper's order: fewest Star maneuvers, then length, then fewest maneuvers at all (on equal length,
    an aligned end wins). With the reverse option: fewest cusps, then length, then the distance driven in
    reverse."""
    if reverse:
        back = sum(p.length for p in full.primitives if p.direction < 0)
        return (full.cusps, round(pc.length, 9), round(back, 9))
    stars = (start.kind == "star") + (goal.kind == "star")
    plain = (start.kind != "aligned") + (goal.kind != "aligned")
    return (stars, round(pc.length, 9), plain)
