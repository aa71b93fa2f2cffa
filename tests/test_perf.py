"""The perf study runs and writes its outputs (their shape, never their speed)."""

import json

import pandas as pd

from experiments.run import main


def test_perf_quick_writes_every_table(tmp_path):
    out = tmp_path / "perf"
    assert main(["perf", "--quick", "--out", str(out)]) == 0
    sp = pd.read_csv(out / "shortest_path_stage.csv")
    assert {"ours (lazy A*)", "ours (full graph)", "brute force"} <= set(sp["method"])
    assert (sp["length_rel_diff"] < 1e-9).all()  # every method finds the same shortest path
    summary = json.loads((out / "perf_summary.json").read_text())
    assert summary["machine"]["cpus"] >= 1 and summary["checker_vectorised_poses_per_s"] > 0
    assert 0 < summary["ompl_checker_share_median"] <= 1
    for f in ("star_stages.md", "time_to_quality.md", "shortest_path_stage.png", "star_vs_vertices.png"):
        assert (out / f).stat().st_size > 100
