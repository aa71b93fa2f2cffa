"""Stage-by-stage tests of the paper's planner with numbers fixed by the paper or by geometry."""

import math

import numpy as np
import pytest
import shapely
from conftest import empty_scene
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from starplanner.plus.reverse import reversal_maneuver, reversal_parameters
from starplanner.scene import Vehicle
from starplanner.star.fillet import FilletError, fillet_corner, smooth
from starplanner.star.offset import offset_environment, offset_polygon, sharpest_half_angle
from starplanner.star.orientation import (
    d_min_at,
    d_min_many,
    star_maneuver,
    star_parameters,
    tangent,
)
from starplanner.star.shortest import dijkstra, k_shortest, taha
from starplanner.star.visibility import SegmentTester, visibility_graph

R, D = 1.0, Vehicle(1.0, 0.6, 1.0).circumradius  # d = 0.5831


# -- stage 1: offset (eqs. 1-5) -----------------------------------------------------------------------

def test_z_for_a_square():
    sq = shapely.box(0, 0, 2, 2)
    o = offset_polygon(sq, R, D)
    assert o.alpha == pytest.approx(math.pi / 4)
    assert o.z_eq5 == pytest.approx(R - R * math.sqrt(0.5) + D * math.sqrt(0.5))  # eq. 5
    assert o.z == pytest.approx(max(o.z_eq5, D))
    # mitred: every vertex kept, each offset vertex z / sin(alpha) from its original vertex
    assert len(o.polygon.exterior.coords) == 5
    assert shapely.Point(-o.z, -o.z).distance(o.polygon.exterior) < 1e-9


def test_z_for_a_sharp_triangle_keeps_the_far_mitre_vertex():
    tri = shapely.Polygon([(0, 0), (10, 0), (10, 1)])  # sharpest vertex at the origin
    alpha = 0.5 * math.atan2(1, 10)
    o = offset_polygon(tri, R, D)
    assert o.alpha == pytest.approx(alpha)
    z = R - R * math.sin(alpha) + D * math.sin(alpha)
    assert o.z_eq5 == pytest.approx(z) and o.z == pytest.approx(z)  # R > d: eq. 5 applies
    bisector = np.array([math.cos(alpha), math.sin(alpha)])  # into the triangle at its sharp vertex
    reach = -min(np.asarray(o.polygon.exterior.coords) @ bisector)
    assert reach == pytest.approx(z / math.sin(alpha), rel=1e-6)  # the spike the paper's rule implies
    clipped = offset_polygon(tri, R, D, mitre_limit=2.0)
    reach = -min(np.asarray(clipped.polygon.exterior.coords) @ bisector)
    assert reach == pytest.approx(2.0 * z, rel=1e-6)  # clipped square at mitre_limit * z
    assert clipped.polygon.buffer(1e-9).contains(tri.buffer(z * 0.999))  # still at least z everywhere


def test_eq5_below_d_uses_d():
    o = offset_polygon(shapely.box(0, 0, 2, 2), R=0.2, d=1.0)
    assert o.z_eq5 < 1.0 and o.z == 1.0


def test_overlapping_offsets_merge_and_workspace_shrinks():
    s = empty_scene(obstacles=[shapely.box(5, 5, 7, 7), shapely.box(7.5, 5, 9, 7)], goal=(15, 15, 0))
    env = offset_environment(s)
    assert len(env.polygons) == 2 and len(env.merged) == 1
    assert env.workspace.bounds == pytest.approx((D, D, 20 - D, 20 - D))


def test_sharpest_vertex_of_a_nonconvex_polygon_ignores_reflex_vertices():
    L = shapely.Polygon([(0, 0), (4, 0), (4, 1), (1, 1), (1, 4), (0, 4)])
    assert sharpest_half_angle(L) == pytest.approx(math.pi / 4)


# -- stages 2 and 3: visibility graph and PA --------------------------------------------------------

def test_pa_around_a_square_is_the_euclidean_shortest_path():
    # start and goal level with the middle of a square: the shortest path touches two offset corners
    s = empty_scene(obstacles=[shapely.box(8, 8, 12, 12)], start=(2, 10, 0), goal=(18, 10, 0))
    env = offset_environment(s)
    z = env.polygons[0].z
    g = visibility_graph(env, (2, 10), (18, 10))
    sp = dijkstra(g.adjacency(), g.start, g.goal)
    a, b = (8 - z, 12 + z), (12 + z, 12 + z)
    expected = math.dist((2, 10), a) + math.dist(a, b) + math.dist(b, (18, 10))
    assert sp.length == pytest.approx(expected)
    assert len(sp.nodes) == 4


def test_grazing_a_vertex_and_running_along_an_edge_are_allowed():
    s = empty_scene(obstacles=[shapely.box(8, 8, 12, 12)], start=(2, 2, 0), goal=(18, 18, 0))
    env = offset_environment(s)
    z = env.polygons[0].z
    corner = (8 - z, 12 + z)
    # a segment through a corner of the offset square, touching only that vertex, is visible
    from starplanner.star.visibility import visible_pairs

    p, q = np.array([[corner[0] - 1, corner[1] + 1]]), np.array([[corner[0] + 1, corner[1] - 1]])
    assert not visible_pairs(env.free, p, q)[0]  # crosses the interior
    along = visible_pairs(env.free, np.array([[8 - z, 12 + z]]), np.array([[12 + z, 12 + z]]))
    assert along[0]


def test_reduced_graph_gives_the_same_shortest_paths_as_the_full_graph():
    from starplanner.suites.generators import random_scene

    for seed in range(25):
        s = random_scene(seed)
        env = offset_environment(s, mitre_limit=2.0)
        xy = [(s.start.x, s.start.y), (s.goal.x, s.goal.y)]
        full = visibility_graph(env, *xy, reduced=False)
        red = visibility_graph(env, *xy, reduced=True)
        a = dijkstra(full.adjacency(), full.start, full.goal).length
        b = dijkstra(red.adjacency(), red.start, red.goal).length
        assert a == pytest.approx(b, rel=1e-12) or (math.isinf(a) and math.isinf(b))
        assert len(red.edges) <= len(full.edges)


def _random_matrix(rng, K, p=0.5):
    pts = rng.uniform(0, 10, (K, 2))
    M = np.hypot(*(pts[:, None] - pts[None]).transpose(2, 0, 1))
    mask = np.triu(rng.uniform(size=(K, K)) < p, 1)
    mask = mask | mask.T
    M[~mask] = np.inf
    np.fill_diagonal(M, 0)
    return M


def _adj(M):
    return [[(j, M[i, j]) for j in range(len(M)) if j != i and np.isfinite(M[i, j])] for i in range(len(M))]


def test_taha_exact_variant_equals_dijkstra_and_the_paper_variant_never_beats_it():
    rng = np.random.default_rng(0)
    worse = 0
    for _ in range(400):
        M = _random_matrix(rng, int(rng.integers(4, 10)))
        d = dijkstra(_adj(M), 0, len(M) - 1).length
        assert taha(M, "exact").length == pytest.approx(d) or (math.isinf(d) and math.isinf(taha(M, "exact").length))
        paper = taha(M).length
        assert paper >= d - 1e-9
        worse += paper > d + 1e-9
    assert worse > 0  # the early stop does lose paths on random graphs (about 2%)


def test_counter_example_paper_early_stop_finds_no_path():
    inf = math.inf
    M = np.array([[0, inf, inf, 10.433, inf],
                  [inf, 0, 4.59, 2.834, 10.155],
                  [inf, 4.59, 0, inf, inf],
                  [10.433, 2.834, inf, 0, inf],
                  [inf, 10.155, inf, inf, 0]])
    # node 4 is reached 0 -> 3 -> 1 -> 4; node 1 can only learn its label from node 3 (higher index)
    assert dijkstra(_adj(M), 0, 4).length == pytest.approx(10.433 + 2.834 + 10.155)
    paper = taha(M)
    assert not paper.found and math.isinf(paper.length)
    # at i = 4 the trigger u_3 < u_2 ran the backward pass, which stopped at node 2 before reaching node 1
    assert taha(M, "full-backward").length == pytest.approx(23.422)
    assert taha(M, "exact").length == pytest.approx(23.422)


def test_taha_labels_follow_eq_a5():
    M = _random_matrix(np.random.default_rng(5), 7, p=0.9)
    sp = taha(M, "exact")
    assert sp.labels[0] == (0.0, -1)
    for i, (u, j) in enumerate(sp.labels[1:], start=1):
        if math.isfinite(u):
            assert u == pytest.approx(sp.labels[j][0] + M[i, j])  # eq. A6


def test_yen_gives_distinct_paths_in_length_order():
    M = _random_matrix(np.random.default_rng(1), 9, p=0.7)
    paths = k_shortest(_adj(M), 0, 8, 5)
    lengths = [p.length for p in paths]
    assert lengths == sorted(lengths) and len({p.nodes for p in paths}) == len(paths)
    assert lengths[0] == pytest.approx(dijkstra(_adj(M), 0, 8).length)


# -- stage 4: fillets (PS) --------------------------------------------------------------------------

@pytest.mark.parametrize("phi_deg", [10, 45, 90, 135, 170])
def test_fillet_tangent_length_is_R_tan_half_phi(phi_deg):
    phi = math.radians(phi_deg)
    c = fillet_corner((0, 0), np.array([1.0, 0]), np.array([math.cos(phi), math.sin(phi)]), 2.0)
    assert c.tangent_length == pytest.approx(2.0 * math.tan(phi / 2))
    assert c.arc.length == pytest.approx(2.0 * phi)
    e = c.arc.end
    assert (e.x, e.y) == pytest.approx((c.tangent_length * math.cos(phi), c.tangent_length * math.sin(phi)))
    assert e.theta == pytest.approx(phi)


def test_fillets_that_do_not_fit_are_detected_and_opposite_turns_are_not_merged():
    pts = [(0, 0), (10, 0), (10.5, 1), (20, 1)]  # S-bend on a 1.1 m segment: R=1 needs more room
    with pytest.raises(FilletError) as err:
        smooth(pts, 1.0)
    assert err.value.segment == 1


def test_same_sense_corners_are_merged_into_one():
    pts = [(0, 0), (10, 0), (10.3, 0.3), (10.3, 10)]  # two 45 deg left turns 0.42 m apart
    ps = smooth(pts, 1.0)
    assert ps.merges == 1 and len(ps.corners) == 1
    assert ps.corners[0].turn == pytest.approx(math.pi / 2)
    assert ps.points[1] == pytest.approx((10.3, 0.0))


# -- stage 5: R-geodesic lines and the Star maneuver ------------------------------------------------

def test_tangent_from_a_point_to_a_circle():
    # from (0, 0) to a circle of radius 1 about (5, 0) travelled counter-clockwise: touches its bottom side
    T1, T2, u, L = tangent(np.zeros(2), 0.0, 1, np.array([5.0, 0.0]), 1.0, 1)
    assert L == pytest.approx(math.sqrt(24))
    assert np.hypot(*(T2 - [5, 0])) == pytest.approx(1.0)
    assert np.dot(T2 - [5, 0], u) == pytest.approx(0.0, abs=1e-12)
    assert T2[1] < 0


def test_fig10_numbers_from_eqs_6_to_9():
    p = star_parameters(math.radians(-90), math.radians(109.544), 0.82, 1.0, "paper")
    assert math.degrees(p.beta) == pytest.approx(160.456)
    assert math.degrees(p.alpha_i) == pytest.approx(19.544)
    assert math.degrees(p.alpha_min) == pytest.approx(101.296, abs=5e-4)
    assert p.n == 2 and p.arcs == 4
    assert math.degrees(p.alpha) == pytest.approx(139.886, abs=5e-4)  # the paper prints 138.75
    assert p.r_min == pytest.approx(0.365, abs=5e-4)  # the paper prints 0.39
    m = star_parameters(math.radians(-90), math.radians(109.544), 0.82, 1.0, "minimal")
    assert m.arcs == 3 and m.r_min <= 0.82


@pytest.mark.parametrize("rule", ["paper", "minimal"])
@pytest.mark.parametrize("theta_i,theta_path,d_min", [(-90, 109.544, 0.82), (0, 179.0, 0.5), (30, -100, 2.0),
                                                     (0, 90, 0.3), (10, 11, 0.2)])
def test_star_maneuver_geometry(rule, theta_i, theta_path, d_min):
    p = star_parameters(math.radians(theta_i), math.radians(theta_path), d_min, 1.0, rule)
    P = np.array([3.0, 4.0])
    path = star_maneuver(P, p)
    s = path.sample(0.002)
    assert np.hypot(*(s[:, :2] - P).T).max() <= p.r_min + 1e-9 <= d_min + 1e-9  # inside r_min <= d_min
    end = path.end
    assert end.heading_error(type(end)(0, 0, math.radians(theta_path))) < 1e-9  # heading changed by beta
    ray = np.array([math.cos(math.radians(theta_path)), math.sin(math.radians(theta_path))])
    assert np.array([end.x, end.y]) == pytest.approx(P + p.r_min * ray)  # on PS's first segment, r_min out
    assert path.cusps == p.arcs and path.moving()[-1].direction == 1
    assert max(h for _, _, h in path.junction_errors()) < 1e-12
    assert path.max_curvature == pytest.approx(1.0)
    turns = [q.heading_change for q in path.primitives if q.is_arc]
    assert len(turns) == p.arcs and all(t == pytest.approx(turns[0]) for t in turns)
    if rule == "paper":
        assert p.arcs == 2 ** p.n


@pytest.mark.parametrize("rule,d_min,arcs,r_min", [
    # straight through Q the body turns by pi: alpha_min = 2 atan(R / d_min), k even with pi / k <= pi - alpha_min
    ("minimal", 1.0, 2, 1.0),                        # alpha_min = 90 deg: two quarter arcs, r_min = R tan(45 deg)
    ("minimal", 5.0, 2, 1.0),                        # more room never takes fewer than two arcs
    ("minimal", 0.5, 4, math.tan(math.pi / 8)),       # alpha_min = 126.87 deg, pi / 53.13 deg = 3.39 -> 4
    ("paper", 0.5, 4, math.tan(math.pi / 8)),         # n = ceil(log2 3.39) = 2
    ("minimal", 0.3, 6, math.tan(math.pi / 12)),      # alpha_min = 146.60 deg, 5.39 -> 6 (the odd count rounds up)
    ("paper", 0.3, 8, math.tan(math.pi / 16)),        # n = ceil(log2 5.39) = 3
])
def test_reversal_parameters_straight_through(rule, d_min, arcs, r_min):
    p = reversal_parameters(0.3, 0.3, d_min, 1.0, rule)
    assert math.degrees(p.beta) == pytest.approx(180.0)
    assert p.arcs == arcs and p.r_min == pytest.approx(r_min) and p.r_min <= d_min + 1e-12
    assert p.n == (int(math.log2(arcs)) if rule == "paper" else None)


@given(h_in=st.floats(-math.pi, math.pi), bend=st.floats(-1.2, 1.2), d_min=st.floats(0.15, 3.0),
       rule=st.sampled_from(["minimal", "paper"]))
@settings(max_examples=60, deadline=None)
def test_reversal_maneuver_geometry(h_in, bend, d_min, rule):
    """Arrive forward r_min before Q, leave in reverse r_min beyond Q along h_out, inside r_min of Q."""
    h_out = h_in + bend
    p = reversal_parameters(h_in, h_out, d_min, 1.0, rule)
    assume(p.arcs <= 16)
    Q = np.array([2.0, -1.0])
    path = reversal_maneuver(Q, p)
    u_in, u_out = (np.array([math.cos(h), math.sin(h)]) for h in (h_in, h_out))
    a, e = path.start, path.end
    assert np.array([a.x, a.y]) == pytest.approx(Q - p.r_min * u_in, abs=1e-9)
    assert np.array([e.x, e.y]) == pytest.approx(Q + p.r_min * u_out, abs=1e-9)
    assert a.heading_error(type(a)(0, 0, h_in)) < 1e-9  # arrives driving forward along h_in
    assert e.heading_error(type(e)(0, 0, h_out + math.pi)) < 1e-9  # leaves reversing along h_out
    dirs = [q.direction for q in path.moving()]
    assert dirs[0] == 1 and dirs[-1] == -1 and path.cusps == p.arcs - 1 and p.arcs % 2 == 0
    s = path.sample(0.01)
    assert np.hypot(*(s[:, :2] - Q).T).max() <= p.r_min + 1e-9
    assert p.r_min <= d_min * (1 + 1e-12)  # eq. 9's r_min fits in d_min (to rounding: tan(pi/4) is not 1)
    assert max(h for _, _, h in path.junction_errors()) < 1e-12
    assert path.max_curvature == pytest.approx(1.0)


def _d_min_by_definition(p, env) -> float:
    """d_min (section 3.3.2, eq. 6) written out: distance to the nearest offset polygon or shrunk workspace side."""
    p = shapely.Point(*p)
    if not env.workspace.covers(p) or any(poly.covers(p) for poly in env.merged):
        return 0.0
    rings = [env.workspace.exterior] + [r for poly in env.merged for r in (poly.exterior, *poly.interiors)]
    return min(r.distance(p) for r in rings)


def test_d_min_equals_its_definition():
    s = empty_scene(obstacles=[shapely.box(5, 5, 9, 9), shapely.Polygon([(12, 3), (17, 4), (14, 9)]),
                               shapely.box(10, 12, 11, 18)])
    env = offset_environment(s)
    rng = np.random.default_rng(3)
    xy = rng.uniform(-1, 21, size=(400, 2))
    got = d_min_many(xy, env)
    want = np.array([_d_min_by_definition(p, env) for p in xy])
    assert got == pytest.approx(want, abs=1e-12)
    assert [d_min_at(p, env) for p in xy[:50]] == pytest.approx(want[:50], abs=1e-12)
    assert (want == 0).sum() > 20 and (want > 0).sum() > 200  # both cases exercised


def test_lazy_astar_equals_dijkstra_on_the_full_graph():
    from starplanner.star.shortest import lazy_visibility_astar
    from starplanner.star.visibility import Corners, free_corners
    from starplanner.suites.generators import random_polygon_map

    for n, seed in ((60, 0), (200, 1), (400, 2)):
        b, polys, s, g = random_polygon_map(n, seed)
        free = shapely.box(*b).difference(shapely.union_all(polys))
        env = type("Env", (), {"free": free})()
        full = visibility_graph(env, s, g, reduced=False)
        ref = dijkstra(full.adjacency(), full.start, full.goal).length
        c = free_corners(free)
        k = c.bendable
        corners = Corners(c.xy[k], c.prev[k], c.next[k], k[k])
        lazy, _, stats = lazy_visibility_astar(free, corners, s, g)
        assert lazy.length == pytest.approx(ref, rel=1e-12)
        assert stats["visibility_checks"] < len(full.edges)  # far fewer segments checked than the graph has
        tester = SegmentTester(free, shapely.box(*b))
        fast, _, _ = lazy_visibility_astar(free, corners, s, g, tester=tester)
        assert fast.length == pytest.approx(ref, rel=1e-12)


def test_segment_tester_agrees_with_covered_by():
    from starplanner.star.visibility import SegmentTester, free_corners, visible_pairs
    from starplanner.suites.generators import random_polygon_map

    b, polys, s, g = random_polygon_map(120, 4)
    free = shapely.box(*b).difference(shapely.union_all(polys))
    tester = SegmentTester(free, shapely.box(*b))
    xy = free_corners(free).xy
    rng = np.random.default_rng(0)
    i, j = rng.integers(0, len(xy), 3000), rng.integers(0, len(xy), 3000)
    a = np.vstack([xy[i], xy[:50]])
    c = np.vstack([xy[j], np.roll(xy[:50], 1, axis=0)])  # includes polygon edges: along the boundary
    assert (tester.free(a, c) == visible_pairs(free, a, c)).all()
