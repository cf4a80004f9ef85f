"""Figures of teaching sessions build from a short real session and are written as PNGs."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

import huntgather as hg
from huntgather.plots.demonstration import draw_demonstration, plot_teaching
from huntgather.plots.teaching import (
    plot_error_trace,
    plot_learning,
    plot_weight_history,
    unit_names,
)
from huntgather.plots.trajectory import save
from huntgather.sim.network import Network
from huntgather.teach.lesson import teach
from huntgather.teach.online import input_names
from huntgather.teach.settings import TeachingSettings
from huntgather.teach.teachers import RouteFollower

INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
WORLD = {
    "arena": {"width": 3.0, "height": 3.0},
    "obstacles": [{"shape": "disc", "x": 1.5, "y": 1.5, "radius": 0.25}],
    "targets": [{"x": 2.4, "y": 0.6}],
    "start": {"x": 0.6, "y": 0.6, "heading_deg": 0},
}


@pytest.fixture(scope="module")
def robot() -> hg.Robot:
    return hg.load_robot()


@pytest.fixture(scope="module")
def session(robot: hg.Robot):
    net = Network("linear", INPUTS, np.zeros((2, 4)), np.zeros(2))
    route = RouteFollower([(2.4, 0.6), (2.4, 2.4), (0.6, 2.4), (0.6, 0.6)], loops=5)
    return teach(
        hg.load_world(WORLD),
        robot,
        net,
        route,
        TeachingSettings(rule="widrow-hoff", eta=0.05, init="zero"),
        200,
        seed=3,
    )


def _gids(ax, prefix: str) -> list[str]:
    return [line.get_gid() for line in ax.lines if (line.get_gid() or "").startswith(prefix)]


def test_session_is_real(session) -> None:
    assert len(session) == 200
    assert np.any(session.network.weights != 0)


@pytest.mark.parametrize("colour_by", ["error", "command", None])
def test_draw_demonstration(session, robot, colour_by) -> None:
    fig = Figure()
    ax = fig.add_subplot()
    mappable = draw_demonstration(ax, session, robot, colour_by=colour_by)
    assert (mappable is not None) == (colour_by == "error")
    assert "path" in _gids(ax, "path")
    if colour_by == "error":
        errors = np.abs(session.errors).sum(axis=1)
        assert np.allclose(np.sort(mappable.get_array()), np.sort(errors))
        fig.colorbar(mappable, ax=ax)


def test_draw_demonstration_rejects_unknown_colouring(session, robot) -> None:
    with pytest.raises(ValueError, match="colour_by"):
        draw_demonstration(Figure().add_subplot(), session, robot, colour_by="speed")


def test_error_trace_has_a_line_per_unit_and_the_mean(session) -> None:
    fig = plot_error_trace(session, marks={"stop A": 50, "stop B": 150})
    assert isinstance(fig, Figure)
    (ax,) = fig.axes
    assert _gids(ax, "error:") == ["error:0", "error:1", "error:mean"]
    assert sorted(_gids(ax, "mark:")) == ["mark:stop A", "mark:stop B"]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("unit 0 (left motor)" in t for t in labels)
    assert any("unit 1 (right motor)" in t for t in labels)
    line0 = next(line for line in ax.lines if line.get_gid() == "error:0")
    assert np.array_equal(line0.get_ydata(), session.errors[:, 0])


def test_error_trace_from_an_array_on_given_axes() -> None:
    fig = Figure()
    ax = fig.add_subplot()
    errors = np.random.default_rng(0).normal(size=(40, 4))
    assert plot_error_trace(errors, ax=ax) is fig
    assert len(_gids(ax, "error:")) == 5


def test_weight_history_labels(session) -> None:
    names = input_names(session.network)
    fig = plot_weight_history(session.weights, session.bias, names, marks={"stop": 100})
    (ax,) = fig.axes
    assert len(_gids(ax, "weight:")) == 8 and len(_gids(ax, "bias:")) == 2
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "V0 ← obstacle_left" in labels and "V1 ← target_right" in labels
    assert "θ0 (bias)" in labels
    with pytest.raises(ValueError, match="names"):
        plot_weight_history(session.weights, session.bias, names[:2])


def test_unit_names_for_two_units_per_motor() -> None:
    names = unit_names([[1, -1, 0, 0], [0, 0, 1, -1]], 4)
    assert names == [
        "unit 0 (left motor forward)",
        "unit 1 (left motor reverse)",
        "unit 2 (right motor forward)",
        "unit 3 (right motor reverse)",
    ]


def test_plot_teaching_writes_a_png(session, robot, tmp_path) -> None:
    episode = hg.run(session.world, robot, session.network, 3.0, 3)
    fig = plot_teaching(session, robot, episode, title="a short session")
    assert len([ax for ax in fig.axes if ax.get_label() != "<colorbar>"]) == 4
    path = save(fig, tmp_path / "teaching.png")
    data = path.read_bytes()
    assert data[:4] == b"\x89PNG" and len(data) > 20_000
    save(plot_teaching(session, robot), tmp_path / "no-episode.png")
    assert (tmp_path / "no-episode.png").stat().st_size > 10_000


def test_plot_learning(session, tmp_path) -> None:
    fig = plot_learning(
        session.errors, session.weights, session.bias, input_names(session.network), "replayed"
    )
    assert len(fig.axes) == 2
    assert save(fig, tmp_path / "learning.png").stat().st_size > 10_000


def test_a_demonstration_taught_in_rounds_is_drawn_with_a_gap_at_each_put_down():
    from huntgather.teach.tapping import TappingDemonstrator, taught_blank

    robot = hg.load_robot()
    world = hg.load_world("worlds/paper-arena.yaml")
    s = teach(
        world,
        robot,
        taught_blank(),
        TappingDemonstrator(robot),
        TeachingSettings(rule="widrow-hoff", eta=0.05, init="zero"),
        300,
        rounds=1.0,
    )
    fig = Figure()
    ax = fig.subplots()
    draw_demonstration(ax, s, robot)
    (line,) = [ln for ln in ax.get_lines() if ln.get_gid() == "path"]
    xs = np.asarray(line.get_xdata(), dtype=float)
    assert np.isnan(xs).sum() == 2  # put down afresh at 1 s and 2 s
    assert np.nanmax(np.hypot(np.diff(xs), np.diff(np.asarray(line.get_ydata(), float)))) < 0.01
