"""OMPL's planners as the baselines offer them: each algorithm's OMPL class, whether it is asymptotically optimal,
and what it needs or allows (tracing its improvements, a symmetric space, the parameters a study may tune)."""

from __future__ import annotations

TUNABLE = {"range": "setRange", "goal_bias": "setGoalBias", "rewire_factor": "setRewireFactor",
           "samples_per_batch": "setSamplesPerBatch"}  # parameter -> OMPL's setter (a planner without it refuses it)
PLANNERS = {
    "rrtstar": ("RRTstar", True, "RRT* (Karaman & Frazzoli 2011)"),
    "informedrrtstar": ("InformedRRTstar", True, "Informed RRT* (Gammell et al. 2014)"),
    "sorrtstar": ("SORRTstar", True, "Sorted Informed RRT*"),
    "bitstar": ("BITstar", True, "Batch Informed Trees (Gammell et al. 2015)"),
    "aorrtc": ("AORRTC", True, "Asymptotically optimal RRT-Connect"),
    "prmstar": ("PRMstar", True, "PRM* (asymptotically optimal roadmap)"),
    "prm": ("PRM", False, "Probabilistic roadmap (Kavraki et al. 1996)"),
    "fmt": ("FMT", True, "Fast Marching Tree (Janson et al. 2015)"),
    "bfmt": ("BFMT", True, "Bidirectional FMT*"),
    "rrtconnect": ("RRTConnect", False, "RRT-Connect (Kuffner & LaValle 2000), first solution"),
    "rrt": ("RRT", False, "RRT (LaValle 1998), first solution"),
    "kpiece1": ("KPIECE1", False, "KPIECE (Sucan & Kavraki 2009), first solution"),
    "bkpiece1": ("BKPIECE1", False, "Bidirectional KPIECE, first solution"),
    "lbkpiece1": ("LBKPIECE1", False, "Lazy bidirectional KPIECE, first solution"),
}
# Anytime planners whose best cost is bound (`bestCost()`) and whose best path can be traced in their planner
# data: each improvement is recorded with its path. AORRTC has a bestCost but no traceable goal vertex. BIT* is
# stopped at each improvement instead (its planner data must not be read, see `ompl_budget.stop_on_improvements`).
TRACED = {"rrtstar", "informedrrtstar", "sorrtstar"}
WITH_BEST_COST = TRACED | {"aorrtc"}
STOPPING = {"bitstar"}
# Roadmaps: OMPL's solve() runs a solution thread that a Python condition deadlocks (see ompl_budget).
ROADMAPS = {"prm", "prmstar"}
# Bidirectional planners grow a tree from the goal and use its motions in the opposite direction, and roadmaps
# use each edge both ways: only right on a symmetric space (on asymmetric Dubins they return colliding paths).
BIDIRECTIONAL = {"rrtconnect", "bkpiece1", "lbkpiece1", "bfmt", "aorrtc"}
SYMMETRIC_ONLY = BIDIRECTIONAL | ROADMAPS

__all__ = ["BIDIRECTIONAL", "PLANNERS", "ROADMAPS", "STOPPING", "SYMMETRIC_ONLY", "TRACED", "TUNABLE",
           "WITH_BEST_COST"]
