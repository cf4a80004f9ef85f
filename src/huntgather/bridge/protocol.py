r"""The ASCII line protocol between the host and a small robot board (see docs/protocol.md).

One message per line, ``\n`` terminated (a trailing ``\r`` is tolerated)::

    robot -> host   S,<seq>,<t_ms>,<r1>,<r2>,...*<CS>   sensor frame, readings in [0, 1]
    host -> robot   M,<seq>,<left>,<right>*<CS>         motor command, values in [-1, 1]
    host -> robot   STOP*<CS>                           stop the motors now (watchdog)
    either way      H,<seq>*<CS>                        heartbeat (optional)
    either way      V,<version>*<CS>                    hello: the protocol version spoken

``<CS>`` is two uppercase hex digits: the XOR of every byte from the start of the line up to,
not including, the ``*`` (NMEA style). Numbers are written with 3 decimals. Sequence numbers
are 16-bit counters that wrap from 65535 to 0.

`parse_line` raises `ProtocolError` for any bad line, and nothing else, whatever the bytes.
"""

from __future__ import annotations

import hashlib
import hmac
import math
import os
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from huntgather.config.reading import UnreadableFile, read_regular

#: The version of this protocol: the host says it first (``V,2``) and refuses the frames of a
#: board that says another (1 was the protocol before the hello, signed lines and repeated STOP).
PROTOCOL_VERSION = 2
#: Sequence numbers wrap here.
SEQ_MODULUS = 1 << 16
#: A line longer than this (bytes, without the newline) is malformed.
MAX_LINE = 512

# Reasons a line is rejected (ProtocolError.reason), and the tracker's extra ones.
BAD_CHECKSUM = "bad_checksum"
TRUNCATED = "truncated"
MALFORMED = "malformed"
OUT_OF_RANGE = "out_of_range"
UNKNOWN_TYPE = "unknown_type"
OUT_OF_ORDER = "out_of_order"
DUPLICATE = "duplicate"
VERSION = "version"
REASONS = (
    BAD_CHECKSUM, TRUNCATED, MALFORMED, OUT_OF_RANGE, UNKNOWN_TYPE, OUT_OF_ORDER, DUPLICATE,
    VERSION,
)  # fmt: skip

_NUMBER = re.compile(r"-?[0-9]+(\.[0-9]+)?\Z")
_UNSIGNED = re.compile(r"[0-9]+\Z")
_HEX2 = re.compile(r"[0-9A-Fa-f]{2}\Z")
#: With a shared key, a line ends ``*<TAG_HEX hex digits>``: HMAC-SHA256 of the payload, cut.
TAG_HEX = 16
_TAG = re.compile(r"[0-9A-F]{16}\Z")


class ProtocolError(ValueError):
    """A line that is not a valid message; ``reason`` is one of the reason constants."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__(f"{reason}: {detail}")
        self.reason = reason
        self.detail = detail


@dataclass(frozen=True)
class SensorFrame:
    """One sensor frame: sequence number, robot time (ms) and readings in the robot's order."""

    seq: int
    t_ms: int
    readings: tuple[float, ...]

    @property
    def time(self) -> float:
        """Robot time, seconds."""
        return self.t_ms / 1000.0


@dataclass(frozen=True)
class MotorCommand:
    """A motor command: left and right motor values in [-1, 1]."""

    seq: int
    left: float
    right: float


@dataclass(frozen=True)
class Stop:
    """Stop the motors at once."""


@dataclass(frozen=True)
class Heartbeat:
    """I am still here (either direction)."""

    seq: int


@dataclass(frozen=True)
class Hello:
    """The protocol version a side speaks (the host sends it first; the board answers)."""

    version: int


Message = SensorFrame | MotorCommand | Stop | Heartbeat | Hello


def version_mismatch(board: int) -> str:
    """The one line for a board that speaks another version of the protocol."""
    return (
        f"the robot board speaks protocol version {board}, this host version "
        f"{PROTOCOL_VERSION}: update the board's firmware or huntgather (docs/protocol.md)"
    )


def checksum(payload: bytes | str) -> int:
    """XOR of every byte of payload (the line up to, not including, the ``*``)."""
    data = payload.encode("ascii") if isinstance(payload, str) else payload
    cs = 0
    for byte in data:
        cs ^= byte
    return cs


def tag(key: bytes, payload: bytes | str) -> str:
    """The signature of a payload under a shared key: HMAC-SHA256, first 16 hex digits, upper."""
    data = payload.encode("ascii") if isinstance(payload, str) else payload
    return hmac.new(key, data, hashlib.sha256).hexdigest()[:TAG_HEX].upper()


#: A shared key is at least this many bytes (after stripping surrounding whitespace).
MIN_KEY = 16
MAX_KEY_FILE = 4096


def load_key(path: str | os.PathLike[str]) -> bytes:
    """The shared key in a file: its bytes, surrounding whitespace stripped, at least MIN_KEY.

    Raises:
        ValueError: one line naming the file: unreadable, not a regular file, too short or long.
    """
    try:
        key = read_regular(path, MAX_KEY_FILE).strip()
    except UnreadableFile as exc:
        raise ValueError(f"--key {os.fspath(path)}: {exc.problem}") from None
    if len(key) < MIN_KEY:
        raise ValueError(
            f"--key {os.fspath(path)}: expected a key of at least {MIN_KEY} bytes, got {len(key)}"
        )
    return key


def _line(payload: str, key: bytes | None = None) -> bytes:
    end = f"{checksum(payload):02X}" if key is None else tag(key, payload)
    return f"{payload}*{end}\n".encode("ascii")


def _value(x: float, low: float, high: float, what: str) -> str:
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"{what} must be finite, got {x}")
    if not low <= x <= high:
        raise ValueError(f"{what} must lie in [{low:g}, {high:g}], got {x}")
    text = f"{x:.3f}"
    return "0.000" if text == "-0.000" else text


def _seq(seq: int) -> int:
    return int(seq) % SEQ_MODULUS


def encode_frame(seq: int, t_ms: int, readings: Iterable[float], key: bytes | None = None) -> bytes:
    """The line for a sensor frame (what the robot sends); readings must lie in [0, 1]."""
    values = [_value(r, 0.0, 1.0, "a reading") for r in readings]
    if not values:
        raise ValueError("a sensor frame needs at least one reading")
    if int(t_ms) < 0:
        raise ValueError(f"robot time must be >= 0 ms, got {t_ms}")
    return _line(",".join(["S", str(_seq(seq)), str(int(t_ms)), *values]), key)


def encode_motors(seq: int, left: float, right: float, key: bytes | None = None) -> bytes:
    """The line for a motor command; values are clipped to [-1, 1] (NaN is an error)."""
    for x in (left, right):
        if not math.isfinite(float(x)):
            raise ValueError(f"motor values must be finite, got {x}")
    lv = _value(min(1.0, max(-1.0, float(left))), -1.0, 1.0, "left")
    rv = _value(min(1.0, max(-1.0, float(right))), -1.0, 1.0, "right")
    return _line(f"M,{_seq(seq)},{lv},{rv}", key)


def encode_stop(key: bytes | None = None) -> bytes:
    """The STOP line: ``STOP*<CS>``."""
    return _line("STOP", key)


def encode_heartbeat(seq: int, key: bytes | None = None) -> bytes:
    """A heartbeat line ``H,<seq>*<CS>``."""
    return _line(f"H,{_seq(seq)}", key)


def encode_hello(key: bytes | None = None, version: int = PROTOCOL_VERSION) -> bytes:
    """The hello line ``V,<version>*<CS>``."""
    return _line(f"V,{int(version)}", key)


def _int(text: str, what: str) -> int:
    if not _UNSIGNED.match(text):
        raise ProtocolError(MALFORMED, f"{what} {text!r} is not an unsigned integer")
    return int(text)


def _seq_field(text: str) -> int:
    seq = _int(text, "sequence number")
    if seq >= SEQ_MODULUS:
        raise ProtocolError(OUT_OF_RANGE, f"sequence number {seq} is not below {SEQ_MODULUS}")
    return seq


def _float(text: str, low: float, high: float, what: str) -> float:
    if not _NUMBER.match(text):
        raise ProtocolError(MALFORMED, f"{what} {text!r} is not a decimal number")
    x = float(text)
    if not low <= x <= high:
        raise ProtocolError(OUT_OF_RANGE, f"{what} {text} is outside [{low:g}, {high:g}]")
    return x


def parse_line(line: bytes | str, key: bytes | None = None) -> Message:
    """Parse one line (with or without its newline) into a message, or raise ProtocolError.

    With a shared ``key`` the line must end in its HMAC tag (see :func:`tag`) rather than the
    XOR checksum; a line with a checksum, or a wrong tag, is a bad checksum.
    """
    if isinstance(line, str):
        try:
            data = line.encode("ascii")
        except UnicodeEncodeError:
            raise ProtocolError(MALFORMED, "the line is not ASCII") from None
    elif isinstance(line, bytes | bytearray | memoryview):
        data = bytes(line)
    else:
        raise ProtocolError(MALFORMED, f"a line must be bytes or str, not {type(line).__name__}")
    data = data.rstrip(b"\n").rstrip(b"\r")
    if len(data) > MAX_LINE:
        raise ProtocolError(MALFORMED, f"the line is longer than {MAX_LINE} bytes")
    if any(b < 0x20 or b > 0x7E for b in data):
        raise ProtocolError(MALFORMED, "the line holds bytes that are not printable ASCII")
    text = data.decode("ascii")
    star = text.rfind("*")
    if star < 0:
        raise ProtocolError(TRUNCATED, "no '*<checksum>' at the end of the line")
    payload, cs = text[:star], text[star + 1 :]
    if key is not None:
        if not _TAG.match(cs) or not hmac.compare_digest(cs, tag(key, payload)):
            raise ProtocolError(BAD_CHECKSUM, "the line does not carry the shared key's tag")
        return _message(payload)
    if len(cs) < 2 and all(c in "0123456789ABCDEFabcdef" for c in cs):
        raise ProtocolError(TRUNCATED, f"the checksum {cs!r} is cut short")
    if not _HEX2.match(cs):
        raise ProtocolError(MALFORMED, f"the checksum {cs!r} is not two hex digits")
    if int(cs, 16) != checksum(payload):
        raise ProtocolError(
            BAD_CHECKSUM, f"checksum {cs.upper()} != {checksum(payload):02X} computed"
        )
    return _message(payload)


def _message(payload: str) -> Message:
    """The message a checked payload holds, or ProtocolError."""
    fields = payload.split(",")
    kind = fields[0]
    if kind == "S":
        if len(fields) < 4:
            raise ProtocolError(MALFORMED, "a sensor frame needs S,<seq>,<t_ms>,<readings...>")
        seq, t_ms = _seq_field(fields[1]), _int(fields[2], "robot time")
        readings = tuple(_float(f, 0.0, 1.0, "reading") for f in fields[3:])
        return SensorFrame(seq, t_ms, readings)
    if kind == "M":
        if len(fields) != 4:
            raise ProtocolError(MALFORMED, "a motor command is M,<seq>,<left>,<right>")
        return MotorCommand(
            _seq_field(fields[1]),
            _float(fields[2], -1.0, 1.0, "left"),
            _float(fields[3], -1.0, 1.0, "right"),
        )
    if kind == "STOP":
        if len(fields) != 1:
            raise ProtocolError(MALFORMED, "STOP takes no fields")
        return Stop()
    if kind == "H":
        if len(fields) != 2:
            raise ProtocolError(MALFORMED, "a heartbeat is H,<seq>")
        return Heartbeat(_seq_field(fields[1]))
    if kind == "V":
        if len(fields) != 2 or len(fields[1]) > 5:
            raise ProtocolError(MALFORMED, "a hello is V,<version>")
        return Hello(_int(fields[1], "protocol version"))
    raise ProtocolError(UNKNOWN_TYPE, f"unknown message type {kind[:16]!r}")


def seq_newer(seq: int, last: int) -> bool:
    """Whether seq comes after last, for 16-bit counters that wrap (RFC 1982 style)."""
    diff = (seq - last) % SEQ_MODULUS
    return 0 < diff < SEQ_MODULUS // 2


@dataclass
class FrameTracker:
    """Accepts sensor frames only with increasing sequence numbers and counts what it rejects.

    Attributes:
        n_readings: if given, frames with another number of readings are malformed.
        last: the sequence number of the last accepted frame (None before the first).
        accepted: how many frames were accepted.
        ignored: valid lines that are not sensor frames (a heartbeat from the robot).
        rejected: counts by reason (the constants in REASONS).
        board_version: the protocol version the board said (None before its hello); while it
            is not PROTOCOL_VERSION every frame is rejected (VERSION).
    """

    n_readings: int | None = None
    key: bytes | None = field(default=None, repr=False)
    last: int | None = None
    accepted: int = 0
    ignored: int = 0
    rejected: dict[str, int] = field(default_factory=lambda: dict.fromkeys(REASONS, 0))
    board_version: int | None = None

    def offer_line(self, line: bytes | str) -> SensorFrame | None:
        """Parse a line; the frame if it is accepted, else None (and the rejection counted)."""
        try:
            msg = parse_line(line, self.key)
        except ProtocolError as exc:
            self.rejected[exc.reason] += 1
            return None
        if isinstance(msg, Hello):
            self.board_version = msg.version
            return None
        if not isinstance(msg, SensorFrame):
            self.ignored += 1
            return None
        return msg if self.offer(msg) else None

    def offer(self, frame: SensorFrame) -> bool:
        """Accept or reject a parsed frame."""
        if self.board_version not in (None, PROTOCOL_VERSION):
            self.rejected[VERSION] += 1
            return False
        if self.n_readings is not None and len(frame.readings) != self.n_readings:
            self.rejected[MALFORMED] += 1
            return False
        if self.last is not None:
            if frame.seq == self.last:
                self.rejected[DUPLICATE] += 1
                return False
            if not seq_newer(frame.seq, self.last):
                self.rejected[OUT_OF_ORDER] += 1
                return False
        self.last = frame.seq
        self.accepted += 1
        return True

    def reset(self) -> None:
        """Forget the last sequence number (the robot may have restarted while quiet)."""
        self.last = None

    @property
    def total_rejected(self) -> int:
        """All rejections together."""
        return sum(self.rejected.values())


def split_lines(buffer: bytearray) -> Sequence[bytes]:
    """Remove and return the complete lines at the front of buffer (without their newlines).

    A run of more than MAX_LINE bytes with no newline is cut off and returned as one line, so
    that it is rejected as malformed and the buffer cannot grow without bound.
    """
    lines = []
    while True:
        end = buffer.find(b"\n")
        if end < 0:
            if len(buffer) > MAX_LINE:
                lines.append(bytes(buffer))
                buffer.clear()
            return lines
        lines.append(bytes(buffer[:end]))
        del buffer[: end + 1]
