"""Collision checking throughput, the compiled narrow phase and the shapely reference side by side in one process:
footprint poses checked per second (vectorised and one at a time) and the cost of a 3 m Reeds-Shepp motion check
in shapely pose tests, on the study's scenes. Every figure that matters is a ratio of two measurements made on the
same poses or motions, timed in pairs (one, then the other, each repeat), and the medians of the pairs' ratios are
reported, so the machine's speed (and a load that changes during the run) cancels."""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

SCENES = ("dense-0", "medium-0", "warehouse-1", "three-polygons")  # from `maps.scene_pool`


def _paired(fast, ref, fast_count: int, ref_count: int, repeat: int) -> tuple[float, float, float]:
    """(fast's rate, ref's rate, the median of their per-repeat ratios): each repeat times fast() then ref(), so
    that a load changing during the run weighs on both alike; rates are count / median seconds."""
    tf, tr = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fast()
        tf.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        ref()
        tr.append(time.perf_counter() - t0)
    ratios = [(fast_count / a) / (ref_count / b) for a, b in zip(tf, tr, strict=True)]
    return fast_count / float(np.median(tf)), ref_count / float(np.median(tr)), float(np.median(ratios))


def _motions(scene, checker, n: int, rng) -> list:
    """n (a, b) pairs of valid poses whose Reeds-Shepp curve is 3 m long (within 5 cm)."""
    from starplanner.scene import Pose
    from starplanner.steering import motion_path

    b, R, out = scene.bounds, scene.vehicle.turning_radius, []
    while len(out) < n:
        a = Pose(rng.uniform(b[0], b[2]), rng.uniform(b[1], b[3]), rng.uniform(-math.pi, math.pi))
        ang, d = rng.uniform(-math.pi, math.pi), rng.uniform(1.5, 3.0)
        e = Pose(a.x + d * math.cos(ang), a.y + d * math.sin(ang), rng.uniform(-math.pi, math.pi))
        if abs(motion_path(a, e, R).length - 3.0) <= 0.05 and checker.pose_valid(a) and checker.pose_valid(e):
            out.append((a, e))
    return out


def scene_throughput(scene, n: int, repeat: int, motions: int = 300, seed: int = 0) -> dict:
    """One scene's row of `checker_throughput` (see there)."""
    from starplanner.collision import CollisionChecker
    from starplanner.motion import MotionCheck
    from starplanner.scene import Pose

    fast, ref = CollisionChecker(scene.world).prepare(), CollisionChecker(scene.world, exact="shapely")
    rng = np.random.default_rng(seed)
    b = scene.bounds
    poses = np.column_stack([rng.uniform(b[0], b[2], n), rng.uniform(b[1], b[3], n), rng.uniform(-3, 3, n)])
    assert np.array_equal(fast.poses_valid(poses), ref.poses_valid(poses))  # the same verdicts, measured
    m = min(n, 2000)
    single = [Pose(*p) for p in poses[:m]]
    pairs = _motions(scene, fast, motions, rng)
    R = scene.vehicle.turning_radius
    mf, mr = MotionCheck(fast, R), MotionCheck(ref, R)
    vec, vec_ref, pose_speedup = _paired(lambda: fast.poses_valid(poses), lambda: ref.poses_valid(poses), n, n,
                                         repeat)
    one, one_ref, one_speedup = _paired(lambda: [fast.pose_valid(p) for p in single],
                                        lambda: [ref.pose_valid(p) for p in single], m, m, repeat)
    k = min(len(pairs), 60)  # the reference's motions are slow: a fifth of them, paired with the poses
    mot, mot_ref, _ = _paired(lambda: [mf.check(a, e) for a, e in pairs],
                              lambda: [mr.check(a, e) for a, e in pairs[:k]], len(pairs), k, max(1, repeat // 2))
    # a 3 m motion check's time in vectorised shapely pose tests (the unit): each repeat times the
    # motions, then the reference's vectorised poses
    _, _, mot_over_pose = _paired(lambda: [mf.check(a, e) for a, e in pairs], lambda: ref.poses_valid(poses),
                                  len(pairs), n, repeat)
    row = {"scene": scene.name, "obstacles": len(scene.obstacles), "vectorised_poses_per_s": vec,
           "reference_vectorised_poses_per_s": vec_ref, "single_poses_per_s": one,
           "reference_single_poses_per_s": one_ref,
           "motions_per_s": mot, "reference_motions_per_s": mot_ref,
           "motions_colliding": sum(not mf.check(a, e) for a, e in pairs) / len(pairs),
           "pose_speedup": pose_speedup, "single_pose_speedup": one_speedup,
           "motion_in_shapely_poses": 1.0 / mot_over_pose,
           "reference_motion_in_shapely_poses": vec_ref / mot_ref}
    return row


def checker_throughput(n=20000, repeat=5, scenes=SCENES) -> dict:
    """Poses per second of the compiled checker and of the shapely reference, one scene after the other.

    Parameters
    ----------
    n : int
        Random poses checked in one vectorised call (2000 of them one at a time).
    repeat : int
        Repeats; the medians are reported.
    scenes : iterable of str
        Names in `maps.scene_pool` (dense-0 first: the scene this was always measured on).

    Returns
    -------
    dict
        vectorised_poses_per_s and single_poses_per_s (compiled, the first scene), pose_speedup_median and
        motion_in_shapely_poses_median (over the scenes: compiled poses per second over the reference's, and a
        3 m Reeds-Shepp motion check's time in vectorised shapely pose tests), obstacles, repeats, and `table`,
        the per-scene rows (`scene_throughput`).
    """
    from experiments.perf.maps import scene_pool

    pool = scene_pool()
    table = pd.DataFrame([scene_throughput(pool[name], n, repeat) for name in scenes])
    first = table.iloc[0]
    return {"vectorised_poses_per_s": float(first["vectorised_poses_per_s"]),
            "single_poses_per_s": float(first["single_poses_per_s"]),
            "pose_speedup_median": float(table["pose_speedup"].median()),
            "motion_in_shapely_poses_median": float(table["motion_in_shapely_poses"].median()),
            "obstacles": int(first["obstacles"]), "repeats": repeat, "table": table}
