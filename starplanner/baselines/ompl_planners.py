"""OMPL's geometric planners on Reeds-Shepp and Dubins state spaces, behind the shared interface.

Registered as `ompl-<planner>-<rs|dubins>`. What is held to the shared model:
- state validity is the shared footprint checker; motions are checked every `resolution` metres of path
  (OMPL's default, 1% of the space's extent, is far too coarse for a car);
- the objective is path length; the time limit and seed are honoured (`RNG.setSeed` before the objects are
  built; timed anytime runs still depend on machine speed, which OMPL does not make deterministic);
- the solution is copied out of OMPL at once (its path is a reference into the problem definition) and turned
  into exact primitives: between consecutive states, the same Reeds-Shepp / Dubins curve OMPL interpolates;
- approximate solutions are failures with the distance to the goal as the reason;
- anytime planners are solved in slices and the best cost after each slice is recorded as convergence.

Dubins spaces use the symmetric variant for the optimal and the bidirectional planners (what they need); OMPL may
traverse a Dubins curve backwards between two states, i.e. drive in reverse. Such pieces are kept as reverse
driving, so the metrics show it and the validator rejects them for a vehicle that cannot reverse.
"""

from __future__ import annotations

import functools
import time

from starplanner import dubins, reeds_shepp
from starplanner.collision import CollisionChecker
from starplanner.path import Path, Primitive
from starplanner.planner import FAILED, TIMEOUT, Planner, PlanResult, failed, register, solved
from starplanner.scene import Pose, Scene, wrap_angle

PLANNERS = {
    "rrtstar": ("RRTstar", True, "RRT* (Karaman & Frazzoli 2011)"),
    "informedrrtstar": ("InformedRRTstar", True, "Informed RRT* (Gammell et al. 2014)"),
    "sorrtstar": ("SORRTstar", True, "Sorted Informed RRT*"),
    "bitstar": ("BITstar", True, "Batch Informed Trees (Gammell et al. 2015)"),
    "aorrtc": ("AORRTC", True, "Asymptotically optimal RRT-Connect"),
    "prmstar": ("PRMstar", True, "PRM* (asymptotically optimal roadmap)"),
    "prm": ("PRM", False, "Probabilistic roadmap (Kavraki et al. 1996)"),
    "fmt": ("FMT", True, "Fast Marching Tree (Janson et al. 2015)"),
    "bfmt": ("BFMT", True, "Bidirectional FMT*"),
    "rrtconnect": ("RRTConnect", False, "RRT-Connect (Kuffner & LaValle 2000), first solution"),
    "rrt": ("RRT", False, "RRT (LaValle 1998), first solution"),
    "kpiece1": ("KPIECE1", False, "KPIECE (Sucan & Kavraki 2009), first solution"),
    "bkpiece1": ("BKPIECE1", False, "Bidirectional KPIECE, first solution"),
    "lbkpiece1": ("LBKPIECE1", False, "Lazy bidirectional KPIECE, first solution"),
}
# Anytime planners that keep their data across solve() calls, so solving in slices records convergence.
# AORRTC is anytime too, but a second solve() on it crashes the interpreter: it is solved once.
SLICED = {"rrtstar", "informedrrtstar", "sorrtstar", "bitstar", "prmstar", "prm"}
# Bidirectional planners grow a tree from the goal and use its motions in the opposite direction, which is
# only right on a symmetric space: on asymmetric Dubins they return colliding paths (seen in the tests).
BIDIRECTIONAL = {"rrtconnect", "bkpiece1", "lbkpiece1", "bfmt", "aorrtc"}


def _quiet():
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_NONE)


class OMPLPlanner(Planner):
    """An OMPL geometric planner on a Reeds-Shepp (`rs`) or Dubins (`dubins`) state space."""

    def __init__(self, planner: str = "rrtstar", space: str = "rs", time_limit: float = 5.0,
                 resolution: float | None = None, simplify: bool = False, slices: int = 40,
                 range: float | None = None, margin: float | str = "auto"):
        if planner not in PLANNERS:
            raise ValueError(f"unknown OMPL planner {planner!r}; one of {', '.join(PLANNERS)}")
        if space not in ("rs", "dubins"):
            raise ValueError("space must be 'rs' or 'dubins'")
        if not time_limit > 0:
            raise ValueError("time_limit must be > 0")
        if resolution is not None and not resolution > 0:
            raise ValueError("resolution must be > 0 (metres)")
        self.planner, self.space, self.time_limit = planner, space, float(time_limit)
        self.resolution, self.simplify, self.slices, self.range = resolution, bool(simplify), int(slices), range
        if margin != "auto" and not (isinstance(margin, (int, float)) and margin >= 0):
            raise ValueError("margin must be 'auto' or a distance >= 0")
        self.margin = margin

    @property
    def name(self) -> str:  # type: ignore[override]
        return f"ompl-{self.planner}-{self.space}"

    @property
    def optimal(self) -> bool:
        return PLANNERS[self.planner][1]

    def _solve(self, scene: Scene, time_limit: float | None, seed: int | None) -> PlanResult:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou

        _quiet()
        v = scene.vehicle
        if self.space == "rs" and not v.can_reverse:
            return failed("Reeds-Shepp paths reverse and the vehicle cannot reverse; use the dubins space")
        budget = float(time_limit or self.time_limit)
        R = v.turning_radius
        if scene.start.distance(scene.goal) == 0 and scene.start.heading_error(scene.goal) == 0:
            # OMPL does not notice a start that is already the goal and wanders off: answer it here
            return solved(Path([Primitive(scene.start, 0.0)]), stats={"trivial": True})
        if seed is not None:
            # before any OMPL object draws random numbers; OMPL ignores a zero seed, so seed s is s + 1
            ou.RNG.setSeed(int(seed) % 0xFFFFFFFF + 1)
        symmetric = self.space == "dubins" and (self.optimal or self.planner in BIDIRECTIONAL)
        space = ob.ReedsSheppStateSpace(R) if self.space == "rs" else ob.DubinsStateSpace(R, symmetric)
        bounds = ob.RealVectorBounds(2)
        xmin, ymin, xmax, ymax = scene.bounds
        bounds.setLow(0, xmin)
        bounds.setLow(1, ymin)
        bounds.setHigh(0, xmax)
        bounds.setHigh(1, ymax)
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        checker = CollisionChecker.of(scene)
        pose_valid = checker.pose_valid
        res = self.resolution or 0.1 * min(v.length, v.width)
        # Motions are checked at states `res` apart; between two, no body point moves more than
        # res/2 * (1 + d/R). Growing the footprint by that, plus the validator's own conservative slack
        # (its sweep tolerance), makes OMPL's discrete checks cover the sweep as the validator sees it.
        slack = checker.sweep_tolerance + checker.contact_tolerance
        grow = 0.5 * res * (1 + v.circumradius / R) + slack if self.margin == "auto" else float(self.margin)

        ends = [(scene.start.x, scene.start.y, scene.start.theta), (scene.goal.x, scene.goal.y, scene.goal.theta)]

        def valid(state) -> bool:
            x, y, yaw = state.getX(), state.getY(), state.getYaw()
            if not (xmin <= x <= xmax and ymin <= y <= ymax):
                return False
            p = Pose(x, y, yaw)
            if pose_valid(p, grow):
                return True
            # the start and goal states themselves may sit closer than the margin to an obstacle: they alone
            # are checked exactly (a wider exemption let motions near the goal graze obstacles unseen)
            return any(abs(x - ex) + abs(y - ey) + abs(yaw - et) < 1e-9 for ex, ey, et in ends) and pose_valid(p)

        ss.setStateValidityChecker(valid)
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(min(1.0, res / space.getMaximumExtent()))
        start, goal = si.allocState(), si.allocState()
        for st, pose in ((start, scene.start), (goal, scene.goal)):
            st.setX(pose.x)
            st.setY(pose.y)
            st.setYaw(wrap_angle(pose.theta))  # OMPL's yaw bounds are [-pi, pi): pi itself is "invalid"
        ss.setStartAndGoalStates(start, goal)
        ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
        cls = getattr(og, PLANNERS[self.planner][0])
        planner = cls(si)
        if self.range is not None and hasattr(planner, "setRange"):
            planner.setRange(float(self.range))
        ss.setPlanner(planner)
        pdef = ss.getProblemDefinition()

        convergence: list[tuple[float, float]] = []
        t0 = time.perf_counter()
        if self.planner in SLICED and self.slices > 1:
            dt = budget / self.slices
            while True:
                left = budget - (time.perf_counter() - t0)
                if left <= 1e-3:
                    break
                ss.solve(min(dt, left))
                if pdef.hasExactSolution():
                    convergence.append((time.perf_counter() - t0, float(pdef.getSolutionPath().length())))
        else:
            ss.solve(budget)
            if pdef.hasExactSolution():
                convergence.append((time.perf_counter() - t0, float(pdef.getSolutionPath().length())))
        elapsed = time.perf_counter() - t0
        stats = {"ompl_time": elapsed, "resolution_m": res, "margin_m": grow, "symmetric": symmetric}
        artefacts = {"convergence": convergence}
        if not pdef.hasSolution():
            return PlanResult(TIMEOUT, reason=f"no solution within {budget:g} s", stats=stats, artefacts=artefacts)
        if not pdef.hasExactSolution():
            gap = float(pdef.getSolutionDifference())
            return PlanResult(FAILED, reason=f"only an approximate solution, {gap:.3g} from the goal", stats=stats,
                              artefacts=artefacts)
        # Copy to Python numbers now: the solution path is a reference into pdef (see DEVELOPERS.md).
        raw = _states(og.PathGeometric(ss.getSolutionPath()))
        stats["raw_length_ompl"] = float(pdef.getSolutionPath().length())
        stats["raw_states"] = len(raw)
        path = self._exact(raw, R, symmetric)
        stats["raw_length"] = path.length
        if self.simplify:
            ss.simplifySolution(max(0.1, 0.1 * budget))
            simp = _states(og.PathGeometric(ss.getSolutionPath()))
            artefacts["raw_path"] = path
            path = self._exact(simp, R, symmetric)
            stats["simplified_length"] = path.length
        del ss, planner, pdef, si, space
        return solved(path, stats=stats, artefacts=artefacts)

    def _exact(self, states: list[tuple[float, float, float]], R: float, symmetric: bool) -> Path:
        """The curve OMPL interpolates between consecutive states, as exact primitives."""
        prims: list[Primitive] = []
        poses = [Pose(*s) for s in states]
        for a, b in zip(poses, poses[1:], strict=False):
            if self.space == "rs":
                seg = reeds_shepp.shortest_path(a, b, R)
            else:
                fwd = dubins.shortest_word(a, b, R) if a != b else None
                seg = fwd.to_path(a, R) if fwd else Path([Primitive(a, 0.0)])
                if symmetric and fwd is not None:
                    back = dubins.shortest_word(b, a, R)
                    if back.length < fwd.length - 1e-12:  # OMPL takes the b -> a curve, driven backwards
                        seg = Path([p.reversed() for p in reversed(back.to_path(b, R).primitives)])
            prims += [p for p in seg.primitives if p.length > 0]
        return Path(prims or [Primitive(poses[0], 0.0)])


def _states(path) -> list[tuple[float, float, float]]:
    out = []
    for i in range(path.getStateCount()):
        s = path.getState(i)
        out.append((float(s.getX()), float(s.getY()), float(s.getYaw())))
    return out


for _key, (_cls, _opt, _desc) in PLANNERS.items():
    for _space, _label in (("rs", "Reeds-Shepp"), ("dubins", "Dubins")):
        register(f"ompl-{_key}-{_space}", functools.partial(OMPLPlanner, planner=_key, space=_space),
                 description=f"OMPL {_desc} on the {_label} state space")
