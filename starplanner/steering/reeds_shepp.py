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
from dataclasses import dataclass

import numpy as np

from starplanner import _jit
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
    # sqrt(x^2 + y^2), not math.hypot: CPython's hypot is its own algorithm, which numba's (`_rs_kernel`)
    # does not reproduce to the last bit; sqrt, products and sums are IEEE, so both give the same words
    return math.sqrt(x * x + y * y), math.atan2(y, x)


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
    rho = 0.25 * (2.0 + math.sqrt(xi * xi + eta * eta))  # as in _polar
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


def _csc(t, u, v):
    return (t, u, v)


def _cccc_minus(t, u, v):
    return (t, u, -u, v)


def _cccc_plus(t, u, v):
    return (t, u, u, v)


def _ccsc(t, u, v):
    return (t, -_HALF_PI, u, v)


def _ccscc(t, u, v):
    return (t, -_HALF_PI, u, -_HALF_PI, v)


# (base word, its types, its segment lengths from (t, u, v), whether the "backwards" symmetry applies)
_FAMILIES = (
    (_lp_sp_lp, "LSL", _csc, False),
    (_lp_sp_rp, "LSR", _csc, False),
    (_lp_rm_l, "LRL", _csc, True),
    (_lp_rup_lum_rm, "LRLR", _cccc_minus, False),
    (_lp_rum_lum_rp, "LRLR", _cccc_plus, False),
    (_lp_rm_sm_lm, "LRSL", _ccsc, True),
    (_lp_rm_sm_rm, "LRSR", _ccsc, True),
    (_lp_rm_slm_rp, "LRSLR", _ccscc, False),
)
_SYMMETRIES = ((False, False), (True, False), (False, True), (True, True))  # (timeflip, reflect)


def _candidates(x: float, y: float, phi: float) -> list[tuple[str, tuple[float, ...]]]:
    """Every candidate word (types, signed lengths) from the origin to (x, y, phi) in units of the turning
    radius: each base word under timeflip / reflect, and "backwards" where it yields new words, in a fixed
    order (the order breaks ties between equally long words). Compiled (`_rs_kernel`) when numba is there."""
    if _kernel is not None:
        return _slot_words(*_kernel.slots(x, y, phi)[:3])
    return _python_candidates(x, y, phi)


def _slot_word(lengths: np.ndarray, count: np.ndarray, i: int) -> tuple[str, tuple[float, ...]]:
    """Slot i of the compiled enumeration as a candidate (types, signed lengths)."""
    return _kernel.SLOT_TYPES[i], tuple(lengths[i, :count[i]].tolist())


def _slot_words(lengths: np.ndarray, count: np.ndarray, found: np.ndarray) -> list[tuple[str, tuple[float, ...]]]:
    """Every found slot of the compiled enumeration, in slot order (`_python_candidates`' order)."""
    return [_slot_word(lengths, count, i) for i in np.flatnonzero(found)]


def _python_candidates(x: float, y: float, phi: float) -> list[tuple[str, tuple[float, ...]]]:
    """`_candidates` in plain Python (the source `_rs_kernel` compiles)."""
    c, s = math.cos(phi), math.sin(phi)
    plain = (x, y, False)
    back = (x * c + y * s, x * s - y * c, True)
    out = []
    for base, types, shape, backwards in _FAMILIES:
        for fx, fy, is_back in (plain, back) if backwards else (plain,):
            for flip, refl in _SYMMETRIES:
                res = base(-fx if flip else fx, -fy if refl else fy, -phi if flip != refl else phi)
                if res is None:
                    continue
                lengths = shape(*res)
                word = types
                if flip:
                    lengths = tuple(-v for v in lengths)
                if refl:
                    word = word.translate(_SWAP)
                if is_back:
                    word, lengths = word[::-1], lengths[::-1]
                out.append((word, lengths))
    return out


def word_end(start: Pose, types: str, lengths, radius: float) -> tuple[float, float, float]:
    """Where a word (segment types, signed lengths in radii) driven from `start` ends, in closed form: what
    `Word.to_path(start, radius).end` computes up to rounding, in a few microseconds and without primitives;
    the heading is not wrapped."""
    sin, cos = math.sin, math.cos
    x, y, th = start.x, start.y, start.theta
    for kind, v in zip(types, lengths, strict=True):
        if kind == "S":
            x += v * radius * cos(th)
            y += v * radius * sin(th)
        elif kind == "L":
            x += radius * (sin(th + v) - sin(th))
            y -= radius * (cos(th + v) - cos(th))
            th += v
        else:
            x -= radius * (sin(th - v) - sin(th))
            y += radius * (cos(th - v) - cos(th))
            th -= v
    return x, y, th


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


def _arrives(types: str, lengths, start: Pose, goal: Pose, radius: float) -> bool:
    """Whether the word driven from start ends at the goal: within 1e-7 of the larger of the radius and the
    start-goal distance, heading within 1e-7 rad (a correct word misses by rounding only, a wrong formula by
    a large amount)."""
    tol = 1e-7 * max(radius, math.hypot(goal.x - start.x, goal.y - start.y))
    x, y, th = word_end(start, types, lengths, radius)
    return math.hypot(x - goal.x, y - goal.y) <= tol and abs(wrap_angle(th - goal.theta)) <= 1e-7


def _ranked(candidates) -> list[tuple[str, tuple[float, ...]]]:
    """Candidates shortest first; stable, so equally long words keep the candidates' order."""
    ranked = [(sum(map(abs, lengths)), types, lengths) for types, lengths in candidates]
    ranked.sort(key=lambda c: c[0])
    return [(types, lengths) for _, types, lengths in ranked]


def verified(candidates, start: Pose, goal: Pose, radius: float) -> list[Word]:
    """The candidate words (types, lengths) that, driven from start, really reach the goal; shortest first.
    Shared by the Reeds-Shepp and Dubins word sets: a wrong formula can cost optimality, never correctness."""
    return [Word(t, tuple(float(v) for v in ls)) for t, ls in _ranked(candidates)
            if _arrives(t, ls, start, goal, radius)]


def shortest_verified(candidates, start: Pose, goal: Pose, radius: float) -> Word | None:
    """The shortest candidate that verifiably reaches the goal, or None: candidates are ordered by their
    length and checked one by one in closed form (`word_end`), so usually only the shortest is, with the same
    guarantee as `verified` (the next one is tried whenever a shorter one fails to arrive)."""
    candidates = list(candidates)
    if not candidates:
        return None
    best = min(candidates, key=_word_length)  # the first of the shortest, as the stable sort has it first
    if _arrives(*best, start, goal, radius):
        return Word(best[0], tuple(float(v) for v in best[1]))
    for types, lengths in _ranked(candidates):
        if _arrives(types, lengths, start, goal, radius):
            return Word(types, tuple(float(v) for v in lengths))
    return None


def _word_length(candidate) -> float:
    return sum(map(abs, candidate[1]))  # the same additions, in the same order, as Word.length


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
    """The shortest Reeds-Shepp word (Reeds & Shepp 1990) from start to goal that verifiably reaches it.

    Parameters
    ----------
    start, goal : Pose
        Poses (radians).
    radius : float
        The turning radius R.

    Returns
    -------
    Word
        Segment types (L, R, S) and signed lengths in units of R (negative: driven in reverse); `to_path`
        turns it into exact primitives. Its length equals OMPL's ReedsSheppStateSpace distance.

    Examples
    --------
    >>> w = shortest_word(Pose(0, 0, 0), Pose(-2, 0, 0), 1.0)  # two metres straight back
    >>> w.types, w.length, w.to_path(Pose(0, 0, 0), 1.0).primitives[0].direction
    ('LSL', 2.0, -1)
    """
    rel = _relative(start, goal, radius)
    if _kernel is not None:  # the shortest slot first, without building the others
        lengths, count, found, best = _kernel.slots(*rel)
        if best >= 0:
            types, ls = _slot_word(lengths, count, best)
            if _arrives(types, ls, start, goal, radius):
                return Word(types, ls)
        cands = _slot_words(lengths, count, found)
    else:
        cands = _candidates(*rel)
    w = shortest_verified(cands, start, goal, radius)
    if w is None:  # cannot happen for a correct word set; say so loudly rather than return something wrong
        raise RuntimeError(f"no Reeds-Shepp word reaches {goal} from {start}")
    return w


def shortest_path(start: Pose, goal: Pose, radius: float) -> Path:
    """The shortest Reeds-Shepp path from start to goal with turning radius `radius`, as exact primitives."""
    if start.distance(goal) == 0 and start.heading_error(goal) == 0:
        return Path([Primitive(start, 0.0)])
    return shortest_word(start, goal, radius).to_path(start, radius)


def distance(start: Pose, goal: Pose, radius: float) -> float:
    return shortest_word(start, goal, radius).length * radius


_kernel = _jit.load("starplanner.steering._rs_kernel")  # after every function above exists: it compiles them
