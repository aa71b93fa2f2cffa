"""`headless()`: draw to files, never to a window. Every entry point calls it (the command line, a study's
isolated runs); no module does at import, so a library user's own backend is left alone."""

from __future__ import annotations

import os
import sys


def headless() -> None:
    """Select matplotlib's Agg backend (files only), before anything is drawn: through MPLBACKEND where
    matplotlib is not imported yet (importing it takes most of a second that a command which draws nothing, such
    as `plan --out` or `check`, need not spend; child processes inherit the choice), else at once."""
    os.environ["MPLBACKEND"] = "Agg"
    if "matplotlib" in sys.modules:
        import matplotlib

        matplotlib.use("Agg")
