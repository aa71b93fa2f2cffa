"""star-paper as printed (Taha on appendix I's numbering, the 2^n-arc rule) and the heading change in place."""

import math

import numpy as np
import pytest
import shapely
from conftest import ROOT, empty_scene

from starplanner import get_planner, load_scene
from starplanner.metrics import evaluate
from starplanner.star.candidates import PASource
from starplanner.star.offset import offset_environment
from starplanner.star.orientation import d_min_many
from starplanner.star.shortest import dijkstra, taha, unreal_distance
from starplanner.star.visibility import paper_graph, visibility_graph
from starplanner.suites.generators import random_scene

# -- Taha's algorithm on appendix I's matrix ---------------------------------------------------------------


def test_unreal_distance_exceeds_every_real_path_and_means_no_path():
    inf = math.inf
    # the target (node 3) is cut off: only blocked pairs lead to it
    M = np.array([[0, 2.0, 5.0, inf], [2.0, 0, 1.0, inf], [5.0, 1.0, 0, inf], [inf, inf, inf, 0]])
    Mu, U = unreal_distance(M)
    assert U == pytest.approx(2 * 4 * 5.0) and U > 3 * 5.0  # longer than any 3-step path of real pairs
    assert Mu[0, 3] == U and Mu[2, 1] == 1.0 and np.all(np.diag(Mu) == 0)
    t = taha(Mu, "paper", U)
    assert math.isfinite(t.labels[3][0])  # u_K got a label, through an unreal pair ...
    assert not t.found and math.isinf(t.length)  # ... which is no path


def _exact_and_taha(scene):
    env = offset_environment(scene, None)  # star-paper keeps every vertex (no mitre limit)
    s, g = (scene.start.x, scene.start.y), (scene.goal.x, scene.goal.y)
    vg = visibility_graph(env, s, g)
    exact = dijkstra(vg.adjacency(), vg.start, vg.goal)
    pg, _ = paper_graph(env, s, g)
    M, U = unreal_distance(pg.matrix())
    return exact, taha(M, "paper", U)


def test_where_taha_as_printed_is_longer_the_artefacts_say_so_and_pa_is_the_shortest():
    s = random_scene(0)
    exact, printed = _exact_and_taha(s)
    assert printed.found and printed.length > exact.length + 1.0  # 2.41 m longer on this scene
    r = get_planner("star-paper").plan(s)
    assert r.solved, r.reason
    art = r.artefacts["star"]
    assert art.pa_source is PASource.TAHA_LONGER and r.source == "taha-longer-than-shortest"
    assert art.pa.length == pytest.approx(exact.length, abs=1e-9)
    assert art.taha_gap == pytest.approx(printed.length - exact.length, abs=1e-9)
    assert any("longer than the shortest" in n for n in art.notes)


def test_where_taha_as_printed_finds_nothing_the_exact_search_takes_over_and_says_so():
    s = random_scene(21)
    exact, printed = _exact_and_taha(s)
    assert exact.found and not printed.found
    r = get_planner("star-paper").plan(s)
    assert r.solved, r.reason
    art = r.artefacts["star"]
    assert art.pa_source is PASource.TAHA_FAILED and r.source == "exact-after-taha-failed"
    assert art.pa.length == pytest.approx(exact.length, abs=1e-9) and math.isinf(art.taha_gap)


@pytest.mark.parametrize("name", ["fig9", "three_polygons"])
def test_paper_figures_take_pa_from_taha_in_appendix_i_numbering(name):
    s = load_scene(ROOT / "starplanner" / "suites" / f"{name}.json")
    r = get_planner("star-paper").plan(s)
    art = r.artefacts["star"]
    assert r.solved and art.pa_source is PASource.TAHA and art.taha_gap == pytest.approx(0.0, abs=1e-9)
    g = art.paper_graph
    K = 2 + sum(len(op.polygon.exterior.coords) - 1 for op in art.env.polygons)
    assert len(g.nodes) == K and tuple(g.nodes[0]) == (s.start.x, s.start.y) and tuple(g.nodes[-1]) == (s.goal.x,
                                                                                                          s.goal.y)
    assert art.pa.nodes[0] == 0 and art.pa.nodes[-1] == K - 1  # node 1 and node K in the paper's 1-based terms
    assert np.array_equal(art.pa_points, g.nodes[list(art.pa.nodes)])


def test_star_keeps_the_exact_search():
    r = get_planner("star").plan(random_scene(0))
    assert r.solved and r.source == "exact" and r.artefacts["star"].paper_graph is None


# -- the centring move as the paper describes it ----------------------------------------------------------

def _corridor(x0, theta=0.0):
    # a corridor 3 m wide (x in [8, 11]) running up to the goal; the start at x0 faces across it
    walls = [shapely.box(0, 0, 8, 20), shapely.box(11, 0, 20, 20)]
    return empty_scene(start=(x0, 10, theta), goal=(9.5, 18, math.pi / 2), obstacles=walls)


@pytest.mark.parametrize("side", [1, -1])  # the left wall, the right wall
def test_star_paper_centres_on_the_heading_line_where_d_min_is_largest(side):
    env = offset_environment(_corridor(9.5), None)
    z = env.polygons[0].z  # the walls' offset (eq. 5)
    # facing the wall it is 0.04 m from (d_min: a Star maneuver would need 32 arcs; a turning circle hits the
    # wall): the line across the corridor is the only way to more room, reversing from the wall
    x0 = 9.5 - side * (1.5 - z - 0.04)
    s = _corridor(x0, 0.0 if side < 0 else math.pi)
    assert d_min_many([(x0, 10)], env)[0] == pytest.approx(0.04, abs=1e-9)
    r = get_planner("star-paper").plan(s)
    assert r.solved, r.reason
    art = r.artefacts["star"]
    # the largest d_min on the line y = 10 is in the corridor's middle: 1.5 - z, reached |9.5 - x0| in reverse
    assert art.start.centring == pytest.approx(-abs(9.5 - x0), abs=1e-4)
    assert art.start.star.d_min == pytest.approx(1.5 - z, abs=1e-4)
    assert art.start.star.n == 1 and art.start.star.arcs == 2  # eq. 8 at d_min = 1.5 - z = 0.795 m, beta = 90 deg
    assert "centring move made before the maneuver" in art.notes
    # star's own rule moves by a multiple of R / 2 (the nearest step from which the pipeline succeeds)
    own = get_planner("star").plan(s)
    step = 2 * own.artefacts["star"].start.centring
    assert own.solved and step != 0 and step == pytest.approx(round(step), abs=1e-9)


@pytest.mark.parametrize("side", [1, -1])
def test_star_paper_centres_the_goal_maneuver_on_the_goal_heading_line(side):
    walls = [shapely.box(0, 0, 8, 20), shapely.box(11, 0, 20, 20)]
    z = offset_environment(_corridor(9.5), None).polygons[0].z
    # the goal 0.04 m from a wall, facing away from it: no arrival forward fits there, and no Star maneuver
    x0 = 9.5 - side * (1.5 - z - 0.04)
    s = empty_scene(start=(9.5, 2, math.pi / 2), goal=(x0, 10, 0.0 if side > 0 else math.pi), obstacles=walls)
    r = get_planner("star-paper").plan(s)
    assert r.solved, r.reason
    goal = r.artefacts["star"].goal
    # the maneuver is made in the corridor's middle (d_min = 1.5 - z), then the goal is reached in reverse
    assert goal.kind == "star" and goal.star.d_min == pytest.approx(1.5 - z, abs=1e-4)
    assert goal.centring == pytest.approx(-abs(9.5 - x0), abs=1e-4)
    assert r.path.primitives[-1].direction == -1 and r.path.primitives[-1].length == pytest.approx(abs(9.5 - x0),
                                                                                                  abs=1e-4)


# -- start and goal at one position ----------------------------------------------------------------------

@pytest.mark.parametrize("room", [True, False])
@pytest.mark.parametrize("turn", [math.pi / 2, math.pi])
@pytest.mark.parametrize("name", ["star", "star-paper", "star-reverse"])
def test_heading_change_in_place_ends_exactly_at_the_goal(name, turn, room):
    walls = () if room else (shapely.box(0, 0, 20, 8.7), shapely.box(0, 11.3, 20, 20))  # a 2.6 m corridor
    s = empty_scene(start=(10, 10, 0), goal=(10, 10, turn), obstacles=walls)
    r = get_planner(name).plan(s)
    assert r.solved, r.reason
    st = r.artefacts["star"].start.star
    assert (st.d_min > s.vehicle.turning_radius) == room
    end = r.path.end
    assert math.hypot(end.x - 10, end.y - 10) < 1e-9 and abs(math.remainder(end.theta - turn, 2 * math.pi)) < 1e-9
    assert evaluate(r.path, s).valid
    # the Star maneuver (a straight r_min, then arcs turning by beta in all), then r_min straight back: eqs. 6-9
    assert st.beta == pytest.approx(turn)
    assert r.path.length == pytest.approx(2 * st.r_min + st.beta * s.vehicle.turning_radius)
    assert r.path.cusps == st.arcs + 1


def test_heading_change_in_place_with_no_room_fails_with_a_reason():
    walls = (shapely.box(0, 0, 20, 9.3), shapely.box(0, 10.7, 20, 20))  # 1.4 m: the point is inside the offsets
    r = get_planner("star").plan(empty_scene(start=(10, 10, 0), goal=(10, 10, math.pi / 2), obstacles=walls))
    assert not r.solved and "start and goal coincide" in r.reason
    assert r.artefacts["star"].failure.kind.value == "in-place"


def test_the_study_records_where_pa_came_from():
    from starplanner.study import COLUMNS, RunSpec, execute

    s = random_scene(0)
    spec = RunSpec("star-paper", {}, "random", s.name, s.to_dict(), 0, 10.0)
    assert "pa_source" in COLUMNS and execute(spec)["pa_source"] == "taha-longer-than-shortest"
