name: anytime
description: "Time to quality: star-plus's anytime mode against OMPL's anytime planners, 3 s each, on held-out and hard scenes"
# Every run gets 3 s and records its convergence (each validated improvement); `quality.md` reads each run as if it
# had been stopped at 0.1, 0.3, 1 and 3 s. Hybrid A* and star-plus (one-shot) are there as single points in time.
# hard-forward is left out: the Reeds-Shepp planners refuse a forward-only car.
planners:
  - {name: star-plus, params: {anytime: true}, label: star-plus-anytime}
  - {name: star-plus}
# OMPL's anytime planners as tuned on the tuning suites (paper_figures/tune/tuning.md; the default study has both).
# Three scenes of each hard suite were their tuning scenes: the held-out group is the one no tuning saw.
  - {name: ompl-bitstar-rs, params: {rewire_factor: 2.0}, label: ompl-bitstar-rs-tuned}
  - {name: ompl-informedrrtstar-rs, params: {goal_bias: 0.2}, label: ompl-informedrrtstar-rs-tuned}
  - {name: ompl-rrtstar-rs, params: {goal_bias: 0.2}, label: ompl-rrtstar-rs-tuned}
  - {name: hybrid-astar+shortcut}
# The headline tables' groups (held-out first: the headline figures come from scenes no constant was tuned on) and
# the best-known lengths the ratios read (starplanner/suites/best_known.json, `python -m experiments.run best-known`).
groups:
  "held-out suites (no constant tuned on them)": [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter,
                                                  heldout-axle, heldout-slots]
  "hard suites": [hard-gaps, hard-diagonal, hard-bays, hard-parallel, hard-deadends, hard-racks, hard-clutter,
                  hard-axle, hard-slots, narrow]
best_known: ../../starplanner/suites/best_known.json
# the independent reference (`python -m experiments.run reference`): runs sharing no code with star-plus
independent: ../../paper_figures/reference/runs.csv.gz
reference: star-plus-anytime
suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots,
         hard-gaps, hard-diagonal, hard-bays, hard-parallel, hard-deadends, hard-racks, hard-clutter, hard-axle,
         hard-slots, narrow]
scenes_per_suite: {default: 6}
seeds: [0, 1]
budgets: [3.0]
quick:
  planners: [{name: star-plus, params: {anytime: true}, label: star-plus-anytime}, {name: ompl-bitstar-rs}]
  suites: [heldout-gaps, hard-bays]
  scenes_per_suite: {default: 2}
  seeds: [0]
  budgets: [1.0]
