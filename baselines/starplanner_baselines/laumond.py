"""`laumond`: holonomic path, then Reeds-Shepp subdivision (Laumond, Jacobs, Taix, Murray 1994).

The competitor the paper cites. Take a collision-free holonomic path (here the star pipeline's PA, so the
two planners start from the same geometric path), and replace it by Reeds-Shepp shortest paths between
configurations on it: try the whole stretch; where the RS path collides, split the stretch at its middle
(heading along the holonomic path there) and recurse. Then shortcut: from each kept configuration jump to
the farthest later one that a collision-free RS path reaches. It isolates what the paper's fillets and
Star maneuvers buy over a generic steering-function approach on the same PA.

Every stage honours the time limit: stage 1 and the PA search are the star pipeline's bounded ones
(`pipeline.offset_within`, the lazy A* over the reduced visibility graph), the subdivision and the shortcut look
at the deadline before every Reeds-Shepp path (the shortcut then keeps the configurations the subdivision
reached); only the free Reeds-Shepp paths are kept, so memory stays small.
"""

from __future__ import annotations

import numpy as np

from starplanner.bounded import OutOfMemory
from starplanner.params import flag, integer, number
from starplanner.path import Path, Primitive
from starplanner.planner import Planner, PlanResult, Termination, failed, solved, timed_out
from starplanner.registry import register
from starplanner.scene import Pose, Scene
from starplanner.star.candidates import CornerSource
from starplanner.star.pipeline import offset_within
from starplanner.star.shortest import MAX_HEAP_ENTRIES
from starplanner.steering import reeds_shepp


class _Holonomic:
    """A polyline parametrised by arc length, with the heading of the segment at each point."""

    def __init__(self, pts: np.ndarray):
        self.pts = pts
        seg = np.diff(pts, axis=0)
        self.lens = np.hypot(seg[:, 0], seg[:, 1])
        self.cum = np.concatenate([[0.0], np.cumsum(self.lens)])
        self.heads = np.arctan2(seg[:, 1], seg[:, 0])

    @property
    def length(self) -> float:
        return float(self.cum[-1])

    def config(self, s: float) -> Pose:
        k = int(np.clip(np.searchsorted(self.cum, s, side="right") - 1, 0, len(self.lens) - 1))
        t = (s - self.cum[k]) / self.lens[k] if self.lens[k] > 0 else 0.0
        p = self.pts[k] + t * (self.pts[k + 1] - self.pts[k])
        return Pose(float(p[0]), float(p[1]), float(self.heads[k]))


@register("laumond")
class LaumondPlanner(Planner):
    deterministic = True
    default_time_limit = 10.0  # s, where plan() is given none: the subdivision checks it
    description = "Laumond et al. 1994: the star pipeline's PA subdivided into collision-free Reeds-Shepp paths"

    parameters = (
        integer("max_depth", 10, "most halvings of a stretch of PA before giving up", low=1, high=40),
        flag("shortcut", True, "after subdividing, jump to the farthest configuration a free RS path reaches"),
        number("mitre_limit", 2.0, "offset spikes clipped at this many z (none: every mitre vertex kept)",
               low=1.0, high=1e6, optional=True),
    )

    def cannot_attempt(self, scene: Scene) -> str | None:
        if scene.vehicle.can_reverse:
            return None
        return "Reeds-Shepp steering needs reversing and the vehicle cannot reverse"

    def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
        pa = self._holonomic(scene, stop)
        if isinstance(pa, PlanResult):
            return pa
        hol = _Holonomic(pa)
        steer = _Steering(scene.checker, scene.vehicle.turning_radius)
        configs: list[Pose] = [scene.start]  # the start, points of the holonomic path, the goal

        def subdivide(sa: float, a: Pose, sb: float, b: Pose, depth: int) -> bool:
            if stop():
                return False
            if steer(a, b) is not None:
                configs.append(b)
                return True
            if depth == 0:
                return False
            sm = 0.5 * (sa + sb)
            m = hol.config(sm)
            return subdivide(sa, a, sm, m, depth - 1) and subdivide(sm, m, sb, b, depth - 1)

        if not subdivide(0.0, scene.start, hol.length, scene.goal, self.max_depth):
            if stop():
                return timed_out("time limit reached during subdivision")
            return failed(f"Reeds-Shepp subdivision of PA did not converge within depth {self.max_depth}")
        subdivided = len(configs) - 1
        poses = self._shortcut(configs, steer, stop) if self.shortcut else configs
        prims: list[Primitive] = []
        for a, b in zip(poses, poses[1:], strict=False):
            prims += [p for p in steer(a, b).primitives if p.length > 0]
        path = Path(prims or [Primitive(scene.start, 0.0)])
        return solved(path, stats={"pieces_subdivided": subdivided, "pieces_after_shortcut": len(poses) - 1},
                      artefacts={"pa": hol.pts, "configurations": poses})

    def _holonomic(self, scene: Scene, stop: Termination) -> np.ndarray | PlanResult:
        """The star pipeline's PA (its points), with stage 1 and the search under `stop`
        (`pipeline.offset_within`, the lazy A* of `CornerSource.exact_pa`); a PlanResult where there is none."""
        try:
            env = offset_within(scene, self.mitre_limit, stop)
        except OutOfMemory as exc:
            return failed(f"offsetting the obstacles: {exc}")
        if env is None:
            return timed_out("time limit reached while offsetting the obstacles")
        start, goal = (scene.start.x, scene.start.y), (scene.goal.x, scene.goal.y)
        sp, nodes, stats = CornerSource(env, reduced=True).exact_pa(start, goal, stop)
        if not sp.found:
            if stats.get("timed_out") or stop():
                return timed_out("time limit reached while searching for PA")
            if stats.get("too_large"):
                return failed(f"the visibility search for PA needs more than {MAX_HEAP_ENTRIES:,} heap entries")
            return failed("no holonomic path (PA) between start and goal among the offset polygons")
        return nodes[list(sp.nodes)]

    @staticmethod
    def _shortcut(poses: list[Pose], steer: _Steering, stop: Termination) -> list[Pose]:
        """From each kept configuration, the farthest later one a free RS path reaches (the next one, which the
        subdivision reached, once `stop` says so)."""
        kept, i = [poses[0]], 0
        while i < len(poses) - 1:
            j = len(poses) - 1
            while j > i + 1 and (stop() or steer(poses[i], poses[j]) is None):
                j = i + 1 if stop() else j - 1
            kept.append(poses[j])
            i = j
        return kept


class _Steering:
    """Reeds-Shepp paths between configurations with their sweep verdicts, each computed once. Only the free
    paths are kept (a few; the many colliding ones are remembered as a verdict), so memory stays small."""

    def __init__(self, checker, radius: float):
        self.checker, self.radius = checker, radius
        self.free: dict[tuple, Path] = {}
        self.blocked: set[tuple] = set()

    def __call__(self, a: Pose, b: Pose) -> Path | None:
        k = (a.x, a.y, a.theta, b.x, b.y, b.theta)
        if k in self.free:
            return self.free[k]
        if k in self.blocked:
            return None
        p = reeds_shepp.shortest_path(a, b, self.radius)
        if self.checker.first_collision(p) is None:
            self.free[k] = p
            return p
        self.blocked.add(k)
        return None
