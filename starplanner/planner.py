"""The planner protocol, its result type, and the registry.

Like a scikit-learn estimator: parameters go to the constructor, `plan(scene)` returns a `PlanResult`.
Subclasses implement `_solve`; the base class's `plan` times the call and re-checks every path reported as
solved with the shared validator, so no planner can return a colliding or kinked path as a success.
"""

from __future__ import annotations

import functools
import importlib.metadata
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import Any, ClassVar

from starplanner.frame import local_frame
from starplanner.metrics import validate
from starplanner.path import Path
from starplanner.scene import Scene


class Status(StrEnum):
    """How a run ended. A `str` enum: `Status.SOLVED == "solved"`, and it is written to tables as its value."""

    SOLVED = "solved"
    FAILED = "failed"
    TIMEOUT = "timeout"


SOLVED, FAILED, TIMEOUT = Status.SOLVED, Status.FAILED, Status.TIMEOUT


@dataclass(frozen=True)
class PlanResult:
    status: Status
    path: Path | None = None
    reason: str | None = None
    planning_time: float = 0.0
    planner: str = ""
    artefacts: dict[str, Any] = field(default_factory=dict, compare=False)
    stats: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def solved(self) -> bool:
        return self.status == SOLVED


def solved(path: Path, **kw: Any) -> PlanResult:
    return PlanResult(SOLVED, path=path, **kw)


def failed(reason: str, **kw: Any) -> PlanResult:
    return PlanResult(FAILED, reason=reason, **kw)


class Planner:
    """Base class of every planner. Register it with `@register("name")` (which gives it its `name`) and set
    `description`; implement `_solve`.

    `deterministic`: the same scene gives the same result whatever the seed (studies then run it once per
    scene, and the tests hold it to that bit for bit). `default_time_limit`: the limit `_solve` is given when
    the caller of `plan` gives none (None: no limit)."""

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    deterministic: ClassVar[bool] = False
    default_time_limit: ClassVar[float | None] = None

    def params(self) -> dict[str, Any]:
        return dict(vars(self))

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.params().items())
        return f"{type(self).__name__}({args})"

    def _solve(self, scene: Scene, time_limit: float | None, seed: int | None) -> PlanResult:
        """Plan in `scene` within `time_limit` seconds (the effective limit: the caller's or the default)."""
        raise NotImplementedError

    def plan(self, scene: Scene, *, time_limit: float | None = None, seed: int | None = None) -> PlanResult:
        """Plan in `scene` within `time_limit` (default: the class's `default_time_limit`). The returned result
        is timed here and a `solved` path has passed `validate`."""
        if time_limit is None:
            time_limit = self.default_time_limit
        if time_limit is not None and not time_limit > 0:
            raise ValueError("time_limit must be > 0")
        frame = local_frame(scene)  # planned and validated with the scene centred on the origin
        t0 = time.perf_counter()
        scene = frame.scene(scene)
        result = self._solve(scene, time_limit, seed)
        elapsed = time.perf_counter() - t0
        try:
            result = replace(result, status=Status(result.status))  # a planner may still return the literal
        except ValueError:
            raise ValueError(f"{self.name}: unknown status {result.status!r}") from None
        if result.status == SOLVED:
            if result.path is None:
                result = replace(result, status=FAILED, reason="planner reported success without a path")
            else:
                ok, problems = validate(result.path, scene)
                if not ok:
                    # the path is kept for diagnosis, never as the result's path
                    result = replace(result, status=FAILED, path=None,
                                     reason="rejected by the shared validator: " + "; ".join(problems),
                                     artefacts={**result.artefacts, "rejected_path": result.path},
                                     stats={**result.stats, "validator_rejected": True})
        elif not result.reason:
            result = replace(result, reason="no reason given")
        return replace(result, path=frame.path_to_caller(result.path), planning_time=elapsed, planner=self.name)


# -- registry ---------------------------------------------------------------------------------------------

_REGISTRY: dict[str, tuple[Callable[..., Planner], str]] = {}
_PLUGINS_LOADED = False


def _origin(f: Any) -> tuple:
    """What a registered factory is, independent of the import that made it (a module imported again, or
    under a second name, makes new objects for the same planner)."""
    if isinstance(f, functools.partial):
        return (_origin(f.func), f.args, tuple(sorted(f.keywords.items())))
    return (getattr(f, "__module__", None), getattr(f, "__qualname__", repr(f)))


def register(name: str | None = None, factory: Callable[..., Planner] | None = None,
             description: str | None = None):
    """Register a planner class (or factory) under `name`; usable as a class decorator, `@register("name")`,
    which gives the class its `name` (or `@register()`, which takes the class's own `name`). A name is
    registered once: registering another planner under it raises ValueError."""

    def deco(f):
        key = name
        if isinstance(f, type):
            own = f.__dict__.get("name")
            if key is None:
                key = own
            elif own and own != key:
                raise ValueError(f"{f.__qualname__} is named {own!r} and registered as {key!r}: give one name")
            f.name = key
        if not key:
            raise ValueError(f"{f!r}: no name to register it under")
        if key in _REGISTRY and _origin(_REGISTRY[key][0]) != _origin(f):
            raise ValueError(f"planner name {key!r} is registered twice ({_REGISTRY[key][0]!r} and {f!r})")
        desc = description if description is not None else getattr(f, "description", "")
        _REGISTRY[key] = (f, desc)
        return f

    return deco(factory) if factory is not None else deco


def _load_plugins() -> None:
    """Import the core planners and every `starplanner.planners` entry point (e.g. `starplanner.baselines`) once."""
    global _PLUGINS_LOADED
    if _PLUGINS_LOADED:
        return
    _PLUGINS_LOADED = True
    import starplanner.reeds_shepp_planner  # noqa: F401
    import starplanner.star.planner  # noqa: F401
    import starplanner.star.plus  # noqa: F401

    for ep in importlib.metadata.entry_points(group="starplanner.planners"):
        try:
            ep.load()
        except ImportError as exc:  # an optional dependency missing must not hide the other planners
            import warnings

            warnings.warn(f"planner plugin {ep.name!r} not loaded: {exc}", stacklevel=2)


def planners() -> list[str]:
    """Names of all registered planners, sorted."""
    _load_plugins()
    return sorted(_REGISTRY)


def describe_planners() -> dict[str, str]:
    _load_plugins()
    return {n: _REGISTRY[n][1] for n in sorted(_REGISTRY)}


def is_deterministic(name: str) -> bool:
    """Whether the planner registered as `name` ignores its seed (False for unknown names and factories)."""
    _load_plugins()
    return bool(getattr(_REGISTRY.get(name, (None,))[0], "deterministic", False))


def planner_factory(name: str) -> Callable[..., Planner]:
    """The class (or factory) registered as `name`; KeyError naming the known planners if there is none."""
    _load_plugins()
    if name not in _REGISTRY:
        raise KeyError(f"unknown planner {name!r}; known: {', '.join(sorted(_REGISTRY))}")
    return _REGISTRY[name][0]


def get_planner(name: str, **params: Any) -> Planner:
    """Build the planner registered as `name` with constructor parameters `params`."""
    return planner_factory(name)(**params)
