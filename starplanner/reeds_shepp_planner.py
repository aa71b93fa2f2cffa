"""`reeds-shepp`: the exact obstacle-free Reeds-Shepp shortest path, accepted only when it is collision-free.

It is the lower bound that comparisons quote, and the simplest planner that exercises the interface end to end.
"""

from __future__ import annotations

from starplanner.planner import Planner, PlanResult, Termination, failed, solved
from starplanner.registry import register
from starplanner.scene import Scene
from starplanner.steering import reeds_shepp


def ompl_distance(scene: Scene) -> float:
    """The same distance from OMPL's ReedsSheppStateSpace, kept in the artefacts as a cross-check."""
    s, g = scene.start, scene.goal
    return float(reeds_shepp.ompl_distance(scene.vehicle.turning_radius)((s.x, s.y, s.theta), (g.x, g.y, g.theta)))


@register("reeds-shepp")
class ReedsSheppPlanner(Planner):
    deterministic = True
    description = "Exact obstacle-free Reeds-Shepp shortest path; solved only if it is collision-free"

    def cannot_attempt(self, scene: Scene) -> str | None:
        return None if scene.vehicle.can_reverse else "the vehicle cannot reverse; Reeds-Shepp paths need reversing"

    def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
        word = reeds_shepp.shortest_word(scene.start, scene.goal, scene.vehicle.turning_radius)
        path = word.to_path(scene.start, scene.vehicle.turning_radius)
        artefacts = {"word": word.types, "segment_lengths": word.lengths, "ompl_distance": ompl_distance(scene)}
        hit = scene.checker.first_collision(path)
        if hit is not None:
            return failed(f"the Reeds-Shepp path collides with {hit.what} at s = {hit.s:.3f} m",
                          artefacts=artefacts, rejected_path=path)
        return solved(path, artefacts=artefacts)
