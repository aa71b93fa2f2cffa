"""Reading the project's JSON and YAML files (scenes, path files, configs) with one-line errors.

Every reader in the project goes through here, so a bad file gives the same message wherever it is read:
the file's name, then what is wrong with it. Callers choose the exception type their command expects.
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
        text = path.read_text()
    except OSError as exc:
        raise error(f"{path}: cannot read ({exc.strerror or exc})") from None
    try:
        if is_yaml(path):
            import yaml

            return yaml.safe_load(text)
        return json.loads(text)
    except Exception as exc:  # both parsers raise several types; the message is what matters
        raise error(f"{path}: not valid {'YAML' if is_yaml(path) else 'JSON'} ({exc})") from None


def read_mapping(path: str | Path, error: type[Exception] = ValueError) -> dict:
    """`read_data`, and the file must hold a mapping (a JSON object)."""
    data = read_data(path, error)
    if not isinstance(data, dict):
        raise error(f"{path}: expected a mapping")
    return data
