"""The layout's rules, read from the source: the installed packages never import the repository's experiments, no
test outside the tests of experiments does either, no module is over 400 lines, and the packages import no module
in a circle (module-level imports: what runs when a module is imported)."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = {"starplanner": ROOT / "starplanner", "starplanner_baselines": ROOT / "baselines" / "starplanner_baselines"}
# the tests of the repository's experiments (figures, tables, perf, the docs and their generated blocks)
EXPERIMENT_TESTS = {"test_experiments.py", "test_committed_studies.py", "test_fidelity.py", "test_perf.py",
                    "test_plot_animate.py", "test_suites.py", "test_cli_messages.py", "test_cli_outputs.py",
                    "test_docs.py", "test_tune.py"}
MAX_LINES = 400


def _modules():
    for pkg, root in PACKAGES.items():
        for f in sorted(root.rglob("*.py")):
            rel = f.relative_to(root).with_suffix("")
            parts = [pkg, *rel.parts]
            if parts[-1] == "__init__":
                parts = parts[:-1]
            yield ".".join(parts), f


def _imports(tree: ast.AST, name: str, is_package: bool, top_only: bool):
    body = tree.body if top_only else list(ast.walk(tree))
    for node in body:
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: resolved against the module's package
                base = name.split(".")[: len(name.split(".")) - node.level + (1 if is_package else 0)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            yield mod
            yield from (f"{mod}.{a.name}" for a in node.names)


def test_no_installed_module_or_non_experiment_test_imports_experiments():
    offenders = []
    for name, f in _modules():
        tree = ast.parse(f.read_text())
        if any(m == "experiments" or m.startswith("experiments.") for m in _imports(tree, name, False, False)):
            offenders.append(name)
    for f in sorted((ROOT / "tests").glob("*.py")):
        if f.name in EXPERIMENT_TESTS:
            continue
        tree = ast.parse(f.read_text())
        if any(m == "experiments" or m.startswith("experiments.") for m in _imports(tree, f.stem, False, False)):
            offenders.append(f.name)
    assert offenders == []


def test_no_module_is_over_400_lines():
    long = {name: n for name, f in _modules() if (n := len(f.read_text().splitlines())) > MAX_LINES}
    assert long == {}


def test_no_module_level_import_cycle():
    graph = {}
    known = dict(_modules())
    for name, f in known.items():
        tree = ast.parse(f.read_text())
        deps = set()
        for m in _imports(tree, name, f.name == "__init__.py", True):
            while m and m not in known:  # `from a.b import c`: the module a.b (c may be a name in it)
                m = m.rpartition(".")[0]
            if m and m != name:
                deps.add(m)
        graph[name] = deps
    # a package imports its parents' __init__ first: those edges are not cycles of the code's own making
    seen, stack, cycles = set(), [], []

    def visit(n):
        if n in stack:
            cycles.append(stack[stack.index(n):] + [n])
            return
        if n in seen:
            return
        seen.add(n)
        stack.append(n)
        for d in sorted(graph.get(n, ())):
            if not n.startswith(d + "."):  # a submodule importing its own package's face
                visit(d)
        stack.pop()

    for n in sorted(graph):
        visit(n)
    assert cycles == []
