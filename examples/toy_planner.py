"""A complete planner in one file: straight ahead when the goal lies on the start heading, else the shortest
Reeds-Shepp (or, for a car that cannot reverse, Dubins) curve; solved only if the swept body stays clear of
everything. Use it with `starplanner plan SCENE --plugin examples/toy_planner.py --planner toy-straight-or-rs`."""

from __future__ import annotations

import math

from starplanner.params import number
from starplanner.path import Path, line
from starplanner.planner import Planner, PlanResult, Termination, failed, solved
from starplanner.registry import register
from starplanner.scene import Scene
from starplanner.steering import dubins, reeds_shepp


@register("toy-straight-or-rs")
class StraightOrReedsShepp(Planner):
    description = "Example planner: a straight line if the goal lies ahead on the start heading, else one curve"
    deterministic = True  # the seed changes nothing: a study runs it once per scene
    parameters = (  # declared once: checked by the constructor, listed by `planners --params`, set by --param
        number("heading_tolerance", 1e-9, "how far off the start heading (rad) the goal may lie and still be "
               "'straight ahead'", low=0.0, high=math.pi),
    )

    def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
        s, g, r = scene.start, scene.goal, scene.vehicle.turning_radius
        bearing = math.atan2(g.y - s.y, g.x - s.x)
        if max(s.heading_error(g), abs(math.remainder(bearing - s.theta, 2 * math.pi))) <= self.heading_tolerance:
            path = Path([line(s, s.distance(g))])
        elif scene.vehicle.can_reverse:
            path = reeds_shepp.shortest_path(s, g, r)
        else:
            path = dubins.shortest_word(s, g, r).to_path(s, r)
        if stop():  # nothing here takes long; a planner that loops asks `stop()` on every round
            return failed("time limit reached")
        hit = scene.checker.first_collision(path)
        if hit is not None:  # a reason a person can act on; the path is kept for a look
            return failed(f"the path meets {hit.what} at s = {hit.s:.2f} m", rejected_path=path)
        return solved(path)  # Planner.plan validates it once more before anyone sees it
