"""The figure of a teaching session: the demonstration, the trained run, error and weights.

The demonstration is drawn like a screen dump (paper Figs 5a and 6a), every learning sample's
pose coloured by how wrong the network still was there or by the teacher's command; where the
robot was lifted and put down elsewhere (teaching in rounds) the path has a gap.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from matplotlib.axes import Axes
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from huntgather.plots.teaching import (
    COMMAND_COLOURS,
    ERROR_CMAP,
    MAX_SAMPLE_POINTS,
    PATH_COLOUR,
    plot_error_trace,
    plot_weight_history,
)
from huntgather.sim.episode import Episode
from huntgather.sim.robot import Robot
from huntgather.teach.lesson import TeachingSession
from huntgather.teach.online import input_names


def draw_demonstration(
    ax: Axes, session: TeachingSession, robot: Robot, colour_by: str | None = "error"
) -> ScalarMappable | None:
    """Draw the world, the demonstrated path, the learning samples, events and the start pose.

    Args:
        ax: where to draw.
        session: the teaching session.
        robot: the robot that was driven (for its body at the start).
        colour_by: "error" (|zeta - V| summed over units, a magma map; the returned mappable
            can be given to a colourbar), "command" (the teacher's key) or None (path only).

    Returns:
        The mappable of the error colours, or None.
    """
    from huntgather.plots.trajectory import _draw_body, draw_world, legend_below

    if colour_by not in ("error", "command", None):
        raise ValueError(f"colour_by must be 'error', 'command' or None, got {colour_by!r}")
    draw_world(ax, session.world)
    handles: list = []
    path = _broken_at_jumps(session.path)
    if len(path) > 1:
        ax.plot(path[:, 0], path[:, 1], color=PATH_COLOUR, lw=0.9, zorder=5, gid="path")
        handles.append(Line2D([], [], color=PATH_COLOUR, lw=1.2, label="demonstrated path"))
    mappable = None
    n = len(session)
    if n and colour_by is not None:
        step = max(1, math.ceil(n / MAX_SAMPLE_POINTS))
        pts = session.pose[::step]
        if colour_by == "error":
            err = np.abs(session.errors).sum(axis=1)
            norm = Normalize(0.0, max(float(err.max()), 1e-12))
            mappable = ax.scatter(
                pts[:, 0],
                pts[:, 1],
                c=err[::step],
                cmap=ERROR_CMAP,
                norm=norm,
                s=7,
                lw=0,
                zorder=6,
                gid="samples",
            )
        else:
            cmds = np.array(session.commands)[::step]
            for cmd in dict.fromkeys(session.commands):
                sel = cmds == cmd
                if not np.any(sel):
                    continue
                colour = COMMAND_COLOURS.get(cmd, "#777777")
                ax.scatter(pts[sel, 0], pts[sel, 1], c=colour, s=7, lw=0, zorder=6, gid="samples")
                handles.append(Line2D([], [], color=colour, marker="o", ms=4, lw=0, label=cmd))
    if len(path):
        _draw_body(ax, robot, path[0], "start")
        handles.append(
            Line2D([], [], color="#555555", ls="--", marker="o", mfc="none", lw=0, label="start")
        )
    for kind, marker, colour, size in (
        ("gather", "*", "#1a9641", 150),
        ("collision", "x", "#d7191c", 50),
    ):
        events = [e for e in session.events if e.kind == kind]
        if not events:
            continue
        xy = np.array([(e.x, e.y) for e in events])
        style = {"ec": "black", "lw": 0.5} if marker == "*" else {"lw": 2}
        ax.scatter(xy[:, 0], xy[:, 1], marker=marker, s=size, c=colour, zorder=8, **style)
        label = "gathered" if kind == "gather" else "collision"
        handles.append(
            Line2D(
                [], [], color=colour, marker=marker, ms=8, lw=0, label=f"{label} ({len(events)})"
            )
        )
    legend_below(ax, handles)
    return mappable


def _demonstration_caption(session: TeachingSession) -> str:
    from huntgather.teach.lesson import session_seconds

    gathers = sum(e.kind == "gather" for e in session.events)
    hits = sum(e.kind == "collision" for e in session.events)
    return (
        f"{len(session)} samples in {session_seconds(session):.0f} s, "
        f"gathered {gathers}, collisions {hits}"
    )


def plot_teaching(
    session: TeachingSession,
    robot: Robot,
    trained_episode: Episode | None = None,
    title: str | None = None,
    marks: Mapping[str, int] | None = None,
) -> Figure:
    """A 2 x 2 summary of a session.

    (a) the demonstration coloured by error, (b) the trained network driving itself (if
    `trained_episode` is given), (c) the error trace, (d) the weight history.
    """
    from huntgather.plots.trajectory import _caption, draw_episode

    aspect = session.world.height / session.world.width
    fig = Figure(figsize=(11.5, 5.2 * aspect + 5.4), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=[5.2 * aspect + 1.0, 4.0])
    ax_a, ax_b = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    ax_c, ax_d = fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])

    mappable = draw_demonstration(ax_a, session, robot, colour_by="error")
    if mappable is not None:
        bar = fig.colorbar(mappable, ax=ax_a, shrink=0.8, pad=0.01)
        bar.set_label("Σ |ζ − V| at the sample", fontsize=7)
        bar.ax.tick_params(labelsize=6)
    ax_a.set_title(
        f"(a) demonstration: {session.rule}, η = {session.eta:g}\n"
        f"{_demonstration_caption(session)}",
        fontsize=9,
    )
    if trained_episode is not None:
        draw_episode(
            ax_b,
            trained_episode,
            robot,
            label=f"(b) the trained network on its own\n{_caption(trained_episode)}",
        )
    else:
        ax_b.set_axis_off()
        ax_b.text(0.5, 0.5, "(b) no autonomous run", ha="center", va="center", fontsize=9)
    plot_error_trace(session, ax=ax_c, marks=marks)
    ax_c.set_title("(c) error while taught", fontsize=9)
    plot_weight_history(session.weights, session.bias, input_names(session.network), ax_d, marks)
    ax_d.set_title("(d) weights and biases", fontsize=9)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def _broken_at_jumps(path: np.ndarray, jump: float = 0.05) -> np.ndarray:
    """The path with a gap (NaN row) wherever the robot was lifted and put down elsewhere."""
    if len(path) < 2:
        return path
    at = np.flatnonzero(np.hypot(*np.diff(path[:, :2], axis=0).T) > jump) + 1
    return np.insert(path, at, np.nan, axis=0)
