"""The paper's planner as registered planners: `star` and `star-paper`, two presets of `StarSettings`.

The pipeline itself is `pipeline.plan_pipeline` (section 3 end to end); a planner here only chooses its settings
(declared once, in `StarSettings`) and its leg policy, and turns the pipeline's `StarResult` into a `PlanResult`.
"""

from __future__ import annotations

from typing import ClassVar

from starplanner.params import with_defaults
from starplanner.planner import Planner, PlanResult, Termination, failed, solved, timed_out
from starplanner.registry import register
from starplanner.scene import Scene
from starplanner.star.assemble import PAPER_LEGS, LegPolicy
from starplanner.star.pipeline import StarSettings, plan_pipeline

__all__ = ["PAPER", "STAR", "StarPaperPlanner", "StarPlanner"]

STAR = StarSettings()  # the exact shortest PA, the minimal Star rule, offset spikes clipped at 2z
PAPER = StarSettings(rule="paper", search="taha", mitre_limit=None, centring_rule="paper")  # as printed


@register("star")
class StarPlanner(Planner):
    """The paper's planner (section 3) with the provably optimal PA search and the minimal Star rule.

    Its parameters are `StarSettings`' (`starplanner planners --params star`): the Star rule, the PA search and
    its candidates, the most arcs of one maneuver, the centring move and its rule, the reduced visibility graph,
    and the mitre limit that clips the offset spikes of very sharp vertices (none keeps every vertex, as the
    paper does)."""

    deterministic = True
    default_time_limit = 10.0  # s, where plan() is given none: every loop that can take long checks it
    description = "Paper's planner: offset, visibility PA (Dijkstra), fillets, R-geodesics / minimal Star rule"
    parameters = StarSettings.parameters()
    legs: ClassVar[LegPolicy] = PAPER_LEGS  # how PS may be driven (the paper: forward)

    @property
    def settings(self) -> StarSettings:
        return StarSettings(**self.params())

    def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
        res = plan_pipeline(scene, self.settings, stop=stop, legs=self.legs)
        art = res.artefacts
        artefacts = {"star": art}
        stats = {"pa_tried": art.pa_tried, "legs": art.legs.label, **{f"time_{k}": v for k, v in art.timings.items()}}
        source = art.pa_source.value if art.pa_source is not None else None
        if res.path is None:
            if stop():
                return timed_out(res.reason or "time limit reached", artefacts=artefacts, stats=stats, source=source)
            return failed(res.reason or "no path", artefacts=artefacts, stats=stats, source=source)
        return solved(res.path, artefacts=artefacts, stats=stats, source=source)


@register("star-paper")
class StarPaperPlanner(StarPlanner):
    """The paper as printed: Taha's algorithm on appendix I's matrix (checked against the exact search; `source`
    and the artefacts' `pa_source` say which gave PA), the 2^n-arc Star rule (eqs. 7-8), every mitre vertex kept,
    and the centring move to the largest d_min on the heading's line."""

    description = "Paper's planner as printed: Taha's algorithm (appendix I) and the 2^n-arc Star rule (eqs. 7-8)"
    parameters = with_defaults(StarSettings.parameters(), rule=PAPER.rule, search=PAPER.search,
                               mitre_limit=PAPER.mitre_limit, centring_rule=PAPER.centring_rule)
