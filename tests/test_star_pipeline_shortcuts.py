"""Shortcuts in star's pipeline that must not change its answer: the centring lower bound
(`pipeline._centred_bound`: a combination of centring moves that cannot beat the best PC, or a caller's cutoff, is
not planned) and the
visibility tester's memory and crossing screen (`visibility.SegmentTester.free_one`)."""

import math

import numpy as np
import pytest

from starplanner.registry import get_planner
from starplanner.star import pipeline
from starplanner.suites import suite

# scenes where star's first attempt fails and several centring combinations give a PC
CENTRED = [("random-dense", "dense-1"), ("random-medium", "medium-3"), ("tight", "bay-0.84")]


def _scene(suite_name, name):
    return next(s for s in suite(suite_name) if s.name == name)


@pytest.mark.parametrize("suite_name,name", CENTRED)
def test_the_centring_bound_skips_only_combinations_that_cannot_win(monkeypatch, suite_name, name):
    scene, star = _scene(suite_name, name), get_planner("star")
    planned = []
    plan_from = pipeline._plan_from

    def recording(ctx, q):
        att = plan_from(ctx, q)
        planned.append((q, att.path))
        return att

    monkeypatch.setattr(pipeline, "_plan_from", recording)
    with_bound = star.plan(scene, time_limit=60)
    n_with = len(planned)
    bound = pipeline._centred_bound
    monkeypatch.setattr(pipeline, "_centred_bound", lambda *a: -math.inf)
    planned.clear()
    without = star.plan(scene, time_limit=60)
    # a lower bound of every PC planned from the moves (the moves plus the straight line between their ends)
    for q, path in planned[1:]:
        if path is not None:
            assert path.length >= bound(q.pre, q.scene.start, q.post, q.scene.goal) - 1e-12
    assert with_bound.solved and without.solved
    assert with_bound.path == without.path  # the same PC, primitive for primitive
    assert n_with < len(planned)  # and fewer combinations planned


@pytest.mark.parametrize("suite_name,name", CENTRED)
def test_a_cutoff_plans_fewer_combinations_and_loses_only_pcs_no_shorter_than_it(monkeypatch, suite_name, name):
    # star-plus's safety phase holds a path already: star's centring combinations that cannot give a PC shorter
    # than its cost are not planned; the answer is star's own where star's is shorter, else no shorter than it
    from starplanner.star.pipeline import StarSettings

    scene = _scene(suite_name, name)
    planned = []
    plan_from = pipeline._plan_from

    def counting(ctx, q):
        planned.append(q)
        return plan_from(ctx, q)

    monkeypatch.setattr(pipeline, "_plan_from", counting)
    full = pipeline.plan_pipeline(scene, StarSettings())
    n_full = len(planned)
    length = full.path.length
    for cutoff, same in ((length * 1.5, True), (length + 1e-9, True), (length, False), (0.9 * length, False)):
        planned.clear()
        cut = pipeline.plan_pipeline(scene, StarSettings(), cutoff=cutoff)
        assert len(planned) <= n_full
        if same:  # star's own PC is shorter than the cutoff: found as without it
            assert cut.path == full.path
        else:  # star's PC reaches the cutoff: nothing shorter than the cutoff was lost
            assert cut.path is None or cut.path.length >= cutoff
    assert len(planned) < n_full  # the tightest cutoff plans fewer combinations


def test_the_visibility_tester_remembers_its_verdicts():
    from starplanner.star.candidates import CornerSource
    from starplanner.star.offset import offset_environment

    scene = suite("hard-clutter")[0]
    tester = CornerSource(offset_environment(scene, 2.0), True).tester
    xy = CornerSource(offset_environment(scene, 2.0), True).corners.xy
    rng = np.random.default_rng(9)
    i, j = rng.integers(0, len(xy), (2, 400))
    first = [tester.free_one(xy[a], xy[b]) for a, b in zip(i, j, strict=True)]
    assert first == [bool(tester.free(xy[a], xy[b])[0]) for a, b in zip(i, j, strict=True)]
    assert len(tester._seen) == len({(a, b) for a, b in zip(i, j, strict=True)})
    calls = []
    tester.free = lambda a, b: calls.append(1)  # asked again: answered from memory, shapely not called
    assert [tester.free_one(xy[a], xy[b]) for a, b in zip(i, j, strict=True)] == first and not calls


def test_the_disk_clearance_memory_forgets_without_losing_a_verdict(monkeypatch):
    """Past its cap the disk clearance's memory is cleared before a call looks anything up, so a call that mixes
    remembered and new primitives still gets every verdict (it once raised KeyError there)."""
    from starplanner.path import Primitive
    from starplanner.scene import Pose
    from starplanner.star import clearance

    scene = suite("hard-clutter")[0]
    dc = clearance.DiskClearance(scene, 0.5)
    monkeypatch.setattr(clearance, "MAX_REMEMBERED", 2)
    p1, p2, p3, p4 = (Primitive(Pose(x, 2.0, 0.0), 1.0) for x in (2.0, 3.0, 4.0, 5.0))
    fresh = clearance.DiskClearance(scene, 0.5)
    for call in ([p1], [p2], [p1, p3], [p1, p4], [p3, p2, p1]):
        assert dc.first_violation(call) == fresh.first_violation(call)
        fresh._seen.clear()
        assert len(dc._seen) <= 3
