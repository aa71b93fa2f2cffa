"""The planner protocol, its result type, and the registry.

Like a scikit-learn estimator: parameters go to the constructor, `plan(scene)` returns a `PlanResult`.
Subclasses implement `_solve`; the base class's `plan` times the call and re-checks every path reported as
solved with the shared validator, so no planner can return a colliding or kinked path as a success.
"""

from __future__ import annotations

import importlib.metadata
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

from starplanner.metrics import validate
from starplanner.path import Path
from starplanner.scene import Scene

SOLVED, FAILED, TIMEOUT = "solved", "failed", "timeout"


@dataclass(frozen=True)
class PlanResult:
    status: str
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
    """Base class of every planner. Set `name` and `description`; implement `_solve`.

    `deterministic`: the same scene gives the same result whatever the seed (studies then run it once per
    scene, and the tests hold it to that bit for bit)."""

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    deterministic: ClassVar[bool] = False

    def params(self) -> dict[str, Any]:
        return dict(vars(self))

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.params().items())
        return f"{type(self).__name__}({args})"

    def _solve(self, scene: Scene, time_limit: float | None, seed: int | None) -> PlanResult:
        raise NotImplementedError

    def plan(self, scene: Scene, *, time_limit: float | None = None, seed: int | None = None) -> PlanResult:
        """Plan in `scene`. The returned result is timed here and a `solved` path has passed `validate`."""
        if time_limit is not None and not time_limit > 0:
            raise ValueError("time_limit must be > 0")
        t0 = time.perf_counter()
        result = self._solve(scene, time_limit, seed)
        elapsed = time.perf_counter() - t0
        if result.status not in (SOLVED, FAILED, TIMEOUT):
            raise ValueError(f"{self.name}: unknown status {result.status!r}")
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
        return replace(result, planning_time=elapsed, planner=self.name)


# -- registry ---------------------------------------------------------------------------------------------

_REGISTRY: dict[str, tuple[Callable[..., Planner], str]] = {}
_PLUGINS_LOADED = False


def register(name: str, factory: Callable[..., Planner] | None = None, description: str | None = None):
    """Register a planner class (or factory) under `name`; usable as a class decorator."""

    def deco(f):
        desc = description if description is not None else getattr(f, "description", "")
        _REGISTRY[name] = (f, desc)
        return f

    return deco(factory) if factory is not None else deco


def _load_plugins() -> None:
    """Import the core planners and every `starplanner.planners` entry point (e.g. `baselines`) once."""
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


def get_planner(name: str, **params: Any) -> Planner:
    """Build the planner registered as `name` with constructor parameters `params`."""
    _load_plugins()
    if name not in _REGISTRY:
        raise KeyError(f"unknown planner {name!r}; known: {', '.join(sorted(_REGISTRY))}")
    return _REGISTRY[name][0](**params)
