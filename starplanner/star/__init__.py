"""The paper's planner, section 3, one stage a module: offset -> visibility -> shortest (PA) -> fillet (PS)
-> orientation (R-geodesics, the Star maneuver) -> assemble (PC), composed by pipeline (`plan_pipeline`)."""
