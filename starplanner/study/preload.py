"""Imported once by the study's forkserver, before it forks a child per run: every planner's modules, OMPL
included, so that no run's planning time contains an import (a child inherits what its server imported).

Without it, the first `plan` in each child imported OMPL (about 13 ms: star-plus's obstacle-free distance and
every OMPL baseline) and the star planners' modules inside the timed call, which a study that starts a fresh
child per run charged to every run. Importing the planners is not enough: star-plus imports its phases
(`starplanner.plus.direct`, `.guides`, `.endphase`, `.ends`, `.gates`, `.improve`) inside `plan_plus` (they
import the run module, so a module-level import would be a cycle), and the `+shortcut` post-processor imports
them on its first call; in a fresh child that cost star-plus 30-50 ms a run (measured on the hard suites, one
process alone). So every module of the planning packages is imported here, by walking them: a phase added
later is covered without a list to keep (`tests/test_study_preload.py` checks that no plan imports anything).
"""

import importlib
import pkgutil

import ompl.base  # noqa: F401
import ompl.geometric  # noqa: F401

import starplanner
import starplanner.study.execute  # noqa: F401

PLANNING_PACKAGES = ("starplanner.plus", "starplanner.star", "starplanner.steering", "starplanner.collision")


def _import_all(package: str) -> None:
    pkg = importlib.import_module(package)
    for info in pkgutil.walk_packages(pkg.__path__, package + "."):
        importlib.import_module(info.name)


for _package in PLANNING_PACKAGES:
    _import_all(_package)
starplanner.planners()  # the core planners and every entry point's
