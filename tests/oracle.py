"""An independent test oracle for solved paths: a swept-footprint check written apart from starplanner.collision.

It reads only the data of a path (each primitive's start pose, length, curvature, direction) and of a scene
(bounds, obstacles, vehicle, start, goal), and uses plain numpy and shapely. It shares no checker, grid,
broad phase, sweep, tolerance or frame code with the planners and their validator; even the poses along a
primitive come from a formula of its own (the chord form below), not from `Primitive.pose_at`.

The footprint is the vehicle's rectangle placed by the scene's data alone: `rear_overhang` behind the tracking
point (half the length where the scene gives none), the rest of the length ahead, half the width to each side.

What it answers (`check(path, scene)`), with its own tolerance ``eps`` (default `EPS_RTOL` = 1e-4 of the
vehicle's smaller side: 60 um for the 0.6 m wide car):

* **collision**: does the swept body overlap an obstacle's interior by more than ``eps``, or leave the bounds
  by more than ``eps``? "Overlap by more than eps" means: some point of the body at depth >= eps inside the
  footprint (a point of the footprint eroded by eps) lies in an obstacle's interior (or outside the bounds)
  at some instant of the motion;
* **curvature**: every moving primitive has |curvature| <= (1 / R) (1 + 1e-6);
* **reversing**: a vehicle that cannot reverse drives no moving primitive backwards;
* **continuity**: at each junction the end of a primitive (computed here) is within `JUNCTION_RTOL` x the
  smaller side of the next one's start (or 4 ulps of the scene's largest coordinate, if coarser: what a path
  stored in the caller's frame can resolve), and its heading within `JUNCTION_HEADING` rad;
* **start and goal**: the path starts within min(1 cm, 1e-3 x the smaller side) and 0.5 deg of the scene's
  start, and ends as close to its goal (the rule metrics documents, computed here).

The pose along a primitive
--------------------------
With s = direction, k = curvature, t in [0, length]: heading theta(t) = theta0 + s k t, and the tracking point
moves with velocity s (cos theta, sin theta). Integrating, with D = s k t the heading change,

    p(t) = p0 + s t sinc(D / 2) (cos(theta0 + D / 2), sin(theta0 + D / 2)),      sinc(x) = sin(x) / x,

the chord of the arc (length |2 sin(D / 2) / k|) in the direction of the mean heading. It is the line
p0 + s t (cos theta0, sin theta0) for k = 0 and stays exact as k -> 0 (no 1 / k), so no threshold separates
lines from arcs.

Soundness of the sweep check
----------------------------
Let B be the footprint (L x W rectangle centred on the tracking point) and B' the footprint eroded by eps / 2
(half sides L/2 - eps/2, W/2 - eps/2). A primitive is split at n + 1 equally spaced t_0 < ... < t_n; for the
interval [t_i, t_i+1] the oracle builds the convex hull H_i of B' at t_i and B' at t_i+1 and the interval's
sagitta bound

    sag_i = rho (1 - cos(a / 2)) = 2 rho sin(a / 4)^2,    a = |k| (t_i+1 - t_i),    rho = 1 / |k| + d',

with d' = hypot(L/2 - eps/2, W/2 - eps/2) the circumradius of B'. On an arc the motion is a rotation by a about
the centre c of the tracking point's circle, so each body point b of B' moves on an arc of radius
|b - c| <= 1/|k| + d' = rho through the angle a; each point of that arc lies within rho (1 - cos(a / 2)) of its
chord (a <= pi is enforced), and the chord joins b(t_i), a point of B'(t_i), to b(t_i+1), a point of
B'(t_i+1), so it lies in their convex hull H_i. Hence every position of every point of B' during the interval
lies within sag_i of H_i. (On a line a = 0: the body translates and H_i is its swept area exactly; the formula
gives sag_i = 0 in the limit, and is computed without 1 / k.) The split n is chosen so that sag_i <= eps / 8.

A violation is a point b of B eroded by eps (so a point of B') at some instant inside an obstacle O's interior.
That point lies within sag_i of H_i, so dist(H_i, O) <= sag_i (< when sag_i > 0; for sag_i = 0, H_i meets the
interior of O, so dist = 0). The oracle flags every interval with dist(H_i, O) <= sag_i and, through the
refinement below (the same test on sub-intervals that cover it), reports a violation in it or proves it free:
it cannot miss a violation. Likewise for the bounds: the vertices of H_i are corners of B' at sampled poses;
when all of them are at least sag_i inside the bounds, so is the convex H_i, and every position of B' (within
sag_i of it) is inside. An obstacle whose bounding box is farther than sag_i from H_i's is skipped (then so is
the obstacle itself).

Why a valid path is not flagged. A footprint that does not overlap O's interior keeps B' at distance >= eps/2
from O (a point of B' has the disc of radius eps/2 about it inside B). The hull H_i may exceed the true sweep of
B', and on an arc it does so at first order: with c the centre, R_a the rotation by a about it and J the
rotation by 90 deg, a point l p + (1 - l) R_a q of H_i (p, q in B', 0 <= l <= 1) lies

    l (1 - l) a J (q - p) + O(a^2 rho),    at most  a d' / 2 + 2 a^2 rho,

from the sweep's point R_psi (l p + (1 - l) q), psi = (1 - l) a (the inner side of a turn is where this shows:
the hull's chord from the rear corner at t_i to the front corner at t_i+1 cuts inside the circle the body's
near side rolls on). So a hull that is flagged is refined: its interval is split into intervals turning at most
a_fine = eps / (8 d'), each tested the same way (sound by the same argument, now with an overshoot of at most
eps / 16 + 2 a_fine^2 rho), and only a flagged refined hull is a violation. A flagged refined hull comes within
its sagitta (about rho a_fine^2 / 8) of O, so the sweep of B' comes within eps / 16 plus second-order terms of
O, which a valid path's B' never does: it keeps eps / 2, less the validator's contact tolerance (1e-7 of the
vehicle, 1000 times smaller than eps). A line needs no refinement (its hull is its sweep). The bounds test has
no overshoot (the vertices of H_i are sampled corners of B'). Rejection is therefore a statement about the body
coming within about eps / 16 of an eps / 2 overlap, not a proof of an eps-deep one, which is why the test suite
also holds the oracle to known-bad and known-good paths and to brute-force dense sampling.

The check runs in a frame of its own centred on the scene's bounds (a translation applied to the primitives'
start poses and to the obstacles before anything is computed), so a scene far from the origin is checked with
the precision of one at it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
import shapely.affinity

EPS_RTOL = 1e-4  # eps as a fraction of the vehicle's smaller side
SAG_FRACTION = 1.0 / 8.0  # sagitta bound of an interval, as a fraction of eps
JUNCTION_RTOL = 1e-5  # position gap allowed at a junction, as a fraction of the vehicle's smaller side
JUNCTION_HEADING = 1e-6  # rad: heading gap allowed at a junction
CURVATURE_RTOL = 1e-6
ENDPOINT_POSITION = 0.01  # m, but never more than 1e-3 of the smaller side (ENDPOINT_RTOL)
ENDPOINT_RTOL = 1e-3
ENDPOINT_HEADING = math.radians(0.5)
MAX_HULLS = 2_000_000  # refuse (rather than half-check) a path needing more
FINE_FRACTION = 0.25  # refined arc intervals turn at most FINE_FRACTION * eps / (2 d') rad (docstring)


class OracleRefused(ValueError):
    """The path needs more than MAX_HULLS hulls: the oracle refuses to check it (never a silent pass)."""


@dataclass(frozen=True)
class OracleReport:
    """The oracle's verdict: `ok` when no problem was found; `problems` in words; `hulls` checked."""

    ok: bool
    problems: tuple[str, ...] = field(default_factory=tuple)
    hulls: int = 0
    eps: float = 0.0

    def __bool__(self) -> bool:
        return self.ok


def _angle_gap(a: float, b: float) -> float:
    d = (a - b) % (2.0 * math.pi)
    return min(d, 2.0 * math.pi - d)


def poses(x0: float, y0: float, th0: float, k: float, s: int, t: np.ndarray) -> np.ndarray:
    """(N, 3) poses (x, y, theta) at distances t along the primitive (the chord form of the docstring)."""
    t = np.asarray(t, dtype=float)
    d = s * k * t  # heading change
    chord = s * t * np.sinc(d / (2.0 * math.pi))  # np.sinc(x) = sin(pi x) / (pi x)
    mid = th0 + 0.5 * d
    return np.stack([x0 + chord * np.cos(mid), y0 + chord * np.sin(mid), th0 + d], axis=-1)


def rectangle_corners(ahead: float, behind: float, half_w: float, p: np.ndarray) -> np.ndarray:
    """(N, 4, 2) corners of the rectangles reaching `ahead` and `behind` the poses p (N, 3) along their heading and
    half_w to each side."""
    c, sn = np.cos(p[:, 2])[:, None], np.sin(p[:, 2])[:, None]
    u = np.array([ahead, -behind, -behind, ahead])[None, :]
    v = np.array([1.0, 1.0, -1.0, -1.0])[None, :] * half_w
    return np.stack([p[:, 0:1] + u * c - v * sn, p[:, 1:2] + u * sn + v * c], axis=-1)


def intervals(length: float, k: float, rho: float, sag_max: float) -> tuple[int, float]:
    """(n, sag): n equal intervals of the primitive, each with sagitta bound sag <= sag_max (docstring)."""
    turn = abs(k) * length
    if turn == 0.0:
        return 1, 0.0

    def sag(n: int) -> float:
        return 2.0 * rho * math.sin(turn / n / 4.0) ** 2

    # 2 rho sin(a/4)^2 <= sag_max  <=>  a <= 4 asin(sqrt(sag_max / (2 rho))) (no 1 - cos: rho may be huge)
    a_max = 4.0 * math.asin(min(1.0, math.sqrt(sag_max / (2.0 * rho))))
    n = max(1, math.ceil(turn / min(a_max, math.pi / 2)))
    while sag(n) > sag_max:  # guard against rounding in acos
        n += 1
    return n, sag(n)


def check(path, scene, eps: float | None = None) -> OracleReport:
    """The oracle's verdict on `path` (a `starplanner.path.Path`, read as data) in `scene` (module docstring)."""
    v = scene.vehicle
    size = min(v.length, v.width)
    eps = EPS_RTOL * size if eps is None else float(eps)
    if not 0.0 < eps < size:
        raise ValueError(f"eps must be in (0, {size}), got {eps}")
    prims = list(path.primitives)
    if not prims:
        return OracleReport(False, ("empty path",), 0, eps)
    problems: list[str] = []

    # the oracle's own frame: centred on the scene's bounds
    xmin, ymin, xmax, ymax = (float(b) for b in scene.bounds)
    ox, oy = 0.5 * (xmin + xmax), 0.5 * (ymin + ymax)
    bx0, by0, bx1, by1 = xmin - ox, ymin - oy, xmax - ox, ymax - oy
    rows = []
    for p in prims:
        vals = (p.start.x, p.start.y, p.start.theta, p.length, p.curvature)
        if not all(math.isfinite(float(q)) for q in vals) or p.length < 0 or p.direction not in (1, -1):
            return OracleReport(False, (f"a primitive is malformed: {p}",), 0, eps)
        rows.append((p.start.x - ox, p.start.y - oy, p.start.theta, p.length, p.curvature, p.direction))
    obstacles = [shapely.affinity.translate(o, -ox, -oy) for o in scene.obstacles]

    # curvature and reversing (moving primitives only: a zero-length piece drives nothing)
    kmax = 1.0 / v.turning_radius
    for i, (_, _, _, length, k, s) in enumerate(rows):
        if length > 0 and abs(k) > kmax * (1.0 + CURVATURE_RTOL):
            problems.append(f"primitive {i}: |curvature| {abs(k):.9g} > 1/R = {kmax:.9g}")
        if length > 0 and s < 0 and not v.can_reverse:
            problems.append(f"primitive {i} reverses but the vehicle cannot")

    # ends of the primitives, computed here; continuity at the junctions
    ends = [poses(x, y, th, k, s, np.array([length]))[0] for x, y, th, length, k, s in rows]
    # never finer than what the caller's coordinates resolve (a path at x = 1e12 is stored to 1.2e-4 m)
    gap_tol = max(JUNCTION_RTOL * size, 4.0 * math.ulp(max(abs(xmin), abs(ymin), abs(xmax), abs(ymax))))
    for i in range(len(rows) - 1):
        e, (x, y, th, *_rest) = ends[i], rows[i + 1]
        gap, hgap = math.hypot(e[0] - x, e[1] - y), _angle_gap(e[2], th)
        if gap > gap_tol or hgap > JUNCTION_HEADING:
            problems.append(f"junction {i}: position gap {gap:.3g} m, heading gap {hgap:.3g} rad")

    # start and goal
    pos_tol = min(ENDPOINT_POSITION, ENDPOINT_RTOL * size)
    x, y, th = rows[0][:3]
    st, gl, e = scene.start, scene.goal, ends[-1]
    s_err, s_herr = math.hypot(x - (st.x - ox), y - (st.y - oy)), _angle_gap(th, st.theta)
    g_err, g_herr = math.hypot(e[0] - (gl.x - ox), e[1] - (gl.y - oy)), _angle_gap(e[2], gl.theta)
    if s_err > pos_tol or s_herr > ENDPOINT_HEADING:
        problems.append(f"does not start at the start ({s_err:.3g} m, {math.degrees(s_herr):.3g} deg off)")
    if g_err > pos_tol or g_herr > ENDPOINT_HEADING:
        problems.append(f"does not reach the goal ({g_err:.3g} m, {math.degrees(g_herr):.3g} deg off)")

    # the sweep: hulls of consecutive eroded footprints, each with its sagitta bound
    # the body reaches `rear` behind the tracking point (the scene's rear_overhang; half the length when none is
    # given) and the rest of its length ahead
    rear = 0.5 * v.length if v.rear_overhang is None else float(v.rear_overhang)
    sweep = _Sweep(np.array(rows, dtype=float), v.length - rear - 0.5 * eps, rear - 0.5 * eps,
                   0.5 * v.width - 0.5 * eps, eps)
    problems += sweep.problems((bx0, by0, bx1, by1), obstacles)
    return OracleReport(not problems, tuple(problems), sweep.hulls, eps)


class _Sweep:
    """The sweep of the eroded footprint B' along primitives `rows` (n, 6: x0, y0, theta0, length, k, s)."""

    def __init__(self, rows: np.ndarray, ahead: float, behind: float, hw: float, eps: float):
        self.rows, self.ahead, self.behind, self.hw, self.eps = rows, ahead, behind, hw, eps
        self.d_in = math.hypot(max(ahead, behind), hw)
        self.a_fine = FINE_FRACTION * eps / (2.0 * self.d_in)  # hull overshoot <= a * diameter / 4 <= eps / 8
        prim, t0, t1 = [], [], []
        total = 0
        for i, (_, _, _, length, k, _) in enumerate(rows):
            n = intervals(length, k, self._rho(k), SAG_FRACTION * eps)[0]
            total += n
            if total > MAX_HULLS:
                raise OracleRefused(f"the path needs more than {MAX_HULLS:,} hulls")
            t = length * np.arange(n + 1) / n
            prim.append(np.full(n, i))
            t0.append(t[:-1])
            t1.append(t[1:])
        self.prim, self.t0, self.t1 = np.concatenate(prim), np.concatenate(t0), np.concatenate(t1)
        self.hulls = len(self.prim)

    def _rho(self, k):
        with np.errstate(divide="ignore"):
            return 1.0 / np.abs(k) + self.d_in  # inf for a line (its sagitta is 0 all the same)

    def _sag(self, prim, t0, t1):
        k = self.rows[prim, 4]
        a = np.abs(k) * (t1 - t0)
        return np.where(k == 0.0, 0.0, 2.0 * self._rho(np.where(k == 0.0, 1.0, k)) * np.sin(a / 4.0) ** 2)

    def _corners(self, prim, t0, t1):
        """(N, 8, 2): the corners of B' at t0 and at t1 of each interval."""
        r = self.rows[prim]
        args = r[:, 0], r[:, 1], r[:, 2], r[:, 4], r[:, 5]
        return np.concatenate([rectangle_corners(self.ahead, self.behind, self.hw, poses(*args, t0)),
                               rectangle_corners(self.ahead, self.behind, self.hw, poses(*args, t1))], axis=1)

    def _where(self, prim, t0, what):
        s = float(np.sum(self.rows[:prim, 3]) + t0)
        return s, f"{what} (primitive {prim}, s = {s:.4f} m)"

    def problems(self, box, obstacles) -> list[str]:
        prim, t0, t1 = self.prim, self.t0, self.t1
        corners, sag = self._corners(prim, t0, t1), self._sag(prim, t0, t1)
        hits: list[tuple[float, str]] = []
        # the bounds: H's vertices are sampled corners, so this test is as tight as the sagitta
        x0, y0, x1, y1 = box
        cx, cy, m = corners[..., 0], corners[..., 1], sag[:, None]
        out = ((cx < x0 + m) | (cx > x1 - m) | (cy < y0 + m) | (cy > y1 - m)).any(axis=1)
        if out.any():
            j = int(np.flatnonzero(out)[0])
            hits.append(self._where(int(prim[j]), t0[j], "leaves the bounds"))
        lo, hi = corners.min(axis=1), corners.max(axis=1)
        hulls = np.empty(len(prim), dtype=object)
        built = np.zeros(len(prim), dtype=bool)
        for oi, o in enumerate(obstacles):
            idx = _near(lo, hi, sag, o)
            if len(idx) == 0:
                continue
            todo = idx[~built[idx]]
            hulls[todo] = shapely.convex_hull(shapely.multipoints(corners[todo]))
            built[todo] = True
            flagged = idx[shapely.distance(hulls[idx], o) <= sag[idx]]
            # a coarse hull overshoots the sweep by up to a * diameter / 4 on an arc's inner side: refine it
            # into intervals of angle <= a_fine; a line's hull is its sweep exactly
            for j in flagged:
                hit = self._refined(int(prim[j]), float(t0[j]), float(t1[j]), o)
                if hit is not None:
                    hits.append(self._where(int(prim[j]), hit, f"overlaps obstacle {oi}"))
                    break
        return [what for _, what in sorted(hits)]

    def _refined(self, prim: int, t0: float, t1: float, o) -> float | None:
        """The start of the first sub-interval of [t0, t1] (angle <= a_fine) whose hull is flagged, or None."""
        a = abs(self.rows[prim, 4]) * (t1 - t0)
        m = max(1, math.ceil(a / self.a_fine))
        if m > MAX_HULLS:
            raise OracleRefused(f"refining an interval needs {m:,} hulls")
        t = t0 + (t1 - t0) * np.arange(m + 1) / m
        t[-1] = t1
        p = np.full(m, prim)
        corners, sag = self._corners(p, t[:-1], t[1:]), self._sag(p, t[:-1], t[1:])
        idx = _near(corners.min(axis=1), corners.max(axis=1), sag, o)
        if len(idx) == 0:
            return None
        d = shapely.distance(shapely.convex_hull(shapely.multipoints(corners[idx])), o)
        bad = idx[d <= sag[idx]]
        self.hulls += m
        return float(t[bad[0]]) if len(bad) else None


def _near(lo: np.ndarray, hi: np.ndarray, sag: np.ndarray, o) -> np.ndarray:
    """Indices of the hulls whose bounding boxes (lo, hi) come within their sagitta of the obstacle's box (the
    others are farther than it from the obstacle itself)."""
    b = o.bounds
    far = (b[0] - hi[:, 0] > sag) | (lo[:, 0] - b[2] > sag) | (b[1] - hi[:, 1] > sag) | (lo[:, 1] - b[3] > sag)
    return np.flatnonzero(~far)
