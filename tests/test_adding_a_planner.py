"""docs/adding-a-planner.md's example planner, imported as a study plugin and run through a quick study."""

import math

import pytest
from conftest import empty_scene

from examples import toy_planner as toy  # importing it registers "toy-straight-or-rs"
from starplanner import get_planner, planners
from starplanner.study import StudyConfig, expand, run_study


def test_the_example_is_registered_under_its_one_name():
    assert "toy-straight-or-rs" in planners()
    assert get_planner("toy-straight-or-rs").name == toy.StraightOrReedsShepp.name == "toy-straight-or-rs"


def test_the_goal_dead_ahead_is_one_straight_line():
    r = get_planner("toy-straight-or-rs").plan(empty_scene(start=(2, 3, 0.0), goal=(10, 3, 0.0)))
    assert r.solved and len(r.path.primitives) == 1
    assert r.path.length == pytest.approx(8.0, abs=1e-12) and r.path.cusps == 0


def test_a_quick_study_runs_it_isolated_and_scores_it_like_reeds_shepp(tmp_path):
    cfg = StudyConfig("toy", [{"name": "toy-straight-or-rs"}, {"name": "reeds-shepp"}], ["direct", "bugtrap"], 1,
                      [0, 1], [1.0], plugins=["examples.toy_planner"])
    specs = expand(cfg)
    assert sum(s.planner == "toy-straight-or-rs" for s in specs) == 2  # deterministic: one seed a scene
    df = run_study(specs, tmp_path, study=cfg.name, workers=2, progress=False)
    assert not df["reason"].fillna("").str.startswith(("raised", "crashed")).any()
    toy_rows = df[df["planner"] == "toy-straight-or-rs"].set_index("scene")
    rs_rows = df[df["planner"] == "reeds-shepp"].set_index("scene")
    # off the straight case the toy is the Reeds-Shepp curve: same verdict and, where solved, the same length
    assert (toy_rows["status"] == rs_rows["status"]).all()
    solved = toy_rows[toy_rows["status"] == "solved"]
    assert len(solved) and len(solved) < len(toy_rows)  # direct's first scene: the Reeds-Shepp curve; the trap: not
    for scene, row in solved.iterrows():
        assert row["valid"] and math.isclose(row["length_m"], rs_rows.loc[scene, "length_m"], rel_tol=1e-12)
