"""`plan` bounds every planner from outside: a planner that ignores its time limit is killed at 1.05 T + 0.3 s,
one that crashes is a failure, and a solved path whose file `check` would reject is written as a failure; Ctrl-C
and SIGTERM are one line and kill every child."""

import copy
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest
from conftest import EXAMPLE, ROOT

from starplanner import planners
from starplanner.bounded import descendants
from starplanner.cli import main
from starplanner.precision import MAX_EXTENT_RATIO

FAULTS = str(ROOT / "tests" / "plugins" / "faults.py")  # planners that misbehave on purpose
CLI = [sys.executable, "-m", "starplanner"]
# the families of the registered planners, each once (OMPL's on both state spaces)
FAMILIES = ["star", "star-paper", "star-reverse", "star-plus", "hybrid-astar", "laumond", "reeds-shepp",
            "ompl-rrtconnect-rs", "ompl-rrtconnect-dubins"]


@pytest.fixture
def scene_file(tmp_path):
    f = tmp_path / "s.json"
    f.write_text(json.dumps(EXAMPLE))
    return f


def test_a_planner_that_ignores_its_time_limit_is_killed_from_outside(scene_file, tmp_path, capsys):
    out = tmp_path / "p.json"
    before = set(descendants())  # this test process's own (another test's forkserver, say)
    t0 = time.perf_counter()
    code = main(["plan", str(scene_file), "--planner", "fault-hang", "--plugin", FAULTS, "--time-limit", "0.3",
                 "--out", str(out)])
    took = time.perf_counter() - t0
    # it came back (a planner that hangs never would): when it was killed is the run's own record below; the
    # wall clock of the whole command (loading the scene and the plugin too) depends on what shares the cores
    assert code == 1 and took < 0.3 + 5.0
    d = json.loads(out.read_text())
    assert d["status"] == "timeout" and d["reason"].startswith("killed from outside after 0.6")  # 1.05 x 0.3 + 0.3
    assert 0.615 <= d["planning_time_s"] <= 0.8
    assert "fault-hang: timeout: killed from outside" in capsys.readouterr().out
    assert set(descendants()) <= before  # the planner's child is gone


def test_a_planner_that_crashes_is_a_failure_with_its_signal(scene_file, tmp_path, capsys):
    out = tmp_path / "p.json"
    assert main(["plan", str(scene_file), "--planner", "fault-segfault", "--plugin", FAULTS, "--out", str(out)]) == 1
    d = json.loads(out.read_text())
    assert (d["status"], d["reason"]) == ("failed", "the planner crashed (signal 11)")
    assert d["primitives"] == [] and d["poses"] == []


def test_a_planner_that_raises_is_one_line_and_exit_2(scene_file, tmp_path, capsys):
    out = tmp_path / "p.json"
    assert main(["plan", str(scene_file), "--planner", "fault-raise", "--plugin", FAULTS, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == "error: plan: RuntimeError: planner bug\n" and not out.exists()


@pytest.fixture(scope="module")
def sly(tmp_path_factory):
    """A plugin planner whose path passes the validator but hides a 2.4 mm slide in 5 µm junction steps (the
    validator's limit is 6 µm a junction for the 0.6 m car)."""
    f = tmp_path_factory.mktemp("plugin") / "sly_planner.py"
    f.write_text(textwrap.dedent('''
        import math
        from starplanner import get_planner
        from starplanner.path import Path, Primitive
        from starplanner.planner import Planner, solved
        from starplanner.registry import register
        from starplanner.scene import Pose

        @register("test-sly", description="test only: a valid path slid sideways in steps and back")
        class Sly(Planner):
            def _solve(self, scene, stop, seed):
                prims = list(get_planner("star").plan(scene).path.primitives)
                a, b = prims[1].start, prims[-1].start
                nx, ny = -math.sin(a.theta), math.cos(a.theta)
                n, size = 240, 1.2e-3
                out = prims[:1] + [Primitive(Pose(a.x + nx * size * k / n, a.y + ny * size * k / n, a.theta), 0.0)
                                   for k in range(n)]
                out += [Primitive(Pose(p.start.x + nx * size, p.start.y + ny * size, p.start.theta), p.length,
                                  p.curvature, p.direction) for p in prims[1:-1]]
                out += [Primitive(Pose(b.x + nx * size * k / n, b.y + ny * size * k / n, b.theta), 0.0)
                        for k in range(n, 0, -1)]
                return solved(Path(out + prims[-1:]))
    '''))
    return str(f)


def test_a_solved_path_whose_file_check_rejects_is_written_as_a_failure(scene_file, tmp_path, sly, capsys):
    out = tmp_path / "p.json"
    assert main(["plan", str(scene_file), "--planner", "test-sly", "--plugin", sly, "--out", str(out)]) == 1
    d = json.loads(out.read_text())
    assert d["status"] == "failed" and d["primitives"] == []
    assert d["reason"].startswith("its path file would fail check: the junctions move the vehicle 0.0024 m")
    assert main(["check", str(scene_file), str(out)]) == 2  # no path in it: nothing to check


def _example_at(o: float) -> dict:
    d = copy.deepcopy(EXAMPLE)
    d["bounds"] = [o, o, o + 25, o + 20]
    d["obstacles"] = [[[x + o, y + o] for x, y in p] for p in d["obstacles"]]
    d["start"], d["goal"] = [o + 1, o + 1, 0], [o + 23, o + 18, 0]
    return d


def _solved_files_pass_check(tmp_path, scene: dict, names, capsys) -> int:
    """Plan with each planner, check each file it writes as solved; the number solved."""
    f = tmp_path / "scene.json"
    f.write_text(json.dumps(scene))
    solved = 0
    for name in names:
        out = tmp_path / f"{name}.json"
        code = main(["plan", str(f), "--planner", name, "--time-limit", "2", "--seed", "1", "--out", str(out)])
        status = json.loads(out.read_text())["status"]
        assert (code, status) in ((0, "solved"), (1, "failed"), (1, "timeout")), (name, code, status)
        if status == "solved":
            solved += 1
            assert main(["check", str(f), str(out)]) == 0, (name, capsys.readouterr().out)
    return solved


def test_plan_never_writes_solved_where_check_says_invalid(tmp_path, capsys):
    assert _solved_files_pass_check(tmp_path, EXAMPLE, FAMILIES, capsys) >= 7  # all but reeds-shepp, dubins maybe


@pytest.mark.slow
@pytest.mark.parametrize("fraction", [0.9, -0.9])
def test_plan_never_writes_solved_where_check_says_invalid_at_the_farthest_offset(tmp_path, capsys, fraction):
    scene = _example_at(fraction * MAX_EXTENT_RATIO * 0.6)  # 1.5e7 m: the farthest a 0.6 m car's scene may lie
    assert _solved_files_pass_check(tmp_path, scene, FAMILIES, capsys) >= 7


# -- every registered planner within 1.05 T + 0.5 s ---------------------------------------------------------

# Scenes where no planner can finish: the goal walled in (nothing to find, sampling planners sample on), and a
# wall 1 µm from the straight optimal path (SORRT* looped inside OMPL for 73 s at a 0.5 s limit).
UNREACHABLE = {**EXAMPLE, "name": "walled-in", "obstacles": [
    [[19, 15], [25, 15], [25, 16], [19, 16]], [[19, 15], [20, 15], [20, 20], [19, 20]]],
    "goal": [23, 18, 0]}
WALL = {"name": "wall-1um", "bounds": [0, 0, 20, 10], "obstacles": [[[0, 5.300001], [20, 5.300001], [20, 10],
                                                                      [0, 10]]],
        "vehicle": {"length": 1.0, "width": 0.6, "turning_radius": 1.0}, "start": [2, 5, 0], "goal": [18, 5, 0]}
THIN = {**EXAMPLE, "name": "thin-car", "vehicle": {"length": 1.0, "width": 1e-4, "turning_radius": 1.0}}

# Imports what `plan` would load lazily (every planner, OMPL), then times `main` from outside it: the time from
# the command's start (loading the scene, building the planner) to its return, without Python's own start-up.
_TIMED = """
import json, sys, time
import starplanner
from starplanner.cli import main
starplanner.planners()
t0 = time.perf_counter()
code = main(sys.argv[1:])
print(json.dumps({"code": code, "took": time.perf_counter() - t0}))
"""


def _timed_plan(tmp_path, scene: dict, name: str, limit: float) -> tuple[int, float, dict]:
    f = tmp_path / f"{scene['name']}.json"
    f.write_text(json.dumps(scene))
    out = tmp_path / f"{name}-{scene['name']}.json"
    done = subprocess.run([sys.executable, "-c", _TIMED, "plan", str(f), "--planner", name, "--time-limit",
                           str(limit), "--seed", "1", "--out", str(out)], capture_output=True, text=True,
                          timeout=120, cwd=ROOT)
    got = json.loads(done.stdout.strip().splitlines()[-1])
    return got["code"], got["took"], json.loads(out.read_text())


def _installed() -> list[str]:
    """The planners of the installed package (not the ones another test's plugin registered in this process)."""
    from starplanner import get_planner

    return sorted(n for n in planners() if type(get_planner(n)).__module__.startswith("starplanner."))


@pytest.mark.slow
@pytest.mark.parametrize("scene", [UNREACHABLE, WALL], ids=lambda s: s["name"])
@pytest.mark.parametrize("name", _installed())
def test_every_registered_planner_returns_within_the_bound(tmp_path, name, scene):
    limit = 1.0
    code, took, d = _timed_plan(tmp_path, scene, name, limit)
    assert code in (0, 1) and took <= 1.05 * limit + 0.5, (name, took, d["status"], d["reason"])


@pytest.mark.slow
def test_star_plus_on_a_thin_car_returns_within_the_bound(tmp_path):
    """1 m x 0.1 mm: star-plus overran its own 2 s limit (3.9 s); its time is its owner's, the bound is plan's."""
    code, took, d = _timed_plan(tmp_path, THIN, "star-plus", 2.0)
    assert code in (0, 1) and took <= 1.05 * 2.0 + 0.5, (took, d["status"], d["reason"])


# -- Ctrl-C and SIGTERM -----------------------------------------------------------------------------------------

def _children_of(proc: subprocess.Popen, timeout: float = 60.0) -> list[int]:
    """The command's children once it has started planning (it forks the planner's child)."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        kids = descendants(proc.pid)
        if kids:
            return kids
        time.sleep(0.05)
    raise AssertionError("the command started no child")


def _alive(pids) -> list[int]:
    out = []
    for pid in pids:
        try:
            with open(f"/proc/{pid}/stat") as f:
                if f.read().rsplit(")", 1)[1].split()[0] != "Z":
                    out.append(pid)
        except OSError:
            pass
    return out


@pytest.mark.skipif(not os.path.isdir("/proc"), reason="reads children from /proc")
@pytest.mark.parametrize("sig,code,said", [(signal.SIGINT, 130, "interrupted"), pytest.param(
    signal.SIGTERM, 143, "terminated", marks=pytest.mark.slow)])
def test_a_signal_during_plan_is_one_line_and_leaves_no_child(scene_file, tmp_path, sig, code, said):
    out = tmp_path / "p.json"
    proc = subprocess.Popen([*CLI, "plan", str(scene_file), "--planner", "fault-hang", "--plugin", FAULTS, "--out",
                             str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    kids = _children_of(proc)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=30)
    assert (proc.returncode, stderr) == (code, said + "\n")
    time.sleep(0.2)
    assert not _alive(kids) and not out.exists() and not list(tmp_path.glob(".*"))


@pytest.mark.slow
@pytest.mark.skipif(not os.path.isdir("/proc"), reason="reads children from /proc")
def test_ctrl_c_during_compare_is_one_line_and_leaves_no_child(scene_file, tmp_path):
    """The study's threads wait on runs killed at 1.5 x 30 + 10 s: Ctrl-C ends it at once, every run killed."""
    proc = subprocess.Popen([*CLI, "compare", str(scene_file), "--planners", "fault-hang,star", "--plugin", FAULTS,
                             "--time-limit", "30", "--seeds", "1", "--workers", "2", "--out", str(tmp_path / "study"),
                             "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    t0 = time.monotonic()
    while len(descendants(proc.pid)) < 3 and time.monotonic() - t0 < 90:  # the forkserver's run, at least
        time.sleep(0.1)
    kids = descendants(proc.pid)
    assert len(kids) >= 3
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=30)
    assert (proc.returncode, stderr) == (130, "interrupted\n")
    time.sleep(0.5)
    assert not _alive(kids)
