"""The `slots` families: parallel slots with the goal anywhere the body fits, close to the curb, and shorter than
one reverse S needs.

A slot between two parked blocks along a curb (the geometry of `slot.py`: blocks as deep as a parked body, the
curb's face below them) is `factor` times the tightest slot the vehicle enters with at most five cusps at that
curb gap (`shuffle.tightest_shuffle_slot(vehicle, 5, curb_gap)`, a greedy-shuffle bound); the goal faces along
the curb `curb_gap` from it, at the slot's rear end, centred, at its front end, or anywhere between. The witness
(`shuffle.shuffle_witness`) comes from the lane, shuffles into the slot's rear end and drives straight along the
curb to the goal; it proves the scene solvable and is no planner's answer. As in `hard.py`, a draw is kept only
where the direct path collides and the witness is free.

`hard-slots` (tuning) holds fixed instances for the three suite vehicles at the default curb gap (W / 4) and at 2%
of the body's width, slots 1.05 and 1.25 times the bound; `heldout-slots` (evaluation only) draws vehicle, curb
gap, factor and goal from its seeds (`heldout.HELDOUT_SEEDS`).
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from starplanner.geometry import Pose, Vehicle
from starplanner.suites.drawing import _DEG, Drawn, Seed, _draw, _keep, _pose, _scale, chain, vehicle_label
from starplanner.suites.shuffle import shuffle_witness, tightest_shuffle_slot
from starplanner.suites.slot import _defaults

PLACES = {"rear": 0.0, "centre": 0.5, "front": 1.0}  # where the goal sits along the slack of the slot


def slot_scene(seed: Seed, vehicle: Vehicle, factor: float, gap_fraction: float | None = None,
               where: float = 0.5, name: str | None = None) -> Drawn:
    """A parallel slot `factor` times the five-cusp bound at the curb gap `gap_fraction` x W (default W / 4).

    Parameters
    ----------
    seed : int or numpy.random.Generator
        Fixes the start: in the lane behind the slot, heading along it +-20 deg.
    vehicle : Vehicle
        Any vehicle (centred or off its tracking point).
    factor : float
        The slot's length over `tightest_shuffle_slot(vehicle, 5, curb_gap)`.
    gap_fraction : float, optional
        The goal's gap to the curb in body widths (default 0.25).
    where : float
        Where along the slot's slack the goal sits: 0 at the rear block, 1 at the front block.
    name : str, optional

    Returns
    -------
    Drawn
    """
    k = _scale(vehicle)
    W = vehicle.width
    c, D = _defaults(vehicle, None if gap_fraction is None else gap_fraction * W, None)
    bound = tightest_shuffle_slot(vehicle, 5, c)
    ell = factor * bound.length
    curb_y = 0.5 * k
    lane = max(3.0 * W, 2.0 * vehicle.turning_radius + 1.5 * W)
    block = 1.2 * vehicle.length
    extent = 2 * (2.5 * block + 3 * vehicle.length) + ell
    rear_x = 2.5 * block + 3 * vehicle.length
    blocks = [shapely.box(rear_x - block, curb_y, rear_x, curb_y + D),
              shapely.box(rear_x + ell, curb_y, rear_x + ell + block, curb_y + D)]
    curb = shapely.box(0.0, 0.0, extent, curb_y)
    top = curb_y + D + lane
    bounds = (0.0, 0.0, extent, top)
    margin = 1e-3 * min(vehicle.length, W)
    lo, hi = rear_x + vehicle.rear + margin, rear_x + ell - vehicle.front - margin
    goal = Pose(lo + where * (hi - lo), curb_y + c + 0.5 * W, 0.0)
    label = name or (f"slot-{vehicle_label(vehicle)}-x{factor:g}-gap{100 * c / W:g}pc-"
                     f"{next((w for w, f in PLACES.items() if f == where), f'at{where:g}')}")

    def attempt(rng: np.random.Generator) -> Drawn | None:
        x = rng.uniform(vehicle.length, rear_x - block - vehicle.length)
        y = rng.uniform(curb_y + D + 0.5 * W + 0.1 * k, top - 0.5 * W - 0.1 * k)
        start = _pose((x, y), rng.uniform(-20 * _DEG, 20 * _DEG))
        note = (f"a parallel slot {ell:.3f} m long = {factor:g} x the tightest slot {bound.length:.3f} m the "
                f"{vehicle.length:g} x {W:g} m body (R = {vehicle.turning_radius:g}, tracking point {vehicle.rear:g} "
                f"m from the rear) enters with at most five cusps by greedy shuffles (starplanner/suites/shuffle.py) "
                f"at a curb gap of {c:.3g} m ({100 * c / W:g}% of the width); the goal {where:g} of the way along "
                f"the slot's slack; start in the lane behind it; witness: into the slot's rear end by shuffles, then "
                f"straight along the curb to the goal")

        def witness():
            from starplanner.world import World

            probe = World(bounds, (curb, *blocks), vehicle).checker
            inside = shuffle_witness(probe, goal, rear_x, curb_y, D)
            if inside is None:
                return None
            s0 = inside.start  # lined up behind it first: a long nose does not swing into the front block
            return chain(vehicle, [start, Pose(s0.x - 2 * vehicle.length, s0.y, s0.theta), s0]) + inside

        return _keep(label, bounds, [curb, *blocks], vehicle, start, goal, note, witness)

    return _draw(label, seed, attempt)


def place_label(where: float) -> str:
    return next((w for w, f in PLACES.items() if math.isclose(f, where)), f"at{where:g}")
