"""The planner registry: one name per planner, no silent overwrites, one time-limit channel."""

import pytest

from starplanner import registry
from starplanner.path import Path, line
from starplanner.planner import Planner, PlanResult, solved
from starplanner.registry import register


@pytest.fixture
def clean_registry(monkeypatch):
    registry._load()  # first, so that what these tests register is all that is thrown away
    monkeypatch.setattr(registry, "_REGISTRY", dict(registry._REGISTRY))


class _Straight(Planner):
    """A line from the start towards the goal; these tests look only at the names and limits it is given."""

    seen: list = []

    def _solve(self, scene, stop, seed) -> PlanResult:
        type(self).seen.append(stop.time_limit)
        s, g = scene.start, scene.goal
        return solved(Path([line(s, s.distance(g))]))


def test_the_decorator_gives_the_class_its_name(clean_registry):
    cls = register("t-straight")(type("T", (_Straight,), {}))
    assert cls.name == "t-straight"
    assert registry.get_planner("t-straight").name == "t-straight"


def test_a_name_is_registered_once(clean_registry):
    register("t-once")(type("A", (_Straight,), {}))
    with pytest.raises(ValueError, match="registered twice"):
        register("t-once")(type("B", (_Straight,), {}))
    with pytest.raises(ValueError, match="give one name"):
        register("t-other")(type("C", (_Straight,), {"name": "t-c"}))


def test_importing_a_module_again_registers_the_same_planner_again():
    import importlib

    import starplanner.reeds_shepp_planner as module

    importlib.reload(module)
    assert registry.get_planner("reeds-shepp").name == "reeds-shepp"


def test_solve_always_receives_the_effective_time_limit(clean_registry, example_scene):
    cls = register("t-limit")(type("L", (_Straight,), {"default_time_limit": 7.0, "seen": []}))
    p = cls()
    p.plan(example_scene)
    p.plan(example_scene, time_limit=2.5)
    assert cls.seen == [7.0, 2.5]
    with pytest.raises(ValueError, match="time_limit"):
        p.plan(example_scene, time_limit=0)
    with pytest.raises(ValueError, match="time_limit"):  # OMPL's int64 nanosecond deadlines overflow past ~7e9 s
        p.plan(example_scene, time_limit=9.3e18)


def test_an_unknown_name_suggests_the_closest_ones():
    with pytest.raises(KeyError, match="did you mean 'star-plus'"):
        registry.get_planner("star-pluss")
    with pytest.raises(KeyError, match="starplanner planners"):
        registry.get_planner("no-such-thing")


def test_a_plugin_file_imported_by_name_and_loaded_by_path_registers_once(tmp_path, monkeypatch):
    from starplanner.registry import load_plugin, planners

    (tmp_path / "twice_plugin.py").write_text(
        "from starplanner.planner import Planner, failed\nfrom starplanner.registry import register\n\n"
        "@register('twice-toy')\nclass Toy(Planner):\n    def _solve(self, scene, stop, seed):\n"
        "        return failed('a toy')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    __import__("twice_plugin")
    load_plugin(str(tmp_path / "twice_plugin.py"))  # the same file: no "registered twice"
    assert planners().count("twice-toy") == 1


def test_a_plugins_own_value_error_names_the_plugin(tmp_path):
    from starplanner.registry import load_plugin

    bad = tmp_path / "bad_plugin.py"
    bad.write_text("raise ValueError('my own problem')\n")
    with pytest.raises(ValueError, match=r"plugin .*bad_plugin\.py: cannot be loaded \(ValueError: my own problem"):
        load_plugin(str(bad))
