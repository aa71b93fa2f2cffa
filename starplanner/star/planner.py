"""The registered star planners and their parameters: `star`, `star-paper`, `star-reverse`.

The pipeline itself is `pipeline.plan_pipeline` (section 3 end to end); this module only chooses its
settings.
"""

from __future__ import annotations

import time

from starplanner.planner import TIMEOUT, Planner, PlanResult, failed, register, solved
from starplanner.scene import Scene
from starplanner.star.pipeline import CENTRING_RULES, plan_pipeline

__all__ = ["StarPaperPlanner", "StarPlanner", "StarReversePlanner"]


@register("star")
class StarPlanner(Planner):
    """The paper's planner (section 3) with the provably optimal search and the minimal Star rule.

    `mitre_limit` (default 2) clips the offset spikes of very sharp vertices (see offset.py); None keeps
    every vertex as the paper does. `reverse` (beyond the paper, off by default): where the start or goal
    heading faces against PS, drive that leg of PS in reverse with one reversal placed where there is room
    along PS (`reversal_points`), instead of turning round on the spot in a tight end; candidates are then
    ranked by cusps, then length (see `assemble.join_headings`). `max_arcs` caps the arcs of one Star
    maneuver or reversal (an end that would need more is refused as "no room"). `centring_rule`: `steps`
    (fixed steps, the default here) or `paper` (the move to the largest d_min; centring.py)."""

    deterministic = True
    default_time_limit = 10.0  # s, where plan() is given none: every loop that can take long checks it
    description = "Paper's planner: offset, visibility PA (Dijkstra), fillets, R-geodesics / minimal Star rule"

    def __init__(self, rule: str = "minimal", search: str = "dijkstra", k_paths: int = 8, max_arcs: int = 16,
                 centring: bool = True, reduced: bool = True, mitre_limit: float | None = 2.0,
                 reverse: bool = False, centring_rule: str = "steps"):
        if rule not in ("minimal", "paper"):
            raise ValueError(f"rule must be 'minimal' or 'paper', got {rule!r}")
        if search not in ("dijkstra", "taha"):
            raise ValueError(f"search must be 'dijkstra' or 'taha', got {search!r}")
        for name, value in (("k_paths", k_paths), ("max_arcs", max_arcs)):
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
        self.rule, self.search, self.k_paths, self.max_arcs = rule, search, k_paths, max_arcs
        self.centring, self.reduced = bool(centring), bool(reduced)
        if mitre_limit is not None and not mitre_limit >= 1.0:
            raise ValueError("mitre_limit must be >= 1 or None")
        self.mitre_limit = mitre_limit
        self.reverse = bool(reverse)
        if centring_rule not in CENTRING_RULES:
            raise ValueError(f"centring_rule must be one of {', '.join(CENTRING_RULES)}, got {centring_rule!r}")
        self.centring_rule = centring_rule

    def _solve(self, scene: Scene, time_limit: float | None, seed: int | None) -> PlanResult:
        limit = time_limit if time_limit is not None else self.default_time_limit  # plan() passes it already
        deadline = time.perf_counter() + limit if limit else None
        path, art, reason = plan_pipeline(scene, rule=self.rule, search=self.search, k_paths=self.k_paths,
                                          max_arcs=self.max_arcs, centring=self.centring, reduced=self.reduced,
                                          mitre_limit=self.mitre_limit, deadline=deadline, reverse=self.reverse,
                                          centring_rule=self.centring_rule)
        artefacts = {"star": art}
        stats = {"pa_tried": art.pa_tried, "legs": art.legs.label,
                 "pa_source": art.pa_source.value if art.pa_source is not None else None,
                 **{f"time_{k}": v for k, v in art.timings.items()}}
        if path is None:
            if deadline is not None and time.perf_counter() > deadline:
                return PlanResult(TIMEOUT, reason=reason or "time limit reached", artefacts=artefacts,
                                  stats=stats)
            return failed(reason or "no path", artefacts=artefacts, stats=stats)
        return solved(path, artefacts=artefacts, stats=stats)


@register("star-paper")
class StarPaperPlanner(StarPlanner):
    """The paper as printed: Taha's algorithm on appendix I's matrix (checked against the exact search; the
    artefacts' `pa_source` and the stats say which gave PA), the 2^n-arc Star rule (eqs. 7-8), and the
    centring move to the largest d_min on the heading's line."""

    description = "Paper's planner as printed: Taha's algorithm (appendix I) and the 2^n-arc Star rule (eqs. 7-8)"

    def __init__(self, rule: str = "paper", search: str = "taha", mitre_limit: float | None = None,
                 centring_rule: str = "paper", **kw):
        super().__init__(rule=rule, search=search, mitre_limit=mitre_limit, centring_rule=centring_rule, **kw)


@register("star-reverse")
class StarReversePlanner(StarPlanner):
    """`star` with the reverse option on: legs of PS driven in reverse where an end faces against PS."""

    description = "star, plus legs of PS driven in reverse with one reversal where there is room (beyond the paper)"

    def __init__(self, reverse: bool = True, **kw):
        super().__init__(reverse=reverse, **kw)
