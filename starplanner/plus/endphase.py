"""star-plus's phase at the ends: the end planner (`ends.py`) where the start or the goal is tight.

Its exits join the guides' DAGs as extra nodes; where no guide reaches an end, guides are planned from its exits;
the end planner's search to the goal runs where nothing else gave a path, the best detours, or no guide reached an
end. Scenes that need each part are in `tests/test_star_plus_ends.py` and `tests/test_star_plus_hard.py`.
"""

from __future__ import annotations

import math

from starplanner.path import Path
from starplanner.planner import Termination
from starplanner.plus.ends import EndBudget, Exit, end_exits, end_search

EXIT_GUIDES = 2  # exits at an end the guides are planned from, where none reaches that end itself
SHORT_SHARE = 25  # a short search to the goal gets this share of its expansions (first, and for detours)


def end_phase(run, stop: Termination) -> None:
    """star-plus's phase at the ends (module docstring): where an end is tight and nothing else gave a path, a
    short search to the goal first (cheap where it finds: a parallel slot; a path is then known before the
    exits' seconds); where the start or the goal is tight and the guides gave no path of fewer than two cusps,
    the exits at the tight ends as extra DAG nodes of every guide; where no guide reaches an end (it lies inside
    an offset polygon: a touching start), guides planned from that end's best exits; where the short search found
    nothing and nothing else gave a path, the best detours, or every path came from those exits, the search to
    the goal (with its full budget where nothing else gave a path, or where every path came from the exits and
    the guides could end at the goal: there it finds shorter paths than the exits' guides; never the short search a
    second time).
    Scenes that need it: bays, slots, dead ends and touching starts (`tests/test_star_plus_ends.py`)."""
    from starplanner.plus import guides as gd

    s, scene = run.settings, run.scene
    tight = run.tight()
    short = max(1, s.search_expansions // SHORT_SHARE)
    failed = 0  # the budget of a search to the goal already run to its end (the same search gives the same)
    if s.search_expansions and any(tight) and not run.cands and not stop():
        # nothing else gave a path: a short search first, cheap where it finds (a parallel slot in tens of
        # expansions, where the exits take seconds); the exits still look for better, the full search follows below
        _search(run, short, stop)
        failed = 0 if stop() else short
    searched = any(c.source == "search" for c in run.cands)
    shortened = [c for c in run.cands if c.source not in ("star", "direct", "search")]  # (the guides' own)
    best = min(shortened, key=lambda c: c.cost) if shortened else None
    if s.end_expansions and any(tight) and not stop() and (best is None or best.path.cusps >= 2):
        run.phase("ends")
        budget = EndBudget.of(s)
        heads = end_exits(scene.checker, scene.start, False, run.cusp_m, budget, stop) if tight[0] else ([], None)
        tails = end_exits(scene.checker, scene.goal, True, run.cusp_m, budget, stop) if tight[1] else ([], None)
        run.stats["ends"] = {"heads": len(heads[0]), "tails": len(tails[0]),
                             "expansions": sum(x[1].expansions for x in (heads, tails) if x[1] is not None)}
        extra = exits_extra(heads[0], tails[0])
        if run.guides:
            gd.shorten_guides(run, run.guides, stop, extra, "+ends")
        if not any(c.source.endswith("+ends") for c in run.cands):
            _guides_from_exits(run, heads[0], tails[0], stop)
    unreached = bool(run.cands) and all(c.source.endswith("+exits") for c in run.cands)
    if s.search_expansions and not searched and not stop() and (run.detours() or unreached):
        # the whole budget where nothing else gave a path, or where the guides could not begin at the start but
        # could end at the goal (a touching start: there the search finds shorter paths than the exits'
        # guides); it reaches the goal by exact words, seldom free into a goal inside the offset polygons (a 2%
        # slot: 5,000 expansions for none)
        whole = not run.cands or (unreached and not _inside_offsets(run, scene.goal))
        expansions = s.search_expansions if whole else short
        if expansions > failed:
            _search(run, expansions, stop)


def _inside_offsets(run, pose) -> bool:
    """Whether `pose` lies inside an offset polygon (or closer than d to a wall) at every guide level planned: no
    guide can begin or end there (`guides.no_guide_at`), only the exits' guides reach it."""
    from starplanner.plus.guides import no_guide_at

    return all(no_guide_at(pose, corners) for _, corners, _ in run.corners.values() if corners is not None)


def _search(run, expansions: int, stop: Termination) -> None:
    """The end planner's search to the goal with `expansions`, its path shortened, as the candidate "search"."""
    from starplanner.plus.shortcut import shortcut

    scene = run.scene
    run.phase("search")
    guide, st = end_search(scene, scene.checker, run.steer, run.cusp_m, expansions, stop)
    run.stats["search"] = vars(st)
    if guide is None:
        run.reasons.append(f"the end planner's search to the goal: {st.why_stopped}")
        return
    short, _ = shortcut(guide, scene.start, scene.goal, scene.checker, run.steer, run.options(), guide_free=True,
                        stop=stop)
    run.add(short if short is not None else guide, "search")


def exits_extra(heads: list[Exit], tails: list[Exit]):
    """The exits as the DAG's extra nodes: heads at the start, tails at the goal."""
    from starplanner.plus.shortcut import Extra

    return Extra(heads=tuple((e.pose, e.path) for e in heads), tails=tuple((e.pose, e.path) for e in tails))


def _guides_from_exits(run, heads: list[Exit], tails: list[Exit], stop: Termination) -> None:
    """Guides from the best exits at a tight end the scene's own guides do not reach: the paper's stages from the
    exit pose, shortened, the exit's path put before (a start) or after (a goal) the chain."""
    from starplanner.plus import guides as gd
    from starplanner.plus.shortcut import shortcut

    scene = run.scene
    starts = [(e.pose, e.path) for e in heads[:EXIT_GUIDES]] or [(scene.start, ())]
    goals = [(e.pose, e.path) for e in tails[:EXIT_GUIDES]] or [(scene.goal, ())]
    for (a, head), (b, tail) in ((x, y) for x in starts for y in goals):
        if stop() or (not head and not tail):
            continue
        moved = scene.stand_in(scene.vehicle)
        object.__setattr__(moved, "start", a)
        object.__setattr__(moved, "goal", b)
        for level in gd.levels(scene.vehicle, run.settings.margin):
            g_scene = gd.guide_scene(moved, level)
            corners, pa_len = gd.route(g_scene, gd.STAR.mitre_limit, stop)
            if corners is None or not math.isfinite(pa_len) or stop():
                continue
            guide = gd.ps_guide(g_scene, corners) or gd.pa_guide(g_scene, corners)
            if guide is None:
                continue
            short, _ = shortcut(guide, a, b, scene.checker, run.steer, run.options(), guide_free=False, stop=stop)
            if short is not None:
                run.add(Path(list(head) + list(short.primitives) + list(tail)), f"{level.label}+exits")
                break
