"""The study's forkserver preload (`starplanner.study.preload`) leaves no import and no compilation inside a
timed plan.

Every study run is a child forked from a server that imported the preload; whatever a planner imports on its
first `plan` is charged to that run's planning time. star-plus imports its phases inside `plan_plus`, and the
`+shortcut` post-processor imports them on first use: before the preload walked the planning packages, that cost
star-plus 30-50 ms a run. Checked in a fresh interpreter (this one has imported everything already)."""

import json
import subprocess
import sys

import pytest

# the planners and post-processors the committed studies run (experiments/configs), on scenes where each
# plans past its first phase (a bay and a slot: star-plus reaches its end phase; a forward-only car: the Dubins
# kernels), with a short budget
SCRIPT = r"""
import json, sys
from numba.core.registry import CPUDispatcher
import starplanner.study.preload
from starplanner.registry import get_planner
from starplanner.suites import suite
OURS = ("starplanner", "starplanner_baselines")

def kernels():
    # every compiled kernel our modules hold, and how many signatures it has compiled or loaded so far
    return {f"{m}.{k}": len(v.signatures) for m, mod in list(sys.modules.items()) if m.split(".")[0] in OURS
            for k, v in list(vars(mod).items()) if isinstance(v, CPUDispatcher)}

import shapely
from starplanner.scene import Pose, Scene, Vehicle
# integers where a scene file may hold them (poses, the turning radius): a kernel given an int compiles anew
ints = Scene.build("ints", (0, 0, 20, 20), (shapely.box(9, 3, 11, 17),), Vehicle(1, 0.6, 1), Pose(3, 10, 0),
                   Pose(17, 10, 0))
bay_ints = Scene.build("bay-ints", (0, 0, 12, 8), (shapely.box(4, 0, 5.2, 3), shapely.box(6.8, 0, 8, 3)),
                       Vehicle(1, 0.6, 1), Pose(6, 1, 2), Pose(2, 6, 0))
bay = suite("hard-bays")[2]
scenes = (bay, suite("hard-forward")[0], suite("hard-slots")[0], ints, bay_ints)
out = {}
for name, params in json.loads(sys.argv[1]):
    planner = get_planner(name, **params)
    before, compiled = set(sys.modules), kernels()
    for scene in scenes:
        planner.plan(scene, time_limit=0.3, seed=0)
    out[name + json.dumps(params)] = sorted(
        [m for m in set(sys.modules) - before if m.split(".")[0] in OURS + ("ompl",)]
        + [k for k, n in kernels().items() if n > compiled.get(k, 0)])
print(json.dumps(out))
"""

PLANNERS = [("star-plus", {}), ("star-plus", {"anytime": True}), ("star", {}), ("star-paper", {}),
            ("star-reverse", {}), ("hybrid-astar", {}), ("hybrid-astar+shortcut", {}), ("laumond", {}),
            ("ompl-rrtconnect-rs", {"simplify": True}), ("ompl-rrtconnect-rs+shortcut", {}),
            ("ompl-rrtstar-rs", {})]


@pytest.mark.slow
def test_no_plan_imports_a_module_or_compiles_a_kernel_after_the_preload():
    done = subprocess.run([sys.executable, "-c", SCRIPT, json.dumps(PLANNERS)], capture_output=True, text=True,
                          timeout=300, check=True)
    imported = json.loads(done.stdout.strip().splitlines()[-1])
    assert len(imported) == len(PLANNERS)
    assert {k: v for k, v in imported.items() if v} == {}
