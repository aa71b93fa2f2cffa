"""The batched motion check (starplanner.motion) and the OMPL motion validator built on it.

What must hold: OMPL accepts exactly what the shared validator accepts. So (1) the curve swept is the curve OMPL
interpolates, (2) the check's verdict on a motion is the validator's verdict on the path the planner would return
for it, on random motions in cluttered scenes, a good share of them grazing an obstacle, and (3) no pose the
body really occupies on an accepted motion overlaps an obstacle (an independent dense spot check)."""

import math

import numpy as np
import pytest
import shapely
from conftest import unchecked_scene

from starplanner import get_planner
from starplanner.collision import CollisionChecker, footprint
from starplanner.metrics import validate
from starplanner.motion import MotionCheck
from starplanner.scene import Pose, Scene, Vehicle
from starplanner.steering import motion_path


def cluttered(seed: int, n: int = 14, size: float = 20.0) -> Scene:
    """Random boxes and triangles in a square; the start and goal are placeholders (motions are drawn)."""
    rng = np.random.default_rng(seed)
    obs = []
    for _ in range(n):
        c = rng.uniform(1, size - 1, 2)
        if rng.random() < 0.5:
            w, h = rng.uniform(0.3, 2.5, 2)
            obs.append(shapely.box(c[0] - w / 2, c[1] - h / 2, c[0] + w / 2, c[1] + h / 2))
        else:
            ang = np.sort(rng.uniform(0, 2 * math.pi, 3))
            r = rng.uniform(0.5, 2.0)
            obs.append(shapely.Polygon(np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang)])))
    return unchecked_scene((0, 0, size, size), tuple(obs), Vehicle(1.0, 0.6, 1.0), Pose(0.5, 0.5, 0),
                           Pose(size - 0.5, size - 0.5, 0))


def _with_ends(scene: Scene, a: Pose, b: Pose) -> Scene:
    return unchecked_scene(scene.bounds, scene.obstacles, scene.vehicle, a, b)


def _graze(union, scene: Scene, b: Pose, rng) -> Pose:
    """b moved towards its nearest obstacle so that its footprint ends within about 1e-6 m of touching it,
    on one side or the other (a motion ending there grazes the obstacle)."""
    fp = footprint(scene.vehicle, b)
    if fp.intersects(union):
        return b
    near = min(scene.obstacles, key=fp.distance)
    p, q = shapely.shortest_line(fp, near).coords
    d = math.dist(p, q)
    if d == 0:
        return b
    f = (d + rng.choice([-1e-6, 1e-6, 0.0])) / d
    return Pose(b.x + f * (q[0] - p[0]), b.y + f * (q[1] - p[1]), b.theta)


def motions(scene: Scene, n: int, seed: int):
    rng = np.random.default_rng(seed)
    union = shapely.union_all(scene.obstacles)
    x0, y0, x1, y1 = scene.bounds
    for i in range(n):
        a = Pose(rng.uniform(x0 + 1, x1 - 1), rng.uniform(y0 + 1, y1 - 1), rng.uniform(-math.pi, math.pi))
        d, ang = rng.uniform(0.2, 6.0), rng.uniform(-math.pi, math.pi)
        b = Pose(a.x + d * math.cos(ang), a.y + d * math.sin(ang), rng.uniform(-math.pi, math.pi))
        if i % 3 == 0:
            b = _graze(union, scene, b, rng)
        yield a, b


def _same_verdicts(n_motions: int, scenes: int = 5):
    counts = {"valid": 0, "invalid": 0, "grazing": 0}
    for k in range(scenes):
        scene = cluttered(k)
        checker = CollisionChecker.of(scene)
        for space, symmetric in (("rs", False), ("dubins", False)):
            check = MotionCheck(checker, 1.0, space, symmetric)
            planner = get_planner(f"ompl-rrtstar-{space}")
            for a, b in motions(scene, n_motions // (2 * scenes), seed=100 * k + len(space)):
                verdict = check.check(a, b)
                # the path the planner returns for this motion, through the validator, in a scene whose
                # start and goal are the motion's ends (so nothing but the sweep can fail)
                path = planner._exact([(a.x, a.y, a.theta), (b.x, b.y, b.theta)], 1.0, symmetric)
                ok, problems = validate(path, _with_ends(scene, a, b))
                assert verdict == ok, (space, a, b, problems)
                counts["valid" if ok else "invalid"] += 1
                counts["grazing"] += bool(checker.clearances(np.array([[b.x, b.y, b.theta]]))[0] < 1e-5)
            assert check.stats.refused == 0
    return counts


def test_batched_check_and_validator_agree_on_1000_motions():
    c = _same_verdicts(1000)
    assert min(c["valid"], c["invalid"]) > 100 and c["grazing"] > 50, c


@pytest.mark.soak  # 90 s; the 1000-motion test above checks the same in the default run
def test_batched_check_and_validator_agree_on_10000_motions():
    c = _same_verdicts(10_000, scenes=10)
    assert min(c["valid"], c["invalid"]) > 1000 and c["grazing"] > 500, c


@pytest.mark.parametrize("space,symmetric", [("rs", False), ("dubins", False), ("dubins", True)])
def test_the_swept_curve_is_the_one_ompl_interpolates(space, symmetric):
    """Same length always; the same curve except in Reeds-Shepp ties (two words of equal length, about 1% of
    random pairs), where OMPL's interpolation may follow the other word. That cannot make OMPL accept a
    colliding path: the check sweeps our curve and the planner returns our curve between the same states."""
    from ompl import base as ob

    R = 1.3
    sp = ob.ReedsSheppStateSpace(R) if space == "rs" else ob.DubinsStateSpace(R, symmetric)
    s1, s2, mid = sp.allocState(), sp.allocState(), sp.allocState()
    rng = np.random.default_rng(7)
    differ = 0
    for _ in range(300):
        a = Pose(*rng.uniform(-4, 4, 2), rng.uniform(-math.pi, math.pi))
        b = Pose(*rng.uniform(-4, 4, 2), rng.uniform(-math.pi, math.pi))
        for st, p in ((s1, a), (s2, b)):
            st.setX(p.x)
            st.setY(p.y)
            st.setYaw(p.theta)
        path = motion_path(a, b, R, space, symmetric)
        assert path.length == pytest.approx(sp.distance(s1, s2), rel=1e-9, abs=1e-9)
        gap = 0.0
        for t in (0.2, 0.5, 0.9):
            sp.interpolate(s1, s2, t, mid)
            x, y, th = _pose_at(path, t)
            gap = max(gap, math.hypot(x - mid.getX(), y - mid.getY()), abs(math.remainder(th - mid.getYaw(),
                                                                                            2 * math.pi)))
        differ += gap > 1e-6
    assert differ <= (9 if space == "rs" else 0), differ


@pytest.mark.parametrize("R", [1.0, 1.95])
def test_near_coincident_states_on_the_forward_only_space_as_ompl(R):
    """b a hair behind a: OMPL's forward-only Dubins space drives a forward straight of that length (then snaps to
    b) below 1e-6 R, a full loop above; motion_path does the same, and never drives backwards."""
    from ompl import base as ob

    sp = ob.DubinsStateSpace(R, False)
    s1, s2, mid = sp.allocState(), sp.allocState(), sp.allocState()
    for th in (0.0, 0.7, -2.5):
        for d in (1e-9 * R, 5e-7 * R, 0.99e-6 * R, 1.01e-6 * R, 1e-4 * R):
            a = Pose(5.0, 5.0, th)
            b = Pose(5.0 - d * math.cos(th), 5.0 - d * math.sin(th), th)
            for st, p in ((s1, a), (s2, b)):
                st.setX(p.x)
                st.setY(p.y)
                st.setYaw(p.theta)
            path = motion_path(a, b, R, "dubins", False)
            assert path.length == pytest.approx(sp.distance(s1, s2), rel=1e-6)
            assert all(p.direction == 1 for p in path.primitives)
            if d < 1e-6 * R:
                assert len(path.primitives) == 1 and not path.primitives[0].is_arc
                sp.interpolate(s1, s2, 0.5, mid)  # ahead of a, by d / 2, as our straight
                assert (mid.getX() - a.x) * math.cos(th) + (mid.getY() - a.y) * math.sin(th) == pytest.approx(
                    d / 2, rel=1e-6)
            else:
                assert path.length > 2 * math.pi * R - 1e-9


def _pose_at(path, t):
    s = t * path.length
    for p in path.primitives:
        if s <= p.length + 1e-12:
            return p.pose_at(min(s, p.length))
        s -= p.length
    return path.primitives[-1].pose_at(path.primitives[-1].length)


def test_accepted_motions_pass_a_dense_independent_check():
    scene = cluttered(3)
    union = shapely.union_all(scene.obstacles)
    check = MotionCheck(CollisionChecker.of(scene), 1.0, "rs")
    accepted = 0
    for a, b in motions(scene, 300, seed=5):
        if check.check(a, b):
            accepted += 1
            poses = check.path(a, b).sample(0.01)
            fps = [footprint(scene.vehicle, Pose(*p[:3])) for p in poses]
            # overlap with an interior: the intersection has area (touching is allowed)
            assert max(f.intersection(union).area for f in fps) < 1e-9
    assert accepted > 50


def test_last_valid_fraction_and_state():
    from ompl import base as ob

    scene = unchecked_scene((0, 0, 20, 20), (shapely.box(9, 0, 10, 20),), Vehicle(1.0, 0.6, 1.0),
                            Pose(2, 10, 0), Pose(18, 10, 0))
    check = MotionCheck(CollisionChecker.of(scene), 1.0, "rs")
    ok, frac, last = check.first_invalid(Pose(2, 10, 0), Pose(16, 10, 0))
    # a straight line: the body's front (0.5 m ahead) touches x = 9 when the centre is at 8.5
    assert not ok and frac == pytest.approx(6.5 / 14, abs=2e-3) and last.x == pytest.approx(8.5, abs=2e-3)
    assert check.first_invalid(Pose(2, 10, 0), Pose(7, 10, 0)) == (True, 1.0, Pose(7, 10, 0))
    # the validator class, called as the newer bindings call it
    from starplanner.motion import ompl_validator_class

    space = ob.ReedsSheppStateSpace(1.0)
    b = ob.RealVectorBounds(2)
    b.setLow(0)
    b.setHigh(20)
    space.setBounds(b)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: CollisionChecker.of(scene).pose_valid(Pose(s.getX(), s.getY(),
                                                                                     s.getYaw())))
    si.setup()
    mv = ompl_validator_class()(si, check)
    s1, s2, lv = si.allocState(), si.allocState(), si.allocState()
    for st, (x, y) in ((s1, (2, 10)), (s2, (16, 10))):
        st.setX(x)
        st.setY(y)
        st.setYaw(0.0)
    assert mv.checkMotion(s1, s2) is False
    ok, frac = mv.checkMotionWithLastValid(s1, s2, lv)
    assert not ok and frac == pytest.approx(6.5 / 14, abs=2e-3) and lv.getX() == pytest.approx(8.5, abs=2e-3)
    pair = [lv, 0.0]
    assert mv.checkMotion(s1, s2, pair) is False and pair[1] == pytest.approx(frac)


def test_absurd_motions_are_refused_not_swept():
    # a car 1e6 times smaller than its turning radius (in a world small enough for float64 to resolve it):
    # a radian of turning needs about 14,000 hulls, past the cap of 10,000
    tiny = unchecked_scene((0, 0, 8, 8), (), Vehicle(1e-6, 6e-7, 1.0), Pose(2, 2, 0), Pose(5, 5, 1.0))
    check = MotionCheck(CollisionChecker.of(tiny), 1.0, "rs")
    assert check.check(Pose(2, 2, 0), Pose(5, 5, 1.0)) is False and check.stats.refused == 1
    assert check.check(Pose(2, 2, 0), Pose(5, 2, 0)) is True  # a straight line is one hull


def test_batched_and_per_state_both_solve_with_valid_paths():
    scene = _with_ends(cluttered(1), Pose(0.6, 0.6, 0.0), Pose(19.4, 19.4, 0.0))
    for mc in ("batched", "per-state"):
        # an iteration budget, so a busy machine cannot make the test fail
        r = get_planner("ompl-rrtconnect-rs", motion_check=mc, iterations=20_000).plan(scene, seed=2, time_limit=120)
        assert r.solved, (mc, r.reason)
        assert r.stats["motion_check"] == mc and r.stats["collision_check_s"] > 0
    assert r.stats["margin_m"] > 0  # per-state grows the footprint; batched needs no margin


@pytest.mark.parametrize("name", ["ompl-rrtstar-rs", "ompl-bitstar-rs"])
def test_same_seed_and_iteration_budget_give_the_same_path(name):
    # an anytime planner under a budget that does not depend on the machine's load: same seed, same path and
    # the same improvements (BIT* is stopped and resumed at each)
    from conftest import ROOT

    from starplanner import load_scene

    scene = load_scene(ROOT / "examples" / "example.json")
    runs = [get_planner(name, iterations=400).plan(scene, seed=4, time_limit=60) for _ in range(2)]
    other = get_planner(name, iterations=400).plan(scene, seed=5, time_limit=60)
    assert runs[0].solved, runs[0].reason
    assert runs[0].stats["budget_ended_by"] == "iterations" and runs[0].stats["iterations"] >= 400
    assert runs[0].path == runs[1].path and runs[0].path != other.path
    assert [c for _, c in runs[0].convergence] == [c for _, c in runs[1].convergence]
