"""The `hard` suite family: scenes that need planning.

Every scene here is built so that (1) its direct path (the obstacle-free shortest Reeds-Shepp path, Dubins for a
vehicle that cannot reverse) collides, and (2) it is solvable: each generator builds, from the geometry alone,
a *witness* path from start to goal (Reeds-Shepp or Dubins pieces through waypoints the geometry dictates, or the
exact S-manoeuvre of `slot.py`) and keeps a draw only when the shared checker finds the witness free. A draw
failing either test is redrawn from the same random stream, so a seed fixes the scene. The witness is no
planner's answer and no planner chose the scenes; it only proves that every scene can be solved.

Families (one suite each; every generator takes an integer seed or a numpy Generator):

- `hard-gaps`: a gap of body width + 10 to 40 cm in a straight wall across the room, start and goal a few metres
  off the gap's axis with headings 30 to 135 deg off it (`gap_scene`);
- `hard-diagonal`: the same gaps in walls tilted 30, 45 and 60 deg, and a 45 deg wall with open ends that can be
  driven round (`gap_scene`);
- `hard-bays`: perpendicular and 45 deg bays off a lane, nose in and reverse in, both vehicles, from generous down
  to 5 cm wider than the body (`bay_scene`);
- `hard-parallel`: parallel slots 1.05, 1.1, 1.25 and 1.5 times the tightest slot of `slot.py`, both vehicles
  (`parallel_scene`);
- `hard-deadends`: corridors with a closed end, the start facing the end or the goal at the end facing out
  (`dead_end_scene`);
- `hard-forward`: a forward-only vehicle with the goal behind a wall it must loop round (`forward_scene`), the
  rear-axle car's among them;
- `hard-racks`: warehouse racks whose aisles are 1.05 or 1.25 times the width the vehicle needs for a centred
  quarter turn between aisles (`aisle_turn_width`), start and goal in different aisles (`racks_scene`);
- `hard-clutter`: 34 to 40 random convex and non-convex polygons, start and goal far apart (`clutter_scene`);
- `hard-slots`: parallel slots 1.05 and 1.25 times the tightest slot the vehicle enters with at most five cusps
  (`shuffle.py`) at a curb gap of a quarter and of 2% of its width, the goal centred, at the slot's front or rear
  end, for the three vehicles (`slots.slot_scene`);
- `hard-axle`: the same generators for a car whose tracking point is its rear axle (`vehicles.AXLE_CAR`, beyond
  the paper: 4.7 x 1.9 m, 0.93 m rear overhang, R = 3 m): gaps, a diagonal gap, bays nose in and reverse in,
  dead ends, racks and clutter (its forward-only loop is in `hard-forward`, its parallel slots in the slot
  suites).

The committed instances use the fixed seeds of the `_SPECS` tables below (`hard_seeds()` lists them); the
`heldout` family (`heldout.py`) draws the same generators with seeds reserved for evaluation. Distances scale with
the vehicle (`_scale`: 1 for SMALL, R/2 for CAR), so the two vehicles meet the same scene at their own size.
"""

from __future__ import annotations

import dataclasses
from functools import cache

from starplanner.scene import Scene
from starplanner.suites.drawing import _DEG, Drawn, chain, vehicle_label
from starplanner.suites.hard_gaps import gap_scene, gap_world
from starplanner.suites.hard_pockets import bay_scene, dead_end_scene, parallel_scene
from starplanner.suites.hard_rooms import aisle_turn_width, clutter_scene, forward_scene, racks_scene
from starplanner.suites.slots import PLACES, slot_scene
from starplanner.suites.vehicles import AXLE_CAR, CAR, SMALL

__all__ = ["FAMILIES", "Drawn", "aisle_turn_width", "bay_scene", "chain", "clutter_scene", "dead_end_scene", "drawn",
           "forward_scene", "gap_scene", "gap_world", "hard_seeds", "hard_suite", "parallel_scene", "racks_scene",
           "vehicle_label"]

# -- bays and dead ends: pockets off a lane or a yard ---------------------------------------------------------


# -- forward-only: the goal behind a wall --------------------------------------------------------------------


# -- dense clutter --------------------------------------------------------------------------------------------


# -- the committed instances: fixed seeds ---------------------------------------------------------------------

_GAP_WIDTHS = {SMALL: (0.7, 0.8, 0.9, 1.0), CAR: (1.9, 2.2)}
AXLE_FORWARD = dataclasses.replace(AXLE_CAR, can_reverse=False)
_SPECS: dict[str, tuple[tuple, ...]] = {
    # (seed, generator, args, kwargs)
    "gaps": tuple((51_000 + 10 * i + r, gap_scene, (w,), {"vehicle": SMALL, "name": f"gap-small-{w:g}m-{r}"})
                  for i, w in enumerate(_GAP_WIDTHS[SMALL]) for r in range(2))
    + tuple((51_100 + i, gap_scene, (w,), {"vehicle": CAR}) for i, w in enumerate(_GAP_WIDTHS[CAR])),
    "diagonal": tuple((52_000 + 10 * i + j, gap_scene, (w,), {"vehicle": SMALL, "tilt": tilt * _DEG})
                      for i, tilt in enumerate((30, 45, 60)) for j, w in enumerate(_GAP_WIDTHS[SMALL]))
    + ((52_100, gap_scene, (0.9,), {"vehicle": SMALL, "tilt": 45 * _DEG, "open_ends": True}),),
    "bays": tuple((53_000 + 100 * vi + 10 * ai + 2 * wi + ri, bay_scene, (v, w),
                   {"angle": angle * _DEG, "reverse_in": bool(ri)})
                  for vi, (v, widths) in enumerate(((SMALL, (1.2, 0.8, 0.65)), (CAR, (3.0, 2.2, 1.85))))
                  for ai, angle in enumerate((90, 45)) for wi, w in enumerate(widths) for ri in range(2)),
    "parallel": tuple((54_000 + 10 * vi + fi, parallel_scene, (v, f), {})
                      for vi, v in enumerate((SMALL, CAR)) for fi, f in enumerate((1.05, 1.1, 1.25, 1.5))),
    "deadends": tuple((55_000 + 100 * vi + 10 * wi + si, dead_end_scene, (v, w, bool(si)), {})
                      for vi, (v, widths) in enumerate(((SMALL, (0.9, 1.6, 2.4)), (CAR, (2.5, 5.0))))
                      for wi, w in enumerate(widths) for si in range(2)),
    "forward": tuple((56_000 + 10 * vi + r, forward_scene, (v,), {"name": f"forward-{vehicle_label(v)}-{r}"})
                     for vi, v in enumerate((SMALL, CAR)) for r in range(2))
    + ((59_600, forward_scene, (AXLE_FORWARD,), {"name": "forward-axlecar-fwd-0"}),),
    "racks": tuple((57_000 + 100 * vi + 10 * fi + r, racks_scene, (v, f),
                    {"name": f"racks-{vehicle_label(v)}-x{f:g}-{r}"})
                   for vi, (v, reps) in enumerate(((SMALL, 2), (CAR, 1))) for fi, f in enumerate((1.05, 1.25))
                   for r in range(reps)),
    "clutter": tuple((58_000 + 10 * vi + r, clutter_scene, (v,), {"name": f"clutter-{vehicle_label(v)}-{r}"})
                     for vi, (v, reps) in enumerate(((SMALL, 4), (CAR, 2))) for r in range(reps)),
    "axle": (
        *((59_000 + i, gap_scene, (w,), {"vehicle": AXLE_CAR}) for i, w in enumerate((2.0, 2.3))),
        (59_010, gap_scene, (2.2,), {"vehicle": AXLE_CAR, "tilt": 45 * _DEG}),
        *((59_100 + 10 * ai + 2 * wi + ri, bay_scene, (AXLE_CAR, w), {"angle": angle * _DEG, "reverse_in": bool(ri)})
          for ai, (angle, widths) in enumerate(((90, (3.1, 2.0)), (45, (2.3,))))
          for wi, w in enumerate(widths) for ri in range(2)),
        *((59_300 + 10 * wi + si, dead_end_scene, (AXLE_CAR, w, bool(si)), {})
          for wi, w in enumerate((2.6, 5.0)) for si in range(2)),
        (59_400, racks_scene, (AXLE_CAR, 1.25), {"name": "racks-axlecar-x1.25-0"}),
        *((59_500 + r, clutter_scene, (AXLE_CAR,), {"name": f"clutter-axlecar-{r}"}) for r in range(2)),
    ),
    "slots": tuple((60_000 + 10 * vi + ci, slot_scene, (v, factor, gap, PLACES[where]), {})
                   for vi, v in enumerate((SMALL, CAR, AXLE_CAR))
                   for ci, (gap, factor, where) in enumerate(((None, 1.05, "centre"), (None, 1.25, "front"),
                                                              (0.02, 1.05, "centre"), (0.02, 1.25, "rear")))),
}
FAMILIES = tuple(_SPECS)


def hard_seeds() -> dict[str, tuple[int, ...]]:
    """The seeds of the committed `hard` instances.

    Returns
    -------
    dict of str to tuple of int
        Per family (`FAMILIES`), the seed of each instance, in suite order.
    """
    return {family: tuple(spec[0] for spec in specs) for family, specs in _SPECS.items()}


@cache
def drawn(family: str) -> tuple[Drawn, ...]:
    """The committed instances of one family, with their witnesses (built once, then cached).

    Parameters
    ----------
    family : str
        One of `FAMILIES`.

    Returns
    -------
    tuple of Drawn
        In suite order.
    """
    return tuple(gen(seed, *args, **kwargs) for seed, gen, args, kwargs in _SPECS[family])


def hard_suite(family: str, n: int) -> list[Scene]:
    """The scenes of the suite `hard-<family>`.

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
