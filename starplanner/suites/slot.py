"""The tightest parallel slot a vehicle can enter with ONE reverse S-manoeuvre.

Results, for the default geometry (the body parks `curb_gap` = W/4 from the curb, between blocks as deep as a
parked body, `block_depth` = curb_gap + W). `python -m starplanner.suites.slot_search` recomputes the table, `slot.md`
keeps it:

=======  ====================  ===========  ======================  ======================================
vehicle  L x W, R              closed form  exact search            closed form's manoeuvre, exact sweep
=======  ====================  ===========  ======================  ======================================
SMALL    1.0 x 0.6 m, R = 1    1.7042 m     1.7051 m (+0.9 mm)      arcs of 50.0 deg, no straight: 1.7052 m
CAR      4.2 x 1.8 m, R = 4.5  6.6398 m     6.6427 m (+2.9 mm)      arcs of 40.5 deg, no straight: 6.6442 m
=======  ====================  ===========  ======================  ======================================

(1.70 and 1.58 body lengths.) The exact sweep is conservative: its hulls are grown by up to the sweep tolerance
(1e-3 of the body's smaller side, 0.6 mm and 1.8 mm), and where the corner crosses the blocks' top at a slant the
slot it needs grows by a few times that. `slot_tolerance(vehicle)` (three sweep tolerances plus the two
bisections' `tol`) is the bound the tests hold the closed form and the searches to.

**Frame and manoeuvre.** The curb's face is the line y = 0 (the curb below it); parked blocks fill the strip
0 <= y <= D: the rear block x <= 0 and the front block x >= l, the slot of length l between them. The vehicle
ends at F = (x_f, y_f, 0), y_f = c + W/2 (c the gap to the curb), parallel to the curb and facing +x. The
manoeuvre is driven in reverse from a start P0 = (x0, y0, 0) in the lane: an arc of radius R steering right
(heading 0 -> phi), a straight piece of length s >= 0 at heading phi, an arc of radius R steering left (heading
phi -> 0). Each arc turns the whole rectangle about a point R to the side of the tracking point, which is the
body's centre in the paper's model (`starplanner.geometry.Vehicle`); for a body off its tracking point (a car's
rear axle, beyond the paper) read L/2 below as `front` (the body's reach ahead of it) for the front corner and as
`rear` for the rear face and corner, which is what the code does. "In the lane" means the start's footprint is
clear of the strip: y0 - W/2 >= D, i.e. 2R(1 - cos phi) + s sin phi >= D - y_f + W/2.

**Closed form (how it is derived).** The last arc turns the body about C2 = (x_f, y_f + R). The body point
farthest from C2 is the front corner on the curb side, at rho = sqrt((L/2)^2 + (R + W/2)^2). That corner starts
above the strip (the start is in the lane) and ends inside it, so it crosses the line y = D. If it does so
during the last arc, it crosses at x = x_f + sqrt(rho^2 - h^2), h = R + y_f - D, and no body point in the strip
during that arc is farther right (every one lies within rho of C2, at or below the line). Behind, every body
point of the last arc lies below C2 and, going back in time, turns counterclockwise about it, i.e. to the
right, so the leftmost point of the sweep in the strip is the final rear face, x_f - L/2 >= 0. Hence

    l* = L/2 + sqrt((L/2)^2 + (R + W/2)^2 - (R + y_f - D)^2)      (= L/2 + sqrt(L^2/4 + 2 R W) when D = y_f + W/2)

reached with no straight and an arc angle at or above phi_A = max(theta*, phi_lane) (theta* the angle of the
last arc at which the corner reaches y = D, phi_lane the angle that puts the start in the lane), provided that

- the curb leaves room for the rear corner on the curb side: it has the same radius rho and dips to
  y_f + R - rho once the last arc turns past atan((L/2) / (R + W/2)), i.e. by rho - R - W/2 below its final
  height (9.3 cm for SMALL, 39.4 cm for CAR; hence the default gap of W/4);
- the first arc does not put the body into the strip farther right. That is not closed: just above phi_A the
  start clears the blocks by millimetres and the first arc drags the body's curb-side edge along their top.
  `first_arc_reach` evaluates it from the first arc's geometry, and `closed_form_slot` takes the least angle
  (in steps of 0.5 deg) at which it stays 5% of L inside the bound: 50.0 deg for SMALL, 40.5 deg for CAR.

That no manoeuvre of the family needs less (the corner crossing y = D in the straight or the first arc instead)
is argued only in part (a straight at heading phi meets y = D right of the last arc's circle, as the circle's
tangent there is steeper); the exact search is the check, and it finds none.

**Exact search**: `slot_search.py` (the definition where the closed form does not hold, its check where it does).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import shapely

from starplanner.collision import CollisionChecker
from starplanner.geometry import Pose, Vehicle
from starplanner.path import Path, arc, line
from starplanner.world import World

_BIG = 80.0  # m: half the extent of the probe worlds (blocks and curb run to their bounds)


@dataclass(frozen=True)
class Slot:
    """The tightest slot found for one vehicle and slot geometry, and the manoeuvre that enters it.

    Attributes
    ----------
    length : float
        The slot length l (m) between the rear and the front block.
    phi : float
        The angle (rad) each arc of the reverse S turns.
    straight : float
        The straight piece (m) between the arcs.
    x_final : float
        Where the manoeuvre ends: the tracking point's distance (m) in front of the rear block's face.
    method : str
        "closed form" or "search".
    vehicle, curb_gap, block_depth
        The geometry it was computed for (see the module docstring).
    evaluated : tuple
        For a search: every (phi, straight, slot length) it evaluated; empty for the closed form.
    """

    length: float
    phi: float
    straight: float
    x_final: float
    method: str
    vehicle: Vehicle
    curb_gap: float
    block_depth: float
    evaluated: tuple = field(default=(), repr=False, compare=False)

    def manoeuvre(self, rear_face_x: float = 0.0, curb_y: float = 0.0, x_final: float | None = None) -> Path:
        """The reverse S as exact primitives, placed in a scene.

        Parameters
        ----------
        rear_face_x : float
            Where (m) the rear block's face is; the slot runs along +x from it, the lane above.
        curb_y : float
            Where (m) the curb's face is.
        x_final : float, optional
            How far (m) in front of the rear face the manoeuvre ends (default `self.x_final`).

        Returns
        -------
        Path
            From the start in the lane to the final pose, parallel to the curb and `curb_gap` from it.
        """
        xf = self.x_final if x_final is None else x_final
        final = Pose(rear_face_x + xf, curb_y + self.curb_gap + self.vehicle.width / 2, 0.0)
        return s_manoeuvre(self.vehicle, self.phi, self.straight, final)


def _probe(vehicle: Vehicle, curb_gap: float, block_depth: float, side: str) -> CollisionChecker:
    """A checker for the curb and one block: the rear one (x <= 0) or the front one (x >= 0)."""
    curb = shapely.box(-_BIG, -1.0, _BIG, 0.0)
    block = shapely.box(-_BIG, 0.0, 0.0, block_depth) if side == "rear" else shapely.box(0.0, 0.0, _BIG, block_depth)
    return CollisionChecker(World((-_BIG, -1.0, _BIG, _BIG), (curb, block), vehicle))


@lru_cache(maxsize=16)
def _probes(vehicle: Vehicle, curb_gap: float, block_depth: float) -> tuple[CollisionChecker, CollisionChecker]:
    return _probe(vehicle, curb_gap, block_depth, "rear"), _probe(vehicle, curb_gap, block_depth, "front")


def slot_tolerance(vehicle: Vehicle, tol: float = 1e-4) -> float:
    """How far the exact sweep's slot lengths may lie above the closed form (module docstring).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle; the collision model's sweep tolerance is 1e-3 of its smaller side.
    tol : float
        The bisections' tolerance (m).

    Returns
    -------
    float
        Three sweep tolerances and two `tol` (m).
    """
    rear, _ = _probes(vehicle, *_defaults(vehicle, None, None))
    return 3 * rear.sweep_tolerance + 2 * tol


def _defaults(vehicle: Vehicle, curb_gap: float | None, block_depth: float | None) -> tuple[float, float]:
    c = 0.25 * vehicle.width if curb_gap is None else float(curb_gap)
    d = c + vehicle.width if block_depth is None else float(block_depth)
    if c < 0 or d <= c + vehicle.width / 2 - 1e-12:
        raise ValueError(f"need curb_gap >= 0 and a block deeper than the parked body's centre line (got c = {c}, "
                         f"D = {d})")
    return c, d


def s_manoeuvre(vehicle: Vehicle, phi: float, straight: float, final: Pose) -> Path:
    """The reverse S ending at `final` (heading 0 there): arc right, straight, arc left, all driven backwards.

    Parameters
    ----------
    vehicle : Vehicle
        Gives the radius R of both arcs.
    phi : float
        The angle (rad, in (0, pi/2]) each arc turns.
    straight : float
        The length (m, >= 0) of the straight piece; none is added when it is 0.
    final : Pose
        Where the manoeuvre ends; only heading 0 is supported (slot along +x).

    Returns
    -------
    Path
        Two or three primitives from the start in the lane, (final.x + 2R sin phi + s cos phi,
        final.y + 2R (1 - cos phi) + s sin phi, 0), to `final`.
    """
    if final.theta != 0.0:
        raise ValueError("s_manoeuvre: the final heading must be 0 (the slot runs along +x)")
    R = vehicle.turning_radius
    start = Pose(final.x + 2 * R * math.sin(phi) + straight * math.cos(phi),
                 final.y + 2 * R * (1 - math.cos(phi)) + straight * math.sin(phi), 0.0)
    first = arc(start, R * phi, -1.0 / R, -1)
    prims = [first]
    if straight > 0:
        prims.append(line(first.end, straight, -1))
    prims.append(arc(prims[-1].end, R * phi, 1.0 / R, -1))
    return Path(prims)


def lane_straight(vehicle: Vehicle, phi: float, curb_gap: float, block_depth: float) -> float:
    """The least straight piece that puts the start of the S in the lane.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    phi : float
        The arcs' angle (rad).
    curb_gap, block_depth : float
        The slot geometry (m).

    Returns
    -------
    float
        The straight (m, 0 if the arcs alone do) for which the start's footprint is just clear of the strip of
        parked blocks.
    """
    R, W = vehicle.turning_radius, vehicle.width
    need = block_depth - (curb_gap + W / 2) + W / 2
    shift = 2 * R * (1 - math.cos(phi))
    return max(0.0, (need - shift) / math.sin(phi))


def first_arc_reach(vehicle: Vehicle, phi: float, curb_gap: float, block_depth: float, samples: int = 2000
                    ) -> float:
    """How far in front of the final tracking point the first arc of the S puts a body point into the strip.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    phi : float
        The arcs' angle (rad); no straight.
    curb_gap, block_depth : float
        The slot geometry (m).
    samples : int
        Headings of the first arc evaluated.

    Returns
    -------
    float
        The distance (m) along the curb from the final tracking point to the farthest body point in the strip of
        parked blocks during the first arc, from the sweep's geometry; -inf if no body point enters the strip.

    Notes
    -----
    In the first arc the body turns about C1, R to the right of the start. With the front corner on the curb
    side above the strip (it is, at both ends of the arc, when the start is in the lane and phi >= theta*, and
    its height is concave in between), the point of the body farthest right in the strip is where the curb-side
    edge crosses y = D: at heading theta that is the edge point bx = ((R - W/2)(1 - cos theta) - g) / sin theta
    from the centre (g the start's clearance above the strip), at x = 2R sin phi - (R - W/2) sin theta +
    bx cos theta; the maximum over theta in (0, phi] (on `samples` headings) is returned."""
    R, W = vehicle.turning_radius, vehicle.width
    ahead, behind = vehicle.front, vehicle.rear
    yf = curb_gap + W / 2
    g = yf + 2 * R * (1 - math.cos(phi)) - W / 2 - block_depth
    best = -math.inf
    for i in range(1, samples + 1):
        th = phi * i / samples
        bx = ((R - W / 2) * (1 - math.cos(th)) - g) / math.sin(th)
        if bx >= -behind:
            best = max(best, 2 * R * math.sin(phi) - (R - W / 2) * math.sin(th) + min(bx, ahead) * math.cos(th))
    return best


def closed_form_slot(vehicle: Vehicle, curb_gap: float | None = None, block_depth: float | None = None
                     ) -> tuple[float, float] | None:
    """The closed form l* and the arc angle of a manoeuvre reaching it (module docstring), or None where it
    does not hold.

    Parameters
    ----------
    vehicle : Vehicle
        The body L x W and its turning radius R.
    curb_gap : float, optional
        The final gap (m) between the body and the curb (default W / 4).
    block_depth : float, optional
        How far (m) the parked blocks reach from the curb (default curb_gap + W).

    Returns
    -------
    tuple of float or None
        (slot length in m, arc angle in rad). The angle is the least multiple of 0.5 deg at or above phi_A at
        which the first arc keeps the body in the strip at least 5% of L left of the bound (`first_arc_reach`:
        just above phi_A the start clears the blocks by millimetres and the first arc drags the body's edge
        along their top, which the sweep's tolerance turns into a much longer slot) and the rear corner clears
        the curb. None when no angle up to 90 deg does, or the blocks' top is not below C2.
    """
    c, D = _defaults(vehicle, curb_gap, block_depth)
    L, W, R = vehicle.length, vehicle.width, vehicle.turning_radius
    ahead, behind = vehicle.front, vehicle.rear  # L/2 each for a centred body
    yf = c + W / 2
    rho = math.hypot(ahead, R + W / 2)  # the front corner on the curb side, about C2
    rho_rear = math.hypot(behind, R + W / 2)  # the rear one
    h = R + yf - D  # C2's height above the blocks' top
    if not 0 < h < rho:
        return None
    reach = math.sqrt(rho * rho - h * h)  # the corner's crossing of y = D, right of the final tracking point
    psi0 = -math.atan2(R + W / 2, ahead)  # the front corner's angle about C2 at the final pose
    theta_star = math.asin(-h / rho) - psi0
    need = D - yf + W / 2
    phi_lane = math.acos(1 - need / (2 * R)) if need < 2 * R else math.inf
    phi_a = max(theta_star, phi_lane)
    beta0 = math.atan2(-(R + W / 2), -behind)  # the rear corner on the curb side, about C2
    step = math.pi / 360  # half a degree
    for i in range(math.ceil(phi_a / step - 1e-9), 181):
        phi = i * step
        lowest = -1.0 if beta0 + phi >= -math.pi / 2 else math.sin(beta0 + phi)
        if yf + R + rho_rear * lowest < 0:  # the rear corner dips into the curb (deeper for larger angles)
            return None
        if first_arc_reach(vehicle, phi, c, D) <= reach - 0.05 * L:
            return behind + reach, phi
    return None

