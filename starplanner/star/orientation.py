"""Stage 5 (section 3.3): meet the start and goal headings.

R-geodesics (3.3.1): from the start pose, an arc of radius R turning left or right, then the straight line
tangent to that circle. Lines between "anchors" (a turning circle, or a point such as a PA vertex) are
computed by `tangent`; the fillet at the next PA vertex is then recomputed by the planner.

The Star method (3.3.2, eqs. 6-9, appendix II): where no geodesic fits, reorient on the spot. With `d_min`
the distance from the tracking point to the nearest offset polygon or shrunk workspace side,

    alpha_min = 2 atan(R / d_min)                               (eq. 6)
    alpha     = alpha_i + (2^n - 1) / 2^n * beta                (eq. 7)
    n         = log2( beta / (pi - alpha_min) ), rounded up     (eq. 8, with alpha_i = pi - beta)
    r_min     = R / tan(alpha / 2)                              (eq. 9)

The maneuver (reconstructed: the paper's figures are missing, and this construction meets every equation) is
a straight move of r_min from P along theta_i, then k arcs of radius R, each turning the heading by beta / k in
the same sense, alternately reverse and forward with a cusp between consecutive pieces, the last arc forward.
Every arc is the fillet of a corner at P with interior angle alpha, so all cusps lie on the circle of radius
r_min about P and the whole maneuver stays inside it; it ends on the ray from P at theta_path, r_min from P.

Rules: `paper` uses k = 2^n arcs (eqs. 7-8); `minimal` uses the fewest arcs that fit,
k = ceil(beta / (pi - alpha_min)), which is never more than 2^n.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from starplanner.path import Path, Primitive, line
from starplanner.scene import Pose, wrap_angle
from starplanner.star.fillet import fillet_corner

_ALIGNED = 1e-9  # rad: headings closer than this need no maneuver


def left_normal(u: np.ndarray) -> np.ndarray:
    return np.array([-u[1], u[0]])


def direction(theta: float) -> np.ndarray:
    return np.array([math.cos(theta), math.sin(theta)])


def turning_centre(pose: Pose, sense: int, R: float) -> np.ndarray:
    """Centre of the circle of radius R the vehicle drives forward on from `pose`, turning left (+1) or right (-1)."""
    return np.array([pose.x, pose.y]) + sense * R * left_normal(direction(pose.theta))


def tangent(c1: np.ndarray, r1: float, s1: int, c2: np.ndarray, r2: float, s2: int):
    """The directed line leaving circle 1 (travelled in sense s1) and arriving on circle 2 (sense s2).

    Points are circles of radius 0. Returns (T1, T2, u, length) or None when no such line exists.
    Moving along u, a circle travelled counter-clockwise (+1) has its centre on the left, so the tangent
    points are T_i = c_i - s_i r_i n(u) with n the left normal; solving T2 - T1 = L u gives
    D = c2 - c1 = L u + k n(u), k = s2 r2 - s1 r1."""
    D = np.asarray(c2, float) - np.asarray(c1, float)
    k = s2 * r2 - s1 * r1
    dd = float(D @ D)
    if dd < k * k - 1e-12:
        return None
    L = math.sqrt(max(dd - k * k, 0.0))
    if L < 1e-12 and abs(k) < 1e-12:
        return None
    gamma = math.atan2(k, L)
    base = math.atan2(D[1], D[0]) - gamma
    u = direction(base)
    n = left_normal(u)
    T1 = np.asarray(c1, float) - s1 * r1 * n
    T2 = np.asarray(c2, float) - s2 * r2 * n
    return T1, T2, u, L


def arc_to(pose: Pose, sense: int, R: float, target: np.ndarray) -> Primitive:
    """Forward arc from `pose` around its turning circle (sense) to the point `target` on that circle."""
    c = turning_centre(pose, sense, R)
    a0 = math.atan2(pose.y - c[1], pose.x - c[0])
    a1 = math.atan2(target[1] - c[1], target[0] - c[0])
    sweep = (sense * (a1 - a0)) % (2 * math.pi)
    if sweep > 2 * math.pi - 1e-9:
        sweep = 0.0
    return Primitive(pose, R * sweep, sense / R, 1)


# -- the Star maneuver ----------------------------------------------------------------------------------


def d_min_many(xy, env) -> np.ndarray:
    """d_min for many points (section 3.3.2, eq. 6): the distance from the tracking point to the nearest offset
    polygon or shrunk workspace side. The free region is the shrunk workspace less the offset polygons, so inside
    it that is the distance to its boundary; outside it (in an offset polygon, or beyond the workspace) 0."""
    pts = shapely.points(np.asarray(xy, float).reshape(-1, 2))
    if env.free.is_empty:
        return np.zeros(len(pts))
    return np.where(shapely.covers(env.free, pts), shapely.distance(pts, env.free_boundary), 0.0)


def d_min_at(point, env) -> float:
    """d_min at one point (`d_min_many`)."""
    return float(d_min_many(point, env)[0])


@dataclass(frozen=True)
class StarParameters:
    """Eqs. 6-9 for one reorientation."""

    theta_i: float
    theta_path: float
    beta: float
    alpha_i: float
    d_min: float
    R: float
    alpha_min: float
    n: int | None  # the paper's n (number of halvings); None under the minimal rule
    arcs: int
    alpha: float
    r_min: float
    rule: str
    sense: int  # +1: heading increases (left), -1: decreases

    @property
    def cusps(self) -> int:
        return self.arcs  # one between the straight move and the first arc, one between consecutive arcs


def star_parameters(theta_i: float, theta_path: float, d_min: float, R: float, rule: str = "paper"
                    ) -> StarParameters:
    """Eqs. 6-9. beta is the smallest absolute angle between the headings; alpha_i = pi - beta, the
    supplement of beta (the paper says "complement", section 3.3.2 and appendix II, but its own numbers,
    beta = 160.456 deg and alpha_i = 19.544 deg for fig. 10, add up to 180 deg)."""
    if rule not in ("paper", "minimal"):
        raise ValueError(f"unknown Star rule {rule!r} (paper or minimal)")
    diff = wrap_angle(theta_path - theta_i)
    beta = abs(diff)
    sense = 1 if diff >= 0 else -1
    if beta >= math.pi - 1e-12:
        beta, sense = math.pi, 1
    alpha_i = math.pi - beta
    alpha_min = 2.0 * math.atan(R / d_min) if d_min > 0 else math.pi  # eq. 6
    room = math.pi - alpha_min  # the largest heading change one arc may make
    if beta < _ALIGNED:
        n, arcs, alpha = (0 if rule == "paper" else None), 0, math.pi
    elif room <= 1e-12:
        n, arcs, alpha = None, math.inf, math.pi
    elif rule == "paper":
        ratio = beta / room
        n = max(0, math.ceil(math.log2(ratio) - 1e-12)) if ratio > 1 else 0  # eq. 8, rounded up
        arcs = 2**n
        alpha = alpha_i + (2**n - 1) / 2**n * beta  # eq. 7
    else:
        n = None
        arcs = max(1, math.ceil(beta / room - 1e-12))
        alpha = math.pi - beta / arcs
    r_min = R / math.tan(alpha / 2.0) if arcs not in (0, math.inf) else (0.0 if arcs == 0 else math.inf)  # eq. 9
    return StarParameters(theta_i, theta_path, beta, alpha_i, d_min, R, alpha_min, n, arcs, alpha, r_min, rule,
                          sense)


def fillet_arcs(P: np.ndarray, a: np.ndarray, params: StarParameters, first_direction: int) -> list[Primitive]:
    """The k arcs of a Star-type maneuver about P: each the fillet of a corner at P (interior angle alpha),
    entered moving along `a` towards P, turning the motion by beta / k, alternately forward and reverse."""
    k, R = params.arcs, params.R
    delta = params.beta / k
    c, s = math.cos(params.sense * delta), math.sin(params.sense * delta)
    prims, d = [], first_direction
    for _ in range(k):
        b = np.array([c * a[0] - s * a[1], s * a[0] + c * a[1]])
        prims.append(fillet_corner(P, a, b, R, direction=d).arc)
        a, d = -b, -d  # a cusp: the next arc moves back towards P
    return prims


def star_maneuver(P, params: StarParameters) -> Path:
    """The maneuver of `params` about the point P, from heading theta_i to theta_path (see module doc)."""
    P = np.asarray(P, float)
    k = params.arcs
    if k == 0:
        return Path([line(Pose(float(P[0]), float(P[1]), params.theta_i), 0.0)])
    if not math.isfinite(k):
        raise ValueError("no Star maneuver fits: d_min is zero")
    s0 = 1 if k % 2 == 0 else -1  # so that the last arc is driven forward
    m0 = s0 * direction(params.theta_i)
    prims = [line(Pose(float(P[0]), float(P[1]), params.theta_i), params.r_min, s0)]
    return Path(prims + fillet_arcs(P, -m0, params, -s0))  # the first arc moves back towards P


# -- d_min as the paper prints it --------------------------------------------------------------------------


def d_min_paper(point, scene) -> float:
    """d_min as section 3.3.2 defines it: "the smallest distance between the tracking point of the mobile and
    either the nearest obstacle or the physical limits of the work space", measured to the original obstacles
    and the real workspace bounds (no offset, no shrinking by d). The planner's own `d_min_at` measures to the
    offset polygons and the workspace shrunk by d, so that the body, not only the tracking point, stays clear;
    the two differ by about d to z. 0 outside the workspace or inside an obstacle."""
    p = shapely.Point(float(point[0]), float(point[1]))
    x0, y0, x1, y1 = scene.bounds
    if not (x0 <= p.x <= x1 and y0 <= p.y <= y1):
        return 0.0
    walls = min(p.x - x0, x1 - p.x, p.y - y0, y1 - p.y)
    obstacles = [float(shapely.distance(p, o)) for o in scene.obstacles]  # 0 inside an obstacle
    return min([walls, *obstacles])
