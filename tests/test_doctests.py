"""Every example in the package's docstrings runs, and gives what it says (numpy-style Examples sections)."""

import doctest
import importlib
import pkgutil

import pytest

import starplanner
import starplanner_baselines

MODULES = sorted(m.name for pkg in (starplanner, starplanner_baselines)
                 for m in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + ".") if not m.name.endswith("__main__"))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name, monkeypatch):
    monkeypatch.chdir(starplanner.__path__[0] + "/..")  # examples name files relative to the repository's root
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE, verbose=False)
    assert result.failed == 0


def test_the_public_entry_points_have_examples():
    from starplanner import euclidean_shortest_path, evaluate, get_planner, validate
    from starplanner.lower_bound import lower_bound
    from starplanner.star.pipeline import plan_pipeline
    from starplanner.steering.reeds_shepp import shortest_word

    for f in (evaluate, validate, lower_bound, get_planner, shortest_word, plan_pipeline, euclidean_shortest_path):
        doc = f.__doc__ or ""
        assert "Parameters" in doc and "Returns" in doc and ">>>" in doc, f.__name__
