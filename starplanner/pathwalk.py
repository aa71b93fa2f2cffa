"""Poses against primitives: where each pose lies along the path, and whether the poses walk it in order.

`check` (`starplanner.pathcheck`) holds a path file's poses to its primitives: every pose on the curve (within
the position tolerance, with the curve's heading and driving direction there), their arc lengths along the
path non-decreasing, consecutive poses at most the file's `step` apart along it (on an arc of curvature k also
at most `arc_max_turn_rad / |k|`, where the file gives that bound), from the path's start to its end.

`walk_problems` does it in three steps, each bounded:
1. candidates: for every pose the primitives whose bounding box (grown by the tolerance) holds it, found with
   an STRtree in chunks of poses, at most MAX_POSE_PAIRS pose-primitive pairs in all (and at most
   MAX_POSE_MATCHES of them matches, so the walk's memory is bounded too);
2. projection: the nearest point of each candidate primitive to its pose, by a formula with no 1/k (the
   position angle about the centre as atan2(k u, 1 - k v) in the primitive's frame), so the slightest arcs are
   as exact as lines; where it lies within the tolerances the primitive is a match, at arc length s;
3. the walk: from s = 0, each pose takes the smallest matching s not behind the previous pose's (an arc
   turning more than once offers every turn); a pose with no match is off the curve, one whose matches are
   all behind is out of order, and a step along the path longer than the spacing allows is a gap.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

import numpy as np
import shapely

from starplanner.path import Path, Primitive

MAX_POSE_PAIRS = 20_000_000  # pose-primitive candidate pairs examined at most (about 10 s on two busy cores)
#: matches kept at most: 4 per pose of the largest file `plan` writes (the walk reads them as Python numbers,
#: about 100 bytes each); thousands of zero-length primitives at one spot match every pose there
MAX_POSE_MATCHES = 4_000_000
_PAIR_CHUNK = 200_000  # pairs per chunk: about 50 MB of temporaries
_SPACING_RTOL = 1e-9  # relative rounding allowed on a spacing bound


@dataclass(frozen=True)
class Tolerances:
    """Position (m) and heading (rad) tolerances of a pose on the curve, and `along` (m): the rounding allowed
    on arc lengths (order and spacing)."""

    position: float
    heading: float
    along: float


def spacing_bounds(prims, step: float, max_turn: float | None) -> np.ndarray:
    """Per primitive, the most arc length allowed between consecutive poses on it: `step`, on an arc also
    `max_turn / |k|` where given; inf on a primitive of length 0 (it holds no interval)."""
    k = np.abs(np.array([p.curvature for p in prims], dtype=float))
    out = np.full(len(prims), float(step))
    if max_turn is not None:
        with np.errstate(divide="ignore"):
            out = np.minimum(out, np.where(k > 0, max_turn / np.where(k > 0, k, 1.0), np.inf))
    out[np.array([p.length == 0 for p in prims], dtype=bool)] = np.inf
    return out


def _arrays(prims) -> dict[str, np.ndarray]:
    a = np.array([(p.start.x, p.start.y, p.start.theta, p.length, p.curvature, p.direction) for p in prims],
                 dtype=float).reshape(-1, 6)
    return dict(zip(("x0", "y0", "th0", "L", "k", "s"), a.T, strict=True))


def _boxes(prims, grow: float) -> np.ndarray:
    """Boxes (m, 4) holding each primitive grown by `grow`: a line's ends; an arc within half its length of its
    midpoint and within its radius of its centre (both hold, the smaller box is kept)."""
    out = np.empty((len(prims), 4))
    for i, p in enumerate(prims):
        e = p.end
        if not p.is_arc:
            out[i] = (min(p.start.x, e.x), min(p.start.y, e.y), max(p.start.x, e.x), max(p.start.y, e.y))
        else:
            mx, my, _ = p.pose_at(0.5 * p.length)
            h = 0.5 * p.length
            box = [mx - h, my - h, mx + h, my + h]
            r = 1.0 / abs(p.curvature)
            if r < h:
                cx, cy = p.centre
                box = [max(box[0], cx - r), max(box[1], cy - r), min(box[2], cx + r), min(box[3], cy + r)]
            out[i] = box
    out[:, :2] -= grow
    out[:, 2:] += grow
    return out


def _project(pr: dict[str, np.ndarray], j: np.ndarray, poses: np.ndarray) -> tuple[np.ndarray, ...]:
    """For pairs (pose row, primitive j): the nearest point's distance t along the primitive, the distance to
    it, the heading error there, and the primitive's period in t (2 pi / |k| where the arc turns a full turn
    or more, else inf: t is then its first turn's)."""
    x0, y0, th0, L, k, s = (pr[key][j] for key in ("x0", "y0", "th0", "L", "k", "s"))
    px, py, pth = poses[:, 0], poses[:, 1], poses[:, 2]
    mu = th0 + np.where(s < 0, math.pi, 0.0)  # direction of motion at the start
    dx, dy = px - x0, py - y0
    u = dx * np.cos(mu) + dy * np.sin(mu)
    kappa = s * k  # the motion direction turns at kappa per metre
    v = (np.cos(mu) * dy - np.sin(mu) * dx) * np.where(kappa < 0, -1.0, 1.0)
    ka = np.abs(kappa)
    span = ka * L
    arc = span > 1e-150  # below, the arc is its tangent line to far below any float's resolution
    ka1 = np.where(arc, ka, 1.0)
    psi = np.mod(np.arctan2(ka * u, 1.0 - ka * v), 2 * math.pi)  # position angle about the centre, from start
    beyond = arc & (span < 2 * math.pi) & (psi > span)  # past the arc's end: its nearer end
    end_t = np.where(psi - span < 2 * math.pi - psi, L, 0.0)
    t = np.where(arc, np.where(beyond, end_t, np.minimum(psi / ka1, L)), np.clip(u, 0.0, L))
    half = 0.5 * (kappa * t)
    nz = half != 0
    chord = s * t * np.where(nz, np.sin(half) / np.where(nz, half, 1.0), 1.0)
    qx, qy = x0 + chord * np.cos(th0 + half), y0 + chord * np.sin(th0 + half)
    dist = np.hypot(px - qx, py - qy)
    herr = np.abs((pth - (th0 + 2.0 * half) + math.pi) % (2 * math.pi) - math.pi)
    period = np.where(arc & (span >= 2 * math.pi), 2 * math.pi / ka1, np.inf)
    return t, dist, herr, period


@dataclass
class Matches:
    """Per pose (CSR: `start[i]:start[i + 1]`), the matching primitives, the arc length along the path of the
    match and the period of a looping arc (inf otherwise)."""

    start: np.ndarray
    prim: np.ndarray
    s: np.ndarray
    period: np.ndarray
    problem: str | None = None

    def __post_init__(self) -> None:  # plain lists for the walk, which reads them one by one
        self.s_list, self.period_list = self.s.tolist(), self.period.tolist()
        self.prim_list = [int(j) for j in self.prim.tolist()]


def locate(prims, poses: np.ndarray, tol: Tolerances) -> Matches:
    """Every primitive on which each pose lies (position, heading and, with a fourth column, direction)."""
    n, m = len(poses), len(prims)
    pr = _arrays(prims)
    cum = np.concatenate([[0.0], np.cumsum(pr["L"])])[:-1]
    tree = shapely.STRtree(shapely.box(*_boxes(prims, tol.position).T))
    pts = shapely.points(poses[:, :2])
    chunk = max(1, _PAIR_CHUNK // max(m, 1))
    got_i, got_j, got_s, got_p = [], [], [], []
    pairs = matched = 0
    for i0 in range(0, n, chunk):
        i, j = tree.query(pts[i0:i0 + chunk], predicate="intersects")
        pairs += len(i)
        if pairs > MAX_POSE_PAIRS:
            return Matches(np.zeros(n + 1, int), *(np.zeros(0),) * 3,
                           problem=f"{n} poses against {m} primitives are too many pairs to compare "
                                   f"(cap {MAX_POSE_PAIRS:,})")
        i = i + i0
        t, dist, herr, period = _project(pr, j, poses[i])
        ok = (dist <= tol.position) & (herr <= tol.heading)
        if poses.shape[1] == 4:
            ok &= pr["s"][j] == poses[i, 3]
        got_i.append(i[ok])
        got_j.append(j[ok])
        got_s.append(cum[j[ok]] + t[ok])
        got_p.append(period[ok])
        matched += int(ok.sum())
        if matched > MAX_POSE_MATCHES:
            return Matches(np.zeros(n + 1, int), *(np.zeros(0),) * 3,
                           problem=f"{n} poses against {m} primitives give more than {MAX_POSE_MATCHES:,} matches (a "
                                   "pose on a primitive's curve): too many to walk")
    i, j, s, p = (np.concatenate(a) if a else np.zeros(0) for a in (got_i, got_j, got_s, got_p))
    order = np.lexsort((s, i))
    i, j, s, p = i[order], j[order].astype(int), s[order], p[order]
    start = np.searchsorted(i, np.arange(n + 1))
    return Matches(start, j, s, p)


@dataclass
class _Count:
    n: int = 0
    first: int = -1
    detail: str = ""

    def add(self, i: int, detail: str = "") -> None:
        if self.n == 0:
            self.first, self.detail = i, detail
        self.n += 1


@dataclass
class WalkReport:
    off: _Count = field(default_factory=_Count)
    behind: _Count = field(default_factory=_Count)
    gaps: _Count = field(default_factory=_Count)


def _next_match(mt: Matches, lo: int, hi: int, cum: list[float], floor: float) -> tuple[float, int] | None:
    """The smallest matching arc length >= floor among a pose's matches (every turn of a looping arc), with
    its primitive; None if every match lies behind."""
    if hi - lo == 1 and mt.period_list[lo] == math.inf:  # the usual case: one match
        s = mt.s_list[lo]
        return (s, mt.prim_list[lo]) if s >= floor else None
    best = None
    for q in range(lo, hi):
        s, per, j = mt.s_list[q], mt.period_list[q], mt.prim_list[q]
        if s < floor and per < math.inf:
            s += math.ceil((floor - s) / per) * per  # the first turn not behind
            if s > cum[j + 1]:
                continue
        if s >= floor and (best is None or s < best[0]):
            best = (s, j)
    return best


def interval_bound(cum: list[float], bounds: list[float], a: float, b: float, along: float) -> float:
    """The spacing allowed from arc length a to b: the smallest bound of the primitives the interval crosses
    (those it only touches at an end do not count); `cum` the primitives' cumulative lengths from 0."""
    q_lo = bisect.bisect_right(cum, a + along, 1) - 1  # the first primitive ending beyond a
    q_hi = bisect.bisect_left(cum, b - along, 0, len(cum) - 1) - 1  # the last primitive starting before b
    if q_lo > q_hi:
        return math.inf
    return bounds[q_lo] if q_lo == q_hi else min(bounds[q_lo:q_hi + 1])


def walk(prims, mt: Matches, bounds: np.ndarray, tol: Tolerances) -> tuple[WalkReport, float]:
    """The walk of step 3: what went wrong, and the arc length the last pose reached."""
    rep = WalkReport()
    cum = np.concatenate([[0.0], np.cumsum([p.length for p in prims])]).tolist()
    bl = bounds.tolist()
    starts = mt.start.tolist()
    s_prev = 0.0
    for i in range(len(starts) - 1):
        lo, hi = starts[i], starts[i + 1]
        if lo == hi:
            rep.off.add(i)
            continue
        got = _next_match(mt, lo, hi, cum, s_prev - tol.along)
        if got is None:
            rep.behind.add(i, f"at s = {float(mt.s[lo]):.6g} m after s = {s_prev:.6g} m")
            continue
        s = got[0]
        bound = interval_bound(cum, bl, s_prev, s, tol.along)
        if s - s_prev > bound * (1 + _SPACING_RTOL) + tol.along:
            rep.gaps.add(i, f"{s - s_prev:.6g} m after the previous one, more than {bound:.6g} m")
        s_prev = max(s, s_prev)
    return rep, s_prev


def walk_problems(prims, poses: np.ndarray, step: float, max_turn: float | None, tol: Tolerances) -> list[str]:
    """Why the poses do not walk the primitives' path in order, close enough together, from its start to its
    end (see the module's docstring), or []. Poses and primitives in the same frame."""
    n, m = len(poses), len(prims)
    if n == 0 or m == 0:
        return []
    mt = locate(prims, poses, tol)
    if mt.problem:
        return [mt.problem]
    bounds = spacing_bounds(prims, step, max_turn)
    rep, s_end = walk(prims, mt, bounds, tol)
    problems = []
    if rep.off.n:
        problems.append(f"{rep.off.n} of {n} poses are not on the primitives' curve (first: pose {rep.off.first})")
    if rep.behind.n:
        problems.append(f"{rep.behind.n} of {n} poses are out of order along the path (first: pose "
                        f"{rep.behind.first}, {rep.behind.detail})")
    if rep.gaps.n:
        problems.append(f"{rep.gaps.n} of {n} poses are farther along the path than the file's spacing allows "
                        f"(first: pose {rep.gaps.first}, {rep.gaps.detail})")
    cum = np.concatenate([[0.0], np.cumsum([p.length for p in prims])]).tolist()
    total = cum[-1]
    if total - s_end > interval_bound(cum, bounds.tolist(), s_end, total, tol.along) * (1 + _SPACING_RTOL) + tol.along:
        problems.append(f"the poses stop {total - s_end:.6g} m before the path's end")
    path = Path(prims)
    for label, pose, want in (("first", poses[0], path.start), ("last", poses[-1], path.end)):
        got = type(want)(*(float(v) for v in pose[:3]))
        if got.distance(want) > tol.position or got.heading_error(want) > tol.heading:
            problems.append(f"the {label} pose is not the path's {'start' if label == 'first' else 'end'} "
                            f"(off by {got.distance(want):.3g} m, {math.degrees(got.heading_error(want)):.3g} deg)")
    return problems


def piece_problems(prims: tuple[Primitive, ...], step: float, max_turn: float | None, along: float) -> list[str]:
    """For a path through poses (`Path.from_poses`: a piece between consecutive poses), the pieces longer than
    the file's spacing allows."""
    if not prims:
        return []
    bounds = spacing_bounds(prims, step, max_turn)
    lengths = np.array([p.length for p in prims])
    bad = np.flatnonzero(lengths > bounds * (1 + _SPACING_RTOL) + along)
    if not len(bad):
        return []
    i = int(bad[0])
    return [f"{len(bad)} of {len(prims)} steps between consecutive poses are longer than the file's spacing "
            f"allows (first: {lengths[i]:.6g} m, more than {bounds[i]:.6g} m)"]
