"""Hostile values through every subcommand: 1e308 in every numeric field of a path file and of a scene, time limits
past the largest, drawings with a zero viewBox or a <use> that expands to 10^7 elements. Each is a verdict or
one line and exit 2, never a traceback, and nothing is written outside the outputs asked for or over a file."""

import copy
import hashlib
import json
from pathlib import Path

import pytest
from conftest import EXAMPLE

from starplanner import get_planner
from starplanner.cli import main
from starplanner.pathfile import result_to_dict
from starplanner.scene import scene_from_dict

HUGE = [1e308, -1e308]


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """The example scene and the path file `plan` writes for it."""
    scene = scene_from_dict(copy.deepcopy(EXAMPLE))
    return result_to_dict(get_planner("star").plan(scene), scene, 0.05)


def _numeric_fields(d, prefix=()):
    """The paths to every number of a JSON value (the first row of a list of rows stands for the rest)."""
    if isinstance(d, dict):
        for k, v in d.items():
            yield from _numeric_fields(v, prefix + (k,))
    elif isinstance(d, list):
        rows = d[:1] if d and isinstance(d[0], (list, dict)) and len(d) > 2 else d
        for i, v in enumerate(rows):
            yield from _numeric_fields(v, prefix + (i,))
    elif isinstance(d, (int, float)) and not isinstance(d, bool):
        yield prefix


def _set(d, where, value):
    d = copy.deepcopy(d)
    target = d
    for k in where[:-1]:
        target = target[k]
    target[where[-1]] = value
    return d


def _tree(folder: Path) -> dict[str, str]:
    """Every file under `folder` (hidden ones too) with a hash of its bytes."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in folder.rglob("*") if p.is_file()}


def run(capsys, folder: Path, argv: list[str], may_write: tuple[str, ...] = (), needle: str | None = None) -> int:
    """`main(argv)`; asserts one line of stderr and no traceback when it exits 2, and that no file under `folder`
    but those in `may_write` was created or changed (none where it exits 2)."""
    before = _tree(folder)
    code = main(argv)
    out, err = capsys.readouterr()
    assert code in (0, 1, 2), (argv, code)
    assert "Traceback" not in out + err, err
    if code == 2:
        assert len(err.splitlines()) == 1 and "error: " in err, err  # argparse's begin "starplanner plan: error:"
    assert needle is None or needle in err, err
    after = _tree(folder)
    changed = {k for k in after if before.get(k) != after[k]} | (before.keys() - after.keys())
    allowed = set() if code == 2 else set(may_write)
    assert changed <= allowed, (argv, changed)
    return code


@pytest.fixture
def folder(tmp_path):
    (tmp_path / "s.json").write_text(json.dumps(EXAMPLE))
    (tmp_path / "keep.json").write_text('{"a user\'s file": true}\n')  # an --out that must survive a failure
    return tmp_path


def test_every_numeric_field_of_a_path_file_at_1e308(written, folder, capsys):
    fields = list(_numeric_fields(written))
    assert len(fields) >= 14  # the metadata, a primitive's six and a pose's four
    for where in fields:
        for value in HUGE:
            f = folder / "p.json"
            f.write_text(json.dumps(_set(written, where, value)))
            code = run(capsys, folder, ["check", str(folder / "s.json"), str(f)])
            assert code in (1, 2), where  # never VALID
            if value > 0 and where[-1] in ("theta", 2, "curvature"):  # what show reads and the reader lets by
                run(capsys, folder, ["show", str(folder / "s.json"), "--path", str(f), "--out",
                                     str(folder / "keep.png")], may_write=("keep.png",))
    run(capsys, folder, ["animate", str(folder / "s.json"), str(f), "--frames", "2", "--out",
                         str(folder / "keep.gif")], may_write=("keep.gif",))


def test_every_numeric_field_of_a_scene_at_1e308(folder, capsys):
    fields = list(_numeric_fields(EXAMPLE))
    assert len(fields) >= 4 + 2 * 2 + 3 + 3 + 3
    (folder / "p.json").write_text(json.dumps({"poses": [[1, 1, 0, 1], [2, 1, 0, 1]]}))
    for where in fields:
        for value in HUGE:
            f = folder / "hostile.json"
            f.write_text(json.dumps(_set(EXAMPLE, where, value)))
            code = run(capsys, folder, ["plan", str(f), "--time-limit", "2", "--out", str(folder / "keep.json")],
                       may_write=("keep.json",))
            if where[0] in ("bounds", "vehicle") or where[:2] in (("start", 0), ("start", 1), ("goal", 0),
                                                                 ("goal", 1)):
                assert code == 2, where  # a refused scene
            run(capsys, folder, ["check", str(f), str(folder / "p.json")])
            if value > 0:
                run(capsys, folder, ["show", str(f), "--out", str(folder / "keep.png")], may_write=("keep.png",))


@pytest.mark.parametrize("argv,needle", [
    (["plan", "{s}", "--time-limit", "1e300"], "argument --time-limit: must be a number of seconds in (0, 1e+06]"),
    (["plan", "{s}", "--time-limit", "1e7"], "argument --time-limit"),
    (["plan", "{s}", "--time-limit", "1e-320"], None),  # > 0: a limit that has passed before planning starts
    (["compare", "{s}", "--time-limit", "1e300"], "argument --time-limit"),
    (["plan", "{s}", "--step", "1e300"], "--step 1e+300: must be at most the scene's diagonal"),
    (["plan", "{s}", "--seed", str(2**64)], "argument --seed"),
    (["compare", "{s}", "--seeds", str(10**20)], "argument --seeds: must be an integer in [1, 100,000]"),
    (["compare", "{s}", "--workers", str(10**11)], "argument --workers: must be an integer in [1, 4,096]"),
    (["planners", "--params", "1e308"], "unknown planner '1e308'"),
    (["animate", "{s}", "{s}", "--fps", "1e308", "--out", "{d}/a.gif"], None),
])
def test_huge_and_tiny_numbers_on_the_command_line(folder, capsys, argv, needle):
    argv = [a.format(s=folder / "s.json", d=folder) for a in argv]
    code = run(capsys, folder, argv, may_write=("a.gif",), needle=needle)
    if needle:
        assert code == 2


SVG = '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" {attrs}>{body}</svg>'
RECT = '<rect x="2" y="2" width="3" height="3"/>'


def _bomb(levels: int = 7, fan: int = 10) -> str:
    """`fan` <use> of the level below at each of `levels` levels: fan ** levels rectangles in a 2 KB file."""
    defs = [f'<g id="l0">{RECT}</g>']
    for k in range(1, levels + 1):
        defs.append(f'<g id="l{k}">' + "".join(f'<use xlink:href="#l{k - 1}"/>' for _ in range(fan)) + "</g>")
    return SVG.format(attrs='viewBox="0 0 20 20"', body="<defs>" + "".join(defs) + f'</defs><use href="#l{levels}"/>')


@pytest.mark.parametrize("text,needle", [
    (SVG.format(attrs='viewBox="0 0 0 0"', body=RECT), "viewBox '0 0 0 0': width and height must be finite and > 0"),
    (SVG.format(attrs='viewBox="0 0 -5 10"', body=RECT), "width and height must be finite and > 0"),
    (SVG.format(attrs='viewBox="0 0 nan 10"', body=RECT), "width and height must be finite and > 0"),
    (SVG.format(attrs='viewBox="0 0 10"', body=RECT), "expected four numbers"),
    (SVG.format(attrs='width="0" height="0"', body=RECT), None),
    (_bomb(), "expands to more than 50,000 elements once every <use> is inlined"),
    (SVG.format(attrs='viewBox="0 0 20 20"', body='<g id="a"><use href="#a"/></g>'), "a <use> contains itself"),
    (SVG.format(attrs='viewBox="0 0 20 20"', body="<g>" * 3000 + RECT + "</g>" * 3000), "nested more deeply"),
    (SVG.format(attrs='viewBox="0 0 20 20"', body='<rect x="1e308" y="2" width="1e308" height="3"/>'), None),
    (SVG.format(attrs='viewBox="0 0 1e308 1e308"', body=RECT), None),
    ("<svg", "not a readable SVG"),
])
def test_hostile_drawings_are_one_line(folder, capsys, text, needle):
    import time

    f = folder / "d.svg"
    f.write_text(text)
    assert len(text) < 5000 or needle != "expands"
    t0 = time.perf_counter()
    code = run(capsys, folder, ["import-svg", str(f), "--out", str(folder / "keep.json")], may_write=("keep.json",),
               needle=needle)
    assert time.perf_counter() - t0 < 30
    if needle:
        assert code == 2


def test_the_bomb_is_refused_before_it_is_expanded(folder, capsys):
    import time

    (folder / "d.svg").write_text(_bomb())
    assert len(_bomb()) < 2500  # 10^7 rectangles once expanded
    t0 = time.perf_counter()
    assert main(["import-svg", str(folder / "d.svg"), "--out", str(folder / "o.json")]) == 2
    assert time.perf_counter() - t0 < 2.0
    assert "expands to more than 50,000 elements" in capsys.readouterr().err


def test_an_import_that_needs_more_memory_than_its_cap_is_refused_in_one_line(folder, capsys, monkeypatch):
    import numpy as np

    import starplanner.svgimport as svgimport

    def greedy(*args, **kw):
        return np.ones(3 << 30, dtype=np.uint8)  # 3 GiB: past the child's 1 GiB cap

    monkeypatch.setattr(svgimport, "scene_from_svg", greedy)
    (folder / "d.svg").write_text(SVG.format(attrs='viewBox="0 0 20 20"', body=RECT))
    code = run(capsys, folder, ["import-svg", str(folder / "d.svg"), "--out", str(folder / "keep.json")],
               needle="reading the drawing needs more than 1 GiB of memory (the cap of an import): refused")
    assert code == 2


@pytest.mark.parametrize("argv,needle", [
    (["plan", "{d}/s.json", "--out", "{d}/s.json"], "--out {d}/s.json: that is the scene file read"),
    (["plan", "{d}/s.json", "--plot", "{d}/./s.json"], None),  # a figure needs a figure's extension: refused too
    (["show", "{d}/s.json", "--path", "{d}/p.svg", "--out", "{d}/p.svg"], "that is the path file read"),
    (["import-svg", "{d}/p.svg", "--out", "{d}/p.svg"], "--out {d}/p.svg: that is the svg file read"),
])
def test_an_output_over_the_commands_own_input_is_refused(folder, capsys, argv, needle):
    (folder / "p.svg").write_text(SVG.format(attrs='viewBox="0 0 20 20"', body=RECT))
    argv = [a.format(d=folder) for a in argv]
    assert run(capsys, folder, argv, needle=needle and needle.format(d=folder)) == 2
