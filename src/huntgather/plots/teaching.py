"""Figures of learning over the samples (paper Figs 5 and 6): the error and the weights.

The error trace and the weight history show a session's learning against the sample index;
their colours, and the demonstration's (plots.demonstration), are kept here. Everything draws
on given axes or on a fresh `matplotlib.figure.Figure`, never through pyplot. Lines carry a gid
("error:<i>", "error:mean", "weight:<i>:<j>", "bias:<i>", "mark:<name>") so that tests can
find them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from numpy.typing import ArrayLike, NDArray

from huntgather.teach.lesson import TeachingSession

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
