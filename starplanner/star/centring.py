"""The centring move (section 3.3.2, last paragraph): "a controlled movement along a straight line ... to
center the mobile inside the available maneuvering space. In this way a larger value of d_min is obtained".
The pipeline makes it where no path is found from the start and goal as given, then plans again from the
moved points.
"""

from __future__ import annotations

import math

from starplanner.collision import CollisionChecker
from starplanner.path import Path, Primitive, line
from starplanner.scene import Pose, Scene
from starplanner.star.offset import OffsetEnvironment
from starplanner.star.orientation import d_min_at

Move = tuple[Primitive | None, Pose]  # the straight move (None: stay) and the pose the maneuver is made at


def fixed_step_moves(scene: Scene, checker: CollisionChecker, env: OffsetEnvironment
                     ) -> list[tuple[Move, Move]]:
    """`star`'s rule: candidate straight moves at the start and/or goal along the current heading, forward
    or in reverse, of 0.5 R, R, ..., 4 R, each collision-free and ending inside the free region; pairs
    (start move, goal move) nearest first, at most 40."""
    R = scene.vehicle.turning_radius
    dists = [0.5 * R * i for i in range(1, 9)]

    def moves(pose: Pose, at_goal: bool) -> list[Move]:
        out: list[Move] = [(None, pose)]
        for dist in dists:
            for s in (1, -1):
                if s < 0 and not scene.vehicle.can_reverse:
                    continue
                if at_goal:
                    # arrive at the goal by the straight move: it starts `dist` before the goal
                    x = pose.x - s * dist * math.cos(pose.theta)
                    y = pose.y - s * dist * math.sin(pose.theta)
                    mv = line(Pose(x, y, pose.theta), dist, s)
                    new = Pose(x, y, pose.theta)
                else:
                    mv = line(pose, dist, s)
                    new = mv.end
                if not checker.pose_valid(new) or not checker.path_free(Path([mv])):
                    continue
                if d_min_at((new.x, new.y), env) <= 0:
                    continue
                out.append((mv, new))
        return out

    starts = moves(scene.start, False)
    goals = moves(scene.goal, True)
    combos = [(a, b) for a in starts for b in goals if a[0] is not None or b[0] is not None]
    combos.sort(key=lambda c: (c[0][0].length if c[0][0] else 0) + (c[1][0].length if c[1][0] else 0))
    return combos[:40]
