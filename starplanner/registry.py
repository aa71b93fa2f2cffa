"""The planner registry: names to planner classes.

Every planner, the built-in ones included, registers itself when its module is imported (`@register("name")`),
and every such module is named by an entry point of the group `starplanner.planners` (see pyproject.toml), which
the registry loads the first time it is asked for a planner; a package of your own adds its planners the same
way, and `load_plugin` imports one more module or file (`--plugin`). The registry imports no planner itself.
"""

from __future__ import annotations

import difflib
import importlib
import importlib.metadata
import importlib.util
import sys
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

GROUP = "starplanner.planners"
_REGISTRY: dict[str, tuple[Callable[..., Any], str]] = {}
_POST: dict[str, Callable[[type], type]] = {}  # post-processor name -> (planner class -> the class followed by it)
_LOADED_GROUPS: set[str] = set()  # entry-point groups imported (planners', suites')


def _origin(f: Any) -> tuple:
    """What a registered class is, independent of the import that made it (a module imported again, or under
    a second name, makes new objects for the same planner)."""
    module = sys.modules.get(getattr(f, "__module__", None) or "")
    where = getattr(module, "__file__", None)  # a file loaded by path and imported by name: one origin
    where = str(Path(where).resolve()) if where else getattr(f, "__module__", None)
    return (where, getattr(f, "__qualname__", repr(f)))


def register(name: str | None = None, cls: type | None = None, description: str | None = None):
    """Register a planner class under `name`; usable as a class decorator, `@register("name")`, which gives the
    class its `name` (or `@register()`, which takes the class's own `name`). A name is registered once:
    registering another planner under it raises ValueError."""

    def deco(c):
        key = name
        own = c.__dict__.get("name") if isinstance(c, type) else None
        if key is None:
            key = own
        elif own and own != key:
            raise ValueError(f"{c.__qualname__} is named {own!r} and registered as {key!r}: give one name")
        if not key:
            raise ValueError(f"{c!r}: no name to register it under")
        if key in _REGISTRY and _origin(_REGISTRY[key][0]) != _origin(c):
            raise ValueError(f"planner name {key!r} is registered twice ({_REGISTRY[key][0]!r} and {c!r})")
        if isinstance(c, type):
            c.name = key
        desc = description if description is not None else getattr(c, "description", "")
        _REGISTRY[key] = (c, desc)
        return c

    return deco(cls) if cls is not None else deco


def register_post(name: str, wrap: Callable[[type], type]) -> None:
    """Register a post-processor: `wrap(cls)` is the planner `cls` followed by it, asked for as `"<planner>+<name>"`
    (e.g. `hybrid-astar+shortcut`); the wrapped class keeps the planner's declared parameters."""
    if name in _POST and _origin(_POST[name]) != _origin(wrap):
        raise ValueError(f"post-processor {name!r} is registered twice")
    _POST[name] = wrap


def load_entry_points(group: str, kind: str) -> None:
    """Import every module of the entry point `group` once a process (the built-ins and plugins); a module whose
    import fails for a missing dependency is a warning naming it as a `kind` plugin, so it hides no other."""
    if group in _LOADED_GROUPS:
        return
    _LOADED_GROUPS.add(group)
    for ep in importlib.metadata.entry_points(group=group):
        try:
            ep.load()
        except ImportError as exc:
            warnings.warn(f"{kind} plugin {ep.name!r} not loaded: {exc}", stacklevel=4)


def _load() -> None:
    """Import every module of the `starplanner.planners` entry points once (the built-ins and plugins)."""
    load_entry_points(GROUP, "planner")


class _NotFound(ValueError):
    pass


def load_plugin(spec: str) -> list[str]:
    """Import `spec`, a module name (`my_pkg.planners`) or a Python file (`./my_planner.py`), so that the planners
    it registers can be used; returns the names it registered. ValueError (one line) when it cannot be loaded."""
    _load()
    before = set(_REGISTRY)
    path = Path(spec)
    try:
        if spec.endswith(".py") or path.is_file():
            if not path.is_file():
                raise _NotFound(f"plugin {spec}: no such file")
            mod_name = f"starplanner_plugin_{path.stem}"
            if mod_name not in sys.modules:
                loader = importlib.util.spec_from_file_location(mod_name, path)
                module = importlib.util.module_from_spec(loader)
                sys.modules[mod_name] = module
                try:
                    loader.loader.exec_module(module)
                except BaseException:
                    del sys.modules[mod_name]
                    raise
        else:
            importlib.import_module(spec)
    except _NotFound:
        raise
    except Exception as exc:  # the plugin's own error (a ValueError too), in one line naming the plugin
        raise ValueError(f"plugin {spec}: cannot be loaded ({type(exc).__name__}: {exc})") from None
    return sorted(set(_REGISTRY) - before)


def planners() -> list[str]:
    """Names of all registered planners, sorted."""
    _load()
    return sorted(_REGISTRY)


def describe_planners() -> dict[str, str]:
    """{name: one-line description} of every registered planner, sorted by name."""
    _load()
    return {n: _REGISTRY[n][1] for n in sorted(_REGISTRY)}


def is_deterministic(name: str) -> bool:
    """Whether the planner registered as `name` ignores its seed (False for unknown names)."""
    try:
        return bool(getattr(planner_factory(name), "deterministic", False))
    except KeyError:
        return False


def unknown_planner(name: str) -> str:
    """"unknown planner 'x'", with the closest names and how to list them all."""
    close = difflib.get_close_matches(name, list(_REGISTRY), n=3, cutoff=0.6)
    hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""
    if not _REGISTRY:
        return (f"unknown planner {name!r}: no planner is registered (is starplanner installed? `pip install -e .` "
                f"registers the built-in planners through the {GROUP!r} entry points)")
    return f"unknown planner {name!r}{hint} (`starplanner planners` lists all {len(_REGISTRY)})"


def planner_factory(name: str) -> Callable[..., Any]:
    """The class registered as `name`, or `"<planner>+<post>"` (the planner followed by a registered
    post-processor, built on first use); KeyError with the closest known names if there is none."""
    _load()
    if name not in _REGISTRY and "+" in name:
        base, _, post = name.rpartition("+")
        if base in _REGISTRY and post in _POST:
            cls = _POST[post](_REGISTRY[base][0])
            cls.name = name
            _REGISTRY[name] = (cls, getattr(cls, "description", ""))
        elif base in _REGISTRY:
            raise KeyError(f"unknown post-processor {post!r} in {name!r}; known: {', '.join(sorted(_POST)) or 'none'}")
    if name not in _REGISTRY:
        raise KeyError(unknown_planner(name))
    return _REGISTRY[name][0]


def post_processors() -> list[str]:
    """Names of the registered post-processors (`<planner>+<name>`)."""
    _load()
    return sorted(_POST)


def get_planner(name: str, **params: Any):
    """The planner registered as `name`, built with parameters `params` (checked by its declarations).

    Parameters
    ----------
    name : str
        A registered name (`planners()` lists them), e.g. ``"star"`` or ``"ompl-rrtstar-rs"``.
    **params
        Values for its declared parameters (`starplanner planners --params NAME` lists them).

    Returns
    -------
    Planner
        Call its `plan(scene, time_limit=..., seed=...)`.

    Examples
    --------
    >>> from starplanner import get_planner
    >>> get_planner("star", k_paths=3).k_paths
    3
    >>> get_planner("star", k_paths=0)
    Traceback (most recent call last):
    ...
    starplanner.params.ParameterError: k_paths: expected an integer in [1, 1000], got 0
    """
    return planner_factory(name)(**params)
