"""Imported once by the study's forkserver, before it forks a child per run: every planner's modules, OMPL
included, so that no run's planning time contains an import (a child inherits what its server imported).

Without it, the first `plan` in each child imported OMPL (about 13 ms: star-plus's obstacle-free distance and
every OMPL baseline) and the star planners' modules inside the timed call, which a study that starts a fresh
child per run charged to every run.
"""

import ompl.base  # noqa: F401
import ompl.geometric  # noqa: F401

import starplanner
import starplanner.study.execute  # noqa: F401

starplanner.planners()  # the core planners and every entry point's
