"""Baseline planners (OMPL, Hybrid A*, Laumond-style) on the shared interface.

Importing this package registers them; the core finds it through the `starplanner.planners` entry point.
"""

from starplanner_baselines import hybrid_astar, laumond, ompl_planners  # noqa: F401
