name: benchmr_parking
description: "Bench-MR parking1, lane into a free bay nose in: the star planner beside BIT* at Bench-MR's 15 s budget"
kind: side_by_side
scene: bench-mr/parking1-q4.json
title: "Bench-MR polygon world parking1 (car 4.25 x 2.43 m, R = 4 m): lane into a free bay"
planners:
  star: {name: star}
  "BIT* (OMPL, Reeds-Shepp, 15 s)": {name: ompl-bitstar-rs, time_limit: 15, seed: 0}
footprints: 8
# Every derived query of starplanner/suites/bench-mr/ (six per map), planned by the paper's planners and star-plus
# with their default time limits: benchmr_parking_queries.md / .csv, one row per query and planner.
queries:
  scenes: bench-mr/*.json
  planners: [star, star-paper, star-plus]
