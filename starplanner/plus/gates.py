"""Gates: poses on a gap's axis, where a guide passes a place too narrow for the body to turn in.

A guide planned for a disc narrower than the body (star-plus's half-width levels) runs through gaps the body fits
only when it is aligned with them: its own poses there point along the guide, which may cross the gap at an
angle, and no exact connection between them is free. Wherever the guide's tracking point comes closer to an
obstacle (or the bounds) than the body's circumradius d (so the body cannot rotate freely there), `gate_nodes`
finds the gap: the nearest obstacle point q1, the first obstacle point q2 on the far side along the ray from q1
through the guide's point (within 2 d), the gap's centre between them and its axis perpendicular to q1 -> q2,
oriented along the guide. It returns poses on that axis, before, at and after the narrowest point (by the
narrow stretch's length along the guide and how far the body reaches ahead of and behind its tracking point,
and half a turning radius more; the pose at the gap puts the body's middle there), each with the axis heading
(and the opposite one for a vehicle that reverses, where asked), free for the footprint.
The shortening DAG (`shortcut.Extra.gates`) then joins them by exact connections: align, pass, leave.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from starplanner.collision import CollisionChecker
from starplanner.geometry import Pose, wrap_angle
from starplanner.path import Path
from starplanner.plus.shortcut import GuideNode

MAX_SAMPLES = 4000  # points of the guide examined at most (a spacing of a quarter width, coarser on long guides)
MAX_GAPS = 6  # narrow stretches given gates at most (the narrowest)


def _obstacles(checker: CollisionChecker):
    """The obstacles and the bounds' outline as one geometry to measure clearance to."""
    xmin, ymin, xmax, ymax = checker.world.bounds
    walls = shapely.box(xmin, ymin, xmax, ymax).exterior
    obs = list(checker.world.obstacles)
    return shapely.union_all([walls, *[o.boundary for o in obs]]) if obs else walls


def _stretches(narrow: np.ndarray) -> list[tuple[int, int]]:
    """Index ranges [a, b] of the runs of True in `narrow`."""
    out, a = [], None
    for k, flag in enumerate(narrow):
        if flag and a is None:
            a = k
        elif not flag and a is not None:
            out.append((a, k - 1))
            a = None
    if a is not None:
        out.append((a, len(narrow) - 1))
    return out


def _gap(p: np.ndarray, heading: float, edges, reach: float):
    """(centre, axis heading) of the gap around point p, or None where p is not by an obstacle."""
    q1 = np.asarray(shapely.shortest_line(shapely.Point(p), edges).coords[1])
    v = p - q1
    dist = math.hypot(*v)
    if dist < 1e-12:
        return None
    v = v / dist
    ray = shapely.LineString([q1 + 1e-9 * v, q1 + reach * v])
    hits = shapely.intersection(ray, edges)
    centre = p
    if not hits.is_empty:
        pts = shapely.get_coordinates(hits)
        d = np.hypot(*(pts - q1).T)
        q2 = pts[int(np.argmin(d))]
        centre = 0.5 * (q1 + q2)
    axis = math.atan2(v[1], v[0]) + math.pi / 2
    if abs(wrap_angle(axis - heading)) > math.pi / 2:
        axis += math.pi
    return centre, wrap_angle(axis)


def gate_nodes(guide: Path, checker: CollisionChecker, reverse: bool = False) -> list[GuideNode]:
    """Gate poses along `guide` (see the module's docstring), with their arc length along it.

    Parameters
    ----------
    guide : Path
        A guide (star-plus's PS or PC of some level), in the scene's frame.
    checker : CollisionChecker
        The scene's checker (its world, its vehicle).
    reverse : bool
        Also give each gate pose with the opposite heading (to pass the gap driving in reverse).

    Returns
    -------
    list of GuideNode
        Free poses, ordered by arc length; empty where the guide passes nothing narrower than the body's turn.
    """
    v = checker.vehicle
    d, R = v.circumradius, v.turning_radius
    total = guide.length
    if total <= 0:
        return []
    h = max(0.25 * v.width, total / MAX_SAMPLES)
    samples = guide.sample(h)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(samples[:, :2], axis=0).T))])
    edges = _obstacles(checker)
    shapely.prepare(edges)
    clear = shapely.distance(shapely.points(samples[:, :2]), edges)
    runs = sorted(_stretches(clear < d), key=lambda ab: float(clear[ab[0]:ab[1] + 1].min()))[:MAX_GAPS]
    poses: list[tuple[float, Pose]] = []
    for a, b in runs:
        k = a + int(np.argmin(clear[a:b + 1]))
        gap = _gap(samples[k, :2], float(samples[k, 2]), edges, 2 * d)
        if gap is None:
            continue
        centre, axis = gap
        u = np.array([math.cos(axis), math.sin(axis)])
        headings = ((axis, v.front, v.rear),) + (((wrap_angle(axis + math.pi), v.rear, v.front),) if reverse else ())
        for heading, ahead, behind in headings:  # the body reaching `ahead` along +u, `behind` along -u
            before, after = s[k] - s[a] + ahead, s[b] - s[k] + behind
            centred = 0.5 * (behind - ahead)  # the tracking point that puts the body's middle on the gap
            for t in (-(before + 0.5 * R), -before, centred, after, after + 0.5 * R):
                x, y = centre + t * u
                poses.append((float(s[k] + t), Pose(float(x), float(y), heading)))
    if not poses:
        return []
    ok = checker.poses_valid(np.array([[p.x, p.y, p.theta] for _, p in poses]))
    kept = [GuideNode(min(max(sk, 0.0), total), p) for (sk, p), good in zip(poses, ok, strict=True) if good]
    return sorted(kept, key=lambda g: g.s)
