"""The perf study runs and writes its outputs (their shape, never their speed)."""

import json

import pandas as pd

from experiments.perf import PerfSummary
from experiments.run import main


def test_perf_quick_writes_every_table(tmp_path):
    out = tmp_path / "perf"
    assert main(["perf", "--quick", "--out", str(out)]) == 0
    sp = pd.read_csv(out / "shortest_path_stage.csv")
    assert {"ours (lazy A*)", "ours (full graph)", "brute force"} <= set(sp["method"])
    assert (sp["length_rel_diff"] < 1e-9).all()  # every method finds the same shortest path
    written = json.loads((out / "perf_summary.json").read_text())
    summary = PerfSummary.from_json(out / "perf_summary.json")
    assert list(summary.to_json_dict()) == list(written)  # read back whole: no key lost or added
    assert summary.machine["cpus"] >= 1 and summary.checker_vectorised_poses_per_s > 0
    assert summary.machine["load_average_1min_at_start"] >= 0 <= summary.machine["load_average_1min_at_end"]
    assert 0 < summary.ompl_checker_share_median <= 1
    assert summary.ompl_checker_share_median == summary.ompl_checker_share_median_batched
    assert 0 < summary.ompl_checker_share_median_per_state <= 1
    assert summary.speedup_vs_extremitypathfinder_at_400 > 0 and summary.largest_map_vertices > 0
    assert summary.max_length_rel_diff < 1e-9 and summary.star_paper_scenes_median_ms > 0
    for f in ("star_stages.md", "time_to_quality.md", "shortest_path_stage.png", "star_vs_vertices.png",
              "many_queries.md", "ompl_checker_share.md", "rrtstar_iterations.md", "ompl_anytime_lengths.md",
              "ompl_anytime_lengths.png"):
        assert (out / f).stat().st_size > 100
    share = pd.read_csv(out / "ompl_checker_share.csv")
    assert set(share["motion_check"]) == {"per-state", "batched"} and (share["share"].between(0, 1)).all()
    mq = pd.read_csv(out / "many_queries.csv")
    assert set(mq["method"]) == {"ours (lazy A*)", "extremitypathfinder"} and (mq["max_length_rel_diff"] < 1e-6).all()
    assert set(summary.many_queries_total_speedup) == set(summary.many_queries_per_query_speedup) == set(mq["vertices"])
    assert f"many_queries_total_speedup_at_{mq['vertices'].max()}" in written  # one key per map, as before
    assert summary.star_median_ms_per_scene and summary.ompl_motions_per_s_ratio_batched_over_per_state > 0
    assert set(summary.time_to_star_length_median_s) >= {"star", "hybrid-astar"}
    assert summary.ompl_length_median_at and summary.rrtstar_iterations_per_s_median_batched > 0
    # the quick study gives no planner the long budget: that ratio is not measured, and not written
    assert summary.rrtstar_batched_3s_over_per_state_20s_length_median is None
    assert "rrtstar_batched_3s_over_per_state_20s_length_median" not in written


def test_a_missing_peer_stops_the_study_with_a_message(tmp_path, monkeypatch, capsys):
    import sys

    import pytest

    monkeypatch.setitem(sys.modules, "networkx", None)  # what a --no-deps install of the peer leaves out
    with pytest.raises(SystemExit) as exc:
        main(["perf", "--quick", "--out", str(tmp_path / "perf")])
    assert exc.value.code == 2 and "extremitypathfinder" in capsys.readouterr().err
    assert not (tmp_path / "perf").exists()
