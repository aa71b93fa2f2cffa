name: benchmr_parking
description: "Bench-MR parking1, lane into a free bay nose in: the star planner beside BIT* at Bench-MR's 15 s budget"
kind: side_by_side
scene: scenes/bench-mr/parking1-q4.json
title: "Bench-MR polygon world parking1 (car 4.25 x 2.43 m, R = 4 m): lane into a free bay"
planners:
  star: {name: star}
  "BIT* (OMPL, Reeds-Shepp, 15 s)": {name: ompl-bitstar-rs, time_limit: 15, seed: 0}
footprints: 8
