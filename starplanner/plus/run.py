"""One star-plus call: what every phase shares (`PlusRun`) and the phases in their order (`plan_plus`).

Each phase is a function of its own module that takes the run and the termination condition: `direct.direct`,
`guides.plan_guides` with `guides.shorten_guides`, `endphase.end_phase` (the end planner at tight ends, and its
search to the goal as the last resort), `direct.star_answer` (the paper's planner, so star-plus is never weaker
than it) and `improve.refine` / `improve.anytime`. The run holds the candidates and what was learnt along the way;
it holds no planner and no termination condition.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from starplanner.path import Path
from starplanner.planner import PlanResult, Termination, failed, solved, timed_out
from starplanner.plus.settings import PlusSettings
from starplanner.plus.shortcut import ShortcutOptions
from starplanner.scene import Scene
from starplanner.steering import Steer


@dataclass(frozen=True)
class Option:
    """One path star-plus may return, with what made it and its cost."""

    cost: float  # length + cusp cost
    source: str  # which phase produced it: direct, ps / pa / pc (-halfwidth, -halfwidth-small-R), ends, search, star
    path: Path


@dataclass
class PlusRun:
    """One call's shared state: the scene, its settings and steering, the candidates found so far (`add`), the
    guides and skipped levels, stats, artefacts, reasons for failures and the convergence of the best."""

    scene: Scene
    settings: PlusSettings
    steer: Steer
    t0: float = field(default_factory=time.perf_counter)
    cands: list[Option] = field(default_factory=list)
    guides: list = field(default_factory=list)  # the guides planned so far (`guides.Guide`)
    skipped: list = field(default_factory=list)  # levels left for the anytime rounds
    corners: dict = field(default_factory=dict)  # level label -> (guide scene, CornerSource, PA length)
    star: object = None  # `star`'s own result (the paper level's PC, `guides.level_pc`), once planned
    refined: list[Option] = field(default_factory=list)
    stats: dict = field(default_factory=lambda: {"phases": []})
    artefacts: dict = field(default_factory=dict)
    reasons: list[str] = field(default_factory=list)
    convergence: list[tuple[float, float]] = field(default_factory=list)

    @classmethod
    def of(cls, scene: Scene, settings: PlusSettings) -> PlusRun:
        v = scene.vehicle
        return cls(scene, settings, Steer(v.turning_radius, v.can_reverse))

    @property
    def R(self) -> float:
        return self.scene.vehicle.turning_radius

    @property
    def cusp_m(self) -> float:
        """Metres per cusp."""
        return self.settings.cusp_cost * self.R

    def options(self, step: float | None = None) -> ShortcutOptions:
        return ShortcutOptions.of(self.settings, self.R, step)

    def cost(self, path: Path) -> float:
        return path.length + self.cusp_m * path.cusps

    @property
    def best(self) -> Option | None:
        return min(self.cands, key=lambda c: (round(c.cost, 9), c.source)) if self.cands else None

    def add(self, path: Path | None, source: str) -> Option | None:
        if path is None:
            return None
        before = self.best
        self.cands.append(Option(self.cost(path), source, path))
        if before is None or self.best.cost < before.cost:
            self.convergence.append((time.perf_counter() - self.t0, self.best.path.length))
        return self.cands[-1]

    def phase(self, label: str) -> None:
        self.stats["phases"].append(label)

    def tight(self) -> tuple[bool, bool]:
        """Whether the start and the goal are tight: the footprint within `open_clearance` widths of an obstacle."""
        s = self.scene
        c = s.checker.clearances(np.array([[p.x, p.y, p.theta] for p in (s.start, s.goal)]))
        limit = self.settings.open_clearance * s.vehicle.width
        return bool(c[0] < limit), bool(c[1] < limit)

    def detours(self) -> bool:
        """Whether there is no candidate, or the best costs more than `detour` times the shortest PA of the guides
        (a route the car follows poorly: a forward-only car facing away)."""
        best = self.best
        pa = min((g.pa_length for g in self.guides), default=math.inf)
        return best is None or best.cost > self.settings.detour * pa


def plan_plus(scene: Scene, settings: PlusSettings, stop: Termination) -> PlanResult:
    """star-plus on `scene` (the planner's `_solve`; `planner.py`'s docstring lists the phases)."""
    from starplanner.plus import direct, endphase, guides, improve

    run = PlusRun.of(scene, settings)
    if (found := direct.direct(run, stop)) is not None:
        return found
    levels = guides.levels(scene.vehicle, settings.margin)
    guides.shorten_guides(run, guides.plan_guides(run, levels, stop), stop)
    improve.refine(run, stop)
    if not [c for c in run.cands if c.source != "direct"] and not stop():
        guides.shorten_guides(run, guides.plan_guides(run, [guides.wide_level(scene.vehicle, settings.margin)],
                                                      stop, skip=False), stop)
    endphase.end_phase(run, stop)
    direct.star_answer(run, stop)
    best = improve.refine(run, stop)
    if best is None:
        reason = "; ".join(run.reasons)
        kw = {"stats": run.stats, "artefacts": run.artefacts}
        return timed_out("time limit reached: " + reason, **kw) if stop() else failed(reason, **kw)
    if settings.anytime:
        best = improve.anytime(run, stop)
    run.stats["words"] = run.steer.words_built
    run.artefacts["star-plus"] = {"source": best.source, "candidates": [(c.source, c.cost) for c in run.cands]}
    return solved(best.path, stats=run.stats, artefacts=run.artefacts, source=best.source,
                  convergence=tuple(run.convergence))
