"""`star-plus` (beyond the paper): the paper's pipeline as a guide, made short and footprint-exact.

The reproduction (`star-paper`, `star`, `star-reverse`) is unchanged; `star-plus` composes its public stages
with exact local connections, the shared footprint sweep judging every piece. In order:

1. **Direct.** The obstacle-free shortest Reeds-Shepp path (Dubins if the vehicle cannot reverse); when the
   sweep finds it free it is optimal and is returned at once.
2. **Guides** (`guides.py`). The paper's stages 1-3 give PA, for the car's disc (eqs. 1-5) and for a disc of half
   the body's width plus `margin`, with R and with R / 8 (a stand-in level only where its PA is shorter by at
   least `route_gain` * R than the paper level's, or that gave none: a gap narrower than 2z, a goal closer than
   z to an obstacle). A level's guide is PS (stage 4) where its fillets fit, else PA as a polyline (its poses,
   not its pieces), and, where that gives no chain, the pipeline's PC (stages 5-6, with reverse legs where the
   car can reverse). Where no guide gives a chain, one more level with five times the margin (more room round
   corners) is tried.
3. **Shortening** (`shortcut.py`): the guide's poses (every `step` * R; with `flip`, where an end faces away from
   the guide, each also reversed) and, where the guide passes a place narrower than the body's turn, *gate* poses
   on that gap's axis before, in and after it (`gates.py`) are the nodes of a DAG whose edges are the guide's own
   pieces and exact Reeds-Shepp / Dubins connections, each kept only where the shared sweep finds it free; the
   cheapest chain is the option. Guides are shortened in order of their PA, the next only while its PA is shorter
   than the cheapest option so far (a path along its route is no shorter than its PA), so a route through a gap
   is tried beside the paper's route round it and the cheaper kept. The best option is then refined
   (`refine_passes` passes, nodes every `refine_step` * R, 0.7 times that on a second pass, half that after the
   smallest offsets or the lattice, whose guides wander more).
4. **Funnels** (`funnel.py`): where the start or the goal is tight (its footprint within half a width of an
   obstacle: a bay, a slot, a dead end) and the guides alone gave no path of fewer than two cusps, a small search
   in a window around it finds poses out of the tight spot with their exact free paths (`funnel_expansions`), and
   the guides are shortened again with them as extra nodes.
5. **Lattice** (`lattice.py`): where nothing else gave a path, or the best costs more than `DETOUR` times the
   shortest PA (a route the car follows poorly: a forward-only car facing away), a bounded search with the exact
   footprint (`lattice_expansions`, a 25th of them where it can only improve an answer), then shortened the same
   way; where that too fails, `star-reverse`'s own pipeline with its centring moves, shortened: star-plus is
   never weaker than the paper's planner. A new best is refined as in step 3.
6. **Anytime** (`anytime`, off by default): the rest of the time limit (or `rounds` rounds) spent improving the
   answer: the skipped levels, funnels at both ends, then refinement passes with ever denser nodes, more words
   and more sweeps a node; never a worse answer; every improvement recorded as (seconds, length) in
   `PlanResult.convergence`, as the OMPL planners record theirs.

Candidates are ranked by length + `cusp_cost` * R per cusp. The default 1.0 (one turning radius per cusp) is about
what a cusp costs a real car in time; it makes the planner give up a cusp for less than R of extra length, never
for more. (The direct path of step 1 is returned as it is: it is the shortest, whatever its cusps.)

Every bound is a count (PS and pipeline runs, DAG passes of at most 60 guide nodes plus the gates and funnel
poses, words and sweeps a node, funnel and lattice expansions, anytime rounds), so the result does not depend on
the machine's speed; the only clock is the time limit (default 10 s), past which no new phase starts, a DAG pass
takes only fixed edges and the searches stop. Only a call that reaches its time limit can depend on the
machine's speed (in anytime mode without `rounds`, by design).
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field, replace
from typing import ClassVar

import numpy as np

from starplanner.bounded import OutOfMemory
from starplanner.params import flag, integer, number
from starplanner.path import Path
from starplanner.planner import Planner, PlanResult, Termination, failed, solved, timed_out
from starplanner.plus.funnel import FunnelOptions, funnel
from starplanner.plus.gates import gate_nodes
from starplanner.plus.guides import (
    Guide,
    GuideLevel,
    guide_scene,
    levels,
    no_pa,
    pa_guide,
    ps_guide,
    route,
    wide_level,
)
from starplanner.plus.lattice import LatticeOptions, lattice_search
from starplanner.plus.reverse import REVERSE_LEGS
from starplanner.plus.shortcut import Extra, ShortcutOptions, shortcut
from starplanner.registry import register
from starplanner.scene import Scene
from starplanner.star.assemble import PAPER_LEGS
from starplanner.star.candidates import CornerSource
from starplanner.star.pipeline import plan_pipeline
from starplanner.star.presets import STAR
from starplanner.steering import Steer

OPEN_CLEARANCE = 0.5  # body widths: an end whose footprint is closer to an obstacle is tight (funnels)
DETOUR = 1.25  # the lattice also runs where the best option costs more than this times the shortest PA


@dataclass(frozen=True)
class Option:
    """One path star-plus may return, with what made it and its cost."""

    cost: float  # length + cusp cost
    source: str  # which phase produced it: direct, ps / pa / pc (-halfwidth, -halfwidth-small-R), lattice
    path: Path


@dataclass
class _Call:
    """One `plan` call's phases: the scene, its checker and steering, the options, when to stop, and what has
    been found so far (options, stats, artefacts, reasons for failures, the convergence of the best)."""

    planner: StarPlusPlanner
    scene: Scene
    steer: Steer
    opts: ShortcutOptions
    stop: Termination
    cusp_m: float  # metres per cusp
    t0: float = field(default_factory=time.perf_counter)
    cands: list[Option] = field(default_factory=list)
    stats: dict = field(default_factory=lambda: {"phases": []})
    artefacts: dict = field(default_factory=dict)
    reasons: list[str] = field(default_factory=list)
    convergence: list[tuple[float, float]] = field(default_factory=list)
    skipped: list[GuideLevel] = field(default_factory=list)  # levels `guides` left for the anytime rounds
    refined: list[Option] = field(default_factory=list)  # options already refined

    @property
    def best(self) -> Option | None:
        return min(self.cands, key=lambda c: (round(c.cost, 9), c.source)) if self.cands else None

    def add(self, path: Path | None, source: str) -> Option | None:
        if path is None:
            return None
        before = self.best
        self.cands.append(Option(path.length + self.cusp_m * path.cusps, source, path))
        if before is None or self.best.cost < before.cost:
            self.convergence.append((time.perf_counter() - self.t0, self.best.path.length))
        return self.cands[-1]

    # -- guides ---------------------------------------------------------------------------------------------

    def guides(self, lvls: list[GuideLevel], skip: bool = True) -> list[Guide]:
        """For each level (with `skip`, a stand-in level whose PA is not shorter by `route_gain` * R than the
        paper level's is left for the anytime rounds, `self.skipped`): PS, else PA as a polyline, with the level's
        PC planned only when it is needed."""
        out: list[Guide] = []
        p, R = self.planner, self.scene.vehicle.turning_radius
        paper = math.inf
        for level in lvls:
            if self.stop():
                break
            t_phase = time.perf_counter()
            g_scene = guide_scene(self.scene, level)
            try:
                corners, pa_len = route(g_scene, STAR.mitre_limit, self.stop)
            except OutOfMemory as exc:
                self.reasons.append(f"{level.label}: {exc}")
                continue
            if self.stop():
                break
            if level.d is None:
                paper = pa_len
            elif skip and pa_len >= paper - p.route_gain * R:
                self.stats["phases"].append(f"{level.label} (skipped: its PA is not shorter by route_gain * R)")
                self.skipped.append(level)
                continue
            self.stats["phases"].append(level.label)
            if not math.isfinite(pa_len):
                self.reasons.append(f"{level.label}: {no_pa(g_scene, corners)}")
                continue
            pc = functools.partial(self.pc, level, g_scene, corners)
            ps = ps_guide(g_scene, corners)
            if ps is not None:
                out.append(Guide("ps" + level.label[2:], ps, False, pa_len, pc=pc))
            else:
                out.append(Guide("pa" + level.label[2:], pa_guide(g_scene, corners), False, pa_len, True, pc=pc))
            self.stats[f"time_route_{level.label}"] = time.perf_counter() - t_phase
        return out

    def pc(self, level: GuideLevel, g_scene: Scene, corners: CornerSource | None) -> Path | None:
        """The pipeline's PC for one level (its stages 1-2 and PA reused), added unshortened at the paper's level."""
        t_phase = time.perf_counter()
        paper = level.d is None
        legs = REVERSE_LEGS if self.scene.vehicle.can_reverse and paper and self.planner.reverse_legs \
            else PAPER_LEGS
        res = plan_pipeline(g_scene, replace(STAR, k_paths=self.planner.k_paths, centring=False), stop=self.stop,
                            corners=corners, legs=legs)
        self.stats[f"time_pipeline_{level.label}"] = time.perf_counter() - t_phase
        if paper:
            self.artefacts["star"] = res.artefacts
        if res.path is None:
            self.reasons.append(f"{level.label}: {res.reason}")
        elif paper:
            self.add(res.path, "pc-unshortened")  # checked by the pipeline against the real footprint
        return res.path

    # -- shortening -----------------------------------------------------------------------------------------

    def shorten(self, guides: list[Guide], extra: Extra | None = None, suffix: str = "") -> None:
        """Shorten the guides in order of their PA, each while its PA is shorter than the cheapest option so far
        (a path along its route is no shorter); a guide that gives no chain is replaced by its level's PC."""
        gain = 1e-4 * self.scene.vehicle.turning_radius
        for g in sorted(guides, key=lambda g: (g.pa_length, g.label)):
            if self.stop():
                break
            best = self.best
            if best is not None and best.source != "pc-unshortened" and g.pa_length >= best.cost - gain:
                continue
            if g.path is not None and self.shorten_one(g.label + suffix, g.path, g.free, g.poses_only, extra):
                continue
            if g.pc is not None and not self.stop():
                pc = g.pc()
                if pc is not None:
                    self.shorten_one("pc" + g.label[2:] + suffix, pc, g.label == "ps", False, extra)

    def shorten_one(self, label: str, guide: Path, known_free: bool, poses_only: bool, extra: Extra | None
                    ) -> Option | None:
        t_phase = time.perf_counter()
        scene, checker = self.scene, self.scene.checker
        free = known_free or (not poses_only and checker.first_collision(guide) is None)
        gates = tuple(gate_nodes(guide, checker, reverse=scene.vehicle.can_reverse and self.planner.flip)) \
            if self.planner.gates and not known_free else ()
        ex = Extra(gates, *(extra.heads, extra.tails) if extra else ((), ()))
        short, st = shortcut(guide, scene.start, scene.goal, checker, self.steer, self.opts, guide_free=free, extra=ex)
        self.stats[f"shortcut_{label}"] = {**vars(st), "gates": len(gates)}
        self.stats[f"time_shortcut_{label}"] = time.perf_counter() - t_phase
        if short is None:
            self.reasons.append(f"{label}: no free chain of exact connections along the guide")
            return None
        return self.add(short, label)

    def funnels(self, guides: list[Guide], tight: tuple[bool, bool]) -> None:
        """Funnels at the tight ends, and the guides shortened again with them."""
        fo = FunnelOptions(cusp_cost=self.cusp_m, max_expansions=self.planner.funnel_expansions, stop=self.stop)
        t_phase = time.perf_counter()
        heads = tuple(funnel(self.scene.checker, self.scene.start, False, fo)) if tight[0] else ()
        tails = tuple(funnel(self.scene.checker, self.scene.goal, True, fo)) if tight[1] else ()
        self.stats["funnel"] = {"heads": len(heads), "tails": len(tails), "time": time.perf_counter() - t_phase}
        if not (heads or tails):
            return
        self.shorten(guides, Extra(heads=heads, tails=tails), "+funnel")

    def refine(self, best: Option, passes: int, step: float, words: int | None = None, checks: int | None = None
               ) -> Option:
        """`passes` more DAG passes over the winner (its pieces known free), nodes elsewhere each time."""
        R = self.scene.vehicle.turning_radius
        rough = best.source.startswith("lattice") or "small-R" in best.source
        for k in range(passes):
            if best.source == "direct" or self.stop():
                break
            o = replace(self.opts, step=step * R * 0.7 ** k * (0.5 if rough else 1.0),
                        max_words=words or self.opts.max_words, max_checks=checks or self.opts.max_checks)
            again, st = shortcut(best.path, self.scene.start, self.scene.goal, self.scene.checker, self.steer, o,
                                 guide_free=True)
            self.stats.setdefault("refinements", []).append(vars(st))
            if again is not None and again.length + self.cusp_m * again.cusps < best.cost - 1e-9 * R:
                best = self.add(again, best.source)
        return best


def _detour(best: Option | None, guides: list[Guide]) -> bool:
    """Whether the best option costs more than `DETOUR` times the shortest PA of the guides (or there is none)."""
    return best is None or best.cost > DETOUR * min((g.pa_length for g in guides), default=math.inf)


def _tight(scene: Scene) -> tuple[bool, bool]:
    """Whether the start and the goal are tight: the footprint within OPEN_CLEARANCE widths of an obstacle."""
    c = scene.checker.clearances(np.array([[p.x, p.y, p.theta] for p in (scene.start, scene.goal)]))
    limit = OPEN_CLEARANCE * scene.vehicle.width
    return bool(c[0] < limit), bool(c[1] < limit)


@register("star-plus")
class StarPlusPlanner(Planner):
    """The paper's pipeline as a guide, shortened by exact Reeds-Shepp connections through gates and funnels
    (see the module docstring for the phases and bounds). Parameters: `starplanner planners --params star-plus`."""

    name = "star-plus"
    deterministic = True
    default_time_limit: ClassVar[float] = 10.0
    description = ("star's pipeline as a guide + exact Reeds-Shepp shortening through gates and funnels, "
                   "footprint-exact, a bounded lattice last, optionally anytime (beyond the paper)")

    parameters = (
        number("cusp_cost", 1.0, "cost of a cusp, in turning radii of length", low=0.0, high=100.0),
        number("step", 1.0, "node spacing along a guide, in turning radii", low=0.0, low_open=True, high=100.0),
        integer("max_checks", 2, "sweeps of connections per DAG node", low=1, high=1000),
        integer("k_paths", 3, "PA candidates per pipeline run", low=1, high=100),
        number("margin", 0.01, "added to the half width for the smaller offsets, as a fraction of the width",
               low=0.0, high=1.0),
        flag("gates", True, "poses on a gap's axis where a guide passes a place narrower than the body's turn"),
        integer("funnel_expansions", 100, "expansions of a funnel search at a tight end (0: none)", low=0,
                high=100_000),
        flag("lattice", True, "the bounded lattice search where nothing else gives a path"),
        integer("lattice_expansions", 5_000, "most lattice expansions", low=1, high=1_000_000),
        flag("refine", True, "more DAG passes over the winner"),
        number("refine_step", 1.0, "node spacing of the refinement, in turning radii", low=0.0, low_open=True,
               high=100.0),
        number("route_gain", 0.5, "how much shorter (turning radii) the half-width PA must be to be planned",
               low=0.0, high=1000.0),
        flag("reverse_legs", True, "the paper's pipeline with star-reverse's reverse legs"),
        flag("flip", True, "guide nodes also with the opposite heading where an end faces away"),
        integer("refine_passes", 1, "refinement passes (2: about 0.1% shorter for 30% more time)", low=1, high=20),
        flag("anytime", False, "spend the rest of the time limit (or `rounds`) improving the answer"),
        integer("rounds", None, "anytime: improvement rounds at most (none: until the time limit)", low=1,
                high=1000, optional=True),
    )

    def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
        v = scene.vehicle
        R = v.turning_radius
        steer = Steer(R, v.can_reverse)
        direct = steer.path(scene.start, scene.goal)
        if scene.checker.first_collision(direct) is None:
            return solved(direct, stats={"phases": ["direct"]}, artefacts={"star-plus": {"source": "direct"}},
                          source="direct", convergence=((0.0, direct.length),))
        opts = ShortcutOptions(step=self.step * R, cusp_cost=self.cusp_cost * R, max_checks=self.max_checks,
                               stop=stop, flip=self.flip)
        call = _Call(self, scene, steer, opts, stop, self.cusp_cost * R)
        call.reasons.append("the obstacle-free Reeds-Shepp path collides" if v.can_reverse
                            else "the obstacle-free Dubins path collides")
        lv = levels(v, self.margin)
        guides = call.guides(lv)
        call.shorten(guides)
        self._refine(call)
        if not call.cands and not stop():
            guides += call.guides([wide_level(v, self.margin)], skip=False)
            call.shorten(guides)
        tight = _tight(scene)
        shortened = [c for c in call.cands if c.source != "pc-unshortened"]
        if self.funnel_expansions and any(tight) and not stop() and \
                (not shortened or min(shortened, key=lambda c: c.cost).path.cusps >= 2):
            call.funnels(guides, tight)  # a tight end that the guide alone did not manage in one cusp
        if self.lattice and not stop() and (not call.cands or _detour(call.best, guides)):
            # nothing yet, or a route the car follows poorly: a search of its own (a 25th of the expansions
            # where it can only improve an answer)
            self._lattice(call, self.lattice_expansions if not call.cands else self.lattice_expansions // 25)
        if not call.cands and not stop():
            self._star_fallback(call)
        best = self._refine(call)
        if best is None:
            reason = "; ".join(call.reasons)
            kw = {"stats": call.stats, "artefacts": call.artefacts}
            return timed_out("time limit reached: " + reason, **kw) if stop() else failed(reason, **kw)
        if self.anytime:
            best = self._anytime(call, guides)
        call.stats["words"] = steer.words_built
        call.artefacts["star-plus"] = {"source": best.source, "candidates": [(c.source, c.cost) for c in call.cands]}
        return solved(best.path, stats=call.stats, artefacts=call.artefacts, source=best.source,
                      convergence=tuple(call.convergence))

    def _refine(self, call: _Call) -> Option | None:
        """The best option after `refine_passes` passes (once per option: a refined one is not refined again)."""
        best = call.best
        if best is None or not self.refine or any(best is r for r in call.refined):
            return best
        best = call.refine(best, self.refine_passes, self.refine_step)
        call.refined.append(best)
        return best

    def _lattice(self, call: _Call, expansions: int) -> None:
        scene = call.scene
        call.stats["phases"].append("lattice")
        lo = LatticeOptions(cusp_cost=call.cusp_m, max_expansions=expansions, stop=call.stop)
        guide, lst = lattice_search(scene, scene.checker, call.steer, lo)
        call.stats["lattice"] = lst
        if guide is None:
            call.reasons.append(lst.get("reason", "lattice search failed"))
            return
        free = scene.checker.first_collision(guide) is None
        short, st = shortcut(guide, scene.start, scene.goal, scene.checker, call.steer, call.opts, guide_free=free)
        call.stats["shortcut_lattice"] = vars(st)
        call.add(short if short is not None else (guide if free else None), "lattice")

    def _star_fallback(self, call: _Call) -> None:
        """Where star-plus's own phases found nothing: `star-reverse`'s full pipeline with its centring moves (an
        end touching an obstacle, a thin strip), so star-plus is never weaker than the paper's planner; its PC is
        checked against the real footprint by the pipeline, then shortened."""
        scene = call.scene
        call.stats["phases"].append("star")
        legs = REVERSE_LEGS if scene.vehicle.can_reverse else PAPER_LEGS
        res = plan_pipeline(scene, STAR, stop=call.stop, legs=legs)
        if res.path is None:
            call.reasons.append(f"star: {res.reason}")
            return
        short, _ = shortcut(res.path, scene.start, scene.goal, scene.checker, call.steer, call.opts, guide_free=True)
        call.add(short if short is not None else res.path, "star")

    def _anytime(self, call: _Call, guides: list[Guide]) -> Option:
        """Rounds until the time limit (or `rounds`): first funnels at both ends and every level's guide, then
        refinement passes with denser nodes, more words and more sweeps a node. Never a worse answer."""
        k = 0
        while not call.stop() and (self.rounds is None or k < self.rounds):
            k += 1
            if k == 1:
                rest = call.guides(call.skipped, skip=False)
                call.shorten(guides + rest)
                if self.funnel_expansions:
                    call.funnels(guides + rest, (True, True))
            else:
                call.refine(call.best, 1, self.refine_step * 0.7 ** (k - 1), words=24 + 12 * k,
                            checks=self.max_checks + k)
        call.stats["anytime_rounds"] = k
        return call.best
