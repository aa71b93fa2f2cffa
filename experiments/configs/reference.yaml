name: reference
description: "The independent optimum reference: long runs of planners other than star-plus, on the hard and held-out suites"
# `python -m experiments.run reference` runs this (resumable: its results stay in paper_figures/reference/, whose
# per-run file runs.csv.gz is committed). No run uses star-plus's code (no `+shortcut`): OMPL's own simplifier and
# a fine Hybrid A*. Scope: the held-out suites (the headline), 20 s per run, two seeds for the sampling planners -
# what one session's two cores could give it (220 runs; both seeds ran beside other work, about half a core a run:
# each run records its CPU time beside the wall clock). Longer budgets and the hard suites are a config edit
# and `--resume` away; the Dubins rows are for forward-only scenes (hard-forward), which the held-out suites do
# not hold.
planners:
  - {name: ompl-bitstar-rs, params: {simplify: true}, label: ompl-bitstar-rs+simplify}
  - {name: ompl-informedrrtstar-rs, params: {simplify: true}, label: ompl-informedrrtstar-rs+simplify}
  - {name: ompl-bitstar-dubins, params: {simplify: true}, label: ompl-bitstar-dubins+simplify, suites: [hard-forward]}
  - {name: ompl-informedrrtstar-dubins, params: {simplify: true}, label: ompl-informedrrtstar-dubins+simplify,
     suites: [hard-forward]}
  - {name: hybrid-astar, params: {resolution_scale: 0.5, heading_bins: 144, max_expansions: 2000000},
     label: hybrid-astar-fine}
suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots]
scenes_per_suite: 100
seeds: [0, 1]
budgets: [20.0]
