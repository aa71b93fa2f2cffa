"""A real car: poses of the rear axle's midpoint, the body reaching `rear_overhang` behind it and the rest ahead.

What must hold: the scene format takes and checks `vehicle.rear_overhang` (a centred body is the default and is
written as before, so every existing scene keeps its hash); the footprint, every planner family's collision check
and the independent oracle place the body where the geometry puts it, so a path the centred body drives freely can
collide for the offset one (and the reverse); and each planner family plans the rear-axle car's scenes validly."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import shapely
from conftest import EXAMPLE
from oracle import check as oracle_check

from starplanner import get_planner
from starplanner.collision import CollisionChecker, footprint_corners
from starplanner.geometry import Pose, SceneError, Vehicle
from starplanner.metrics import validate
from starplanner.motion import MotionCheck
from starplanner.path import Path as SPath
from starplanner.path import line
from starplanner.scene import Scene, scene_from_dict
from starplanner.study.spec import scene_sha
from starplanner.suites import suite
from starplanner.suites.vehicles import AXLE_CAR

STARPLANNER = str(Path(sys.executable).with_name("starplanner"))


def test_the_body_reaches_rear_overhang_behind_and_the_rest_ahead():
    c = footprint_corners(AXLE_CAR, np.array([[10.0, 5.0, 0.0]]))[0]
    assert c[:, 0].min() == pytest.approx(10.0 - 0.93) and c[:, 0].max() == pytest.approx(10.0 + 3.77)
    assert c[:, 1].min() == pytest.approx(5.0 - 0.95) and c[:, 1].max() == pytest.approx(5.0 + 0.95)
    turned = footprint_corners(AXLE_CAR, np.array([[0.0, 0.0, math.pi / 2]]))[0]  # heading +y: the nose up
    assert turned[:, 1].max() == pytest.approx(3.77) and turned[:, 1].min() == pytest.approx(-0.93)
    # eq. 1 generalised: the farthest body point; the largest disc inside the body about the tracking point
    assert AXLE_CAR.circumradius == pytest.approx(math.hypot(3.77, 0.95))
    assert AXLE_CAR.inner_radius == pytest.approx(0.93)
    assert Vehicle(1.0, 0.6, 1.0).circumradius == pytest.approx(0.5 * math.hypot(1.0, 0.6))


def test_the_centred_body_is_the_default_and_keeps_every_scene_file_and_hash():
    d = json.loads(json.dumps(EXAMPLE))
    plain = scene_from_dict(d)
    explicit = scene_from_dict({**d, "vehicle": {**d["vehicle"], "rear_overhang": 0.5}})  # = length / 2
    assert explicit == plain and explicit.vehicle.centred
    assert "rear_overhang" not in plain.to_dict()["vehicle"]
    assert scene_sha(explicit.to_dict()) == scene_sha(plain.to_dict())
    offset = scene_from_dict({**d, "vehicle": {**d["vehicle"], "rear_overhang": 0.2}})
    assert offset.to_dict()["vehicle"]["rear_overhang"] == 0.2 and scene_from_dict(offset.to_dict()) == offset


@pytest.mark.parametrize("value", [-0.1, 1.5, "0.3", True, float("nan")])
def test_a_bad_rear_overhang_names_the_field_and_its_range(value):
    d = json.loads(json.dumps(EXAMPLE))
    d["vehicle"]["rear_overhang"] = value
    with pytest.raises(SceneError, match=r"vehicle.rear_overhang must be a number of metres in \[0, length = 1\]"):
        scene_from_dict(d)


def test_the_cli_refuses_a_bad_rear_overhang_in_one_line_with_exit_2(tmp_path):
    d = json.loads(json.dumps(EXAMPLE))
    d["vehicle"]["rear_overhang"] = 7
    f = tmp_path / "s.json"
    f.write_text(json.dumps(d))
    done = subprocess.run([STARPLANNER, "plan", str(f), "--out", str(tmp_path / "p.json")], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and "vehicle.rear_overhang" in done.stderr
    assert not (tmp_path / "p.json").exists()


CENTRED = Vehicle(4.7, 1.9, 3.0)  # the same body with the tracking point at its centre


def _verdicts(vehicle: Vehicle, obstacle) -> dict[str, bool]:
    """Whether the 4 m straight (2, 4, 0) -> (6, 4, 0) is free for `vehicle` near `obstacle`, by each family's
    check: the shared validator (every planner's `plan`), OMPL's motion validator (`MotionCheck.check` and
    `first_invalid`), the pose checks of the search planners (Hybrid A*, the lattice) and the oracle."""
    from starplanner.world import World

    world = World((-10, -10, 30, 18), [obstacle], vehicle)
    start, goal = Pose(2, 4, 0), Pose(6, 4, 0)
    path = SPath([line(start, 4.0)])
    s = object.__new__(Scene)  # the end poses are what is checked here, not a precondition
    for k, v in (("world", world), ("start", start), ("goal", goal), ("name", "t"), ("note", "")):
        object.__setattr__(s, k, v)
    checker = CollisionChecker(world)
    motions = MotionCheck(checker, vehicle.turning_radius)
    samples = path.sample(0.05)[:, :3]
    return {"validator": validate(path, s)[0], "motion": motions.check(start, goal),
            "motion_last_valid": motions.first_invalid(start, goal)[0],
            "poses": bool(checker.poses_valid(samples).all()), "oracle": oracle_check(path, s).ok}


def test_a_path_free_for_the_centred_body_collides_for_the_offset_one_in_every_check():
    # 3.5 m ahead of the goal: the centred nose (2.35 m ahead of its tracking point) stops 1.15 m short of it, the
    # rear-axle car's nose (3.77 m ahead of the axle) runs 0.27 m into it
    wall = shapely.box(9.5, -10, 10.5, 18)
    assert all(_verdicts(CENTRED, wall).values())
    assert not any(_verdicts(AXLE_CAR, wall).values())


def test_a_path_free_for_the_offset_body_collides_for_the_centred_one_in_every_check():
    wall = shapely.box(-1.0, -10, 0.5, 18)  # behind the start: the centred tail reaches 2 - 2.35 = -0.35
    assert all(_verdicts(AXLE_CAR, wall).values())  # the rear-axle car's tail only to 2 - 0.93 = 1.07
    assert not any(_verdicts(CENTRED, wall).values())


@pytest.mark.parametrize("planner,seeds", [("star", [None]), ("star-plus", [None]), ("hybrid-astar", [None]),
                                           ("laumond", [None]), ("ompl-rrtconnect-rs", [0, 1])])
def test_every_family_plans_the_rear_axle_car_validly(planner, seeds):
    """Each family on the rear-axle car's bays and dead ends: whatever it reports solved the oracle accepts, with
    the body placed by rear_overhang; star-plus solves them all."""
    scenes = [s for s in suite("hard-axle", 100) if s.name.startswith(("bay-axlecar-3.1m", "deadend-axlecar-5m"))]
    assert len(scenes) == 4 and all(not s.vehicle.centred for s in scenes)
    solved = 0
    for scene in scenes:
        for seed in seeds:
            r = get_planner(planner).plan(scene, time_limit=10.0, seed=seed)
            assert not r.validator_rejected, (scene.name, r.reason)
            if r.solved:
                solved += 1
                report = oracle_check(r.path, scene)
                assert report.ok, (scene.name, report.problems)
    if planner == "star-plus":
        assert solved == len(scenes)
