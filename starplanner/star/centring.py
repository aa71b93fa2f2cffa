"""The centring move (section 3.3.2, last paragraph): "a controlled movement along a straight line ... to
center the mobile inside the available maneuvering space. In this way a larger value of d_min is obtained".
The pipeline makes it where no path is found from the start and goal as given, then plans again from the
moved points. Two rules:

- `paper` (the planner `star-paper`): the move as the paper describes it, along the current heading to the
  point of that line with the largest d_min (`max_d_min_move`), at the start, the goal or both.
- `steps` (the planners `star`, `star-reverse`): the project's own rule, fixed steps of R/2 up to 4 R
  forward and in reverse (`fixed_step_moves`), every combination tried and the shortest PC kept. It does
  not look for the most room, only for the nearest point from which the pipeline succeeds.
"""

from __future__ import annotations

import math

import numpy as np

from starplanner.collision import CollisionChecker
from starplanner.path import Path, Primitive, line
from starplanner.scene import Pose, Scene
from starplanner.star.offset import OffsetEnvironment
from starplanner.star.orientation import d_min_at, d_min_many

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


def _along(pose: Pose, s: np.ndarray) -> np.ndarray:
    """Points s along the line through the pose at its heading (s < 0: behind it)."""
    return np.stack([pose.x + s * math.cos(pose.theta), pose.y + s * math.sin(pose.theta)], axis=1)


def max_d_min_move(scene: Scene, checker: CollisionChecker, env: OffsetEnvironment, pose: Pose, at_goal: bool
                   ) -> Move | None:
    """`star-paper`'s rule, the centring move as the paper describes it: a straight move along the current
    heading, forward or (where the vehicle can reverse) in reverse, to the point of that line that maximises
    d_min, within the free region and with the move itself collision-free. At the goal the move arrives at
    the goal along its heading, so the point is on the same line and the maneuver is made there.

    The line is sampled every R/16 (at most 4000 samples a side) out to where the footprint first collides
    (the move may start inside an offset polygon, d_min = 0 there; it must end in the free region); the
    best sample is refined on three nested grids around it, to R/65536. d_min changes at most 1 m per m along
    the line, so the d_min found is within R/32 of the line's best whatever the shape of the room, and
    exact to the last grid where the best sample lies on the highest peak (a room's middle).
    Returns None where no point of the line has a larger d_min than the pose itself."""
    R = scene.vehicle.turning_radius
    P = np.array([[pose.x, pose.y]])
    here = float(d_min_many(P, env)[0])
    xmin, ymin, xmax, ymax = scene.bounds
    reach = math.hypot(xmax - xmin, ymax - ymin)
    n = min(4000, max(1, math.ceil(reach / (R / 16))))
    h = reach / n
    best: list[tuple[float, float]] = []  # (d_min, s)
    for side in (1, -1):
        # a point ahead of the start is reached driving forward; ahead of the goal, the move to the goal
        # from there is driven in reverse
        if (side < 0) != at_goal and not scene.vehicle.can_reverse:
            continue
        s = side * h * np.arange(1, n + 1)
        xy = _along(pose, s)
        d = d_min_many(xy, env)
        ok = checker.poses_valid(np.column_stack([xy, np.full(len(s), pose.theta)]))
        stop = int(np.argmin(ok)) if not ok.all() else len(ok)  # as far as the body can drive
        if stop == 0 or not (d[:stop] > 0).any():
            continue
        s, d = s[:stop], d[:stop]
        k = int(np.argmax(d))
        best.append((float(d[k]), float(s[k])))
        at, w = abs(float(s[k])), h
        for _ in range(3):  # grids of 2w / 32 around the best so far: R/256, R/4096, R/65536
            fine = np.linspace(max(at - w, 0.0), min(at + w, abs(float(s[-1]))), 33)
            fd = d_min_many(_along(pose, fine * side), env)
            j = int(np.argmax(fd))
            at, w = float(fine[j]), 2 * w / 32
        best.append((float(fd[j]), side * at))
    for dm, s in sorted(best, key=lambda b: (-b[0], abs(b[1]))):
        if dm <= here or abs(s) <= 0:
            break
        direction, dist = (1 if s > 0 else -1), abs(s)
        if at_goal:  # from the point s along the goal's heading line back to the goal
            x, y = pose.x + s * math.cos(pose.theta), pose.y + s * math.sin(pose.theta)
            new = Pose(x, y, pose.theta)
            mv = line(new, dist, -direction)
        else:
            mv = line(pose, dist, direction)
            new = mv.end
        if checker.pose_valid(new) and checker.path_free(Path([mv])):
            return mv, new
    return None


def paper_moves(scene: Scene, checker: CollisionChecker, env: OffsetEnvironment) -> list[tuple[Move, Move]]:
    """The paper's centring moves: at the start, at the goal, and at both (`max_d_min_move`), shortest
    total move first."""
    s = max_d_min_move(scene, checker, env, scene.start, at_goal=False)
    g = max_d_min_move(scene, checker, env, scene.goal, at_goal=True)
    stay_s: Move = (None, scene.start)
    stay_g: Move = (None, scene.goal)
    combos = [(a, b) for a in ([stay_s] + ([s] if s else [])) for b in ([stay_g] + ([g] if g else []))
              if a[0] is not None or b[0] is not None]
    combos.sort(key=lambda c: (c[0][0].length if c[0][0] else 0) + (c[1][0].length if c[1][0] else 0))
    return combos
