"""The one collision model every planner and the validator share.

The footprint is the `length x width` rectangle centred on the tracking point. A pose is valid when the
footprint lies inside the workspace bounds and does not overlap any obstacle's interior (touching is
allowed; a margin of `contact_tolerance` absorbs floating-point noise at exact contacts).

Paths are checked by sweeping, not by spot checks: between consecutive samples the region the body can
cover is enclosed in the convex hull of the two footprints, each grown by the largest sagitta any body
point's circular motion can have over that interval. For a line the hull of the two end footprints is the
swept area exactly, so a line is one hull however long; arcs are split so that the sagitta stays below
`sweep_tolerance`. Nothing between samples is missed; the check is conservative by at most that tolerance.

Memory and time are bounded whatever the path: hulls are built and tested in chunks of `SWEEP_CHUNK`, and a
path needing more than `MAX_SWEEP_HULLS` hulls (arcs turning millions of times, or a body tiny against its
turning radius) is refused with `SweepTooLarge` before anything is allocated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.strtree import STRtree

from starplanner import _jit
from starplanner.geometry import Pose, Vehicle
from starplanner.occupancy import OccupancyGrid
from starplanner.path import Path, Primitive
from starplanner.precision import contact_tolerance, vehicle_size


def footprint_corners(vehicle: Vehicle, poses: np.ndarray, grow: float | np.ndarray = 0.0) -> np.ndarray:
    """Corners (N, 4, 2) of the footprints at poses (N, >=3), each side pushed out by `grow`."""
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    grow = np.broadcast_to(np.asarray(grow, dtype=float), (len(poses),))
    hl = 0.5 * vehicle.length + grow
    hw = 0.5 * vehicle.width + grow
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)  # CCW
    lx = local[None, :, 0] * hl[:, None]
    ly = local[None, :, 1] * hw[:, None]
    x = poses[:, 0:1] + lx * c[:, None] - ly * s[:, None]
    y = poses[:, 1:2] + lx * s[:, None] + ly * c[:, None]
    return np.stack([x, y], axis=-1)


def footprint(vehicle: Vehicle, pose: Pose) -> shapely.Polygon:
    corners = footprint_corners(vehicle, np.array([[pose.x, pose.y, pose.theta]]))[0]
    return shapely.Polygon(corners)


def sampling_margin(checker, spacing: float) -> float:
    """How much a footprint checked at poses `spacing` apart along a motion of curvature at most 1/R must be grown
    so that the check covers the swept body as the validator sees it: between two samples no body point moves
    more than spacing / 2 * (1 + d / R) (d the circumradius), plus the validator's own conservative slack (its
    sweep tolerance) and the contact tolerance. Used by every planner that checks motions at samples."""
    v = checker.vehicle
    return 0.5 * spacing * (1 + v.circumradius / v.turning_radius) + checker.sweep_tolerance + \
        checker.contact_tolerance


MAX_SWEEP_HULLS = 500_000  # 10-40 s of checking (idle vs busy core); beyond it refused, never half-checked
SWEEP_CHUNK = 50_000  # hulls built and tested at once (about 60 MB with their shapely geometries)
GRID_CELL = 0.125  # occupancy-grid cell side, in car lengths (a 30 m scene of the study: 60,000 cells, ~10 ms)


class SweepTooLarge(ValueError):
    """The path's sweep would need more hulls than MAX_SWEEP_HULLS: it cannot be checked in bounded time."""


@dataclass(frozen=True)
class Collision:
    """Where a path first collides: arc-length position along the path, the pose, and with what."""

    s: float
    pose: Pose
    what: str


def _curve_points(prims, h: float) -> list[tuple[float, float]] | None:
    """Points of the tracking point's curve, every primitive sampled from end to end at a spacing of at most h
    (the formulas of `Primitive.pose_at`, in plain floats: a few dozen points, where numpy's per-call overhead
    would dominate); None for an empty path or one needing more than MAX_SWEEP_HULLS samples."""
    if not prims:
        return None
    if not sum(p.length / h for p in prims) <= MAX_SWEEP_HULLS:  # before ceil, which cannot take inf
        return None
    ms = [max(1, math.ceil(p.length / h)) for p in prims]
    if sum(ms) > MAX_SWEEP_HULLS:
        return None
    sin, cos = math.sin, math.cos
    pts = []
    for p, m in zip(prims, ms, strict=True):
        x0, y0, th0, sd = p.start.x, p.start.y, p.start.theta, p.direction
        dt = p.length / m
        if p.is_arc:
            k = p.curvature
            s0, c0, sk = sin(th0), cos(th0), sd * k
            pts += [(x0 + (sin(th0 + sk * j * dt) - s0) / k, y0 - (cos(th0 + sk * j * dt) - c0) / k)
                    for j in range(m + 1)]
        else:
            ux, uy = sd * cos(th0), sd * sin(th0)
            pts += [(x0 + ux * (j * dt), y0 + uy * (j * dt)) for j in range(m + 1)]
    return pts


class CollisionChecker:
    """Vectorised footprint checks against one world's obstacles and bounds."""

    @classmethod
    def of(cls, world) -> CollisionChecker:
        """The checker of a `World` (or of a `Scene`'s world), built once and shared."""
        return world.checker

    def __init__(self, world, sweep_tolerance: float | None = None):
        """`world`: anything with `bounds`, `obstacles` and `vehicle` (a World or a Scene); its extent is never read."""
        self.world = world
        self.vehicle = world.vehicle
        size = vehicle_size(world.vehicle)
        # Relative to the vehicle only, never to the scene (a large scene must not shrink the car); frame.py
        # refuses worlds whose extent float64 cannot resolve to this precision.
        self.contact_tolerance = contact_tolerance(world.vehicle)
        self.sweep_tolerance = sweep_tolerance if sweep_tolerance is not None else 1e-3 * size
        self.obstacles = list(world.obstacles)
        self.tree = STRtree(self.obstacles) if self.obstacles else None
        for o in self.obstacles:
            shapely.prepare(o)
        self._grid: OccupancyGrid | None = None

    @property
    def grid(self) -> OccupancyGrid:
        """The world's occupancy grid (`starplanner.occupancy`), built on first use: cells GRID_CELL of the
        car's length, margin the sweep tolerance. Once built, sweeps skip the hulls it proves free and the
        broad phase reads it before querying shapely; neither changes a verdict. `MotionCheck` asks for it
        after its first GRID_AFTER motions (about 10 ms for a 30 m scene, inside the planner's own time); a
        single validation does not."""
        if self._grid is None:
            grid = OccupancyGrid.build(self.world.bounds, self.obstacles, GRID_CELL * self.vehicle.length,
                                       self.sweep_tolerance)
            codes = self._broad_codes(grid)
            self._cell_codes = codes.tolist()  # the plain loop reads single cells: a list is faster there
            self._grid_args = (np.array([grid.x0, grid.y0, 1.0 / grid.cell, grid.nx, grid.ny]), codes,
                               np.array(self.world.bounds, dtype=float))  # the compiled loop's arguments
            self._grid = grid
        return self._grid

    def _broad_codes(self, grid: OccupancyGrid) -> np.ndarray:
        """Per cell (flat int8, row by row), what a curve sample rounded into it tells `broad_phase`: 1 the
        sample is farther than the reach from every obstacle and every side of the bounds, 2 it certainly lies
        in an obstacle or beyond a side by more than the contact tolerance (only where the broad phase may
        reject at all), 0 nothing. Each holds for every point within the margin of
        the cell, so the rounding of a coordinate to its cell cannot mislead it."""
        v, m, ctol = self.vehicle, grid.margin, self.contact_tolerance
        reach = self._broad_reach()
        xmin, ymin, xmax, ymax = self.world.bounds
        j, i = np.mgrid[0:grid.ny, 0:grid.nx]
        cx0, cy0 = grid.x0 + i * grid.cell - m, grid.y0 + j * grid.cell - m  # the cell grown by the margin
        cx1, cy1 = cx0 + grid.cell + 2 * m, cy0 + grid.cell + 2 * m
        far = grid.far_cells(reach) & (cx0 - xmin > reach) & (xmax - cx1 > reach) & (cy0 - ymin > reach) & (
            ymax - cy1 > reach)
        code = far.astype(np.int8)
        if self.sweep_tolerance + ctol < 0.5 * min(v.length, v.width):  # broad_phase's `can_reject`
            beyond = (cx1 < xmin - ctol) | (cx0 > xmax + ctol) | (cy1 < ymin - ctol) | (cy0 > ymax + ctol)
            code[grid.inside | beyond] = 2
        return code.ravel()

    def _maybe_hit(self, corners: np.ndarray) -> np.ndarray:
        """Indices of the hulls (N, 8, 2) that may overlap an obstacle: all of them, or with the grid built,
        those whose bounding box it cannot prove free (the others overlap nothing)."""
        if self._grid is None:
            return np.arange(len(corners))
        lo, hi = corners.min(axis=1), corners.max(axis=1)
        return np.flatnonzero(~self._grid.boxes_clear(np.concatenate([lo, hi], axis=1)))

    # -- poses ----------------------------------------------------------------------------------------

    def _outside_bounds(self, corners: np.ndarray) -> np.ndarray:
        xmin, ymin, xmax, ymax = self.world.bounds
        tol = self.contact_tolerance
        x, y = corners[..., 0], corners[..., 1]
        return ((x < xmin - tol) | (x > xmax + tol) | (y < ymin - tol) | (y > ymax + tol)).any(axis=-1)

    def _hits(self, geoms: np.ndarray) -> np.ndarray:
        """Index of the first obstacle each geometry overlaps, or -1."""
        hit = np.full(len(geoms), -1, dtype=np.int64)
        if self.tree is None or len(geoms) == 0:
            return hit
        pairs = self.tree.query(geoms, predicate="intersects")
        if pairs.shape[1]:
            # lowest obstacle index per geometry, so messages are stable
            order = np.lexsort((pairs[1], pairs[0]))
            g, o = pairs[0][order], pairs[1][order]
            first = np.unique(g, return_index=True)[1]
            hit[g[first]] = o[first]
        return hit

    def poses_valid(self, poses: np.ndarray, grow: float = 0.0) -> np.ndarray:
        """Boolean validity of each pose (N, >=3); `grow` pushes each side of the footprint out (a margin)."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        corners = footprint_corners(self.vehicle, poses, grow - self.contact_tolerance)
        ok = ~self._outside_bounds(corners)
        idx = np.flatnonzero(ok)
        if len(idx):
            ok[idx] = self._hits(shapely.polygons(corners[idx])) < 0
        return ok

    def pose_valid(self, pose: Pose, grow: float = 0.0) -> bool:
        return bool(self.poses_valid(np.array([[pose.x, pose.y, pose.theta]]), grow)[0])

    def pose_problem(self, pose: Pose) -> str | None:
        """Why a pose is invalid, in words, or None."""
        p = np.array([[pose.x, pose.y, pose.theta]])
        corners = footprint_corners(self.vehicle, p, -self.contact_tolerance)
        if self._outside_bounds(corners)[0]:
            return "footprint leaves the bounds"
        hit = self._hits(shapely.polygons(corners))[0]
        if hit >= 0:
            return f"footprint collides with obstacle {hit}"
        return None

    # -- paths ----------------------------------------------------------------------------------------

    def _sweep_count(self, prim: Primitive) -> int:
        """How many hulls the primitive's sweep needs (computed without allocating them)."""
        if not prim.is_arc or prim.length == 0:
            return 1
        r_far = 1.0 / abs(prim.curvature) + self.vehicle.circumradius  # farthest body point from the centre
        # sagitta of a chord subtending dphi on radius r_far: r_far * (1 - cos(dphi / 2)) <= tol
        dphi = 2.0 * math.acos(max(-1.0, 1.0 - self.sweep_tolerance / r_far))
        n = abs(prim.heading_change) / dphi
        return max(1, math.ceil(n)) if n < 1e18 else 10**18

    def sweep_size(self, path: Path) -> int:
        """Hulls the path's sweep needs; raises SweepTooLarge beyond MAX_SWEEP_HULLS."""
        n = 0
        for prim in path.primitives:
            n += self._sweep_count(prim)
            if n > MAX_SWEEP_HULLS:
                raise SweepTooLarge(f"the path's swept body needs more than {MAX_SWEEP_HULLS:,} hulls to check "
                                    f"(arcs turning {path.total_turning:.3g} rad with a body of "
                                    f"{vehicle_size(self.vehicle):.3g} m): refused, not checked")
        return n

    def _blocks(self, prim: Primitive):
        """The primitive's sample distances in blocks of at most SWEEP_CHUNK intervals, with the growth."""
        if not prim.is_arc or prim.length == 0:
            yield np.array([0.0, prim.length]), 0.0
            return
        n = self._sweep_count(prim)
        if n > MAX_SWEEP_HULLS:
            raise SweepTooLarge(f"an arc's swept body needs {n:.3g} hulls (> {MAX_SWEEP_HULLS:,}): refused")
        r_far = 1.0 / abs(prim.curvature) + self.vehicle.circumradius
        sag = r_far * (1.0 - math.cos(abs(prim.heading_change) / n / 2.0))
        for k0 in range(0, n, SWEEP_CHUNK):
            k1 = min(n, k0 + SWEEP_CHUNK)
            yield prim.length * np.arange(k0, k1 + 1) / n, sag

    def _block_hulls(self, prim: Primitive, t: np.ndarray, grow: float) -> np.ndarray:
        c = footprint_corners(self.vehicle, prim.pose_at(t), grow - self.contact_tolerance)
        return np.concatenate([c[:-1], c[1:]], axis=1)  # (n, 8, 2)

    def _chunk_hulls(self, blocks) -> np.ndarray:
        """The hulls of several blocks (prim, s0, t, grow), in order, built in one vectorised pass: the same
        numbers `_block_hulls` gives block by block (the same formulas element by element), without numpy's
        per-call overhead once per primitive (a motion has three to five)."""
        if len(blocks) == 1:
            prim, _, t, grow = blocks[0]
            return self._block_hulls(prim, t, grow)
        sizes = [len(b[2]) for b in blocks]
        t = np.concatenate([b[2] for b in blocks])
        # per block (x0, y0, theta0, curvature, direction, arc?, growth), repeated for each of its samples
        per_block = np.array([(p.start.x, p.start.y, p.start.theta, p.curvature, p.direction, p.is_arc, g)
                              for p, _, _, g in blocks])
        x0, y0, th0, k, sd, arc, grow = np.repeat(per_block, sizes, axis=0).T
        arc = arc > 0
        # Primitive.pose_at, element by element
        th = np.where(arc, th0 + sd * k * t, th0)  # a "line" may carry |k| <= 1e-12: it does not turn
        s0, c0 = np.sin(th0), np.cos(th0)
        k_arc = np.where(arc, k, 1.0)
        poses = np.empty((len(t), 3))
        poses[:, 0] = np.where(arc, x0 + (np.sin(th) - s0) / k_arc, x0 + sd * t * c0)
        poses[:, 1] = np.where(arc, y0 - (np.cos(th) - c0) / k_arc, y0 + sd * t * s0)
        poses[:, 2] = th
        c = footprint_corners(self.vehicle, poses, grow - self.contact_tolerance)
        first = np.ones(len(t), dtype=bool)  # the hull from sample j to j + 1, unless j ends its block
        first[np.cumsum(sizes) - 1] = False
        j = np.flatnonzero(first)
        return np.concatenate([c[j], c[j + 1]], axis=1)

    def sweep_hulls(self, path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Hull polygons covering the body's sweep, with the arc length and pose at the start of each
        (all at once: for inspection and tests; `first_collision` works in bounded chunks)."""
        self.sweep_size(path)
        hull_corners, s_at, poses_at = [], [], []
        s0 = 0.0
        for prim in path.primitives:
            for t, grow in self._blocks(prim):
                hull_corners.append(self._block_hulls(prim, t, grow))
                s_at.append(s0 + t[:-1])
                poses_at.append(prim.pose_at(t[:-1]))
            s0 += prim.length
        if not hull_corners:
            return np.zeros((0, 8, 2)), np.zeros(0), np.zeros((0, 3))
        return np.concatenate(hull_corners), np.concatenate(s_at), np.concatenate(poses_at)

    def _hull_hits(self, corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        out = self._outside_bounds(corners)
        hit = np.full(len(corners), -1, dtype=np.int64)
        idx = self._maybe_hit(corners)
        if len(idx):
            hit[idx] = self._hits(shapely.convex_hull(shapely.multipoints(corners[idx])))
        return out, hit

    def first_collision(self, path: Path) -> Collision | None:
        """The first place along the path where the swept body overlaps an obstacle or leaves the bounds.

        Hulls are coarse on lines (one per line); the first colliding one is split until the place is known
        to within the sweep tolerance (or to what float64 resolves), so the reported arc length is where the
        body first touches. A path too large to sweep (`SweepTooLarge`) is reported as colliding at its start
        (conservative: planners discard it, the validator says why)."""
        try:
            self.sweep_size(path)
        except SweepTooLarge as exc:
            st = path.primitives[0].start if path.primitives else Pose(0.0, 0.0, 0.0)
            return Collision(0.0, st, f"an unbounded sweep ({exc})")
        for pending in self._chunks(path):
            if (hit := self._first_in(pending)) is not None:
                return hit
        return None

    def _chunks(self, path: Path):
        """The path's hull blocks (prim, s0, t, grow) in chunks of about SWEEP_CHUNK hulls (memory bound)."""
        pending: list[tuple[Primitive, float, np.ndarray, float]] = []
        count, s0 = 0, 0.0
        for prim in path.primitives:
            for t, grow in self._blocks(prim):
                pending.append((prim, s0, t, grow))
                count += len(t) - 1
                if count >= SWEEP_CHUNK:
                    yield pending
                    pending, count = [], 0
            s0 += prim.length
        if pending:
            yield pending

    def _first_in(self, pending) -> Collision | None:
        """The first collision among a chunk of hull blocks (several primitives tested in one shapely call)."""
        out, hit = self._hull_hits(self._chunk_hulls(pending))
        bad = np.flatnonzero(out | (hit >= 0))
        if len(bad) == 0:
            return None
        i = int(bad[0])
        for prim, s0, t, grow in pending:
            n = len(t) - 1
            if i < n:
                what = "the bounds" if out[i] else f"obstacle {int(hit[i])}"
                lo, what = self._refine(prim, float(t[i]), float(t[i + 1]), grow, what)
                x, y, th = prim.pose_at(lo)
                return Collision(s0 + float(lo), Pose(float(x), float(y), float(th)), what)
            i -= n
            out, hit = out[n:], hit[n:]
        return None

    def _refine(self, prim: Primitive, lo: float, hi: float, grow: float, what: str) -> tuple[float, str]:
        """Split [lo, hi] until the first colliding sub-hull is shorter than the sweep tolerance; stops where
        float64 can split no further (a few ulps of the distances), so tiny arcs cannot loop forever."""
        for _ in range(64):
            floor = 8.0 * math.ulp(max(abs(lo), abs(hi), 1e-300))
            if hi - lo <= max(self.sweep_tolerance, floor):
                break
            t = np.linspace(lo, hi, 17)
            o2, h2 = self._hull_hits(self._block_hulls(prim, t, grow))
            sub = np.flatnonzero(o2 | (h2 >= 0))
            if len(sub) == 0:
                break  # only the coarse hull touched: report its start
            j = int(sub[0])
            if t[j] == lo and t[j + 1] == hi:
                break
            lo, hi = float(t[j]), float(t[j + 1])
            what = "the bounds" if o2[j] else f"obstacle {int(h2[j])}"
        return lo, what

    def path_free(self, path: Path) -> bool:
        return self.first_collision(path) is None

    def collides(self, path: Path) -> bool:
        """Whether the swept body overlaps an obstacle or leaves the bounds anywhere along the path: the verdict
        of `first_collision` (the same hulls, the same chunks), without bisecting to locate the first hit."""
        try:
            self.sweep_size(path)
        except SweepTooLarge:
            return True  # first_collision reports it colliding at its start
        return any(self._any_hit(self._chunk_hulls(pending)) for pending in self._chunks(path))

    def _any_hit(self, corners: np.ndarray) -> bool:
        """Whether any hull (N, 8, 2) leaves the bounds or overlaps an obstacle (the tests of `_hull_hits`)."""
        if self._outside_bounds(corners).any():
            return True
        if self.tree is None:
            return False
        idx = self._maybe_hit(corners)
        if len(idx) == 0:
            return False
        hulls = shapely.convex_hull(shapely.multipoints(corners[idx]))
        return self.tree.query(hulls, predicate="intersects").size > 0

    def surely_free(self, path: Path) -> bool:
        """True only when the sweep of `path` is certainly free (`broad_phase` says so)."""
        return self.broad_phase(path) is True

    def _broad_reach(self) -> float:
        """How far every curve sample must be from obstacles and bounds for `broad_phase` to accept."""
        v, tol = self.vehicle, self.sweep_tolerance
        return math.hypot(0.5 * v.length + tol, 0.5 * v.width + tol) + tol + 0.125 * v.length + self.contact_tolerance

    def _grid_broad_phase(self, pts, can_reject: bool) -> bool | None:
        """`broad_phase`'s two tests read from the grid's cell codes (`_broad_codes`, one-sided)."""
        g, code = self._grid, self._cell_codes
        gx0, gy0, inv, nx, ny = g.x0, g.y0, 1.0 / g.cell, g.nx, g.ny
        all_far = True
        for x, y in pts:
            fi, fj = (x - gx0) * inv, (y - gy0) * inv
            if 0.0 <= fi < nx and 0.0 <= fj < ny:
                c = code[int(fj) * nx + int(fi)]
                if c == 2:
                    return False
                all_far = all_far and c == 1
            else:  # beyond the grid, which extends past the bounds by more than a cell
                xmin, ymin, xmax, ymax = self.world.bounds
                ctol = self.contact_tolerance
                if can_reject and (x < xmin - ctol or x > xmax + ctol or y < ymin - ctol or y > ymax + ctol):
                    return False
                all_far = False
        return True if all_far else None

    def broad_phase(self, path: Path) -> bool | None:
        """A broad phase that never changes a verdict: True when the sweep of `path` is certainly free, False
        when it certainly collides, None when only the exact sweep (`collides`, `first_collision`) can tell.

        Free: every hull the sweep builds is the hull of two footprints, each grown by at most
        `sweep_tolerance` (the sagitta bound of `_sweep_samples`; lines are not grown), at consecutive samples
        of the tracking point's curve. A grown footprint lies within rho = hypot(L/2 + tol, W/2 + tol) of its
        tracking point, so a hull lies within rho of the chord between two samples, and the chord within its
        sagitta (at most r_far (1 - cos(dphi / 2)) <= tol, as R <= r_far) of the curve. Sampling the curve
        every h puts each of its points within h / 2 of a sample. So when every sample is farther than
        rho + tol + h / 2 (+ contact_tolerance, on the safe side) from every obstacle and every side of the
        bounds, no hull touches an obstacle or leaves the bounds and `first_collision` returns None.

        Colliding: each hull holds the stadium of radius min(L, W) / 2 - contact_tolerance about its chord
        (each shrunk footprint holds that disc about its tracking point), and the curve lies within tol of the
        chords, so with tol + contact_tolerance < min(L, W) / 2 every curve point lies in some hull. A sample
        touching an obstacle, or beyond a side of the bounds by more than contact_tolerance, is then in a hull
        that `_hull_hits` reports."""
        v, tol, ctol = self.vehicle, self.sweep_tolerance, self.contact_tolerance
        h = 0.25 * v.length
        reach = self._broad_reach()
        try:
            self.sweep_size(path)
        except SweepTooLarge:
            return None  # the sweep refuses it (reported colliding), so no broad verdict may say otherwise
        can_reject = tol + ctol < 0.5 * min(v.length, v.width)
        if self._grid is not None and self.tree is not None and _SWEEP_KERNEL is not None and path.primitives:
            # the two loops below in one compiled call (`_sweep_kernel`, the same samples and verdicts)
            prims = np.array([(p.start.x, p.start.y, p.start.theta, p.length, p.curvature, p.direction)
                              for p in path.primitives])
            grid_args, codes, bounds = self._grid_args
            verdict, xy = _SWEEP_KERNEL.curve_codes(prims, h, MAX_SWEEP_HULLS, grid_args, codes, bounds, ctol,
                                                    can_reject)
            if verdict >= 0:
                return verdict == 1
            if len(xy) == 0:
                return None
        else:
            pts = _curve_points(path.primitives, h)
            if pts is None:
                return None
            if self._grid is not None and self.tree is not None:
                verdict = self._grid_broad_phase(pts, can_reject)
                if verdict is not None:
                    return verdict  # else shapely's exact distances below may still decide
            xy = np.array(pts)
        xmin, ymin, xmax, ymax = self.world.bounds
        lo, hi = xy.min(axis=0), xy.max(axis=0)
        if can_reject and (lo[0] < xmin - ctol or hi[0] > xmax + ctol or lo[1] < ymin - ctol or hi[1] > ymax + ctol):
            return False
        clear = lo[0] - xmin > reach and xmax - hi[0] > reach and lo[1] - ymin > reach and ymax - hi[1] > reach
        if self.tree is None:
            return True if clear else None
        pts = shapely.points(xy)
        pairs = self.tree.query(pts, predicate="dwithin", distance=reach)
        if pairs.shape[1] == 0:
            return True if clear else None
        if can_reject and shapely.intersects(self.tree.geometries.take(pairs[1]), pts[pairs[0]]).any():
            return False
        return None

    # -- clearance ------------------------------------------------------------------------------------

    def clearances(self, poses: np.ndarray) -> np.ndarray:
        """Distance from each footprint to the nearest obstacle or bounds side (0 when touching/overlapping)."""
        poses = np.atleast_2d(np.asarray(poses, dtype=float))
        corners = footprint_corners(self.vehicle, poses)
        xmin, ymin, xmax, ymax = self.world.bounds
        x, y = corners[..., 0], corners[..., 1]
        to_bounds = np.minimum.reduce([x.min(1) - xmin, xmax - x.max(1), y.min(1) - ymin, ymax - y.max(1)])
        if self.tree is None:
            return np.maximum(to_bounds, 0.0)
        polys = shapely.polygons(corners)
        _, dist = self.tree.query_nearest(polys, return_distance=True, all_matches=False)
        return np.maximum(np.minimum(to_bounds, dist), 0.0)


_SWEEP_KERNEL = _jit.load("starplanner._sweep_kernel")  # the compiled broad phase, or None (the plain loops above)
