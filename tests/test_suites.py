"""The scene suites: headline scenes need planning, `direct` holds the rest, the hard and held-out families are
solvable and kept apart, the tightest parallel slot, and `python -m experiments.run suites`."""

import csv
import io
import math

import pytest
import shapely

from experiments.run import main as run_main
from experiments.suites_cmd import COLUMNS
from starplanner.collision import CollisionChecker
from starplanner.metrics import validate
from starplanner.scene import Pose, load_scene
from starplanner.suites import hard, heldout, is_headline, suite, suite_names
from starplanner.suites.direct import direct_free
from starplanner.suites.legacy import _narrow_drawn
from starplanner.suites.slot import s_manoeuvre, slot_tolerance
from starplanner.suites.slot_search import manoeuvre_slot, tightest_parallel_slot
from starplanner.suites.vehicles import CAR, SMALL
from starplanner.world import World


@pytest.fixture(scope="module")
def listed():
    """Every listed scene of every suite with its direct-path verdict, computed once."""
    return {name: [(s, direct_free(s)) for s in suite(name)] for name in suite_names()}


def _witnessed():
    out = list(_narrow_drawn())
    for family in hard.FAMILIES:
        out += hard.drawn(family)
    for family in heldout.FAMILIES:
        out += heldout.drawn(family)
    return out


# -- headline scenes need planning; direct holds the others -----------------------------------------------------

def test_every_headline_scene_has_a_colliding_direct_path(listed):
    for name, scenes in listed.items():
        if is_headline(name):
            assert scenes, name
            free = [s.name for s, f in scenes if f]
            assert not free, (name, free)


def test_the_study_counts_filter_first_then_take_n():
    for name in ("random-sparse", "random-medium", "random-dense", "nonconvex"):
        scenes = suite(name, 5)  # beyond the listed window where needed: the generator draws on
        assert len(scenes) == 5 and not any(direct_free(s) for s in scenes)
        listed_names = [s.name for s in suite(name)]
        assert [s.name for s in suite(name, 3)] == listed_names[:3]
    assert suite("narrow", 0) == [] and len(suite("bench-mr", 0)) == len(suite("bench-mr"))


def test_direct_holds_only_free_scenes_and_is_reported_apart(listed):
    direct = listed["direct"]
    assert len(direct) >= 10 and all(f for _, f in direct)
    assert not is_headline("direct") and all(is_headline(n) for n in suite_names() if n != "direct")
    names = {s.name for s, _ in direct}
    headline = {s.name for n, scenes in listed.items() if n != "direct" for s, _ in scenes}
    assert not names & headline  # each free scene is listed once, apart
    assert {"dense-0", "open-0", "open-1", "perpendicular-in"} <= names
    assert all("from suite" in s.note for s, _ in direct)


def test_tight_no_longer_repeats_dense_0_and_old_names_are_kept():
    assert [s.name for s in suite("tight")] == ["bay-0.84", "bay-0.84-out", "parallel-2.2"]
    assert [s.name for s in suite("narrow")] == ["narrow-3m", "narrow-2m", "narrow-1.4m", "narrow-1m", "narrow-0.8m",
                                                 "narrow-0.7m"]
    assert len(suite("reverse")) == 12 and [s.name for s in suite("paper")] == ["fig9", "three-polygons"]


def test_narrow_starts_and_goals_are_off_the_gaps_axis():
    for s in suite("narrow"):
        assert abs(s.start.y - 6.0) >= 3.0 and abs(s.goal.y - 6.0) >= 3.0  # the gap is centred on y = 6
        assert min(abs(math.sin(s.start.theta)), abs(math.sin(s.goal.theta))) > math.sin(math.radians(30))


def test_enough_hard_scenes_and_both_vehicles(listed):
    hard_names = [n for n in suite_names() if n.startswith("hard-")]
    assert set(hard_names) >= {"hard-gaps", "hard-diagonal", "hard-bays", "hard-parallel", "hard-deadends",
                               "hard-forward", "hard-racks", "hard-clutter"}
    assert sum(len(listed[n]) for n in [*hard_names, "narrow"]) >= 40
    assert sum(len(listed[n]) for n in suite_names() if n.startswith("heldout-")) >= 20
    for name in ("hard-bays", "hard-parallel"):
        sizes = {(s.vehicle.length, s.vehicle.width) for s, _ in listed[name]}
        assert sizes == {(1.0, 0.6), (4.2, 1.8)}, name
    assert all(not s.vehicle.can_reverse for s, _ in listed["hard-forward"])
    assert all(len(s.obstacles) >= 30 for s, _ in listed["hard-clutter"])
    assert "gap-diag45-small-0.9m" in {s.name for s, _ in listed["hard-diagonal"]}
    names = [s.name for s, _ in listed["hard-parallel"]]
    assert names == [f"parallel-{v}-x{f:g}" for v in ("small", "car") for f in (1.05, 1.1, 1.25, 1.5)]


def test_scene_names_are_unique_in_each_suite_and_notes_say_how(listed):
    for name, scenes in listed.items():
        names = [s.name for s, _ in scenes]
        assert len(names) == len(set(names)), name
        if name.startswith(("hard-", "heldout-")) or name == "narrow":
            assert all(len(s.note) > 40 for s, _ in scenes), name


def test_every_generated_scene_is_solvable_its_witness_passes_the_shared_validator():
    for d in _witnessed():
        ok, problems = validate(d.witness, d.scene)
        assert ok, (d.scene.name, problems)


def test_heldout_seeds_are_disjoint_from_every_hard_seed():
    used = {s for seeds in hard.hard_seeds().values() for s in seeds}
    assert len(used) == sum(len(v) for v in hard.hard_seeds().values())  # no seed reused inside hard either
    assert not used & set(heldout.HELDOUT_SEEDS)
    assert len(set(heldout.HELDOUT_SEEDS)) == len(heldout.HELDOUT_SEEDS)
    drawn = {d.seed for f in heldout.FAMILIES for d in heldout.drawn(f)}
    assert drawn == set(heldout.HELDOUT_SEEDS)  # every held-out scene comes from that one constant


def test_a_seed_fixes_the_scene():
    seed, gen, args, kwargs = hard._SPECS["bays"][5]
    again = gen(seed, *args, **kwargs)
    assert again.scene == hard.drawn("bays")[5].scene
    other = gen(seed + 999_999, *args, **kwargs)
    assert other.scene.start != again.scene.start


# -- the tightest parallel slot ---------------------------------------------------------------------------------

def _slot_world(v, slot, ell):
    D = slot.block_depth
    obstacles = (shapely.box(-60, -1, 60, 0), shapely.box(-60, 0, 0, D), shapely.box(ell, 0, 60, D))
    return CollisionChecker(World((-60, -1, 60, 60), obstacles, v))


@pytest.mark.parametrize("v", [SMALL, CAR], ids=["small", "car"])
def test_tightest_parallel_slot_closed_form_agrees_with_its_exact_search(v):
    closed = tightest_parallel_slot(v)
    assert closed.method == "closed form"
    L, W, R = v.length, v.width, v.turning_radius
    assert closed.length == pytest.approx(L / 2 + math.sqrt(L * L / 4 + 2 * R * W), rel=1e-12)
    tol = slot_tolerance(v)
    # the closed form's own manoeuvre, by the exact sweep's two bisections
    needed, _ = manoeuvre_slot(v, closed.phi, closed.straight)
    assert closed.length - 1e-9 <= needed <= closed.length + tol
    # the search over the family (arc angle, straight) finds nothing shorter, and its best within tolerance
    found = tightest_parallel_slot(v, search=True)
    assert found.method == "search"
    assert closed.length - 1e-9 <= found.length <= closed.length + tol
    assert all(ell >= closed.length - 1e-9 for _, _, ell in found.evaluated)


@pytest.mark.parametrize("v", [SMALL, CAR], ids=["small", "car"])
def test_a_slot_2_percent_shorter_is_infeasible_and_2_percent_longer_feasible(v):
    closed = tightest_parallel_slot(v)
    found = tightest_parallel_slot(v, search=True)
    short, long_ = 0.98 * closed.length, 1.02 * closed.length
    # every manoeuvre the search tried needs more than the short slot
    assert min(ell for _, _, ell in found.evaluated) > short
    # and in the short slot, the best ones, placed as far back as the rear block allows, hit the front block
    checker = _slot_world(v, closed, short)
    yf = closed.curb_gap + v.width / 2
    for phi, straight in ((closed.phi, closed.straight), (found.phi, found.straight)):
        _, x_lo = manoeuvre_slot(v, phi, straight)
        hit = checker.first_collision(s_manoeuvre(v, phi, straight, Pose(x_lo, yf, 0.0)))
        assert hit is not None and hit.what == "obstacle 2", hit
    # the longer slot takes the closed form's manoeuvre, slack split front and back
    path = closed.manoeuvre(x_final=v.length / 2 + 0.01 * closed.length)
    assert _slot_world(v, closed, long_).first_collision(path) is None


def test_hard_parallel_slots_are_the_stated_multiples():
    for s in suite("hard-parallel"):
        factor = float(s.name.rsplit("-x", 1)[1])
        ell = factor * tightest_parallel_slot(s.vehicle).length
        assert f"{ell:.3f} m long = {factor:g} x the tightest slot" in s.note


# -- python -m experiments.run suites ------------------------------------------------------------------------

def test_suites_csv_parses_and_has_the_columns(capsys, listed):
    assert run_main(["suites", "--csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert list(rows[0]) == list(COLUMNS)
    assert {"suite", "scene", "direct_free", "headline", "vehicle", "note"} <= set(COLUMNS)
    assert len(rows) == sum(len(v) for v in listed.values())
    for r in rows:
        assert r["headline"] == ("false" if r["suite"] == "direct" else "true")
        assert r["direct_free"] == ("true" if r["suite"] == "direct" else "false")
    assert any(r["vehicle"] == "4.2 x 1.8 m, R = 4.5, forward only" for r in rows)


def test_suites_export_writes_loadable_scene_files(tmp_path, capsys, listed):
    out = tmp_path / "scenes"
    assert run_main(["suites", "--export", str(out)]) == 0
    assert "headline" in capsys.readouterr().out
    for name, scenes in listed.items():
        for s, _ in scenes:
            assert load_scene(out / name / f"{s.name}.json") == s


def test_suites_bad_arguments_are_one_line_and_exit_2(capsys, tmp_path):
    assert run_main(["suites", "--nope"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--nope" in err
    f = tmp_path / "file"
    f.write_text("x")
    assert run_main(["suites", "--export", str(f)]) == 2
    assert capsys.readouterr().err.count("\n") == 1
