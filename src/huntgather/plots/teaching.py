"""Figures of teaching sessions (paper Figs 5 and 6): what was shown and what was learned.

The demonstration is drawn like a screen dump, with every learning sample's pose coloured by
how wrong the network still was there (|zeta - V| summed over the units) or by the teacher's
command; the error trace and the weight history show the learning over the sample index.
Everything draws on given axes or on a fresh `matplotlib.figure.Figure`, never through pyplot.
Lines carry a gid ("error:<i>", "error:mean", "weight:<i>:<j>", "bias:<i>", "mark:<name>") so
that tests can find them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.cm import ScalarMappable
from matplotlib.colors import ListedColormap, Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from numpy.typing import ArrayLike, NDArray

from huntgather.episode import Episode
from huntgather.robot import Robot
from huntgather.teaching import TeachingSession, input_names

#: magma, reversed (dark = large error) and cut short of white so small errors stay visible.
ERROR_CMAP = ListedColormap(colormaps["magma_r"](np.linspace(0.22, 1.0, 256)), name="error")
PATH_COLOUR = "#9a9a9a"
MEAN_COLOUR = "black"
MARK_COLOUR = "#555555"
UNIT_COLOURS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02")
INPUT_COLOURS = ("#3b7dd8", "#7fb2f0", "#e08a00", "#f5c26b", "#6a3d9a", "#cab2d6")
COMMAND_COLOURS = {
    "forward": "#2166ac",
    "left": "#1a9641",
    "right": "#d7191c",
    "stop": "#111111",
    "reverse": "#984ea3",
}
UNIT_STYLES = ("-", "--", ":", "-.")
#: Most sample markers drawn on a demonstration; longer sessions are thinned evenly.
MAX_SAMPLE_POINTS = 4000


def unit_names(motors: ArrayLike | None, n_units: int) -> list[str]:
    """A label per unit naming what it drives: "unit 0 (left motor)", "unit 1 (right motor)".

    With two motors, a unit feeding one motor positively (negatively) is its forward (reverse)
    unit when that motor has more than one unit, as on the paper's real robot (Fig 7).
    """
    if motors is None:
        return [
            f"unit {i}" + (f" ({('left', 'right')[i]} motor)" if n_units == 2 else "")
            for i in range(n_units)
        ]
    m = np.asarray(motors, dtype=float)
    names = []
    for i in range(n_units):
        col = m[:, i] if i < m.shape[1] else np.zeros(m.shape[0])
        driven = np.flatnonzero(col)
        if len(driven) != 1:
            names.append(f"unit {i}")
            continue
        k = int(driven[0])
        motor = ("left motor", "right motor")[k] if m.shape[0] == 2 else f"motor {k}"
        if np.count_nonzero(m[k]) > 1:
            motor += " forward" if col[k] > 0 else " reverse"
        names.append(f"unit {i} ({motor})")
    return names


def _marks(ax: Axes, marks: Mapping[str, int] | None) -> None:
    """Vertical lines at sample counts, labelled at the top of the axes."""
    for name, n in (marks or {}).items():
        ax.axvline(n, color=MARK_COLOUR, ls="--", lw=1.0, zorder=1, gid=f"mark:{name}")
        ax.annotate(
            name,
            (n, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(3, -3),
            textcoords="offset points",
            ha="left",
            va="top",
            fontsize=7,
            color=MARK_COLOUR,
        )


def _new_axes(ax: Axes | None, figsize: tuple[float, float]) -> tuple[Figure, Axes]:
    if ax is not None:
        return ax.get_figure(), ax  # type: ignore[return-value]
    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.add_subplot()


def running_mean(values: ArrayLike, window: int) -> NDArray[np.float64]:
    """Mean of the last `window` values at every index (fewer at the start)."""
    v = np.asarray(values, dtype=float)
    if len(v) == 0:
        return v
    c = np.concatenate([[0.0], np.cumsum(v)])
    idx = np.arange(1, len(v) + 1)
    lo = np.maximum(0, idx - window)
    return (c[idx] - c[lo]) / (idx - lo)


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


def plot_error_trace(
    session_or_errors: TeachingSession | ArrayLike,
    ax: Axes | None = None,
    marks: Mapping[str, int] | None = None,
    motors: ArrayLike | None = None,
    window: int | None = None,
) -> Figure:
    """The error zeta - V of every unit over the sample index, and a running mean of |error|.

    Args:
        session_or_errors: a TeachingSession or an (n, units) array of errors.
        ax: axes to draw on (default: a new figure).
        marks: vertical lines at sample counts, e.g. {"stop A": 800, "stop B": 2000}.
        motors: the motor matrix, to name what each unit drives (taken from a session).
        window: samples in the running mean (default: 1/25 of the session, at least 5).
    """
    if isinstance(session_or_errors, TeachingSession):
        errors = session_or_errors.errors
        motors = session_or_errors.network.motors if motors is None else motors
    else:
        errors = np.asarray(session_or_errors, dtype=float)
        if errors.ndim == 1:
            errors = errors[:, None]
    if errors.ndim != 2:
        raise ValueError(f"errors must be (samples, units), got shape {errors.shape}")
    fig, ax = _new_axes(ax, (6.4, 3.4))
    n, units = errors.shape
    index = np.arange(n)
    for i, name in enumerate(unit_names(motors, units)):
        ax.plot(
            index,
            errors[:, i],
            lw=0.6,
            alpha=0.75,
            color=UNIT_COLOURS[i % len(UNIT_COLOURS)],
            label=f"ζ − V, {name}",
            gid=f"error:{i}",
        )
    window = window or max(5, n // 25)
    ax.plot(
        index,
        running_mean(np.abs(errors).mean(axis=1), window),
        lw=2.2,
        color=MEAN_COLOUR,
        label=f"mean |ζ − V| over units, running mean of {window}",
        gid="error:mean",
    )
    ax.axhline(0.0, color="#bbbbbb", lw=0.6, zorder=0)
    _marks(ax, marks)
    ax.set_xlim(0, max(n - 1, 1))
    ax.set_xlabel("sample", fontsize=8)
    ax.set_ylabel("error ζ − V", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=6.5, loc="upper right", framealpha=0.85)
    return fig


def plot_weight_history(
    weights: ArrayLike,
    bias: ArrayLike,
    names: Sequence[str],
    ax: Axes | None = None,
    marks: Mapping[str, int] | None = None,
) -> Figure:
    """Every weight w_ij and bias theta_i over the sample index (0: before any update).

    Args:
        weights: (n + 1, units, columns), after 0, 1, ..., n updates.
        bias: (n + 1, units).
        names: a name per column ("obstacle_left", ...), for labels "V0 ← obstacle_left".
        ax: axes to draw on (default: a new figure).
        marks: vertical lines at sample counts.
    """
    w = np.asarray(weights, dtype=float)
    b = np.asarray(bias, dtype=float)
    if w.ndim != 3 or b.shape != w.shape[:2]:
        raise ValueError(
            f"weights must be (n + 1, units, columns) and bias (n + 1, units), "
            f"got {w.shape} and {b.shape}"
        )
    if len(names) != w.shape[2]:
        raise ValueError(f"{len(names)} names for {w.shape[2]} weight columns")
    fig, ax = _new_axes(ax, (6.4, 3.6))
    index = np.arange(len(w))
    for i in range(w.shape[1]):
        style = UNIT_STYLES[i % len(UNIT_STYLES)]
        for j, name in enumerate(names):
            ax.plot(
                index,
                w[:, i, j],
                ls=style,
                lw=1.3,
                color=INPUT_COLOURS[j % len(INPUT_COLOURS)],
                label=f"V{i} ← {name}",
                gid=f"weight:{i}:{j}",
            )
        ax.plot(
            index, b[:, i], ls=style, lw=1.3, color="#777777", label=f"θ{i} (bias)", gid=f"bias:{i}"
        )
    ax.axhline(0.0, color="#bbbbbb", lw=0.6, zorder=0)
    _marks(ax, marks)
    ax.set_xlim(0, max(len(w) - 1, 1))
    ax.set_xlabel("sample", fontsize=8)
    ax.set_ylabel("weight", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(
        fontsize=6,
        loc="center left",
        bbox_to_anchor=(1.01, 0.5),
        frameon=False,
        ncol=1 + (w.shape[1] * (w.shape[2] + 1) > 12),
    )
    return fig


def plot_learning(
    errors: ArrayLike,
    weights: ArrayLike,
    bias: ArrayLike,
    names: Sequence[str],
    title: str | None = None,
    marks: Mapping[str, int] | None = None,
    motors: ArrayLike | None = None,
) -> Figure:
    """The error trace above the weight history, e.g. for a session replayed from a recording."""
    fig = Figure(figsize=(8.0, 6.6), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    plot_error_trace(errors, ax=top, marks=marks, motors=motors)
    plot_weight_history(weights, bias, names, ax=bottom, marks=marks)
    top.set_xlabel("")
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


def _demonstration_caption(session: TeachingSession) -> str:
    from huntgather.teaching import session_seconds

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
