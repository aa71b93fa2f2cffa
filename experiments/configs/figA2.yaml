name: figA2
description: "Fig. A2 and Tables I-II: appendix I's node numbering (K = 25) and Taha's labels [u_i, j]"
kind: preliminary_path
scene: scenes/three_polygons.json
mitre_limit: null
labels: true
