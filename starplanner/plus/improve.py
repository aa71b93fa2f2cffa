"""star-plus's last phases: refinement of the winner, and the anytime rounds.

`refine`: `refine_passes` more DAG passes over the best option (its pieces known free), nodes every `refine_step` R
(0.7 times that on a second pass, half of it after the smallest offsets or the search, whose paths wander more),
once per option. Needed where the first pass's nodes miss a shorter connection (`tests/test_star_plus.py`: a detour
replaced by the exact connection).

`anytime`: the rest of the time limit (or `rounds` rounds) spent improving the answer: the skipped levels and the
end planner at both ends first, then refinement passes with ever denser nodes and more words a node; never a worse
answer; every improvement recorded as (seconds, length) in `PlanResult.convergence`
(`tests/test_star_plus_hard.py`: deterministic rounds, never worse).
"""

from __future__ import annotations

from dataclasses import replace

from starplanner.planner import Termination
from starplanner.plus.run import Option, PlusRun
from starplanner.plus.shortcut import shortcut


def refine_once(run: PlusRun, best: Option, passes: int, step: float, stop: Termination, words: int | None = None
                ) -> Option:
    """`passes` DAG passes over `best` (its pieces known free), nodes elsewhere each time; the best after them."""
    R, s = run.R, run.scene
    rough = best.source.startswith("search") or "small-R" in best.source
    for k in range(passes):
        if best.source == "direct" or stop():
            break
        o = replace(run.options(step * R * 0.7 ** k * (0.5 if rough else 1.0)),
                    max_words=words or run.settings.max_words)
        again, st = shortcut(best.path, s.start, s.goal, s.checker, run.steer, o, guide_free=True, stop=stop)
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
    with denser nodes and more words a node. Never a worse answer."""
    from starplanner.plus import endphase, ends, guides

    s = run.settings
    k = 0
    while not stop() and (s.rounds is None or k < s.rounds):
        k += 1
        if k == 1:
            guides.plan_guides(run, run.skipped, stop, skip=False)
            guides.shorten_guides(run, run.guides, stop)
            if s.end_expansions:
                budget = ends.EndBudget(s.end_expansions, s.end_window, s.open_clearance,
                                   patience=s.end_patience)
                heads, _ = ends.end_exits(run.scene.checker, run.scene.start, False, run.cusp_m, budget, stop)
                tails, _ = ends.end_exits(run.scene.checker, run.scene.goal, True, run.cusp_m, budget, stop)
                guides.shorten_guides(run, run.guides, stop, endphase.exits_extra(heads, tails), "+ends")
        else:
            refine_once(run, run.best, 1, s.refine_step * 0.7 ** (k - 1), stop, words=s.max_words + 12 * k)
    run.stats["anytime_rounds"] = k
    return run.best
