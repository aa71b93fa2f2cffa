"""The committed study tables are recomputed from the committed per-run tables alone, byte for byte: what a
reviewer does with `python -m experiments.run report --from paper_figures/NAME/runs.csv.gz` on a fresh clone."""

import shutil
from pathlib import Path

import pytest

from experiments.run import main

ROOT = Path(__file__).resolve().parents[1]
TABLES = ("headline.md", "paired.csv", "paired.md", "summary.csv", "summary.md", "summary.tex", "runs.csv.gz")


@pytest.mark.slow
@pytest.mark.parametrize("study", ["compare", "reference", "anytime"])
def test_every_committed_table_is_recomputed_from_the_committed_runs(study, tmp_path, capsys):
    folder = ROOT / "paper_figures" / study
    alone = tmp_path / "committed"
    alone.mkdir()
    shutil.copy(folder / "runs.csv.gz", alone / "runs.csv.gz")  # no results.parquet, no scenes beside it
    out = tmp_path / "again"
    config = ROOT / "experiments" / "configs" / f"{study}.yaml"
    assert main(["report", "--from", str(alone / "runs.csv.gz"), "--config", str(config), "--out", str(out)]) == 0
    tables = [*TABLES, *sorted(p.name for p in folder.glob("summary_*.md"))]
    if (folder / "quality.md").exists():
        tables.append("quality.md")
    differ = [t for t in tables if (out / t).read_bytes() != (folder / t).read_bytes()]
    assert not differ, f"{study}: {differ} differ from the committed files"
    assert (folder / "runs.csv.gz").stat().st_size < 10 * 2**20  # compact: well under 10 MB
