name: figA2
description: "Fig. A2: the shortest path between S and T on fig. A1's scene, appendix I's node numbering (K = 25) and Taha's final labels [u_i, j] (Tables I-II: run `tables`)"
kind: preliminary_path
# The paper: "In Figure A2 the minimal path obtained to connect the configurations given in Figure A1 is shown."
scene: figA1.json
mitre_limit: null
labels: true
