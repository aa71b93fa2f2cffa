name: figA2
description: "Fig. A2: appendix I's node numbering (K = 25) and Taha's final labels [u_i, j] on the three-polygon scene (Tables I-II: run `tables`)"
kind: preliminary_path
scene: scenes/three_polygons.json
mitre_limit: null
labels: true
