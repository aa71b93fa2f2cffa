"""One uninterruptible call under a termination condition and a memory cap: run it in a forked child that is
killed at the deadline and may not grow past CHILD_MEMORY_CAP.

Some work is a single call into a C library that no Python check can interrupt (a GEOS buffer of a polygon with
tens of thousands of vertices takes minutes and gigabytes). `call_within(stop, fn, *args)` runs `fn(*args)` in a
child forked from this process, hands back its result through a pipe, and kills the child when `stop`'s
deadline passes first (returning `TIMED_OUT`). The child's address space may grow by at most CHILD_MEMORY_CAP
beyond what it inherits (RLIMIT_AS); past it the call raises `OutOfMemory` here (one line: what needed more).
Where there is no deadline, no `fork` start method, or this process is daemonic (it may not have children), the
call runs here, unbounded. Other exceptions raised in the child are raised here.

`polygon_work(polygons)` estimates, in seconds, what GEOS's buffers and unions of the polygons cost (linear in
their vertices, quadratic in the largest polygons' on spiky ones), so callers fork only the calls that are
worth a child (`HEAVY_WORK`: about 50 ms of forking and handing the result back).
"""

from __future__ import annotations

import multiprocessing as mp
import os
from collections.abc import Callable
from typing import Any

TIMED_OUT = object()  # what `call_within` returns when the deadline passed first

#: bytes a forked child's address space may grow past what it inherits (its peak RSS stays below this plus the
#: parent's): 1 GiB, so that a planner and its child stay well under 2 GB
CHILD_MEMORY_CAP = 1 << 30

#: seconds of estimated work (`polygon_work`) above which a bounded stage runs in a child
HEAVY_WORK = 0.15

_PER_VERTEX = 3e-5  # s: buffer and union of convex polygons (measured: 5,000 vertices in 625 polygons, 0.15 s)
_PER_VERTEX_PAIR = 4e-7  # s: a mitre buffer of n random spikes grows as n^2 (5,000 vertices: 10 s)


class OutOfMemory(MemoryError):
    """The child needed more than CHILD_MEMORY_CAP: the work was refused, not half done."""


def polygon_work(polygons) -> float:
    """Estimated seconds of GEOS work (buffers, unions) on these polygons (see the module's docstring)."""
    total = pairs = 0.0
    for p in polygons:
        n = len(p.exterior.coords) + sum(len(r.coords) for r in p.interiors)
        total += n
        pairs += float(n) * n
    return _PER_VERTEX * total + _PER_VERTEX_PAIR * pairs


def _virtual_size() -> int | None:
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return None


def _cap_memory(cap: int) -> None:
    """Limit this (child) process's address space to what it has now plus `cap`."""
    import resource

    now = _virtual_size()
    if now is None:
        return
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    want = now + cap
    if hard != resource.RLIM_INFINITY:
        want = min(want, hard)
    if soft == resource.RLIM_INFINITY or want < soft:
        resource.setrlimit(resource.RLIMIT_AS, (want, hard))


def _out_of_memory(exc: BaseException) -> bool:
    return isinstance(exc, MemoryError) or "bad_alloc" in str(exc)


def _child(conn, fn: Callable, args: tuple, cap: int) -> None:
    try:
        _cap_memory(cap)
        conn.send((True, fn(*args)))
    except Exception as exc:  # noqa: BLE001  (handed to the parent, which raises it)
        if _out_of_memory(exc):
            exc = OutOfMemory(f"{getattr(fn, '__name__', fn)} needs more than {cap / (1 << 30):.3g} GiB of memory "
                              "(the cap of a bounded stage): refused")
        try:
            conn.send((False, exc))
        except Exception:  # noqa: BLE001  (an exception that cannot be pickled: its text)
            conn.send((False, RuntimeError(str(exc))))
    finally:
        conn.close()


def can_bound() -> bool:
    """Whether `call_within` can bound a call here (a fork start method, and a process that may have children)."""
    return "fork" in mp.get_all_start_methods() and not mp.current_process().daemon


def call_within(stop, fn: Callable, *args: Any, memory_cap: int = CHILD_MEMORY_CAP) -> Any:
    """`fn(*args)`, or TIMED_OUT when `stop` (a `starplanner.planner.Termination`) expires first; OutOfMemory
    when the child needs more than `memory_cap` bytes."""
    if stop.deadline is None or not can_bound():
        return fn(*args)
    fork = mp.get_context("fork")
    recv, send = fork.Pipe(duplex=False)
    proc = fork.Process(target=_child, args=(send, fn, args, memory_cap), daemon=True)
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
