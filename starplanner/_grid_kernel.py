"""8-connected grid distances by Dijkstra's algorithm, compiled with numba: the twin of `grid.grid_distances`'s
vectorised Bellman-Ford relaxation, which stays as the plain-Python path and the reference the tests compare with.

Both give the same array bit for bit, not merely close. A distance on either is the least, over the 8-connected
paths from a source, of the path's float sum taken from the source outwards (`fl(d[u] + c)`, one rounded addition
per step). The relaxation's k-th sweep holds that least over paths of at most k steps, because rounding is monotone
(`fl(min(a, b) + c) = min(fl(a + c), fl(b + c))`); Dijkstra's settles the same least, because every step cost is
positive, so `fl(a + c) >= a` and a cell's distance is final when it leaves the heap. The step costs are the same
floats (`resolution * hypot(di, dj)`), computed by the caller.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_OPTS = {"cache": True, "error_model": "python"}


@njit(**_OPTS)
def _push(keys, ids, n, key, ident):
    i = n
    keys[i] = key
    ids[i] = ident
    while i > 0:
        p = (i - 1) >> 1
        if keys[p] <= keys[i]:
            break
        keys[p], keys[i] = keys[i], keys[p]
        ids[p], ids[i] = ids[i], ids[p]
        i = p
    return n + 1


@njit(**_OPTS)
def _pop(keys, ids, n):
    key, ident = keys[0], ids[0]
    n -= 1
    keys[0], ids[0] = keys[n], ids[n]
    i = 0
    while True:
        a, b, m = 2 * i + 1, 2 * i + 2, i
        if a < n and keys[a] < keys[m]:
            m = a
        if b < n and keys[b] < keys[m]:
            m = b
        if m == i:
            break
        keys[m], keys[i] = keys[i], keys[m]
        ids[m], ids[i] = ids[i], ids[m]
        i = m
    return key, ident, n


@njit(**_OPTS)
def dijkstra(ok, dist, dis, djs, costs):
    """Fill `dist` (nx, ny; 0 at the sources, inf elsewhere on entry) with the least path sums over the cells
    where `ok` is true, moving by (dis[k], djs[k]) at cost costs[k]; cells not ok stay inf."""
    nx, ny = ok.shape
    cap = (dis.shape[0] + 1) * nx * ny + 1  # every cell pushed once as a source and at most once per neighbour
    keys = np.empty(cap)
    ids = np.empty(cap, np.int64)
    n = 0
    for i in range(nx):
        for j in range(ny):
            if dist[i, j] == 0.0:
                n = _push(keys, ids, n, 0.0, i * ny + j)
    done = np.zeros((nx, ny), np.bool_)
    while n > 0:
        d, c, n = _pop(keys, ids, n)
        i, j = c // ny, c % ny
        if done[i, j]:
            continue
        done[i, j] = True
        for k in range(dis.shape[0]):
            a, b = i + dis[k], j + djs[k]
            if a < 0 or a >= nx or b < 0 or b >= ny or not ok[a, b] or done[a, b]:
                continue
            nd = d + costs[k]
            if nd < dist[a, b]:
                dist[a, b] = nd
                n = _push(keys, ids, n, nd, a * ny + b)


def _warm() -> None:
    # compiled (or loaded from the cache) at import, so that no planning time pays for it
    ok = np.ones((2, 2), np.bool_)
    dist = np.full((2, 2), np.inf)
    dist[0, 0] = 0.0
    dijkstra(ok, dist, np.array([0, 1], np.int64), np.array([1, 0], np.int64), np.array([1.0, 1.0]))


_warm()
