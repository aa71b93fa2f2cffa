name: reference
description: "The independent optimum reference: long runs of planners other than star-plus, on the hard and held-out suites"
# `python -m experiments.run reference` runs this (resumable: its results stay in paper_figures/reference/, whose
# per-run file runs.csv.gz is committed). No run uses star-plus's code (no `+shortcut`): OMPL's own simplifier and
# a fine Hybrid A*. Scope, built up over sessions of this 2-core machine, two runs at once (each run records
# its CPU time beside the wall clock): on every held-out scene (the headline) BIT* and Informed RRT* + simplify
# at 60 s and two seeds; on every hard and narrow scene the same two at 30 s and one seed (on the Dubins space
# for the forward-only scenes, hard-forward); the fine Hybrid A* at 60 s on every scene of the default study's
# three groups (held-out, hard and narrow, older).
planners:
  - {name: ompl-bitstar-rs, params: {simplify: true}, label: ompl-bitstar-rs+simplify,
     suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots,
              hard-gaps, hard-diagonal, hard-bays, hard-parallel, hard-deadends, hard-racks, hard-clutter, hard-axle,
              hard-slots, narrow]}
  - {name: ompl-informedrrtstar-rs, params: {simplify: true}, label: ompl-informedrrtstar-rs+simplify,
     suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots,
              hard-gaps, hard-diagonal, hard-bays, hard-parallel, hard-deadends, hard-racks, hard-clutter, hard-axle,
              hard-slots, narrow]}
  - {name: ompl-bitstar-dubins, params: {simplify: true}, label: ompl-bitstar-dubins+simplify, suites: [hard-forward]}
  - {name: ompl-informedrrtstar-dubins, params: {simplify: true}, label: ompl-informedrrtstar-dubins+simplify,
     suites: [hard-forward]}
  - {name: hybrid-astar, params: {resolution_scale: 0.5, heading_bins: 144, max_expansions: 2000000},
     label: hybrid-astar-fine}
suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots,
         hard-gaps, hard-diagonal, hard-bays, hard-parallel, hard-deadends, hard-forward,
         hard-racks, hard-clutter, hard-axle, hard-slots, narrow,
         paper, random-sparse, random-medium, random-dense, nonconvex, parking, bugtrap, warehouse, reverse, tight]
scenes_per_suite: {random-sparse: 3, random-medium: 3, random-dense: 3, nonconvex: 3, default: 100}  # as compare.yaml
seeds: [0, 1]  # the held-out scenes; the hard and narrow ones one seed (suite_seeds)
suite_seeds:
  hard-gaps: [0]
  hard-diagonal: [0]
  hard-bays: [0]
  hard-parallel: [0]
  hard-deadends: [0]
  hard-forward: [0]
  hard-racks: [0]
  hard-clutter: [0]
  hard-axle: [0]
  hard-slots: [0]
  narrow: [0]
budgets: [30.0]
# per suite, planner-name substring -> seconds (the rest at `budgets`)
suite_budgets:
  heldout-gaps: {bitstar: 60.0, informed: 60.0, hybrid: 60.0}
  heldout-bays: {bitstar: 60.0, informed: 60.0, hybrid: 60.0}
  heldout-parallel: {bitstar: 60.0, informed: 60.0, hybrid: 60.0}
  heldout-clutter: {bitstar: 60.0, informed: 60.0, hybrid: 60.0}
  heldout-axle: {bitstar: 60.0, informed: 60.0, hybrid: 60.0}
  heldout-slots: {bitstar: 60.0, informed: 60.0, hybrid: 60.0}
  hard-gaps: {bitstar: 30.0, informed: 30.0, hybrid: 60.0}
  hard-diagonal: {bitstar: 30.0, informed: 30.0, hybrid: 60.0}
  hard-bays: {bitstar: 30.0, informed: 30.0, hybrid: 60.0}
  hard-parallel: {bitstar: 30.0, informed: 30.0, hybrid: 60.0}
  hard-deadends: {bitstar: 30.0, informed: 30.0, hybrid: 60.0}
  hard-forward: {bitstar: 30.0, informed: 30.0, hybrid: 60.0}
  hard-racks: {bitstar: 30.0, informed: 30.0, hybrid: 60.0}
  hard-clutter: {bitstar: 30.0, informed: 30.0, hybrid: 60.0}
  hard-axle: {bitstar: 30.0, informed: 30.0, hybrid: 60.0}
  hard-slots: {bitstar: 30.0, informed: 30.0, hybrid: 60.0}
  narrow: {bitstar: 30.0, informed: 30.0, hybrid: 60.0}
  # the older suites: the fine Hybrid A* alone, at 60 s (its `budgets` 30 s elsewhere)
  paper: {hybrid: 60.0}
  random-sparse: {hybrid: 60.0}
  random-medium: {hybrid: 60.0}
  random-dense: {hybrid: 60.0}
  nonconvex: {hybrid: 60.0}
  parking: {hybrid: 60.0}
  bugtrap: {hybrid: 60.0}
  warehouse: {hybrid: 60.0}
  reverse: {hybrid: 60.0}
  tight: {hybrid: 60.0}
