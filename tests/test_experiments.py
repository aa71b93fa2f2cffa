"""The reproduction runner: each experiment's files and the numbers in its tables."""

import math

import pandas as pd
import pytest

from experiments.run import FIGURES, main


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    d = tmp_path_factory.mktemp("figs")
    assert main(["all", "--out", str(d)]) == 0
    return d


@pytest.mark.parametrize("name", FIGURES)
def test_every_figure_is_written_and_non_empty(out, name):
    for ext in ("png", "pdf"):
        assert (out / f"{name}.{ext}").stat().st_size > 5000


def test_fig10_parameters_table(out):
    df = pd.read_csv(out / "fig10_parameters.csv").set_index("quantity")
    eq = df["paper: eqs. 6-9 on printed inputs"].astype(float)
    assert eq["n"] == 2 and eq["arcs"] == 4
    assert eq["alpha"] == pytest.approx(139.886, abs=1e-3)
    assert eq["r_min"] == pytest.approx(0.365, abs=1e-3)
    assert eq["alpha_min"] == pytest.approx(101.296, abs=1e-3)
    measured = df["paper: measured on our scene"].astype(float)
    assert measured["theta_path"] == pytest.approx(109.544, abs=1e-3)
    paper_dmin = df["paper: eqs. 6-9, paper's d_min on our scene"].astype(float)
    assert paper_dmin["d_min"] == pytest.approx(0.82, abs=1e-6) and paper_dmin["n"] == 2  # the paper's d_min
    assert measured["d_min"] == pytest.approx(0.82 - 0.5 * math.hypot(0.6, 0.4), abs=1e-6)  # to the shrunk wall
    assert measured["n"] == 2
    assert measured["alpha"] == pytest.approx(139.886, abs=1e-3)
    printed = df["paper (printed)"].astype(float)
    assert printed["alpha"] == 138.75 and printed["r_min"] == 0.39  # shown as printed, not fitted
    assert df["minimal: eqs. 6-9, paper's d_min on our scene"].astype(float)["arcs"] == 3
    notes = (out / "fig10_parameters.md").read_text()
    assert "138.75" in notes and "139.886" in notes


def test_fig10_panels_differ_at_the_d_mins_drawn(out):
    from experiments.figures.comparisons import fig10_d_mins
    from starplanner.star.orientation import star_parameters

    ti, tp = math.radians(-90), math.radians(109.544)
    d_mins = [d for d, _ in fig10_d_mins(ti, tp, 1.0, 0.82)]
    assert d_mins[0] == 0.82 and len(d_mins) == 2
    for d in d_mins:  # the paper's 2^n arcs against the fewest that fit: never the same maneuver
        paper, minimal = (star_parameters(ti, tp, d, 1.0, rule) for rule in ("paper", "minimal"))
        assert paper.arcs == 2**paper.n and minimal.arcs < paper.arcs
    drawn = pd.read_csv(out / "fig10_drawn.csv")
    shown = drawn[~drawn["why drawn"].str.startswith("not drawn")]
    assert sorted(shown["d_min_m"].unique()) == pytest.approx(sorted(d_mins))
    for _, g in shown.groupby("d_min_m"):
        arcs = g.set_index("rule")["arcs"]
        assert arcs["paper"] != arcs["minimal"]
    assert (shown["min_clearance_on_scene_m"].dropna() > 0).all()  # drawn on the scene: the body stays clear
    planner = drawn[drawn["why drawn"].str.startswith("not drawn")].set_index("rule")["arcs"]
    assert planner["paper"] == planner["minimal"] == 4  # why the planner's own d_min is not drawn


def test_figA2_labels_table(out):
    df = pd.read_csv(out / "figA2_labels.csv")
    assert len(df) == 25 and df["point"].tolist() == list(range(1, 26))
    assert df.loc[0, "u_i"] == 0 and df.loc[0, "predecessor"] == 0
    finite = df[df["u_i"].apply(math.isfinite)]
    by_point = df.set_index("point")
    for _, row in finite.iloc[1:].iterrows():  # eq. A6: u_i = u_j + d_ij
        j = by_point.loc[row["predecessor"]]
        assert row["u_i"] == pytest.approx(j["u_i"] + math.hypot(row["x"] - j["x"], row["y"] - j["y"]))


def test_fig3_z_table(out):
    df = pd.read_csv(out / "fig3_offsets.csv")
    assert len(df) == 3 and df["vertices"].sum() == 23
    R, d = 1.0, 0.5 * math.hypot(1.0, 0.6)
    for _, r in df.iterrows():
        a = math.radians(r["alpha_deg"])
        assert r["z_eq5_m"] == pytest.approx(R - R * math.sin(a) + d * math.sin(a))


def test_fig9_stages(out):
    df = pd.read_csv(out / "fig9_stages.csv").set_index("stage")
    assert df.loc["PC", "length_m"] > df.loc["PS", "length_m"] > 0


def test_unknown_name_lists_valid_ones_and_exits_2(capsys):
    assert main(["nope"]) == 2
    err = capsys.readouterr().err
    assert "fig10" in err and "list" in err


def test_list(capsys):
    assert main(["list"]) == 0
    assert "fig10" in capsys.readouterr().out


def test_reverse_leg_report_compares_the_option_with_the_paper(tmp_path):
    from experiments.figures import reverse_legs
    from experiments.run import load_config

    cfg = load_config("reverse")
    cfg["groups"] = {"reverse": 12, "random": 12}
    reverse_legs(cfg, tmp_path)
    assert (tmp_path / "reverse.png").stat().st_size > 5000
    g = pd.read_csv(tmp_path / "reverse_groups.csv").set_index("group")
    paper, option = "star", "star-reverse"
    assert (g[f"{option}: solved"] >= g[f"{paper}: solved"]).all()  # the option only adds candidates
    rev = g.loc["reverse"]
    assert rev[f"{option}: solved"] == 12 and rev[f"{paper}: solved"] == 10  # two dead ends too narrow to turn in
    assert rev[f"{option}: cusps (mean, both solved)"] <= 1 < rev[f"{paper}: cusps (mean, both solved)"]
    sc = pd.read_csv(tmp_path / "reverse_scenes.csv").set_index("scene")
    assert "no room for a Star maneuver" in sc.loc["dead-end-1.6", f"{paper}: reason"]
    assert sc.loc["dead-end-to-bay", f"{option}: legs"] == "reverse"


def test_reverse_suite_files_match_the_generator():
    from starplanner import load_scene
    from starplanner.suites import DATA as SUITE_DATA
    from starplanner.suites.builtin import reverse

    scenes = reverse(50)
    assert len(scenes) == 12  # every listed scene is compared (and the loop cannot run zero times)
    for s in scenes:
        assert load_scene(SUITE_DATA / "reverse" / f"{s.name}.json") == s


def test_query_table_plans_every_file_and_counts_what_each_planner_solved(tmp_path):
    from experiments.figures.common import Report
    from experiments.figures.queries import query_table

    rep = Report()
    # two files, sorted; reeds-shepp (the obstacle-free path) collides on fig. 9's scene: a failed row
    spec = {"scenes": "fig*.json", "planners": ["star", "reeds-shepp"]}
    df = query_table(spec, tmp_path, "q", rep)
    assert df["query"].tolist() == ["fig9", "fig9", "figA1", "figA1"]
    assert df["planner"].tolist() == ["star", "reeds-shepp"] * 2
    fig9 = df[df["query"] == "fig9"].set_index("planner")
    assert fig9.at["star", "status"] == "solved" and fig9.at["star", "length_m"] > 0
    assert fig9.at["reeds-shepp", "status"] != "solved" and fig9.at["reeds-shepp", "reason"]
    n = {name: int((df[df["planner"] == name]["status"] == "solved").sum()) for name in spec["planners"]}
    assert rep.numbers == {f"queries, {k}": f"solved {v} of 2" for k, v in n.items()}
    assert f"star: solved {n['star']} of 2" in (tmp_path / "q.md").read_text()
    for bad, match in ((dict(spec, scenes="scenes/nothing-*.json"), "matches no scene file"),
                       (dict(spec, scenes="../*.json"), "must stay under"), (dict(spec, planners=[]), "non-empty")):
        with pytest.raises(ValueError, match=match):
            query_table(bad, tmp_path, "q", Report())
