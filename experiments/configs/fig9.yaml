name: fig9
description: "Fig. 9: one obstacle, start (2, 2, -90 deg), goal (4, 4, 0 deg), R = 1 m: offset polygon, PA, PS, PC"
kind: pipeline
scene: fig9.json
planner: {name: star-paper}
title: "Fig. 9: complete path PC (paper's rules: Taha, 2^n-arc Star)"
