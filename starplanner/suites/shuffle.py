"""The tightest parallel slot a vehicle enters with at most k cusps (k = 1, 3, 5), by greedy shuffles; and the witness
of any goal in a slot.

Frame and slot as in `slot.py`: the curb's face is y = 0, parked blocks fill 0 <= y <= D behind x = 0 and in front
of x = l. A manoeuvre into the slot is built backwards in time, as the *exit* from the final pose F (heading 0,
`curb_gap` from the curb): strokes that alternate forward and reverse, each turning the body away from the curb
(forward steering left, reverse steering right: both raise the heading), then a forward S (an arc left to a heading
phi, an arc right back to heading 0) that leaves the footprint above the blocks. Every stroke is driven as far as
the shared sweep allows (`first_collision`, a few sweep tolerances short of the touch), up to a quarter turn, at the
sharpest of the curvatures 1/R, 1/(4R), 1/(16R), 1/(64R) that turns the body most in that stroke: next to a curb a
sharp arc dips a curb-side corner toward it (`ends.py`), so close to it the gentler arcs win. After each stroke the
S is tried with phi on a 1 degree grid; it must end with the footprint half a body width above the blocks
(`LANE_CLEARANCE`: room for the approach in the lane). The entry (the exit driven backwards, after an approach
driven forwards in the lane) has one cusp more than the exit: k = 1 is the single reverse S (possibly with a forward
stroke merged into it), k = 3 two strokes, k = 5 four.

`tightest_shuffle_slot(vehicle, k)` bisects the slot length l for the least one whose greedy exit from F at the
slot's rear end (rear face a millimetre off the rear block) needs at most k - 1 cusps. It is an upper bound on the
tightest slot with k cusps (a constructive family, checked by the exact sweep), not a proof that no shorter slot
admits one; `slot.md` lists it for the suite vehicles (`shuffle_table`, `python -m starplanner.suites.shuffle`).
`shuffle_witness` gives the exit of any goal in a slot: it first backs the body along the curb to the slot's rear
end (a straight, free where the slot is), then shuffles out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import shapely

from starplanner.collision import CollisionChecker
from starplanner.geometry import Pose, Vehicle
from starplanner.path import Path, Primitive, arc, cusps_of, line
from starplanner.suites.slot import _defaults
from starplanner.world import World

SCALES = (1.0, 0.25, 0.0625, 0.015625)  # stroke curvatures, in 1/R
MAX_STROKES = 60
STROKE = 0.25  # of the body length: a stroke's longest piece (the curvature is chosen again after each)
MIN_GAIN = math.radians(0.2)  # a stroke that turns the body less changes direction instead
LANE_CLEARANCE = 0.5  # body widths between the exit S's end footprint and the blocks (room to drive up to it)
_BIG = 80.0


@dataclass(frozen=True)
class ShuffleSlot:
    """The least slot length (m) found for at most `cusps` cusps, its exit path from the final pose (driven forwards
    out of the slot; the entry is it driven backwards) and the geometry it was computed for."""

    length: float
    cusps: int
    exit: Path
    vehicle: Vehicle
    curb_gap: float
    block_depth: float


def slot_world(vehicle: Vehicle, length: float, block_depth: float, extra: float = 0.0) -> World:
    """The probe world: the curb below y = 0, blocks 0 <= y <= D behind x = 0 and in front of x = length, the lane
    above them open to the bounds (`extra`: bounds' margin beyond the default)."""
    curb = shapely.box(-_BIG, -1.0, _BIG + length, 0.0)
    rear = shapely.box(-_BIG, 0.0, 0.0, block_depth)
    front = shapely.box(length, 0.0, _BIG + length, block_depth)
    return World((-_BIG, -1.0, _BIG + length, _BIG + extra), (curb, rear, front), vehicle)


def _stroke(checker: CollisionChecker, pose: Pose, direction: int) -> Primitive | None:
    """The stroke from `pose` that raises the heading most (module docstring), or None where none moves."""
    v = checker.vehicle
    backoff = 4.0 * checker.sweep_tolerance
    best, gain = None, 0.0
    for scale in SCALES:
        k = direction * scale / v.turning_radius  # forward: left (+); reverse: right (-); both raise the heading
        most = min(max(0.0, 0.5 * math.pi - pose.theta) / abs(k), STROKE * v.length)
        if most <= 0:
            return None
        prim = arc(pose, most, k, direction)
        hit = checker.first_collision(Path([prim]))
        length = most if hit is None else hit.s - backoff
        while length > 0:
            prim = arc(pose, length, k, direction)
            if checker.first_collision(Path([prim])) is None:
                break
            length *= 0.5
        if length > 0 and abs(k) * length > gain:
            best, gain = prim, abs(k) * length
    return best


def _exit_s(checker: CollisionChecker, pose: Pose, block_depth: float) -> list[Primitive] | None:
    """The forward S from `pose` (left to phi, right back to heading 0) that first leaves the footprint above the
    blocks, phi on a 1 degree grid; None where none is free."""
    v = checker.vehicle
    R, half = v.turning_radius, 0.5 * v.width
    for i in range(1, 91):
        phi = math.radians(i)
        if phi < pose.theta:
            continue
        a = arc(pose, R * (phi - pose.theta), 1.0 / R, 1)
        b = arc(a.end, R * phi, -1.0 / R, 1)
        if b.end.y - half < block_depth + LANE_CLEARANCE * v.width:
            continue
        if checker.first_collision(Path([a, b])) is None:
            return [a, b]
    return None


def greedy_exit(checker: CollisionChecker, start: Pose, block_depth: float, max_cusps: int) -> Path | None:
    """Shuffles out of the slot from `start` (heading 0, in it) with at most `max_cusps` cusps, or None.

    Strokes keep their direction while one still raises the heading by `MIN_GAIN` (near the curb the gentle arcs
    give way to sharper ones as the body rises: a run of strokes with growing curvature, no cusp), and change
    direction where none does (the slot's end reached); after each stroke the exit S is tried."""
    prims: list[Primitive] = []
    pose, direction, stuck = start, 1, 0
    for _ in range(MAX_STROKES):
        s = _exit_s(checker, pose, block_depth)
        if s is not None and cusps_of(prims + s) <= max_cusps:
            return Path(prims + s)
        stroke = _stroke(checker, pose, direction)
        if stroke is None or stroke.heading_change < MIN_GAIN:
            stuck += 1
            if stuck == 2:
                return None  # neither direction turns the body any further
            direction = -direction
            continue
        if cusps_of(prims + [stroke]) > max_cusps:
            return None
        stuck = 0
        prims.append(stroke)
        pose = stroke.end
    return None


@lru_cache(maxsize=32)
def tightest_shuffle_slot(vehicle: Vehicle, k: int, curb_gap: float | None = None, block_depth: float | None = None,
                          tol: float = 1e-3) -> ShuffleSlot:
    """The least slot length whose greedy exit needs at most k - 1 cusps (module docstring).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (centred or off its tracking point).
    k : int
        Cusps of the entry, at most (1, 3, 5, ...).
    curb_gap, block_depth : float, optional
        The slot geometry (defaults as `slot.tightest_parallel_slot`: W / 4, curb_gap + W).
    tol : float
        The bisection's tolerance (m).

    Returns
    -------
    ShuffleSlot
    """
    c, D = _defaults(vehicle, curb_gap, block_depth)

    def exit_for(length: float) -> Path | None:
        checker = slot_world(vehicle, length, D).checker
        start = Pose(vehicle.rear + 1e-3, c + 0.5 * vehicle.width, 0.0)
        return greedy_exit(checker, start, D, k - 1)

    lo, hi = vehicle.length, 3.0 * vehicle.length
    while exit_for(hi) is None:
        lo, hi = hi, 2 * hi
        if hi > 20 * vehicle.length:
            raise ValueError(f"no greedy exit with {k} cusps up to a slot {hi:g} m long")
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if exit_for(mid) is not None else (mid, hi)
    return ShuffleSlot(hi, k, exit_for(hi), vehicle, c, D)


def shuffle_witness(checker: CollisionChecker, goal: Pose, rear_x: float, curb_y: float, block_depth: float,
                    max_cusps: int = 12) -> Path | None:
    """A free path that ends at `goal` (in a slot whose rear block's face is at `rear_x`, curb face at `curb_y`,
    heading 0): from the lane, shuffled in, then straight along the curb to the goal. None where the greedy
    shuffle finds no way out within `max_cusps`."""
    v = checker.vehicle
    back = goal.x - (rear_x + v.rear + 1e-3)
    start = goal if back <= 0 else line(goal, back, -1).end
    out = greedy_exit(checker, start, curb_y + block_depth, max_cusps)
    if out is None:
        return None
    tail = [] if back <= 0 else [line(goal, back, -1)]
    exit_path = Path(tail + list(out.primitives))  # goal -> lane, driven forwards in time
    return Path([p.reversed() for p in reversed(exit_path.primitives)])


def shuffle_table(ks=(1, 3, 5), gaps=(None, 0.02)) -> str:
    """The markdown table of `slot.md`'s shuffle section: per suite vehicle, curb gap (a quarter of the width, and
    `gaps` as fractions of it) and k, the tightest greedy-shuffle slot, over the body length, and the exit's strokes
    (how many, how many in reverse, the widest arc)."""
    from starplanner.suites.vehicles import AXLE_CAR, CAR, SMALL

    rows = ["| vehicle | L x W, R, rear overhang | curb gap | k (cusps) | slot (m) | slot / L | the exit's strokes |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    for label, v in (("SMALL", SMALL), ("CAR", CAR), ("AXLE_CAR", AXLE_CAR)):
        for gap in gaps:
            for k in ks:
                c = None if gap is None else gap * v.width
                sl = tightest_shuffle_slot(v, k, c)
                prims = sl.exit.primitives
                widest = max(abs(1 / (p.curvature * v.turning_radius)) for p in prims)
                strokes = (f"{len(prims)} ({sum(p.direction < 0 for p in prims)} in reverse), arcs of R to "
                           f"{widest:g} R")
                rows.append(f"| {label} | {v.length:g} x {v.width:g} m, R = {v.turning_radius:g}, {v.rear:g} m | "
                            f"{sl.curb_gap:.3g} m ({100 * sl.curb_gap / v.width:g}% W) | {k} | {sl.length:.3f} | "
                            f"{sl.length / v.length:.3f} | {strokes} |")
    return "\n".join(rows)


if __name__ == "__main__":
    print(shuffle_table())
