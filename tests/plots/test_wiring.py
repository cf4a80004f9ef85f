"""Wiring diagrams: one line per non-zero weight, widths ordered like |w|, colour by sign."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from matplotlib.colors import to_hex
from matplotlib.figure import Figure

import huntgather as hg
from huntgather.plots import plot_network, save
from huntgather.plots.wiring import EXCITATORY, INHIBITORY


def _weight_lines(fig: Figure) -> dict[tuple[int, int], object]:
    """The weight lines, keyed by (unit, input), from their gids."""
    lines = {}
    for ax in fig.axes:
        for line in ax.lines:
            gid = line.get_gid() or ""
            if gid.startswith("weight:"):
                _, i, j = gid.split(":")
                lines[(int(i), int(j))] = line
    return lines


@pytest.mark.parametrize("name", hg.preset_names())
def test_one_line_per_nonzero_weight(name: str) -> None:
    net = hg.load_controller(name)
    lines = _weight_lines(plot_network(net))
    expected = {(int(i), int(j)) for i, j in zip(*np.nonzero(net.weights), strict=True)}
    assert set(lines) == expected


@pytest.mark.parametrize("name", hg.preset_names())
def test_widths_are_ordered_like_abs_weight_and_colours_give_the_sign(name: str) -> None:
    net = hg.load_controller(name)
    lines = _weight_lines(plot_network(net))
    keys = sorted(lines, key=lambda k: abs(net.weights[k]))
    widths = [lines[k].get_linewidth() for k in keys]
    assert all(a <= b + 1e-12 for a, b in itertools.pairwise(widths))
    for k, line in lines.items():
        a, b = abs(net.weights[k]), abs(net.weights[keys[-1]])
        if a < b:
            assert line.get_linewidth() < lines[keys[-1]].get_linewidth()
        colour = EXCITATORY if net.weights[k] > 0 else INHIBITORY
        assert to_hex(line.get_color()) == to_hex(colour)


def test_zero_weights_are_not_drawn_and_motor_lines_are_separate() -> None:
    net = hg.Network(
        units="linear",
        inputs=["obstacle_left", "target_right"],
        weights=np.array([[0.0, 0.25], [-2.0, 0.0]]),
        bias=np.array([0.5, 1.0]),
        motors=np.array([[1.0, 0.0], [0.0, -1.0]]),
        name="tiny",
    )
    fig = plot_network(net)
    lines = _weight_lines(fig)
    assert set(lines) == {(0, 1), (1, 0)}
    assert lines[(1, 0)].get_linewidth() > lines[(0, 1)].get_linewidth()
    motor = [ln.get_gid() for ln in fig.axes[0].lines if (ln.get_gid() or "").startswith("motor:")]
    assert sorted(motor) == ["motor:0:0", "motor:1:1"]
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert any("θ = +0.5" in t for t in texts) and "obstacle left" in texts


def test_recurrent_inputs_are_labelled() -> None:
    net = hg.load_controller("recurrent-explorer")
    fig = plot_network(net)
    texts = [t.get_text() for t in fig.axes[0].texts]
    for i in range(net.n_units):
        assert f"previous V{i}" in texts
    assert "recurrent" in fig.axes[0].get_title()


def test_draws_onto_given_axes_and_saves(tmp_path) -> None:
    fig = Figure(figsize=(8, 3))
    ax1, ax2 = fig.subplots(1, 2)
    assert plot_network(hg.load_controller("paper-fig4a"), ax1) is fig
    plot_network(hg.load_controller("paper-fig4b"), ax2)
    path = save(fig, tmp_path / "wiring.png")
    data = path.read_bytes()
    assert data[:4] == b"\x89PNG" and len(data) > 5_000
