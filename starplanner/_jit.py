"""Where numba compiles a hot loop of this package: which compiled modules load.

A compiled module (`steering._rs_kernel`, `_sweep_kernel`) is a twin of plain-Python code in the module that
loads it, tested to give the same answers. numba is a dependency, so `load` imports the compiled module and lets
any failure propagate (a broken compiler is an error to fix, not a silent slowdown); only STARPLANNER_NO_JIT=1
asks for the plain loops (the tests compare the two).
"""

from __future__ import annotations

import importlib
import os


def enabled() -> bool:
    return os.environ.get("STARPLANNER_NO_JIT", "") in ("", "0")


def load(module: str):
    """The compiled module `module` (a full dotted name), or None where STARPLANNER_NO_JIT=1."""
    if not enabled():
        return None
    return importlib.import_module(module)
