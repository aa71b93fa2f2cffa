"""Animations of the vehicle driving a path: GIF through matplotlib's Pillow writer, MP4 when ffmpeg is installed.

Each frame shows the scene, the whole path faintly, the trail driven so far (forward and reverse in their
colours), the vehicle's footprint at the current pose, and an arc-length counter. Frames are spaced evenly in
arc length and at most `MAX_FRAMES`, so a GIF takes seconds to write and stays small; the last pose is then held
for one second, in at most `MAX_HOLD` more frames (a GIF gives the held frames the second between them; an MP4 at
more than MAX_HOLD frames per second holds it MAX_HOLD frames), so no animation has more than MAX_FRAMES +
MAX_HOLD frames whatever `fps` is. A GIF plays at most GIF_MAX_FPS frames per second (its delays are hundredths
of a second, and viewers show shorter ones as 100 ms); a faster rate needs an MP4. A path of zero length (start and
goal one pose) is a still: the scene with the footprint at that pose, held one second.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path as FilePath

import numpy as np

from starplanner.collision import footprint_corners
from starplanner.path import Path
from starplanner.plot import (
    FORWARD_COLOR,
    REVERSE_COLOR,
    draw_scene,
    path_legend_handles,
    planner_color,
    plt,
)
from starplanner.scene import Scene

MAX_FRAMES = 200
MAX_HOLD = 50  # frames holding the last pose (one second's worth at most)
GIF_MAX_FPS = 50.0  # GIF delays are whole hundredths of a second, and viewers show delays under 20 ms as 100 ms


def writer_for(out: str | FilePath, fps: float):
    """The matplotlib writer for `out`'s extension; ValueError with the reason if it cannot be written."""
    from matplotlib import animation

    ext = FilePath(out).suffix.lower()
    if ext == ".gif":
        return animation.PillowWriter(fps=fps)
    if ext == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise ValueError(f"{out}: MP4 needs ffmpeg, which is not installed; write a .gif instead")
        return animation.FFMpegWriter(fps=fps)
    raise ValueError(f"{out}: an animation is written as .gif (or .mp4 with ffmpeg)")


def _frame_arcs(length: float, frames: int) -> np.ndarray:
    if not length > 0:  # nothing to drive: one still frame (then the hold)
        return np.zeros(1)
    return np.linspace(0.0, length, max(2, min(frames, MAX_FRAMES)))


def hold_frames(fps: float) -> int:
    """Frames holding the last pose: one second's worth, at least 1 and at most MAX_HOLD."""
    return int(min(max(1, round(fps)), MAX_HOLD))


@dataclass
class _Track:
    """One path's artists in one axes, updated frame by frame."""

    ax: object
    scene: Scene
    path: Path
    color_fwd: str
    color_rev: str
    poses: np.ndarray  # (n, 4) dense samples: x, y, theta, direction
    arcs: np.ndarray  # arc length of each sample

    @classmethod
    def build(cls, ax, scene: Scene, path: Path, color_fwd: str, color_rev: str) -> _Track:
        step = max(path.length / 600.0, 1e-6)
        poses = path.sample(step)
        seg = np.hypot(np.diff(poses[:, 0]), np.diff(poses[:, 1]))
        arcs = np.concatenate([[0.0], np.cumsum(seg)])
        ax.plot(poses[:, 0], poses[:, 1], color="#999999", lw=1.0, alpha=0.6, zorder=3)
        t = cls(ax, scene, path, color_fwd, color_rev, poses, arcs)
        (t.fwd,) = ax.plot([], [], color=color_fwd, lw=2.2, zorder=4)
        (t.rev,) = ax.plot([], [], color=color_rev, lw=2.2, ls="--", zorder=4)
        from matplotlib.patches import Polygon as MplPolygon

        t.body = MplPolygon(np.zeros((4, 2)), closed=True, facecolor=color_fwd, alpha=0.45, edgecolor="k", lw=1.0,
                            zorder=5)
        ax.add_patch(t.body)
        (t.point,) = ax.plot([], [], "o", ms=3.5, color="k", zorder=6)  # the tracking point, where it is not the centre
        t.counter = ax.text(0.0, 1.0, "", transform=ax.transAxes, ha="left", va="bottom", fontsize=9, zorder=7,
                            family="monospace")
        return t

    def update(self, s: float) -> list:
        k = int(np.searchsorted(self.arcs, min(s, self.arcs[-1]), side="right"))
        trail = self.poses[:max(k, 1)]
        fwd, rev = trail.copy(), trail.copy()
        # a piece belongs to the direction of its end pose; NaN breaks the line between pieces
        fwd[trail[:, 3] < 0, :2] = np.nan
        rev[trail[:, 3] > 0, :2] = np.nan
        self.fwd.set_data(fwd[:, 0], fwd[:, 1])
        self.rev.set_data(rev[:, 0], rev[:, 1])
        pose = trail[-1]
        self.body.set_xy(footprint_corners(self.scene.vehicle, pose[None, :3])[0])
        self.body.set_facecolor(self.color_fwd if pose[3] > 0 else self.color_rev)
        if not self.scene.vehicle.centred:
            self.point.set_data([pose[0]], [pose[1]])
        self.counter.set_text(f"s = {min(s, self.path.length):6.2f} m  {'forward' if pose[3] > 0 else 'reverse'}")
        return [self.fwd, self.rev, self.body, self.point, self.counter]


def _write(fig, tracks: Sequence[_Track], out, frames: int, fps: float) -> int:
    """Render the frames and write them. A GIF is blitted: the scene is drawn once and each frame redraws only
    the moving artists (tens of milliseconds a frame), then Pillow writes the GIF; an MP4 goes through
    matplotlib's FFMpegWriter."""
    writer = writer_for(out, fps)
    longest = max(t.path.length for t in tracks)
    arcs = _frame_arcs(longest, frames)
    hold = hold_frames(fps)  # the last pose held a second so that the end is seen
    seq = list(arcs) + [arcs[-1]] * hold
    # GIF delays per frame (ms), at most GIF_MAX_FPS; the hold's frames share one second (Pillow merges equal frames)
    durations = [1000.0 / min(fps, GIF_MAX_FPS)] * len(arcs) + [1000.0 / hold] * hold
    try:
        if FilePath(out).suffix.lower() == ".gif":
            from PIL import Image

            moving = [a for t in tracks for a in t.update(0.0)]
            for a in moving:
                a.set_animated(True)
            fig.canvas.draw()
            background = fig.canvas.copy_from_bbox(fig.bbox)
            images, palette = [], None
            for i, s in enumerate(seq):
                if i == 0 or s != seq[i - 1]:
                    fig.canvas.restore_region(background)
                    for t in tracks:
                        for a in t.update(s):
                            a.axes.draw_artist(a)
                    rgb = Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy())
                    if palette is None:  # one palette for all frames, from the last (fullest) one: fast, no flicker
                        for t in tracks:
                            for a in t.update(seq[-1]):
                                a.axes.draw_artist(a)
                        last = Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy())
                        palette = last.quantize(colors=96, method=Image.Quantize.MEDIANCUT)
                    img = rgb.quantize(palette=palette, dither=Image.Dither.NONE)
                images.append(img)
            images[0].save(out, save_all=True, append_images=images[1:], duration=[max(1, round(t)) for t in durations],
                           loop=0)
        else:
            with writer.saving(fig, str(out), dpi=fig.dpi):
                for s in seq:
                    for t in tracks:
                        t.update(s)
                    writer.grab_frame()
    finally:
        plt.close(fig)
    return len(seq)


def animate_path(scene: Scene, path: Path, out: str | FilePath, *, frames: int = 120, fps: float = 20.0,
                 title: str | None = None) -> int:
    """Write an animation of the vehicle driving `path` in `scene` to `out` (.gif or .mp4); return the frame
    count (at most MAX_FRAMES, plus at most MAX_HOLD holding the last pose). A zero-length path (or an empty one,
    standing at the start) is a still of the footprint at its pose."""
    if not path:
        from starplanner.path import line

        path = Path([line(scene.start, 0.0)])
    w = max(scene.bounds[2] - scene.bounds[0], 1e-9)
    h = scene.bounds[3] - scene.bounds[1]
    fig, ax = plt.subplots(figsize=(8, min(5.6 * h / w, 8) + 1.0), dpi=80)
    fig.subplots_adjust(left=0.09, right=0.76, bottom=0.1, top=0.88)  # the legend sits right of the axes
    draw_scene(ax, scene)
    track = _Track.build(ax, scene, path, FORWARD_COLOR, REVERSE_COLOR)
    ax.legend(handles=path_legend_handles(path, scene), loc="upper left", bbox_to_anchor=(1.02, 1.0),
              borderaxespad=0.0, fontsize=8, frameon=False)
    ax.set_title(title or scene.name, fontsize=10, pad=16)  # room for the arc-length counter above the axes
    return _write(fig, [track], out, frames, fps)


def animate_planners(scene: Scene, paths: dict[str, Path], out: str | FilePath, *, frames: int = 120,
                     fps: float = 20.0, title: str | None = None) -> int:
    """Several planners' paths on one scene side by side (one panel each, in the planner's colour, reverse
    dashed in vermillion), driven in step by arc length so that a longer path visibly takes longer."""
    paths = {k: p for k, p in paths.items() if p is not None and p.length > 0}
    if not paths:
        raise ValueError("no solved path to animate")
    n = len(paths)
    cols = 2 if n in (2, 4) else min(n, 3)
    rows = -(-n // cols)
    w = max(scene.bounds[2] - scene.bounds[0], 1e-9)
    h = scene.bounds[3] - scene.bounds[1]
    panel = 4.0
    fig, axes = plt.subplots(rows, cols, figsize=(panel * cols, (panel * min(h / w, 1.5) + 0.6) * rows),
                             squeeze=False, dpi=80)
    tracks = []
    for ax, (name, path) in zip(axes.ravel(), paths.items(), strict=False):
        draw_scene(ax, scene, label_obstacles=False)
        color = planner_color(name)
        tracks.append(_Track.build(ax, scene, path, color, REVERSE_COLOR if color != REVERSE_COLOR else "#000000"))
        ax.set_title(f"{name}\n{path.length:.2f} m, {path.cusps} cusps", fontsize=9, color="k", pad=14)
        ax.tick_params(labelsize=7)
        ax.xaxis.label.set_fontsize(8)
        ax.yaxis.label.set_fontsize(8)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _write(fig, tracks, out, frames, fps)
