"""The planner protocol: `Planner`, its result `PlanResult`, `Status`, and the stopping rule `Termination`.

Like OMPL's split of a planner from its problem: parameters are declared once by the class (`parameters`,
`starplanner.params`) and given to the constructor; `plan(scene)` returns a `PlanResult`. Subclasses implement
`_solve(scene, stop, seed)`, where `stop` is the `Termination` to honour (OMPL's PlannerTerminationCondition);
the base class's `plan` times the call and re-checks every path reported as solved with the shared validator, so
no planner can return a colliding or kinked path as a success. This module imports no planner (the registry is
`starplanner.registry`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import Any, ClassVar

from starplanner.frame import local_frame
from starplanner.metrics import validate
from starplanner.params import Param, resolve
from starplanner.path import Path
from starplanner.scene import Scene

#: The longest time limit `plan` accepts (s; about 11.6 days): beyond it a limit is a typo, and deadlines of
#: time.perf_counter() plus 9e18 s overflow in OMPL.
MAX_TIME_LIMIT = 1e6


class Status(StrEnum):
    """How a run ended. A `str` enum: `Status.SOLVED == "solved"`, and it is written to tables as its value.
    `NOT_APPLICABLE` ("n/a"): the planner cannot attempt the query by construction (`Planner.cannot_attempt`: a
    Reeds-Shepp space for a car that cannot reverse); a study counts such a run in no share."""

    SOLVED = "solved"
    FAILED = "failed"
    TIMEOUT = "timeout"
    NOT_APPLICABLE = "n/a"


SOLVED, FAILED, TIMEOUT, NOT_APPLICABLE = Status.SOLVED, Status.FAILED, Status.TIMEOUT, Status.NOT_APPLICABLE


class Termination:
    """When a planner must stop: a deadline on `time.perf_counter`, or never (OMPL's PlannerTerminationCondition).

    Call it (or `expired()`) to ask whether to stop; `remaining()` is what is left of the budget. A stage with a
    budget of its own takes `within(seconds)`, which stops at whichever comes first.

    Examples
    --------
    >>> stop = Termination(5.0)
    >>> stop(), 4.0 < stop.remaining() <= 5.0
    (False, True)
    >>> Termination(None).remaining()
    inf
    """

    __slots__ = ("deadline", "time_limit")

    def __init__(self, time_limit: float | None = None, *, deadline: float | None = None):
        self.time_limit = time_limit
        if deadline is None and time_limit is not None:
            deadline = time.perf_counter() + time_limit
        self.deadline = deadline

    @classmethod
    def until(cls, deadline: float | None) -> Termination:
        """Stop at `deadline` (a time.perf_counter() value), or never for None."""
        return cls(None, deadline=deadline)

    def __call__(self) -> bool:
        return self.deadline is not None and time.perf_counter() > self.deadline

    expired = __call__

    def remaining(self) -> float:
        """Seconds until the deadline (0 once past it; inf without one)."""
        return math.inf if self.deadline is None else max(self.deadline - time.perf_counter(), 0.0)

    def within(self, seconds: float) -> Termination:
        """A condition that stops `seconds` from now, or at this one's deadline if that comes first."""
        mine = self.deadline if self.deadline is not None else math.inf
        return Termination.until(min(mine, time.perf_counter() + seconds))

    def __repr__(self) -> str:
        return "Termination(never)" if self.deadline is None else f"Termination({self.remaining():.3g} s left)"


NEVER = Termination(None)


@dataclass(frozen=True)
class PlanResult:
    """What `Planner.plan` returns. `path` is a validated path when `status` is solved and None otherwise (a path
    the validator refused is kept as `rejected_path` for diagnosis, with `validator_rejected` set).

    The fields the framework itself reads: `source` (what produced the path, in the planner's words: the PA
    search for the star planners, the phase for star-plus), `convergence` ((seconds, best cost) of an anytime
    planner's improving solutions) and `budget_ended_by` ("time" or "iterations" where a planner has both).
    `artefacts` and `stats` are the planner's own, for figures and diagnosis."""

    status: Status
    path: Path | None = None
    reason: str | None = None
    planning_time: float = 0.0
    planner: str = ""
    artefacts: dict[str, Any] = field(default_factory=dict, compare=False)
    stats: dict[str, Any] = field(default_factory=dict, compare=False)
    validator_rejected: bool = False
    rejected_path: Path | None = field(default=None, compare=False)
    source: str | None = None
    convergence: tuple[tuple[float, float], ...] = ()
    budget_ended_by: str | None = None

    @property
    def solved(self) -> bool:
        return self.status == SOLVED


def solved(path: Path, **kw: Any) -> PlanResult:
    return PlanResult(SOLVED, path=path, **kw)


def failed(reason: str, **kw: Any) -> PlanResult:
    return PlanResult(FAILED, reason=reason, **kw)


def timed_out(reason: str, **kw: Any) -> PlanResult:
    return PlanResult(TIMEOUT, reason=reason, **kw)


def check_time_limit(time_limit: float | None) -> None:
    """ValueError unless `time_limit` is None or a finite number in (0, MAX_TIME_LIMIT]."""
    if time_limit is None:
        return
    if isinstance(time_limit, bool) or not isinstance(time_limit, (int, float)) or \
            not (0 < time_limit <= MAX_TIME_LIMIT):
        raise ValueError(f"time_limit must be a number of seconds in (0, {MAX_TIME_LIMIT:g}], got {time_limit!r}")


class Planner:
    """Base class of every planner. Register it with `@register("name")` (`starplanner.registry`, which gives it
    its `name`), set `description`, declare `parameters` and implement `_solve`.

    `parameters`: the declared parameters (`starplanner.params.Param`); the constructor takes them as keywords,
    checks each against its declaration and stores it as an attribute of the same name. `deterministic`: the same
    scene gives the same result whatever the seed (studies then run it once per scene, and the tests hold it to
    that bit for bit). `default_time_limit`: the limit `_solve` is given when the caller of `plan` gives none
    (None: no limit)."""

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    deterministic: ClassVar[bool] = False
    default_time_limit: ClassVar[float | None] = None
    parameters: ClassVar[tuple[Param, ...]] = ()

    def __init__(self, **values: Any):
        for key, value in resolve(type(self).parameters, values, type(self).name or type(self).__name__).items():
            setattr(self, key, value)

    def params(self) -> dict[str, Any]:
        """The planner's parameter values, by name."""
        return {p.name: getattr(self, p.name) for p in type(self).parameters}

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.params().items())
        return f"{type(self).__name__}({args})"

    def cannot_attempt(self, scene: Scene) -> str | None:
        """Why this planner cannot attempt `scene` by construction (its paths always reverse and the vehicle cannot),
        or None. `plan` then answers `n/a` with the reason, without planning; the default attempts every scene."""
        return None

    def _solve(self, scene: Scene, stop: Termination, seed: int | None) -> PlanResult:
        """Plan in `scene` until `stop` says so (`stop.time_limit` is the effective limit: the caller's or the
        class's default)."""
        raise NotImplementedError

    def plan(self, scene: Scene, *, time_limit: float | None = None, seed: int | None = None) -> PlanResult:
        """Plan in `scene` within `time_limit` seconds (default: the class's `default_time_limit`).

        The result is timed here, and a `solved` path has passed `starplanner.metrics.validate`; a path the
        validator rejects makes the result failed, with the path kept as `rejected_path`."""
        if time_limit is None:
            time_limit = self.default_time_limit
        check_time_limit(time_limit)
        if (why := self.cannot_attempt(scene)) is not None:
            return PlanResult(NOT_APPLICABLE, reason=why, planner=self.name)
        frame = local_frame(scene)  # planned and validated with the scene centred on the origin
        t0 = time.perf_counter()
        scene = frame.scene(scene)
        result = self._solve(scene, Termination(time_limit), seed)
        elapsed = time.perf_counter() - t0
        try:
            result = replace(result, status=Status(result.status))  # a planner may still return the literal
        except ValueError:
            raise ValueError(f"{self.name}: unknown status {result.status!r}") from None
        rejected = result.rejected_path  # in the local frame until the end
        if result.status == SOLVED:
            if result.path is None:
                result = replace(result, status=FAILED, reason="planner reported success without a path")
            else:
                ok, problems = validate(result.path, scene)
                if not ok:  # the path is kept for diagnosis, never as the result's path
                    rejected = result.path
                    result = replace(result, status=FAILED, path=None, validator_rejected=True,
                                     reason="rejected by the shared validator: " + "; ".join(problems))
        else:
            if result.path is not None:  # the path of a run that did not solve is unvalidated: never handed out
                rejected = rejected or result.path
                result = replace(result, path=None)
            if not result.reason:
                result = replace(result, reason="no reason given")
        result = replace(result, rejected_path=frame.path_to_caller(rejected))
        return replace(result, path=frame.path_to_caller(result.path), planning_time=elapsed, planner=self.name)
