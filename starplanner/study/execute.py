"""One run of a study, in isolation: build the scene and planner from a plain-dict spec, plan, score.

Every run happens in a child process (a forkserver child that has imported OMPL and every planner already,
`preload`; or, in a daemonic process such as a default Dask worker, `python -m starplanner.study.execute`), so a
native crash or a hang in one run is recorded as that run's failure and the study goes on; the parent enforces
the time limit from outside (budget x 1.5 + grace) and kills what overruns. Metrics are computed by the framework
(`starplanner.metrics.evaluate`), never by the planner. This module is in the installed package, so a Dask
scheduler and workers with only `pip install starplanner[cluster]` can run any study.
"""

from __future__ import annotations

import functools
import json
import multiprocessing as mp
import os
import platform
import resource
import subprocess
import sys
import time
import traceback
from typing import Any

from starplanner.headless import headless
from starplanner.planner import FAILED, TIMEOUT
from starplanner.study.spec import METRIC_NAMES, RunSpec, outcome


def execute(spec: RunSpec) -> dict:
    """One run, in-process: build the scene and planner from the spec, plan, score with the shared metrics."""
    from starplanner.registry import get_planner, load_plugin

    for mod in spec.plugins:
        load_plugin(mod)
    from starplanner.metrics import evaluate
    from starplanner.scene import scene_from_dict

    scene = scene_from_dict(spec.scene_dict)
    planner = get_planner(spec.planner, **spec.params)
    t0, c0 = time.perf_counter(), _cpu_seconds()
    result = planner.plan(scene, time_limit=spec.budget, seed=spec.seed)
    wall, cpu = time.perf_counter() - t0, _cpu_seconds() - c0
    values: dict[str, Any] = {"validator_rejected": result.validator_rejected, "cpu_time_s": cpu, **_where(spec)}
    if result.solved:
        m = evaluate(result.path, scene).as_dict()
        values.update({column: m[field] for field, column in METRIC_NAMES.items()})
        values["path"] = json.dumps(result.path.to_dict())
    values["convergence"] = json.dumps([list(c) for c in result.convergence]) if result.convergence else None
    values["pa_source"] = result.source if spec.planner.startswith("star") else None
    return outcome(result.status, result.reason, result.planning_time, wall, **values)


def _cpu_seconds() -> float:
    """User and system CPU time of this process and of its finished children (a planner's forked stages), s."""
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


@functools.cache
def cpu_model() -> str:
    """The machine's processor as /proc/cpuinfo names it (the platform's name where there is none)."""
    try:
        for line in open("/proc/cpuinfo", encoding="utf-8", errors="replace"):
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _where(spec: RunSpec) -> dict[str, Any]:
    """Where a run ran: beside how many others, on how many cores of which processor."""
    return {"workers": spec.workers, "cores": os.cpu_count(), "cpu_model": cpu_model()}


def _child(spec: RunSpec, conn) -> None:
    headless()
    try:
        conn.send(("ok", execute(spec)))
    except Exception:  # the parent records it; the study goes on
        conn.send(("error", traceback.format_exc(limit=4)))
    finally:
        conn.close()


_CTX = None


def _context():
    global _CTX
    if _CTX is None:
        _CTX = mp.get_context("forkserver")
        _CTX.set_forkserver_preload(["starplanner.study.preload"])  # every planner and OMPL, imported once
    return _CTX


def run_isolated(spec: RunSpec, grace: float = 10.0) -> dict:
    """One run in its own process, killed from outside if it overruns (after 1.5 x its budget + `grace` s);
    crashes become that run's failure.

    A forkserver child where this process may have children; in a daemonic process (a Dask worker started
    with the default `distributed.worker.daemon: true`) a plain subprocess running this module."""
    limit = 1.5 * spec.budget + grace
    t0 = time.perf_counter()
    if mp.current_process().daemon:
        msg, exitcode, hung = _via_subprocess(spec, limit)
    else:
        msg, exitcode, hung = _via_forkserver(spec, limit)
    wall = time.perf_counter() - t0
    if msg is None:
        if hung:
            why, status = f"hung: killed after {limit:.0f} s (budget {spec.budget:g} s)", TIMEOUT
        elif exitcode is not None and exitcode < 0:
            why, status = f"crashed: killed by signal {-exitcode}", FAILED
        else:
            why, status = f"crashed: exit code {exitcode}", FAILED
        return outcome(status, why, wall, wall, **_where(spec))
    kind, payload = msg
    if kind == "error":
        return outcome(FAILED, "raised: " + payload.strip().splitlines()[-1], wall, wall, **_where(spec))
    return payload


def _via_forkserver(spec: RunSpec, limit: float):
    ctx = _context()
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(spec, child), daemon=True)
    proc.start()
    child.close()
    msg, hung = None, False
    if parent.poll(limit):
        try:
            msg = parent.recv()
        except EOFError:
            msg = None
    else:
        hung = True
    proc.join(timeout=0 if hung else 5)
    if proc.is_alive():
        proc.kill()
        proc.join()
    return msg, proc.exitcode, hung


def _via_subprocess(spec: RunSpec, limit: float):
    try:
        done = subprocess.run([sys.executable, "-m", "starplanner.study.execute"], input=spec.to_json().encode(),
                              capture_output=True, timeout=limit)
    except subprocess.TimeoutExpired:
        return None, None, True
    if done.returncode != 0 or not done.stdout:
        return None, done.returncode, False
    return tuple(json.loads(done.stdout.decode().strip().splitlines()[-1])), 0, False


if __name__ == "__main__":  # one isolated run: spec as JSON on stdin, ("ok"|"error", payload) on stdout
    headless()
    import starplanner.study.preload  # noqa: F401  (what a forkserver child inherits: no import inside the timed plan)
    _spec = RunSpec.from_json(sys.stdin.read())
    try:
        _out = ("ok", execute(_spec))
    except Exception:
        _out = ("error", traceback.format_exc(limit=4))
    sys.stdout.write("\n" + json.dumps(_out) + "\n")
