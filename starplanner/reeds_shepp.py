"""Reeds-Shepp shortest paths (Reeds & Shepp 1990) as exact primitives.

OMPL's Python bindings give the length and interpolated states of a Reeds-Shepp curve but not its segments,
so this module computes the words itself: the five families CSC, CCC, CCCC, CCSC and CCSCC of Reeds and
Shepp's paper (in the formulation of their section 8), each widened by the three symmetries
"timeflip" (x, y, phi) -> (-x, y, -phi), "reflect" (x, y, phi) -> (x, -y, -phi) and "backwards".
Every candidate is kept only if, integrated, it reaches the goal (`shortest_word` integrates them shortest
first and stops at the first that arrives), so a mistake in a formula can cost
optimality but never correctness; the tests compare the lengths with OMPL's `ReedsSheppStateSpace`.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

from starplanner.geometry import Pose, wrap_angle
from starplanner.path import Path, Primitive

_TOL = 1e-10
_HALF_PI = 0.5 * math.pi


def _mod2pi(x: float) -> float:
    """Angle in [-pi, pi] (the convention the formulas' sign conditions assume)."""
    v = math.fmod(x, 2 * math.pi)
    if v < -math.pi:
        v += 2 * math.pi
    elif v > math.pi:
        v -= 2 * math.pi
    return v


def _polar(x: float, y: float) -> tuple[float, float]:
    return math.hypot(x, y), math.atan2(y, x)


def _tau_omega(u: float, v: float, xi: float, eta: float, phi: float) -> tuple[float, float]:
    delta = _mod2pi(u - v)
    a = math.sin(u) - math.sin(delta)
    b = math.cos(u) - math.cos(delta) - 1.0
    t1 = math.atan2(eta * a - xi * b, xi * a + eta * b)
    t2 = 2.0 * (math.cos(delta) - math.cos(v) - math.cos(u)) + 3.0
    tau = _mod2pi(t1 + math.pi) if t2 < 0 else _mod2pi(t1)
    return tau, _mod2pi(tau - u + v - phi)


# -- base words (eqs. 8.1-8.11 of Reeds & Shepp); each returns segment parameters or None -------------

def _lp_sp_lp(x, y, phi):
    u, t = _polar(x - math.sin(phi), y - 1.0 + math.cos(phi))
    if t >= -_TOL:
        v = _mod2pi(phi - t)
        if v >= -_TOL:
            return t, u, v
    return None


def _lp_sp_rp(x, y, phi):
    u1, t1 = _polar(x + math.sin(phi), y - 1.0 - math.cos(phi))
    u1 *= u1
    if u1 >= 4.0:
        u = math.sqrt(u1 - 4.0)
        t = _mod2pi(t1 + math.atan2(2.0, u))
        v = _mod2pi(t - phi)
        if t >= -_TOL and v >= -_TOL:
            return t, u, v
    return None


def _lp_rm_l(x, y, phi):
    xi, eta = x - math.sin(phi), y - 1.0 + math.cos(phi)
    u1, theta = _polar(xi, eta)
    if u1 <= 4.0:
        u = -2.0 * math.asin(0.25 * u1)
        t = _mod2pi(theta + 0.5 * u + math.pi)
        v = _mod2pi(phi - t + u)
        if t >= -_TOL and u <= _TOL:
            return t, u, v
    return None


def _lp_rup_lum_rm(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho = 0.25 * (2.0 + math.hypot(xi, eta))
    if rho <= 1.0:
        u = math.acos(rho)
        t, v = _tau_omega(u, -u, xi, eta, phi)
        if t >= -_TOL and v <= _TOL:
            return t, u, v
    return None


def _lp_rum_lum_rp(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho = (20.0 - xi * xi - eta * eta) / 16.0
    if 0.0 <= rho <= 1.0:
        u = -math.acos(rho)
        if u >= -_HALF_PI:
            t, v = _tau_omega(u, u, xi, eta, phi)
            if t >= -_TOL and v >= -_TOL:
                return t, u, v
    return None


def _lp_rm_sm_lm(x, y, phi):
    xi, eta = x - math.sin(phi), y - 1.0 + math.cos(phi)
    rho, theta = _polar(xi, eta)
    if rho >= 2.0:
        r = math.sqrt(rho * rho - 4.0)
        u = 2.0 - r
        t = _mod2pi(theta + math.atan2(r, -2.0))
        v = _mod2pi(phi - _HALF_PI - t)
        if t >= -_TOL and u <= _TOL and v <= _TOL:
            return t, u, v
    return None


def _lp_rm_sm_rm(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho, theta = _polar(-eta, xi)
    if rho >= 2.0:
        t = theta
        u = 2.0 - rho
        v = _mod2pi(t + _HALF_PI - phi)
        if t >= -_TOL and u <= _TOL and v <= _TOL:
            return t, u, v
    return None


def _lp_rm_slm_rp(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho, _ = _polar(xi, eta)
    if rho >= 2.0:
        u = 4.0 - math.sqrt(rho * rho - 4.0)
        if u <= _TOL:
            t = _mod2pi(math.atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta))
            v = _mod2pi(t - phi)
            if t >= -_TOL and v >= -_TOL:
                return t, u, v
    return None


_SWAP = str.maketrans("LR", "RL")


def _variants(x, y, phi, base, build, backwards: bool) -> Iterator[tuple[str, tuple[float, ...]]]:
    """Apply timeflip / reflect (and optionally backwards) to one base word."""
    frames = [(x, y, phi, False)]
    if backwards:
        xb = x * math.cos(phi) + y * math.sin(phi)
        yb = x * math.sin(phi) - y * math.cos(phi)
        frames.append((xb, yb, phi, True))
    for fx, fy, fphi, back in frames:
        for flip, refl in ((False, False), (True, False), (False, True), (True, True)):
            args = (-fx if flip else fx, -fy if refl else fy, -fphi if flip != refl else fphi)
            res = base(*args)
            if res is None:
                continue
            word, lengths = build(*res)
            if flip:
                lengths = tuple(-v for v in lengths)
            if refl:
                word = word.translate(_SWAP)
            if back:
                word, lengths = word[::-1], lengths[::-1]
            yield word, lengths


def _candidates(x: float, y: float, phi: float) -> Iterator[tuple[str, tuple[float, ...]]]:
    yield from _variants(x, y, phi, _lp_sp_lp, lambda t, u, v: ("LSL", (t, u, v)), False)
    yield from _variants(x, y, phi, _lp_sp_rp, lambda t, u, v: ("LSR", (t, u, v)), False)
    yield from _variants(x, y, phi, _lp_rm_l, lambda t, u, v: ("LRL", (t, u, v)), True)
    yield from _variants(x, y, phi, _lp_rup_lum_rm, lambda t, u, v: ("LRLR", (t, u, -u, v)), False)
    yield from _variants(x, y, phi, _lp_rum_lum_rp, lambda t, u, v: ("LRLR", (t, u, u, v)), False)
    yield from _variants(x, y, phi, _lp_rm_sm_lm, lambda t, u, v: ("LRSL", (t, -_HALF_PI, u, v)), True)
    yield from _variants(x, y, phi, _lp_rm_sm_rm, lambda t, u, v: ("LRSR", (t, -_HALF_PI, u, v)), True)
    yield from _variants(
        x, y, phi, _lp_rm_slm_rp, lambda t, u, v: ("LRSLR", (t, -_HALF_PI, u, -_HALF_PI, v)), False
    )


@dataclass(frozen=True)
class Word:
    """A Reeds-Shepp word: segment types (L, R, S) and signed lengths in units of the turning radius."""

    types: str
    lengths: tuple[float, ...]

    @property
    def length(self) -> float:
        return sum(abs(v) for v in self.lengths)

    def to_path(self, start: Pose, radius: float) -> Path:
        prims = []
        pose = start
        for kind, v in zip(self.types, self.lengths, strict=True):
            if abs(v) < 1e-14:
                continue
            k = {"L": 1.0 / radius, "R": -1.0 / radius, "S": 0.0}[kind]
            p = Primitive(pose, abs(v) * radius, k, 1 if v > 0 else -1)
            prims.append(p)
            pose = p.end
        if not prims:
            prims.append(Primitive(start, 0.0))
        return Path(prims)


def _relative(start: Pose, goal: Pose, radius: float) -> tuple[float, float, float]:
    dx, dy = goal.x - start.x, goal.y - start.y
    c, s = math.cos(start.theta), math.sin(start.theta)
    return (c * dx + s * dy) / radius, (-s * dx + c * dy) / radius, wrap_angle(goal.theta - start.theta)


def _reaches(w: Word, start: Pose, goal: Pose, radius: float) -> Path | None:
    """The word integrated from start, if it ends at the goal."""
    tol = 1e-7 * max(radius, math.hypot(goal.x - start.x, goal.y - start.y))
    path = w.to_path(start, radius)
    end = path.end
    return path if end.distance(goal) <= tol and end.heading_error(goal) <= 1e-7 else None


def verified(candidates, start: Pose, goal: Pose, radius: float) -> list[Word]:
    """The candidate words (types, lengths) that, integrated from start, really reach the goal; shortest first.
    Shared by the Reeds-Shepp and Dubins word sets: a wrong formula can cost optimality, never correctness."""
    return [w for w in _by_length(candidates) if _reaches(w, start, goal, radius) is not None]


def shortest_verified(candidates, start: Pose, goal: Pose, radius: float) -> Word | None:
    """The shortest candidate that verifiably reaches the goal, or None: candidates are ordered by their
    length (cheap) and integrated one by one, so usually only the shortest is, with the same guarantee as
    `verified` (the next one is tried whenever a shorter one fails to arrive)."""
    found = _shortest_reaching(candidates, start, goal, radius)
    return found[0] if found else None


def _shortest_reaching(candidates, start: Pose, goal: Pose, radius: float) -> tuple[Word, Path] | None:
    for w in _by_length(candidates):
        path = _reaches(w, start, goal, radius)
        if path is not None:
            return w, path
    return None


def _by_length(candidates) -> list[Word]:
    ws = [Word(types, tuple(float(v) for v in lengths)) for types, lengths in candidates]
    ws.sort(key=lambda w: w.length)  # stable: equal lengths keep the candidates' order, as before
    return ws


def words(start: Pose, goal: Pose, radius: float) -> list[Word]:
    """All Reeds-Shepp candidate words from start to goal that verifiably reach it, shortest first."""
    return verified(_candidates(*_relative(start, goal, radius)), start, goal, radius)


def ompl_distance(radius: float, reverse: bool = True, symmetric: bool = False):
    """OMPL's exact Reeds-Shepp (or Dubins, `reverse=False`) distance as a function of two (x, y, theta)
    tuples, about 2 us a call: the cross-check of these words and Hybrid A*'s obstacle-free heuristic."""
    from ompl import base as ob

    space = ob.ReedsSheppStateSpace(radius) if reverse else ob.DubinsStateSpace(radius, symmetric)
    a, b = space.allocState(), space.allocState()  # owned by the bindings: never freeState them

    def dist(p, q) -> float:
        a.setX(p[0])
        a.setY(p[1])
        a.setYaw(p[2])
        b.setX(q[0])
        b.setY(q[1])
        b.setYaw(q[2])
        return space.distance(a, b)

    dist.space = space  # keep the space alive as long as its states
    return dist


def shortest_word(start: Pose, goal: Pose, radius: float) -> Word:
    w = shortest_verified(_candidates(*_relative(start, goal, radius)), start, goal, radius)
    if w is None:  # cannot happen for a correct word set; say so loudly rather than return something wrong
        raise RuntimeError(f"no Reeds-Shepp word reaches {goal} from {start}")
    return w


def shortest_path(start: Pose, goal: Pose, radius: float) -> Path:
    """The shortest Reeds-Shepp path from start to goal with turning radius `radius`, as exact primitives."""
    if start.distance(goal) == 0 and start.heading_error(goal) == 0:
        return Path([Primitive(start, 0.0)])
    found = _shortest_reaching(_candidates(*_relative(start, goal, radius)), start, goal, radius)
    if found is None:
        raise RuntimeError(f"no Reeds-Shepp word reaches {goal} from {start}")
    return found[1]  # the verified integration itself


def distance(start: Pose, goal: Pose, radius: float) -> float:
    return shortest_word(start, goal, radius).length * radius
