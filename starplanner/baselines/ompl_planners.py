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

import time
from dataclasses import dataclass, field
from typing import Any, ClassVar

from starplanner.collision import CollisionChecker, sampling_margin
from starplanner.motion import MotionCheck, ompl_validator_class
from starplanner.params import choice, flag, integer, number
from starplanner.path import Path, Primitive
from starplanner.planner import Planner, PlanResult, Termination, failed, solved, timed_out
from starplanner.registry import register
from starplanner.scene import Pose, Scene, wrap_angle
from starplanner.steering import motion_path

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


@dataclass
class _Problem:
    """One OMPL problem as built for a scene: the SimpleSetup and what it holds, and our checks' counters."""

    ss: Any
    si: Any
    space: Any
    pdef: Any
    planner: Any
    checker: CollisionChecker
    symmetric: bool
    batched: bool
    res: float
    grow: float
    motions: MotionCheck | None
    timing: dict = field(default_factory=lambda: {"states": 0, "state_s": 0.0})


class OMPLPlanner(Planner):
    """An OMPL geometric planner (`algorithm`) on a Reeds-Shepp (`rs`) or Dubins (`dubins`) state space; one
    registered subclass per algorithm and space (`ompl-<algorithm>-<space>`)."""

    algorithm: ClassVar[str] = "rrtstar"
    space: ClassVar[str] = "rs"
    default_time_limit = 5.0
    parameters = (
        number("resolution", None, "per-state checks: spacing in metres (none: a tenth of the car's width)",
               low=0.0, low_open=True, high=1e4, optional=True),
        flag("simplify", False, "OMPL's path simplifier after solve (within the time limit)"),
        integer("slices", 40, "anytime planners: solve() calls the budget is split into (convergence samples)",
                low=1, high=10_000),
        number("range", None, "the planner's range (OMPL's setRange), metres (none: OMPL's default)", low=0.0,
               low_open=True, high=1e6, optional=True),
        number("margin", "auto", "per-state checks: footprint growth in metres (auto: covers the sweep)",
               low=0.0, high=1e3, also=("auto",)),
        choice("motion_check", "batched", MOTION_CHECKS,
               "batched: each motion swept whole by the validator's sweep; per-state: OMPL's discrete checks"),
        integer("iterations", None, "budget in termination-condition polls instead of seconds (none: time)",
                low=1, high=10**9, optional=True),
    )

    @property
    def optimal(self) -> bool:
        return PLANNERS[self.algorithm][1]

    def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
        from ompl import util as ou

        _quiet()
        if self.space == "rs" and not scene.vehicle.can_reverse:
            return failed("Reeds-Shepp paths reverse and the vehicle cannot reverse; use the dubins space")
        if scene.start.distance(scene.goal) == 0 and scene.start.heading_error(scene.goal) == 0:
            # OMPL does not notice a start that is already the goal and wanders off: answer it here
            return solved(Path([Primitive(scene.start, 0.0)]), stats={"trivial": True})
        if seed is not None:
            # before any OMPL object draws random numbers; OMPL ignores a zero seed, so seed s is s + 1
            ou.RNG.setSeed(int(seed) % 0xFFFFFFFF + 1)
        budget = float(stop.remaining())
        prob = self._problem(scene, stop)
        t0 = time.perf_counter()
        convergence, polls = self._run(prob, budget, stop)
        return self._result(prob, scene, convergence, polls, budget, time.perf_counter() - t0)

    def _problem(self, scene: Scene, stop: Termination) -> _Problem:
        """The state space (symmetric Dubins where the planner needs it), bounds, validity and motion checks, start
        and goal, the path-length objective and the planner."""
        from ompl import base as ob
        from ompl import geometric as og

        v = scene.vehicle
        R = v.turning_radius
        symmetric = self.space == "dubins" and (self.optimal or self.algorithm in BIDIRECTIONAL)
        space = ob.ReedsSheppStateSpace(R) if self.space == "rs" else ob.DubinsStateSpace(R, symmetric)
        bounds = ob.RealVectorBounds(2)
        xmin, ymin, xmax, ymax = scene.bounds
        bounds.setLow(0, xmin)
        bounds.setLow(1, ymin)
        bounds.setHigh(0, xmax)
        bounds.setHigh(1, ymax)
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        checker = scene.checker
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
            # Motions are checked at states `res` apart: the sampling margin covers the sweep between them.
            grow = sampling_margin(checker, res)
        else:
            grow = float(self.margin)
        si = ss.getSpaceInformation()
        prob = _Problem(ss, si, space, ss.getProblemDefinition(), None, checker, symmetric, batched, res, grow, None)
        ss.setStateValidityChecker(self._validity(prob, scene, stop))
        if batched:
            prob.motions = MotionCheck(checker, R, self.space, symmetric, stop=stop)
            si.setMotionValidator(ompl_validator_class()(si, prob.motions))
        else:
            si.setStateValidityCheckingResolution(min(1.0, res / space.getMaximumExtent()))
        start, goal = si.allocState(), si.allocState()
        for st, pose in ((start, scene.start), (goal, scene.goal)):
            st.setX(pose.x)
            st.setY(pose.y)
            st.setYaw(wrap_angle(pose.theta))  # OMPL's yaw bounds are [-pi, pi): pi itself is "invalid"
        ss.setStartAndGoalStates(start, goal)
        ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
        prob.planner = getattr(og, PLANNERS[self.algorithm][0])(si)
        if self.range is not None and hasattr(prob.planner, "setRange"):
            prob.planner.setRange(float(self.range))
        ss.setPlanner(prob.planner)
        return prob

    @staticmethod
    def _validity(prob: _Problem, scene: Scene, stop: Termination):
        """The state validity checker: the shared footprint check (grown by `prob.grow` for per-state motion
        checks), timed into `prob.timing`."""
        xmin, ymin, xmax, ymax = scene.bounds
        pose_valid, grow, timing, batched = prob.checker.pose_valid, prob.grow, prob.timing, prob.batched
        ends = [(scene.start.x, scene.start.y, scene.start.theta), (scene.goal.x, scene.goal.y, scene.goal.theta)]

        def valid(state) -> bool:
            t = time.perf_counter()
            timing["states"] += 1
            try:
                if not batched and stop():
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

        return valid

    def _run(self, prob: _Problem, budget: float, stop: Termination) -> tuple[list[tuple[float, float]], list[int]]:
        """Solve within the budget: in slices for the anytime planners (the best cost after each is the
        convergence), or in termination-condition polls with `iterations`."""
        from ompl import base as ob

        ss, pdef = prob.ss, prob.pdef
        convergence: list[tuple[float, float]] = []
        polls = [0]
        t0 = time.perf_counter()
        deadline = stop.deadline if stop.deadline is not None else t0 + budget
        sliced = self.algorithm in SLICED and self.slices > 1

        def record() -> None:
            if pdef.hasExactSolution():
                convergence.append((time.perf_counter() - t0, float(pdef.getSolutionPath().length())))

        if self.iterations is not None:
            # a budget in termination-condition polls, independent of the machine's load; the time limit
            # still caps it (the result says which of the two ended the run)
            per_slice = max(1, self.iterations // self.slices) if sliced else self.iterations
            while polls[0] < self.iterations and time.perf_counter() < deadline:
                ss.solve(ob.PlannerTerminationCondition(_counting(polls, min(self.iterations, polls[0] + per_slice),
                                                                  deadline)))
                record()
                if not sliced:
                    break
        elif sliced:
            dt = budget / self.slices
            while True:
                left = budget - (time.perf_counter() - t0)
                if left <= 1e-3:
                    break
                ss.solve(min(dt, left))
                record()
        else:
            ss.solve(budget)
            record()
        return convergence, polls

    def _result(self, prob: _Problem, scene: Scene, convergence, polls, budget: float, elapsed: float) -> PlanResult:
        """The solution copied out of OMPL at once, as the exact curves OMPL interpolates, or why there is none."""
        from ompl import geometric as og

        pdef, motions = prob.pdef, prob.motions
        stats = {"ompl_time": elapsed, "resolution_m": None if prob.batched else prob.res, "margin_m": prob.grow,
                 "symmetric": prob.symmetric, "motion_check": self.motion_check,
                 "states_checked": prob.timing["states"], "state_check_s": prob.timing["state_s"]}
        if motions is not None:
            stats.update(motions.stats.as_dict())
        else:
            stats["ompl_checked_motions"] = int(prob.si.getMotionValidator().getCheckedMotionCount())
        stats["collision_check_s"] = prob.timing["state_s"] + (motions.stats.seconds if motions is not None else 0.0)
        ended_by = None
        if self.iterations is not None:
            stats["iterations"] = polls[0]
            ended_by = stats["budget_ended_by"] = "iterations" if polls[0] >= self.iterations else "time"
        kw = {"stats": stats, "artefacts": {"convergence": convergence}, "convergence": tuple(convergence),
              "budget_ended_by": ended_by}
        if not pdef.hasSolution():
            within = f"{self.iterations} iterations" if ended_by == "iterations" else f"{budget:g} s"
            if motions is not None and motions.stats.refused and not motions.stats.motions - motions.stats.refused:
                within += " (every motion refused: its sweep would need too many hulls for this vehicle)"
            return timed_out(f"no solution within {within}", **kw)
        if not pdef.hasExactSolution():
            gap = float(pdef.getSolutionDifference())
            return failed(f"only an approximate solution, {gap:.3g} from the goal", **kw)
        R = scene.vehicle.turning_radius
        # Copy to Python numbers now: the solution path is a reference into pdef (see DEVELOPERS.md).
        raw = _states(og.PathGeometric(prob.ss.getSolutionPath()))
        stats["raw_length_ompl"] = float(pdef.getSolutionPath().length())
        stats["raw_states"] = len(raw)
        path = self._exact(raw, R, prob.symmetric)
        stats["raw_length"] = path.length
        if self.simplify:
            prob.ss.simplifySolution(max(0.1, 0.1 * budget))
            simp = _states(og.PathGeometric(prob.ss.getSolutionPath()))
            kw["artefacts"]["raw_path"] = path
            path = self._exact(simp, R, prob.symmetric)
            stats["simplified_length"] = path.length
        sizer = motions or MotionCheck(prob.checker, R, self.space, prob.symmetric)
        if sizer.hulls(path) > sizer.max_hulls * max(1, len(raw)):
            # the per-state check accepted a path whose sweep the validator could not afford to build
            return failed("the path's sweep would need too many hulls for this vehicle (car tiny against R)", **kw)
        return solved(path, **kw)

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


def _states(path) -> list[tuple[float, float, float]]:
    out = []
    for i in range(path.getStateCount()):
        s = path.getState(i)
        out.append((float(s.getX()), float(s.getY()), float(s.getYaw())))
    return out


def _register_all() -> None:
    """One OMPLPlanner subclass per algorithm and space, registered as `ompl-<algorithm>-<space>`."""
    for key, (cls_name, _opt, desc) in PLANNERS.items():
        for space, label in (("rs", "Reeds-Shepp"), ("dubins", "Dubins")):
            cls = type(f"OMPL{cls_name}_{space}", (OMPLPlanner,),
                       {"algorithm": key, "space": space, "__module__": __name__,
                        "description": f"OMPL {desc} on the {label} state space"})
            cls.__qualname__ = cls.__name__
            register(f"ompl-{key}-{space}", cls)
            globals()[cls.__name__] = cls  # importable by name (pickling, repr)


_register_all()
