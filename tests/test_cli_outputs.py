"""Every output path: an OS problem is one line and exit 2, found before any planning where it can be known (a
parent that is a file, a folder that may not be written), and caught around the final write where it cannot."""

import json
import os
from pathlib import Path

import pytest

from experiments.run import main as experiments_main
from starplanner.cli import main
from starplanner.cli.args import parent_problem

SVG = ('<svg xmlns="http://www.w3.org/2000/svg" width="20" height="10">'
       '<rect x="5" y="2" width="4" height="4"/></svg>')


@pytest.fixture
def d(tmp_path, example_dict):
    (tmp_path / "s.json").write_text(json.dumps(example_dict))
    (tmp_path / "p.json").write_text(json.dumps({"poses": [[1, 1, 0, 1], [2, 1, 0, 1]]}))
    (tmp_path / "d.svg").write_text(SVG)
    (tmp_path / "afile").write_text("not a folder")
    return tmp_path


def _tree(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


# every output option, each under a parent that is a file; {d} is the test's folder
UNDER_A_FILE = [
    ["plan", "{d}/s.json", "--out", "{d}/afile/x.json"],
    ["plan", "{d}/s.json", "--out", "{d}/afile/deeper/x.json"],
    ["plan", "{d}/s.json", "--plot", "{d}/afile/x.png"],
    ["plan", "{d}/s.json", "--animate", "{d}/afile/x.gif"],
    ["show", "{d}/s.json", "--out", "{d}/afile/x.png"],
    ["animate", "{d}/s.json", "{d}/p.json", "--out", "{d}/afile/x.gif"],
    ["import-svg", "{d}/d.svg", "--out", "{d}/afile/x.json"],
    ["compare", "{d}/s.json", "--out", "{d}/afile/study"],
    ["compare", "{d}/s.json", "--out", "{d}/afile"],
]


@pytest.mark.parametrize("argv", UNDER_A_FILE, ids=[" ".join(a[:1] + a[-2:-1]) for a in UNDER_A_FILE])
def test_an_output_under_a_file_is_refused_before_any_planning(d, capsys, argv):
    before = _tree(d)
    assert main([a.format(d=d) for a in argv]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and "afile" in lines[0] and "not a folder" in lines[0], captured.err
    assert captured.out == ""  # nothing planned, nothing said about a plan
    assert _tree(d) == before


def test_experiments_out_under_a_file_is_one_line(d, capsys):
    assert experiments_main(["fig3", "--out", str(d / "afile" / "f")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not a folder" in err[0]
    assert experiments_main(["plus", "--out", str(d / "afile")]) == 2
    assert experiments_main(["compare", "--quick", "--out", str(d / "afile")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 2


def test_a_name_too_long_is_refused_up_front(d, capsys):
    assert main(["plan", str(d / "s.json"), "--out", str(d / ("x" * 300 + ".json"))]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "too long" in err[0]


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write in any folder")
def test_a_folder_that_may_not_be_written_is_refused_up_front(d, capsys):
    locked = d / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        assert parent_problem(locked / "x.json") is not None
        assert main(["plan", str(d / "s.json"), "--out", str(locked / "sub" / "x.json")]) == 2
        assert "permission denied" in capsys.readouterr().err
    finally:
        locked.chmod(0o700)


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full (a device whose writes fail)")
def test_a_write_that_fails_after_planning_is_one_line(d, capsys):
    # /dev/full exists and is writable, so no check can foresee that writing it fails (ENOSPC)
    assert main(["plan", str(d / "s.json"), "--out", "/dev/full"]) == 2
    captured = capsys.readouterr()
    assert "solved" in captured.out  # the planning happened ...
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and "cannot write the path file '/dev/full'" in err[0]  # ... the write failed, one line
    assert main(["import-svg", str(d / "d.svg"), "--out", "/dev/full"]) == 2
    assert "cannot write the scene file" in capsys.readouterr().err


def test_a_figure_that_fails_to_write_is_one_line_after_the_path_file(d, capsys, monkeypatch):
    import matplotlib.figure

    def full(*args, **kw):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", full)
    out = d / "new.json"
    assert main(["plan", str(d / "s.json"), "--out", str(out), "--plot", str(d / "new.png")]) == 2
    captured = capsys.readouterr()
    assert json.loads(out.read_text())["status"] == "solved"  # the path file was written first
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and "cannot write the figure" in err[0] and "No space left" in err[0]
    assert "Traceback" not in captured.err


def test_a_failed_plan_draws_the_offsets_that_stopped_it(tmp_path, capsys, monkeypatch):
    # the goal of the slot lies inside the paper's offset polygons: star fails, and the figure shows why
    import shapely

    import starplanner.plot as plot
    from starplanner.suites.builtin import tight

    scene = next(s for s in tight(10) if s.name == "parallel-2.2")
    f = tmp_path / "slot.json"
    f.write_text(json.dumps(scene.to_dict()))
    seen = {}
    real = plot.plot_scene

    def spy(*args, **kw):
        seen.update(kw)
        return real(*args, **kw)

    monkeypatch.setattr(plot, "plot_scene", spy)
    assert main(["plan", str(f), "--planner", "star", "--plot", str(tmp_path / "slot.png")]) == 1
    assert (tmp_path / "slot.png").stat().st_size > 0
    goal = shapely.Point(scene.goal.x, scene.goal.y)
    assert seen["offsets"] and any(o.buffer(1e-9).contains(goal) for o in seen["offsets"])
