"""One uninterruptible call under a termination condition and a memory cap: run it in a forked child that is
killed at the deadline and may not grow past CHILD_MEMORY_CAP.

Some work is a single call into a C library that no Python check can interrupt (a GEOS buffer of a polygon with
tens of thousands of vertices takes minutes and gigabytes). `call_within(stop, fn, *args)` runs `fn(*args)` in a
child forked from this process, hands back its result through a pipe, and kills the child when `stop`'s
deadline passes first (returning `TIMED_OUT`). The child is forked with `os.fork` itself, not through
multiprocessing, so daemonic processes (a study's runs, Dask workers) bound their calls too. The child's address
space may grow by at most CHILD_MEMORY_CAP beyond what it inherits (RLIMIT_AS); past it the call raises
`OutOfMemory` here (one line: what needed more). Without a deadline, or without `os.fork`, the call runs here,
unbounded. Other exceptions raised in the child are raised here.

`polygon_work(polygons)` estimates, in seconds, what GEOS's buffers and unions of the polygons cost (linear in
their vertices, quadratic in the largest polygons' on spiky ones), so callers fork only the calls that are
worth a child (`HEAVY_WORK`: about 50 ms of forking and handing the result back).
"""

from __future__ import annotations

import os
import pickle
import select
import signal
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


def _answer(fn: Callable, args: tuple, cap: int) -> tuple[bool, Any]:
    """(True, fn(*args)) or (False, the exception), the child's side; running out of memory is OutOfMemory."""
    try:
        _cap_memory(cap)
        return True, fn(*args)
    except Exception as exc:  # noqa: BLE001  (handed to the parent, which raises it)
        if _out_of_memory(exc):
            exc = OutOfMemory(f"{getattr(fn, '__name__', fn)} needs more than {cap / (1 << 30):.3g} GiB of memory "
                              "(the cap of a bounded stage): refused")
        return False, exc


def _child(w: int, fn: Callable, args: tuple, cap: int) -> None:
    """In the forked child: compute, pickle the answer into the pipe, and leave without running anything of the
    parent's (atexit handlers, buffered output)."""
    code = 0
    try:
        answer = _answer(fn, args, cap)
        try:
            data = pickle.dumps(answer)
        except Exception as exc:  # noqa: BLE001  (an answer that cannot be pickled: its text)
            data = pickle.dumps((False, RuntimeError(f"{getattr(fn, '__name__', fn)}: {exc}")))
        with os.fdopen(w, "wb") as f:
            f.write(data)
    except BaseException:  # noqa: BLE001
        code = 1
    finally:
        os._exit(code)


def can_bound() -> bool:
    """Whether `call_within` can bound a call here: a POSIX fork (daemonic processes too, such as a study's
    run or a Dask worker: the child is forked directly, not through multiprocessing)."""
    return hasattr(os, "fork")


def call_within(stop, fn: Callable, *args: Any, memory_cap: int = CHILD_MEMORY_CAP) -> Any:
    """`fn(*args)`, or TIMED_OUT when `stop` (a `starplanner.planner.Termination`) expires first; OutOfMemory
    when the child needs more than `memory_cap` bytes."""
    if stop.deadline is None or not can_bound():
        return fn(*args)
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child
        os.close(r)
        _child(w, fn, args, memory_cap)
    os.close(w)
    chunks, done = [], False
    try:
        while True:
            ready, _, _ = select.select([r], [], [], stop.remaining())
            if not ready:
                return TIMED_OUT
            data = os.read(r, 1 << 20)
            if not data:
                done = True
                break
            chunks.append(data)
    finally:
        os.close(r)
        if not done:
            os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
    if not chunks:
        raise RuntimeError(f"the child running {getattr(fn, '__name__', fn)} died without an answer")
    ok, value = pickle.loads(b"".join(chunks))
    if not ok:
        raise value
    return value
