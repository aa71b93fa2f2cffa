"""How the shortening DAG (`shortcut.py`) picks the connections worth building into a node: ranked by a lower bound,
then by the exact Reeds-Shepp length, with a guess of their cusps, screened by a chord test."""

from __future__ import annotations

import math

import numpy as np
import shapely

from starplanner.collision import CollisionChecker
from starplanner.scene import Pose
from starplanner.steering import Steer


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
