"""`star-plus` (beyond the paper): the paper's pipeline as a guide, made short and footprint-exact.

The reproduction (`star-paper`, `star`, `star-reverse`) is unchanged; `star-plus` composes its public stages
with exact local connections, the shared footprint sweep judging every piece. Its phases, in order, each a
function of its own module (`run.plan_plus` puts them together; `PlusSettings` holds every knob):

1. **Direct** (`direct.direct`): the cheapest free obstacle-free word (Reeds-Shepp, Dubins driven either way),
   ranked by length + cusp cost; returned at once where nothing can beat it.
2. **Guides** (`guides.plan_guides`, `guides.shorten_guides`): the paper's stages 1-3 give PA, for the car's disc
   (eqs. 1-5) and for a disc of half the body's width plus `margin`, with R and with R / 8 (a stand-in level only
   where its PA is shorter by `route_gain` * R than the paper level's); a level's guide is PS where its fillets
   fit, else PA as a polyline, else its PC. Each guide's poses (every `step` * R; reversed twins where an end faces
   away, `flip`) and gate poses where it passes a gap (`gates.py`) are the nodes of a DAG whose edges are the
   guide's pieces and exact Reeds-Shepp / Dubins words, each swept by the shared checker (`shortcut.py`); the
   cheapest chain is a candidate. Where no guide gives a chain, one more level with a wider margin.
3. **Ends** (`endphase.end_phase`): at a tight start or goal (a bay, a slot, a dead end, a touching contact) whose
   guides gave no path of fewer than two cusps, the end planner's exits (a bounded search over exact strokes
   rooted at the end) as extra DAG nodes; where no guide reaches that end, guides planned from its exits; where
   nothing else gave a path, the best detours (`detour`) or every candidate came from exits (no guide reached an
   end: a touching start), the end planner's search to the goal.
4. **Star** (`direct.star_answer`): `star`'s own path, as it is and shortened: never weaker than the paper's
   planner.
5. **Refinement and anytime** (`improve.py`): more DAG passes over the `refine_top` cheapest options of distinct
   sources; with `anytime`, the rest of the time
   limit (or `rounds`) spent improving it, never worse, every improvement in `PlanResult.convergence`.

Every candidate is ranked by length + `cusp_cost` * R per cusp (default one turning radius per cusp, about what
a cusp costs a real car in time). Every bound is a count (pipeline runs, DAG nodes and words a node, end-planner
expansions, anytime rounds), so the result does not depend on the machine's speed; the only clock is the time
limit (default 10 s), past which no new phase starts, a DAG pass takes only fixed edges and the searches stop.
"""

from __future__ import annotations

from typing import ClassVar

from starplanner.planner import Planner, PlanResult, Termination
from starplanner.plus.run import plan_plus
from starplanner.plus.settings import PlusSettings
from starplanner.registry import register
from starplanner.scene import Scene


@register("star-plus")
class StarPlusPlanner(Planner):
    """The paper's pipeline as a guide, shortened by exact Reeds-Shepp connections through gates, with the end
    planner at tight ends (the module docstring lists the phases). Parameters: `PlusSettings`
    (`starplanner planners --params star-plus`)."""

    name = "star-plus"
    deterministic = True
    default_time_limit: ClassVar[float] = 10.0
    description = ("star's pipeline as a guide + exact Reeds-Shepp shortening through gates, an end planner at "
                   "tight ends, star's own answer; footprint-exact, optionally anytime (beyond the paper)")
    parameters = PlusSettings.parameters()

    @property
    def settings(self) -> PlusSettings:
        return PlusSettings(**self.params())

    def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
        return plan_plus(scene, self.settings, stop)
