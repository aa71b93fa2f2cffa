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
  iteration of its main loop; for PRM and PRM*, one per roadmap milestone, see `ompl_budget`), under which the
  same seed gives the same path; the time limit still caps it. Every planner is solved once for the budget;
- `simplify`: the solve gets the budget minus a reserve (`ompl_budget.simplify_reserve`: a fifth of it, at least
  0.05 s, at most half) and OMPL's simplifier works on a copy of the solution within the reserve, with the motion
  check's deadline moved to the budget's end. The simplified path is kept only if the shared validator accepts
  it and it is not longer than the raw one; stats say which (`simplify_result`);
- the solution is copied out of OMPL at once (its path is a reference into the problem definition) and turned
  into exact primitives: between consecutive states, the same Reeds-Shepp / Dubins curve OMPL interpolates;
- approximate solutions are failures with the distance to the goal as the reason (PRM's path extracted after
  an iteration budget is stored as approximate with difference 0: it is a solution when it ends at the goal);
- convergence: RRT*, Informed RRT* and SORRT* (`TRACED`) record every improvement of their best cost as it is
  polled, with its path traced out of the planner data; BIT* (`STOPPING`) stops at each improvement to copy it.
  After the solve each is checked by the shared validator and only accepted ones are kept, as (seconds since
  `_solve` began, exact length). Other planners record their final solution at the time the solve returned
  (AORRTC: when its cost was first polled);
- after each run the cycle between our Python motion validator and the space information is broken
  (`ompl_budget.release`), which nanobind would otherwise report as leaked at exit.

Dubins spaces: OMPL's symmetric variant may traverse a Dubins curve backwards between two states, i.e. drive in
reverse. For a vehicle that can reverse the optimal planners and those that need symmetry (`SYMMETRIC_ONLY`) get
it, and such pieces are kept as reverse driving. For a vehicle that cannot, every planner runs on the forward-only
space, and those that need symmetry fail at once.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, field
from typing import Any, ClassVar

from starplanner.collision import CollisionChecker, sampling_margin
from starplanner.motion import MotionCheck, ompl_validator_class
from starplanner.params import ParameterError, choice, flag, integer, number
from starplanner.path import Path, Primitive
from starplanner.planner import MAX_TIME_LIMIT, Planner, PlanResult, Termination, failed, solved, timed_out
from starplanner.registry import register
from starplanner.scene import Pose, Scene, wrap_angle
from starplanner.steering import motion_path
from starplanner_baselines import ompl_budget
from starplanner_baselines.ompl_budget import Poll, path_states
from starplanner_baselines.ompl_catalogue import (
    PLANNERS,
    ROADMAPS,
    STOPPING,
    SYMMETRIC_ONLY,
    TRACED,
    TUNABLE,
    WITH_BEST_COST,
)

MOTION_CHECKS = ("batched", "per-state")
MAX_STATES_PER_MOTION = 100_000
DEFAULT_RANGE_FRACTION = 0.2  # OMPL's default range: this fraction of the space's maximum extent (a test asks OMPL)


def _quiet():
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_NONE)


@dataclass
class _Problem:
    """One OMPL problem as built for a scene: the SimpleSetup and what it holds, and our checks' counters.
    `stop` is what the checks honour (the solve's deadline, then the simplification's)."""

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
    stop: Termination
    goal: tuple[float, float, float]
    motions: MotionCheck | None = None
    validator: Any = None
    timing: dict = field(default_factory=lambda: {"states": 0, "state_s": 0.0})


@dataclass
class _Run:
    """What a solve left: the poll (its count and records), when it ended (seconds since `_solve` began) and how
    long it took."""

    poll: Poll
    t0: float  # time.perf_counter() when `_solve` began
    t_end: float
    seconds: float


class OMPLPlanner(Planner):
    """An OMPL geometric planner (`algorithm`) on a Reeds-Shepp (`rs`) or Dubins (`dubins`) state space; one
    registered subclass per algorithm and space (`ompl-<algorithm>-<space>`)."""

    algorithm: ClassVar[str] = "rrtstar"
    space: ClassVar[str] = "rs"
    default_time_limit = 5.0
    parameters = (
        number("resolution", None, "per-state checks: spacing in metres (none: a tenth of the car's width)",
               low=0.0, low_open=True, high=1e4, optional=True),
        flag("simplify", False, "OMPL's path simplifier on a copy of the solution, within a fifth of the budget "
                                "(at least 0.05 s); kept only if valid and not longer"),
        number("range", None, "the planner's range (OMPL's setRange), metres (none: OMPL's default)", low=0.0,
               low_open=True, high=1e6, optional=True),
        number("range_scale", None, "the range as a factor of OMPL's default (a fifth of the space's maximum extent), "
               "so one value suits scenes of any size; none: OMPL's default", low=0.0, low_open=True, high=100.0,
               optional=True),
        number("goal_bias", None, "probability of sampling the goal (setGoalBias, where the planner has one; none: "
                                  "OMPL's default)", low=0.0, high=1.0, optional=True),
        number("rewire_factor", None, "scale of the rewiring radius or neighbour count (setRewireFactor, where the "
                                      "planner has one; none: OMPL's default)", low=1.0, high=100.0, optional=True),
        integer("samples_per_batch", None, "BIT*'s samples per batch (setSamplesPerBatch; none: OMPL's default)",
                low=1, high=10**6, optional=True),
        number("margin", "auto", "per-state checks: footprint growth in metres (auto: covers the sweep)",
               low=0.0, high=1e3, also=("auto",)),
        choice("motion_check", "batched", MOTION_CHECKS,
               "batched: each motion swept whole by the validator's sweep; per-state: OMPL's discrete checks"),
        integer("iterations", None, "budget in termination-condition polls instead of seconds (none: time)",
                low=1, high=10**9, optional=True),
    )

    def __init__(self, **values: Any):
        super().__init__(**values)
        from ompl import geometric as og

        cls = getattr(og, PLANNERS[self.algorithm][0])
        for name, setter in TUNABLE.items():
            if getattr(self, name) is not None and not hasattr(cls, setter):
                raise ParameterError(f"{name}: OMPL's {PLANNERS[self.algorithm][0]} has no {setter}")
        if self.range_scale is not None and (self.range is not None or not hasattr(cls, "setRange")):
            raise ParameterError("range_scale: give range or range_scale, not both" if self.range is not None
                                 else f"range_scale: OMPL's {PLANNERS[self.algorithm][0]} has no setRange")

    @property
    def optimal(self) -> bool:
        return PLANNERS[self.algorithm][1]

    def cannot_attempt(self, scene: Scene) -> str | None:
        if self.space == "rs" and not scene.vehicle.can_reverse:
            return "Reeds-Shepp paths reverse and the vehicle cannot reverse; use the dubins space"
        if self.space == "dubins" and not scene.vehicle.can_reverse and self.algorithm in SYMMETRIC_ONLY:
            return (f"{PLANNERS[self.algorithm][0]} needs a symmetric space, which drives in reverse; this vehicle "
                    "cannot reverse")
        return None

    def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
        from ompl import util as ou

        t0 = time.perf_counter()
        _quiet()
        if scene.start.distance(scene.goal) == 0 and scene.start.heading_error(scene.goal) == 0:
            # OMPL does not notice a start that is already the goal and wanders off: answer it here
            return solved(Path([Primitive(scene.start, 0.0)]), stats={"trivial": True})
        if seed is not None:
            # before any OMPL object draws random numbers; OMPL ignores a zero seed, so seed s is s + 1
            ou.RNG.setSeed(int(seed) % 0xFFFFFFFF + 1)
        deadline = stop.deadline if stop.deadline is not None else t0 + MAX_TIME_LIMIT
        budget = max(deadline - time.perf_counter(), 0.0)
        reserve = ompl_budget.simplify_reserve(budget) if self.simplify else 0.0
        prob = self._problem(scene, Termination.until(deadline - reserve))
        try:
            run = self._run(prob, t0)
            return self._result(prob, scene, run, deadline, budget)
        finally:
            ompl_budget.release(prob.validator)

    def _problem(self, scene: Scene, stop: Termination) -> _Problem:
        """The state space (symmetric Dubins where the planner needs it and the vehicle may reverse), bounds,
        validity and motion checks (honouring `stop`), start and goal, the path-length objective and the planner."""
        from ompl import base as ob
        from ompl import geometric as og

        v = scene.vehicle
        R = v.turning_radius
        symmetric = self.space == "dubins" and v.can_reverse and (self.optimal or self.algorithm in SYMMETRIC_ONLY)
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
        start, goal = si.allocState(), si.allocState()
        for st, pose in ((start, scene.start), (goal, scene.goal)):
            st.setX(pose.x)
            st.setY(pose.y)
            st.setYaw(wrap_angle(pose.theta))  # OMPL's yaw bounds are [-pi, pi): pi itself is "invalid"
        prob = _Problem(ss, si, space, ss.getProblemDefinition(), None, checker, symmetric, batched, res, grow, stop,
                        (goal.getX(), goal.getY(), goal.getYaw()))
        ss.setStateValidityChecker(self._validity(prob, scene, stop))
        if batched:
            prob.motions = MotionCheck(checker, R, self.space, symmetric, stop=stop)
            prob.validator = ompl_validator_class()(si, prob.motions)
            si.setMotionValidator(prob.validator)
        else:
            si.setStateValidityCheckingResolution(min(1.0, res / space.getMaximumExtent()))
        ss.setStartAndGoalStates(start, goal)
        ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
        prob.planner = getattr(og, PLANNERS[self.algorithm][0])(si)
        for name, setter in TUNABLE.items():
            if getattr(self, name) is not None and hasattr(prob.planner, setter):
                getattr(prob.planner, setter)(getattr(self, name))
        if self.range_scale is not None:  # OMPL's default range (configurePlannerRange), scaled
            prob.planner.setRange(self.range_scale * DEFAULT_RANGE_FRACTION * si.getMaximumExtent())
        if self.space == "dubins" and not symmetric and hasattr(prob.planner, "setDelayCC"):
            # RRT* without delayed collision checks reuses a neighbour's verdict for the motion the other way
            # round when it rewires: wrong on the forward-only space (OMPL's default is delayed: kept so)
            prob.planner.setDelayCC(True)
        ss.setPlanner(prob.planner)
        return prob

    @staticmethod
    def _validity(prob: _Problem, scene: Scene, stop: Termination):
        """The state validity checker: the shared footprint check (grown by `prob.grow` for per-state motion
        checks), timed into `prob.timing`. It holds no OMPL object (no cycle through C++)."""
        xmin, ymin, xmax, ymax = scene.bounds
        pose_valid, grow, timing, batched = prob.checker.pose_valid_xyt, prob.grow, prob.timing, prob.batched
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
                if pose_valid(x, y, yaw, grow):
                    return True
                # the start and goal states themselves may sit closer than the margin to an obstacle: they
                # alone are checked exactly (a wider exemption let motions near the goal graze obstacles)
                return grow > 0 and any(abs(x - ex) + abs(y - ey) + abs(yaw - et) < 1e-9
                                        for ex, ey, et in ends) and pose_valid(x, y, yaw)
            finally:
                timing["state_s"] += time.perf_counter() - t

        return valid

    def _run(self, prob: _Problem, t0: float) -> _Run:
        """Solve once within `prob.stop`: under a `Poll` (counting with `iterations`, recording improvements
        where there is a best cost; BIT* stopping at each); PRM and PRM*, which a Python condition deadlocks,
        under OMPL's timed condition or, with `iterations`, `ompl_budget.roadmap_iterations`."""
        from ompl import base as ob

        t = time.perf_counter()
        watch = self.algorithm in WITH_BEST_COST
        poll = Poll(prob.stop.deadline, self.iterations, prob.planner if watch else None, prob.si, t0,
                    trace=self.algorithm in TRACED)
        try:
            if self.algorithm in ROADMAPS and self.iterations is not None:
                ompl_budget.roadmap_iterations(prob.ss, prob.planner, poll)
            elif self.algorithm in ROADMAPS:
                prob.ss.solve(ob.timedPlannerTerminationCondition(prob.stop.remaining()))
            elif self.algorithm in STOPPING:
                ompl_budget.stop_on_improvements(prob.ss, prob.planner, poll)
            else:
                prob.ss.solve(poll.condition())
        finally:
            poll.release()
        end = time.perf_counter()
        return _Run(poll, t0, end - t0, end - t)

    def _result(self, prob: _Problem, scene: Scene, run: _Run, deadline: float, budget: float) -> PlanResult:
        """The solution copied out of OMPL at once, as the exact curves OMPL interpolates (simplified within the
        reserve, up to `deadline`, if asked), with the checked convergence; or why there is none."""
        extra: dict = {}
        kw = {"stats": extra, "artefacts": {}}
        if self.iterations is not None:
            extra["iterations"] = run.poll.polls
            ended = run.t0 + run.t_end  # when the solve returned (perf_counter)
            kw["budget_ended_by"] = extra["budget_ended_by"] = (
                "iterations" if run.poll.polls >= self.iterations else "time" if ended >= run.poll.deadline
                else None)  # None: the planner stopped on its own (a solution, an exhausted search)
        raw, gap = self._solution(prob, extra)
        if raw is None:
            kw["stats"] = self._stats(prob, run) | extra
            if gap is not None:
                return failed(f"only an approximate solution, {gap:.3g} from the goal", **kw)
            within = f"{self.iterations} iterations" if kw.get("budget_ended_by") == "iterations" else f"{budget:g} s"
            motions = prob.motions
            if motions is not None and motions.stats.refused and not motions.stats.motions - motions.stats.refused:
                within += " (every motion refused: its sweep would need too many hulls for this vehicle)"
            return timed_out(f"no solution within {within}", **kw)
        exact = functools.partial(self._exact, R=scene.vehicle.turning_radius, symmetric=prob.symmetric)
        path = exact(raw)
        extra["raw_length"] = path.length
        convergence = ompl_budget.convergence(run.poll, path, run.t_end, exact, scene, extra)
        if self.simplify:
            kw["artefacts"]["raw_path"] = path
            prob.stop.deadline = deadline  # the checks now honour the simplification's deadline, not the solve's
            polls = ompl_budget.SIMPLIFY_POLLS if self.iterations is not None else None
            path = ompl_budget.simplify(prob.ss, deadline, polls, path, exact, scene, extra)
            if convergence and path.length < convergence[-1][1]:
                convergence.append((time.perf_counter() - run.t0, path.length))
        kw["stats"] = self._stats(prob, run) | extra
        kw["artefacts"]["convergence"] = convergence
        kw["convergence"] = tuple(convergence)
        sizer = prob.motions or MotionCheck(prob.checker, scene.vehicle.turning_radius, self.space, prob.symmetric)
        if sizer.hulls(path) > sizer.max_hulls * max(1, len(raw)):
            # the per-state check accepted a path whose sweep the validator could not afford to build
            return failed("the path's sweep would need too many hulls for this vehicle (car tiny against R)", **kw)
        return solved(path, **kw)

    def _solution(self, prob: _Problem, stats: dict) -> tuple[list[tuple[float, float, float]] | None, float | None]:
        """(the solution's states, None); (None, distance to the goal) for an approximate one; (None, None)
        without any. A roadmap's path extracted after an iteration budget is approximate with difference 0:
        a solution when it ends at the goal state."""
        from ompl import geometric as og

        pdef = prob.pdef
        if not pdef.hasSolution():
            return None, None
        # Copy to Python numbers now: the solution path is a reference into pdef (holding it across clear(), a
        # re-solve or simplification crashes the interpreter).
        raw = path_states(og.PathGeometric(prob.ss.getSolutionPath()))
        stats["raw_length_ompl"] = float(pdef.getSolutionPath().length())
        stats["raw_states"] = len(raw)
        if pdef.hasExactSolution():
            return raw, None
        gap = float(pdef.getSolutionDifference())
        if self.algorithm in ROADMAPS and gap == 0 and raw and raw[-1] == prob.goal:
            return raw, None
        return None, gap

    @staticmethod
    def _stats(prob: _Problem, run: _Run) -> dict:
        motions = prob.motions
        stats = {"ompl_time": run.seconds, "resolution_m": None if prob.batched else prob.res, "margin_m": prob.grow,
                 "symmetric": prob.symmetric, "motion_check": "batched" if prob.batched else "per-state",
                 "states_checked": prob.timing["states"], "state_check_s": prob.timing["state_s"]}
        if motions is not None:
            stats.update(motions.stats.as_dict())
        else:
            stats["ompl_checked_motions"] = int(prob.si.getMotionValidator().getCheckedMotionCount())
        stats["collision_check_s"] = prob.timing["state_s"] + (motions.stats.seconds if motions is not None else 0.0)
        return stats

    def _exact(self, states: list[tuple[float, float, float]], R: float, symmetric: bool) -> Path:
        """The curve OMPL interpolates between consecutive states, as exact primitives (the same curves the
        batched motion check sweeps)."""
        prims: list[Primitive] = []
        poses = [Pose(*s) for s in states]
        for a, b in zip(poses, poses[1:], strict=False):
            seg = motion_path(a, b, R, self.space, symmetric)
            prims += [p for p in seg.primitives if p.length > 0]
        return Path(prims or [Primitive(poses[0], 0.0)])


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
