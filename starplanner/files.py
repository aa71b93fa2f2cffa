"""Reading the project's JSON and YAML files (scenes, path files, configs) with one-line errors.

Every reader in the project goes through here, so a bad file gives the same message wherever it is read:
the file's name, then what is wrong with it. Callers choose the exception type their command expects.

YAML anchors and aliases (`&name`, `*name`) are refused while the document is composed, before anything is
expanded: nine levels of nine aliases are 16 lines that expand to 387 million values (a "billion laughs"), which
every later walk over the data would visit. Without them a document is a tree no larger than its text, so every
walk over it is bounded by the file's size. No file of the project needs them.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any


def is_yaml(path: str | Path) -> bool:
    return Path(path).suffix.lower() in (".yaml", ".yml")


def read_data(path: str | Path, error: type[Exception] = ValueError) -> Any:
    """The parsed contents of a .yaml/.yml file, or of any other file as JSON."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise error(f"{path}: cannot read ({exc.strerror or exc})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{path}: not UTF-8 text (byte {exc.start})") from None
    try:
        if is_yaml(path):
            data = _load_yaml(text)
        else:
            data = json.loads(text)
    except Exception as exc:  # both parsers raise several types; the message is what matters
        msg = " ".join(str(exc).split())  # YAML's messages span several lines
        raise error(f"{path}: not valid {'YAML' if is_yaml(path) else 'JSON'} ({msg})") from None
    if problem := _number_problem(data):
        raise error(f"{path}: {problem}")
    return data


def _load_yaml(text: str) -> Any:
    """`yaml.safe_load` with anchors and aliases refused as they are met (a ComposerError naming the line)."""
    import yaml

    class NoAliasLoader(yaml.SafeLoader):
        def compose_node(self, parent, index):
            event = self.peek_event()
            if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None) is not None:
                m = event.start_mark
                raise yaml.composer.ComposerError(None, None, "anchors and aliases (&name, *name) are not accepted: "
                                                  f"line {m.line + 1}, column {m.column + 1}")
            return super().compose_node(parent, index)

    loader = NoAliasLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def _number_problem(data: Any) -> str | None:
    """An integer no float can hold (a 400-digit number would overflow every later float()), or None."""
    stack = [data]
    while stack:
        v = stack.pop()
        if isinstance(v, dict):
            stack.extend(v.values())
        elif isinstance(v, list):
            stack.extend(v)
        elif isinstance(v, int) and not isinstance(v, bool) and abs(v) > _MAX_INT:
            return f"integer with {len(str(abs(v)))} digits is too large for a float"
    return None


_MAX_INT = int(1e300)


def read_mapping(path: str | Path, error: type[Exception] = ValueError) -> dict:
    """`read_data`, and the file must hold a mapping (a JSON object)."""
    data = read_data(path, error)
    if not isinstance(data, dict):
        raise error(f"{path}: expected a mapping")
    return data
