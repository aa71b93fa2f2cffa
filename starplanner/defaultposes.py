"""Start and goal poses for a map that gives none (`import-svg` without `--start` / `--goal`).

`default_poses` puts them where the star planners can start, near the lower-left and upper-right corners in one
connected piece of free space, and says when the free space nearest the far corner lies in another piece (the
far side of the drawing cannot be reached from the start); `first_free` keeps Bench-MR's maps as they always
were (the free poses nearest two corners).
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from starplanner.scene import Pose, SceneError, World

_GRID = 120  # candidate points per side of the bounds for default poses


def default_poses(world: World, start: Pose | None = None, goal: Pose | None = None
                  ) -> tuple[Pose, Pose, str | None]:
    """Start and goal where missing: where the star planners can start, i.e. in the free region of the paper's
    stage 1 (more than the offset z of eq. 5, `starplanner.star.offset`, from every obstacle, and more than d, the
    vehicle's circumradius, from the walls), at least d/2 inside it where there is room: the start nearest the
    lower-left corner, the goal nearest the upper-right one in the same connected piece of free space as the
    start. Both heading 0 (along +x).

    Parameters
    ----------
    world : World
        The map (bounds, obstacles, vehicle).
    start, goal : Pose, optional
        Given poses, kept as they are.

    Returns
    -------
    tuple of (Pose, Pose, str or None)
        (start, goal, note): the note, one sentence, when the goal was chosen and the free region nearest the
        upper-right corner is not in the start's piece (it cannot be reached), else None.

    Raises
    ------
    SceneError
        One line saying why no such pose exists (the free region is empty).
    """
    from starplanner.star.offset import offset_environment
    from starplanner.star.orientation import d_min_many

    if start is not None and goal is not None:
        return start, goal, None
    env = offset_environment(world)  # every mitre vertex kept (star-paper's): the largest offsets
    if env.free.is_empty:
        zs = [p.z for p in env.polygons]
        z = f"z = {min(zs):.3g}" + (f" to {max(zs):.3g}" if max(zs) > min(zs) + 1e-9 else "") + " m" if zs else "z"
        raise SceneError(f"no default {'start' if start is None else 'goal'}: no point of this map is more than {z} "
                         f"from every obstacle (eq. 5) and more than d = {env.d:.3g} m from the walls, where the "
                         "star planners can start (a larger map, a smaller vehicle, or give --start and --goal)")
    xmin, ymin, xmax, ymax = world.bounds
    gx, gy = np.meshgrid(np.linspace(xmin, xmax, _GRID), np.linspace(ymin, ymax, _GRID))
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    room = d_min_many(pts, env)
    parts = list(getattr(env.free, "geoms", [env.free]))
    digits = max(0, 3 - math.ceil(math.log10(world.extent)))  # three significant digits of the map's size

    def nearest(corner, piece=None) -> Pose:
        ok = room > 0
        if piece is not None:
            ok &= shapely.covers(piece, shapely.points(pts))
        if not ok.any():  # a sliver the grid misses: a point inside it
            p = (piece if piece is not None else max(parts, key=lambda g: g.area)).representative_point()
            return Pose(float(p.x), float(p.y), 0.0)
        roomy = ok & (room >= 0.5 * env.d)
        pick = roomy if roomy.any() else ok
        dist = np.hypot(pts[:, 0] - corner[0], pts[:, 1] - corner[1])
        i = int(np.argmin(np.where(pick, dist, np.inf)))
        x, y = (float(v) for v in pts[i])
        rx, ry = round(x, digits), round(y, digits)  # a readable number where it keeps the room asked for
        if d_min_many([(rx, ry)], env)[0] >= 0.5 * min(room[i], 0.5 * env.d) and (piece is None or piece.covers(
                shapely.Point(rx, ry))):
            x, y = rx, ry
        return Pose(x, y, 0.0)

    note = None
    if start is None:
        start = nearest((xmin, ymin))
    if goal is None:
        here = shapely.Point(start.x, start.y)
        piece = next((g for g in parts if g.covers(here)), None)
        goal = nearest((xmax, ymax), piece)
        note = _far_side(nearest((xmax, ymax)), goal, piece, (xmax, ymax), world.extent / (_GRID - 1))
    return start, goal, note


def _far_side(anywhere: Pose, goal: Pose, piece, corner, cell: float) -> str | None:
    """The note when the free point nearest `corner` (`anywhere`) lies outside the start's `piece` and nearer
    the corner than the goal chosen in it (by more than a grid cell)."""
    if piece is None or piece.covers(shapely.Point(anywhere.x, anywhere.y)):
        return None
    if math.dist((goal.x, goal.y), corner) - math.dist((anywhere.x, anywhere.y), corner) <= cell:
        return None
    return (f"The far side of the drawing cannot be reached from the start: the free space nearest the upper-right "
            f"corner, at ({anywhere.x:g}, {anywhere.y:g}), is another piece of free space; the goal is the nearest "
            f"point the start can reach, ({goal.x:g}, {goal.y:g}).")


def first_free(world: World, corner: str) -> Pose:
    """A free pose nearest the given corner ("low" or "high") of the bounds (Bench-MR maps without start or
    goal, as before)."""
    xmin, ymin, xmax, ymax = world.bounds
    xs = np.linspace(xmin, xmax, 60)
    ys = np.linspace(ymin, ymax, 60)
    gx, gy = np.meshgrid(xs, ys)
    cx, cy = (xmin, ymin) if corner == "low" else (xmax, ymax)
    order = np.argsort(np.hypot(gx - cx, gy - cy), axis=None)
    cand = np.column_stack([gx.ravel()[order], gy.ravel()[order], np.zeros(order.size)])
    for th in (0.0, math.pi / 2):
        cand[:, 2] = th
        ok = np.flatnonzero(world.checker.poses_valid(cand))
        if len(ok):
            x, y, t = cand[ok[0]]
            return Pose(float(x), float(y), float(t))
    raise SceneError("no free pose found for the vehicle in this map")
