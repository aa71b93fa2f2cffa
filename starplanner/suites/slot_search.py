"""The tightest parallel slot by search: the exact sweep of every single reverse S-manoeuvre on a grid of arc angles.

**Exact search (the definition where the closed form does not hold, and its check where it does).** For each
arc angle phi in 3, 6, ..., 90 deg and straight s = s_lane(phi) + k R / 2, k = 0, 1 (s_lane the least straight
that puts the start in the lane, `lane_straight`), the manoeuvre's slot length is x_lo + d_front
(`manoeuvre_slot`): x_lo the least x_f for which `CollisionChecker.first_collision` finds the manoeuvre free of
the curb and the rear block, d_front the least distance from x_f to the front block's face for which it is free
of the curb and the front block, each by bisection to `tol` (both collisions are monotone in x_f, the blocks
running to the probe world's bounds). The least over that grid is refined by golden-section search over phi
within 3 deg of the grid's best (with its k). A manoeuvre that hits the curb wherever it is placed counts as
infinitely long.
"""

from __future__ import annotations

import math
from functools import lru_cache

from starplanner.collision import CollisionChecker
from starplanner.geometry import Pose, Vehicle
from starplanner.suites.slot import (
    Slot,
    _defaults,
    _probes,
    closed_form_slot,
    lane_straight,
    s_manoeuvre,
)
from starplanner.suites.vehicles import CAR, SMALL


def _edge(free, bad: float, guess: float, step: float, tol: float, limit: float) -> float:
    """The boundary between colliding placements (at and beyond `bad`) and free ones (on the side of `guess`
    away from `bad`), for a collision monotone in the placement: bracketed by galloping from `guess`, then
    bisected to `tol`. Returns a free placement within `tol` of the boundary, or inf when none up to `limit`
    (measured from `bad`) is free."""
    d = 1.0 if guess > bad else -1.0
    x = guess
    if free(x):
        b, a = x, x - d * step
        while d * (a - bad) > 0 and free(a):
            b, step = a, 2 * step
            a = b - d * step
        if d * (a - bad) <= 0:
            a = bad
    else:
        a, b = x, x + d * step
        while not free(b):
            a, step = b, 2 * step
            b = a + d * step
            if d * (b - bad) > limit:
                return math.inf
    while abs(b - a) > tol:
        mid = 0.5 * (a + b)
        a, b = (a, mid) if free(mid) else (mid, b)
    return b


def manoeuvre_slot(vehicle: Vehicle, phi: float, straight: float, curb_gap: float | None = None,
                   block_depth: float | None = None, tol: float = 1e-4, guess: float | None = None
                   ) -> tuple[float, float]:
    """The slot one S-manoeuvre needs, by the exact sweep: (slot length, x_final), both in m.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    phi : float
        Arc angle (rad).
    straight : float
        Straight piece (m).
    curb_gap, block_depth : float, optional
        The slot geometry (defaults as `tightest_parallel_slot`).
    tol : float
        Bisection tolerance (m) of each of the two bisections.
    guess : float, optional
        A guess of the slot length, to bracket the front bisection (only its speed depends on it).

    Returns
    -------
    tuple of float
        x_lo + d_front (module docstring) and x_lo; (inf, nan) when the manoeuvre hits the curb wherever it is
        placed.
    """
    c, D = _defaults(vehicle, curb_gap, block_depth)
    rear, front = _probes(vehicle, c, D)
    yf = c + vehicle.width / 2
    behind, ahead = vehicle.rear, vehicle.front  # the body's reach behind and ahead of the tracking point
    reach = vehicle.length + 2 * vehicle.turning_radius + straight + 1.0

    def free(checker: CollisionChecker, x: float) -> bool:
        return checker.first_collision(s_manoeuvre(vehicle, phi, straight, Pose(x, yf, 0.0))) is None

    # x_f below `rear` overlaps the rear block at the final pose; x_f = rear is where the closed form has it
    x_lo = _edge(lambda x: free(rear, x), behind - 2 * tol, behind + tol, 0.01 * vehicle.length, tol, reach)
    if not math.isfinite(x_lo):
        return math.inf, math.nan
    # the final pose nearer than `front` to the front face overlaps the front block
    need = (guess if guess is not None else 1.7 * vehicle.length) - x_lo
    back = _edge(lambda x: free(front, x), -ahead + 2 * tol, -max(need, ahead + tol), 0.01 * vehicle.length, tol,
                 reach)
    if not math.isfinite(back):
        return math.inf, math.nan
    return x_lo - back, x_lo


def _search(vehicle: Vehicle, c: float, D: float, tol: float) -> Slot:
    R = vehicle.turning_radius
    evaluated = []

    last = [None]

    def length(phi: float, k: int) -> float:
        s = lane_straight(vehicle, phi, c, D) + k * R / 2
        ell, _ = manoeuvre_slot(vehicle, phi, s, c, D, tol, guess=last[0])
        evaluated.append((phi, s, ell))
        if math.isfinite(ell):
            last[0] = ell
        return ell

    step = math.pi / 60  # 3 deg
    grid = [(i * step, k) for i in range(1, 31) for k in (0, 1)]
    values = [length(phi, k) for phi, k in grid]
    i = min(range(len(grid)), key=values.__getitem__)
    phi0, k = grid[i]
    a, b = max(1e-3, phi0 - step), min(math.pi / 2, phi0 + step)
    g = (math.sqrt(5) - 1) / 2
    x1, x2 = b - g * (b - a), a + g * (b - a)
    f1, f2 = length(x1, k), length(x2, k)
    for _ in range(8):
        if f1 <= f2:
            b, x2, f2 = x2, x1, f1
            x1 = b - g * (b - a)
            f1 = length(x1, k)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + g * (b - a)
            f2 = length(x2, k)
    phi, s, ell = min(evaluated, key=lambda e: e[2])
    _, x_final = manoeuvre_slot(vehicle, phi, s, c, D, tol)
    return Slot(ell, phi, s, x_final, "search", vehicle, c, D, tuple(evaluated))


@lru_cache(maxsize=16)
def _cached_search(vehicle: Vehicle, c: float, D: float, tol: float) -> Slot:
    return _search(vehicle, c, D, tol)


def tightest_parallel_slot(vehicle: Vehicle, curb_gap: float | None = None, block_depth: float | None = None,
                           search: bool = False, tol: float = 1e-4) -> Slot:
    """The shortest slot between a rear and a front block along a curb that `vehicle` enters with one reverse
    S-manoeuvre (two arcs of radius R, optionally a straight between them) from a pose in the lane parallel to
    the curb, ending parallel to the curb in the slot (the module docstring defines all of it).

    =======  ===========  ==============  ===============================================
    vehicle  closed form  exact search    closed form's manoeuvre (exact sweep bisection)
    =======  ===========  ==============  ===============================================
    SMALL    1.7042 m     1.7051 m        arcs of 50.0 deg, no straight (1.7052 m)
    CAR      6.6398 m     6.6427 m        arcs of 40.5 deg, no straight (6.6442 m)
    =======  ===========  ==============  ===============================================

    (default geometry; closed form L/2 + sqrt(L^2/4 + 2RW) for a centred body, rear + sqrt(front^2 + 2RW) for one
    off its tracking point; the searches lie within `slot_tolerance`.)

    Parameters
    ----------
    vehicle : Vehicle
        The body L x W, its tracking point (at the centre, or `rear_overhang` from the rear face), and its
        turning radius R.
    curb_gap : float, optional
        The final gap (m) between the body's side and the curb; default W / 4 (clears the dip of the rear corner
        towards the curb in the last arc for both suite vehicles).
    block_depth : float, optional
        How far (m) the parked blocks reach out from the curb; default curb_gap + W (a parked body like this one
        at the same gap).
    search : bool
        Run the exact search (a second or two) even where the closed form holds.
    tol : float
        The search's bisection tolerance (m).

    Returns
    -------
    Slot
        The length, the manoeuvre that reaches it (arc angle, straight, where it ends) and the method: the
        closed form where it holds (`closed_form_slot`, which also gives the manoeuvre's angle), else the
        exact search, which is then the definition.
    """
    c, D = _defaults(vehicle, curb_gap, block_depth)
    closed = None if search else closed_form_slot(vehicle, c, D)
    if closed is None:
        return _cached_search(vehicle, c, D, tol)
    length, phi = closed
    return Slot(length, phi, 0.0, vehicle.rear, "closed form", vehicle, c, D)


def table() -> str:
    """The markdown table of `slot.md`.

    Returns
    -------
    str
        For SMALL and CAR: the closed form, the exact search (run here, a second or two each) and the exact
        bisection of the closed form's manoeuvre.
    """
    rows = ["| vehicle | L x W, R | curb gap, block depth | closed form (m) | exact search (m) | search's manoeuvre | "
            "exact bisection of the closed form's manoeuvre (m) |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for label, v in (("SMALL", SMALL), ("CAR", CAR)):
        closed = tightest_parallel_slot(v)
        found = tightest_parallel_slot(v, search=True)
        at_a, _ = manoeuvre_slot(v, closed.phi, 0.0, closed.curb_gap, closed.block_depth)
        rows.append(f"| {label} | {v.length:g} x {v.width:g} m, R = {v.turning_radius:g} | {closed.curb_gap:g} m, "
                    f"{closed.block_depth:g} m | {closed.length:.4f} (arcs of {math.degrees(closed.phi):.1f} deg) | "
                    f"{found.length:.4f} | arcs of {math.degrees(found.phi):.1f} deg, straight "
                    f"{found.straight:.3f} m | {at_a:.4f} |")
    return "\n".join(rows)


if __name__ == "__main__":
    print(table())
