"""The video writer: GIF frames read back with Pillow, MP4 through imageio-ffmpeg, no overwrite."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image, ImageSequence

from huntgather.plots.video import MAX_GIF_FRAMES, VideoError, VideoWriter


def frames(n: int, h: int = 24, w: int = 32) -> list[np.ndarray]:
    """Frames of flat distinct colours (a GIF palette keeps them exactly)."""
    out = []
    for i in range(n):
        f = np.zeros((h, w, 3), np.uint8)
        f[:] = (10 * i % 256, 255 - 7 * i % 256, 40)
        f[: h // 2, : w // 2] = (255, 255, 255)
        out.append(f)
    return out


def test_gif_frames_read_back_as_written(tmp_path):
    path = tmp_path / "run.gif"
    shown = frames(5)
    with VideoWriter(path, fps=10) as video:
        for f in shown:
            video.append(f)
            assert not path.exists()  # written under a temporary name until closed
    assert path.exists() and not list(tmp_path.glob(".*partial*"))
    with Image.open(path) as gif:
        back = [np.asarray(p.convert("RGB")) for p in ImageSequence.Iterator(gif)]
        assert gif.info["duration"] == 100
    assert len(back) == len(shown)
    for a, b in zip(back, shown, strict=True):
        np.testing.assert_array_equal(a, b)


def test_an_existing_file_is_refused_without_force(tmp_path):
    path = tmp_path / "run.gif"
    path.write_bytes(b"keep me")
    with pytest.raises(VideoError, match="already exists"):
        VideoWriter(path)
    assert path.read_bytes() == b"keep me"
    with VideoWriter(path, force=True) as video:
        video.append(frames(1)[0])
    assert path.read_bytes()[:3] == b"GIF"


def test_bad_formats_and_frames_are_one_clear_error(tmp_path):
    with pytest.raises(VideoError, match="unknown video format"):
        VideoWriter(tmp_path / "run.avi")
    video = VideoWriter(tmp_path / "run.gif")
    with pytest.raises(VideoError, match="uint8"):
        video.append(np.zeros((4, 4, 3), float))
    video.append(frames(1)[0])
    with pytest.raises(VideoError, match="after frames of"):
        video.append(np.zeros((8, 8, 3), np.uint8))


def test_no_frames_no_file_and_a_gif_is_bounded(tmp_path, monkeypatch):
    assert VideoWriter(tmp_path / "none.gif").close() is None
    assert not (tmp_path / "none.gif").exists()
    monkeypatch.setattr("huntgather.plots.video.MAX_GIF_FRAMES", 3)
    video = VideoWriter(tmp_path / "long.gif")
    for f in frames(5):
        video.append(f)
    assert (video.frames, video.dropped) == (3, 2)
    video.close()
    with Image.open(tmp_path / "long.gif") as gif:
        assert gif.n_frames == 3
    assert MAX_GIF_FRAMES > 100


def test_mp4_is_written_through_ffmpeg_or_refused_in_one_line(tmp_path, monkeypatch):
    path = tmp_path / "run.mp4"
    try:
        import imageio_ffmpeg
    except ImportError:
        with pytest.raises(VideoError, match="imageio-ffmpeg"):
            VideoWriter(path)
        return
    with VideoWriter(path, fps=10) as video:
        for f in frames(12, 48, 64):
            video.append(f)
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    assert meta["size"] == (64, 48)
    back = [np.frombuffer(b, np.uint8).reshape(48, 64, 3) for b in reader]
    assert len(back) == 12
    # lossy, but the white quarter and the dark bottom stay what they were
    assert back[3][2:10, 2:20].mean() > 230 and back[3][30:, 40:, 2].mean() < 80
    monkeypatch.setitem(__import__("sys").modules, "imageio_ffmpeg", None)
    with pytest.raises(VideoError, match="imageio-ffmpeg"):
        VideoWriter(tmp_path / "other.mp4")
