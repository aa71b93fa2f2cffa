"""What every figure and table function of the experiments shares: the `Report` it returns, saving figures and
tables into it, the checked plan, the path legend, the offset polygons' style and notes placed inside a panel where
they cover nothing drawn."""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path as FilePath
from typing import Any

import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from starplanner import get_planner
from starplanner.metrics import evaluate
from starplanner.plot import FORWARD_COLOR, GOAL_COLOR, OFFSET_STYLE, REVERSE_COLOR, START_COLOR, free_spot
from starplanner.tables import save_figure, write_table


@dataclass
class Report:
    """What an experiment wrote and the key numbers the runner prints.

    Attributes
    ----------
    files : list of pathlib.Path
        Every file written, in order.
    numbers : dict
        Label -> value, printed by `python -m experiments.run`.
    """

    files: list[FilePath] = field(default_factory=list)
    numbers: dict[str, Any] = field(default_factory=dict)


def report_figure(fig, out: FilePath, stem: str, report: Report) -> None:
    """Save `fig` as `out/stem.png` and `out/stem.pdf` (150 dpi, no creation date), close it and add the files
    to `report`.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    out : pathlib.Path
        The folder.
    stem : str
        The files' name without extension.
    report : Report
        Receives the two files.
    """
    report.files += save_figure(fig, out, stem, ("png", "pdf"), dpi=150)


def report_table(df: pd.DataFrame, out: FilePath, stem: str, report: Report, notes: Sequence[str] = ()) -> None:
    """Write `df` as `out/stem.csv` and `out/stem.md` (with `notes` as a list under the table) and add the files
    to `report`.

    Parameters
    ----------
    df : pandas.DataFrame
    out : pathlib.Path
        The folder.
    stem : str
        The files' name without extension.
    report : Report
        Receives the two files.
    notes : sequence of str
        Bullets under the markdown table.
    """
    report.files += write_table(df, out, stem, notes)


def checked_metrics(result, scene):
    """The shared metrics of a result's path, checked once more: `plan()` has validated every solved path, and a
    figure or table here must never show an invalid one.

    Parameters
    ----------
    result : starplanner.planner.PlanResult
    scene : starplanner.scene.Scene

    Returns
    -------
    starplanner.metrics.Metrics or None
        None where the result is not solved.

    Raises
    ------
    RuntimeError
        If a solved path fails the validator.
    """
    if not result.solved:
        return None
    m = evaluate(result.path, scene)
    if not m.valid:
        raise RuntimeError(f"{scene.name}: a solved path is invalid: {m.problems}")
    return m


def plan_checked(scene, spec: dict):
    """Plan `scene` with the planner `spec` names, and fail loudly unless it solved it with a valid path.

    Parameters
    ----------
    scene : starplanner.scene.Scene
    spec : dict
        {"name": registered planner name, "params": {...} (optional)}.

    Returns
    -------
    starplanner.planner.PlanResult
        The solved result (its path validated once more by `metrics.evaluate`).

    Raises
    ------
    RuntimeError
        If the planner did not solve the scene.
    """
    planner = get_planner(spec["name"], **spec.get("params", {}))
    result = planner.plan(scene)
    if not result.solved:
        raise RuntimeError(f"{spec['name']} did not solve {scene.name}: {result.reason}")
    checked_metrics(result, scene)
    return result


def path_legend(ax, extra=()) -> None:
    """A legend with forward, reverse and cusp entries only for what `ax` shows (as drawn by `draw_path`), then
    `extra`.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    extra : sequence of matplotlib artists
        Further legend handles, after the path's.
    """
    drawn = {(ln.get_color(), ln.get_linestyle(), ln.get_marker()) for ln in ax.get_lines()}
    handles = [h for h, shown in (
        (Line2D([], [], color=FORWARD_COLOR, lw=2, label="forward"), (FORWARD_COLOR, "-", "None") in drawn),
        (Line2D([], [], color=REVERSE_COLOR, lw=2, ls="--", label="reverse"), (REVERSE_COLOR, "--", "None") in drawn),
        (Line2D([], [], color="k", marker="D", ls="", label="cusp"), any(m == "D" for _, _, m in drawn)))
        if shown] + list(extra)
    ax.legend(handles=handles, loc="best", fontsize=8, framealpha=0.9)


NOTE_SPOTS = tuple((fx, fy, ha, va) for fy, va in ((0.94, "top"), (0.8, "top"), (0.06, "bottom"), (0.2, "bottom"),
                                                   (0.5, "center"))
                    for fx, ha in ((0.04, "left"), (0.96, "right"), (0.5, "center")))


def place_notes(fig, notes) -> None:
    """Each (ax, scene, text, avoid) of `notes` (why a planner failed, say) inside its panel, wrapped to the first
    width (and font size) that finds a spot covering no obstacle, wall, pose or `avoid` (offset polygons, say),
    else none but `avoid`. Call it last, before saving: it measures the text as drawn, once the layout is final."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    style = {"fontsize": 8, "zorder": 9, "multialignment": "left",
             "bbox": {"boxstyle": "round", "fc": "white", "ec": "#999999", "alpha": 0.95}}
    for ax, scene, text, avoid in notes:
        tries = [(width, 8) for width in (40, 30, 55, 48, 22)] + [(width, 7) for width in (64, 55, 40)]
        tries = [(w, f, avoid, True) for w, f in tries] + [(w, f, (), True) for w, f in tries]  # then over `avoid`
        for width, font, keep_off, strict in [*tries, (40, 8, (), False)]:  # the last: the least bad spot
            t = ax.text(0, 0, textwrap.fill(text, width, break_on_hyphens=False), transform=ax.transAxes,
                        **{**style, "fontsize": font})
            bb = t.get_window_extent(renderer)
            size = (bb.width * 72 / fig.dpi + 10, bb.height * 72 / fig.dpi + 10)  # with the box's padding
            spot = free_spot(ax, scene, *size, NOTE_SPOTS, keep_off, strict=strict)
            if spot is not None:
                fx, fy, ha, va = spot
                t.set_position((fx, fy))
                t.set_ha(ha)
                t.set_va(va)
                break
            t.remove()


def scene_handles(poses: bool = True, offsets: str | None = None) -> list:
    """Legend entries for what `draw_scene` draws (start and goal with `poses`, obstacles) and, with `offsets`
    (its label), the offset polygons."""
    handles = []
    if poses:
        handles += [Line2D([], [], color=START_COLOR, marker="o", lw=1.8, label="start (heading)"),
                    Line2D([], [], color=GOAL_COLOR, marker="o", lw=1.8, label="goal (heading)")]
    if offsets:
        handles.append(Patch(facecolor=OFFSET_STYLE["facecolor"], edgecolor=OFFSET_STYLE["edgecolor"],
                             lw=OFFSET_STYLE["linewidth"], label=offsets))
    return handles + [Patch(facecolor="#7a7a7a", edgecolor="#333333", label="obstacle")]


def legend_below(fig, handles, ncol: int | None = None, fontsize: float = 9) -> None:
    """One legend for `fig` under its panels, outside every axes (the figure's layout must be "constrained")."""
    fig.legend(handles=handles, loc="outside lower center", ncol=ncol or min(len(handles), 6), fontsize=fontsize,
               frameon=False)
