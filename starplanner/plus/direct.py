"""star-plus's first and its safety phase: the cheapest free obstacle-free word, and the paper's own answer.

`direct`: every obstacle-free word from the start to the goal (the Reeds-Shepp words, and the Dubins words driven
forwards and, for a car that can reverse, backwards), ranked by length + cusp cost, swept in one compiled call; the
cheapest free one is a candidate. It is returned at once where nothing can beat it: no cusps and no longer than the
shortest word plus one cusp's cost (every path with a cusp costs at least that; every path without one is a Dubins
path driven one way, and those are all here). So `cusp_cost` rules the first phase too: with a high cost a free
Dubins word beats a shorter word with a cusp (the open square of docs/results.md).

`star_answer`: the paper's planner itself (`star`, the same settings, its centring moves, the paper level's stages
1-3 reused: it is the paper level's PC, planned once), its path a candidate as it is and shortened; so star-plus is
never weaker than `star` on length + R x cusps.
"""

from __future__ import annotations

import math

from starplanner.path import Path, flipped, flipped_pose
from starplanner.planner import PlanResult, Termination, solved
from starplanner.plus.run import PlusRun
from starplanner.plus.shortcut import shortcut
from starplanner.steering import dubins, reeds_shepp


def direct_words(run: PlusRun) -> list[Path]:
    """Every obstacle-free word from start to goal the vehicle can drive (module docstring), cheapest first."""
    s, v = run.scene, run.scene.vehicle
    R, a, b = v.turning_radius, s.start, s.goal
    if a.distance(b) == 0 and a.heading_error(b) == 0:
        return [run.steer.path(a, b)]
    paths = [w.to_path(a, R) for w in dubins.words(a, b, R)]
    if v.can_reverse:
        paths += [w.to_path(a, R) for w in reeds_shepp.words(a, b, R)]
        back = dubins.words(flipped_pose(a), flipped_pose(b), R)  # driven backwards: the same trace turned round
        paths += [Path([flipped(p) for p in w.to_path(flipped_pose(a), R).primitives]) for w in back]
    return sorted(paths, key=lambda p: (run.cost(p), p.length))


def direct(run: PlusRun, stop: Termination) -> PlanResult | None:
    """The cheapest free word as a candidate; the result at once where it cannot be beaten (module docstring)."""
    words = direct_words(run)
    free = run.scene.checker.paths_free(words)
    run.stats["direct_words"] = len(words)
    shortest = min(p.length for p in words)
    for path, ok in zip(words, free, strict=True):
        if ok:
            if path.cusps == 0 and path.length <= shortest + run.cusp_m:
                run.phase("direct")
                return solved(path, stats=run.stats, artefacts={"star-plus": {"source": "direct"}}, source="direct",
                              convergence=((0.0, path.length),))
            run.add(path, "direct")
            break
    run.reasons.append("the obstacle-free Reeds-Shepp path collides" if run.scene.vehicle.can_reverse
                       else "the obstacle-free Dubins path collides")
    return None


def star_answer(run: PlusRun, stop: Termination) -> None:
    """`star`'s own path as a candidate (the paper level's PC, `guides.level_pc`, where the guides did not plan it
    already), and shortened (module docstring)."""
    from starplanner.plus import guides

    if stop():
        return
    run.phase("star")
    if run.star is None:
        g_scene, corners, _ = run.corners.get("pc", (run.scene, None, None))
        best = run.best
        guides.level_pc(run, guides.GuideLevel("pc", None), g_scene, corners, stop,
                        cutoff=best.cost if best is not None else math.inf)
    res = run.star
    if res is None or res.path is None or any(c.source == "star+shortcut" for c in run.cands):
        return
    s = run.scene
    short, _ = shortcut(res.path, s.start, s.goal, s.checker, run.steer, run.options(), guide_free=True, stop=stop)
    run.add(short, "star+shortcut")
