name: fig3
description: "Fig. 3: the three-polygon environment with its offset polygons (eqs. 1-5), each polygon's z"
kind: offsets
scene: three_polygons.json
mitre_limit: null   # the paper keeps every vertex
