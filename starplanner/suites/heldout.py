"""The `heldout` family: the `hard` generators drawn with seeds reserved for evaluation.

These seeds are for evaluation only: no constant of any planner may be chosen by looking at them, nor at the
scenes, results or plots they produce. Develop and tune on the `hard` suites (their seeds are in `hard._SPECS`);
report the `heldout` suites beside them, so that a planner tuned to the committed instances shows it.

Each held-out scene draws its parameters (gap width and wall tilt, bay width, angle and direction, slot factor,
vehicle) from its seed's random stream, then the scene itself from the same stream, with the generators of
`hard.py` (the same acceptance: direct path colliding, witness free). `heldout-axle` does so for the rear-axle car
(`vehicles.AXLE_CAR`), its kind of scene drawn too. `HELDOUT_SEEDS` is the one place the seeds
are written; the suites take consecutive slices of it (`_SLICES`).
"""

from __future__ import annotations

import dataclasses
import math
from functools import cache

import numpy as np

from starplanner.scene import Scene
from starplanner.suites import hard
from starplanner.suites.hard import Drawn
from starplanner.suites.slots import slot_scene
from starplanner.suites.vehicles import AXLE_CAR, CAR, SMALL

HELDOUT_SEEDS: tuple[int, ...] = tuple(range(9_100_000, 9_100_044))
"""These seeds are for evaluation only: no constant of any planner may be chosen by looking at them (or at the
scenes and results they produce). They are disjoint from every seed the `hard` suites use (tests/test_suites.py)."""

_SLICES = {"gaps": (0, 8), "bays": (8, 16), "parallel": (16, 20), "clutter": (20, 26), "axle": (26, 36),
           "slots": (36, 44)}


def _gap(seed: int, i: int) -> Drawn:
    rng = np.random.default_rng(seed)
    width = float(rng.choice([0.7, 0.8, 0.9, 1.0]))
    tilt_deg = float(rng.choice([0, 30, 45, 60]))  # degrees for the name; the generator takes radians
    kind = "gap" if tilt_deg == 0 else f"gap-diag{tilt_deg:g}"
    return hard.gap_scene(rng, width, SMALL, math.radians(tilt_deg), name=f"heldout-{kind}-small-{width:g}m-{i}")


def _bay(seed: int, i: int) -> Drawn:
    rng = np.random.default_rng(seed)
    vehicle = SMALL if rng.uniform() < 0.5 else CAR
    angle_deg = float(rng.choice([90, 45]))  # degrees for the name; the generator takes radians
    reverse_in = bool(rng.uniform() < 0.5)
    width = round(vehicle.width + float(rng.uniform(0.05, 0.9 * vehicle.width)), 2)
    kind = "bay" if angle_deg == 90 else f"bay{angle_deg:g}"
    name = f"heldout-{kind}-{hard.vehicle_label(vehicle)}-{width:g}m-{'reverse' if reverse_in else 'nose'}-{i}"
    return hard.bay_scene(rng, vehicle, width, math.radians(angle_deg), reverse_in, name=name)


def _parallel(seed: int, i: int) -> Drawn:
    rng = np.random.default_rng(seed)
    vehicle = SMALL if rng.uniform() < 0.5 else CAR
    factor = round(float(rng.uniform(1.05, 1.5)), 2)
    name = f"heldout-parallel-{hard.vehicle_label(vehicle)}-x{factor:g}-{i}"
    return hard.parallel_scene(rng, vehicle, factor, name=name)


def _clutter(seed: int, i: int) -> Drawn:
    rng = np.random.default_rng(seed)
    vehicle = CAR if rng.uniform() < 0.3 else SMALL
    return hard.clutter_scene(rng, vehicle, name=f"heldout-clutter-{hard.vehicle_label(vehicle)}-{i}")


def _axle(seed: int, i: int) -> Drawn:
    """The rear-axle car (`AXLE_CAR`) in a gap, a bay, a dead end or clutter, drawn from the seed's stream."""
    rng = np.random.default_rng(seed)
    v, kind = AXLE_CAR, str(rng.choice(["gap", "bay", "deadend", "clutter"]))
    if kind == "gap":
        width = round(v.width + float(rng.uniform(0.1, 0.4)), 2)
        tilt_deg = float(rng.choice([0, 30, 45]))
        return hard.gap_scene(rng, width, v, math.radians(tilt_deg),
                              name=f"heldout-gap{'' if tilt_deg == 0 else f'-diag{tilt_deg:g}'}-axlecar-{width:g}m-{i}")
    if kind == "bay":
        angle_deg = float(rng.choice([90, 45]))
        reverse_in = bool(rng.uniform() < 0.5)
        width = round(v.width + float(rng.uniform(0.05, 0.6 * v.width)), 2)
        name = (f"heldout-bay{'' if angle_deg == 90 else f'{angle_deg:g}'}-axlecar-{width:g}m-"
                f"{'reverse' if reverse_in else 'nose'}-{i}")
        return hard.bay_scene(rng, v, width, math.radians(angle_deg), reverse_in, name=name)
    if kind == "deadend":
        width = round(v.width + float(rng.uniform(0.3, 1.6 * v.width)), 2)
        start_inside = bool(rng.uniform() < 0.5)
        name = f"heldout-deadend-axlecar-{width:g}m-{'start' if start_inside else 'goal'}-inside-{i}"
        return hard.dead_end_scene(rng, v, width, start_inside, name=name)
    return hard.clutter_scene(rng, v, name=f"heldout-clutter-axlecar-{i}")


def _slot(seed: int, i: int) -> Drawn:
    """A slot for one of the three vehicles: curb gap, length and goal drawn from the seed's stream."""
    rng = np.random.default_rng(seed)
    vehicle = (SMALL, CAR, AXLE_CAR)[int(rng.integers(3))]
    gap = round(float(rng.uniform(0.02, 0.25)), 3)
    factor = round(float(rng.uniform(1.05, 1.5)), 2)
    where = round(float(rng.uniform(0.0, 1.0)), 2)
    name = f"heldout-slot-{hard.vehicle_label(vehicle)}-x{factor:g}-gap{100 * gap:g}pc-at{where:g}-{i}"
    return slot_scene(rng, vehicle, factor, gap, where, name=name)


_MAKERS = {"gaps": _gap, "bays": _bay, "parallel": _parallel, "clutter": _clutter, "axle": _axle, "slots": _slot}
FAMILIES = tuple(_SLICES)


def heldout_seeds(family: str) -> tuple[int, ...]:
    """The seeds of the suite `heldout-<family>`.

    Parameters
    ----------
    family : str
        One of `FAMILIES`.

    Returns
    -------
    tuple of int
        A slice of `HELDOUT_SEEDS`, one seed a scene.
    """
    a, b = _SLICES[family]
    return HELDOUT_SEEDS[a:b]


@cache
def drawn(family: str) -> tuple[Drawn, ...]:
    """The held-out instances of one family, with their witnesses (built once, then cached).

    Parameters
    ----------
    family : str
        One of `FAMILIES`.

    Returns
    -------
    tuple of Drawn
        One per seed of `heldout_seeds(family)`, each recording its seed.
    """
    make = _MAKERS[family]
    return tuple(dataclasses.replace(make(seed, i), seed=seed) for i, seed in enumerate(heldout_seeds(family)))


def heldout_suite(family: str, n: int) -> list[Scene]:
    """The scenes of the suite `heldout-<family>`, for evaluation only (module docstring).

    Parameters
    ----------
    family : str
        One of `FAMILIES`.
    n : int
        At most this many.

    Returns
    -------
    list of Scene
        Headline scenes: every direct path collides.
    """
    return [d.scene for d in drawn(family)][: max(n, 0)]

