"""`star-plus` (beyond the paper): the paper's pipeline as a guide, made short and footprint-exact.

The reproduction (`star-paper`, `star`, `star-reverse`) is unchanged; `star-plus` composes its public stages
with exact local connections, the shared footprint sweep judging every piece. In order:

1. **Direct.** The obstacle-free shortest Reeds-Shepp path (Dubins if the vehicle cannot reverse); when the
   sweep finds it free it is optimal and is returned at once.
2. **Guides.** The paper's pipeline (`plan_pipeline`, with reverse legs where the vehicle can reverse) gives PC.
   Its offsets treat the car as a disc of radius d (eq. 1) and add R (1 - sin alpha) for the fillets (eq. 5),
   so they close gaps narrower than 2z that the rectangle fits through and swallow goals closer than z to an
   obstacle. The pipeline is therefore also run, as a guide only, for a disc of half the body's width plus
   `margin` (same R), and, where still nothing is found, with R / 8 too (offsets of about the half width).
   Those guides are planned for a body that is not ours, so nothing of them is trusted: they only supply poses.
3. **Shortening** (`shortcut`): the guide's poses (every `step` * R and every primitive's ends) are the nodes of
   a DAG whose edges are the guide's own pieces and exact Reeds-Shepp / Dubins connections, each kept only
   where the shared sweep finds it free; the cheapest chain from start to goal is the candidate.
4. **Lattice** (`lattice_search`): where no guide gives a free chain, a bounded search over arcs at R and
   straight pieces with the exact footprint, then shortened the same way.
5. **Ranking.** Candidates are ranked by length + `cusp_cost` * R per cusp. The default 1.0 (one turning
   radius per cusp) is what a cusp costs a real car in time (stop, change gear, start: a car at walking pace
   covers about R meanwhile); it makes the planner give up a cusp for less than R of extra length, never for
   more, so its paths stay within a few per cent of the shortest on open maps while avoiding gratuitous
   direction changes of the bare Reeds-Shepp optimum.

Bounds (the tail `star` has): at most `k_paths` (default 3) PA candidates per pipeline run and centring moves
only on the first run, each pipeline run capped at `phase_budget` seconds (default 0.3), the DAG at `max_checks`
words and sweeps per node and at most 60 nodes, the lattice at `lattice_expansions` expansions; and the whole call at
`time_limit` (default `default_time_limit` = 10 s), after which it reports a timeout.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import ClassVar

from starplanner.collision import CollisionChecker
from starplanner.path import Path
from starplanner.planner import Planner, PlanResult, failed, register, solved
from starplanner.scene import Scene, Vehicle
from starplanner.star.lattice import LatticeOptions, lattice_search
from starplanner.star.offset import offset_environment
from starplanner.star.planner import plan_pipeline
from starplanner.star.shortcut import ShortcutOptions, shortcut
from starplanner.star.shortest import lazy_visibility_astar
from starplanner.star.steer import Steer
from starplanner.star.visibility import Corners, SegmentTester, free_corners


def route_length(scene: Scene, mitre_limit: float = 2.0) -> float:
    """Stages 1-3 only: the length of the shortest straight-line path PA among the scene's offset polygons
    (inf when there is none, or the start or goal lies inside one). A path that follows the route those
    offsets leave can be no shorter than this, so a guide level whose PA is already longer than the best path
    found is not worth its pipeline and shortening."""
    env = offset_environment(scene, mitre_limit)
    if env.free.is_empty:
        return math.inf
    c = free_corners(env.free)
    keep = c.bendable
    corners = Corners(c.xy[keep], c.prev[keep], c.next[keep], c.bendable[keep])
    tester = SegmentTester(env.free, env.workspace) if not env.workspace.is_empty else None
    s, g = scene.start, scene.goal
    sp, _, _ = lazy_visibility_astar(env.free, corners, (s.x, s.y), (g.x, g.y), tester=tester)
    return sp.length if sp.found else math.inf


@dataclass(frozen=True)
class Candidate:
    cost: float  # length + cusp cost
    source: str  # which phase produced it: direct, pc, pc-halfwidth, pc-halfwidth-small-R, lattice
    path: Path


@dataclass(frozen=True)
class GuideLevel:
    """One way of running the pipeline: the disc radius d and turning radius used for its offsets."""

    label: str
    d: float | None  # None: the vehicle's own circumradius (the paper)
    radius_scale: float = 1.0


def _number(name: str, value, lo: float, strict: bool = True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    if (strict and not value > lo) or (not strict and not value >= lo):
        raise ValueError(f"{name} must be {'>' if strict else '>='} {lo}, got {value!r}")
    return float(value)


def _integer(name: str, value, lo: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < lo:
        raise ValueError(f"{name} must be an integer >= {lo}, got {value!r}")
    return int(value)


@register("star-plus")
class StarPlusPlanner(Planner):
    """The paper's pipeline as a guide, shortened by exact Reeds-Shepp connections and made footprint-exact
    where its disc offsets are too cautious (see the module docstring for the phases and bounds).

    Parameters: `cusp_cost` (in turning radii per cusp, >= 0), `step` (node spacing along a guide, in turning
    radii, > 0), `max_checks` (sweeps per DAG node, >= 1), `k_paths` (PA candidates per pipeline run, >= 1),
    `margin` (added to the half width for the smaller offsets, as a fraction of the width, >= 0),
    `phase_budget` (seconds per pipeline run, > 0), `lattice` (use the lattice search last),
    `lattice_expansions` (>= 1)."""

    name = "star-plus"
    deterministic = True
    default_time_limit: ClassVar[float] = 10.0
    description = ("star's pipeline as a guide + exact Reeds-Shepp shortening, footprint-exact offsets and a "
                   "bounded lattice search (beyond the paper)")

    def __init__(self, cusp_cost: float = 1.0, step: float = 1.0, max_checks: int = 3, k_paths: int = 3,
                 margin: float = 0.05, phase_budget: float = 0.3, lattice: bool = True,
                 lattice_expansions: int = 20_000, refine: bool = True):
        self.cusp_cost = _number("cusp_cost", cusp_cost, 0.0, strict=False)
        self.step = _number("step", step, 0.0)
        self.max_checks = _integer("max_checks", max_checks, 1)
        self.k_paths = _integer("k_paths", k_paths, 1)
        self.margin = _number("margin", margin, 0.0, strict=False)
        self.phase_budget = _number("phase_budget", phase_budget, 0.0)
        if not isinstance(lattice, bool):
            raise ValueError(f"lattice must be true or false, got {lattice!r}")
        self.lattice = lattice
        self.lattice_expansions = _integer("lattice_expansions", lattice_expansions, 1)
        if not isinstance(refine, bool):
            raise ValueError(f"refine must be true or false, got {refine!r}")
        self.refine = refine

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
        return Scene.unchecked(scene.bounds, scene.obstacles, fake, scene.start, scene.goal, scene.name, scene.note)

    def _solve(self, scene: Scene, time_limit: float | None, seed: int | None) -> PlanResult:
        t_start = time.perf_counter()
        t_end = t_start + (time_limit or self.default_time_limit)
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
            return solved(direct, stats={**stats, "source": "direct"}, artefacts={"star-plus": {"source": "direct"}})
        reasons.append("the obstacle-free Reeds-Shepp path collides" if v.can_reverse
                       else "the obstacle-free Dubins path collides")

        cands: list[Candidate] = []
        opts = ShortcutOptions(step=self.step * R, cusp_cost=cusp_m, max_checks=self.max_checks)
        artefacts: dict = {}

        def add(path: Path | None, source: str) -> None:
            if path is not None:
                cands.append(Candidate(path.length + cusp_m * path.cusps, source, path))

        # 2-3. guides from the pipeline, shortened
        for n, level in enumerate(self._levels(v)):
            if time.perf_counter() > t_end:
                break
            if n == 2 and cands:
                break  # the smallest offsets only where nothing else gave a path
            t_phase = time.perf_counter()
            if n == 1 and cands:
                best_cost = min(c.cost for c in cands)
                if route_length(self._guide_scene(scene, level)) >= best_cost - 1e-9 * R:
                    stats["phases"].append(f"{level.label} (skipped: its PA is no shorter)")
                    continue
            deadline = min(t_end, t_phase + self.phase_budget)
            guide, art, why = plan_pipeline(self._guide_scene(scene, level), reverse=v.can_reverse and n == 0,
                                            k_paths=self.k_paths, centring=False, mitre_limit=2.0,
                                            deadline=deadline)
            stats["phases"].append(level.label)
            if n == 0:
                artefacts["star"] = art
            if guide is None:
                reasons.append(f"{level.label}: {why}")
                continue
            free = n == 0 or checker.first_collision(guide) is None
            if n == 0:
                add(guide, "pc-unshortened")
            o = ShortcutOptions(opts.step, opts.cusp_cost, opts.max_checks, opts.max_nodes,
                                min(t_end, time.perf_counter() + self.phase_budget))
            short, st = shortcut(guide, scene.start, scene.goal, checker, steer, o, guide_free=free)
            stats[f"shortcut_{level.label}"] = vars(st)
            stats[f"time_{level.label}"] = time.perf_counter() - t_phase
            if short is None:
                reasons.append(f"{level.label}: no free chain of exact connections along the guide")
            add(short, level.label)

        # 4. lattice search
        if not cands and self.lattice and time.perf_counter() < t_end:
            stats["phases"].append("lattice")
            lo = LatticeOptions(cusp_cost=cusp_m, max_expansions=self.lattice_expansions, deadline=t_end)
            guide, lst = lattice_search(scene, checker, steer, lo)
            stats["lattice"] = lst
            if guide is None:
                reasons.append(lst.get("reason", "lattice search failed"))
            else:
                free = checker.first_collision(guide) is None
                o = ShortcutOptions(opts.step, opts.cusp_cost, opts.max_checks, opts.max_nodes,
                                    min(t_end, time.perf_counter() + self.phase_budget))
                short, st = shortcut(guide, scene.start, scene.goal, checker, steer, o, guide_free=free)
                stats["shortcut_lattice"] = vars(st)
                add(short if short is not None else (guide if free else None), "lattice")

        stats["words"] = steer.words_built
        if not cands:
            status_timeout = time.perf_counter() > t_end
            reason = "; ".join(reasons)
            if status_timeout:
                return PlanResult("timeout", reason="time limit reached: " + reason, stats=stats, artefacts=artefacts)
            return failed(reason, stats=stats, artefacts=artefacts)
        best = min(cands, key=lambda c: (round(c.cost, 9), c.source))
        if self.refine and best.source != "direct" and time.perf_counter() < t_end:
            # 6. one more pass over the winner, with nodes twice as dense: its pieces are known free
            o = ShortcutOptions(0.5 * opts.step, opts.cusp_cost, opts.max_checks, opts.max_nodes,
                                min(t_end, time.perf_counter() + self.phase_budget))
            again, st = shortcut(best.path, scene.start, scene.goal, checker, steer, o, guide_free=True)
            stats["shortcut_refine"] = vars(st)
            if again is not None:
                c = Candidate(again.length + cusp_m * again.cusps, best.source, again)
                if c.cost < best.cost - 1e-9 * R:
                    best = c
        stats["source"] = best.source
        artefacts["star-plus"] = {"source": best.source, "candidates": [(c.source, c.cost) for c in cands]}
        return solved(best.path, stats=stats, artefacts=artefacts)
