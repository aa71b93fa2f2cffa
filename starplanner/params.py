"""Planner parameters as the command line sees them: names, types and defaults read from each planner's
constructor, and text values (``--param NAME=VALUE``) converted by those types.

The schema comes from `inspect.signature` of the registered class (following ``**kw`` up the class hierarchy, as
`StarPaperPlanner` forwards to `StarPlanner`) or of a `functools.partial` factory (its bound keywords are fixed
and not listed). Conversion is strict: a bool is one of true/false/yes/no/1/0 in any case, an int is an integer,
a float is finite, ``none``/``null`` is None only where the annotation allows it, and a `Literal[...]` value must
be one of its choices. Whatever the constructor itself rejects (a ValueError: out of range, unknown search) is
reported as a `ParameterError` too, so the command line can print one line and exit 2.
"""

from __future__ import annotations

import functools
import inspect
import math
import types
import typing
from dataclasses import dataclass
from typing import Any, Literal, Union

_TRUE = ("true", "yes", "1")
_FALSE = ("false", "no", "0")
_NONE = ("none", "null")


class ParameterError(ValueError):
    """A planner parameter that is unknown, cannot be converted, or that the planner rejects."""


@dataclass(frozen=True)
class Parameter:
    """One constructor parameter: its name, its type annotation (Any if none) and its default."""

    name: str
    annotation: Any
    default: Any

    @property
    def type_name(self) -> str:
        return _type_name(self.annotation)


def _type_name(annotation: Any) -> str:
    if annotation is Any or annotation is inspect.Parameter.empty:
        return "any"
    if isinstance(annotation, type):
        return annotation.__name__
    origin = typing.get_origin(annotation)
    if origin is Literal:
        return " | ".join(repr(a) for a in typing.get_args(annotation))
    if origin in (Union, types.UnionType):
        return " | ".join("None" if a is type(None) else _type_name(a) for a in typing.get_args(annotation))
    return str(annotation)


def _own_parameters(func: Any) -> tuple[list[Parameter], bool]:
    """The named keyword parameters of `func` (self excluded) and whether it also takes **kwargs."""
    try:
        hints = typing.get_type_hints(func)
    except Exception:  # an annotation that cannot be resolved: fall back to the defaults' types
        hints = {}
    out, var_kw = [], False
    for p in inspect.signature(func).parameters.values():
        if p.name == "self" or p.kind is p.VAR_POSITIONAL:
            continue
        if p.kind is p.VAR_KEYWORD:
            var_kw = True
            continue
        ann = hints.get(p.name, Any)
        if ann is Any and p.default is not inspect.Parameter.empty and p.default is not None:
            ann = type(p.default)
        out.append(Parameter(p.name, ann, None if p.default is inspect.Parameter.empty else p.default))
    return out, var_kw


def _class_parameters(cls: type) -> list[Parameter]:
    """Parameters of `cls.__init__`, merged with its bases' where it forwards **kwargs (the nearest default wins)."""
    merged: dict[str, Parameter] = {}
    for klass in cls.__mro__:
        if "__init__" not in vars(klass) or klass is object:
            continue
        params, var_kw = _own_parameters(vars(klass)["__init__"])
        for p in params:
            merged.setdefault(p.name, p)
        if not var_kw:
            break
    return list(merged.values())


def _factory(name: str):
    from starplanner.planner import planner_factory

    try:
        return planner_factory(name)
    except KeyError as exc:
        raise ParameterError(exc.args[0]) from None


def planner_parameters(name: str) -> list[Parameter]:
    """The parameters the planner registered as `name` accepts: (name, type, default) from its constructor."""
    f = _factory(name)
    fixed: dict[str, Any] = {}
    while isinstance(f, functools.partial):
        fixed.update(f.keywords)
        f = f.func
    params = _class_parameters(f) if isinstance(f, type) else _own_parameters(f)[0]
    return [p for p in params if p.name not in fixed]


def convert(text: str, annotation: Any, where: str = "value") -> Any:
    """`text` as a value of type `annotation` (bool, int, float, str, Optional/Union, Literal)."""
    t = text.strip()
    origin = typing.get_origin(annotation)
    if origin in (Union, types.UnionType):
        args = typing.get_args(annotation)
        if type(None) in args and t.lower() in _NONE:
            return None
        errors = []
        for a in args:
            if a is type(None):
                continue
            try:
                return convert(t, a, where)
            except ParameterError as exc:
                errors.append(str(exc).split(": ", 1)[-1])
        raise ParameterError(f"{where}: expected {_type_name(annotation)}, got {text!r}")
    if origin is Literal:
        choices = typing.get_args(annotation)
        for c in choices:
            try:
                if convert(t, type(c), where) == c:
                    return c
            except ParameterError:
                continue
        raise ParameterError(f"{where}: expected one of {', '.join(map(repr, choices))}, got {text!r}")
    if annotation is bool:
        if t.lower() in _TRUE:
            return True
        if t.lower() in _FALSE:
            return False
        raise ParameterError(f"{where}: expected a boolean (true/false/yes/no/1/0), got {text!r}")
    if annotation is int:
        try:
            return int(t)
        except ValueError:
            raise ParameterError(f"{where}: expected an integer, got {text!r}") from None
    if annotation is float:
        try:
            v = float(t)
        except ValueError:
            raise ParameterError(f"{where}: expected a number, got {text!r}") from None
        if not math.isfinite(v):
            raise ParameterError(f"{where}: expected a finite number, got {text!r}")
        return v
    if annotation is str:
        return t
    if annotation is Any:  # no annotation and no default to go by: None, a number, or the text
        if t.lower() in _NONE:
            return None
        for kind in (int, float):
            try:
                return convert(t, kind, where)
            except ParameterError:
                pass
        return t
    raise ParameterError(f"{where}: parameters of type {_type_name(annotation)} cannot be given on the command line")


def parse_parameters(name: str, pairs: list[str]) -> dict[str, Any]:
    """``NAME=VALUE`` texts converted by the types of planner `name`'s constructor."""
    known = {p.name: p for p in planner_parameters(name)}
    out: dict[str, Any] = {}
    for kv in pairs:
        if "=" not in kv:
            raise ParameterError(f"--param {kv!r}: expected NAME=VALUE")
        k, v = (s.strip() for s in kv.split("=", 1))
        if k not in known:
            listed = ", ".join(sorted(known)) or "none"
            raise ParameterError(f"--param {k}: planner {name!r} has no parameter {k!r}; known: {listed}")
        out[k] = convert(v, known[k].annotation, f"--param {k}")
    return out


def build_planner(name: str, pairs: list[str]):
    """The planner `name` built from ``NAME=VALUE`` texts; every problem is a one-line `ParameterError`."""
    from starplanner.planner import get_planner

    params = parse_parameters(name, pairs)
    try:
        return get_planner(name, **params)
    except (ValueError, TypeError) as exc:
        raise ParameterError(f"planner {name!r}: {exc}") from None
