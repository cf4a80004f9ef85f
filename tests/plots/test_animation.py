"""A run as an animation: a frame every 1/15 s (the last at the run's end), a bounded GIF."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import huntgather as hg
from huntgather.plots.animation import MAX_FRAMES, frame_times, write_video
from huntgather.plots.video import VideoWriter


def test_frame_times_step_by_the_frame_rate_and_end_at_the_run_end() -> None:
    np.testing.assert_allclose(frame_times(0.2, 10), [0.0, 0.1, 0.2])
    np.testing.assert_allclose(frame_times(0.25, 10), [0.0, 0.1, 0.2, 0.25])
    assert frame_times(0.0).tolist() == [0.0]
    spread = frame_times(60.0, 15, most=300)
    assert len(spread) == 300 and spread[0] == 0 and spread[-1] == 60.0
    assert np.allclose(np.diff(spread), 60 / 299)
    with pytest.raises(ValueError, match="duration"):
        frame_times(float("nan"))


def test_a_long_run_fits_the_gif_budget_and_plays_faster(tmp_path, monkeypatch) -> None:
    monkeypatch.setitem(MAX_FRAMES, ".gif", 12)
    robot = hg.load_robot()
    episode = hg.run(hg.load_world("paper-arena"), robot, hg.load_controller("paper-fig2"), 4, 1)
    made = write_video(episode, robot, VideoWriter(tmp_path / "a.gif", fps=15), "a run")
    assert made.frames == 12 and made.path == tmp_path / "a.gif"
    assert made.speed == pytest.approx(4 * 15 / 11)
    with Image.open(made.path) as gif:
        assert gif.n_frames == 12
        first = np.asarray(gif.convert("RGB"))
        gif.seek(11)
        last = np.asarray(gif.convert("RGB"))
    assert first.shape == (480, 432, 3) and not np.array_equal(first, last)


def test_an_episode_without_poses_is_refused_and_nothing_written(tmp_path) -> None:
    robot = hg.load_robot()
    episode = hg.run(hg.load_world("paper-arena"), robot, hg.load_controller("paper-fig2"), 1, 0)
    episode.poses = np.zeros((0, 3))
    with pytest.raises(ValueError, match="no recorded poses"):
        write_video(episode, robot, VideoWriter(tmp_path / "a.gif"))
    assert not list(tmp_path.iterdir())
