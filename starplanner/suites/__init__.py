"""Scene suites: named, deterministic lists of scenes a study runs, registered like planners.

A suite is a function `build(n) -> list[Scene]` (at most n scenes; None: the suite's listed scenes) registered
under a name with `register_suite`. Every module that registers suites is named by an entry point of the group
`starplanner.suites` (pyproject.toml), the built-in ones (`starplanner.suites.builtin`) too, and is imported the
first time a suite is asked for: a package of your own adds its suites the same way, so `starplanner compare
--suite NAME` finds them from any folder and on any worker. Scene files the built-in suites and the paper's
figures read are package data in this folder (`DATA`).

Examples
--------
>>> from starplanner.suites import suite, suite_names
>>> "heldout-gaps" in suite_names()
True
>>> [s.name for s in suite("paper")]
['fig9', 'three-polygons']
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

GROUP = "starplanner.suites"
DATA = Path(__file__).resolve().parent  # the package's scene files (paper scenes, Bench-MR, reverse, best-known)


@dataclass(frozen=True)
class SuiteInfo:
    """A registered suite: its `build(n)`, whether its scenes count in the headline tables (`headline`; the
    `direct` suite's do not) and a one-line `description`."""

    name: str
    build: Callable[[int | None], list]
    headline: bool = True
    description: str = ""


_SUITES: dict[str, SuiteInfo] = {}


def register_suite(name: str, build: Callable[[int | None], list] | None = None, *, headline: bool = True,
                   description: str | None = None):
    """Register `build(n) -> list[Scene]` as the suite `name`; usable as a decorator (`@register_suite("x")`).

    Parameters
    ----------
    name : str
        The suite's name (a study's `suites:` entry, `--suite NAME`); registered once.
    build : callable, optional
        `build(n)`: at most n scenes (None: the suite's listed scenes), the same scenes on every call.
    headline : bool
        Whether its scenes count in the headline tables (False: reported apart).
    description : str, optional
        One line; default the first line of `build`'s docstring.

    Returns
    -------
    callable
        `build`, unchanged.
    """

    def deco(fn):
        if not name or not isinstance(name, str):
            raise ValueError(f"suite name must be a non-empty string, got {name!r}")
        old = _SUITES.get(name)
        if old is not None and (old.build.__module__, old.build.__qualname__) != (fn.__module__, fn.__qualname__):
            raise ValueError(f"suite name {name!r} is registered twice ({old.build!r} and {fn!r})")
        desc = description if description is not None else _first_sentence(fn.__doc__ or "")
        _SUITES[name] = SuiteInfo(name, fn, bool(headline), desc)
        return fn

    return deco(build) if build is not None else deco


def _first_sentence(doc: str) -> str:
    """The first sentence of a docstring's first paragraph, on one line."""
    para = " ".join(doc.strip().split("\n\n")[0].split())
    end = para.find(". ")
    return para if end < 0 else para[:end + 1]


def _load() -> None:
    """Import every module of the `starplanner.suites` entry points once (the built-ins and plugins)."""
    from starplanner.registry import load_entry_points

    load_entry_points(GROUP, "suite")


def suite_names() -> tuple[str, ...]:
    """Every registered suite's name, in registration order (the built-ins' order is the studies' order)."""
    _load()
    return tuple(_SUITES)


def suite_info(name: str) -> SuiteInfo:
    """The registered suite `name`; KeyError naming the closest known names otherwise."""
    _load()
    if name not in _SUITES:
        close = difflib.get_close_matches(str(name), list(_SUITES), n=3, cutoff=0.6)
        hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""
        raise KeyError(f"unknown suite {name!r}{hint} (known: {', '.join(_SUITES)})")
    return _SUITES[name]


def suite(name: str, n: int | None = None) -> list[Any]:
    """Up to n scenes of the suite `name`.

    Parameters
    ----------
    name : str
        A registered suite (`suite_names()`).
    n : int or None
        How many scenes at most; None: the suite's listed scenes.

    Returns
    -------
    list of Scene
        Deterministic: the same call gives the same scenes.
    """
    return suite_info(name).build(n)


def is_headline(name: str) -> bool:
    """Whether the suite's scenes count in the headline tables (KeyError for an unknown suite)."""
    return suite_info(name).headline
