"""Wiring diagrams of single-layer networks, like the paper's Figs 1, 2a and 7.

Sensors (and, for a recurrent network, the units' previous outputs) sit in the left column,
units in the middle, motors on the right. Every non-zero weight is one line whose width is
proportional to |w| and whose colour gives its sign; the fixed motor matrix is drawn the same
way, dashed. Lines carry a gid ("weight:i:j", "motor:m:i") so that tests can find them.
"""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from huntgather.sim.network import Network

EXCITATORY = "#2166ac"
INHIBITORY = "#d6604d"
NODE_FACE = "#f4f4f4"
#: Line width of the strongest connection; the others scale linearly with |w| down to MIN_WIDTH.
MAX_WIDTH = 5.0
MIN_WIDTH = 0.4
#: Line width of the largest motor-matrix entry (motor lines are not weights: kept thin).
MOTOR_WIDTH = 1.8
X_INPUT, X_UNIT, X_MOTOR = 0.0, 1.0, 2.0


def _column(n: int, spacing: float = 1.0) -> np.ndarray:
    """Evenly spaced heights for n nodes, centred on 0, top first."""
    return (np.arange(n)[::-1] - (n - 1) / 2.0) * spacing


def _motor_name(m: int, n: int) -> str:
    return {0: "left motor", 1: "right motor"}.get(m, f"motor {m}") if n == 2 else f"motor {m}"


def _node(ax: Axes, x: float, y: float, text: str, square: bool = False) -> None:
    ax.plot(
        [x],
        [y],
        marker="s" if square else "o",
        ms=15,
        mfc=NODE_FACE,
        mec="black",
        mew=1.0,
        zorder=5,
        ls="none",
        gid="node",
    )
    ax.text(x, y, text, ha="center", va="center", fontsize=6.5, zorder=6)


def _width(w: float, scale: float, widest: float = MAX_WIDTH) -> float:
    return max(MIN_WIDTH, widest * abs(w) / scale)


def _edge(
    ax: Axes,
    a: tuple[float, float],
    b: tuple[float, float],
    w: float,
    scale: float,
    gid: str,
    frac: float,
    dashed: bool = False,
) -> None:
    """One connection from a to b, labelled with its value at fraction frac along it."""
    colour = EXCITATORY if w > 0 else INHIBITORY
    lw = _width(w, scale, MOTOR_WIDTH if dashed else MAX_WIDTH)
    ax.add_line(
        Line2D(
            [a[0], b[0]],
            [a[1], b[1]],
            color=colour,
            lw=lw,
            ls="--" if dashed else "-",
            alpha=0.85,
            zorder=2,
            gid=gid,
            solid_capstyle="round",
        )
    )
    tx, ty = a[0] + frac * (b[0] - a[0]), a[1] + frac * (b[1] - a[1])
    ax.text(
        tx,
        ty,
        f"{w:+.3g}",
        fontsize=6.5,
        ha="center",
        va="center",
        color=colour,
        zorder=4,
        bbox={"boxstyle": "round,pad=0.12", "fc": "white", "ec": "none"},
    )


def plot_network(network: Network, ax: Axes | None = None) -> Figure:
    """Draw a network's wiring: inputs → units (weights, biases) → motors (fixed matrix)."""
    if ax is None:
        rows = len(network.inputs) + (network.n_units if network.recurrent else 0)
        fig = Figure(figsize=(5.2, 1.5 + 0.55 * rows), layout="constrained")
        ax = fig.add_subplot()
    n_units = network.n_units
    names = list(network.inputs)
    if network.recurrent:
        names += [f"previous V{i}" for i in range(n_units)]
    spacing = max(1.0, (len(names) - 1) / max(1, n_units))
    y_in, y_unit = _column(len(names)), _column(n_units, spacing)
    y_motor = _column(network.motors.shape[0], spacing)
    weights, motors = network.weights, network.motors
    nonzero = np.abs(weights[weights != 0])
    scale = float(nonzero.max()) if nonzero.size else 1.0
    m_nonzero = np.abs(motors[motors != 0])
    m_scale = float(m_nonzero.max()) if m_nonzero.size else 1.0

    for i in range(n_units):
        for j in range(len(names)):
            w = float(weights[i, j])
            if w != 0.0:
                frac = 0.36 + 0.3 * (i / max(1, n_units - 1))
                _edge(
                    ax, (X_INPUT, y_in[j]), (X_UNIT, y_unit[i]), w, scale, f"weight:{i}:{j}", frac
                )
    for m in range(motors.shape[0]):
        for i in range(n_units):
            v = float(motors[m, i])
            if v != 0.0:
                frac = 0.3 + 0.4 * (m / max(1, motors.shape[0] - 1))
                _edge(
                    ax,
                    (X_UNIT, y_unit[i]),
                    (X_MOTOR, y_motor[m]),
                    v,
                    m_scale,
                    f"motor:{m}:{i}",
                    frac,
                    dashed=True,
                )

    for j, name in enumerate(names):
        recurrent_input = j >= len(network.inputs)
        _node(ax, X_INPUT, y_in[j], "", square=recurrent_input)
        ax.text(
            X_INPUT - 0.1,
            y_in[j],
            name.replace("_", " "),
            ha="right",
            va="center",
            fontsize=7.5,
            style="italic" if recurrent_input else "normal",
        )
    for i in range(n_units):
        _node(ax, X_UNIT, y_unit[i], f"V{i}")
        ax.text(
            X_UNIT + 0.06,
            y_unit[i] + 0.16,
            f"{network.units}, θ = {network.bias[i]:+.3g}",
            ha="left",
            va="bottom",
            fontsize=6.5,
        )
    for m in range(motors.shape[0]):
        _node(ax, X_MOTOR, y_motor[m], "M", square=True)
        ax.text(
            X_MOTOR + 0.1,
            y_motor[m],
            _motor_name(m, motors.shape[0]),
            ha="left",
            va="center",
            fontsize=7.5,
        )

    top = max(y_in.max(), y_unit.max() + 0.5, y_motor.max())
    bottom = min(y_in.min(), y_unit.min(), y_motor.min())
    ax.set_xlim(-1.25, 2.85)
    ax.set_ylim(bottom - 0.9, top + 0.5)
    ax.axis("off")
    title = network.name or "network"
    ax.set_title(
        f"{title} ({network.units} units{', recurrent' if network.recurrent else ''})", fontsize=9
    )
    ax.legend(
        handles=[
            Line2D([], [], color=EXCITATORY, lw=2.5, label="excitatory (w > 0)"),
            Line2D([], [], color=INHIBITORY, lw=2.5, label="inhibitory (w < 0)"),
            Line2D([], [], color="grey", lw=MOTOR_WIDTH, ls="--", label="fixed motor matrix"),
        ],
        loc="lower center",
        ncol=3,
        fontsize=6.5,
        frameon=False,
        bbox_to_anchor=(0.5, -0.02),
    )
    figure = ax.figure
    return figure if isinstance(figure, Figure) else figure.figure  # a subfigure's own figure
