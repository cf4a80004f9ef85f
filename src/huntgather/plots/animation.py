"""One run as an animation: the map of :mod:`huntgather.plots.trajectory`, frame by frame.

Each frame is the world as ``huntgather run`` draws it in ``episode.png`` (walls, obstacles,
targets, the start), with the path so far, the robot's body and sensor beams where it is at
that moment, and the gathers and collisions that have happened, under a title with the time.
Frames go to a :class:`huntgather.plots.video.VideoWriter` (GIF or MP4), the writer the live
window uses too.

The video plays the run at :data:`VIDEO_FPS` frames a second of simulated time, one frame every
1/15 s; a run too long for a file's frame budget (:data:`MAX_FRAMES`) plays faster, with its
frames spread evenly over the whole run, the last one at its end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.artist import Artist
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from huntgather.plots.trajectory import (
    MAX_PATH_POINTS,
    OBSTACLE_BEAM,
    PATH_CMAP,
    TARGET_BEAM,
    _draw_beams,
    _draw_body,
    _fit_limits,
    _gather_point,
    draw_world,
    legend_below,
)
from huntgather.plots.video import MAX_GIF_FRAMES, VideoWriter
from huntgather.sim.episode import Episode
from huntgather.sim.robot import DT, OBSTACLE, Robot

__all__ = ["MAX_FRAMES", "VIDEO_DPI", "VIDEO_FPS", "EpisodeVideo", "frame_times", "write_video"]

#: Frames per second of simulated time (and of the video).
VIDEO_FPS = 15.0
#: Most frames a video of one run takes, by file ending: a GIF keeps every frame in memory.
MAX_FRAMES = {".gif": MAX_GIF_FRAMES, ".mp4": 1800}
#: Resolution of the frames: 5.4 in x 6.0 in at 80 dpi, 432 x 480 pixels (even, as MP4 wants).
VIDEO_DPI = 80
FIGSIZE = (5.4, 6.0)


@dataclass(frozen=True)
class EpisodeVideo:
    """A written video: its path, its frames and how much faster than real time it plays."""

    path: Path
    frames: int
    speed: float


def frame_times(seconds: float, fps: float = VIDEO_FPS, most: int | None = None) -> np.ndarray:
    """The simulated times of a run's frames.

    Every 1/fps s from 0, and the run's end (so the last frame shows how it ended); past
    ``most`` frames, ``most`` times spread evenly over the run instead.
    """
    if not (math.isfinite(seconds) and seconds >= 0 and math.isfinite(fps) and fps > 0):
        raise ValueError(f"expected a duration >= 0 and fps > 0, got {seconds!r}, {fps!r}")
    times = np.arange(math.floor(seconds * fps + 1e-9) + 1) / fps
    if seconds - times[-1] > 1e-9:
        times = np.append(times, seconds)
    if most is not None and len(times) > most:
        times = np.linspace(0.0, seconds, max(1, most))
    return times


def _path_segments(poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The path as segments (thinned like the still figure's) and the step each one ends at."""
    step = max(1, math.ceil(len(poses) / MAX_PATH_POINTS))
    index = np.arange(0, len(poses), step)
    if index[-1] != len(poses) - 1:
        index = np.append(index, len(poses) - 1)
    points = poses[index, :2]
    return np.stack([points[:-1], points[1:]], axis=1), index[1:]


def _legend(ax, robot: Robot) -> None:
    handles: list = [Line2D([], [], color="#2166ac", lw=1.6, label="path (darker = later)")]
    if np.any(robot.kind == OBSTACLE):
        handles.append(Patch(fc=OBSTACLE_BEAM, alpha=0.3, label="obstacle sensors"))
    if np.any(robot.kind != OBSTACLE):
        handles.append(Patch(fill=False, ec=TARGET_BEAM, ls="--", label="target sensors"))
    handles += [
        Line2D([], [], color="#555555", ls="--", marker="o", mfc="none", lw=0, label="start"),
        Line2D([], [], color="#1a9641", marker="*", ms=10, lw=0, label="gathered"),
        Line2D([], [], color="#d7191c", marker="x", mew=2, lw=0, label="collision"),
    ]
    legend_below(ax, handles)


def write_video(
    episode: Episode, robot: Robot, writer: VideoWriter, title: str | None = None
) -> EpisodeVideo:
    """Draw a recorded run frame by frame into writer and close it (discarded on an error).

    Args:
        episode: a run with its poses recorded (``record=True``, the default).
        robot: the robot that drove it (its body and beams are drawn).
        writer: an open writer; its ending chooses the frame budget (MAX_FRAMES).
        title: the first line of every frame's title; default: the controller's name.

    Raises:
        ValueError: the episode has no poses.
    """
    poses = np.asarray(episode.poses)
    if poses.ndim != 2 or len(poses) == 0:
        writer.discard()
        raise ValueError("the episode has no recorded poses to animate")
    duration = (len(poses) - 1) * DT
    times = frame_times(duration, writer.fps, MAX_FRAMES.get(writer.kind))
    heading = title or episode.controller or "run"
    gathers = [
        (e.time, _gather_point(episode, robot, e.index, e.time))
        for e in episode.events_of("gather")
    ]
    hits = [
        (e.time, robot.body_centre(poses[min(len(poses) - 1, round(e.time / DT))]))
        for e in episode.events_of("collision")
    ]
    segments, ends = _path_segments(poses)

    fig = Figure(figsize=FIGSIZE, dpi=VIDEO_DPI, layout="constrained")
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    draw_world(ax, episode.world)
    if not episode.world.config.walls:
        _fit_limits(ax, episode, robot)
    _draw_body(ax, robot, poses[0], "start")
    path = LineCollection([], cmap=PATH_CMAP, lw=1.6, zorder=5)
    path.set_clim(0.0, 1.0)
    ax.add_collection(path)
    shade = np.linspace(0.35, 1.0, max(1, len(segments)))
    (stars,) = ax.plot([], [], ls="", marker="*", ms=12, mfc="#1a9641", mec="black", zorder=8)
    (crosses,) = ax.plot([], [], ls="", marker="x", ms=8, mew=2, color="#d7191c", zorder=8)
    _legend(ax, robot)
    caption = ax.set_title(f"{heading}\nt = {0.0:5.1f} s, gathered 0, collisions 0", fontsize=9)
    canvas.draw()
    fig.set_layout_engine("none")  # the layout of the first frame holds for every frame
    # What changes from frame to frame is drawn over a copy of what does not (blitting).
    moving: list[Artist] = [path, stars, crosses, caption]
    for still in moving:
        still.set_animated(True)
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)

    try:
        for t in times:
            i = min(len(poses) - 1, round(t / DT))
            shown = int(np.searchsorted(ends, i, side="right"))
            path.set_segments(list(segments[:shown]))
            path.set_array(shade[:shown])
            got = [p for when, p in gathers if when <= t + 1e-9]
            stars.set_data([float(x) for x, _ in got], [float(y) for _, y in got])
            hit = [c for when, c in hits if when <= t + 1e-9]
            crosses.set_data([float(x) for x, _ in hit], [float(y) for _, y in hit])
            caption.set_text(
                f"{heading}\nt = {t:5.1f} s, gathered {len(got)}, collisions {len(hit)}"
            )
            patches, lines = len(ax.patches), len(ax.lines)
            _draw_beams(ax, robot, poses[i])
            _draw_body(ax, robot, poses[i], "end")
            added: list[Artist] = [*ax.patches[patches:], *ax.lines[lines:]]
            canvas.restore_region(background)
            for artist in sorted([*added, *moving], key=lambda a: a.get_zorder()):
                fig.draw_artist(artist)
            writer.append(np.asarray(canvas.buffer_rgba())[:, :, :3])
            for gone in added:
                gone.remove()
    except BaseException:
        writer.discard()
        raise
    path_out = writer.close()
    assert path_out is not None
    gaps = len(times) - 1
    return EpisodeVideo(path_out, writer.frames, duration * writer.fps / gaps if gaps else 1.0)
