name: tables
description: "Tables I-III: Taha's labels on the reconstructed fig. A1 scene after vertices 8 and 9; eq. A7's alpha_n"
kind: tables
scene: figA1.json
mitre_limit: null    # the paper keeps every vertex
figA3: {theta_i: -90, theta_path: 45, R: 1}   # appendix II's example (R not printed)
