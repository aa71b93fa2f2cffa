"""Performance studies (`python -m experiments.run perf [--quick]`): each number is measured in one run against
a peer on the same inputs, with the machine and library versions recorded.

1. Shortest-path stage (obstacle polygons -> PA), `shortest_path`: ours (lazy A* on the reduced visibility
   graph, what the planner uses; and the full reduced graph + Dijkstra) against extremitypathfinder (optional:
   `pip install --no-deps extremitypathfinder numba llvmlite scipy`; its numpy<2 pin conflicts with pandas 3,
   and it runs under numpy 2 with numba, as it is meant to be run; its JIT is warmed up before timing) and a
   brute-force all-pairs visibility check, on seeded random maps; build and query time, peak memory, lengths.
   And the peer's intended use: prepare a map once, then k = 20 random start/goal queries on it (ours reuses
   its corners and segment tester the same way).
2. The star planner end to end on the comparison suites, `star`: median and p95 planning time, split by stage.
   Per scene as well as per suite (a suite's median pools scenes of very different sizes); and its time against
   map size.
3. Time to equal quality, `quality`: how long RRT*, Informed RRT*, BIT* and Hybrid A* need to reach a path as
   short as the star planner's.
4. Collision checking throughput, `checker` (medians of repeats): poses per second, vectorised and one at a time.
5. OMPL's motion checks, `ompl`: per-state (OMPL's discrete checks of a grown footprint) against batched (one
   sweep per motion, starplanner.motion) in one run: share of planning time in collision checking, motions
   checked per second, RRT* iterations per second, and the length RRT* and BIT* reach at 0.1 / 0.3 / 1 / 3 s;
   and a per-state RRT* given 20 s as the target a batched one given 3 s should reach.

`maps` holds the inputs (random maps, query points, the peer's environment, the scenes); `summary` the
`PerfSummary` the study writes as perf_summary.json and the README quotes; `runner` the study itself.

The peer is required: without extremitypathfinder (and networkx, which it imports) the study stops with a
message rather than report a NaN speed-up.
"""

from experiments.perf.maps import random_polygon_map
from experiments.perf.runner import run_perf
from experiments.perf.summary import PerfSummary

__all__ = ["PerfSummary", "random_polygon_map", "run_perf"]
