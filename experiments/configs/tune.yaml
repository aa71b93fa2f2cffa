name: tune
description: "Tuning the baselines' main parameters on the tuning suites (hard, never held-out), the study's 2 s budget"
# `python -m experiments.run tune` runs this (resumable; per-run file paper_figures/tune/runs.csv.gz, committed)
# and chooses each planner's configuration by one rule (`experiments/tune.py`): the lowest mean, over the tuning
# suites (every suite weighing the same) and their scenes, of the median over seeds of length / the shortest
# length any tuning run found on that scene, a failure counting as 2. The chosen parameters are the `-tuned` rows of compare.yaml (a test checks they match).
# The design, the same for every planner: OMPL's default (or ours for Hybrid A*) and each main parameter moved a
# step from it (either way where there is room: OMPL's rewire factor 1.1 sits next to its floor 1.0, so RRT*'s only
# goes up; Hybrid A*'s heading bins change nothing at its step, so its heuristic weight and reverse penalty, set on
# the older suites, take those slots), at most six configurations a planner (star-plus's constants were set by
# hand on the same suites and the older ones over several rounds, with no record of how many tries each had: a
# larger search than this, as docs/results.md says). Raw planners: OMPL's simplifier and star-plus's
# shortener are post-processing added on top of whatever configuration is chosen. `range_scale` is a factor of
# OMPL's default range (a fifth of the space's extent), so one value suits scenes of any size.
planners:
  - {name: ompl-rrtstar-rs, label: "ompl-rrtstar-rs"}
  - {name: ompl-rrtstar-rs, params: {range_scale: 0.5}, label: "ompl-rrtstar-rs:range_scale=0.5"}
  - {name: ompl-rrtstar-rs, params: {range_scale: 2.0}, label: "ompl-rrtstar-rs:range_scale=2"}
  - {name: ompl-rrtstar-rs, params: {goal_bias: 0.01}, label: "ompl-rrtstar-rs:goal_bias=0.01"}
  - {name: ompl-rrtstar-rs, params: {goal_bias: 0.2}, label: "ompl-rrtstar-rs:goal_bias=0.2"}
  - {name: ompl-rrtstar-rs, params: {rewire_factor: 2.0}, label: "ompl-rrtstar-rs:rewire_factor=2"}
  - {name: ompl-informedrrtstar-rs, label: "ompl-informedrrtstar-rs"}
  - {name: ompl-informedrrtstar-rs, params: {range_scale: 0.5}, label: "ompl-informedrrtstar-rs:range_scale=0.5"}
  - {name: ompl-informedrrtstar-rs, params: {range_scale: 2.0}, label: "ompl-informedrrtstar-rs:range_scale=2"}
  - {name: ompl-informedrrtstar-rs, params: {goal_bias: 0.01}, label: "ompl-informedrrtstar-rs:goal_bias=0.01"}
  - {name: ompl-informedrrtstar-rs, params: {goal_bias: 0.2}, label: "ompl-informedrrtstar-rs:goal_bias=0.2"}
  - {name: ompl-informedrrtstar-rs, params: {rewire_factor: 2.0}, label: "ompl-informedrrtstar-rs:rewire_factor=2"}
  - {name: ompl-bitstar-rs, label: "ompl-bitstar-rs"}
  - {name: ompl-bitstar-rs, params: {samples_per_batch: 50}, label: "ompl-bitstar-rs:samples_per_batch=50"}
  - {name: ompl-bitstar-rs, params: {samples_per_batch: 200}, label: "ompl-bitstar-rs:samples_per_batch=200"}
  - {name: ompl-bitstar-rs, params: {samples_per_batch: 400}, label: "ompl-bitstar-rs:samples_per_batch=400"}
  - {name: ompl-bitstar-rs, params: {rewire_factor: 1.0}, label: "ompl-bitstar-rs:rewire_factor=1"}
  - {name: ompl-bitstar-rs, params: {rewire_factor: 2.0}, label: "ompl-bitstar-rs:rewire_factor=2"}
  - {name: ompl-rrtconnect-rs, label: "ompl-rrtconnect-rs"}
  - {name: ompl-rrtconnect-rs, params: {range_scale: 0.25}, label: "ompl-rrtconnect-rs:range_scale=0.25"}
  - {name: ompl-rrtconnect-rs, params: {range_scale: 0.5}, label: "ompl-rrtconnect-rs:range_scale=0.5"}
  - {name: ompl-rrtconnect-rs, params: {range_scale: 2.0}, label: "ompl-rrtconnect-rs:range_scale=2"}
  - {name: ompl-rrtconnect-rs, params: {range_scale: 4.0}, label: "ompl-rrtconnect-rs:range_scale=4"}
  - {name: hybrid-astar, label: "hybrid-astar"}
  - {name: hybrid-astar, params: {resolution_scale: 0.5}, label: "hybrid-astar:resolution_scale=0.5"}
  - {name: hybrid-astar, params: {resolution_scale: 0.75}, label: "hybrid-astar:resolution_scale=0.75"}
  - {name: hybrid-astar, params: {resolution_scale: 1.5}, label: "hybrid-astar:resolution_scale=1.5"}
  - {name: hybrid-astar, params: {heuristic_weight: 1.0}, label: "hybrid-astar:heuristic_weight=1"}
  - {name: hybrid-astar, params: {reverse_penalty: 1.0}, label: "hybrid-astar:reverse_penalty=1"}
# the tuning suites: the hard suites star-plus was tuned on (hard-forward left out: the Reeds-Shepp planners cannot
# attempt it), three scenes each
suites: [hard-gaps, hard-diagonal, hard-bays, hard-parallel, hard-deadends, hard-racks, hard-clutter, hard-axle,
         hard-slots, narrow]
scenes_per_suite: 3
seeds: [0, 1]
budgets: [2.0]
