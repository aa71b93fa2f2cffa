"""Planners that misbehave on purpose, to test that studies isolate runs (import as a study plugin)."""

from __future__ import annotations

import ctypes
import time

from starplanner.path import Path, line
from starplanner.planner import Planner, PlanResult, solved
from starplanner.registry import register


@register("fault-segfault", description="test only: crashes the interpreter")
class Segfault(Planner):
    def _solve(self, scene, time_limit, seed) -> PlanResult:
        ctypes.string_at(0)  # reads address 0: SIGSEGV
        raise AssertionError("unreachable")


@register("fault-hang", description="test only: ignores its time limit")
class Hang(Planner):
    def _solve(self, scene, time_limit, seed) -> PlanResult:
        while True:
            time.sleep(0.05)


@register("fault-raise", description="test only: raises")
class Raise(Planner):
    def _solve(self, scene, time_limit, seed) -> PlanResult:
        raise RuntimeError("planner bug")


@register("fault-invalid", description="test only: claims success with a colliding path")
class Invalid(Planner):
    def _solve(self, scene, time_limit, seed) -> PlanResult:
        return solved(Path([line(scene.start, 1000.0)]))
