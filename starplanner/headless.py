"""`headless()`: draw to files, never to a window. Every entry point calls it (the command line, a study's
isolated runs); no module does at import, so a library user's own backend is left alone."""

from __future__ import annotations


def headless() -> None:
    """Select matplotlib's Agg backend (files only), before anything is drawn."""
    import matplotlib

    matplotlib.use("Agg")
