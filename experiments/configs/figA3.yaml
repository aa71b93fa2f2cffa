name: figA3
description: "Fig. A3: reorientation from -90 deg to 45 deg on the spot for n = 1 and n = 2 (appendix II)"
kind: reorientation
figA3: {theta_i: -90, theta_path: 45, R: 1}   # appendix II's example (R not printed)
ns: [1, 2]
