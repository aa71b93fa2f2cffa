"""Uninterruptible work under a deadline and a memory cap: run it in a forked child that is killed at the
deadline and may not grow past its cap.

Some work is a single call into a C library that no Python check can interrupt (a GEOS buffer of a polygon with
tens of thousands of vertices takes minutes and gigabytes; an OMPL planner looping inside `solve`).
`run_forked(fn, *args, deadline=..., memory_cap=...)` runs `fn(*args)` in a child forked from this process,
hands back its result through a pipe, and kills the child when the deadline (a `time.perf_counter()` value)
passes first, returning `TIMED_OUT`. The child is forked with `os.fork` itself, not through multiprocessing,
so daemonic processes (a study's runs, Dask workers) bound their calls too; on Linux it dies with its parent
(PR_SET_PDEATHSIG), so a parent killed outright leaves no child behind, and the parent kills it whenever it
stops waiting (an answer, the deadline, Ctrl-C). The child's address space may grow by at most `memory_cap`
beyond what it inherits (RLIMIT_AS; None: no cap); past it the call raises `OutOfMemory` here (one line: what
needed more). A child that dies without an answer (a segfault in C++) raises `ChildDied`; other exceptions
raised in the child are raised here. `call_within(stop, fn, *args)` is the same under a
`starplanner.planner.Termination`: without a deadline, or without `os.fork`, the call runs here, unbounded.

`kill_descendants()` kills every process descended from this one (the command line does at Ctrl-C and SIGTERM).

`polygon_work(polygons)` estimates, in seconds, what GEOS's buffers and unions of the polygons cost (linear in
their vertices, quadratic in the largest polygons' on spiky ones), so callers fork only the calls that are
worth a child (`HEAVY_WORK`: about 50 ms of forking and handing the result back).
"""

from __future__ import annotations

import os
import pickle
import select
import signal
import sys
import time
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
    """The child needed more than its memory cap: the work was refused, not half done."""


class ChildDied(RuntimeError):
    """The child ended without an answer: killed by a signal (`signal`, a segfault is 11) or exited (`exitcode`)."""

    def __init__(self, what: str, signal_number: int | None, exitcode: int | None):
        how = f"killed by signal {signal_number}" if signal_number else f"exit code {exitcode}"
        super().__init__(f"the child running {what} died without an answer ({how})")
        self.signal, self.exitcode = signal_number, exitcode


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


def _name(fn: Callable) -> str:
    return getattr(fn, "__name__", repr(fn))


def _answer(fn: Callable, args: tuple, cap: int | None) -> tuple[bool, Any]:
    """(True, fn(*args)) or (False, the exception), the child's side; running out of memory is OutOfMemory."""
    try:
        if cap is not None:
            _cap_memory(cap)
        return True, fn(*args)
    except Exception as exc:  # noqa: BLE001  (handed to the parent, which raises it)
        import traceback

        exc.add_note("in the forked child:\n" + traceback.format_exc().rstrip())  # the child's traceback
        if _out_of_memory(exc):
            exc = OutOfMemory(f"{_name(fn)} needs more than {(cap or 0) / (1 << 30):.3g} GiB of memory (the cap of a "
                              "bounded call): refused")
        return False, exc


def _die_with(parent: int) -> None:
    """Have the kernel kill this (child) process when its parent dies (Linux; elsewhere nothing)."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(1)


def _child(w: int, fn: Callable, args: tuple, cap: int | None, parent: int) -> None:
    """In the forked child: compute, pickle the answer into the pipe, and leave without running anything of the
    parent's (atexit handlers, buffered output)."""
    code = 0
    try:
        _die_with(parent)
        answer = _answer(fn, args, cap)
        try:
            data = pickle.dumps(answer)
        except Exception as exc:  # noqa: BLE001  (an answer that cannot be pickled: its text)
            data = pickle.dumps((False, RuntimeError(f"{_name(fn)}: {exc}")))
        with os.fdopen(w, "wb") as f:
            f.write(data)
    except BaseException:  # noqa: BLE001  (Ctrl-C or a broken pipe: the parent reports what happened)
        code = 1
    finally:
        os._exit(code)


def can_bound() -> bool:
    """Whether `call_within` can bound a call here: a POSIX fork (daemonic processes too, such as a study's
    run or a Dask worker: the child is forked directly, not through multiprocessing)."""
    return hasattr(os, "fork")


def call_within(stop, fn: Callable, *args: Any, memory_cap: int | None = CHILD_MEMORY_CAP) -> Any:
    """`fn(*args)`, or TIMED_OUT when `stop` (a `starplanner.planner.Termination`) expires first; OutOfMemory
    when the child needs more than `memory_cap` bytes. In-process, unbounded, without a deadline or a fork."""
    if stop.deadline is None or not can_bound():
        return fn(*args)
    return run_forked(fn, *args, deadline=stop.deadline, memory_cap=memory_cap)


def run_forked(fn: Callable, *args: Any, deadline: float | None = None,
               memory_cap: int | None = CHILD_MEMORY_CAP) -> Any:
    """`fn(*args)` computed in a forked child (needs `can_bound()`).

    Parameters
    ----------
    fn : callable
        What to compute; its arguments and answer must pickle.
    *args
        Its arguments.
    deadline : float, optional
        A `time.perf_counter()` value at which the child is killed (None: wait for it).
    memory_cap : int, optional
        Bytes the child's address space may grow past what it inherits (None: no cap).

    Returns
    -------
    object
        `fn(*args)`, or TIMED_OUT when the deadline passed first.

    Raises
    ------
    OutOfMemory
        The child needed more than `memory_cap`.
    ChildDied
        The child ended without an answer (a crash).
    """
    r, w = os.pipe()
    parent = os.getpid()
    pid = os.fork()
    if pid == 0:  # the child
        os.close(r)
        _child(w, fn, args, memory_cap, parent)
    os.close(w)
    chunks, done, status = [], False, 0
    try:
        while True:
            wait = None if deadline is None else max(deadline - time.perf_counter(), 0.0)
            ready, _, _ = select.select([r], [], [], wait)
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
        _, status = os.waitpid(pid, 0)
    if not chunks:
        raise ChildDied(_name(fn), os.WTERMSIG(status) if os.WIFSIGNALED(status) else None,
                        os.WEXITSTATUS(status) if os.WIFEXITED(status) else None)
    ok, value = pickle.loads(b"".join(chunks))
    if not ok:
        raise value
    return value


def descendants(pid: int | None = None) -> list[int]:
    """The processes descended from `pid` (default this one), children before grandchildren, read from /proc
    (Linux; elsewhere psutil where installed, else none)."""
    pid = os.getpid() if pid is None else pid
    parents: dict[int, list[int]] = {}
    try:
        entries = [e for e in os.listdir("/proc") if e.isdigit()]
    except OSError:
        try:
            import psutil
        except ImportError:
            return []
        return [p.pid for p in psutil.Process(pid).children(recursive=True)]
    for e in entries:
        try:
            with open(f"/proc/{e}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])  # the name, in parentheses, may hold spaces
        except (OSError, ValueError, IndexError):
            continue
        parents.setdefault(ppid, []).append(int(e))
    out, todo = [], [pid]
    while todo:
        kids = parents.get(todo.pop(0), [])
        out += kids
        todo += kids
    return out


def kill_descendants() -> None:
    """SIGKILL every process descended from this one (a study's forkserver and its runs, a bounded call's child),
    twice over, for one that forked while the first pass ran."""
    for _ in range(2):
        for pid in descendants():
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
