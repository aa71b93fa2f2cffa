"""`check` bounds the motion a path file can hide in its junctions: a valid path slid sideways, teleported or
turned in place in many steps, each below the validator's per-junction limit, and back, is INVALID once the
steps move the car more than the position tolerance in all, and VALID below it."""

import copy
import math
from dataclasses import replace

import pytest
from conftest import EXAMPLE, empty_scene
from hypothesis import given, settings
from hypothesis import strategies as st

from starplanner import get_planner
from starplanner.metrics import JUNCTION_HEADING_TOLERANCE, evaluate, position_tolerance
from starplanner.path import Path, Primitive
from starplanner.pathcheck import check_path_file
from starplanner.pathfile import path_file_from_data, result_to_dict
from starplanner.scene import Pose, scene_from_dict

HIDDEN = "without driving"  # the problem check adds: "the junctions move the vehicle ... m without driving"


@pytest.fixture(scope="module")
def cases():
    """(scene, planned result): the example by star, and a Reeds-Shepp path with two cusps."""
    example = scene_from_dict(copy.deepcopy(EXAMPLE))
    cusps = empty_scene(start=(5, 5, 0), goal=(5, 6.5, 0))
    out = {"star": (example, get_planner("star").plan(example)),
           "cusps": (cusps, get_planner("reeds-shepp").plan(cusps))}
    assert all(r.solved for _, r in out.values())
    return out


def _moved(pose: Pose, f: float, kind: str, vec: tuple[float, float], pivot: Pose) -> Pose:
    """`pose` moved by the fraction f of the edit: translated by f vec, or turned by f vec[0] about `pivot`."""
    if kind != "rotate":
        return Pose(pose.x + f * vec[0], pose.y + f * vec[1], pose.theta)
    a = f * vec[0]
    dx, dy = pose.x - pivot.x, pose.y - pivot.y
    return Pose(pivot.x + dx * math.cos(a) - dy * math.sin(a), pivot.y + dx * math.sin(a) + dy * math.cos(a),
                pose.theta + a)


def _steps(at: Pose, kind, vec, pivot, direction: int, n: int, forward: bool) -> list[Primitive]:
    """n zero-length primitives taking `at` from unmoved to moved (forward) or back."""
    fs = [k / n for k in range(n)] if forward else [1 - k / n for k in range(n)]
    return [Primitive(_moved(at, f, kind, vec, pivot), 0.0, 0.0, direction) for f in fs]


def hide(path: Path, kind: str, i: int, j: int, amount: float, angle: float, gap_limit: float, vehicle) -> Path:
    """The path with primitives i..j-1 moved (slid sideways, teleported at `angle`, or turned about the pose at
    junction i) so that the junctions hide `amount` in all (its sign the side), reached and left in steps of
    0.9 x the per-junction limits."""
    prims = list(path.primitives)
    pivot = prims[i].start
    back_at = prims[j].start if j < len(prims) else path.end
    reach = math.dist((back_at.x, back_at.y), (pivot.x, pivot.y))
    if kind == "rotate":  # out: d x the turn; back: d x the turn and the chord the far end moves, about reach x it
        size = amount / (2 * vehicle.circumradius + reach)
        vec = (size, 0.0)
        n = max(abs(size) / JUNCTION_HEADING_TOLERANCE, abs(size) * reach / gap_limit)
    else:  # out and back: twice the size
        size = amount / 2
        vec = ((-math.sin(pivot.theta), math.cos(pivot.theta)) if kind == "slide" else (math.cos(angle),
                                                                                         math.sin(angle)))
        vec = (size * vec[0], size * vec[1])
        n = abs(size) / gap_limit
    n = max(2, math.ceil(n / 0.9))
    middle = [Primitive(_moved(p.start, 1.0, kind, vec, pivot), p.length, p.curvature, p.direction)
              for p in prims[i:j]]
    d_out, d_back = prims[i].direction, prims[j - 1].direction
    return Path(prims[:i] + _steps(pivot, kind, vec, pivot, d_out, n, True) + middle
                + _steps(back_at, kind, vec, pivot, d_back, n, False) + prims[j:])


def _checked(scene, result, path, alone: bool):
    d = result_to_dict(replace(result, path=path), scene, 0.05)
    if alone:
        d["primitives"] = []
    return check_path_file(path_file_from_data(d), scene, with_clearance=False)


def _hidden(path: Path, scene) -> float:
    """The motion the junctions hide: gaps + circumradius x heading jumps (what check bounds)."""
    j = path.junction_errors()
    return sum(g for _, g, _ in j) + scene.vehicle.circumradius * sum(h for _, _, h in j)


def _edit(cases, data, factor):
    """A drawn edit of a drawn case whose junctions hide `factor` x the position tolerance."""
    scene, result = cases[data.draw(st.sampled_from(sorted(cases)))]
    path = result.path
    kind = data.draw(st.sampled_from(["slide", "teleport", "rotate"]))
    i = data.draw(st.integers(0, len(path) - 1))
    j = data.draw(st.integers(i + 1, len(path)))
    tol = position_tolerance(scene)
    amount = factor * tol * data.draw(st.sampled_from([1, -1]))
    gap_limit = tol * 1e-2  # the validator's per-junction gap limit in a scene at the origin
    edited = hide(path, kind, i, j, amount, data.draw(st.floats(-math.pi, math.pi)), gap_limit, scene.vehicle)
    return scene, result, edited, kind


@settings(max_examples=25, deadline=None)
@given(data=st.data(), factor=st.floats(1.3, 2.5), alone=st.booleans())
def test_motion_hidden_in_many_small_steps_is_invalid(cases, data, factor, alone):
    scene, result, edited, kind = _edit(cases, data, factor)
    assert _hidden(edited, scene) > position_tolerance(scene)
    m = _checked(scene, result, edited, alone)
    assert not m.valid
    if not alone:  # the validator alone passes every step; the sum is what check adds
        v = evaluate(edited, scene, with_clearance=False)
        assert v.max_junction_gap <= position_tolerance(scene) * 1e-2
        assert v.max_junction_heading_gap <= JUNCTION_HEADING_TOLERANCE
        assert any(HIDDEN in p for p in m.problems), m.problems
        if v.valid:
            assert [p for p in m.problems if HIDDEN not in p] == [], m.problems


@settings(max_examples=10, deadline=None)
@given(data=st.data(), factor=st.floats(0.1, 0.6))
def test_motion_hidden_within_the_tolerance_is_accepted(cases, data, factor):
    """Below the tolerance a file's junctions may move the car (rounding, in a file from elsewhere): accepted."""
    scene, result, edited, kind = _edit(cases, data, factor)
    assert _hidden(edited, scene) <= position_tolerance(scene)
    m = _checked(scene, result, edited, False)
    assert not any(HIDDEN in p for p in m.problems), m.problems
    assert m.valid == evaluate(edited, scene, with_clearance=False).valid


@pytest.mark.slow
def test_the_issues_file_slides_the_car_01_m_sideways_and_is_invalid(cases):
    """16,950 zero-length primitives 5.9e-6 m apart (each below the 6e-6 m limit) slide the car 0.1 m sideways
    and back: the validator passes every junction, check sums them to 0.2 m."""
    scene, result = cases["star"]
    path = result.path
    edited = hide(path, "slide", 1, len(path) - 1, 0.2, 0.0, 5.9e-6 / 0.9 * 0.9999, scene.vehicle)
    assert len(edited) > 2 * 16_950
    v = evaluate(edited, scene, with_clearance=False)
    assert v.valid and v.max_junction_gap < 6e-6
    m = _checked(scene, result, edited, False)
    assert not m.valid and any(p.startswith("the junctions move the vehicle 0.2 m without driving") for p in m.problems)


@pytest.mark.slow
@settings(max_examples=60, deadline=None)
@given(data=st.data(), factor=st.floats(1.01, 20.0), alone=st.booleans())
def test_motion_hidden_in_many_small_steps_is_invalid_many(cases, data, factor, alone):
    scene, result, edited, kind = _edit(cases, data, factor)
    assert not _checked(scene, result, edited, alone).valid
