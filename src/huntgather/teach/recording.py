"""Teaching-session recordings: everything the teacher showed, written as it happens.

A recording is a JSON Lines file (UTF-8, one JSON object per line). Line 1 is the header
(format, schema version, world and robot configuration, learning rule, initial weights);
every further line is one learning step: time, pose, sensor inputs, the teacher's command,
the unit targets, the outputs before the update and the weights after it. Each line is
flushed as soon as it is written, so a killed session loses at most its last, partial line,
and the weights can be rebuilt and checked after every update.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from huntgather.config.reading import UnreadableFile, read_regular
from huntgather.teach.recording_checks import (
    SAMPLE_KEYS,
    header_problem,
    parse_line,
    sample_problem,
    undo_problem,
)
from huntgather.version import __version__

__all__ = [
    "BAD_HEADER",
    "BAD_LINE",
    "EMPTY_FILE",
    "FILE_EXISTS",
    "FORMAT",
    "NOT_A_RECORDING",
    "NO_SUCH_FILE",
    "SAMPLE_KEYS",
    "SCHEMA_VERSION",
    "UNSUPPORTED_SCHEMA",
    "Recording",
    "RecordingError",
    "RecordingWriter",
    "load_recording",
    "make_header",
]

FORMAT = "huntgather-teaching"
#: Optional numeric sample fields a loaded Recording keeps in `extra` when every sample has them.
OPTIONAL_COUNTS = ("gathered", "collisions")
SCHEMA_VERSION = 2
#: Versions this huntgather reads: 1 (before graded targets, rounds and undo) and 2.
READABLE_SCHEMAS = (1, 2)

NOT_A_RECORDING = "not a huntgather teaching recording ({reason})"
UNSUPPORTED_SCHEMA = (
    "schema_version {version!r} is not supported (this huntgather reads versions {supported})"
)
BAD_HEADER = "line 1: bad header ({reason})"
BAD_LINE = "line {line}: {reason}"
EMPTY_FILE = "the file is empty"
NO_SUCH_FILE = "no such file"
FILE_EXISTS = "{path}: already exists (pass overwrite=True to replace it)"


class RecordingError(ValueError):
    """A recording file is unusable; the message is one line, ``"<path>: <what>"``."""


def _plain(value: Any) -> Any:
    """Numpy arrays/scalars, tuples and pydantic models as plain JSON-ready values."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if hasattr(value, "model_dump"):
        return value.model_dump(mode="json", by_alias=True)
    return value


def _header_defaults() -> dict[str, Any]:
    """The header fields that describe the file rather than the learning set-up."""
    return {
        "format": FORMAT,
        "schema_version": SCHEMA_VERSION,
        "huntgather_version": __version__,
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        "world": None,
        "robot": None,
        "seed": None,
        "mask": None,
        "notes": {},
    }


def make_header(
    *,
    rule: str,
    eta: float,
    inputs: list[str],
    units: str,
    initial_weights: Any,
    initial_bias: Any,
    mask: Any = None,
    world: Any = None,
    robot: Any = None,
    seed: int | None = None,
    notes: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """A complete header dict; configs may be pydantic models, arrays may be numpy."""
    return {
        **_header_defaults(),
        "world": _plain(world),
        "robot": _plain(robot),
        "seed": None if seed is None else int(seed),
        "rule": str(rule),
        "eta": float(eta),
        "inputs": list(inputs),
        "units": units,
        "initial_weights": _plain(np.asarray(initial_weights, dtype=float)),
        "initial_bias": _plain(np.asarray(initial_bias, dtype=float)),
        "mask": None if mask is None else _plain(np.asarray(mask, dtype=bool)),
        "notes": _plain(notes or {}),
    }


class RecordingWriter:
    """Appends a teaching session to a JSON Lines file, one flushed line per sample.

    The header is written at once; missing ``format``, ``schema_version``,
    ``huntgather_version``, ``created`` and optional fields are filled in. Each ``write`` is
    flushed to the OS, and fsync'ed every ``fsync_every`` samples and on close, so a crash
    loses at most the line being written.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        header: dict[str, Any],
        *,
        overwrite: bool = False,
        fsync_every: int = 50,
    ) -> None:
        self.path = Path(path)
        self.fsync_every = max(1, int(fsync_every))
        self.header: dict[str, Any] = {**_header_defaults(), **_plain(dict(header))}
        if self.header["format"] != FORMAT or self.header["schema_version"] != SCHEMA_VERSION:
            raise ValueError(
                f"recording header: format must be {FORMAT!r}, schema_version {SCHEMA_VERSION}"
            )
        problem = header_problem(self.header)
        if problem:
            raise ValueError(f"recording header: {problem}")
        line = self._dumps(self.header)
        flags = os.O_WRONLY | os.O_CREAT | os.O_APPEND | (os.O_TRUNC if overwrite else os.O_EXCL)
        try:
            fd = os.open(self.path, flags, 0o644)
        except FileExistsError:
            raise FileExistsError(FILE_EXISTS.format(path=self.path)) from None
        self._file = os.fdopen(fd, "a", encoding="utf-8", newline="\n")
        self.count = 0
        self._write_line(line)
        self._sync()

    @staticmethod
    def _dumps(obj: dict[str, Any]) -> str:
        return json.dumps(obj, allow_nan=False, separators=(",", ":")) + "\n"

    def _write_line(self, line: str) -> None:
        self._file.write(line)
        self._file.flush()

    def _sync(self) -> None:
        os.fsync(self._file.fileno())

    @property
    def closed(self) -> bool:
        """Whether the writer has been closed."""
        return self._file.closed

    def undo(self, to: int, t: float) -> None:
        """Withdraw the samples from index ``to`` on: a line ``{"undo": to, "t": t}``.

        The withdrawn samples stay in the file (nothing recorded is lost); a loader drops them
        from the lesson, and the next sample written has index ``to`` again.
        """
        if not 0 <= to <= self.count:
            raise ValueError(f"undo to {to}: expected 0 <= to <= {self.count}")
        self._write_line(self._dumps({"undo": int(to), "t": float(t)}))
        self._sync()
        self.count = int(to)

    def write(self, sample: dict[str, Any]) -> None:
        """Append one sample; ``"i"`` defaults to the running index. Bad widths -> ValueError."""
        plain = _plain(dict(sample))
        plain.setdefault("i", self.count)
        problem = sample_problem(plain, self.header, self.count)
        if problem:
            raise ValueError(f"sample {self.count}: {problem}")
        self._write_line(self._dumps(plain))
        self.count += 1
        if self.count % self.fsync_every == 0:
            self._sync()

    def close(self) -> None:
        """Flush, fsync and close the file (idempotent)."""
        if not self._file.closed:
            self._file.flush()
            self._sync()
            self._file.close()

    def __enter__(self) -> RecordingWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


@dataclass
class Recording:
    """A loaded teaching session: the header and one array row per learning step.

    ``w`` and ``b`` are the weights and bias after each update; ``v`` the outputs before it.
    ``complete`` is False when the last line was cut off mid-write (and was dropped).
    ``round`` is each sample's round (0 in a schema 1 file), ``wheels`` the graded wheel targets
    a person gave (None when no sample had any: commands only), ``undone`` how many samples an
    undo withdrew (they stay in the file, but not in these arrays).
    """

    header: dict[str, Any]
    t: NDArray[np.float64]
    pose: NDArray[np.float64]
    x: NDArray[np.float64]
    command: list[str]
    zeta: NDArray[np.float64]
    v: NDArray[np.float64]
    w: NDArray[np.float64]
    b: NDArray[np.float64]
    tag: list[str | None] = field(default_factory=list)
    complete: bool = True
    round: list[int] = field(default_factory=list)
    wheels: NDArray[np.float64] | None = None
    undone: int = 0
    #: Optional per-sample counts ("gathered", "collisions"), where every sample
    #: has them; older recordings have none.
    extra: dict[str, NDArray[np.float64]] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.command)

    def weights_at(self, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Weights and bias after ``n`` updates (``n = 0``: the initial ones), as copies."""
        if not 0 <= n <= len(self):
            raise IndexError(f"weights_at({n}): expected 0 <= n <= {len(self)}")
        if n == 0:
            return (
                np.array(self.header["initial_weights"], dtype=float),
                np.array(self.header["initial_bias"], dtype=float),
            )
        return self.w[n - 1].copy(), self.b[n - 1].copy()


_parse = parse_line


def load_recording(path: str | os.PathLike[str]) -> Recording:
    """Read a recording; a cut-off final line is dropped (``complete=False``), not an error."""
    path = Path(path)

    def fail(what: str) -> RecordingError:
        return RecordingError(f"{path}: {what}")

    try:
        text = read_regular(path).decode("utf-8")
    except UnreadableFile as err:
        raise fail(NO_SUCH_FILE if err.missing else err.problem) from None
    except UnicodeDecodeError as err:
        raise fail(NOT_A_RECORDING.format(reason=type(err).__name__)) from None
    if not text:
        raise fail(EMPTY_FILE)
    lines = text.split("\n")
    tail = lines.pop()  # "" when the file ends with a newline
    try:
        header = _parse(lines[0] if lines else tail)
    except ValueError:
        raise fail(NOT_A_RECORDING.format(reason="line 1 is not a JSON header")) from None
    if not lines:
        raise fail(NOT_A_RECORDING.format(reason="the header line is unterminated"))
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise fail(NOT_A_RECORDING.format(reason=f"'format' is not {FORMAT!r}"))
    if header.get("schema_version") not in READABLE_SCHEMAS:
        raise fail(
            UNSUPPORTED_SCHEMA.format(
                version=header.get("schema_version"),
                supported=" and ".join(map(str, READABLE_SCHEMAS)),
            )
        )
    problem = header_problem(header)
    if problem:
        raise fail(BAD_HEADER.format(reason=problem))

    samples: list[dict[str, Any]] = []
    complete, undone = True, 0
    body = [(n, line, True) for n, line in enumerate(lines[1:], start=2)]
    if tail:
        body.append((len(lines) + 1, tail, False))
    for number, line, terminated in body:
        try:
            sample = _parse(line)
        except ValueError as err:
            if not terminated:
                complete = False
                break
            reason = "not valid JSON" if isinstance(err, json.JSONDecodeError) else str(err)
            raise fail(BAD_LINE.format(line=number, reason=reason)) from None
        if isinstance(sample, dict) and "undo" in sample and header["schema_version"] >= 2:
            problem = undo_problem(sample, len(samples))
            if problem:
                raise fail(BAD_LINE.format(line=number, reason=problem))
            undone += len(samples) - sample["undo"]
            del samples[sample["undo"] :]
            continue
        problem = sample_problem(sample, header, len(samples))
        if problem:
            raise fail(BAD_LINE.format(line=number, reason=problem))
        samples.append(sample)

    units = len(header["initial_bias"])
    cols = len(header["initial_weights"][0])
    n_inputs = len(header["inputs"])

    def arr(key: str, *shape: int) -> NDArray[np.float64]:
        return np.array([s[key] for s in samples], dtype=float).reshape(len(samples), *shape)

    return Recording(
        header=header,
        t=arr("t"),
        pose=arr("pose", 3),
        x=arr("x", n_inputs),
        command=[s["command"] for s in samples],
        zeta=arr("zeta", units),
        v=arr("v", units),
        w=arr("w", units, cols),
        b=arr("b", units),
        tag=[s.get("tag") for s in samples],
        complete=complete,
        round=[int(s.get("round", 0)) for s in samples],
        wheels=_wheels(samples),
        undone=undone,
        extra={
            key: arr(key)
            for key in OPTIONAL_COUNTS
            if samples and all(isinstance(s.get(key), (int, float)) for s in samples)
        },
    )


def _wheels(samples: list[dict[str, Any]]) -> NDArray[np.float64] | None:
    """Each sample's graded wheel targets, NaN where it had none; None when none had any."""
    given = [s["wheels"] for s in samples if "wheels" in s]
    if not given:
        return None
    width = len(given[0])
    nan = [float("nan")] * width
    return np.array([s.get("wheels", nan) for s in samples], dtype=float).reshape(-1, width)
