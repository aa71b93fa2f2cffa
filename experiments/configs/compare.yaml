name: compare
description: "Every planner on every scene suite: paper's planner against OMPL, Hybrid A* and Laumond-style"
planners:
  - {name: star}
  - {name: star-paper}
  - {name: star-reverse}   # beyond the paper: legs of PS driven in reverse
  - {name: star-plus}      # beyond the paper: exact shortening, footprint-exact offsets, lattice (issue 16)
  - {name: hybrid-astar}
  - {name: laumond}
  - {name: reeds-shepp}
  - {name: ompl-rrtstar-rs}
  - {name: ompl-informedrrtstar-rs}
  - {name: ompl-bitstar-rs}
  - {name: ompl-rrtconnect-rs}
  - {name: ompl-rrtstar-dubins}
suites: [paper, random-sparse, random-medium, random-dense, nonconvex, narrow, parking, bugtrap, warehouse,
         bench-mr, reverse, tight]
scenes_per_suite: {paper: 2, random-sparse: 3, random-medium: 3, random-dense: 3, nonconvex: 3, narrow: 6,
                   parking: 4, bugtrap: 2, warehouse: 4, bench-mr: 4, reverse: 12, tight: 6}   # bench-mr: q0 of each of its 4 maps
seeds: [0, 1, 2]
budgets: [2.0]
suite_budgets:   # Bench-MR's own time limits on its worlds (15 s Reeds-Shepp, 45 s Dubins planners)
  bench-mr: {"-dubins": 45, "-rs": 15, "": 15}
quick:
  planners: [{name: star}, {name: hybrid-astar}, {name: ompl-rrtconnect-rs}, {name: ompl-rrtstar-rs}]
  suites: [paper, narrow, bench-mr]
  # bench-mr: parking1-q0 (first) is solved by none of these in seconds; parking2-q0 (second) by Hybrid A* and
  # RRT-Connect in about 0.5 s each, so the quick table has a Bench-MR row with numbers
  scenes_per_suite: {paper: 2, narrow: 1, bench-mr: 2}
  seeds: [0, 1]
  budgets: [1.0]
  suite_budgets: {bench-mr: {"": 2.0}}
