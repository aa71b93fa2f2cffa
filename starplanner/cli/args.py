"""Argument types of the command line: each checks its value at parse time and names the problem in one line."""

from __future__ import annotations

import argparse
import math
import os
import stat
from pathlib import Path as FilePath

MAX_FRAMES = 200  # starplanner.animate.MAX_FRAMES (not imported here: it brings matplotlib); a test ties them
MAX_HOLD = 50  # starplanner.animate.MAX_HOLD, the frames that hold the last pose (tied by the same test)


def _converted(text: str, convert, what: str):
    """`convert(text)`, or the one-line argparse error naming `what` was expected."""
    try:
        return convert(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None


def positive_float(text: str) -> float:
    v = _converted(text, float, "a number")
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return v


def time_limit(text: str) -> float:
    """A time limit in seconds: a finite number in (0, starplanner.planner.MAX_TIME_LIMIT] (beyond, a limit is a
    typo, and deadlines that far overflow in OMPL)."""
    from starplanner.planner import MAX_TIME_LIMIT

    v = _converted(text, float, "a number of seconds")
    if not (math.isfinite(v) and 0 < v <= MAX_TIME_LIMIT):
        raise argparse.ArgumentTypeError(f"must be a number of seconds in (0, {MAX_TIME_LIMIT:g}], got {text!r}")
    return v


def nonnegative_float(text: str) -> float:
    v = _converted(text, float, "a number")
    if not (math.isfinite(v) and v >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text!r}")
    return v


def seed_int(text: str) -> int:
    v = _converted(text, int, "an integer")
    if not 0 <= v < 2**32:
        raise argparse.ArgumentTypeError(f"must be an integer in [0, 2**32), got {text!r}")
    return v


def frame_count(text: str) -> int:
    v = _converted(text, int, "an integer")
    if not 2 <= v <= MAX_FRAMES:  # the animation's own cap: more would be dropped silently
        raise argparse.ArgumentTypeError(f"must be between 2 and {MAX_FRAMES}, got {text!r}")
    return v


def _stat(path: FilePath):
    """`os.stat(path)`, or None where nothing is there (OSError for anything else: a name too long, a loop)."""
    try:
        return path.stat()
    except (FileNotFoundError, NotADirectoryError):
        return None


def parent_problem(path: str | FilePath) -> str | None:
    """Why a file or folder could not be written at `path`, as far as can be known before writing: the nearest
    existing ancestor is a file (so the folders cannot be created), or a folder this process may not write in;
    an existing `path` that may not be overwritten. None when nothing stands in the way.

    Parameters
    ----------
    path : str or pathlib.Path
        The file (or folder) to be written; its missing parent folders would be created.

    Returns
    -------
    str or None
        The problem in a few words, naming the ancestor, or None.
    """
    path = FilePath(path)
    try:
        own = _stat(path)
        if own is not None:
            if not os.access(path, os.W_OK):
                return f"{str(path)!r} may not be written (permission denied)"
            return None
        anc = path.parent
        while (st := _stat(anc)) is None and anc != anc.parent:
            anc = anc.parent
    except OSError as exc:
        return f"{str(path)!r}: {exc.strerror or exc}"
    if st is None:
        return None
    if not stat.S_ISDIR(st.st_mode):
        return f"{str(anc)!r} is a file, not a folder"
    if not os.access(anc, os.W_OK | os.X_OK):
        return f"cannot create files in {str(anc)!r} (permission denied)"
    return None


def _not_a_directory(text: str) -> str:
    if not text:
        raise argparse.ArgumentTypeError("empty file name")
    try:
        is_dir = FilePath(text).is_dir()
    except OSError as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: {exc.strerror or exc}") from None
    if is_dir or text.endswith(("/", "\\")):
        raise argparse.ArgumentTypeError(f"{text!r} is a directory; give a file name")
    if problem := parent_problem(text):
        raise argparse.ArgumentTypeError(problem)
    return text


def output_file(text: str) -> str:
    """A file to write (JSON, YAML): not a directory, where its parent folders can be created (they are created
    when it is written)."""
    return _not_a_directory(text)


def output_folder(text: str) -> str:
    """A folder to write into: not a file, and creatable (its missing parents are created when written)."""
    if not text:
        raise argparse.ArgumentTypeError("empty folder name")
    try:
        st = _stat(FilePath(text))
    except OSError as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: {exc.strerror or exc}") from None
    if st is not None and not stat.S_ISDIR(st.st_mode):
        raise argparse.ArgumentTypeError(f"{text!r} is a file, not a folder")
    if st is not None:
        if not os.access(text, os.W_OK | os.X_OK):
            raise argparse.ArgumentTypeError(f"cannot create files in {text!r} (permission denied)")
        return text
    if problem := parent_problem(text):
        raise argparse.ArgumentTypeError(problem)
    return text


def figure_file(text: str) -> str:
    """A figure to write: an extension matplotlib can write (.png, .pdf, .svg, ...), not a directory."""
    _not_a_directory(text)
    from starplanner.plot import figure_formats

    ext = FilePath(text).suffix.lower().lstrip(".")
    if ext not in figure_formats():
        raise argparse.ArgumentTypeError(f"{text!r}: cannot write a figure as {'.' + ext if ext else 'no extension'}"
                                         f"; use one of {', '.join('.' + e for e in figure_formats())}")
    return text


def animation_file(text: str) -> str:
    """An animation to write: .gif (Pillow), or .mp4 when ffmpeg is installed."""
    _not_a_directory(text)
    ext = FilePath(text).suffix.lower()
    if ext == ".mp4":
        from matplotlib import animation

        if not animation.writers.is_available("ffmpeg"):
            raise argparse.ArgumentTypeError(f"{text!r}: MP4 needs ffmpeg, which is not installed; write a .gif")
    elif ext != ".gif":
        raise argparse.ArgumentTypeError(f"{text!r}: an animation is written as .gif (or .mp4 with ffmpeg)")
    return text


def vehicle_spec(text: str):
    from starplanner.scene import Vehicle

    try:
        length, width, radius = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected LENGTH,WIDTH,TURNING_RADIUS, got {text!r}") from None
    if not all(math.isfinite(v) and v > 0 for v in (length, width, radius)):
        raise argparse.ArgumentTypeError(f"length, width and turning radius must be finite and > 0, got {text!r}")
    try:
        return Vehicle(length, width, radius)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def pose_spec(text: str):
    from starplanner.scene import Pose

    try:
        x, y, deg = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y,HEADING_DEG, got {text!r}") from None
    if not all(math.isfinite(v) for v in (x, y, deg)):
        raise argparse.ArgumentTypeError(f"x, y and heading must be finite, got {text!r}")
    return Pose(x, y, math.radians(deg))


def count(text: str) -> int:
    """An integer >= 1 (seeds, workers)."""
    v = _converted(text, int, "an integer")
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
    return v


def count_at_most(most: int):
    """The argument type of an integer in [1, most] (compare's seeds and workers): a larger one is a typo, and
    would be built into that many runs or threads before anything else could say so."""

    def parse(text: str) -> int:
        v = count(text)
        if v > most:
            raise argparse.ArgumentTypeError(f"must be an integer in [1, {most:,}], got {text!r}")
        return v

    return parse


def name_list(text: str) -> list[str]:
    """Comma-separated names (planners), none empty."""
    names = [n.strip() for n in text.split(",")]
    if not all(names):
        raise argparse.ArgumentTypeError(f"expected NAME[,NAME...], got {text!r}")
    return names
