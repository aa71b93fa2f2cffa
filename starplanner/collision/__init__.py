"""The one collision model every planner and the validator share (`checker.CollisionChecker`).

The footprint is the `length x width` rectangle reaching `front` ahead of the tracking point and `rear` behind it
(centred on it in the paper's model, `Vehicle.rear_overhang`). A pose is valid when the
footprint lies inside the workspace bounds and does not overlap any obstacle's interior (touching is
allowed; a margin of `contact_tolerance` absorbs floating-point noise at exact contacts).

Paths are checked by sweeping, not by spot checks: between consecutive samples the region the body can
cover is enclosed in the convex hull of the two footprints, each grown by the largest sagitta any body
point's circular motion can have over that interval. For a line the hull of the two end footprints is the
swept area exactly, so a line is one hull however long; arcs are split so that the sagitta stays below
`sweep_tolerance`. Nothing between samples is missed. A hull that hits is split into finer hulls until one
shorter than the tolerance hits (a collision) or none does (an arc's coarse hull reaches beyond its sweep on the
turn's inner side), so the check is conservative by about that tolerance.

Memory and time are bounded whatever the path: hulls are built and tested in chunks of `SWEEP_CHUNK`, and a
path needing more than `MAX_SWEEP_HULLS` hulls (arcs turning millions of times, or a body tiny against its
turning radius) is refused with `SweepTooLarge` before anything is allocated.
"""

from starplanner.collision.checker import GRID_CELL, CollisionChecker
from starplanner.collision.footprint import footprint, footprint_corners, sampling_margin
from starplanner.collision.sweep import MAX_SWEEP_HULLS, SWEEP_CHUNK, Collision, SweepTooLarge

__all__ = ["GRID_CELL", "MAX_SWEEP_HULLS", "SWEEP_CHUNK", "Collision", "CollisionChecker", "SweepTooLarge",
           "footprint", "footprint_corners", "sampling_margin"]
