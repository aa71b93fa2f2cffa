name: reference
description: "The independent optimum reference: long runs of planners other than star-plus, on the hard and held-out suites"
# `python -m experiments.run reference` runs this (resumable: its results stay in paper_figures/reference/, whose
# per-run file runs.csv.gz is committed). No run uses star-plus's code (no `+shortcut`): OMPL's own simplifier and
# a fine Hybrid A*. Scope, built up over sessions of this 2-core machine (each run records its CPU time beside the
# wall clock): on every held-out scene (the headline) BIT* + simplify at 60 s (seed 0 so far: its `seeds` [0, 1]
# and `--resume` add the second) and Informed RRT* + simplify at 20 s and two seeds (60 s is a `suite_budgets`
# edit and `--resume` away); the fine Hybrid A* at 60 s on every held-out and hard scene; BIT* and Informed RRT*
# + simplify on the Dubins space (20 s) for the forward-only scenes (hard-forward).
planners:
  - {name: ompl-bitstar-rs, params: {simplify: true}, label: ompl-bitstar-rs+simplify, seeds: [0],
     suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots]}
  - {name: ompl-informedrrtstar-rs, params: {simplify: true}, label: ompl-informedrrtstar-rs+simplify,
     suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots]}
  - {name: ompl-bitstar-dubins, params: {simplify: true}, label: ompl-bitstar-dubins+simplify, suites: [hard-forward]}
  - {name: ompl-informedrrtstar-dubins, params: {simplify: true}, label: ompl-informedrrtstar-dubins+simplify,
     suites: [hard-forward]}
  - {name: hybrid-astar, params: {resolution_scale: 0.5, heading_bins: 144, max_expansions: 2000000},
     label: hybrid-astar-fine}
suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots,
         hard-gaps, hard-diagonal, hard-bays, hard-parallel, hard-deadends, hard-forward, hard-racks, hard-clutter,
         hard-axle, hard-slots, narrow]
scenes_per_suite: 100
seeds: [0, 1]
budgets: [20.0]
# per suite, planner-name substring -> seconds (the rest at `budgets`)
suite_budgets: {heldout-gaps: {bitstar: 60.0, hybrid: 60.0}, heldout-bays: {bitstar: 60.0, hybrid: 60.0},
                heldout-parallel: {bitstar: 60.0, hybrid: 60.0}, heldout-clutter: {bitstar: 60.0, hybrid: 60.0},
                heldout-axle: {bitstar: 60.0, hybrid: 60.0}, heldout-slots: {bitstar: 60.0, hybrid: 60.0},
                hard-gaps: {hybrid: 60.0}, hard-diagonal: {hybrid: 60.0}, hard-bays: {hybrid: 60.0},
                hard-parallel: {hybrid: 60.0}, hard-deadends: {hybrid: 60.0}, hard-forward: {hybrid: 60.0},
                hard-racks: {hybrid: 60.0}, hard-clutter: {hybrid: 60.0}, hard-axle: {hybrid: 60.0},
                hard-slots: {hybrid: 60.0}, narrow: {hybrid: 60.0}}
