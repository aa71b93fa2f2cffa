"""How an OMPL run spends its budget, and what it records on the way (the OMPL 2.0 nanobind wheel's rules).

- `Poll`: the termination condition OMPL polls, in Python and in the calling thread: a count of polls (the
  `iterations` budget, independent of the machine's load) and a deadline. Given a planner with `bestCost()`
  (RRT*, Informed RRT*, SORRT*; AORRTC too, untraced), it records each improvement with the time it was seen
  and, traced out of the planner data at once, the states of the improved path (`trace_best`). OMPL's
  `setIntermediateSolutionCallback` cannot take a Python callable in 2.0.1; this replaces it. BIT* is stopped
  at each improvement instead (`stop_on_improvements`);
- `roadmap_iterations`: an iteration budget for PRM and PRM*. Their solve() runs a solution-checking thread
  that it joins while holding the GIL, so a Python condition deadlocks it; instead the roadmap is grown and
  expanded in this thread under a `Poll`, between two solve() calls whose C++ condition is already true (the
  first adds the start and goal, the second extracts the path, stored as approximate with difference 0).
  With a time budget PRM runs under OMPL's own timed condition (C++, safe for its thread);
- `simplify_reserve`, `simplify`: OMPL's path simplifier on a copy of the solution, within a reserve kept out of
  the solve, kept only if valid and not longer;
- `convergence`: the recorded improvements, kept only where the shared validator accepts the exact path
  (checked after the solve, outside its time);
- `release`: breaks the reference cycles through C++ (the Python motion validator holds the space
  information, which holds the validator), which nanobind otherwise reports as leaks at exit. Nothing here
  keeps an OMPL object beyond a run.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

from starplanner.metrics import validate

#: What a simplification is given when `simplify` is set: this share of the budget, at least SIMPLIFY_MIN_S
#: seconds, never more than half the budget; the solve gets the rest.
SIMPLIFY_SHARE, SIMPLIFY_MIN_S = 0.2, 0.05
#: With an iteration budget the simplification is bounded by polls of its condition too (so the same seed gives
#: the same simplified path); the reserve's time still caps it.
SIMPLIFY_POLLS = 200
#: Polls per roadmap expansion under an iteration budget; growth gets twice as many (PRM's own 2:1 split).
ROADMAP_STEP = 30


def simplify_reserve(budget: float) -> float:
    """Seconds kept out of the solve for the simplification: max(SIMPLIFY_SHARE * budget, SIMPLIFY_MIN_S),
    at most half the budget.

    >>> simplify_reserve(5.0), simplify_reserve(0.1), simplify_reserve(0.06)
    (1.0, 0.05, 0.03)
    """
    return min(0.5 * budget, max(SIMPLIFY_SHARE * budget, SIMPLIFY_MIN_S))


def _xyz(s) -> tuple[float, float, float]:
    return float(s.getX()), float(s.getY()), float(s.getYaw())


def path_states(path) -> list[tuple[float, float, float]]:
    """The (x, y, yaw) of an OMPL PathGeometric's states, as Python floats."""
    return [_xyz(path.getState(i)) for i in range(path.getStateCount())]


def trace_best(planner, si) -> list[tuple[float, float, float]] | None:
    """The states of the planner's best path to a goal vertex, traced back through incoming edges in its planner
    data (a tree), copied to floats at once; None without a goal vertex reachable that way."""
    from ompl import base as ob

    pd = ob.PlannerData(si)
    planner.getPlannerData(pd)
    best = None
    for k in range(pd.numGoalVertices()):
        chain = [pd.getGoalIndex(k)]
        seen = set(chain)
        while chain and not pd.isStartVertex(chain[-1]):
            inc = pd.getIncomingEdges(chain[-1])
            if not inc or inc[0] in seen:
                chain = []  # not a tree path back to the start
            else:
                chain.append(inc[0])
                seen.add(inc[0])
        if not chain:
            continue
        states = [pd.getVertex(i).getState() for i in reversed(chain)]
        length = sum(si.distance(a, b) for a, b in zip(states, states[1:], strict=False))
        if best is None or length < best[0]:
            best = (length, [_xyz(s) for s in states])
    return None if best is None else best[1]


@dataclass
class Poll:
    """A termination condition for OMPL (`condition()`), called in the thread that called solve(): true once
    polled more than `limit` times (None: no count), or past `deadline` (a time.perf_counter() value), or past
    `pause` polls (a stage's own end, see `roadmap_iterations`).

    With `planner`, each poll reads its best cost; an improvement is recorded in `records` as (seconds since
    `t0`, cost, states), the states traced out of the planner data (`trace_best`, with `si`) when `trace`, else
    None. `record_s` is the time spent recording, inside the solve."""

    deadline: float
    limit: int | None = None
    planner: Any = None
    si: Any = None
    t0: float = 0.0
    trace: bool = True
    polls: int = 0
    pause: float = math.inf
    best: float = math.inf
    records: list = field(default_factory=list)
    record_s: float = 0.0

    def done(self) -> bool:
        """The budget is spent: the poll count or the deadline."""
        return (self.limit is not None and self.polls > self.limit) or time.perf_counter() > self.deadline

    def __call__(self) -> bool:
        self.polls += 1
        if self.planner is not None:
            cost = self.planner.bestCost().value()
            if cost < self.best:
                t = time.perf_counter()
                self.best = cost
                states = trace_best(self.planner, self.si) if self.trace else None
                self.records.append((t - self.t0, float(cost), states))
                self.record_s += time.perf_counter() - t
        return self.polls > self.pause or self.done()

    def condition(self):
        from ompl import base as ob

        return ob.PlannerTerminationCondition(self)

    def release(self) -> None:
        """Drop the OMPL objects (the planner, its space information) once the solve is over."""
        self.planner = self.si = None


def roadmap_iterations(ss, planner, poll: Poll) -> None:
    """PRM / PRM* under an iteration budget, never handing OMPL's solution thread a Python condition: solve()
    once under an always-true C++ condition (adds the start and goal milestones), grow and expand the roadmap
    here (2 x ROADMAP_STEP polls, then ROADMAP_STEP) until `poll` is done, and solve() once more to extract the
    path (A* on the roadmap; OMPL stores it as approximate with difference 0 when it reaches the goal)."""
    from ompl import base as ob

    ss.solve(ob.plannerAlwaysTerminatingCondition())
    while not poll.done():
        poll.pause = poll.polls + 2 * ROADMAP_STEP
        planner.growRoadmapPtc(poll.condition())
        if poll.done():
            break
        poll.pause = poll.polls + ROADMAP_STEP
        planner.expandRoadmapPtc(poll.condition())
    poll.pause = math.inf
    ss.solve(ob.plannerAlwaysTerminatingCondition())


def stop_on_improvements(ss, planner, poll: Poll) -> None:
    """BIT* until `poll` is done, stopping at each improvement (its `setStopOnSolnImprovement`) to record it from
    the problem's solution: BIT*'s getPlannerData pins every sample it lists in a static set for the life of the
    process (and with them the space information and our Python motion validator), so `trace_best` is no use."""
    from ompl import geometric as og

    pdef = ss.getProblemDefinition()
    planner.setStopOnSolnImprovement(True)
    while not poll.done():
        ss.solve(poll.condition())
        t = time.perf_counter()
        cost = float(pdef.getSolutionPath().length()) if pdef.hasExactSolution() else math.inf
        if not cost < poll.best:
            break  # ended by the poll, or by BIT* itself
        poll.best = cost
        poll.records.append((t - poll.t0, cost, path_states(og.PathGeometric(ss.getSolutionPath()))))
        poll.record_s += time.perf_counter() - t


def convergence(poll: Poll, final, t_end: float, exact, scene, stats: dict) -> list[tuple[float, float]]:
    """(seconds, length) of the improvements `poll` recorded whose exact path (`exact(states)`) the shared
    validator accepts and that are shorter than every earlier one kept, ending with the `final` path (when it is
    not the last of them, and valid: at the time its cost was first seen, else at `t_end`). Checked here, after
    the solve; `stats` gets the counts and times."""
    t = time.perf_counter()
    out: list[tuple[float, float]] = []
    rejected = 0
    for when, _cost, states in poll.records:
        if states is None:  # untraced (AORRTC): only dates the final solution
            continue
        path = exact(states)
        if (out and path.length >= out[-1][1]) or not validate(path, scene)[0]:
            rejected += 1
        else:
            out.append((when, path.length))
    if not out or final.length < out[-1][1] * (1 - 1e-12):
        when = next((r[0] for r in poll.records if r[1] <= final.length * (1 + 1e-9)), t_end)
        if validate(final, scene)[0]:
            out.append((when, final.length))
    stats.update({"convergence_recorded": sum(r[2] is not None for r in poll.records),
                  "convergence_rejected": rejected, "convergence_record_s": poll.record_s,
                  "convergence_check_s": time.perf_counter() - t})
    return out


def simplify(ss, deadline: float, polls: int | None, raw, exact, scene, stats: dict):
    """OMPL's simplifier (SimpleSetup's, which knows the goal) on a copy of the solution path, until `deadline` or
    `polls` polls of its condition (the problem's own solution is left untouched); the simplified exact path
    (`exact(states)`) if the shared validator accepts it and it is not longer than `raw`, else `raw`. `stats` gets
    both lengths and the verdict (`simplify_result`)."""
    from ompl import geometric as og

    t = time.perf_counter()
    path = og.PathGeometric(ss.getSolutionPath())
    poll = Poll(deadline, polls)
    ss.getPathSimplifier().simplify(path, poll.condition(), False)
    states = path_states(path)
    simp = exact(states)
    ok, problems = validate(simp, scene)
    if not ok:
        verdict = "kept the raw path: the simplified one is invalid (" + "; ".join(problems) + ")"
    elif simp.length > raw.length:
        verdict = "kept the raw path: the simplified one is longer"
    else:
        verdict = "simplified"
    stats.update({"simplified_length": simp.length, "simplified_states": len(states), "simplify_result": verdict,
                  "simplify_s": time.perf_counter() - t})
    return simp if verdict == "simplified" else raw


def release(validator, poll: Poll | None = None) -> None:
    """Break the cycles through C++ once a run is over: the Python motion validator's references (to the space
    information, which holds the validator, and to its MotionCheck), and a poll's planner."""
    if validator is not None:
        validator.__dict__.clear()
    if poll is not None:
        poll.release()
