"""star-plus's shortener as a post-processor for any planner: `<planner>+shortcut` (e.g. `hybrid-astar+shortcut`).

The planner runs as it would, with 90% of the time limit; its path is then shortened as star-plus shortens its
own guides (`shortcut.shortcut`: a DAG of the path's poses every turning radius with exact Reeds-Shepp / Dubins
connections, each kept only where the shared sweep finds it free, ranked by length + one turning radius per
cusp; a second pass over the result), within what is left of the limit. The shortened path replaces the
planner's only when it costs less; the time spent counts as planning time (it is inside `plan`). So a comparison
can show how much of star-plus's advantage is its guide and how much its shortener.
"""

from __future__ import annotations

from dataclasses import replace

from starplanner.planner import PlanResult, Termination
from starplanner.plus.shortcut import ShortcutOptions, shortcut
from starplanner.registry import register_post
from starplanner.scene import Scene
from starplanner.steering import Steer

SHARE = 0.9  # of the time limit the planner itself gets; the shortener has the rest
PASSES = 2  # shortening passes over the path (star-plus: its guide's, then one refinement)


def shorten(path, scene: Scene, stop: Termination, cusp_cost: float = 1.0):
    """`path` shortened by exact connections (star-plus's shortener, `PASSES` passes at one node per turning
    radius), or the path itself where that is not cheaper (length + `cusp_cost` * R per cusp). Returns the path
    and the number of passes that improved it."""
    R = scene.vehicle.turning_radius
    steer = Steer(R, scene.vehicle.can_reverse)
    opts = ShortcutOptions(step=R, cusp_cost=cusp_cost * R, max_checks=2, stop=stop, flip=True)
    best, cost, improved = path, path.length + cusp_cost * R * path.cusps, 0
    for k in range(PASSES):
        if stop():
            break
        short, _ = shortcut(best, scene.start, scene.goal, scene.checker, steer, opts, guide_free=k > 0)
        if short is not None and short.length + cusp_cost * R * short.cusps < cost - 1e-9 * R:
            best, cost, improved = short, short.length + cusp_cost * R * short.cusps, improved + 1
    return best, improved


def with_shortcut(base: type) -> type:
    """`base` followed by `shorten` (see the module's docstring): a subclass with the same declared parameters."""

    class Shortened(base):
        description = f"{base.description}; then star-plus's exact Reeds-Shepp shortening (post-processing)"

        def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
            inner = stop if stop.deadline is None else stop.within(SHARE * stop.remaining())
            result = super()._solve(scene, inner, seed)
            if not result.solved or result.path is None:
                return result
            raw = result.path
            path, improved = shorten(raw, scene, stop)
            stats = {**result.stats, "raw_length": raw.length, "raw_cusps": raw.cusps, "shortened_passes": improved}
            return replace(result, path=path, stats=stats)

    Shortened.__name__ = Shortened.__qualname__ = f"{base.__name__}Shortcut"
    Shortened.__module__ = __name__
    return Shortened


register_post("shortcut", with_shortcut)
