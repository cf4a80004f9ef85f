"""Screen dumps of runs, like the paper's figures: the world, the robot's path and its events.

Everything draws onto axes it is given or onto a fresh `matplotlib.figure.Figure`, never through
pyplot, so plotting leaves no global state behind and works with any backend (Agg included).
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon, Rectangle, Wedge

from huntgather.config import DiscObstacle, PolygonObstacle, SegmentObstacle
from huntgather.sim.episode import Episode
from huntgather.sim.robot import DT, OBSTACLE, Robot
from huntgather.sim.world import World

OBSTACLE_COLOUR = "#4a4a4a"
TARGET_COLOUR = "#f28e1c"
WALL_COLOUR = "#222222"
OBSTACLE_BEAM = "#3b7dd8"
TARGET_BEAM = "#e08a00"
PATH_CMAP = "Blues"
#: Most points drawn for one path; longer paths are thinned evenly (the shape does not change).
MAX_PATH_POINTS = 3000
DPI = 110


def draw_world(ax: Axes, world: World) -> None:
    """Draw the arena (walls), obstacles and targets of a world at time 0, in metres."""
    cfg = world.config
    w, h = cfg.arena.width, cfg.arena.height
    if cfg.walls:
        ax.add_patch(Rectangle((0, 0), w, h, fill=False, lw=2.5, ec=WALL_COLOUR, zorder=3))
    else:
        ax.add_patch(Rectangle((0, 0), w, h, fill=False, lw=0.8, ec="#bbbbbb", ls="--"))
    for ob in cfg.obstacles:
        if isinstance(ob, DiscObstacle):
            ax.add_patch(Circle((ob.x, ob.y), ob.radius, fc=OBSTACLE_COLOUR, ec="none", zorder=2))
            if ob.velocity is not None:
                vx, vy = ob.velocity
                ax.annotate(
                    "",
                    (ob.x + 5 * vx, ob.y + 5 * vy),
                    (ob.x, ob.y),
                    arrowprops={"arrowstyle": "->", "color": OBSTACLE_COLOUR},
                    zorder=2,
                )
        elif isinstance(ob, SegmentObstacle):
            (x0, y0), (x1, y1) = ob.start, ob.end
            ax.plot(
                [x0, x1], [y0, y1], color=OBSTACLE_COLOUR, lw=3, solid_capstyle="butt", zorder=2
            )
        elif isinstance(ob, PolygonObstacle):
            ax.add_patch(Polygon(ob.points, closed=True, fc=OBSTACLE_COLOUR, ec="none", zorder=2))
    for t in cfg.targets:
        ax.add_patch(Circle((t.x, t.y), t.radius, fc=TARGET_COLOUR, ec="#a35a00", lw=0.6, zorder=4))
    ax.set_aspect("equal")
    ax.set_xlim(0, w)
    ax.set_ylim(0, h)
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    ax.tick_params(labelsize=7)


def _draw_beams(ax: Axes, robot: Robot, pose: np.ndarray) -> None:
    """Translucent sensor sectors at a pose: obstacle sensors blue, target sensors yellow."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    for k in range(robot.n_sensors):
        mx, my = robot.mount[k]
        px, py = x + c * mx - s * my, y + s * mx + c * my
        axis = th + robot.direction[k]
        lo, hi = axis - robot.half_beam[k], axis + robot.half_beam[k]
        sector = Wedge((px, py), robot.range[k], math.degrees(lo), math.degrees(hi), zorder=1)
        if robot.kind[k] == OBSTACLE:
            sector.set(fc=OBSTACLE_BEAM, ec="none", alpha=0.12)
        else:
            sector.set(fill=False, ec=TARGET_BEAM, ls="--", lw=1.0, alpha=0.9)
        ax.add_patch(sector)


def _draw_body(ax: Axes, robot: Robot, pose: np.ndarray, style: str) -> None:
    """The body outline with a heading tick from its centre to its front."""
    cx, cy = robot.body_centre(pose)
    fx, fy = robot.front(pose)
    ls, colour = ("--", "#555555") if style == "start" else ("-", "black")
    ax.add_patch(
        Circle(
            (float(cx), float(cy)),
            robot.config.body_radius,
            fill=False,
            ls=ls,
            ec=colour,
            lw=1.3,
            zorder=6,
        )
    )
    ax.plot([cx, fx], [cy, fy], color=colour, lw=1.6, zorder=6)


def _draw_path(ax: Axes, poses: np.ndarray) -> None:
    """The axle's path as a line that darkens with time."""
    if len(poses) < 2:
        return
    step = max(1, math.ceil(len(poses) / MAX_PATH_POINTS))
    pts = poses[::step, :2]
    if not np.array_equal(pts[-1], poses[-1, :2]):
        pts = np.vstack([pts, poses[-1:, :2]])
    segs = np.stack([pts[:-1], pts[1:]], axis=1)
    # An (N, 2, 2) array of segments, which matplotlib takes; its stubs ask for a sequence.
    lc = LineCollection(segs, cmap=PATH_CMAP, lw=1.6, zorder=5)  # type: ignore[arg-type]
    lc.set_array(np.linspace(0.35, 1.0, len(segs)))
    lc.set_clim(0.0, 1.0)
    ax.add_collection(lc)


def _pose_at(episode: Episode, time: float) -> np.ndarray:
    """The recorded pose nearest to a time."""
    i = min(len(episode.poses) - 1, max(0, round(time / DT)))
    return episode.poses[i]


def _gather_point(episode: Episode, robot: Robot, index: int, time: float) -> tuple[float, float]:
    """Where a gathered target lay: its place in the world, or the robot's front if it moved."""
    cfg = episode.world.config
    if 0 <= index < len(cfg.targets) and cfg.on_gather == "remove":
        t = cfg.targets[index]
        if t.velocity is None and t.waypoints is None:
            return t.x, t.y
    fx, fy = robot.front(_pose_at(episode, time))
    return float(fx), float(fy)


def draw_episode(
    ax: Axes, episode: Episode, robot: Robot, show_beams: bool = True, label: str | None = None
) -> None:
    """Draw a run: world, start beams, path, body at start and end, gathers and collisions."""
    draw_world(ax, episode.world)
    poses = episode.poses
    handles: list = [Line2D([], [], color="#2166ac", lw=1.6, label="path (darker = later)")]
    if show_beams and len(poses):
        _draw_beams(ax, robot, poses[0])
        if np.any(robot.kind == OBSTACLE):
            handles.append(Patch(fc=OBSTACLE_BEAM, alpha=0.3, label="obstacle sensors"))
        if np.any(robot.kind != OBSTACLE):
            handles.append(Patch(fill=False, ec=TARGET_BEAM, ls="--", label="target sensors"))
    _draw_path(ax, poses)
    if len(poses):
        _draw_body(ax, robot, poses[0], "start")
        _draw_body(ax, robot, poses[-1], "end")
        handles += [
            Line2D([], [], color="#555555", ls="--", marker="o", mfc="none", lw=0, label="start"),
            Line2D([], [], color="black", marker="o", mfc="none", lw=0, label="end"),
        ]
    gathers = episode.events_of("gather")
    if gathers:
        pts = np.array([_gather_point(episode, robot, e.index, e.time) for e in gathers])
        ax.scatter(
            pts[:, 0], pts[:, 1], marker="*", s=160, c="#1a9641", ec="black", lw=0.5, zorder=8
        )
        handles.append(
            Line2D(
                [], [], color="#1a9641", marker="*", ms=10, lw=0, label=f"gathered ({len(gathers)})"
            )
        )
    hits = episode.events_of("collision")
    if hits:
        centres = [robot.body_centre(_pose_at(episode, e.time)) for e in hits]
        pts = np.array([(float(x), float(y)) for x, y in centres])
        ax.scatter(pts[:, 0], pts[:, 1], marker="x", s=60, c="#d7191c", lw=2, zorder=8)
        handles.append(
            Line2D(
                [], [], color="#d7191c", marker="x", mew=2, lw=0, label=f"collision ({len(hits)})"
            )
        )
    if not episode.world.config.walls and len(poses):
        _fit_limits(ax, episode, robot)
    if label:
        ax.set_title(label, fontsize=9)
    legend_below(ax, handles)


def legend_below(ax: Axes, handles: list) -> None:
    """A compact legend under the axes, the same on every trajectory panel."""
    ax.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.11),
        ncol=3,
        fontsize=6.5,
        frameon=False,
        handlelength=1.6,
        columnspacing=1.0,
    )


def _fit_limits(ax: Axes, episode: Episode, robot: Robot) -> None:
    """Without walls the robot may leave the arena: show the arena and the whole path."""
    cfg = episode.world.config
    pad = robot.config.body_offset + robot.config.body_radius + 0.1
    xs = np.concatenate([episode.poses[:, 0], [0.0, cfg.arena.width]])
    ys = np.concatenate([episode.poses[:, 1], [0.0, cfg.arena.height]])
    ax.set_xlim(xs.min() - pad, xs.max() + pad)
    ax.set_ylim(ys.min() - pad, ys.max() + pad)


def _caption(episode: Episode) -> str:
    """A one-line summary of a run's metrics."""
    m = episode.metrics
    return (
        f"{m['seconds']:.0f} s, gathered {m['gathered']}/{m['targets']}, "
        f"collisions {m['collisions']}, distance {m['distance']:.1f} m, "
        f"coverage {100 * m['coverage']:.0f}%"
    )


def plot_episode(episode: Episode, robot: Robot, title: str | None = None) -> Figure:
    """One run as a figure, with a caption of its main metrics."""
    fig = Figure(figsize=(5.4, 6.0), layout="constrained")
    ax = fig.add_subplot()
    heading = title or episode.controller or "run"
    draw_episode(ax, episode, robot, label=f"{heading}\n{_caption(episode)}")
    return fig


def plot_episodes(panels: Sequence[tuple[Episode, str]], robot: Robot, ncols: int = 2) -> Figure:
    """Several runs side by side, each panel titled, like the paper's (a), (b), (c) dumps."""
    if not panels:
        raise ValueError("plot_episodes needs at least one (episode, label) panel")
    ncols = max(1, min(ncols, len(panels)))
    nrows = math.ceil(len(panels) / ncols)
    aspect = max(e.world.height / e.world.width for e, _ in panels)
    fig = Figure(figsize=(4.3 * ncols, (3.7 * aspect + 1.2) * nrows), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False)
    for ax, (episode, label) in zip(axes.flat, panels, strict=False):
        draw_episode(ax, episode, robot, label=label)
    for ax in axes.flat[len(panels) :]:
        ax.set_visible(False)
    return fig


def save(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Write a figure as PNG at ~110 dpi, atomically (temporary name, then rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        fig.savefig(tmp, dpi=DPI, format="png")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path
