"""OMPL's geometric planners on Reeds-Shepp and Dubins state spaces, behind the shared interface.

Registered as `ompl-<planner>-<rs|dubins>`. What is held to the shared model:
- state validity is the shared footprint checker, exact (no margin);
- motions (`motion_check="batched"`, the default) are checked whole, one Python call each: the exact
  Reeds-Shepp / Dubins curve OMPL interpolates between the two states, swept by the validator's own
  `first_collision` (starplanner.motion), so OMPL accepts exactly the motions the validator accepts, with no
  margin and no resolution. `motion_check="per-state"` keeps the older scheme for comparison: OMPL's discrete
  checks every `resolution` metres with the footprint grown so that nothing between two checks is missed;
- the objective is path length; the seed is honoured (`RNG.setSeed` before the objects are built). The budget
  is the time limit `plan` passes (`default_time_limit` when none), or, for runs that must not depend on the
  machine's load, `iterations`: a count of the planner's termination-condition polls (about one per
  iteration of its main loop), under which the same seed gives the same path; the time limit still caps it;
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

from starplanner.collision import CollisionChecker
from starplanner.motion import MotionCheck, motion_path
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
MOTION_CHECKS = ("batched", "per-state")
MAX_STATES_PER_MOTION = 100_000


def _quiet():
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_NONE)


class OMPLPlanner(Planner):
    """An OMPL geometric planner on a Reeds-Shepp (`rs`) or Dubins (`dubins`) state space."""

    default_time_limit = 5.0

    def __init__(self, planner: str = "rrtstar", space: str = "rs", resolution: float | None = None,
                 simplify: bool = False, slices: int = 40, range: float | None = None,
                 margin: float | str = "auto", motion_check: str = "batched", iterations: int | None = None):
        if planner not in PLANNERS:
            raise ValueError(f"unknown OMPL planner {planner!r}; one of {', '.join(PLANNERS)}")
        if space not in ("rs", "dubins"):
            raise ValueError("space must be 'rs' or 'dubins'")
        if resolution is not None and not resolution > 0:
            raise ValueError("resolution must be > 0 (metres)")
        if motion_check not in MOTION_CHECKS:
            raise ValueError(f"motion_check must be one of {', '.join(MOTION_CHECKS)}, got {motion_check!r}")
        if iterations is not None and not (isinstance(iterations, int) and iterations >= 1):
            raise ValueError("iterations must be a whole number >= 1")
        self.planner, self.space = planner, space
        self.resolution, self.simplify, self.slices, self.range = resolution, bool(simplify), int(slices), range
        if margin != "auto" and not (isinstance(margin, (int, float)) and margin >= 0):
            raise ValueError("margin must be 'auto' or a distance >= 0")
        self.margin, self.motion_check, self.iterations = margin, motion_check, iterations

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
        budget = float(time_limit if time_limit is not None else self.default_time_limit)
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
        batched = self.motion_check == "batched"
        res = self.resolution or 0.1 * min(v.length, v.width)
        if not batched:
            # at most MAX_STATES_PER_MOTION states on a motion across the whole space, so a huge scene or a
            # tiny car cannot ask for billions of checks; the margin grows with `res`, so a coarser resolution
            # stays conservative (it may refuse more, never accept a collision)
            res = max(res, space.getMaximumExtent() / MAX_STATES_PER_MOTION)
        if batched:
            grow = 0.0  # states are checked exactly; motions by the validator's own sweep
        elif self.margin == "auto":
            # Motions are checked at states `res` apart; between two, no body point moves more than
            # res/2 * (1 + d/R). Growing the footprint by that, plus the validator's own conservative slack
            # (its sweep tolerance), makes OMPL's discrete checks cover the sweep as the validator sees it.
            grow = 0.5 * res * (1 + v.circumradius / R) + checker.sweep_tolerance + checker.contact_tolerance
        else:
            grow = float(self.margin)
        t_start = time.perf_counter()
        deadline = t_start + budget
        timing = {"states": 0, "state_s": 0.0}

        ends = [(scene.start.x, scene.start.y, scene.start.theta), (scene.goal.x, scene.goal.y, scene.goal.theta)]

        def valid(state) -> bool:
            t = time.perf_counter()
            timing["states"] += 1
            try:
                if not batched and t > deadline:
                    # per-state motions are sequences of these calls (OMPL stops a motion at its first
                    # invalid state): past the deadline one False ends the motion, so the planner's loop
                    # sees its termination condition even where a motion would need millions of states
                    return False
                x, y, yaw = state.getX(), state.getY(), state.getYaw()
                if not (xmin <= x <= xmax and ymin <= y <= ymax):
                    return False
                p = Pose(x, y, yaw)
                if pose_valid(p, grow):
                    return True
                # the start and goal states themselves may sit closer than the margin to an obstacle: they
                # alone are checked exactly (a wider exemption let motions near the goal graze obstacles)
                return grow > 0 and any(abs(x - ex) + abs(y - ey) + abs(yaw - et) < 1e-9
                                        for ex, ey, et in ends) and pose_valid(p)
            finally:
                timing["state_s"] += time.perf_counter() - t

        ss.setStateValidityChecker(valid)
        si = ss.getSpaceInformation()
        motions = None
        if batched:
            motions = MotionCheck(checker, R, self.space, symmetric, deadline=deadline)
            validator = _validator_class()(si, motions)
            si.setMotionValidator(validator)
        else:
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
        polls = [0]
        t0 = time.perf_counter()
        sliced = self.planner in SLICED and self.slices > 1
        if self.iterations is not None:
            # a budget in termination-condition polls, independent of the machine's load; the time limit
            # still caps it (the result says which of the two ended the run)
            per_slice = max(1, self.iterations // self.slices) if sliced else self.iterations
            while polls[0] < self.iterations and time.perf_counter() < deadline:
                stop = min(self.iterations, polls[0] + per_slice)
                ss.solve(ob.PlannerTerminationCondition(_counting(polls, stop, deadline)))
                if pdef.hasExactSolution():
                    convergence.append((time.perf_counter() - t0, float(pdef.getSolutionPath().length())))
                if not sliced:
                    break
        elif sliced:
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
        stats = {"ompl_time": elapsed, "resolution_m": None if batched else res, "margin_m": grow,
                 "symmetric": symmetric, "motion_check": self.motion_check,
                 "states_checked": timing["states"], "state_check_s": timing["state_s"]}
        if motions is not None:
            stats.update(motions.stats.as_dict())
        else:
            stats["ompl_checked_motions"] = int(si.getMotionValidator().getCheckedMotionCount())
        stats["collision_check_s"] = timing["state_s"] + (motions.stats.seconds if motions is not None else 0.0)
        if self.iterations is not None:
            stats["iterations"] = polls[0]
            stats["budget_ended_by"] = "iterations" if polls[0] >= self.iterations else "time"
        artefacts = {"convergence": convergence}
        if not pdef.hasSolution():
            within = f"{self.iterations} iterations" if stats.get("budget_ended_by") == "iterations" \
                else f"{budget:g} s"
            if motions is not None and motions.stats.refused and not motions.stats.motions - motions.stats.refused:
                within += " (every motion refused: its sweep would need too many hulls for this vehicle)"
            return PlanResult(TIMEOUT, reason=f"no solution within {within}", stats=stats, artefacts=artefacts)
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
        sizer = motions or MotionCheck(checker, R, self.space, symmetric)
        if sizer.hulls(path) > sizer.max_hulls * max(1, len(raw)):
            # the per-state check accepted a path whose sweep the validator could not afford to build
            return failed("the path's sweep would need too many hulls for this vehicle (car tiny against R)",
                          stats=stats, artefacts=artefacts)
        del ss, planner, pdef, si, space
        return solved(path, stats=stats, artefacts=artefacts)

    def _exact(self, states: list[tuple[float, float, float]], R: float, symmetric: bool) -> Path:
        """The curve OMPL interpolates between consecutive states, as exact primitives (the same curves the
        batched motion check sweeps)."""
        prims: list[Primitive] = []
        poses = [Pose(*s) for s in states]
        for a, b in zip(poses, poses[1:], strict=False):
            seg = motion_path(a, b, R, self.space, symmetric)
            prims += [p for p in seg.primitives if p.length > 0]
        return Path(prims or [Primitive(poses[0], 0.0)])


def _counting(polls: list[int], stop: int, deadline: float):
    """A termination condition for OMPL: true once it has been polled `stop` times in all (or at the
    deadline, the time cap). Polls are counted in `polls[0]` across slices."""

    def done() -> bool:
        polls[0] += 1
        return polls[0] > stop or time.perf_counter() > deadline

    return done


@functools.cache
def _validator_class():
    """`ompl.base.MotionValidator` subclass around a `MotionCheck` (built on first use: OMPL is optional).

    OMPL 2.0's nanobind trampoline forwards only `checkMotion(s1, s2)` to Python: its C++
    `checkMotion(s1, s2, lastValid)`, which KPIECE, LBKPIECE and RRT-Connect-style planners call, calls the
    two-argument one and leaves `lastValid` as the caller set it (the planners then discard the valid prefix:
    slower, never wrong). Newer bindings look up `checkMotionWithLastValid(s1, s2, state) -> (valid,
    fraction)` and write the state through the reference; both are provided, so a later wheel uses them."""
    from ompl import base as ob

    class SweptMotionValidator(ob.MotionValidator):
        def __init__(self, si, motions: MotionCheck):
            super().__init__(si)
            self.motions = motions
            self.si = si  # keep the space information alive as long as the validator

        @staticmethod
        def _pose(s) -> Pose:
            return Pose(s.getX(), s.getY(), s.getYaw())

        def checkMotion(self, s1, s2, lastValid=None):  # noqa: N802 (OMPL's name)
            if lastValid is None:
                return self.motions.check(self._pose(s1), self._pose(s2))
            ok, frac = self.checkMotionWithLastValid(s1, s2, lastValid[0] if lastValid else None)
            if isinstance(lastValid, list):
                lastValid[1:] = [frac]
            return ok

        def checkMotionWithLastValid(self, s1, s2, state):  # noqa: N802
            ok, frac, last = self.motions.first_invalid(self._pose(s1), self._pose(s2))
            if not ok and state is not None:
                # the pose where the sweep first touches, checked free by `first_invalid` (else the start)
                p = last or self._pose(s1)
                state.setX(p.x)
                state.setY(p.y)
                state.setYaw(wrap_angle(p.theta))
            return ok, frac

    return SweptMotionValidator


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
