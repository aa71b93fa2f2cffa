"""Sweeps: a path's swept body enclosed in convex hulls, and the first place it overlaps an obstacle.

Between consecutive samples the region the body can cover is enclosed in the convex hull of the two footprints, each
grown by the largest sagitta any body point's circular motion can have over that interval. For a line the hull of
the two end footprints is the swept area exactly, so a line is one hull however long; arcs are split so that the
sagitta stays below `sweep_tolerance`. Nothing between samples is missed. A hull that hits is split in finer hulls
(each grown by its own sagitta) until one shorter than the tolerance hits, or none does: an arc's coarse hull
reaches beyond its sweep (its growth, and chords across the turn's inner side), so a hit there is confirmed before
it counts, and the check is conservative by about the tolerance, not by the coarse hull's overshoot. Memory and time
are bounded: hulls are built and tested in chunks of `SWEEP_CHUNK`, and a path needing more than `MAX_SWEEP_HULLS`
hulls is refused with `SweepTooLarge` before anything is allocated.

`SweepChecks` is the part of `ReferenceChecker` that does this with shapely (a mixin: the checker's state is its
own); the compiled sweep (`_path_kernel`) builds the same hulls, number for number, and answers for
`CollisionChecker`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from starplanner.collision.footprint import body_reach, footprint_corners
from starplanner.geometry import Pose
from starplanner.path import Path, Primitive
from starplanner.precision import vehicle_size

MAX_SWEEP_HULLS = 500_000  # 10-40 s of checking (idle vs busy core); beyond it refused, never half-checked
SWEEP_CHUNK = 50_000  # hulls built and tested at once (about 60 MB with their shapely geometries)


class SweepTooLarge(ValueError):
    """The path's sweep would need more hulls than MAX_SWEEP_HULLS: it cannot be checked in bounded time."""


@dataclass(frozen=True)
class Collision:
    """Where a path first collides: arc-length position along the path, the pose, and with what."""

    s: float
    pose: Pose
    what: str


def curve_points(prims, h: float) -> list[tuple[float, float]] | None:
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
            sk = sd * p.curvature
            for j in range(m + 1):  # Primitive._pose's chord formula
                t = j * dt
                half = 0.5 * (sk * t)
                chord = sd * t * (sin(half) / half if half != 0 else 1.0)
                pts.append((x0 + chord * cos(th0 + half), y0 + chord * sin(th0 + half)))
        else:
            ux, uy = sd * cos(th0), sd * sin(th0)
            pts += [(x0 + ux * (j * dt), y0 + uy * (j * dt)) for j in range(m + 1)]
    return pts


def arc_sagitta(length: float, k: float, circ: float) -> float:
    """The largest sagitta of any body point over an arc of `length` and |curvature| k for a body within `circ`
    of the tracking point: r_far (1 - cos(phi / 2)) with r_far = 1/k + circ and phi = k * length, written as
    (length / 2) sin(phi / 4) sinc(phi / 4) + 2 circ sin^2(phi / 4) so that no 1/k appears (exact for the
    slightest arcs, 0 for a line)."""
    q = 0.25 * k * length
    if q == 0:
        return 0.0
    sq = math.sin(q)
    return 0.5 * length * sq * (sq / q) + 2.0 * circ * sq * sq


class SweepChecks:
    """`ReferenceChecker`'s sweeps (see the module's docstring)."""

    def _sweep_count(self, prim: Primitive) -> int:
        """How many hulls the primitive's sweep needs (computed without allocating them): one where the whole
        arc's sagitta is within the tolerance (the slightest arcs: one hull grown by that sagitta)."""
        if not prim.is_arc or prim.length == 0:
            return 1
        circ, tol, k = body_reach(self.vehicle), self.sweep_tolerance, abs(prim.curvature)
        if 0.25 * k * prim.length < 0.5 * math.pi and arc_sagitta(prim.length, k, circ) <= tol:
            return 1  # (below half a turn, where the sagitta grows with the arc)
        # the sagitta of a chord subtending dphi on radius r_far = 1/k + circ (the farthest body point from the
        # centre): r_far (1 - cos(dphi / 2)) = 2 r_far sin^2(dphi / 4) <= tol, without 1 - cos's cancellation
        dphi = 4.0 * math.asin(min(1.0, math.sqrt(0.5 * tol * k / (1.0 + circ * k))))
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
        sag = arc_sagitta(prim.length / n, abs(prim.curvature), body_reach(self.vehicle))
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
        # Primitive.pose_at (its chord formula), element by element
        half = 0.5 * (sd * k * t)
        nz = half != 0
        chord = sd * t * np.where(nz, np.sin(half) / np.where(nz, half, 1.0), 1.0)
        s0, c0 = np.sin(th0), np.cos(th0)
        poses = np.empty((len(t), 3))
        poses[:, 0] = np.where(arc, x0 + chord * np.cos(th0 + half), x0 + sd * t * c0)
        poses[:, 1] = np.where(arc, y0 + chord * np.sin(th0 + half), y0 + sd * t * s0)
        poses[:, 2] = np.where(arc, th0 + 2.0 * half, th0)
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
        if len(corners):
            hit[:] = self._hits(shapely.convex_hull(shapely.multipoints(corners)))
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
        """The first collision among a chunk of hull blocks (several primitives tested in one shapely call): the
        coarse hulls that hit, in order, each confirmed by `_confirm` (an arc's coarse hull can hit where its
        sweep does not)."""
        out, hit = self._hull_hits(self._chunk_hulls(pending))
        bad = np.flatnonzero(out | (hit >= 0))
        if len(bad) == 0:
            return None
        starts = np.cumsum([0] + [len(t) - 1 for _, _, t, _ in pending])
        for i in bad:
            b = int(np.searchsorted(starts, i, side="right")) - 1
            prim, s0, t, grow = pending[b]
            j = int(i - starts[b])
            what = "the bounds" if out[i] else f"obstacle {int(hit[i])}"
            found = self._confirm(prim, float(t[j]), float(t[j + 1]), grow, what)
            if found is not None:
                lo, what = found
                x, y, th = prim.pose_at(lo)
                return Collision(s0 + float(lo), Pose(float(x), float(y), float(th)), what)
        return None

    def _confirm(self, prim: Primitive, lo: float, hi: float, grow: float, what: str, depth: int = 0
                 ) -> tuple[float, str] | None:
        """A hull over [lo, hi] that hits: split it in 16 (each sub-hull grown only by its own sagitta) and
        confirm the first sub-hull that hits, depth first, until one is shorter than the sweep tolerance (or than
        float64 can split: a few ulps), which is where the body first touches; None where every sub-hull is free.
        On a line the hull is the swept area exactly, so a hit is always confirmed; on an arc the coarse hull's
        growth and its chords across the turn's inner side (first order in its angle: about 14 mm for a 0.6 m car
        at R = 1 and the default tolerance) reach beyond the sweep, and a hit there is no collision."""
        floor = 8.0 * math.ulp(max(abs(lo), abs(hi), 1e-300))
        if hi - lo <= max(self.sweep_tolerance, floor) or depth >= 64:
            return lo, what
        t = np.linspace(lo, hi, 17)
        sub_grow = arc_sagitta((hi - lo) / 16.0, abs(prim.curvature), body_reach(self.vehicle)) \
            if prim.is_arc else 0.0
        o2, h2 = self._hull_hits(self._block_hulls(prim, t, min(grow, sub_grow)))
        for j in np.flatnonzero(o2 | (h2 >= 0)):
            if t[j] == lo and t[j + 1] == hi:
                return lo, what  # float64 splits no further
            found = self._confirm(prim, float(t[j]), float(t[j + 1]), min(grow, sub_grow),
                                  "the bounds" if o2[j] else f"obstacle {int(h2[j])}", depth + 1)
            if found is not None:
                return found
        return None

    def path_free(self, path: Path) -> bool:
        return self.first_collision(path) is None

    def collides(self, path: Path) -> bool:
        """Whether the swept body overlaps an obstacle or leaves the bounds anywhere along the path: the verdict
        of `first_collision` (the same hulls, the same chunks), confirmed only where a coarse hull hits."""
        try:
            self.sweep_size(path)
        except SweepTooLarge:
            return True  # first_collision reports it colliding at its start
        return any(self._any_hit(self._chunk_hulls(pending)) and self._first_in(pending) is not None
                   for pending in self._chunks(path))

    def _any_hit(self, corners: np.ndarray) -> bool:
        """Whether any hull (N, 8, 2) leaves the bounds or overlaps an obstacle (the tests of `_hull_hits`)."""
        if self._outside_bounds(corners).any():
            return True
        if self.tree is None:
            return False
        hulls = shapely.convex_hull(shapely.multipoints(corners))
        return self.tree.query(hulls, predicate="intersects").size > 0
