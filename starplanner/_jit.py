"""Where numba compiles a hot loop of this package: which compiled modules load.

A compiled module (`steering._rs_kernel`, `steering._word_kernel`, the collision kernels `collision._*_kernel`) is
a twin of plain-Python code (the Python steering, the shapely reference checker), tested to give the same answers.
numba is a dependency, so `load` imports the compiled module and lets any failure propagate (a broken compiler is
an error to fix, not a silent slowdown); only STARPLANNER_NO_JIT=1 asks for the plain code (the tests compare the
two). Each module compiles at import with `cache=True` (machine code next to it, in __pycache__), so planning time
never includes compilation; numba's cache notices a change to a module's own source, not to a kernel it calls in
another module: after editing one, delete the `*.nbi` / `*.nbc` files under starplanner/.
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
