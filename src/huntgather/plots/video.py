"""Video of frames as they come: GIF through Pillow, MP4 through imageio-ffmpeg.

One writer for everything that makes video (the live window's ``drive --video``, and any
command after it). Frames are RGB arrays (height, width, 3) of uint8, as
:func:`huntgather.live.render.rgb_array` gives them. The file is written under a temporary
name beside the target and renamed on :meth:`VideoWriter.close`, so a half-written video never
takes the target's name; an existing file is refused unless ``force``.

MP4 frames go to ffmpeg as they come (nothing buffered); a GIF has to be written at once, so
its frames are kept (palette images, 1 byte a pixel) up to :data:`MAX_GIF_FRAMES`; later ones
are counted in ``dropped`` and left out.
"""

from __future__ import annotations

import os
from collections.abc import Generator
from pathlib import Path
from types import TracebackType

import numpy as np
from numpy.typing import NDArray

__all__ = ["FORMATS", "MAX_GIF_FRAMES", "MISSING_FFMPEG", "VideoError", "VideoWriter"]

#: File endings the writer knows.
FORMATS = (".gif", ".mp4")
#: Most frames a GIF keeps (some 20 s at 15 frames a second); use MP4 for longer videos.
MAX_GIF_FRAMES = 300
MISSING_FFMPEG = (
    "{path}: writing MP4 needs imageio-ffmpeg (pip install 'huntgather[video]'); or write a .gif"
)


class VideoError(ValueError):
    """A video cannot be written: unknown format, existing file, missing encoder, bad frame."""


def _temporary(path: Path) -> Path:
    return path.with_name(f".{path.stem}.partial{path.suffix}")


class VideoWriter:
    """Append frames to a GIF or MP4 file; the format is the file's ending.

    Args:
        path: the video file (.gif or .mp4).
        fps: frames per second of the video.
        force: replace an existing file.

    Raises:
        VideoError: the ending is unknown, the file exists (without force), or MP4 is asked
            for and imageio-ffmpeg is not installed.
    """

    def __init__(self, path: str | os.PathLike[str], fps: float = 15.0, force: bool = False):
        self.path = Path(path)
        self.fps = float(fps)
        self.kind = self.path.suffix.lower()
        if self.kind not in FORMATS:
            raise VideoError(f"{self.path}: unknown video format; known: {', '.join(FORMATS)}")
        if not (np.isfinite(self.fps) and self.fps > 0):
            raise VideoError(f"{self.path}: fps must be a finite number > 0, got {fps!r}")
        if self.path.exists() and not force:
            raise VideoError(f"{self.path}: already exists (pass --force to replace it)")
        if self.kind == ".mp4":
            try:
                import imageio_ffmpeg  # noqa: F401
            except ImportError:
                raise VideoError(MISSING_FFMPEG.format(path=self.path)) from None
        self.partial = _temporary(self.path)
        self.frames = 0
        self.dropped = 0
        self._size: tuple[int, int] | None = None
        self._gif: list = []
        self._mp4: Generator[None, bytes | None, None] | None = None
        self.closed = False

    def _check(self, frame: NDArray[np.uint8]) -> NDArray[np.uint8]:
        frame = np.asarray(frame)
        if frame.ndim != 3 or frame.shape[2] != 3 or frame.dtype != np.uint8:
            raise VideoError(
                f"{self.path}: expected frames (height, width, 3) of uint8, "
                f"got {frame.shape} of {frame.dtype}"
            )
        size = (frame.shape[1], frame.shape[0])
        if self._size is None:
            self._size = size
        elif size != self._size:
            raise VideoError(f"{self.path}: frame of {size} after frames of {self._size}")
        return np.ascontiguousarray(frame)

    def append(self, frame: NDArray[np.uint8]) -> None:
        """Add one frame (height, width, 3) uint8; all frames must share a size."""
        if self.closed:
            raise VideoError(f"{self.path}: the video is closed")
        frame = self._check(frame)
        if self.kind == ".gif":
            if len(self._gif) >= MAX_GIF_FRAMES:
                self.dropped += 1
                return
            from PIL import Image

            self._gif.append(Image.fromarray(frame).quantize(colors=255, dither=Image.Dither.NONE))
        else:
            if self._mp4 is None:
                self._mp4 = self._start_mp4()
            self._mp4.send(frame.tobytes())
        self.frames += 1

    def _start_mp4(self) -> Generator[None, bytes | None, None]:
        import imageio_ffmpeg

        self.partial.parent.mkdir(parents=True, exist_ok=True)
        writer = imageio_ffmpeg.write_frames(
            str(self.partial),
            self._size,
            fps=self.fps,
            codec="libx264",
            pix_fmt_out="yuv420p",
            macro_block_size=2,
            ffmpeg_log_level="error",
        )
        writer.send(None)  # start ffmpeg
        return writer

    def close(self) -> Path | None:
        """Finish the file and give it its name; returns the path (None: no frame came)."""
        if self.closed:
            return self.path if self.frames else None
        self.closed = True
        if not self.frames:
            return None
        if self.kind == ".gif":
            self.partial.parent.mkdir(parents=True, exist_ok=True)
            first, *rest = self._gif
            first.save(
                self.partial,
                format="GIF",
                save_all=True,
                append_images=rest,
                duration=round(1000.0 / self.fps),
                loop=0,
            )
            self._gif = []
        elif self._mp4 is not None:  # frames came, so the writer started
            self._mp4.close()
        os.replace(self.partial, self.path)
        return self.path

    def discard(self) -> None:
        """Stop without writing the video (the temporary file is removed)."""
        self.closed = True
        self._gif = []
        if self._mp4 is not None:
            self._mp4.close()
        self.partial.unlink(missing_ok=True)

    def __enter__(self) -> VideoWriter:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
