"""The layout of the prepared world's two arrays (plain Python: what `prepared` writes and the compiled kernels
read, importable without numba).

`wf` (float64): a header of HEADER floats (the grid, the bounds, the tolerances and the body, at the indices
below), then the edges (E, 4) row by row, then each cell's reference point (C, 2).
`wi` (int64): a header of IHEADER ints (the counts of edges, cells, incidences and containment ids, then where
each array begins), then cell_start (C + 1), cell_edges, edge_obs (E), in_start (C + 1), in_ids, and the
summed-area table of the busy cells, (ny + 1, nx + 1) row by row.

Hit codes, in every compiled collision module: FREE (-1), BOUNDS (-2), else an obstacle's index.
"""

FREE, BOUNDS = -1, -2
HEADER = 24
IHEADER = 12
CS, CE, EO, IS, II, SA = 4, 5, 6, 7, 8, 9  # wi[k]: where cell_start, cell_edges, edge_obs, in_start, in_ids, sat begin
X0, Y0, CELL, NX, NY, XMIN, YMIN, XMAX, YMAX, CTOL, TAU, FRONT, REAR, HALF_W, REACH, SWEEP_TOL, DELTA, INV = range(18)
