name: fig4
description: "Fig. 4: the preliminary shortest path PA through the offset environment (Taha's algorithm, appendix I)"
kind: preliminary_path
scene: three_polygons.json
mitre_limit: null
