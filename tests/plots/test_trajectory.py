"""Screen dumps of runs: figures build, PNGs are written atomically, events are marked."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.image import imread

import huntgather as hg
from huntgather.plots import draw_episode, draw_world, plot_episode, plot_episodes, save

STRAIGHT = {
    "name": "straight",
    "units": "linear",
    "inputs": ["obstacle_left", "obstacle_right", "target_left", "target_right"],
    "weights": [[0, 0, 0, 0], [0, 0, 0, 0]],
    "bias": [1.0, 1.0],
}


@pytest.fixture(scope="module")
def robot() -> hg.Robot:
    return hg.load_robot()


@pytest.fixture(scope="module")
def episode(robot: hg.Robot) -> hg.Episode:
    """A short run in a world with every kind of object."""
    world = hg.load_world(
        {
            "arena": {"width": 3.0, "height": 2.5},
            "obstacles": [
                {"shape": "disc", "x": 2.2, "y": 1.8, "radius": 0.2},
                {"shape": "segment", "from": [1.5, 0.0], "to": [1.5, 0.8]},
                {"shape": "polygon", "points": [[0.3, 1.8], [0.9, 1.8], [0.6, 2.2]]},
            ],
            "targets": [{"x": 2.5, "y": 0.5}],
            "start": {"x": 0.4, "y": 0.4, "heading_deg": 30},
        }
    )
    return hg.run(world, robot, hg.load_controller("paper-fig2"), 4.0, 0)


@pytest.fixture(scope="module")
def eventful(robot: hg.Robot) -> hg.Episode:
    """Straight ahead: touches a target, then hits a disc."""
    world = hg.load_world(
        {
            "arena": {"width": 2.0, "height": 2.0},
            "obstacles": [{"shape": "disc", "x": 1.3, "y": 1.0, "radius": 0.1}],
            "targets": [{"x": 0.75, "y": 1.0}, {"x": 1.8, "y": 1.8}],
            "start": {"x": 0.3, "y": 1.0, "heading_deg": 0},
            "gather": "touch",
        }
    )
    return hg.run(world, robot, hg.load_controller(STRAIGHT), 3.0, 0)


def _is_png(path) -> None:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 10_000
    pixels = imread(path)
    assert pixels.ndim == 3 and pixels.shape[0] > 300 and pixels.shape[1] > 300
    assert float(pixels[..., :3].std()) > 0.05  # not a blank image


def test_plot_episode_writes_a_png(tmp_path, episode, robot) -> None:
    fig = plot_episode(episode, robot, title="a short run")
    assert isinstance(fig, Figure)
    path = save(fig, tmp_path / "run.png")
    _is_png(path)
    assert [p.name for p in tmp_path.iterdir()] == ["run.png"]  # no temporary file left


def test_save_replaces_an_existing_file(tmp_path, episode, robot) -> None:
    target = tmp_path / "sub" / "run.png"
    save(plot_episode(episode, robot), target)
    first = target.stat().st_size
    save(plot_episodes([(episode, "a"), (episode, "b")], robot, ncols=2), target)
    assert target.stat().st_size != first
    assert sorted(p.name for p in target.parent.iterdir()) == ["run.png"]


def test_gathers_and_collisions_are_marked(eventful, robot) -> None:
    assert eventful.events_of("gather") and eventful.events_of("collision")
    fig = Figure()
    ax = fig.add_subplot()
    draw_episode(ax, eventful, robot, label="events")
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "gathered (1)" in labels and "collision (1)" in labels
    assert any("obstacle" in label for label in labels)
    assert ax.get_title() == "events"


def test_world_objects_are_drawn(episode) -> None:
    fig = Figure()
    ax = fig.add_subplot()
    draw_world(ax, episode.world)
    # the wall rectangle, a disc, a polygon and a target are patches; the segment is a line
    assert len(ax.patches) == 4
    assert len(ax.lines) == 1
    assert ax.get_xlim() == (0.0, 3.0) and ax.get_ylim() == (0.0, 2.5)


def test_open_world_shows_the_whole_path(robot) -> None:
    world = hg.load_world(
        {
            "arena": {"width": 1.0, "height": 1.0},
            "walls": False,
            "start": {"x": 0.5, "y": 0.5, "heading_deg": 0},
        }
    )
    ep = hg.run(world, robot, hg.load_controller(STRAIGHT), 3.0, 0)
    assert ep.poses[-1, 0] > 1.0
    fig = Figure()
    ax = fig.add_subplot()
    draw_episode(ax, ep, robot)
    assert ax.get_xlim()[1] > ep.poses[-1, 0]


def test_plot_episodes_makes_one_panel_each(episode, eventful, robot) -> None:
    fig = plot_episodes(
        [(episode, "(a) one"), (eventful, "(b) two"), (episode, "(c)")], robot, ncols=2
    )
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in visible] == ["(a) one", "(b) two", "(c)"]
    assert len(fig.axes) == 4
    with pytest.raises(ValueError):
        plot_episodes([], robot)


def test_beams_can_be_left_out(episode, robot) -> None:
    with_beams, without = Figure().add_subplot(), Figure().add_subplot()
    draw_episode(with_beams, episode, robot)
    draw_episode(without, episode, robot, show_beams=False)
    assert len(with_beams.patches) == len(without.patches) + robot.n_sensors


def test_no_pyplot_figures_are_left_open(episode, robot) -> None:
    plot_episode(episode, robot)
    if "matplotlib.pyplot" in sys.modules:
        assert sys.modules["matplotlib.pyplot"].get_fignums() == []


def test_long_paths_are_thinned(robot) -> None:
    world = hg.load_world({"arena": {"width": 4.0, "height": 4.0}})
    ep = hg.run(world, robot, hg.load_controller("paper-fig2"), 32.0, 0)
    ax = Figure().add_subplot()
    draw_episode(ax, ep, robot)
    (path,) = [c for c in ax.collections if c.get_array() is not None]
    segments = path.get_segments()
    assert len(segments) <= 3001
    assert np.allclose(segments[-1][-1], ep.poses[-1, :2])
