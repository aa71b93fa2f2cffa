"""Paths and primitives as the rows the compiled sweep takes: (n, 6) float64 arrays of x0, y0, theta0, length,
curvature, direction, one row a primitive (`CollisionChecker`'s batch APIs and the compiled steering's words)."""

from __future__ import annotations

import numpy as np

from starplanner.geometry import Pose
from starplanner.path import Path, Primitive


def primitives_array(path: Path) -> np.ndarray:
    """The path's primitives as the (n, 6) rows the compiled sweep takes: x0, y0, theta0, length, curvature,
    direction.

    Parameters
    ----------
    path : Path
        Exact primitives.

    Returns
    -------
    numpy.ndarray
        (n, 6) float64.

    Examples
    --------
    >>> from starplanner.path import line
    >>> primitives_array(Path([line(Pose(1, 2, 0), 3.0)])).tolist()
    [[1.0, 2.0, 0.0, 3.0, 0.0, 1.0]]
    """
    return np.array([(p.start.x, p.start.y, p.start.theta, p.length, p.curvature, p.direction)
                     for p in path.primitives], dtype=float).reshape(-1, 6)


def as_rows(prims) -> np.ndarray:
    """Single primitives as the compiled sweep takes them: a contiguous (n, 6) float64 array."""
    return np.ascontiguousarray(np.asarray(prims, dtype=float).reshape(-1, 6))


def row_primitives(rows) -> list[Primitive]:
    """Rows of `primitives_array` (x0, y0, theta0, length, curvature, direction) as primitives, in Python floats.

    >>> [p.length for p in row_primitives([[1, 2, 0, 3, 0, -1], [1, -1, 0, 2, 1, 1]])]
    [3.0, 2.0]
    """
    return [Primitive(Pose(float(r[0]), float(r[1]), float(r[2])), float(r[3]), float(r[4]), int(r[5])) for r in rows]


def row_path(row) -> Path:
    """One row of `primitives_array` as a path of that primitive.

    >>> row_path([1, 2, 0, 3, 0, -1]).primitives[0].direction
    -1
    """
    return Path(row_primitives([row]))
