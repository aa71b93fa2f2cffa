"""Where numba compiles a hot loop of this package: which compiled modules load, and when they do not.

A compiled module (`_rs_kernel`, `_sweep_kernel`) is an optional twin of plain-Python code in the module that
loads it, tested to give the same answers; `load` returns it, or None without numba, with STARPLANNER_NO_JIT=1,
or when the compiler fails here (with a warning), and the caller then runs its plain loop.
"""

from __future__ import annotations

import importlib
import os
import warnings


def enabled() -> bool:
    return os.environ.get("STARPLANNER_NO_JIT", "") in ("", "0")


def load(name: str):
    """The compiled module `starplanner.<name>`, or None (see the module's docstring)."""
    if not enabled():
        return None
    try:
        return importlib.import_module(f"starplanner.{name}")
    except ImportError:
        return None
    except Exception as exc:  # a compiler that cannot run here: the plain loop gives the same answers
        warnings.warn(f"starplanner.{name} not compiled, plain Python instead ({exc})", RuntimeWarning,
                      stacklevel=2)
        return None
