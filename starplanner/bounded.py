"""One uninterruptible call under a termination condition: run it in a forked child that is killed at the deadline.

Some work is a single call into a C library that no Python check can interrupt (a GEOS buffer of a polygon with
tens of thousands of vertices takes minutes). `call_within(stop, fn, *args)` runs `fn(*args)` in a child forked
from this process, hands back its result through a pipe, and kills the child when `stop`'s deadline passes
first (returning `TIMED_OUT`). Where there is no deadline, no `fork` start method, or this process is daemonic
(it may not have children), the call runs here, unbounded. Exceptions raised in the child are raised here.
"""

from __future__ import annotations

import multiprocessing as mp
from collections.abc import Callable
from typing import Any

TIMED_OUT = object()  # what `call_within` returns when the deadline passed first


def _child(conn, fn: Callable, args: tuple) -> None:
    try:
        conn.send((True, fn(*args)))
    except Exception as exc:  # noqa: BLE001  (handed to the parent, which raises it)
        conn.send((False, exc))
    finally:
        conn.close()


def can_bound() -> bool:
    """Whether `call_within` can bound a call here (a fork start method, and a process that may have children)."""
    return "fork" in mp.get_all_start_methods() and not mp.current_process().daemon


def call_within(stop, fn: Callable, *args: Any) -> Any:
    """`fn(*args)`, or TIMED_OUT when `stop` (a `starplanner.planner.Termination`) expires first."""
    if stop.deadline is None or not can_bound():
        return fn(*args)
    fork = mp.get_context("fork")
    recv, send = fork.Pipe(duplex=False)
    proc = fork.Process(target=_child, args=(send, fn, args), daemon=True)
    proc.start()
    send.close()
    try:
        if not recv.poll(stop.remaining()):
            return TIMED_OUT
        ok, value = recv.recv()
    except EOFError:
        raise RuntimeError(f"the child running {getattr(fn, '__name__', fn)} died without an answer") from None
    finally:
        if proc.is_alive():
            proc.kill()
        proc.join()
        recv.close()
    if not ok:
        raise value
    return value
