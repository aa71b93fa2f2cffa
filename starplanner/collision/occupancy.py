"""A conservative raster of a world's obstacles: which boxes of the plane surely hold no obstacle, and which
points surely lie inside one, answered for thousands of boxes in one numpy call.

The grid covers the workspace bounds (grown by a cell and the margin) with square cells. A cell is *near*
when an obstacle comes within `margin` of its closed box (shapely's `dwithin`, so it is exact up to that
margin), and *inside* when its box grown by `margin` lies in an obstacle's interior (`contains_properly`).
A summed-area table of the near cells answers "does any near cell meet this box" in O(1) per box.

Both answers are one-sided, so a broad phase built on them never changes a verdict:
- `boxes_clear` says True only when no near cell meets the box grown by `margin`; every obstacle point inside
  the grid lies in a near cell, so the box holds no obstacle point (boxes reaching outside the grid are never
  called clear);
- `points_inside` says True only for points in an inside cell (their box grown by `margin` lies in the
  obstacle's interior), so the point is inside an obstacle.
The margin absorbs the rounding of mapping a coordinate to its cell (a few ulps of the scene's extent, which
`frame.py` keeps below 1e-7 of the vehicle): it is a fraction of the vehicle, never of the scene.

Its size is bounded: at most `MAX_CELLS` cells, so a scene much wider than the car gets coarser cells (still
correct, less often decisive). Building it tests blocks of 8 x 8 cells of each obstacle's bounding box, and the
cells only of the blocks its boundary passes through (a few milliseconds for the study's scenes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

MAX_CELLS = 1 << 18  # 262,144 cells: a 1 MB summed-area table, about 2-10 ms to build for the study's scenes
BLOCK = 8  # cells a side of the blocks tested before their cells


@dataclass(frozen=True)
class OccupancyGrid:
    """Near / inside cells of a world's obstacles on a square grid (see the module's docstring)."""

    x0: float
    y0: float
    cell: float
    nx: int
    ny: int
    margin: float
    near_sat: np.ndarray  # (ny + 1, nx + 1) int32 summed-area table of the near cells
    inside: np.ndarray  # (ny, nx) bool

    @classmethod
    def build(cls, bounds, obstacles, cell: float, margin: float) -> OccupancyGrid:
        """Parameters: `bounds` (xmin, ymin, xmax, ymax); `obstacles` shapely polygons; `cell` the wished cell
        side (made larger when the grid would exceed MAX_CELLS); `margin` > 0, the rounding allowance.

        >>> import shapely
        >>> g = OccupancyGrid.build((0, 0, 10, 10), [shapely.box(4, 4, 6, 6)], 0.25, 1e-6)
        >>> g.boxes_clear(np.array([[0.5, 0.5, 3.0, 3.0], [3.5, 3.5, 4.5, 4.5]])).tolist()
        [True, False]
        >>> g.points_inside(np.array([[5.0, 5.0], [4.0, 5.0]])).tolist()
        [True, False]
        """
        if not (cell > 0 and math.isfinite(cell)) or not (margin > 0 and math.isfinite(margin)):
            raise ValueError("cell and margin must be finite and > 0")
        xmin, ymin, xmax, ymax = (float(v) for v in bounds)
        pad = cell + margin
        w, h = xmax - xmin + 2 * pad, ymax - ymin + 2 * pad
        cell = max(cell, math.sqrt(w * h / MAX_CELLS))
        while math.ceil(w / cell) * math.ceil(h / cell) > MAX_CELLS:
            cell *= 1.01
        nx, ny = max(1, math.ceil(w / cell)), max(1, math.ceil(h / cell))
        x0, y0 = xmin - pad, ymin - pad
        near = np.zeros((ny, nx), dtype=bool)
        inside = np.zeros((ny, nx), dtype=bool)
        for obs in obstacles:
            bx0, by0, bx1, by1 = obs.bounds
            i0, i1 = _span(bx0 - margin, bx1 + margin, x0, cell, nx)
            j0, j1 = _span(by0 - margin, by1 + margin, y0, cell, ny)
            if i0 > i1 or j0 > j1:
                continue
            shapely.prepare(obs)
            # blocks of BLOCK x BLOCK cells first: a block farther than the margin holds no near cell, a block
            # inside the obstacle (grown by the margin) only near and inside cells; only the others are split
            # into cells (so a long diagonal wall costs its length in cells, not its bounding box)
            bi, bj = np.meshgrid(np.arange(i0, i1 + 1, BLOCK), np.arange(j0, j1 + 1, BLOCK))
            bi, bj = bi.ravel(), bj.ravel()
            ei, ej = np.minimum(bi + BLOCK, i1 + 1), np.minimum(bj + BLOCK, j1 + 1)
            bxa, bya, bxb, byb = x0 + bi * cell, y0 + bj * cell, x0 + ei * cell, y0 + ej * cell
            blk_near = shapely.dwithin(obs, shapely.box(bxa, bya, bxb, byb), margin)
            blk_in = np.zeros_like(blk_near)
            blk_in[blk_near] = shapely.contains_properly(obs, shapely.box(
                bxa[blk_near] - margin, bya[blk_near] - margin, bxb[blk_near] + margin, byb[blk_near] + margin))
            for b in np.flatnonzero(blk_in):
                near[bj[b]:ej[b], bi[b]:ei[b]] = True
                inside[bj[b]:ej[b], bi[b]:ei[b]] = True
            mixed = np.flatnonzero(blk_near & ~blk_in)
            if len(mixed) == 0:
                continue
            ii = np.concatenate([np.tile(np.arange(bi[b], ei[b]), ej[b] - bj[b]) for b in mixed])
            jj = np.concatenate([np.repeat(np.arange(bj[b], ej[b]), ei[b] - bi[b]) for b in mixed])
            cx0, cy0 = x0 + ii * cell, y0 + jj * cell
            hit = shapely.dwithin(obs, shapely.box(cx0, cy0, cx0 + cell, cy0 + cell), margin)
            near[jj[hit], ii[hit]] = True
            grown = shapely.box(cx0[hit] - margin, cy0[hit] - margin, cx0[hit] + cell + margin,
                                cy0[hit] + cell + margin)
            ins = shapely.contains_properly(obs, grown)
            inside[jj[hit][ins], ii[hit][ins]] = True
        sat = np.zeros((ny + 1, nx + 1), dtype=np.int32)
        sat[1:, 1:] = near.cumsum(axis=0, dtype=np.int32).cumsum(axis=1, dtype=np.int32)
        return cls(x0, y0, cell, nx, ny, float(margin), sat, inside)

    def boxes_clear(self, boxes: np.ndarray) -> np.ndarray:
        """For boxes (N, 4) as (xmin, ymin, xmax, ymax): True where surely no obstacle point lies in the box."""
        boxes = np.asarray(boxes, dtype=float).reshape(-1, 4)
        m, c = self.margin, self.cell
        i0 = np.floor((boxes[:, 0] - m - self.x0) / c)
        j0 = np.floor((boxes[:, 1] - m - self.y0) / c)
        i1 = np.floor((boxes[:, 2] + m - self.x0) / c)
        j1 = np.floor((boxes[:, 3] + m - self.y0) / c)
        within = (i0 >= 0) & (j0 >= 0) & (i1 < self.nx) & (j1 < self.ny)  # NaN compares False: not clear
        i0 = np.where(within, i0, 0).astype(np.intp)
        j0 = np.where(within, j0, 0).astype(np.intp)
        i1 = np.where(within, i1, 0).astype(np.intp) + 1
        j1 = np.where(within, j1, 0).astype(np.intp) + 1
        s = self.near_sat
        count = s[j1, i1] - s[j0, i1] - s[j1, i0] + s[j0, i0]
        return within & (count == 0)

    def far_cells(self, reach: float) -> np.ndarray:
        """(ny, nx) bool: cells no obstacle point comes within `reach` of, from any point of the cell (nor
        within `reach` of a point rounded into the cell: the square of near cells tested is one cell wider)."""
        k = math.ceil((reach + self.margin) / self.cell) + 1
        j, i = np.mgrid[0:self.ny, 0:self.nx]
        i0, i1 = i - k, i + k + 1
        j0, j1 = j - k, j + k + 1
        within = (i0 >= 0) & (j0 >= 0) & (i1 <= self.nx) & (j1 <= self.ny)
        i0, i1 = np.clip(i0, 0, self.nx), np.clip(i1, 0, self.nx)
        j0, j1 = np.clip(j0, 0, self.ny), np.clip(j1, 0, self.ny)
        s = self.near_sat
        return within & (s[j1, i1] - s[j0, i1] - s[j1, i0] + s[j0, i0] == 0)

    def points_inside(self, xy: np.ndarray) -> np.ndarray:
        """For points (N, 2): True where the point surely lies in an obstacle's interior."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        i = np.floor((xy[:, 0] - self.x0) / self.cell)
        j = np.floor((xy[:, 1] - self.y0) / self.cell)
        within = (i >= 0) & (j >= 0) & (i < self.nx) & (j < self.ny)
        i = np.where(within, i, 0).astype(np.intp)
        j = np.where(within, j, 0).astype(np.intp)
        return within & self.inside[j, i]


def _span(lo: float, hi: float, origin: float, cell: float, n: int) -> tuple[int, int]:
    """Cell indices [i0, i1] covering [lo, hi], clipped to the grid (i0 > i1 when none)."""
    i0 = max(0, math.floor((lo - origin) / cell) - 1)
    i1 = min(n - 1, math.floor((hi - origin) / cell) + 1)
    return i0, i1
