"""star-plus's last phases: refinement of the winner, and the anytime rounds.

`refine`: `refine_passes` more DAG passes over the best option (its pieces known free), nodes every `refine_step` R
(0.7 times that on a second pass, half of it after the smallest offsets or the search, whose paths wander more),
once per option. Needed where the first pass's nodes miss a shorter connection (`tests/test_star_plus.py`: a detour
replaced by the exact connection).

`anytime`: the rest of the time limit (or `rounds` rounds) spent improving the answer: the skipped levels and the
end planner at both ends first, then refinement passes with ever denser nodes and more words a node, and nodes
beside the path (`side_nodes`, where `sideways`, nearer the path each round); never a worse answer; every
improvement recorded as (seconds, length) in `PlanResult.convergence` (`tests/test_star_plus_hard.py`:
deterministic rounds, never worse; side nodes, and their offsets shrinking, give a cheaper path in the same
rounds).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from starplanner.collision import CollisionChecker
from starplanner.path import Path
from starplanner.planner import Termination
from starplanner.plus.run import Option, PlusRun
from starplanner.plus.shortcut import NO_EXTRA, Extra, GuideNode, sample_guide, shortcut
from starplanner.scene import Pose

SIDE_OFFSETS = (0.05, 0.2)  # side nodes: how far beside the path, in R, to either side
SIDE_SPACING = 0.5  # side nodes: their spacing along the path, in the pass's node spacings
SIDE_SHRINK = 0.7  # side nodes: their offsets a round times those of the round before (`anytime`)


def refine_once(run: PlusRun, best: Option, passes: int, step: float, stop: Termination, words: int | None = None,
                side: tuple[float, ...] = ()) -> Option:
    """`passes` DAG passes over `best` (its pieces known free), nodes elsewhere each time, with `side_nodes` at
    offsets `side` (in R; none where empty); the best after them."""
    R, s = run.R, run.scene
    rough = best.source.startswith("search") or "small-R" in best.source
    for k in range(passes):
        if best.source == "direct" or stop():
            break
        o = replace(run.options(step * R * 0.7 ** k * (0.5 if rough else 1.0)),
                    max_words=words or run.settings.max_words)
        extra = side_nodes(best.path, o.step, o.max_nodes, s.checker, R, side) if side else NO_EXTRA
        again, st = shortcut(best.path, s.start, s.goal, s.checker, run.steer, o, guide_free=True, extra=extra,
                             stop=stop)
        run.stats.setdefault("refinements", []).append(vars(st))
        if again is not None and run.cost(again) < best.cost - 1e-9 * R:
            best = run.add(again, best.source)
    return best


def refine(run: PlusRun, stop: Termination) -> Option | None:
    """The best option after `refine_passes` passes over each of the `refine_top` cheapest options of distinct
    sources (once per option: a refined one is not refined again). More than one, because the cheapest before
    refinement need not be the cheapest after it (a path with room to shorten behind a tight one)."""
    s = run.settings
    if run.best is None or not s.refine:
        return run.best
    firsts: dict[str, Option] = {}
    for c in sorted(run.cands, key=lambda c: (round(c.cost, 9), c.source)):
        firsts.setdefault(c.source.removesuffix("+shortcut"), c)  # star's PC and its shortening: one source
    for option in list(firsts.values())[:s.refine_top]:
        if stop():
            break
        if not any(option is r for r in run.refined):
            run.refined += [option, refine_once(run, option, s.refine_passes, s.refine_step, stop)]
    return run.best


def anytime(run: PlusRun, stop: Termination) -> Option:
    """Rounds until the time limit (or `rounds`): the skipped levels and exits at both ends, then refinement passes
    with denser nodes (0.7 times the spacing a round), more words a node and, where `sideways`, side nodes nearer
    the path (`SIDE_SHRINK` times the offsets a round: a path the earlier rounds moved near its best line gains
    from finer moves; set on the `hard-*` suites at 2 s, two runs at once on 2 cores: within 1% of best-known on
    length + R x cusps 90.5% (twice) with the offsets kept, 93.1% with 0.7, 91.4% with 0.5; six rounds: 87.9%
    kept, 92.2% with 0.7). Never a worse answer."""
    from starplanner.plus import endphase, ends, guides

    s = run.settings
    k = 0
    while not stop() and (s.rounds is None or k < s.rounds):
        k += 1
        if k == 1:
            guides.plan_guides(run, run.skipped, stop, skip=False)
            guides.shorten_guides(run, run.guides, stop)
            if s.end_expansions:
                budget = ends.EndBudget.of(s)
                heads, _ = ends.end_exits(run.scene.checker, run.scene.start, False, run.cusp_m, budget, stop)
                tails, _ = ends.end_exits(run.scene.checker, run.scene.goal, True, run.cusp_m, budget, stop)
                guides.shorten_guides(run, run.guides, stop, endphase.exits_extra(heads, tails), "+ends")
        else:
            side = tuple(d * SIDE_SHRINK ** (k - 2) for d in SIDE_OFFSETS) if s.sideways else ()
            refine_once(run, run.best, 1, s.refine_step * 0.7 ** (k - 1), stop, words=s.max_words + 12 * k, side=side)
    run.stats["anytime_rounds"] = k
    return run.best


def side_nodes(path: Path, step: float, max_nodes: int, checker: CollisionChecker, radius: float,
               offsets: tuple[float, ...] = SIDE_OFFSETS) -> Extra:
    """Poses beside `path` as extra DAG nodes of a refinement pass (`Extra.gates`: placed by arc length, no edge
    of their own): at the inner places `sample_guide` gives for `SIDE_SPACING` node spacings `step` and
    `max_nodes` (that spacing, or the path's length / (max_nodes - 1) on a long path, and every primitive's ends),
    each pose moved `offsets` turning radii to either side along its normal, its heading kept, where its
    footprint is free.

    What they are for: a DAG over a path's own poses can only cut across the path, never move it sideways, so a
    path that follows its guide round a corner at the guide's offset stays there; a chain through side nodes
    takes the corner closer (or wider, where that is shorter with the headings it must have). Set on the `hard-*`
    suites (anytime, 2 s, alone on 2 cores, against the best-known of that sitting): within 1% of best-known on
    length + R x cusps on 82% of them without, 91% and 94% with (two runs: how many rounds fit in 2 s varies with
    the machine).

    Examples
    --------
    >>> import shapely
    >>> from starplanner import Vehicle
    >>> from starplanner.path import line
    >>> from starplanner.world import World
    >>> c = World((0, 0, 10, 4), [shapely.box(4, 2.45, 6, 4)], Vehicle(1.0, 0.6, 1.0)).checker
    >>> nodes = side_nodes(Path([line(Pose(1, 2, 0), 8)]), 1.0, 60, c, 1.0).gates  # 15 places, 4 poses each
    >>> len(nodes), sorted({round(n.pose.y - 2, 3) for n in nodes})
    (55, [-0.2, -0.05, 0.05, 0.2])
    >>> [n.pose.x for n in nodes if n.pose.y > 2.1]  # none where the body 0.2 m up meets the box (3.5 < x < 6.5)
    [1.5, 2.0, 2.5, 3.0, 3.5, 6.5, 7.0, 7.5, 8.0, 8.5]
    """
    places = sample_guide(path, SIDE_SPACING * step, max_nodes)[1:-1]
    cands = []
    for nd in places:
        p = nd.pose
        nx, ny = -math.sin(p.theta), math.cos(p.theta)
        for d in offsets:
            for side in (1.0, -1.0):
                q = Pose(p.x + side * d * radius * nx, p.y + side * d * radius * ny, p.theta)
                cands.append(GuideNode(nd.s, q))
    if not cands:
        return NO_EXTRA
    free = checker.poses_valid(np.array([[c.pose.x, c.pose.y, c.pose.theta] for c in cands]))
    return Extra(gates=tuple(c for c, ok in zip(cands, free, strict=True) if ok))
