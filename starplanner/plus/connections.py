"""How the shortening DAG (`shortcut.py`) picks the connections worth building into a node: ranked by a lower bound,
then by the exact Reeds-Shepp length, with a guess of their cusps, screened by a chord test; and how it builds them
(`python_words`, or `compiled_words`: a batch of Reeds-Shepp words in one compiled call, bit for bit the same), each
with its cost (`word_cost`) and the forward-only connection in its place where that is cheaper."""

from __future__ import annotations

import math

import numpy as np
import shapely

from starplanner import _jit
from starplanner.collision import CollisionChecker
from starplanner.collision.rows import row_primitives
from starplanner.path import Primitive, cusps_of, first_direction
from starplanner.scene import Pose
from starplanner.steering import Steer
from starplanner.steering.steer import rs_word_rows

_rank = _jit.load("starplanner.plus._rank_kernel")


def cusps_guess(a: Pose, b: Pose, arriving: int) -> int:
    """A guess, never a verdict, of the cusps a connection a -> b costs: it leaves a in the direction b lies
    in along a's heading (a cusp if the vehicle arrived at a the other way) and reaches b in the direction b
    lies in along b's heading (one more where the two differ). Used to rank words before building them."""
    dx, dy = b.x - a.x, b.y - a.y
    d0 = dx * math.cos(a.theta) + dy * math.sin(a.theta)
    d1 = dx * math.cos(b.theta) + dy * math.sin(b.theta)
    s0 = (d0 > 0) - (d0 < 0)
    s1 = (d1 > 0) - (d1 < 0)
    return int(bool(arriving and s0 and s0 != arriving)) + int(bool(s0 and s1 and s0 != s1))


def ranked_connections(j, nodes, xy, cost, steer: Steer, bound: float, m: int, stats,
                        gain: float, chords: ChordTest, guess):
    """The m predecessors i < j with the lowest cost[i] + exact length + guessed cusp cost (`guess(i)`, see
    `cusps_guess`) below `bound`: in order of the Euclidean lower bound, stopping once that bound passes the
    m-th best value. A connection must beat `bound` by at least `gain` (a guide that is already shortest there
    is not rebuilt). Of predecessors with the same value (within `gain`) only the latest is kept."""
    ok = np.flatnonzero(np.isfinite(cost[:j]))
    lb = cost[ok] + np.hypot(*(xy[ok] - xy[j]).T)
    near = lb < bound - gain  # only these can beat the guide
    ok, lb = ok[near], lb[near]
    if len(ok) > 1:
        clear = chords.clear(ok, xy, j, keep_last=bool(ok[-1] == j - 1))
        ok, lb = ok[clear], lb[clear]
    if len(ok) == 0:
        return []
    order = np.argsort(lb, kind="stable")
    best: list[tuple[float, int]] = []
    for o in order.tolist():
        b = float(lb[o])
        limit = min(bound, best[-1][0]) if len(best) >= m else bound - gain
        if b >= limit:
            break
        i = int(ok[o])
        stats.distances += 1
        e = float(cost[i]) + steer.length(nodes[i].pose, nodes[j].pose) + guess(i)
        if e < limit:
            # equal costs (within `gain`) are one connection seen from several nodes of a straight or an arc
            # it contains: keep the latest node only, so that the m words built are m different connections
            twin = next((k for k, (e2, _) in enumerate(best) if abs(e2 - e) <= gain), None)
            if twin is not None:
                if i > best[twin][1]:
                    best[twin] = (min(e, best[twin][0]), i)
                continue
            best.append((e, i))
            best.sort()
            del best[m:]
    return best


def compiled_ranking(dp, j: int, bound: float, m: int) -> list[tuple[float, int]]:
    """`ranked_connections` into node j of the DAG pass `dp` (`shortcut._Pass`) for a car that reverses, in one
    compiled call (`_rank_kernel.ranked`: the same steps, the module says what differs in how)."""
    out = np.empty((m + 1, 2))
    d = dp.chords.distance
    count, distances = _rank.ranked(j, dp.poses, dp.xy, dp.cost, dp.arrive, float(bound), m, dp.gain,
                                    float(dp.steer.radius), float(dp.opts.cusp_cost), dp.chords.ends,
                                    dp.chords.union is not None, d.edges, d.owner, out)
    dp.stats.distances += distances
    return [(float(out[k, 0]), int(out[k, 1])) for k in range(count)]


class ChordTest:
    """A ranking heuristic, never a verdict: a connection whose chord (tracking point, start to end) passes
    within the body's inner radius of an obstacle or the bounds almost always collides, so it is not even
    built. Where an end itself lies closer than that (a goal in a bay), the chord need only keep that end's
    clearance. The node's immediate predecessor is always kept (the guide's own piece never depends on this)."""

    def __init__(self, checker: CollisionChecker, xy: np.ndarray):
        v = checker.vehicle
        self.r = v.inner_radius
        self.distance = checker.obstacle_distance
        self.union = self.distance.union
        self.ends = np.full(len(xy), self.r)
        if self.union is not None:
            self.ends = np.minimum(self.r, shapely.distance(shapely.points(xy), self.union))

    def clear(self, idx: np.ndarray, xy: np.ndarray, j: int, keep_last: bool) -> np.ndarray:
        keep = np.ones(len(idx), bool)
        if self.union is None:
            return keep
        starts = xy[idx]
        need = np.minimum(self.ends[idx], self.ends[j]) * (1.0 - 1e-9)
        keep = ~self.distance.segments_near(starts, np.broadcast_to(xy[j], starts.shape), need)
        keep[-1] |= keep_last
        return keep


def word_cost(prims: list[Primitive], arriving: int, cusp_cost: float) -> float:
    """A connection's length plus `cusp_cost` per cusp, one more where it leaves in the other direction than
    the vehicle arrived (`arriving`, 0: none)."""
    length = sum(p.length for p in prims)
    d0 = first_direction(prims)
    cusps = cusps_of(prims) + (1 if arriving and d0 and d0 != arriving else 0)
    return length + cusp_cost * cusps


def compiled_words_available() -> bool:
    return _jit.enabled()


def compiled_ranking_available(steer: Steer) -> bool:
    """Whether `compiled_ranking` serves this steering: Reeds-Shepp (a car that reverses), numba on."""
    return steer.reverse and _rank is not None


def python_words(dp, chunk: list[int], j: int):
    """(cost, i, primitives) of the word from each node i of `chunk` to node j of the shortening DAG's pass `dp`
    (`shortcut._Pass`: its nodes, labels, steering), the forward-only connection in its place where that is
    cheaper (module docstring)."""
    opts, nodes, cost, arrive = dp.opts, dp.nodes, dp.cost, dp.arrive
    out = []
    for i in chunk:
        w = list(dp.steer.path(nodes[i].pose, nodes[j].pose).primitives)
        c = cost[i] + word_cost(w, arrive[i], opts.cusp_cost)
        if dp.forward is not None and c > cost[i] + word_cost(w, 0, 0.0) + dp.gain:
            w, c = forward_instead(dp.forward, nodes[i].pose, nodes[j].pose, w, c, cost[i], arrive[i],
                                    opts.cusp_cost)
        out.append((c, i, w))
    return out


def compiled_words(dp, chunk: list[int], j: int):
    """`python_words` for a car that reverses, the Reeds-Shepp words built in one compiled call
    (`steering._word_kernel.rs_words`, bit for bit `Steer.path`'s): a word is its rows until it is taken,
    the few whose cusps a forward-only connection may save excepted."""
    opts, nodes, cost, arrive = dp.opts, dp.nodes, dp.cost, dp.arrive
    b = nodes[j].pose
    built = rs_word_rows([nodes[i].pose for i in chunk], b, dp.steer.radius)
    if built is None:
        return python_words(dp, chunk, j)  # a word that does not arrive: the Python steering says why
    rows, counts, summary = built
    dp.steer.words_built += len(chunk)
    out = []
    for k, i in enumerate(chunk):
        length, cusps, d0 = float(summary[k, 0]), int(summary[k, 1]), int(summary[k, 2])
        ci, a = cost[i], arrive[i]
        c = ci + (length + opts.cusp_cost * (cusps + (1 if a and d0 and d0 != a else 0)))  # `word_cost`'s sum
        w = rows[k, :counts[k]]
        if dp.forward is not None and c > ci + length + dp.gain:
            w, c = forward_instead(dp.forward, nodes[i].pose, b, word_primitives(w), c, ci, a, opts.cusp_cost)
        out.append((c, i, w))
    return out


def word_primitives(w) -> list[Primitive]:
    """A word's primitives from its rows (`collision.rows`' form), or as they are."""
    return row_primitives(w) if isinstance(w, np.ndarray) else w


def forward_instead(forward: Steer, a: Pose, b: Pose, w, c: float, base: float, arriving: int, cusp_cost: float):
    """The forward-only connection a -> b in place of the word w (cost c) where it costs less, cusps counted."""
    lf = forward.length(a, b)
    if base + lf + (cusp_cost if arriving == -1 else 0.0) >= c:
        return w, c
    wf = list(forward.path(a, b).primitives)
    cf = base + word_cost(wf, arriving, cusp_cost)
    return (wf, cf) if cf < c else (w, c)
