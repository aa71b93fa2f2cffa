"""star-plus's shortener as a post-processor for any planner: `<planner>+shortcut` (e.g. `hybrid-astar+shortcut`).

The planner runs as it would, with 90% of the time limit; its path is then shortened exactly as star-plus shortens
its own guides (`guides.shorten_one`: the DAG of the path's poses every turning radius with exact Reeds-Shepp /
Dubins connections, gates where it passes a gap, each piece kept only where the shared sweep finds it free; then
`improve.refine`'s passes), with star-plus's default settings, within what is left of the limit. The shortened path
replaces the planner's only when it costs less (length + one turning radius per cusp); the time spent counts as
planning time (it is inside `plan`). So a comparison can show how much of star-plus's advantage is its guide and
how much its shortener: the shortener is the same code.
"""

from __future__ import annotations

from dataclasses import replace

from starplanner.planner import PlanResult, Termination
from starplanner.plus.settings import PlusSettings
from starplanner.registry import register_post
from starplanner.scene import Scene

SHARE = 0.9  # of the time limit the planner itself gets; the shortener has the rest
DEFAULTS = PlusSettings()  # the settings star-plus itself has by default


def shorten(path, scene: Scene, stop: Termination, settings: PlusSettings = DEFAULTS):
    """`path` shortened by star-plus's shortener (module docstring), or the path itself where that is not cheaper
    (length + `cusp_cost` * R per cusp). Returns the path and whether the shortener improved it."""
    from starplanner.plus import guides, improve
    from starplanner.plus.run import PlusRun

    run = PlusRun.of(scene, settings)
    raw = run.add(path, "raw")
    guides.shorten_one(run, "shortened", path, False, False, None, stop)
    best = improve.refine(run, stop)
    return best.path, best is not raw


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
            stats = {**result.stats, "raw_length": raw.length, "raw_cusps": raw.cusps, "shortened": improved}
            return replace(result, path=path, stats=stats)

    Shortened.__name__ = Shortened.__qualname__ = f"{base.__name__}Shortcut"
    Shortened.__module__ = __name__
    return Shortened


register_post("shortcut", with_shortcut)
