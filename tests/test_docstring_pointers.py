"""Pointers in the package's docstrings and comments resolve: a backquoted `starplanner.x.y` imports, a file named
(`collision.py`, "see DEVELOPERS.md") exists, a backquoted function or name (`call_within`, `_with_fans()`) is
defined or used somewhere in the code, and a package's "one stage a module" chain names its modules."""

import ast
import importlib
import io
import re
import tokenize
from functools import cache
from pathlib import Path

from conftest import ROOT

PACKAGES = [ROOT / "starplanner", ROOT / "baselines" / "starplanner_baselines"]
CODE = [*PACKAGES, ROOT / "experiments", ROOT / "tests"]  # where a name may be defined or used
_FILE = re.compile(r"[\w/-][\w./-]*\.(?:py|md)")  # sources and documents (not the outputs a docstring names)
_NAME = re.compile(r"[A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*")

def _sources(root: Path):
    return sorted(p for p in root.rglob("*.py") if ".venv" not in p.parts)


@cache
def _names() -> frozenset[str]:
    """Every identifier the code defines or uses (names, attributes, arguments, imports) and every identifier-like
    word of its string constants other than docstrings (keys, column names, environment variables)."""
    out: set[str] = set()
    for root in CODE:
        for f in _sources(root):
            if f.name == Path(__file__).name:  # this file names the stale pointers it looks for
                continue
            tree = ast.parse(f.read_text())
            docs = {id(n.body[0].value) for n in ast.walk(tree)
                    if isinstance(n, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
                    and n.body and isinstance(n.body[0], ast.Expr) and isinstance(n.body[0].value, ast.Constant)}
            for n in ast.walk(tree):
                if isinstance(n, ast.Name):
                    out.add(n.id)
                elif isinstance(n, ast.Attribute):
                    out.add(n.attr)
                elif isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                    out.add(n.name)
                elif isinstance(n, ast.arg):
                    out.add(n.arg)
                elif isinstance(n, ast.keyword) and n.arg:
                    out.add(n.arg)
                elif isinstance(n, ast.alias):
                    out.update((n.asname or n.name).split("."))
                    out.update(n.name.split("."))
                elif isinstance(n, ast.ImportFrom) and n.module:
                    out.update(n.module.split("."))
                elif isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs:
                    out.update(re.findall(r"[A-Za-z_]\w*", n.value))
    return frozenset(out)


def _texts(f: Path):
    """(line, text) of every docstring and comment of a source file."""
    src = f.read_text()
    tree = ast.parse(src)
    for n in ast.walk(tree):
        if isinstance(n, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            doc = ast.get_docstring(n, clean=False)
            if doc:
                yield n.body[0].lineno, doc
    for tok in tokenize.generate_tokens(io.StringIO(src).readline):
        if tok.type == tokenize.COMMENT:
            yield tok.start[0], tok.string


def _file_exists(name: str, here: Path) -> bool:
    """Whether the file (or, for x.py, the package x/) is in the repository: from its root, the package, the
    naming file's folder, or anywhere by its last part."""
    names = [name] + ([name[:-3]] if name.endswith(".py") else [])
    if any((base / n).exists() for base in (ROOT, *PACKAGES, here.parent) for n in names):
        return True
    base = name.rsplit("/", 1)[-1]
    return any(".venv" not in p.parts for p in ROOT.glob(f"**/{base}"))


def _resolves(dotted: str) -> bool:
    """Whether `starplanner.a.b.c` (or `yaml.safe_load`) is a module, or a module's attribute (of an attribute)."""
    parts = dotted.split(".")
    for k in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        for attr in parts[k:]:
            if not hasattr(obj, attr):
                return False
            obj = getattr(obj, attr)
        return True
    return False


@cache
def _importable(name: str) -> bool:
    try:
        importlib.import_module(name)
    except ImportError:
        return False
    return True


def _stage_chain(f: Path, text: str) -> list[str]:
    """A package's "one stage a module: a -> b -> c" names that are not its modules."""
    if f.name != "__init__.py" or "a module:" not in text:
        return []
    chain = text.split("a module:", 1)[1]
    words = [re.match(r"\s*(\w+)", w) for w in chain.split("->")]
    return [m.group(1) for m in words if m and not (f.parent / f"{m.group(1)}.py").exists()]


def stale_pointers(f: Path) -> list[tuple[int, str]]:
    """(line, pointer) for every pointer of `f` that does not resolve."""
    out = []
    for line, text in _texts(f):
        spans = re.findall(r"`([^`\n]+)`", text) + re.findall(r"\bsee ([\w./-]+\.(?:py|md))\b", text)
        for span in spans:
            span = span.strip()
            if span.startswith(("out/", "DIR/")):  # an output, under the placeholder of its folder
                continue
            if _FILE.fullmatch(span):
                ok = _file_exists(span, f)
            elif span.startswith("starplanner.") and _NAME.fullmatch(span):
                ok = _resolves(span)
            elif (m := re.fullmatch(rf"({_NAME.pattern})(\(.*\))?", span)) and ("_" in m.group(1) or m.group(2)):
                parts = m.group(1).split(".")
                ok = all(p in _names() for p in parts) or (len(parts) > 1 and _importable(parts[0])
                                                           and _resolves(m.group(1)))
            else:
                continue
            if not ok:
                out.append((line, span))
        out += [(line, w) for w in _stage_chain(f, text)]
    return out


@cache
def _all_stale() -> dict[tuple[str, str], int]:
    found = {}
    for f in (f for package in PACKAGES for f in _sources(package)):
        for line, pointer in stale_pointers(f):
            found[(str(f.relative_to(ROOT)), pointer)] = line
    return found


def test_every_pointer_in_the_packages_resolves():
    stale = _all_stale()
    assert not stale, "\n".join(f"{f}:{line}: `{p}` does not resolve" for (f, p), line in stale.items())


def test_the_checker_finds_each_kind_of_stale_pointer(tmp_path):
    f = tmp_path / "mod.py"
    f.write_text('"""See `starplanner.pathfile.no_such_thing`, `starplanner.nowhere`, `gone.py` and\n'
                 '`_never_defined_anywhere()`; `starplanner.pathfile.read_path_file`, `pathwalk.py`, `collision.py`\n'
                 '(a package), `yaml.safe_load` and `result_to_dict` resolve."""\n# see NOWHERE.md\n')
    assert [p for _, p in stale_pointers(f)] == ["starplanner.pathfile.no_such_thing", "starplanner.nowhere",
                                                 "gone.py", "_never_defined_anywhere()", "NOWHERE.md"]
