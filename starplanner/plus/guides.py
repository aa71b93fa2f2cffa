"""Guides for star-plus: the paper's stages run for the car and for narrower stand-in discs, as paths to shorten.

A *level* runs stages 1-3 (offsets, visibility, PA) for a disc of radius d and a turning radius: the paper's own
(the car's circumradius, R), half the car's width plus a margin with R (a gap narrower than the paper's 2z but
wider than the body opens), and the same with R / 8 (eq. 5's fillet term at R closes many such gaps again); a
fallback level has a wider margin. A level's guide is PS (PA filleted, stage 4) where the fillets fit, else PA
itself as a polyline, whose poses the shortening uses but never its pieces (they kink); the paper's level also
has its PC (`plan_pipeline`), planned only when it is needed. Every guide is planned for a body that is not the
car, so nothing of it is trusted unchecked.

The phase (`plan_guides`, then `shorten_guides`): the levels' guides, each shortened by the DAG (`shortcut.py`)
with gates where it passes a gap (`gates.py`), in order of their PA, the next only while its PA is shorter than
the cheapest option so far (a path along its route is no shorter than its PA); a guide that gives no chain is
replaced by its level's PC. Needed by every scene with obstacles in the way (`tests/test_star_plus.py`: a
corridor, narrow gaps, a slot).
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

from starplanner.bounded import OutOfMemory
from starplanner.path import Path, line
from starplanner.planner import NEVER, Termination
from starplanner.plus.gates import gate_nodes
from starplanner.plus.shortcut import Extra, shortcut
from starplanner.scene import Pose, Scene, Vehicle
from starplanner.star.assemble import PAPER_LEGS
from starplanner.star.candidates import CornerSource
from starplanner.star.fillet import FilletError, heading, smooth
from starplanner.star.orientation import d_min_at
from starplanner.star.pipeline import offset_within, plan_pipeline
from starplanner.star.presets import STAR


@dataclass(frozen=True)
class GuideLevel:
    """One way of running the paper's stages: the disc radius d and turning radius used for its offsets."""

    label: str
    d: float | None  # None: the vehicle's own circumradius (the paper)
    radius_scale: float = 1.0


@dataclass(frozen=True)
class Guide:
    label: str
    path: Path | None  # None: neither PS nor PA (a level with no route)
    free: bool  # known to pass the shared sweep
    pa_length: float
    poses_only: bool = False  # PA as a polyline: its poses serve, its pieces never
    pc: Callable[[], Path | None] | None = None  # the level's PC, planned where the guide gives no chain


def levels(vehicle: Vehicle, margin: float) -> list[GuideLevel]:
    """The paper's level, the half-width level (its PS turns with R) and the half-width level
    with R / 8 (eq. 5's fillet term R (1 - sin alpha) at the full R closes again many of the gaps the half width
    opens; a guide's poses need no fillet of radius R)."""
    half = 0.5 * vehicle.width * (1.0 + 2.0 * margin)
    return [GuideLevel("pc", None), GuideLevel("pc-halfwidth", half),
            GuideLevel("pc-halfwidth-small-R", half, 0.125)]


WIDE = 5.0  # the fallback level's margin, in `margin`s


def wide_level(vehicle: Vehicle, margin: float) -> GuideLevel:
    """The fallback level: the half width plus `WIDE` times the margin, with R / 8, for where the guides that
    hug the obstacles closer give no free chain (a guide with more room round a rack's corners)."""
    return GuideLevel("pc-halfwidth-wide", 0.5 * vehicle.width * (1.0 + 2.0 * WIDE * margin), 0.125)


def guide_scene(scene: Scene, level: GuideLevel) -> Scene:
    """The scene with the level's stand-in body: a square whose circumradius is d (the offsets of a disc of
    radius d), turning radius scaled."""
    if level.d is None:
        return scene
    v = scene.vehicle
    side = math.sqrt(2.0) * level.d
    return scene.stand_in(Vehicle(side, side, v.turning_radius * level.radius_scale, v.can_reverse))


def route(scene: Scene, mitre_limit: float | None = STAR.mitre_limit, stop: Termination = NEVER
          ) -> tuple[CornerSource | None, float]:
    """Stages 1-3 only: the corners searched and the length of the shortest straight-line path PA among the
    scene's offset polygons (inf when there is none, an end lies inside one, or `stop` came first). A path that
    follows the route those offsets leave is no shorter than PA. The corners are handed on to `plan_pipeline`,
    which then reuses stages 1-2 and this PA instead of computing them again. Stage 1 runs through
    `pipeline.offset_within` (a forked, memory-capped child on huge polygons: `bounded.OutOfMemory` past it)."""
    env = offset_within(scene, mitre_limit, stop)
    if env is None or env.free.is_empty:
        return None, math.inf
    src = CornerSource(env, reduced=True)  # the bendable corners and segment test `star`'s exact PA search uses
    s, g = scene.start, scene.goal
    sp, _, _ = src.exact_pa((s.x, s.y), (g.x, g.y), stop)
    return src, (sp.length if sp.found else math.inf)


def route_length(scene: Scene, mitre_limit: float | None = STAR.mitre_limit) -> float:
    """The length of PA among the scene's offset polygons (`route`)."""
    return route(scene, mitre_limit)[1]


def no_guide_at(p: Pose, corners: CornerSource) -> bool:
    """Whether no guide of this level can begin or end at `p`: its point inside an offset polygon, or closer than
    d to a workspace wall (`d_min_at` <= 0)."""
    return d_min_at((p.x, p.y), corners.env) <= 0


def no_pa(scene: Scene, corners: CornerSource | None) -> str:
    """Why stages 1-3 give no PA (the pipeline's reasons, without running the rest of it)."""
    if corners is None:
        return "the offset polygons leave no free space"
    for label, p in (("start", scene.start), ("goal", scene.goal)):
        if no_guide_at(p, corners):
            wall = min(p.x - scene.bounds[0], scene.bounds[2] - p.x, p.y - scene.bounds[1], scene.bounds[3] - p.y)
            return (f"the {label} lies {wall:.3g} m from the workspace wall, closer than d = {corners.env.d:.3g} m "
                    f"(the vehicle's circumradius, which the star planners keep from the walls)"
                    if wall <= corners.env.d else
                    f"the {label} lies inside an offset polygon (closer than z to an obstacle)")
    return "no collision-free straight-line path between start and goal among the offset polygons"


def ps_guide(scene: Scene, corners: CornerSource) -> Path | None:
    """Stages 3-4 only: PS, PA (found by `route`) filleted with the scene's turning radius (eq. 5's R), as a
    guide from the start's point to the goal's with PA's headings there; None where the fillets do not fit."""
    pts = _pa_points(scene, corners)
    if pts is None:
        return None
    try:
        ps = smooth(pts, scene.vehicle.turning_radius)
    except FilletError:
        return None
    prims = [p for p in ps.primitives if p.length > 0]
    return Path(prims) if prims else None


def pa_guide(scene: Scene, corners: CornerSource) -> Path | None:
    """PA as a polyline of lines (each with its segment's heading; the headings jump at the vertices)."""
    pts = _pa_points(scene, corners)
    if pts is None:
        return None
    path = _polyline(pts)
    return path if path else None


def _polyline(pts) -> Path:
    return Path([line(Pose(float(a[0]), float(a[1]), heading(b - a)), float(math.hypot(*(b - a))))
                 for a, b in zip(pts, pts[1:], strict=False) if math.hypot(*(b - a)) > 0])


def _pa_points(scene: Scene, corners: CornerSource):
    s, g = scene.start, scene.goal
    sp, nodes, _ = corners.exact_pa((s.x, s.y), (g.x, g.y))
    return nodes[list(sp.nodes)] if sp.found else None


def plan_guides(run, lvls: list[GuideLevel], stop: Termination, skip: bool = True) -> list[Guide]:
    """For each level (with `skip`, a stand-in level whose PA is not shorter by `route_gain` * R than the paper
    level's is left for the anytime rounds, `run.skipped`): PS, else PA as a polyline, with the level's PC
    planned only when it is needed. The guides are kept in `run.guides` too."""
    out: list[Guide] = []
    scene, R = run.scene, run.R
    paper = run.corners["pc"][2] if "pc" in run.corners else math.inf
    for level in lvls:
        if stop():
            break
        t_phase = time.perf_counter()
        g_scene = guide_scene(scene, level)
        try:
            corners, pa_len = route(g_scene, STAR.mitre_limit, stop)
        except OutOfMemory as exc:
            run.reasons.append(f"{level.label}: {exc}")
            continue
        if stop():
            break
        run.corners[level.label] = (g_scene, corners, pa_len)
        if level.d is None:
            paper = pa_len
        elif skip and pa_len >= paper - run.settings.route_gain * R:
            run.phase(f"{level.label} (skipped: its PA is not shorter by route_gain * R)")
            run.skipped.append(level)
            continue
        run.phase(level.label)
        if not math.isfinite(pa_len):
            run.reasons.append(f"{level.label}: {no_pa(g_scene, corners)}")
            continue
        pc = functools.partial(level_pc, run, level, g_scene, corners, stop)
        ps = ps_guide(g_scene, corners)
        if ps is not None:
            out.append(Guide("ps" + level.label[2:], ps, False, pa_len, pc=pc))
        else:
            out.append(Guide("pa" + level.label[2:], pa_guide(g_scene, corners), False, pa_len, True, pc=pc))
        run.stats[f"time_route_{level.label}"] = time.perf_counter() - t_phase
    run.guides += out
    return out


def level_pc(run, level: GuideLevel, g_scene: Scene, corners: CornerSource | None, stop: Termination,
             cutoff: float = math.inf) -> Path | None:
    """The pipeline's PC for one level (its stages 1-2 and PA reused). At the paper's level it is `star`'s own
    answer (its settings, its centring moves): a candidate as it is, so star-plus is never weaker than `star`.
    `cutoff` is the pipeline's: centring combinations that cannot give a PC shorter than it are not planned."""
    t_phase = time.perf_counter()
    paper = level.d is None
    settings = STAR if paper else replace(STAR, k_paths=run.settings.k_paths, centring=False)
    res = plan_pipeline(g_scene, settings, stop=stop, corners=corners, legs=PAPER_LEGS, cutoff=cutoff)
    run.stats[f"time_pipeline_{level.label}"] = time.perf_counter() - t_phase
    if paper:
        run.artefacts["star"] = res.artefacts
        run.star = res
    if res.path is None:
        run.reasons.append(f"{'star' if paper else level.label}: {res.reason}")
    elif paper:
        run.add(res.path, "star")  # checked by the pipeline against the real footprint
    return res.path


def shorten_guides(run, guides: list[Guide], stop: Termination, extra: Extra | None = None, suffix: str = "") -> None:
    """Shorten the guides in order of their PA, each while its PA is shorter than the cheapest option so far (a
    path along its route is no shorter); a guide that gives no chain is replaced by its level's PC."""
    gain = 1e-4 * run.R
    for g in sorted(guides, key=lambda g: (g.pa_length, g.label)):
        if stop():
            break
        best = run.best
        if best is not None and best.source != "star" and g.pa_length >= best.cost - gain:
            continue
        if g.path is not None and shorten_one(run, g.label + suffix, g.path, g.free, g.poses_only, extra, stop):
            continue
        if g.pc is not None and not stop():
            pc = g.pc()
            if pc is not None:
                shorten_one(run, "pc" + g.label[2:] + suffix, pc, g.label == "ps", False, extra, stop)


def shorten_one(run, label: str, guide: Path, known_free: bool, poses_only: bool, extra: Extra | None,
                stop: Termination):
    """One guide through the DAG, with gates where it passes a gap; the chain a candidate (`label`)."""
    t_phase = time.perf_counter()
    scene, checker = run.scene, run.scene.checker
    free = known_free or (not poses_only and checker.path_free(guide))
    gates = tuple(gate_nodes(guide, checker, reverse=scene.vehicle.can_reverse and run.settings.flip)) \
        if run.settings.gates and not known_free else ()
    ex = Extra(gates) + (extra or Extra())
    short, st = shortcut(guide, scene.start, scene.goal, checker, run.steer, run.options(), guide_free=free,
                         extra=ex, stop=stop)
    run.stats[f"shortcut_{label}"] = {**vars(st), "gates": len(gates)}
    run.stats[f"time_shortcut_{label}"] = time.perf_counter() - t_phase
    if short is None:
        run.reasons.append(f"{label}: no free chain of exact connections along the guide")
        return None
    return run.add(short, label)
