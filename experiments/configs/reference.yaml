name: reference
description: "The independent optimum reference: long runs of planners other than star-plus, on the hard and held-out suites"
# `python -m experiments.run reference` runs this (resumable: its results stay in paper_figures/reference/, whose
# per-run file runs.csv.gz is committed). No run uses star-plus's code (no `+shortcut`): OMPL's own simplifier and
# a fine Hybrid A*. Held-out scenes (the headline): 60 s and two seeds; hard scenes: 30 s and one seed. The
# forward-only scenes (hard-forward) get the Dubins planners; the Reeds-Shepp ones refuse them (n/a).
planners:
  - {name: ompl-bitstar-rs, params: {simplify: true}, label: ompl-bitstar-rs+simplify}
  - {name: ompl-informedrrtstar-rs, params: {simplify: true}, label: ompl-informedrrtstar-rs+simplify}
  - {name: ompl-bitstar-dubins, params: {simplify: true}, label: ompl-bitstar-dubins+simplify, suites: [hard-forward]}
  - {name: ompl-informedrrtstar-dubins, params: {simplify: true}, label: ompl-informedrrtstar-dubins+simplify,
     suites: [hard-forward]}
  - {name: hybrid-astar, params: {resolution_scale: 0.5, heading_bins: 144, max_expansions: 2000000},
     label: hybrid-astar-fine}
suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle,
         hard-gaps, hard-diagonal, hard-bays, hard-parallel, hard-deadends, hard-forward, hard-racks, hard-clutter,
         hard-axle, narrow]
scenes_per_suite: 100
seeds: [0]
suite_seeds: {heldout-gaps: [0, 1], heldout-bays: [0, 1], heldout-parallel: [0, 1], heldout-clutter: [0, 1],
              heldout-axle: [0, 1]}
budgets: [30.0]
suite_budgets: {heldout-gaps: {"": 60.0}, heldout-bays: {"": 60.0}, heldout-parallel: {"": 60.0},
                heldout-clutter: {"": 60.0}, heldout-axle: {"": 60.0}}
