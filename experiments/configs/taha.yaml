name: taha
description: "Taha report: Taha as printed, with a full backward pass, and Dijkstra on appendix I's matrix of 200 random scenes"
kind: taha_report
scenes: 200          # random_scene(seed), seeds 0..199
mitre_limit: null    # star-paper's offsets: every mitre vertex kept
