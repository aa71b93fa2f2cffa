name: fig10
description: "Fig. 10: the start maneuver of fig. 9 enlarged, paper rule (2^n arcs) beside the minimal rule"
kind: star_detail
scene: fig9.json
planners:
  paper: {name: star-paper}
  minimal: {name: star, params: {rule: minimal, mitre_limit: null}}   # same offsets, so the same PS
paper:   # the values printed in the paper's text for fig. 10
  theta_path: 109.544
  theta_i: -90
  beta: 160.456
  alpha_i: 19.544
  d_min: 0.82
  R: 1
  alpha_min: 101.296
  n: 2
  alpha: 138.75
  r_min: 0.39
