"""`star-plus` (beyond the paper): the paper's pipeline as a guide, made short and footprint-exact.

The reproduction (`star-paper`, `star`, `star-reverse`) is unchanged; `star-plus` composes its public stages
with exact local connections, the shared footprint sweep judging every piece. In order:

1. **Direct.** The obstacle-free shortest Reeds-Shepp path (Dubins if the vehicle cannot reverse); when the
   sweep finds it free it is optimal and is returned at once.
2. **Guides.** The paper's stages 1-4 give PA and PS (`ps_guide`: PA from `route_length`'s search, filleted
   with R). Its offsets treat the car as a disc of radius d (eq. 1) and add R (1 - sin alpha) for the fillets
   (eq. 5), so they close gaps narrower than 2z that the rectangle fits through and swallow goals closer than z
   to an obstacle. The stages are therefore also run, as a guide only, for a disc of half the body's width plus
   `margin` (same R), where its PA (`route_length`) is shorter than the paper's by at least `route_gain` * R (a
   different, shorter route, e.g. through a gap) or the paper's offsets gave nothing; and, where still nothing
   is found, with R / 8 too (offsets of about the half width). PS is the guide; the paper's full pipeline
   (`plan_pipeline`, with reverse legs where the vehicle can reverse: PC with its end maneuvers, stages 5-6)
   is planned for a level only where its PS gives no free chain, or cannot be filleted (it reuses the level's
   stages 1-3). Every guide is planned for a disc or a body that is not ours, so nothing of it is trusted
   unchecked: it supplies poses, and its pieces only where the shared sweep passes them and their curvature
   is at most 1/R (PC at the paper's offsets is checked by the pipeline against the real footprint).
3. **Shortening** (`shortcut`): the poses of the guide with the shortest PA (every `step` * R and every
   primitive's ends; with `flip`, where the start or goal faces away from the guide, each also with the
   opposite heading: the guide driven in reverse) are the nodes of a DAG whose edges are the guide's own
   pieces and exact Reeds-Shepp / Dubins connections, each kept only where the shared sweep finds it free; the
   cheapest chain from start to goal is the candidate (the next guide is shortened only where that gives no
   chain). The winner is then shortened again (`refine`, `refine_passes` times, nodes every `refine_step` * R
   along it, 0.7 times that on a second pass and so on, half that after the smallest offsets or the lattice,
   whose guides wander more: they fall elsewhere than the first pass's, so new connections appear).
4. **Lattice** (`lattice_search`): where no guide gives a free chain, a bounded search over arcs at R and
   straight pieces with the exact footprint (weighted A*), then shortened the same way.
5. **Ranking.** Candidates are ranked by length + `cusp_cost` * R per cusp. The default 1.0 (one turning
   radius per cusp) is what a cusp costs a real car in time (stop, change gear, start: a car at walking pace
   covers about R meanwhile); it makes the planner give up a cusp for less than R of extra length, never for
   more, so its paths stay within a few per cent of the shortest on open maps while avoiding gratuitous
   direction changes of the bare Reeds-Shepp optimum. (The direct path of step 1 is returned as it is: it is
   the shortest, whatever its cusps.)

Bounds (the tail `star` has, from Yen's alternatives and 40 centring replans): every bound is a count, so the
result does not depend on the machine's speed. At most three PS and three pipeline runs, each pipeline with at
most `k_paths` (default 3) PA candidates and no centring moves; at most 7 + `refine_passes` (default 1) DAG
passes (a PS and a PC per level, the lattice's, the refinements), each of at most 60 nodes (with the reversed
twins, 30 guide poses and their twins), each node with at most 24 words built (6 where the guide's own piece
cannot reach it) and `max_checks` (default 2) sweeps of connections plus one of its own piece: at most 1,440
words, 180 sweeps and 1,800 OMPL distances a pass; the lattice at most `lattice_expansions` (default 20,000)
expansions. The only clock is `time_limit` (default `default_time_limit` = 10 s) for the whole call: past it no
new phase starts, a DAG pass takes only guide pieces and the lattice stops; the best path found by then is
returned (it has passed the same checks), or a timeout. Only a call that reaches its time limit can depend on
the machine's speed.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import ClassVar

from starplanner.collision import CollisionChecker
from starplanner.params import flag, integer, number
from starplanner.path import Path
from starplanner.planner import Planner, PlanResult, Termination, failed, solved, timed_out
from starplanner.plus.lattice import LatticeOptions, lattice_search
from starplanner.plus.reverse import REVERSE_LEGS
from starplanner.plus.shortcut import ShortcutOptions, shortcut
from starplanner.registry import register
from starplanner.scene import Scene, Vehicle
from starplanner.star.assemble import PAPER_LEGS
from starplanner.star.candidates import CornerSource
from starplanner.star.fillet import FilletError, smooth
from starplanner.star.offset import offset_environment
from starplanner.star.orientation import d_min_at
from starplanner.star.pipeline import plan_pipeline
from starplanner.star.presets import STAR
from starplanner.steering import Steer


def route_length(scene: Scene, mitre_limit: float | None = STAR.mitre_limit) -> float:
    """Stages 1-3 only: the length of the shortest straight-line path PA among the scene's offset polygons
    (inf when there is none, or the start or goal lies inside one). A path that follows the route those
    offsets leave can be no shorter than this, so a guide level whose PA is already longer than the best path
    found is not worth its pipeline and shortening."""
    return _route(scene, mitre_limit)[1]


def _route(scene: Scene, mitre_limit: float | None) -> tuple[CornerSource | None, float]:
    """`route_length` and the corners it searched (handed to `plan_pipeline`, which then reuses stages 1-2 and
    the PA found here instead of computing them again)."""
    env = offset_environment(scene, mitre_limit)
    if env.free.is_empty:
        return None, math.inf
    src = CornerSource(env, reduced=True)  # the bendable corners and segment test `star`'s exact PA search uses
    s, g = scene.start, scene.goal
    sp, _, _ = src.exact_pa((s.x, s.y), (g.x, g.y))
    return src, (sp.length if sp.found else math.inf)


def _no_pa(scene: Scene, corners: CornerSource | None) -> str:
    """Why stages 1-3 give no PA (the pipeline's reasons, without running the rest of it)."""
    if corners is None:
        return "the offset polygons leave no free space"
    for label, p in (("start", scene.start), ("goal", scene.goal)):
        if d_min_at((p.x, p.y), corners.env) <= 0:
            return f"the {label} lies inside an offset polygon (closer than z to an obstacle)"
    return "no collision-free straight-line path between start and goal among the offset polygons"


@dataclass(frozen=True)
class Option:
    """One path star-plus may return, with what made it and its cost."""

    cost: float  # length + cusp cost
    source: str  # which phase produced it: direct, ps / pc (-halfwidth, -halfwidth-small-R), lattice
    path: Path


@dataclass(frozen=True)
class Guide:
    label: str
    path: Path | None  # None: PS could not be filleted, the guide is the level's PC, planned when it is needed
    free: bool  # planned for the real footprint (the paper's offsets): known to pass the sweep
    pa_length: float
    pc: Callable[[], Path | None] | None = None  # the level's PC, planned where PS gives no chain


def ps_guide(scene: Scene, corners: CornerSource) -> Path | None:
    """Stages 3-4 only: PS, PA (found by `_route`) filleted with the scene's turning radius (eq. 5's R), as a
    guide from the start's point to the goal's with PA's headings there; None where the fillets do not fit.
    Planned for a disc, so it is swept like any other guide before its pieces are trusted."""
    s, g = scene.start, scene.goal
    sp, nodes, _ = corners.exact_pa((s.x, s.y), (g.x, g.y))
    if not sp.found:
        return None
    try:
        ps = smooth(nodes[list(sp.nodes)], scene.vehicle.turning_radius)
    except FilletError:
        return None
    prims = [p for p in ps.primitives if p.length > 0]
    return Path(prims) if prims else None


@dataclass(frozen=True)
class GuideLevel:
    """One way of running the pipeline: the disc radius d and turning radius used for its offsets."""

    label: str
    d: float | None  # None: the vehicle's own circumradius (the paper)
    radius_scale: float = 1.0


@dataclass
class _Call:
    """What the phases of one `plan` call share: the scene, its checker and steering, the shortening options,
    when to stop, and what has been found so far (options, stats, artefacts, reasons for failures)."""

    scene: Scene
    checker: CollisionChecker
    steer: Steer
    opts: ShortcutOptions
    stop: Termination
    cusp_m: float  # metres per cusp
    cands: list[Option] = field(default_factory=list)
    stats: dict = field(default_factory=lambda: {"phases": []})
    artefacts: dict = field(default_factory=dict)
    reasons: list[str] = field(default_factory=list)

    def add(self, path: Path | None, source: str) -> None:
        if path is not None:
            self.cands.append(Option(path.length + self.cusp_m * path.cusps, source, path))


@register("star-plus")
class StarPlusPlanner(Planner):
    """The paper's pipeline as a guide, shortened by exact Reeds-Shepp connections and made footprint-exact
    where its disc offsets are too cautious (see the module docstring for the phases and bounds).

    Its parameters are declared in `parameters` (`starplanner planners --params star-plus`)."""

    name = "star-plus"
    deterministic = True
    default_time_limit: ClassVar[float] = 10.0
    description = ("star's pipeline as a guide + exact Reeds-Shepp shortening, footprint-exact offsets and a "
                   "bounded lattice search (beyond the paper)")

    parameters = (
        number("cusp_cost", 1.0, "cost of a cusp, in turning radii of length", low=0.0, high=100.0),
        number("step", 1.0, "node spacing along a guide, in turning radii", low=0.0, low_open=True, high=100.0),
        integer("max_checks", 2, "sweeps of connections per DAG node", low=1, high=1000),
        integer("k_paths", 3, "PA candidates per pipeline run", low=1, high=100),
        number("margin", 0.05, "added to the half width for the smaller offsets, as a fraction of the width",
               low=0.0, high=1.0),
        flag("lattice", True, "the bounded lattice search where no guide gives a free chain"),
        integer("lattice_expansions", 20_000, "most lattice expansions", low=1, high=10_000_000),
        flag("refine", True, "more DAG passes over the winner"),
        number("refine_step", 1.0, "node spacing of the refinement, in turning radii", low=0.0, low_open=True,
               high=100.0),
        number("route_gain", 0.5, "how much shorter (turning radii) the half-width PA must be to be planned",
               low=0.0, high=1000.0),
        flag("reverse_legs", True, "the paper's pipeline with star-reverse's reverse legs"),
        flag("flip", True, "guide nodes also with the opposite heading where an end faces away"),
        integer("refine_passes", 1, "refinement passes (2: about 0.1% shorter for 30% more time)", low=1, high=20),
    )

    # -- phases -------------------------------------------------------------------------------------------

    def _levels(self, vehicle: Vehicle) -> list[GuideLevel]:
        half = 0.5 * vehicle.width * (1.0 + 2.0 * self.margin)
        return [GuideLevel("pc", None), GuideLevel("pc-halfwidth", half),
                GuideLevel("pc-halfwidth-small-R", half, 0.125)]

    @staticmethod
    def _guide_scene(scene: Scene, level: GuideLevel) -> Scene:
        if level.d is None:
            return scene
        v = scene.vehicle
        side = math.sqrt(2.0) * level.d  # a square whose circumradius is d: the offsets of a disc of radius d
        fake = Vehicle(side, side, v.turning_radius * level.radius_scale, v.can_reverse)
        return scene.stand_in(fake)

    def _guides(self, call: _Call, levels: list[GuideLevel]) -> list[Guide]:
        """For each level (skipping one whose PA is no shorter than a guide's already found): PS as the guide,
        or, where PS cannot be built, the pipeline's PC; a level's PC is planned only when `_shorten` needs it."""
        out: list[Guide] = []
        scene, stats = call.scene, call.stats
        R = scene.vehicle.turning_radius
        for level in levels:
            if call.stop():
                break
            t_phase = time.perf_counter()
            g_scene = self._guide_scene(scene, level)
            corners, pa_len = _route(g_scene, STAR.mitre_limit)
            if out and pa_len >= min(g.pa_length for g in out) - self.route_gain * R:
                stats["phases"].append(f"{level.label} (skipped: its PA is not shorter by route_gain * R)")
                continue
            ps = ps_guide(g_scene, corners) if corners is not None else None
            stats["phases"].append(level.label)
            if ps is not None:
                label = "ps" + level.label[2:]
                out.append(Guide(label, ps, False, pa_len, pc=lambda lv=level, gs=g_scene, c=corners:
                                 self._pc(call, lv, gs, c)))
                stats[f"time_route_{level.label}"] = time.perf_counter() - t_phase
                continue
            if math.isfinite(pa_len):  # PS cannot be filleted: PC (other PA candidates) only if it is needed
                out.append(Guide(level.label, None, level.d is None, pa_len, pc=lambda lv=level, gs=g_scene,
                                 c=corners: self._pc(call, lv, gs, c)))
            else:
                call.reasons.append(f"{level.label}: {_no_pa(g_scene, corners)}")
        return out

    def _pc(self, call: _Call, level: GuideLevel, g_scene: Scene, corners: CornerSource | None) -> Path | None:
        """The pipeline's PC for one level (its stages 1-2 and PA reused), added unshortened at the paper's level."""
        t_phase = time.perf_counter()
        paper = level.d is None
        legs = REVERSE_LEGS if call.scene.vehicle.can_reverse and paper and self.reverse_legs else PAPER_LEGS
        res = plan_pipeline(g_scene, replace(STAR, k_paths=self.k_paths, centring=False), stop=call.stop,
                            corners=corners, legs=legs)
        guide, art, why = res.path, res.artefacts, res.reason
        call.stats[f"time_pipeline_{level.label}"] = time.perf_counter() - t_phase
        if paper:
            call.artefacts["star"] = art
        if guide is None:
            call.reasons.append(f"{level.label}: {why}")
        elif paper:
            call.add(guide, "pc-unshortened")  # checked by the pipeline against the real footprint
        return guide

    def _shorten(self, call: _Call, guides: list[Guide]) -> None:
        """Shorten the guide whose PA is the shortest (its route is the most promising); the next only where
        that one gives no free chain. A PS guide that gives none is replaced by its level's PC (whose end
        maneuvers give the exact connections poses to turn at where PS, planned without the end headings, has
        none)."""
        for g in sorted(guides, key=lambda g: (g.pa_length, g.label)):
            if call.stop():
                break
            if any(c.source != "pc-unshortened" for c in call.cands):
                break  # one shortened guide is enough: the one whose route is the shortest
            if g.path is None:  # a level whose PS could not be built: its PC, planned now
                pc = g.pc()
                if pc is not None:
                    self._shorten_one(call, g.label, pc, g.free)
                continue
            if self._shorten_one(call, g.label, g.path, g.free) is not None or g.pc is None or call.stop():
                continue
            pc = g.pc()
            if pc is not None:
                self._shorten_one(call, "pc" + g.label[2:], pc, g.label == "ps")

    @staticmethod
    def _shorten_one(call: _Call, label: str, guide: Path, known_free: bool) -> Option | None:
        t_phase = time.perf_counter()
        scene, checker = call.scene, call.checker
        free = known_free or checker.first_collision(guide) is None
        short, st = shortcut(guide, scene.start, scene.goal, checker, call.steer, call.opts, guide_free=free)
        call.stats[f"shortcut_{label}"] = vars(st)
        call.stats[f"time_shortcut_{label}"] = time.perf_counter() - t_phase
        if short is None:
            call.reasons.append(f"{label}: no free chain of exact connections along the guide")
            return None
        call.add(short, label)
        return call.cands[-1]

    def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
        v = scene.vehicle
        R = v.turning_radius
        cusp_m = self.cusp_cost * R
        checker = CollisionChecker.of(scene)
        steer = Steer(R, v.can_reverse)
        stats: dict = {"phases": []}
        reasons: list[str] = []

        # 1. direct connection
        direct = steer.path(scene.start, scene.goal)
        if checker.first_collision(direct) is None:
            stats["phases"].append("direct")
            return solved(direct, stats=stats, artefacts={"star-plus": {"source": "direct"}}, source="direct")
        reasons.append("the obstacle-free Reeds-Shepp path collides" if v.can_reverse
                       else "the obstacle-free Dubins path collides")

        opts = ShortcutOptions(step=self.step * R, cusp_cost=cusp_m, max_checks=self.max_checks, stop=stop,
                               flip=self.flip)
        call = _Call(scene, checker, steer, opts, stop, cusp_m, stats=stats, reasons=reasons)
        cands, add, artefacts = call.cands, call.add, call.artefacts

        # 2-3. guides from the pipeline, shortened
        levels = self._levels(v)
        self._shorten(call, self._guides(call, levels[:2]))
        if not cands and not call.stop():  # the smallest offsets only where nothing else worked
            self._shorten(call, self._guides(call, levels[2:]))

        # 4. lattice search
        if not cands and self.lattice and not call.stop():
            stats["phases"].append("lattice")
            lo = LatticeOptions(cusp_cost=cusp_m, max_expansions=self.lattice_expansions, stop=stop)
            guide, lst = lattice_search(scene, checker, steer, lo)
            stats["lattice"] = lst
            if guide is None:
                reasons.append(lst.get("reason", "lattice search failed"))
            else:
                free = checker.first_collision(guide) is None
                short, st = shortcut(guide, scene.start, scene.goal, checker, steer, opts, guide_free=free)
                stats["shortcut_lattice"] = vars(st)
                add(short if short is not None else (guide if free else None), "lattice")

        stats["words"] = steer.words_built
        if not cands:
            reason = "; ".join(reasons)
            if stop():
                return timed_out("time limit reached: " + reason, stats=stats, artefacts=artefacts)
            return failed(reason, stats=stats, artefacts=artefacts)
        best = min(cands, key=lambda c: (round(c.cost, 9), c.source))
        for k in range(self.refine_passes if self.refine else 0):
            # more passes over the winner, its pieces known free, with nodes elsewhere each time (every
            # refine_step * R, 0.7 times that on a second pass, ...); a guide planned for another body (the
            # smallest offsets, the lattice) wanders more: nodes twice as dense
            if best.source == "direct" or stop():
                break
            rough = best.source == "lattice" or best.source.endswith("small-R")
            o = replace(opts, step=self.refine_step * R * 0.7 ** k * (0.5 if rough else 1.0))
            again, st = shortcut(best.path, scene.start, scene.goal, checker, steer, o, guide_free=True)
            stats["shortcut_refine" + (f"_{k + 1}" if k else "")] = vars(st)
            if again is not None:
                c = Option(again.length + cusp_m * again.cusps, best.source, again)
                if c.cost < best.cost - 1e-9 * R:
                    best = c
        artefacts["star-plus"] = {"source": best.source, "candidates": [(c.source, c.cost) for c in cands]}
        return solved(best.path, stats=stats, artefacts=artefacts, source=best.source)
