name: compare
description: "Every planner, raw and post-processed, on the scenes that need planning: held-out, hard and older suites"
# Labels name a planner entry in the tables; `suites` restricts an entry. Post-processing is part of each variant:
# OMPL's own PathSimplifier (simplify: true) and star-plus's exact Reeds-Shepp shortening (`+shortcut`), all inside
# the same time limit.
planners:
  - {name: star-plus}
  - {name: star-plus, params: {anytime: true}, label: star-plus-anytime}
  - {name: star}
  - {name: star-paper}
  - {name: star-reverse}
  - {name: hybrid-astar}
  - {name: hybrid-astar+shortcut}
  - {name: laumond}
  - {name: ompl-bitstar-rs}
  - {name: ompl-bitstar-rs, params: {simplify: true}, label: ompl-bitstar-rs+simplify}
  - {name: ompl-informedrrtstar-rs}
  - {name: ompl-rrtstar-rs}
  - {name: ompl-rrtconnect-rs}
  - {name: ompl-rrtconnect-rs, params: {simplify: true}, label: ompl-rrtconnect-rs+simplify}
  - {name: ompl-rrtconnect-rs+shortcut}
  - {name: ompl-rrtstar-dubins}
  - {name: ompl-bitstar-dubins, suites: [hard-forward]}
  - {name: reeds-shepp, suites: [direct]}
# The baselines tuned on the tuning suites (`python -m experiments.run tune`: paper_figures/tune/tuning.md, the
# parameters of tuned.json; a test checks these rows carry them), beside their default rows, on the held-out suites
# alone: they were tuned on three scenes of each hard suite, so the hard group is partly their tuning data
  - {name: ompl-bitstar-rs, params: {rewire_factor: 2.0}, label: ompl-bitstar-rs-tuned,
     suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots]}
  - {name: ompl-bitstar-rs, params: {rewire_factor: 2.0, simplify: true}, label: ompl-bitstar-rs-tuned+simplify,
     suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots]}
  - {name: ompl-informedrrtstar-rs, params: {goal_bias: 0.2}, label: ompl-informedrrtstar-rs-tuned,
     suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots]}
  - {name: ompl-rrtstar-rs, params: {goal_bias: 0.2}, label: ompl-rrtstar-rs-tuned,
     suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots]}
  - {name: ompl-rrtconnect-rs, params: {range_scale: 0.25, simplify: true}, label: ompl-rrtconnect-rs-tuned+simplify,
     suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots]}
  - {name: hybrid-astar, params: {resolution_scale: 0.5}, label: hybrid-astar-tuned,
     suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots]}
# The headline tables' groups (held-out first: the headline figures come from scenes no constant was tuned on) and
# the best-known lengths the ratios read (starplanner/suites/best_known.json, `python -m experiments.run best-known`).
groups:
  "held-out suites (no constant tuned on them)": [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter,
                                                  heldout-axle, heldout-slots]
  "hard suites": [hard-gaps, hard-diagonal, hard-bays, hard-parallel, hard-deadends, hard-forward, hard-racks,
                  hard-clutter, hard-axle, hard-slots, narrow]
  "older suites": [paper, random-sparse, random-medium, random-dense, nonconvex, parking, bugtrap, warehouse, reverse,
                   tight]
best_known: ../../starplanner/suites/best_known.json
# the independent reference (`python -m experiments.run reference`): runs sharing no code with star-plus
independent: ../../paper_figures/reference/runs.csv.gz
reference: star-plus
suites: [heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, heldout-axle, heldout-slots,
         hard-gaps, hard-diagonal, hard-bays, hard-parallel, hard-deadends, hard-forward, hard-racks, hard-clutter,
         hard-axle, hard-slots,
         narrow, paper, random-sparse, random-medium, random-dense, nonconvex, parking, bugtrap, warehouse, reverse,
         tight, direct]
# Bench-MR's worlds are left to their own reproduction (`python -m experiments.run benchmr_parking`, with Bench-MR's
# 15 s / 45 s limits): here they would take half the study's time for four scenes.
scenes_per_suite: {random-sparse: 3, random-medium: 3, random-dense: 3, nonconvex: 3, direct: 8, default: 100}
# Seeds of the randomised planners (deterministic ones run once): two, and three on the held-out suites (the
# headline): 5,946 runs with the tuned rows, about an hour on 2 cores (two runs at once, one a core).
seeds: [0, 1]
suite_seeds: {heldout-gaps: [0, 1, 2], heldout-bays: [0, 1, 2], heldout-parallel: [0, 1, 2],
              heldout-clutter: [0, 1, 2], heldout-axle: [0, 1, 2], heldout-slots: [0, 1, 2]}
budgets: [2.0]
quick:
  planners: [{name: star-plus}, {name: star}, {name: hybrid-astar}, {name: ompl-rrtconnect-rs},
             {name: ompl-rrtstar-rs}]
  suites: [heldout-gaps, hard-bays, narrow, bench-mr]
  # bench-mr: parking2-q0 is the second; Hybrid A* and RRT-Connect solve it in about 0.5 s each
  scenes_per_suite: {heldout-gaps: 2, hard-bays: 2, narrow: 2, bench-mr: 2}
  seeds: [0, 1]
  budgets: [1.0]
  suite_budgets: {bench-mr: {"": 2.0}}
