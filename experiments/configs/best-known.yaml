name: best-known
description: "Long runs of the anytime planners on the hard, held-out and narrow suites, for the best-known lengths"
# `python -m experiments.run best-known` runs this (resumable: its results stay in paper_figures/best-known/, out of
# git) and merges its best runs, and those of the default study's results where present, into
# starplanner/suites/best_known.json. RS planners refuse the forward-only car of hard-forward; the Dubins ones
# are run there only.
planners:
  - {name: ompl-bitstar-rs}
  - {name: ompl-informedrrtstar-rs}
  - {name: ompl-bitstar-dubins, suites: [hard-forward]}
  - {name: ompl-informedrrtstar-dubins, suites: [hard-forward]}
suites: [hard-gaps, hard-diagonal, hard-bays, hard-parallel, hard-deadends, hard-forward, hard-racks, hard-clutter,
         heldout-gaps, heldout-bays, heldout-parallel, heldout-clutter, narrow]
scenes_per_suite: 100
seeds: [0]  # one seed: 30 s runs on 2 cores (the default study adds its own 3 seeds at 2 s)
budgets: [30.0]
