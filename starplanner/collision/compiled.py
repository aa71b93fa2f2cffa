"""`CompiledChecks`: the collision checker's public checks answered by the compiled narrow phase.

Each method is one compiled call (`_narrow_kernel` for poses, `_path_kernel` for paths) on the checker's prepared
world (`prepared.PreparedWorld`, built on first use), with the reference's answers: the same verdicts outside a
band of the contact tolerance, conservative (colliding) inside it, the same obstacle indices, and the same first
collision along a path within the sweep tolerance (the same hulls: in practice the same number). Where the world
has no prepared form (`STARPLANNER_NO_JIT=1`, `exact="shapely"`, or a world the grid refuses, `core_problem`
says why) every method is the shapely reference's (`ReferenceChecker`).

Batch APIs for planners that check many things at once (one dispatch each): `poses_valid` (N poses),
`paths_free` / `first_collisions` (many paths), `rows_free` (paths as rows), `primitives_free`, `first_free` and
`primitive_first_hits` (an (n, 6) array of single primitives, `rows.py`'s form).
"""

from __future__ import annotations

from itertools import accumulate

import numpy as np

from starplanner import _jit
from starplanner.collision.footprint import body_box
from starplanner.collision.prepared import PreparedWorld
from starplanner.collision.rows import as_rows as _rows
from starplanner.collision.rows import primitives_array, row_path
from starplanner.collision.sweep import MAX_SWEEP_HULLS, Collision
from starplanner.geometry import Pose
from starplanner.path import Path

_nk = _jit.load("starplanner.collision._narrow_kernel")
_pk = _jit.load("starplanner.collision._path_kernel")
_dk = _jit.load("starplanner.collision._distance_kernel")
FREE, BOUNDS = -1, -2


def _hit_s(hit: Collision | None) -> float:
    return np.inf if hit is None else hit.s


def what_of(code: int) -> str:
    """A hit code's words, as the reference writes them.

    Parameters
    ----------
    code : int
        BOUNDS (-2) or an obstacle's index.

    Returns
    -------
    str

    Examples
    --------
    >>> what_of(-2), what_of(3)
    ('the bounds', 'obstacle 3')
    """
    return "the bounds" if code == BOUNDS else f"obstacle {int(code)}"


class CompiledChecks:
    """The compiled checks of `CollisionChecker` (a mixin before `ReferenceChecker`; see the module's docstring)."""

    @property
    def core(self) -> PreparedWorld | None:
        """The prepared world, built on first use; None where the reference answers (see `core_problem`)."""
        if self._core is None and self._core_wanted:
            self._core_wanted = False
            try:
                w = PreparedWorld.build(self.world.bounds, self.obstacles, self.vehicle, self.contact_tolerance,
                                        self.sweep_tolerance)
            except (ValueError, TypeError, MemoryError) as exc:  # the reference answers instead: never a crash
                w = PreparedWorld(None, None, 0.0, 0, 0, f"the compiled core cannot prepare this world ({exc})")
            self.core_problem = w.problem
            self._core = w if w.problem is None else None
        return self._core

    def prepare(self) -> CompiledChecks:
        """Build the prepared world now (outside a timed region); returns the checker."""
        _ = self.core
        return self

    # -- poses ----------------------------------------------------------------------------------------

    def pose_codes(self, poses: np.ndarray, grow=0.0, any_hit: bool = False) -> np.ndarray:
        """What each pose's footprint meets, in one compiled call.

        Parameters
        ----------
        poses : numpy.ndarray
            (N, >=3) x, y, theta.
        grow : float or numpy.ndarray
            Pushes each side of the footprint out (one value or one per pose).
        any_hit : bool
            Report some obstacle met, found sooner, instead of the lowest index.

        Returns
        -------
        numpy.ndarray
            (N,) int64: -1 valid, -2 leaves the bounds, else the (lowest) index of an obstacle it overlaps.

        Examples
        --------
        >>> import shapely
        >>> from starplanner.world import World
        >>> from starplanner.scene import Vehicle
        >>> c = World((0, 0, 10, 10), (shapely.box(4, 0, 5, 10),), Vehicle(1.0, 0.6, 1.0)).checker
        >>> c.pose_codes(np.array([[2.0, 5.0, 0.0], [4.5, 5.0, 0.0], [0.2, 5.0, 0.0]])).tolist()
        [-1, 0, -2]
        """
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        grow = np.ascontiguousarray(np.broadcast_to(np.asarray(grow, dtype=float), (len(poses),)))
        w = self.core
        if w is None:
            return super().pose_codes(poses, grow, any_hit)
        return _nk.pose_codes(np.ascontiguousarray(poses), grow, any_hit, w.wf, w.wi)

    def poses_valid(self, poses: np.ndarray, grow=0.0) -> np.ndarray:
        """Boolean validity of each pose (N, >=3); `grow` pushes each side of the footprint out (a margin)."""
        if self.core is None:
            return super().poses_valid(poses, grow)
        return self.pose_codes(poses, grow, any_hit=True) == FREE

    def pose_valid(self, pose: Pose, grow: float = 0.0) -> bool:
        """Whether the footprint at `pose` (grown by `grow`) is valid: one compiled call."""
        w = self.core
        if w is None:
            return super().pose_valid(pose, grow)
        return _nk.pose_code(float(pose.x), float(pose.y), float(pose.theta), float(grow), True, w.wf, w.wi) == FREE

    def pose_valid_xyt(self, x: float, y: float, theta: float, grow: float = 0.0) -> bool:
        """`pose_valid` of the pose (x, y, theta) without building a `Pose` (OMPL's state validity callback).

        Parameters
        ----------
        x, y, theta : float
            The pose.
        grow : float
            Pushes each side of the footprint out.

        Returns
        -------
        bool

        Examples
        --------
        >>> import shapely
        >>> from starplanner.world import World
        >>> from starplanner.scene import Vehicle
        >>> c = World((0, 0, 10, 10), (shapely.box(4, 0, 5, 10),), Vehicle(1.0, 0.6, 1.0)).checker
        >>> c.pose_valid_xyt(2.0, 5.0, 0.0), c.pose_valid_xyt(3.6, 5.0, 0.0)
        (True, False)
        """
        w = self.core
        if w is None:
            return super().pose_valid(Pose(x, y, theta), grow)
        return _nk.pose_code(float(x), float(y), float(theta), float(grow), True, w.wf, w.wi) == FREE

    def pose_problem(self, pose: Pose) -> str | None:
        """Why a pose is invalid, in words, or None."""
        w = self.core
        if w is None:
            return super().pose_problem(pose)
        code = _nk.pose_code(float(pose.x), float(pose.y), float(pose.theta), 0.0, False, w.wf, w.wi)
        if code == BOUNDS:
            return "footprint leaves the bounds"
        return None if code == FREE else f"footprint collides with obstacle {code}"

    # -- clearance ------------------------------------------------------------------------------------

    def clearances(self, poses: np.ndarray) -> np.ndarray:
        """Distance from each footprint to the nearest obstacle or bounds side (0 when touching/overlapping), in
        one compiled call (`_distance_kernel.footprint_clearances`; the reference's shapely distances where the
        compiled core is not there).

        >>> import shapely
        >>> from starplanner.world import World
        >>> from starplanner.scene import Vehicle
        >>> c = World((0, 0, 10, 10), (shapely.box(4, 0, 5, 10),), Vehicle(1.0, 0.6, 1.0)).checker
        >>> c.clearances(np.array([[2.0, 5.0, 0.0], [4.5, 5.0, 0.0]])).round(9).tolist()
        [1.5, 0.0]
        """
        if self.core is None or _dk is None:
            return super().clearances(poses)
        poses = np.ascontiguousarray(np.atleast_2d(np.asarray(poses, dtype=float))[:, :3])
        (front, rear, hw), edges, owner, bounds = self.clearance_arrays()
        return _dk.footprint_clearances(poses, front, rear, hw, edges, owner, bounds)

    def clearance_arrays(self):
        """What `_distance_kernel.footprint_clearances` takes beside the poses (`body_box`, the obstacles' edges
        and owners, the bounds); also for a kernel that calls it in its own loop (`_strokes_kernel.exit_scores`)."""
        od = self.obstacle_distance
        return body_box(self.vehicle), od.edges, od.owner, np.asarray(self.world.bounds, dtype=float)

    # -- paths ----------------------------------------------------------------------------------------

    def _sweep(self, path: Path, any_hit: bool):
        w = self.core
        return _pk.sweep(primitives_array(path), MAX_SWEEP_HULLS, any_hit, w.wf, w.wi)

    def first_collision(self, path: Path) -> Collision | None:
        """The first place along the path where the swept body overlaps an obstacle or leaves the bounds (the
        reference's hulls and refinement, compiled); a sweep too large to check collides at its start."""
        if self.core is None or not path.primitives:
            return super().first_collision(path)
        status, s, x, y, th, what = self._sweep(path, False)
        if status == _pk.TOO_LARGE:
            return super().first_collision(path)  # the reference words the refusal
        if status == _pk.FREE_PATH:
            return None
        return Collision(float(s), Pose(float(x), float(y), float(th)), what_of(what))

    def collides(self, path: Path) -> bool:
        """Whether the swept body overlaps an obstacle or leaves the bounds anywhere along the path (the verdict
        of `first_collision`, sooner)."""
        if self.core is None or not path.primitives:
            return super().collides(path)
        return self._sweep(path, True)[0] != _pk.FREE_PATH

    def path_free(self, path: Path) -> bool:
        return not self.collides(path)

    def broad_phase(self, path: Path) -> bool | None:
        """The exact verdict where the compiled sweep gives it at once (True free, False colliding); None for a
        sweep too large to check (refused: no verdict may call it free). With the reference, its broad phase."""
        if self.core is None or not path.primitives:
            return super().broad_phase(path)
        status = self._sweep(path, True)[0]
        return None if status == _pk.TOO_LARGE else status == _pk.FREE_PATH

    def _batch(self, paths, any_hit: bool):
        return self._batch_rows([primitives_array(p) for p in paths], any_hit)

    def _batch_rows(self, words, any_hit: bool):
        """The compiled sweep of each path given as its rows: (status, out) per path, one call for all."""
        starts = np.array([0, *accumulate(len(w) for w in words)], dtype=np.int64)
        allp = np.concatenate(words) if words else np.zeros((0, 6))  # a fresh writeable array: one compiled type
        w = self.core
        return _pk.sweeps(allp, starts, MAX_SWEEP_HULLS, any_hit, w.wf, w.wi)

    def paths_free(self, paths) -> np.ndarray:
        """`path_free` of many paths in one compiled call.

        Parameters
        ----------
        paths : sequence of Path
            Each swept as `collides` sweeps it (an empty path: the reference's answer).

        Returns
        -------
        numpy.ndarray
            (len(paths),) bool.

        Examples
        --------
        >>> from starplanner.path import line
        >>> from starplanner.scene import Scene, Vehicle
        >>> import shapely
        >>> s = Scene.build("x", (0, 0, 10, 10), (shapely.box(4, 0, 5, 10),), Vehicle(1.0, 0.6, 1.0),
        ...                 Pose(1, 5, 0), Pose(8, 5, 0))
        >>> s.checker.paths_free([Path([line(Pose(1, 5, 0), 2.0)]), Path([line(Pose(1, 5, 0), 6.0)])]).tolist()
        [True, False]
        """
        paths = list(paths)
        if self.core is None or any(not p.primitives for p in paths):
            return np.array([self.path_free(p) for p in paths], dtype=bool)
        return self._batch(paths, True)[0] == _pk.FREE_PATH

    def rows_free(self, words) -> np.ndarray:
        """`paths_free` of paths given as their `primitives_array` rows (a word built by a compiled kernel is swept
        without becoming Primitives first); `tests/test_narrow_phase.py` holds the two to each other."""
        words = [_rows(w) for w in words]
        if self.core is None or any(len(w) == 0 for w in words):
            return np.array([self.path_free(Path([row_path(r).primitives[0] for r in w])) for w in words],
                            dtype=bool)
        return self._batch_rows(words, True)[0] == _pk.FREE_PATH

    def first_collisions(self, paths) -> list[Collision | None]:
        """`first_collision` of many paths in one compiled call (the same answers).

        Parameters
        ----------
        paths : sequence of Path

        Returns
        -------
        list of Collision or None
            Per path, where it first collides and with what (None: free).

        Examples
        --------
        >>> import shapely
        >>> from starplanner.path import line
        >>> from starplanner.world import World
        >>> from starplanner.scene import Vehicle
        >>> c = World((0, 0, 10, 10), (shapely.box(4, 0, 5, 10),), Vehicle(1.0, 0.6, 1.0)).checker
        >>> [h and (round(h.s, 2), h.what) for h in c.first_collisions([Path([line(Pose(1, 5, 0), 6.0)])])]
        [(2.5, 'obstacle 0')]
        """
        paths = list(paths)
        if self.core is None or any(not p.primitives for p in paths):
            return [self.first_collision(p) for p in paths]
        status, out = self._batch(paths, False)
        return [None if st == _pk.FREE_PATH else self.first_collision(p) if st == _pk.TOO_LARGE else
                Collision(float(o[0]), Pose(float(o[1]), float(o[2]), float(o[3])), what_of(int(o[4])))
                for p, st, o in zip(paths, status, out, strict=True)]

    def primitives_free(self, prims: np.ndarray) -> np.ndarray:
        """Whether each primitive, swept alone, is free: rows (n, 6) of x0, y0, theta0, length, curvature,
        direction (`primitives_array`'s), one compiled call for all (Hybrid A*'s and the end planner's strokes).

        Parameters
        ----------
        prims : numpy.ndarray
            (n, 6) rows; each is a path of one primitive.

        Returns
        -------
        numpy.ndarray
            (n,) bool, `path_free(Path([primitive]))` of each.

        Examples
        --------
        >>> from starplanner.scene import Scene, Vehicle
        >>> s = Scene.build("x", (0, 0, 10, 10), (), Vehicle(1.0, 0.6, 1.0), Pose(1, 5, 0), Pose(8, 5, 0))
        >>> s.checker.primitives_free(np.array([[5, 5, 0, 2, 0, 1], [5, 5, 0, 9, 0, 1]])).tolist()
        [True, False]
        """
        prims = _rows(prims)
        if self.core is None:
            return np.array([self.path_free(row_path(r)) for r in prims], dtype=bool)
        return self._sweep_rows(prims, True)[0] == _pk.FREE_PATH

    def first_free(self, prims: np.ndarray, group: int) -> np.ndarray:
        """For each run of `group` consecutive rows, the index of its first free row (`primitives_free`'s
        verdict), or -1; the rows after it are not swept. One compiled call (Hybrid A*'s motions, each in
        lengths longest first: the longest free one, without sweeping the shorter ones where it is free).

        Parameters
        ----------
        prims : numpy.ndarray
            (n, 6) rows of x0, y0, theta0, length, curvature, direction; n a multiple of `group`.
        group : int

        Returns
        -------
        numpy.ndarray
            (n // group,) int64.

        Examples
        --------
        >>> from starplanner.scene import Scene, Vehicle
        >>> s = Scene.build("x", (0, 0, 10, 10), (), Vehicle(1.0, 0.6, 1.0), Pose(1, 5, 0), Pose(8, 5, 0))
        >>> s.checker.first_free(np.array([[5, 5, 0, 9, 0, 1], [5, 5, 0, 2, 0, 1], [5, 5, 0, 1, 0, 1]]), 3).tolist()
        [1]
        """
        prims = _rows(prims)
        if not isinstance(group, int | np.integer) or group < 1 or len(prims) % group:
            raise ValueError(f"{len(prims)} rows do not make groups of {group!r} (a positive integer)")
        if self.core is None:
            free = self.primitives_free(prims).reshape(-1, group)
            return np.where(free.any(axis=1), free.argmax(axis=1) + np.arange(len(free)) * group, -1)
        return _pk.first_free(prims, group, MAX_SWEEP_HULLS, self.core.wf, self.core.wi)

    def primitive_first_hits(self, prims: np.ndarray) -> np.ndarray:
        """Where each primitive, swept alone, first collides: `first_collision(Path([primitive])).s`, inf where it
        is free; rows (n, 6) as `primitives_free`'s, one compiled call for all and no Path built (the end
        planner's strokes, which need only how far each may be driven).

        Parameters
        ----------
        prims : numpy.ndarray
            (n, 6) rows of x0, y0, theta0, length, curvature, direction.

        Returns
        -------
        numpy.ndarray
            (n,) float64: the arc length of the first collision, or inf.

        Examples
        --------
        >>> import shapely
        >>> from starplanner.world import World
        >>> from starplanner.scene import Vehicle
        >>> c = World((0, 0, 10, 10), (shapely.box(4, 0, 5, 10),), Vehicle(1.0, 0.6, 1.0)).checker
        >>> c.primitive_first_hits(np.array([[2, 5, 0, 6, 0, 1], [2, 5, 0, 1, 0, -1]])).round(2).tolist()
        [1.5, inf]
        """
        prims = _rows(prims)
        if self.core is None:
            return np.array([_hit_s(self.first_collision(row_path(r))) for r in prims], dtype=float)
        status, out = self._sweep_rows(prims, False)
        s = np.where(status == _pk.FREE_PATH, np.inf, out[:, 0])
        for i in np.flatnonzero(status == _pk.TOO_LARGE):  # a sweep the kernel refuses: the reference decides
            s[i] = _hit_s(self.first_collision(row_path(prims[i])))
        return s

    def _sweep_rows(self, prims: np.ndarray, any_hit: bool):
        """The compiled sweep of each row of `prims` as a path of its own: (status, out) per row."""
        starts = np.arange(len(prims) + 1, dtype=np.int64)
        return _pk.sweeps(prims, starts, MAX_SWEEP_HULLS, any_hit, self.core.wf, self.core.wi)
