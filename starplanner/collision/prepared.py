"""The prepared world of the compiled narrow phase: built once per checker, on its first compiled check.

Design (the invariants are those of `_world_kernel` and `_narrow_kernel`):
- the grid covers the bounds grown by two cells; a cell is CELL_REACH body reaches wide (`footprint.body_reach`),
  so a footprint covers a few cells; at most MAX_CELLS cells (a scene much wider than the car gets coarser ones)
  and MAX_INCIDENCES (edge, cell) pairs (cells are made coarser until the edges fit); a world without
  obstacles is one cell;
- every obstacle's rings (any simple polygon, holes too: containment is by parity) become edges numbered
  obstacle by obstacle; an obstacle reaching beyond the grid's box is clipped to it first (shapely), which changes
  nothing inside the box, where every query lies (the bounds check comes first);
- `tau`, the distance below which a determinant counts as touching, is 8 eps times the box's size: above the
  rounding of any difference of coordinates inside the box, far below the contact tolerance for every scene
  `frame.py` accepts;
- a world the grid cannot hold (too many edges even at the coarsest cells, a non-finite vertex, a cell where
  no reference point can be decided) is refused with one line naming the obstacle (`problem`); its checker then
  answers with the shapely reference instead, so a refusal costs speed, never a verdict.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from starplanner import _jit
from starplanner.collision import _layout as nk
from starplanner.collision.footprint import body_box, body_reach

CELL_REACH = 1.5  # a cell's side in body reaches: a footprint covers 2 x 2 to 3 x 3 cells
MAX_CELLS = 1 << 18  # 262,144 cells: 10 MB of offsets, reference points and summed areas at most
MAX_INCIDENCES = 1 << 22  # (edge, cell) pairs: 32 MB
CLEAR = 1e-3  # a reference point keeps this fraction of a cell from every edge of its cell
DELTA = 1e-6  # the slack, in cells, by which edges are listed in the cells they nearly touch

_world = _jit.load("starplanner.collision._world_kernel")


@dataclass(frozen=True)
class PreparedWorld:
    """The two arrays of the compiled kernels (`wf`, `wi`), the grid's size, or why there is none (`problem`)."""

    wf: np.ndarray | None
    wi: np.ndarray | None
    cell: float
    nx: int
    ny: int
    problem: str | None = None

    @classmethod
    def build(cls, bounds, obstacles, vehicle, contact_tolerance: float, sweep_tolerance: float) -> PreparedWorld:
        """The world's grid, edges and reference points.

        Parameters
        ----------
        bounds : tuple of float
            (xmin, ymin, xmax, ymax).
        obstacles : sequence of shapely.Polygon
            In index order (the reported indices).
        vehicle : Vehicle
            Its `body_box` and reach size the cells.
        contact_tolerance, sweep_tolerance : float
            The checker's.

        Returns
        -------
        PreparedWorld
            With `problem` set (and no arrays) when the world cannot be held.

        Examples
        --------
        >>> from starplanner.geometry import Vehicle
        >>> w = PreparedWorld.build((0, 0, 10, 10), [shapely.box(4, 4, 6, 6)], Vehicle(1.0, 0.6, 1.0), 3e-8, 3e-4)
        >>> w.problem is None, w.nx * w.ny > 0
        (True, True)
        """
        reach = body_reach(vehicle)
        xmin, ymin, xmax, ymax = (float(b) for b in bounds)
        cell = CELL_REACH * reach
        edges, owner, problem = _edges(obstacles, _box(bounds, max(cell, _coarsest(bounds, cell))))
        if problem:
            return cls(None, None, cell, 0, 0, problem)
        if len(edges) == 0:  # nothing to hit: one cell holds the world
            cell = max(xmax - xmin, ymax - ymin) + 1.0
        for _ in range(64):
            cell = max(cell, _coarsest(bounds, cell))
            box = _box(bounds, cell)
            nx, ny = math.ceil((box[2] - box[0]) / cell), math.ceil((box[3] - box[1]) / cell)
            grid = np.array([box[0], box[1], cell, nx, ny], dtype=float)
            counts = np.zeros(nx * ny, dtype=np.int64)
            total = _world.assign(edges, grid, DELTA * cell, counts, np.empty(0, dtype=np.int64), counts,
                                  MAX_INCIDENCES)
            if total >= 0:
                break
            cell *= 2.0
        else:
            return cls(None, None, cell, 0, 0, "the obstacles' edges do not fit the compiled grid")
        start = np.concatenate([np.zeros(1, dtype=np.int64), np.cumsum(counts)])
        cell_edges = np.empty(total, dtype=np.int64)
        _world.assign(edges, grid, DELTA * cell, counts, cell_edges, start[:-1].copy(), MAX_INCIDENCES)
        tau = 8.0 * np.finfo(float).eps * ((box[2] - box[0]) + (box[3] - box[1]))
        ref, in_start, in_ids, failed = _world.references(edges, owner, len(obstacles), start, cell_edges, grid,
                                                          CLEAR * cell, tau)
        if failed >= 0:
            return cls(None, None, cell, nx, ny, f"obstacle {int(owner[failed])}: its edges crowd a cell of the "
                                                 f"compiled grid too densely to decide containment")
        front, rear, hw = body_box(vehicle)
        head = np.zeros(nk.HEADER)
        head[:nk.INV + 1] = [box[0], box[1], cell, nx, ny, xmin, ymin, xmax, ymax, contact_tolerance, tau, front,
                             rear, hw, reach, sweep_tolerance, DELTA * cell, 1.0 / cell]
        wf = np.concatenate([head, edges.ravel(), ref.ravel()])
        ihead = np.zeros(nk.IHEADER, dtype=np.int64)
        busy = ((np.diff(start) > 0) | (np.diff(in_start) > 0)).reshape(ny, nx)
        sat = np.zeros((ny + 1, nx + 1), dtype=np.int64)
        sat[1:, 1:] = busy.cumsum(axis=0).cumsum(axis=1)
        parts = [start, cell_edges, owner, in_start, in_ids, sat.ravel()]
        offsets = nk.IHEADER + np.cumsum([0] + [len(q) for q in parts[:-1]])
        ihead[:4] = [len(edges), nx * ny, len(cell_edges), len(in_ids)]
        ihead[[nk.CS, nk.CE, nk.EO, nk.IS, nk.II, nk.SA]] = offsets
        wi = np.concatenate([ihead, *parts]).astype(np.int64)
        return cls(wf, wi, cell, nx, ny)


def _coarsest(bounds, cell: float) -> float:
    """The smallest cell side, at least `cell`, whose grid over the bounds (grown by two cells) has at most
    MAX_CELLS cells."""
    w, h = bounds[2] - bounds[0], bounds[3] - bounds[1]
    while (math.ceil(w / cell) + 4) * (math.ceil(h / cell) + 4) > MAX_CELLS:
        cell = max(cell * 1.01, math.sqrt(w * h / MAX_CELLS))
    return cell


def _box(bounds, cell: float) -> tuple[float, float, float, float]:
    pad = 2.0 * cell
    return bounds[0] - pad, bounds[1] - pad, bounds[2] + pad, bounds[3] + pad


def _edges(obstacles, box) -> tuple[np.ndarray, np.ndarray, str | None]:
    """Every ring's edges (E, 4) and their obstacles' indices (E,), obstacle by obstacle; the obstacles reaching
    beyond `box` clipped to it first; or a problem naming the obstacle that cannot be held."""
    geoms = np.asarray(list(obstacles), dtype=object)
    if len(geoms) == 0:
        return np.zeros((0, 4)), np.zeros(0, dtype=np.int64), None
    xy, pt_of = shapely.get_coordinates(geoms, return_index=True)
    if not np.isfinite(xy).all():
        return None, None, f"obstacle {int(pt_of[~np.isfinite(xy).all(axis=1)][0])}: a vertex is not finite"
    b = shapely.bounds(geoms)
    beyond = (b[:, 0] < box[0]) | (b[:, 1] < box[1]) | (b[:, 2] > box[2]) | (b[:, 3] > box[3])
    if beyond.any():
        geoms = geoms.copy()
        geoms[beyond] = shapely.clip_by_rect(geoms[beyond], *box)
    parts, part_of = shapely.get_parts(geoms, return_index=True)
    polys = shapely.get_type_id(parts) == 3  # a clip may leave lines or points: no area, nothing to hit
    parts, part_of = parts[polys], part_of[polys]
    rings, ring_of = shapely.get_rings(parts, return_index=True)
    xy, pt_ring = shapely.get_coordinates(rings, return_index=True)
    same = pt_ring[1:] == pt_ring[:-1]  # consecutive points of one ring
    edges = np.concatenate([xy[:-1][same], xy[1:][same]], axis=1)
    owner = part_of[ring_of[pt_ring[:-1][same]]].astype(np.int64)
    keep = (edges[:, 0] != edges[:, 2]) | (edges[:, 1] != edges[:, 3])
    edges, owner = edges[keep], owner[keep]
    order = np.argsort(owner, kind="stable")  # obstacle by obstacle (parts keep their obstacles' order)
    return np.ascontiguousarray(edges[order]), owner[order], None
