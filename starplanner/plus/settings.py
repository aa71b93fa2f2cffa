"""star-plus's settings: one frozen record, every knob declared once (type, default, range, meaning).

The planner's parameters are these declarations (`starplanner planners --params star-plus` lists them), each phase
reads the fields it owns, and the termination condition is never a field: every phase takes it as an argument.
Lengths are in turning radii (R) or body widths where the text says so, so one setting serves every vehicle.
Which suites each default was set on is in docs/fidelity.md (never the held-out suites).
"""

from __future__ import annotations

from dataclasses import dataclass

from starplanner.params import check_fields, declared, flag, integer, number, setting


@dataclass(frozen=True)
class PlusSettings:
    """The settings of one star-plus call (see the module docstring).

    Examples
    --------
    >>> PlusSettings(cusp_cost=2.0).cusp_cost
    2.0
    >>> PlusSettings(step=0)
    Traceback (most recent call last):
    ...
    starplanner.params.ParameterError: step: expected a number in (0, 100], got 0
    """

    # the ranking of every candidate: length + cusp_cost * R per cusp, in every phase
    cusp_cost: float = setting(number("cusp_cost", 1.0, "cost of a cusp, in turning radii of length", low=0.0,
                                      high=100.0))
    # guides (`guides.py`)
    k_paths: int = setting(integer("k_paths", 3, "PA candidates per pipeline run", low=1, high=100))
    margin: float = setting(number("margin", 0.01, "added to the half width for the smaller offsets, as a fraction "
                                             "of the width", low=0.0, high=1.0))
    route_gain: float = setting(number("route_gain", 0.5, "how much shorter (turning radii) the half-width PA must "
                                                      "be to be planned", low=0.0, high=1000.0))
    # shortening (`shortcut.py`)
    step: float = setting(number("step", 1.0, "node spacing along a guide, in turning radii", low=0.0,
                                 low_open=True, high=100.0))
    max_nodes: int = setting(integer("max_nodes", 60, "DAG nodes along one guide at most (the spacing grows on "
                                                      "longer guides)", low=2, high=100_000))
    max_words: int = setting(integer("max_words", 24, "exact words built into one DAG node at most, cheapest "
                                                      "first", low=1, high=10_000))
    batch: int = setting(integer("batch", 6, "words swept at once into a DAG node (the cheapest free one is "
                                             "taken)", low=1, high=10_000))
    gates: bool = setting(flag("gates", True, "poses on a gap's axis where a guide passes a place narrower than "
                                              "the body's turn"))
    flip: bool = setting(flag("flip", True, "guide nodes also with the opposite heading where an end faces away"))
    # the end planner (`ends.py`)
    end_expansions: int = setting(integer("end_expansions", 3000, "expansions of the end planner at a tight end (0: "
                                                                 "none)", low=0, high=1_000_000))
    end_patience: int = setting(integer("end_patience", 1000, "expansions of the end planner's exit search "
                                                             "without a new exit, after which it stops",
                                        low=1, high=1_000_000))
    end_window: float = setting(number("end_window", 3.0, "the end planner's window about a tight end, in turning "
                                                           "radii", low=0.0, low_open=True, high=1000.0))
    open_clearance: float = setting(number("open_clearance", 0.5, "footprint clearance, in body widths, at which an "
                                                                  "end is open", low=0.0, high=100.0))
    search_expansions: int = setting(integer("search_expansions", 5000, "expansions of the end planner searching "
                                                                        "to the other end, where no guide gives a "
                                                                        "path or the best detours (0: none)",
                                             low=0, high=10_000_000))
    detour: float = setting(number("detour", 1.25, "the search to the other end also runs where the best costs "
                                                   "more than this times the shortest PA", low=1.0, high=1000.0))
    # refinement and anytime rounds (`improve.py`)
    refine: bool = setting(flag("refine", True, "more DAG passes over the winner"))
    refine_step: float = setting(number("refine_step", 1.0, "node spacing of the refinement, in turning radii",
                                        low=0.0, low_open=True, high=100.0))
    refine_top: int = setting(integer("refine_top", 2, "options refined, the cheapest of distinct sources",
                                      low=1, high=100))
    refine_passes: int = setting(integer("refine_passes", 1, "refinement passes (2: about 0.1% shorter for 30% more "
                                                             "time)", low=1, high=20))
    anytime: bool = setting(flag("anytime", False, "spend the rest of the time limit (or `rounds`) improving the "
                                                   "answer"))
    sideways: bool = setting(flag("sideways", True, "anytime: refinement rounds also with nodes beside the path "
                                                    "(0.05 R and 0.2 R to either side in the "
                                                    "second round, 0.7 times nearer each round after)"))
    rounds: int | None = setting(integer("rounds", None, "anytime: improvement rounds at most (none: until the "
                                                         "time limit)", low=1, high=1000, optional=True))

    def __post_init__(self) -> None:
        check_fields(self)

    @classmethod
    def parameters(cls):
        return declared(cls)
