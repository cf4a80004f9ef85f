"""Reading a user's file safely: regular files only, and no larger than the documented limit.

A FIFO or a device given as a world or a recording would block a reader forever, and a huge file
would be read whole into memory; both are refused before any byte is read, with a reason the
loaders put into their own one-line messages.
"""

from __future__ import annotations

import os
import stat

from huntgather.config.limits import MAX_FILE_BYTES

__all__ = ["NOT_REGULAR", "TOO_LARGE", "UnreadableFile", "read_regular"]

NOT_REGULAR = "expected a regular file, got {kind}"
TOO_LARGE = "the file is {size} bytes, more than the {limit} byte limit"


class UnreadableFile(ValueError):
    """A file that is not read: ``problem`` says why, ``missing`` whether it does not exist."""

    def __init__(self, problem: str, missing: bool = False) -> None:
        super().__init__(problem)
        self.problem = problem
        self.missing = missing


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "a special file"


def read_regular(path: str | os.PathLike[str], limit: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes.

    The file is opened without blocking and checked on the open descriptor, so a FIFO swapped
    in after a check cannot block the read.

    Raises:
        UnreadableFile: The path is missing, not a regular file, too large or unreadable.
    """
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise UnreadableFile("no such file", missing=True) from None
    except IsADirectoryError:
        raise UnreadableFile(NOT_REGULAR.format(kind="a directory")) from None
    except OSError as exc:
        raise UnreadableFile((exc.strerror or type(exc).__name__).lower()) from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise UnreadableFile(NOT_REGULAR.format(kind=_kind(info.st_mode)))
        if info.st_size > limit:
            raise UnreadableFile(TOO_LARGE.format(size=info.st_size, limit=limit))
        with os.fdopen(fd, "rb", closefd=False) as handle:
            data = handle.read(limit + 1)
    except OSError as exc:
        raise UnreadableFile((exc.strerror or type(exc).__name__).lower()) from None
    finally:
        os.close(fd)
    if len(data) > limit:
        raise UnreadableFile(TOO_LARGE.format(size=f"over {limit}", limit=limit))
    return data
