"""Shortening a guide path by exact local connections (`star-plus`, beyond the paper).

A guide (the paper's PS or PC, or a path found with smaller offsets or by the end planner's search) is sampled into
poses every `step` along it plus every primitive's ends (where the start or goal faces away from the guide,
`flip` adds each inner pose with the opposite heading: the guide driven in reverse). The poses are the nodes
of a DAG in the guide's order; an edge i -> j (i < j) is either the guide's own piece between them or the
shortest Reeds-Shepp (Dubins) connection, kept only where the shared footprint sweep finds it free. The
result is the cheapest chain, cost = length + cusp_cost * (number of cusps): dynamic programming in the
guide's order, where each node's cost is final when it is reached, so every node needs only its best free
incoming edge.

That best edge is found lazily, cheapest first: candidates are ranked by the Euclidean lower bound, then by
the exact Reeds-Shepp length (OMPL, microseconds; of equal values only the latest node's), then, `batch` at a time,
by the exact cost of the built word (this project's words, cusps included); each batch is swept at once by the
shared checker (one compiled call, `CollisionChecker.rows_free`) and the cheapest free word is taken. `max_words`
words per node (one batch where the guide's own piece cannot reach the node) bound the work (then the guide's own
piece is taken, if free): with n nodes at most n * max_words words and sweeps and n^2 / 2 OMPL distances.

A built Reeds-Shepp word whose cusps cost more than the length they save is replaced by the forward-only
(Dubins) connection where that is cheaper (OMPL's Dubins length screens it first): the shortest word is not
the cheapest one once cusps are charged (a start facing away, where PC's end maneuvers loop round).

Each node keeps one best label (cost and arriving direction), so a cusp made at a node is charged to the
edge that leaves it; that keeps the DP exact for length and approximate for cusps (a label that arrives
in the other direction at a slightly higher cost is not kept).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from starplanner.collision import CollisionChecker
from starplanner.collision.rows import primitives_array
from starplanner.path import Path, Primitive, last_direction
from starplanner.planner import NEVER, Termination
from starplanner.plus.connections import (
    ChordTest,
    compiled_ranking,
    compiled_ranking_available,
    compiled_words,
    compiled_words_available,
    cusps_guess,
    python_words,
    ranked_connections,
    word_cost,
    word_primitives,
)
from starplanner.scene import Pose, wrap_angle
from starplanner.steering import Steer

FLIP_SPACING = 1.5  # node spacing along the guide, in `step`s, where the nodes have reversed twins


@dataclass(frozen=True)
class GuideNode:
    s: float  # arc length along the guide
    pose: Pose


@dataclass
class ShortcutStats:
    nodes: int = 0
    distances: int = 0  # exact OMPL lengths computed
    words: int = 0  # exact words built
    sweeps: int = 0  # collision sweeps run
    out_of_budget: bool = False


@dataclass(frozen=True)
class Extra:
    """Nodes added to a guide's DAG beside its own poses: `gates` (poses on a gap's axis, `gates.gate_nodes`,
    placed by their arc length along the guide; no edge of their own), `heads` (poses with a known free path from
    the start: the end planner's exits there, `ends.end_exits`) and `tails` (poses with a known free path to the
    goal: its exits at the goal). A head or tail is (pose, primitives)."""

    gates: tuple[GuideNode, ...] = ()
    heads: tuple[tuple[Pose, tuple[Primitive, ...]], ...] = ()
    tails: tuple[tuple[Pose, tuple[Primitive, ...]], ...] = ()

    def __add__(self, other: Extra) -> Extra:
        return Extra(self.gates + other.gates, self.heads + other.heads, self.tails + other.tails)


NO_EXTRA = Extra()


@dataclass(frozen=True)
class ShortcutOptions:
    """One DAG pass's settings (from `PlusSettings`, lengths in metres): node spacing, cusp cost, words per node,
    words swept at once, nodes per guide, and whether the guide may also be driven in reverse (`flip`)."""

    step: float  # spacing of the guide's nodes (metres)
    cusp_cost: float  # metres per cusp
    max_words: int = 24  # words built per node at most, cheapest first, `batch` swept at a time (later batches
    # only where no word of the earlier ones was free)
    batch: int = 6
    max_nodes: int = 60  # the spacing grows on long guides so that there are at most this many nodes
    flip: bool = False  # where the start or goal faces away from the guide, also the guide driven backwards (each
    # inner node with the opposite heading, `_with_flipped`): a vehicle that can reverse may follow it in reverse

    @classmethod
    def of(cls, settings, radius: float, step: float | None = None) -> ShortcutOptions:
        """The options `PlusSettings` gives for turning radius `radius` (node spacing `step` m, default its own)."""
        return cls(step=settings.step * radius if step is None else step, cusp_cost=settings.cusp_cost * radius,
                   max_words=settings.max_words, batch=settings.batch, max_nodes=settings.max_nodes,
                   flip=settings.flip)


def sample_guide(guide: Path, step: float, max_nodes: int) -> list[GuideNode]:
    """Poses along the guide every `step` (coarser on long guides) and at every primitive's ends."""
    total = guide.length
    step = max(step, total / max(1, max_nodes - 1))
    out: list[GuideNode] = []
    s0 = 0.0
    for p in guide.primitives:
        n = max(1, math.ceil(p.length / step - 1e-9))
        ts = np.linspace(0.0, p.length, n + 1)
        poses = p.pose_at(ts)
        for t, (x, y, th) in zip(ts, poses, strict=True):
            node = GuideNode(s0 + float(t), Pose(float(x), float(y), float(th)))
            if out and abs(out[-1].s - node.s) < 1e-12 and out[-1].pose.distance(node.pose) < 1e-12 \
                    and out[-1].pose.heading_error(node.pose) < 1e-12:
                continue
            out.append(node)
        s0 += p.length
    return out


def guide_pieces(guide: Path, nodes: list[GuideNode]) -> list[list[Primitive]]:
    """The guide's primitives between consecutive nodes (piece k runs from node k to node k + 1), cut exactly
    in one pass along the guide."""
    out: list[list[Primitive]] = [[] for _ in range(max(0, len(nodes) - 1))]
    cuts = [nd.s for nd in nodes]
    k, s0 = 0, 0.0
    for p in guide.primitives:
        while k < len(out) and cuts[k] < s0 + p.length - 1e-12:
            a, b = max(cuts[k] - s0, 0.0), min(cuts[k + 1] - s0, p.length)
            if b > a + 1e-12:
                x, y, th = p.pose_at(a)
                out[k].append(Primitive(Pose(float(x), float(y), float(th)), float(b - a), p.curvature,
                                        p.direction))
            if cuts[k + 1] <= s0 + p.length + 1e-12:
                k += 1
            else:
                break
        s0 += p.length
    return out


def _guide_graph(guide: Path, start: Pose, goal: Pose, steer: Steer, opts: ShortcutOptions, guide_free: bool,
                 extra: Extra):
    """The DAG's nodes (the guide's poses, with reversed twins where `flip` applies, and the `extra` nodes) and,
    per node, the fixed edges into it: (predecessor, primitives, known free) for the guide's own pieces and the
    exits' paths."""
    nodes = sample_guide(guide, opts.step, opts.max_nodes)
    flip = opts.flip and steer.reverse and len(nodes) > 2 and _faces_away([GuideNode(0.0, start), *nodes[1:-1],
                                                                          GuideNode(guide.length, goal)])
    if flip:  # every node gets a twin: nodes FLIP_SPACING times as far apart keep the pass's work about the same
        nodes = sample_guide(guide, FLIP_SPACING * opts.step, opts.max_nodes // 2)
    if len(nodes) < 2:
        nodes = [GuideNode(0.0, start), GuideNode(guide.length, goal)]
    nodes[0] = GuideNode(nodes[0].s, start)
    nodes[-1] = GuideNode(nodes[-1].s, goal)
    pieces = guide_pieces(guide, nodes)
    k_max = (1.0 + 1e-9) / steer.radius  # a guide planned for a smaller radius gives no pieces we may drive
    # a piece serves only where it runs, without a jump, from its first node's pose to its second's: a guide that
    # starts (ends) with another heading than the start's (goal's) gives no first (last) piece, and a PA
    # polyline's vertex, two nodes at one point with two headings, gives an empty piece that must not join them
    usable = [bool(piece) and all(abs(p.curvature) <= k_max for p in piece) and _continuous(piece)
              and _joins(piece, nodes[k].pose, nodes[k + 1].pose, steer.radius) for k, piece in enumerate(pieces)]
    # own[j]: the node the guide's piece into j leaves (-1: none)
    own = list(range(-1, len(nodes) - 1))
    if flip and len(nodes) > 2:
        nodes, pieces, usable, own = _with_flipped(nodes, pieces, usable)
    fixed = [[] if own[j] < 0 or not usable[j - 1] else [(own[j], pieces[j - 1], guide_free)]
             for j in range(len(nodes))]
    return _with_extra(nodes, fixed, extra)


def _continuous(prims: list[Primitive]) -> bool:
    """Whether consecutive primitives join without a jump of position or heading (a PA polyline's do not: such a
    guide gives poses, never pieces)."""
    tol = 1e-9
    for a, b in zip(prims, prims[1:], strict=False):
        e = a.end
        if e.distance(b.start) > tol * max(1.0, a.length) or e.heading_error(b.start) > tol:
            return False
    return True


def _joins(piece: list[Primitive], a: Pose, b: Pose, radius: float) -> bool:
    """Whether the piece starts at pose a and ends at pose b (position to 1e-9 R, heading to 1e-9 rad)."""
    tol = 1e-9 * radius
    s, e = piece[0].start, piece[-1].end
    return s.distance(a) <= tol and s.heading_error(a) <= 1e-9 and e.distance(b) <= tol and e.heading_error(b) <= 1e-9


def _with_extra(nodes: list[GuideNode], fixed: list[list], extra: Extra):
    """The nodes with the extra ones inserted (heads right after the start, gates by arc length, tails right
    before the goal) and the fixed edges renumbered, the heads' from the start and the tails' into the goal."""
    if not (extra.gates or extra.heads or extra.tails):
        return nodes, fixed
    tagged = [(0, -1.0, 0, k) for k in range(1)]  # (rank, s, order, index): the start first
    tagged += [(1, 0.0, i, ("head", i)) for i in range(len(extra.heads))]
    tagged += [(2, nd.s, 2 * k + 1, k) for k, nd in enumerate(nodes[1:-1], start=1)]
    end = nodes[-1].s
    tagged += [(2, min(max(g.s, 0.0), end), 2 * i + 2, ("gate", i)) for i, g in enumerate(extra.gates)]
    tagged += [(3, 0.0, i, ("tail", i)) for i in range(len(extra.tails))]
    tagged += [(4, 0.0, 0, len(nodes) - 1)]
    tagged.sort(key=lambda t: t[:3])
    where = {key: j for j, (*_, key) in enumerate(tagged)}
    out_nodes, out_fixed = [], []
    for *_, key in tagged:
        if isinstance(key, int):
            out_nodes.append(nodes[key])
            out_fixed.append([(where[i], prims, known) for i, prims, known in fixed[key]])
        elif key[0] == "head":
            pose, prims = extra.heads[key[1]]
            out_nodes.append(GuideNode(0.0, pose))
            out_fixed.append([(0, list(prims), True)])
        elif key[0] == "gate":
            out_nodes.append(extra.gates[key[1]])
            out_fixed.append([])
        else:
            out_nodes.append(GuideNode(end, extra.tails[key[1]][0]))
            out_fixed.append([])
    goal = len(out_nodes) - 1
    out_fixed[goal] += [(where[("tail", i)], list(prims), True) for i, (_, prims) in enumerate(extra.tails)]
    return out_nodes, out_fixed


def _chain(back, n: int, start: Pose) -> Path:
    """The chain of pieces the DP's back pointers give from node n - 1 back to node 0, in driving order."""
    chain: list[list[Primitive]] = []
    j = n - 1
    while j > 0:
        i, prims = back[j]
        chain.append(prims)
        j = i
    prims = [p for piece in reversed(chain) for p in piece if p.length > 0]
    return Path(prims or [Primitive(start, 0.0)])


def shortcut(guide: Path, start: Pose, goal: Pose, checker: CollisionChecker, steer: Steer,
             opts: ShortcutOptions, guide_free: bool, extra: Extra = NO_EXTRA, stop: Termination = NEVER
             ) -> tuple[Path | None, ShortcutStats]:
    """The cheapest chain of free guide pieces and exact connections from start to goal (see the module).

    `guide_free`: the guide is known to pass the shared sweep (its pieces need no check). The guide must run
    from `start`'s point to `goal`'s (its first and last nodes are replaced by them exactly); where its heading
    there is another (PS, planned without the end headings), its first (last) piece is not used, only exact
    connections from the start (to the goal). `extra`: more nodes (gates, the end planner's exits; `Extra`).
    Past `stop` only fixed edges count (the guide's own pieces, the exits' paths). None when no chain is free.
    """
    stats = ShortcutStats()
    nodes, fixed = _guide_graph(guide, start, goal, steer, opts, guide_free, extra)
    n = len(nodes)
    stats.nodes = n
    xy = np.array([[nd.pose.x, nd.pose.y] for nd in nodes])
    cost = np.full(n, np.inf)
    arrive = np.zeros(n, dtype=np.int64)  # the direction each node is reached in (0: not yet, or standing)
    back: list[tuple[int, list[Primitive]] | None] = [None] * n
    cost[0] = 0.0
    dp = _Pass(checker, steer, opts, stats, nodes, xy, cost, arrive, back, stop)
    for j in range(1, n):
        dp.node(j, fixed[j])
    if not math.isfinite(cost[-1]):
        return None, stats
    return _chain(back, n, start), stats


@dataclass
class _Pass:
    """One DP pass over the DAG: what every node's step shares."""

    checker: CollisionChecker
    steer: Steer
    opts: ShortcutOptions
    stats: ShortcutStats
    nodes: list[GuideNode]
    xy: np.ndarray
    cost: np.ndarray
    arrive: np.ndarray
    back: list
    stop: Termination

    def __post_init__(self) -> None:
        v = self.checker.vehicle
        self.gain = 1e-4 * v.turning_radius  # smaller gains are not worth a word and a sweep
        self.chords = ChordTest(self.checker, self.xy)
        self.poses = np.array([[nd.pose.x, nd.pose.y, nd.pose.theta] for nd in self.nodes], dtype=float)
        self.compiled = compiled_ranking_available(self.steer)
        # the shortest word may buy length with cusps that cost more than they save: the forward-only (Dubins)
        # connection is then the cheaper one (what PC's end maneuvers give a start facing the wrong way)
        self.forward = Steer(self.steer.radius, reverse=False) if self.steer.reverse and self.opts.cusp_cost > 0 \
            else None

    def node(self, j: int, fixed: list) -> None:
        """Node j's best incoming edge: a word that beats its fixed edges (the guide's piece, an exit's path)
        and is free, else the cheapest free fixed edge."""
        opts, cost, arrive, stats = self.opts, self.cost, self.arrive, self.stats
        over = self.stop()
        stats.out_of_budget |= over
        options = sorted(((cost[i] + word_cost(prims, arrive[i], opts.cusp_cost), i, prims, known)
                          for i, prims, known in fixed if math.isfinite(cost[i])), key=lambda t: (t[0], t[1]))
        bound = options[0][0] if options else math.inf
        if not over and self._word(j, bound, math.isfinite(bound) or j == len(self.nodes) - 1):
            return
        for c, i, prims, known in options:
            if not prims or known or _free(self.checker, prims, stats):
                _take(j, i, prims, c, cost, arrive, self.back)
                return

    def _word(self, j: int, bound: float, full: bool) -> bool:
        """Take the cheapest free word into j that beats `bound`; whether one was taken. A node no fixed edge
        reaches gets one batch of words (`full` False), the goal excepted: the further batches are for beating an
        edge it has."""
        opts, nodes, cost, arrive, stats = self.opts, self.nodes, self.cost, self.arrive, self.stats
        batch = opts.batch
        m_words = opts.max_words if full else batch
        if self.compiled:
            ranked = compiled_ranking(self, j, bound, m_words)
        else:
            ranked = ranked_connections(j, nodes, self.xy, cost, self.steer, bound, m_words, stats, self.gain,
                                        self.chords, lambda i, pj=nodes[j].pose: opts.cusp_cost * cusps_guess(
                                            nodes[i].pose, pj, arrive[i]))
        words_of = compiled_words if self.steer.reverse and compiled_words_available() else python_words
        for k in range(0, len(ranked), batch):  # cheapest first, a batch of words at a time
            chunk = [i for _exact, i in ranked[k:k + batch]]
            stats.words += len(chunk)
            words = [(c, i, w) for c, i, w in words_of(self, chunk, j) if c < bound - self.gain]
            if not words:
                continue
            words.sort(key=lambda t: (t[0], t[1]))
            stats.sweeps += len(words)
            free = self.checker.rows_free([w if isinstance(w, np.ndarray) else primitives_array(Path(w))
                                           for _, _, w in words])  # one compiled call for the batch
            for (c, i, w), ok in zip(words, free, strict=True):
                if ok:
                    _take(j, i, word_primitives(w), c, cost, arrive, self.back)
                    return True
        return False


def _faces_away(nodes: list[GuideNode]) -> bool:
    """The start's heading more than a right angle from the guide's at the next node, or the goal's from the
    guide's at the node before it: the guide is then likely best driven (partly) in reverse."""
    return nodes[0].pose.heading_error(nodes[1].pose) > 0.5 * math.pi or \
        nodes[-1].pose.heading_error(nodes[-2].pose) > 0.5 * math.pi


def _flipped(p: Primitive) -> Primitive:
    """The same trace driven the other way round: heading + pi, curvature and direction negated."""
    return Primitive(Pose(p.start.x, p.start.y, wrap_angle(p.start.theta + math.pi)), p.length, -p.curvature,
                     -p.direction)


def _with_flipped(nodes, pieces, usable):
    """Every inner node k followed by its twin k' with the opposite heading; the twins are joined by the
    guide's pieces driven in reverse ((k-1)' -> k'), the start and goal stay single. Pieces, their usability
    and own predecessors renumbered as in `_with_extra`."""
    n = len(nodes)
    out = [nodes[0]]
    for nd in nodes[1:-1]:
        out += [nd, GuideNode(nd.s, Pose(nd.pose.x, nd.pose.y, wrap_angle(nd.pose.theta + math.pi)))]
    out.append(nodes[-1])
    m = len(out)
    own = [-1] * m
    new_pieces: list[list[Primitive]] = [[] for _ in range(m - 1)]
    new_usable = [False] * (m - 1)
    fwd = [0] + [2 * k - 1 for k in range(1, n - 1)] + [m - 1]  # guide node k -> its index
    for k in range(1, n):
        j = fwd[k]
        own[j] = fwd[k - 1]
        new_pieces[j - 1], new_usable[j - 1] = pieces[k - 1], usable[k - 1]
    for k in range(2, n - 1):  # the twins' chain: (k-1)' -> k'
        j = 2 * k
        own[j] = 2 * (k - 1)
        new_pieces[j - 1], new_usable[j - 1] = [_flipped(p) for p in pieces[k - 1]], usable[k - 1]
    return out, new_pieces, new_usable, own


def _free(checker: CollisionChecker, prims: list[Primitive], stats: ShortcutStats) -> bool:
    stats.sweeps += 1
    return checker.first_collision(Path(prims)) is None


def _take(j, i, prims, key, cost, arrive, back) -> None:
    cost[j] = key
    back[j] = (i, prims)
    d = last_direction(prims)
    arrive[j] = d if d else arrive[i]
