"""Appendices I and II as printed: Taha's passes step by step, Tables I-III, fig. A3, the Taha report."""

import math

import numpy as np
import pandas as pd
import pytest

from experiments.appendix import FIG_A3, n_range, table_iii, taha_outcomes, taha_summary, taha_trace
from experiments.run import main
from starplanner.star.orientation import star_parameters
from starplanner.star.shortest import TAHA_VARIANTS, taha


def _random_matrix(rng, K, density):
    xy = rng.uniform(0, 10, (K, 2))
    M = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1))
    blocked = np.triu(rng.uniform(size=(K, K)) > density, 1)
    M[blocked | blocked.T] = np.inf
    return M


@pytest.mark.parametrize("variant", TAHA_VARIANTS)
def test_trace_ends_where_taha_does(variant):
    rng = np.random.default_rng(7)
    for _ in range(150):
        K = int(rng.integers(2, 14))
        M = _random_matrix(rng, K, rng.uniform(0.2, 0.9))
        t, trace = taha(M, variant), taha_trace(M, variant)
        assert trace.result == t
        # one step per node after the start, sweep after sweep; the last step's labels are taha's final labels
        nodes = [s.node for s in trace.steps]
        assert len(nodes) % (K - 1) == 0 and nodes == list(range(1, K)) * (len(nodes) // (K - 1))
        assert variant == "exact" or len(nodes) == K - 1  # the paper's variants make one sweep
        last = trace.steps[-1]
        assert list(last.pred) == [p for _, p in t.labels]
        np.testing.assert_array_equal(last.u, [u for u, _ in t.labels])
        for s in trace.steps:  # only a triggered backward pass relabels, and only nodes it visited
            assert set(s.relabelled) <= set(s.backward)


def test_trace_records_the_backward_pass_as_printed():
    # 4 points on a line 0-1-2-3 plus a shortcut 0-3: point 4 (index 3) relabels 3 and 2 and stops at 2
    M = np.full((5, 5), np.inf)
    np.fill_diagonal(M, 0.0)
    for i, j, w in ((0, 1, 1.0), (1, 2, 5.0), (2, 3, 1.0), (0, 3, 1.0), (1, 3, 9.0), (3, 4, 1.0)):
        M[i, j] = M[j, i] = w
    step = taha_trace(M, "paper").after(3)
    assert step.backward == (2, 1) and step.relabelled == (2,)
    assert step.pred[2] == 3 and step.u[2] == 2.0


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    d = tmp_path_factory.mktemp("tables")
    assert main(["tables", "--out", str(d)]) == 0
    return d


def test_tables_i_and_ii_match_the_paper_row_by_row(tables):
    t1 = pd.read_csv(tables / "table1.csv")
    t2 = pd.read_csv(tables / "table2.csv")
    assert list(t1.columns) == ["vertex", "paper_u", "paper_label", "computed_u", "computed_label"]
    assert t1["vertex"].tolist() == list(range(1, 9)) and t2["vertex"].tolist() == list(range(1, 10))
    assert t1["computed_label"].tolist() == [0, 1, 1, 3, 4, 5, 6, 7]  # Table I as printed
    assert t2["computed_label"].tolist() == [0, 1, 1, 3, 4, 7, 8, 9, 1]  # Table II as printed
    for t in (t1, t2):
        assert (t["paper_label"] == t["computed_label"]).all()
        assert (t["paper_u"] == t["computed_u"]).all()
    assert "relabelled 8, 7, 6" in (tables / "table2.md").read_text()


def test_table_iii_numbers(tables):
    t3 = pd.read_csv(tables / "table3.csv")
    assert t3["n"].tolist() == [0, 1, 2, 3]
    np.testing.assert_allclose(t3["alpha_n_deg"], [45, 112.5, 146.25, 163.125])
    np.testing.assert_allclose(t3["r_min_m"], [1 / math.tan(math.radians(a / 2)) for a in (45, 112.5, 146.25,
                                                                                            163.125)])
    assert (t3["star_parameters: n at d_min in range"] == t3["n"]).all()
    np.testing.assert_allclose(t3["star_parameters: alpha_deg"], t3["alpha_n_deg"])


def test_n_ranges_tile_the_d_min_axis_as_eq_8_picks_them():
    ti, tp = math.radians(FIG_A3["theta_i"]), math.radians(FIG_A3["theta_path"])
    beta = math.radians(135)
    for n in range(5):
        lo, hi = n_range(beta, 1.0, n)
        assert lo == pytest.approx(1 / math.tan((math.pi - beta / 2**n) / 2))  # r_min of alpha_n (eq. 9)
        for d in (lo * (1 + 1e-9), lo * 1.01, min(hi, 10 * lo) * (1 - 1e-6)):
            assert star_parameters(ti, tp, d, 1.0).n == n
        if n:
            assert n_range(beta, 1.0, n - 1)[0] == pytest.approx(hi)
    assert len(table_iii(ti, tp, 1.0)) == 4


def test_fig_a3_runs_and_draws_n_1_and_2(tmp_path):
    assert main(["figA3", "--out", str(tmp_path)]) == 0
    df = pd.read_csv(tmp_path / "figA3_maneuvers.csv")
    assert df["n"].tolist() == [1, 2] and df["arcs"].tolist() == [2, 4]
    np.testing.assert_allclose(df["alpha_n_deg"], [112.5, 146.25])
    assert (df["d_min_m"] >= df["d_min from_m"]).all() and (df["d_min_m"] < df["d_min below_m"]).all()
    assert (tmp_path / "figA3.png").stat().st_size > 5000


def test_taha_report_counts_add_up():
    df = taha_outcomes(range(12))
    s = taha_summary(df).set_index("method")
    solvable = int(np.isfinite(df["shortest_m"]).sum())
    assert (s["exact"] + s["longer"] + s["none found"] == solvable).all()
    assert s.loc["Dijkstra", "exact"] == solvable  # Dijkstra against the Bellman-Ford reference


def test_d_min_paper_measures_to_the_real_obstacles_and_walls():
    import shapely

    from starplanner.scene import Pose, Scene, Vehicle
    from starplanner.star.orientation import d_min_paper

    s = Scene.build("t", (0, 0, 10, 10), (shapely.box(6, 4, 8, 6),), Vehicle(0.6, 0.4, 1.0), Pose(3, 5, 0),
                    Pose(9, 9, 0))
    assert d_min_paper((3, 5), s) == pytest.approx(3.0)  # the wall x = 0 and the box x = 6 are both 3 away
    assert d_min_paper((5, 5), s) == pytest.approx(1.0)  # the box
    assert d_min_paper((5, 0.5), s) == pytest.approx(0.5)  # the wall
    assert d_min_paper((7, 5), s) == 0.0 and d_min_paper((11, 5), s) == 0.0


def test_fig9_scene_is_what_its_documented_search_finds():
    from experiments import fig9_scene
    from starplanner import get_planner, load_scene
    from starplanner.star.orientation import d_min_paper

    stored = load_scene(fig9_scene.PATH)
    cx = fig9_scene.search(3.5, 3.75)
    np.testing.assert_allclose(np.asarray(stored.obstacles[0].exterior.coords),
                               np.asarray(fig9_scene.scene(cx).obstacles[0].exterior.coords), atol=1e-6)
    assert stored.bounds == fig9_scene.BOUNDS and stored.note == fig9_scene.NOTE
    assert fig9_scene.acceptable(stored)  # offset inside the workspace, Star at the start, geodesic at the goal
    assert fig9_scene.theta_path_deg(stored) == pytest.approx(109.544, abs=1e-4)
    st = get_planner("star-paper").plan(stored).artefacts["star"].start.star
    dp = d_min_paper((2, 2), stored)
    assert dp == pytest.approx(0.82, abs=1e-9)
    assert star_parameters(st.theta_i, st.theta_path, dp, 1.0).n == 2  # n = 2 under the paper's own d_min


@pytest.mark.slow
def test_fig9_search_keeps_the_stored_combination():
    from experiments import fig9_scene

    try:
        combo, cx = fig9_scene.choose()
    finally:
        fig9_scene.W, fig9_scene.H, fig9_scene.ROT, fig9_scene.CY = fig9_scene.CHOSEN
    assert combo == fig9_scene.CHOSEN and cx == pytest.approx(3.596778, abs=1e-6)
