name: fig11
description: "Fig. 11: the three-polygon environment, start (1, 1, 0 deg), goal (23, 18, 0 deg): PC over PA"
kind: pipeline
scene: three_polygons.json
planner: {name: star-paper}
title: "Fig. 11: shortest path that satisfies the curvature restriction"
show_ps: false
pa_alpha: 0.5
footprints: 14
