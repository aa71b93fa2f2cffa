"""Declared planner parameters: one `Param` per parameter, read by everything that needs to know about it.

A planner class lists its parameters once, as OMPL's `declareParam` does (name, type, default, range or choices,
a one-line meaning)::

    parameters = (
        integer("k_paths", 8, "PA candidates tried when PS does not fit", low=1, high=1000),
        choice("rule", "minimal", ("minimal", "paper"), "Star maneuver: fewest arcs, or 2^n arcs (eqs. 7-8)"),
    )

`Planner.__init__` checks and stores the values (`resolve`), `--param NAME=VALUE` converts text by the same
declaration (`Param.parse`), `starplanner planners --params NAME` prints the meanings and allowed values, and a
study config's `params:` is checked by it before any run starts. Every problem is a one-line `ParameterError`.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass, replace
from typing import Any

_TRUE = ("true", "yes", "1")
_FALSE = ("false", "no", "0")
_NONE = ("none", "null")


class ParameterError(ValueError):
    """A planner parameter that is unknown, cannot be converted, or lies outside its declared range."""


@dataclass(frozen=True)
class Param:
    """One declared parameter.

    `kind` is bool, int, float or str. Numbers lie in [low, high] (`low_open`: low itself excluded); `choices`
    are the allowed strings of a str parameter, or literal strings a number may also be (OMPL's margin "auto");
    `optional`: None is allowed too (`none` on the command line), with the meaning the text gives it."""

    name: str
    kind: type
    default: Any
    meaning: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    choices: tuple[str, ...] = ()
    optional: bool = False

    @property
    def type_name(self) -> str:
        base = {bool: "bool", int: "int", float: "float", str: "str"}[self.kind]
        extra = [repr(c) for c in self.choices] if self.kind is not str else []
        return " | ".join([base, *extra, *(["None"] if self.optional else [])])

    def allowed(self) -> str:
        """The allowed values, in words (what `planners --params` prints)."""
        if self.kind is bool:
            text = "true or false"
        elif self.kind is str:
            text = "one of " + ", ".join(self.choices)
        else:
            what = "an integer" if self.kind is int else "a number"
            if self.low is not None and self.high is not None:
                text = f"{what} in {'(' if self.low_open else '['}{self.low:g}, {self.high:g}]"
            elif self.low is not None:
                text = f"{what} {'>' if self.low_open else '>='} {self.low:g}"
            elif self.high is not None:
                text = f"{what} <= {self.high:g}"
            else:
                text = what
            if self.choices:
                text += ", or " + ", ".join(self.choices)
        return text + (", or none" if self.optional else "")

    def check(self, value: Any, where: str | None = None) -> Any:
        """`value` as this parameter holds it (an int given for a float becomes a float); ParameterError when it
        is of the wrong type or outside the declared range."""
        where = where or self.name
        if value is None:
            if self.optional:
                return None
            raise ParameterError(f"{where}: expected {self.allowed()}, got None")
        if isinstance(value, str) and self.kind is not str:
            if value in self.choices:
                return value
            raise ParameterError(f"{where}: expected {self.allowed()}, got {value!r}")
        if self.kind is bool:
            if not isinstance(value, bool):
                raise ParameterError(f"{where}: expected true or false, got {value!r}")
            return value
        if self.kind is str:
            if value not in self.choices:
                hint = difflib.get_close_matches(str(value), self.choices, n=1)
                raise ParameterError(f"{where}: expected {self.allowed()}, got {value!r}"
                                     + (f" (did you mean {hint[0]!r}?)" if hint else ""))
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                (self.kind is int and not isinstance(value, int)):
            raise ParameterError(f"{where}: expected {self.allowed()}, got {value!r}")
        if not math.isfinite(value) or (self.low is not None and (value < self.low or (self.low_open and
                                                                                         value == self.low))) \
                or (self.high is not None and value > self.high):
            raise ParameterError(f"{where}: expected {self.allowed()}, got {value!r}")
        return self.kind(value)

    def parse(self, text: str, where: str | None = None) -> Any:
        """The value of a command-line text (``--param NAME=VALUE``), checked."""
        where = where or f"--param {self.name}"
        t = text.strip()
        if self.optional and t.lower() in _NONE:
            return None
        if t in self.choices:
            return t
        if self.kind is bool:
            if t.lower() in _TRUE:
                return True
            if t.lower() in _FALSE:
                return False
            raise ParameterError(f"{where}: expected a boolean (true/false/yes/no/1/0), got {text!r}")
        if self.kind is str:
            return self.check(t, where)
        try:
            value = int(t) if self.kind is int else float(t)
        except ValueError:
            raise ParameterError(f"{where}: expected {self.allowed()}, got {text!r}") from None
        return self.check(value, where)


def flag(name: str, default: bool, meaning: str) -> Param:
    return Param(name, bool, default, meaning)


def integer(name: str, default: int | None, meaning: str, *, low: int | None = None, high: int | None = None,
            optional: bool = False) -> Param:
    return Param(name, int, default, meaning, low=low, high=high, optional=optional)


def number(name: str, default: float | str | None, meaning: str, *, low: float | None = None,
           high: float | None = None, low_open: bool = False, optional: bool = False,
           also: tuple[str, ...] = ()) -> Param:
    return Param(name, float, default, meaning, low=low, high=high, low_open=low_open, choices=also,
                 optional=optional)


def choice(name: str, default: str, choices: tuple[str, ...], meaning: str) -> Param:
    return Param(name, str, default, meaning, choices=tuple(choices))


def setting(p: Param):
    """A dataclass field declared by `p` (its default, and `p` in the field's metadata for `declared`)."""
    return dataclasses.field(default=p.default, metadata={"param": p})


def declared(cls) -> tuple[Param, ...]:
    """The declarations of a settings dataclass's fields made with `setting`, in field order."""
    return tuple(f.metadata["param"] for f in dataclasses.fields(cls) if "param" in f.metadata)


def check_fields(obj) -> None:
    """Check (and normalise, as `Param.check` does) every declared field of a frozen settings dataclass."""
    for p in declared(type(obj)):
        object.__setattr__(obj, p.name, p.check(getattr(obj, p.name)))


def with_defaults(params: tuple[Param, ...], **defaults: Any) -> tuple[Param, ...]:
    """The same declarations with other defaults (a preset such as `star-paper`); each default is checked."""
    known = {p.name for p in params}
    unknown = set(defaults) - known
    if unknown:
        raise ValueError(f"no parameter(s) {', '.join(sorted(unknown))} to give a default")
    return tuple(replace(p, default=p.check(defaults[p.name])) if p.name in defaults else p for p in params)


def unknown_parameter(owner: str, name: str, params: tuple[Param, ...]) -> ParameterError:
    names = [p.name for p in params]
    hint = difflib.get_close_matches(name, names, n=1)
    listed = ", ".join(sorted(names)) or "none"
    return ParameterError(f"planner {owner!r} has no parameter {name!r}"
                          + (f" (did you mean {hint[0]!r}?)" if hint else "") + f"; known: {listed}")


def resolve(params: tuple[Param, ...], values: dict[str, Any], owner: str = "planner") -> dict[str, Any]:
    """Every declared parameter's value: the given one checked, else the default (`Planner.__init__`)."""
    by_name = {p.name: p for p in params}
    for k in values:
        if k not in by_name:
            raise unknown_parameter(owner, k, params)
    return {p.name: p.check(values[p.name]) if p.name in values else p.default for p in params}


def planner_parameters(name: str) -> list[Param]:
    """The declared parameters of the planner registered as `name` (ParameterError for an unknown name)."""
    from starplanner.registry import planner_factory

    try:
        return list(planner_factory(name).parameters)
    except KeyError as exc:
        raise ParameterError(exc.args[0]) from None


def parse_parameters(name: str, pairs: list[str]) -> dict[str, Any]:
    """``NAME=VALUE`` texts converted and checked by planner `name`'s declarations."""
    params = tuple(planner_parameters(name))
    known = {p.name: p for p in params}
    out: dict[str, Any] = {}
    for kv in pairs:
        if "=" not in kv:
            raise ParameterError(f"--param {kv!r}: expected NAME=VALUE")
        k, v = (s.strip() for s in kv.split("=", 1))
        if k not in known:
            raise ParameterError(f"--param {k}: " + str(unknown_parameter(name, k, params)))
        out[k] = known[k].parse(v)
    return out


def build_planner(name: str, pairs: list[str]):
    """The planner `name` built from ``NAME=VALUE`` texts; every problem is a one-line `ParameterError`."""
    from starplanner.registry import get_planner

    params = parse_parameters(name, pairs)
    try:
        return get_planner(name, **params)
    except ParameterError:
        raise
    except (ValueError, TypeError) as exc:
        raise ParameterError(f"planner {name!r}: {exc}") from None
