"""What every report of the experiments writes: markdown tables, tables as CSV + markdown, figures as files.

Figures are saved without a creation date, so a rerun reproduces the committed files byte for byte.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd


def markdown_table(df: pd.DataFrame, floatfmt: str = ".6g") -> str:
    """`df` as a GitHub markdown table; floats formatted with `floatfmt`, NaN and None as empty cells."""

    def cell(v):
        if isinstance(v, float):
            return "" if math.isnan(v) else format(v, floatfmt)
        return "" if v is None else str(v)

    head = "| " + " | ".join(map(str, df.columns)) + " |"
    rule = "| " + " | ".join("---" for _ in df.columns) + " |"
    rows = ["| " + " | ".join(cell(v) for v in row) + " |" for row in df.itertuples(index=False)]
    return "\n".join([head, rule, *rows]) + "\n"


def write_table(df: pd.DataFrame, out: Path, stem: str, notes: Sequence[str] = (),
                floatfmt: str = ".6g") -> list[Path]:
    """`out/stem.csv` (full precision) and `out/stem.md` (with `notes` as a list under the table)."""
    csv = out / f"{stem}.csv"
    df.to_csv(csv, index=False)
    md = out / f"{stem}.md"
    text = markdown_table(df, floatfmt)
    if notes:
        text += "\n" + "\n".join(f"- {n}" for n in notes) + "\n"
    md.write_text(text)
    return [csv, md]


def save_figure(fig, out: Path, stem: str, formats: Sequence[str] = ("png",), dpi: int = 150) -> list[Path]:
    """`out/stem.<format>` for each format, cropped to the drawing; the figure is closed."""
    files = []
    for ext in formats:
        f = out / f"{stem}.{ext}"
        meta = {"CreationDate": None} if ext == "pdf" else {}  # no date in the file: reruns give the same bytes
        fig.savefig(f, dpi=dpi, bbox_inches="tight", metadata=meta)
        files.append(f)
    plt.close(fig)
    return files
