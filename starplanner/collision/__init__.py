"""The one collision model every planner and the validator share (`checker.CollisionChecker`).

The footprint is the rectangle from `rear` behind the tracking point to `front` ahead of it, `width / 2` to
either side (`footprint.body_box`; `Vehicle.rear_overhang` places it, centred in the paper's model). A pose is
valid when the footprint lies inside the workspace bounds and does not overlap any obstacle's interior (touching is
allowed; a margin of `contact_tolerance` absorbs floating-point noise at exact contacts).

Paths are checked by sweeping, not by spot checks: between consecutive samples the region the body can
cover is enclosed in the convex hull of the two footprints, each grown by the largest sagitta any body
point's circular motion can have over that interval. For a line the hull of the two end footprints is the
swept area exactly, so a line is one hull however long; arcs are split so that the sagitta stays below
`sweep_tolerance`. Nothing between samples is missed. A hull that hits is split into finer hulls until one
shorter than the tolerance hits (a collision) or none does (an arc's coarse hull reaches beyond its sweep on the
turn's inner side), so the check is conservative by about that tolerance.

Two implementations give these verdicts: the compiled narrow phase (`compiled`, `prepared`, `_narrow_kernel`,
`_path_kernel`: one compiled call per batch of poses or per path) and the shapely reference (`ReferenceChecker`,
`sweep`, `broad_phase`), which the tests hold the compiled one to and which answers where numba is switched off.

Memory and time are bounded whatever the path: a path needing more than `MAX_SWEEP_HULLS` hulls (arcs turning
millions of times, or a body tiny against its turning radius) is refused with `SweepTooLarge` (the reference
builds and tests its hulls in chunks of `SWEEP_CHUNK`; the compiled sweep holds none).
"""

from starplanner.collision.checker import CollisionChecker, ReferenceChecker
from starplanner.collision.footprint import body_box, body_reach, footprint, footprint_corners, sampling_margin
from starplanner.collision.sweep import MAX_SWEEP_HULLS, SWEEP_CHUNK, Collision, SweepTooLarge

__all__ = ["MAX_SWEEP_HULLS", "SWEEP_CHUNK", "Collision", "CollisionChecker", "ReferenceChecker", "SweepTooLarge",
           "body_box", "body_reach", "footprint", "footprint_corners", "sampling_margin"]
