"""Collision checking throughput: footprint poses checked per second, vectorised and one at a time."""

from __future__ import annotations

import time

import numpy as np


def checker_throughput(n=20000, repeat=5) -> dict:
    """Poses per second of the collision checker on random-dense's first scene, dense-0 (medians of `repeat` runs).

    Parameters
    ----------
    n : int
        Random poses checked in one vectorised call (2000 of them one at a time).
    repeat : int
        Repeats; the medians are reported.

    Returns
    -------
    dict
        vectorised_poses_per_s, single_poses_per_s, obstacles (of the scene) and repeats.
    """
    from experiments.perf.maps import scene_pool
    from starplanner.collision import CollisionChecker
    from starplanner.scene import Pose

    s = scene_pool()["dense-0"]  # the scene this was always measured on (its direct path is free: `direct`)
    c = CollisionChecker(s)
    rng = np.random.default_rng(0)
    poses = np.column_stack([rng.uniform(0, 30, n), rng.uniform(0, 30, n), rng.uniform(-3, 3, n)])
    c.poses_valid(poses[:100])
    vec, single = [], []
    m = 2000
    for _ in range(repeat):
        t0 = time.perf_counter()
        c.poses_valid(poses)
        vec.append(n / (time.perf_counter() - t0))
        t0 = time.perf_counter()
        for x, y, th in poses[:m]:
            c.pose_valid(Pose(x, y, th))
        single.append(m / (time.perf_counter() - t0))
    return {"vectorised_poses_per_s": float(np.median(vec)), "single_poses_per_s": float(np.median(single)),
            "obstacles": len(s.obstacles), "repeats": repeat}
