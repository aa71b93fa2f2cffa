"""The README's cluster recipe, for real: a `dask scheduler` and `dask worker`s started from their console scripts in
a folder of their own with no PYTHONPATH (they have only the installed package), and `starplanner compare` on two
scene files through them, a planner plugin file included."""

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]


def _dask_command() -> list[str]:
    script = Path(sys.executable).parent / "dask"
    return [str(script)] if script.exists() else [sys.executable, "-m", "dask"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for_address(scheduler_file: Path, proc: subprocess.Popen, timeout: float = 60.0) -> str:
    """The scheduler's address once it has written its file and accepts connections."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if proc.poll() is not None:
            raise RuntimeError(f"the scheduler exited with {proc.returncode}")
        try:
            address = json.loads(scheduler_file.read_text())["address"]
        except (OSError, ValueError, KeyError):
            time.sleep(0.2)
            continue
        host, port = address.removeprefix("tcp://").rsplit(":", 1)
        try:
            socket.create_connection((host, int(port)), timeout=1).close()
            return address
        except OSError:
            time.sleep(0.2)
    raise TimeoutError("the scheduler did not come up")


def _stop(proc: subprocess.Popen) -> None:
    """End a process started here and everything in its session (a worker's nanny and its workers)."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGTERM)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=15)


@pytest.mark.slow
@pytest.mark.parametrize("daemon", ["True", "False"], ids=["daemonic-workers", "forkserver-workers"])
def test_compare_runs_on_a_cluster_whose_workers_have_only_the_installed_package(tmp_path, example_dict, daemon):
    pytest.importorskip("distributed")
    scenes = tmp_path / "scenes"
    for suite, obstacles in (("walls", example_dict["obstacles"]), ("open", [])):
        (scenes / suite).mkdir(parents=True)
        (scenes / suite / f"{suite}.json").write_text(json.dumps({**example_dict, "name": suite,
                                                                   "obstacles": obstacles}))
    cluster = tmp_path / "cluster"  # the scheduler's and workers' working folder: no checkout there
    cluster.mkdir()
    # no PYTHONPATH; daemonic workers (dask's default) isolate each run in a subprocess, the others in forkserver
    # children (the README's `distributed.worker.daemon: false`)
    bare = {**{k: v for k, v in os.environ.items() if k != "PYTHONPATH"}, "DASK_DISTRIBUTED__WORKER__DAEMON": daemon}
    scheduler_file = cluster / "scheduler.json"
    procs: list[subprocess.Popen] = []
    t0 = time.monotonic()
    try:
        procs.append(subprocess.Popen(
            [*_dask_command(), "scheduler", "--host", "127.0.0.1", "--port", str(_free_port()), "--no-dashboard",
             "--scheduler-file", str(scheduler_file)], cwd=cluster, env=bare, start_new_session=True,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        address = _wait_for_address(scheduler_file, procs[0])
        procs.append(subprocess.Popen(
            [*_dask_command(), "worker", address, "--nthreads", "1", "--nworkers", "2", "--no-dashboard",
             "--local-directory", str(cluster)], cwd=cluster, env=bare, start_new_session=True,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        out = tmp_path / "study"
        t1 = time.monotonic()
        # the client: this checkout's starplanner (PYTHONPATH), from yet another folder
        done = subprocess.run(
            [sys.executable, "-m", "starplanner", "compare", str(scenes / "*" / "*.json"), "--planners",
             "star,reeds-shepp,toy-straight-or-rs", "--plugin", str(ROOT / "examples" / "toy_planner.py"),
             "--scheduler", address, "--time-limit", "5", "--out", str(out)],
            cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(ROOT)}, capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr[-2000:]
        t2 = time.monotonic()
        from dask.distributed import Client

        with Client(address, timeout=10) as client:  # the runs were the cluster's tasks
            prefixes = client.run_on_scheduler(lambda dask_scheduler: sorted(dask_scheduler.task_prefixes))
            workers = client.scheduler_info()["workers"]
    finally:
        for p in reversed(procs):
            _stop(p)
    elapsed = time.monotonic() - t0
    assert "run" in prefixes and len(workers) == 2
    df = pd.read_parquet(out / "results.parquet").set_index(["scene", "planner"])
    assert len(df) == 6
    assert not df["reason"].fillna("").str.startswith(("raised", "crashed", "hung")).any(), df["reason"].tolist()
    status = df["status"].to_dict()
    assert status[("open", "star")] == status[("open", "reeds-shepp")] == "solved"
    assert status[("open", "toy-straight-or-rs")] == "solved"  # the plugin file reached the workers' runs
    assert status[("walls", "star")] == "solved" and df.loc[("walls", "star"), "valid"]
    assert status[("walls", "reeds-shepp")] == status[("walls", "toy-straight-or-rs")] == "failed"
    assert (out / "headline.md").exists() and (out / "summary.md").exists()
    print(f"cluster study: scheduler up in {t1 - t0:.1f} s, compare {t2 - t1:.1f} s, {elapsed:.1f} s in all")
