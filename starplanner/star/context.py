"""What one run of the pipeline shares (`Setup`, per scene) and what one attempt varies (`Query`: the points
the maneuvers are made at, after any centring move)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from starplanner.collision import CollisionChecker
from starplanner.path import Primitive
from starplanner.planner import NEVER, Termination
from starplanner.scene import Scene

if TYPE_CHECKING:
    from starplanner.star.assemble import Assembler
    from starplanner.star.candidates import CornerSource
    from starplanner.star.clearance import DiskClearance
    from starplanner.star.offset import OffsetEnvironment


@dataclass(frozen=True)
class Setup:
    """Per scene: the offset environment, its corners, the clearance and collision checks, the assembler,
    the PA search (`dijkstra` or `taha`) with its number of candidates, and when to stop."""

    scene: Scene
    env: OffsetEnvironment
    corners: CornerSource
    clearance: DiskClearance
    checker: CollisionChecker
    assembler: Assembler
    search: str
    k_paths: int
    stop: Termination = NEVER


@dataclass(frozen=True)
class Query:
    """One attempt: the scene with the maneuver points (moved by a centring move `pre` at the start, `post`
    at the goal, or not), and the assembler for it."""

    scene: Scene
    assembler: Assembler
    pre: Primitive | None = None
    post: Primitive | None = None
