"""Inputs that must never hang or be half-read: YAML anchors and aliases (a billion-laughs bomb) in scenes and
path files are refused before anything expands them."""

import subprocess
import sys
import textwrap

import pytest
from conftest import ROOT

from starplanner.files import read_data

LEVELS = "abcdefghi"


def alias_bomb() -> str:
    """9 levels of 9 aliases each (9^9 = 387 million leaves once expanded), in a file of 16 lines: a scene's keys
    and, under `note`, the bomb."""
    lines = ['a: &a ["x", "x", "x", "x", "x", "x", "x", "x", "x"]']
    for prev, cur in zip(LEVELS, LEVELS[1:], strict=False):
        lines.append(f"{cur}: &{cur} [" + ", ".join([f"*{prev}"] * 9) + "]")
    lines += ["name: bomb", "bounds: [0, 0, 10, 10]", "obstacles: []",
              "vehicle: {length: 1.0, width: 0.6, turning_radius: 1.0}", "start: [1, 1, 0]", "goal: [9, 9, 0]",
              "note: *i"]
    return "\n".join(lines) + "\n"


_RUN = """
import sys, time
from starplanner.cli import main
t0 = time.perf_counter()
code = main(sys.argv[1:])
print("elapsed", time.perf_counter() - t0)
sys.exit(code)
"""


@pytest.mark.parametrize("command", ["plan", "check-scene", "check-path"])
def test_an_alias_bomb_is_a_one_line_error_not_a_hang(tmp_path, command):
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text(alias_bomb())
    assert len(alias_bomb().splitlines()) == 16
    good = ROOT / "examples" / "example.json"
    args = {"plan": ["plan", str(bomb), "--out", str(tmp_path / "p.json")],
            "check-scene": ["check", str(bomb), str(bomb)],
            "check-path": ["check", str(good), str(bomb)]}[command]
    out = subprocess.run([sys.executable, "-c", _RUN, *args], capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert out.returncode == 2, out
    assert out.stderr.count("\n") == 1 and "alias" in out.stderr, out.stderr
    assert float(out.stdout.split()[-1]) < 5.0


def test_anchors_and_aliases_are_refused_wherever_yaml_is_read(tmp_path):
    p = tmp_path / "a.yaml"
    p.write_text(textwrap.dedent("""\
        x: &one 1
        y: *one
        """))
    with pytest.raises(ValueError, match=r"a.yaml: not valid YAML \(anchors and aliases .* line 1"):
        read_data(p)
    p.write_text("x: &one 1\n")  # an anchor alone expands nothing, but is refused too: one rule
    with pytest.raises(ValueError, match="anchors and aliases"):
        read_data(p)
    p.write_text("x: [1, 2, {y: 3}]\nz: 'a*b&c'\n")  # the characters inside values are just text
    assert read_data(p) == {"x": [1, 2, {"y": 3}], "z": "a*b&c"}
