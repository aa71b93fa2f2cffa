name: reverse
description: "Beyond the paper: legs of PS driven in reverse (star-reverse) against the paper's turn on the spot (star)"
kind: reverse_legs
scene: reverse/bay-out-2.2x4.json
examples: [reverse/bay-out-2.2x4.json, reverse/dead-end-bend-1.6.json,
           reverse/dead-end-to-bay.json]
planners:
  "star": {name: star}   # the project's planner (minimal Star rule), not the paper as printed (star-paper)
  "star-reverse": {name: star-reverse}
# scene groups for the table: suites of starplanner/suites/builtin.py; `random` is random_scene(seed) for
# seeds 0..n-1, the 200 random scenes of issue 3's report (random start and goal headings)
groups: {reverse: 12, parking: 4, warehouse: 4, bugtrap: 2, paper: 2, random: 200}
