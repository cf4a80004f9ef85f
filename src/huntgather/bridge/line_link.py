"""What the links to a real robot board share: the reader thread, the watchdog, the heartbeat.

`LineLink` is the base of the serial and the UDP link (`huntgather.bridge.links`), which only
move the bytes. A background thread reads lines, parses them (`FrameTracker`) and keeps the
latest valid sensor frame; bad lines are counted, never raised into the control loop.
`write_motors` sends ``M`` lines with increasing sequence numbers. A `Watchdog` stops the motors
(``STOP``) when no valid frame has arrived for its timeout, and motor commands are held back
until frames resume.
"""

from __future__ import annotations

import contextlib
import logging
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass

from huntgather.bridge.io import wall_sleep_until
from huntgather.bridge.protocol import (
    PROTOCOL_VERSION,
    SEQ_MODULUS,
    FrameTracker,
    SensorFrame,
    encode_heartbeat,
    encode_hello,
    encode_motors,
    encode_stop,
    version_mismatch,
)
from huntgather.config.limits import check

log = logging.getLogger("huntgather.bridge")

#: How often the reader thread wakes to check the watchdog, seconds.
POLL = 0.01
#: Seconds between repeated STOPs while the watchdog holds the motors (a link without heartbeat).
STOP_REPEAT = 0.2


@dataclass
class Watchdog:
    """Trips when no valid frame has been fed for `timeout` seconds.

    Attributes:
        timeout: seconds of quiet allowed.
        last_feed: clock time of the last valid frame (or of the start).
        tripped: whether the motors are stopped because the link is quiet.
    """

    timeout: float = 0.3
    last_feed: float = 0.0
    tripped: bool = False

    def feed(self, now: float) -> bool:
        """A valid frame arrived; True if this ends a quiet spell."""
        self.last_feed = now
        resumed, self.tripped = self.tripped, False
        return resumed

    def check(self, now: float) -> float | None:
        """The quiet time if the watchdog trips now, else None (it trips once per quiet spell)."""
        quiet = now - self.last_feed
        if not self.tripped and quiet >= self.timeout:
            self.tripped = True
            return quiet
        return None


def check_periods(timeout: float, heartbeat: float | None) -> None:
    """The watchdog's timeout and the heartbeat's period, by the limits table's link_period."""
    check("link_period", timeout, "watchdog timeout")
    if heartbeat is not None:
        check("link_period", heartbeat, "heartbeat")


class LineLink:
    """The shared machinery of a line-protocol link; subclasses move the bytes.

    Attributes:
        names: sensor names of the readings (None if unknown).
        tracker: frame acceptance and rejection counts.
        watchdog: the quiet-link rule.
        events: what the watchdog did, as text ("watchdog: link quiet for 0.31 s, motors
            stopped", "watchdog: frames resumed").
        sent: counts of lines sent by kind (M, STOP, H) and motor commands held back.
    """

    def __init__(
        self,
        names: Sequence[str] | None = None,
        timeout: float = 0.3,
        heartbeat: float | None = None,
        key: bytes | None = None,
    ) -> None:
        check_periods(timeout, heartbeat)
        self.names = None if names is None else list(names)
        self.key = key
        n_readings = None if self.names is None else len(self.names)
        self.tracker = FrameTracker(n_readings=n_readings, key=key)
        self.watchdog = Watchdog(timeout, self.clock())
        self.heartbeat = heartbeat
        self.events: list[str] = []
        self.sent = {"M": 0, "STOP": 0, "H": 0, "V": 0, "held_back": 0}
        #: Datagrams dropped unread: from another sender than the board, or over MAX_DATAGRAM.
        self.dropped = {"foreign": 0, "oversize": 0}
        self.read_errors = 0
        self._frame: SensorFrame | None = None
        self._seq = 0
        self._hb_seq = 0
        self._last_hb = float("-inf")
        self._lock = threading.Lock()
        self._send_lock = threading.Lock()
        self._stop = threading.Event()
        self._closed = False
        self._thread = threading.Thread(target=self._run, name=type(self).__name__, daemon=True)

    def _start(self) -> None:
        self.watchdog.last_feed = self.clock()
        self._send_counted(encode_hello(self.key), "V")  # the board answers with its own
        self._thread.start()

    @property
    def version_error(self) -> str | None:
        """The one line for a board that said another protocol version (None if it did not)."""
        board = self.tracker.board_version
        return None if board in (None, PROTOCOL_VERSION) else version_mismatch(board)

    def wait_hello(self, timeout: float = 0.5) -> int | None:
        """Wait up to timeout seconds for the board's hello; the version it said, or None.

        Raises:
            ValueError: the board speaks another version (``version_error``).
        """
        end = self.clock() + timeout
        while self.tracker.board_version is None and self.clock() < end:
            time.sleep(POLL)
        if self.version_error:
            raise ValueError(self.version_error)
        return self.tracker.board_version

    # ------------------------------------------------------------ transport
    def _send(self, data: bytes) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def _receive(self, timeout: float) -> bytes | None:  # pragma: no cover - abstract
        """Bytes that arrived within timeout (b"" or None if none)."""
        raise NotImplementedError

    def _release(self) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def _lines(self, data: bytes) -> Sequence[bytes]:  # pragma: no cover - abstract
        raise NotImplementedError

    # --------------------------------------------------------------- thread
    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                data = self._receive(POLL)
            except Exception as exc:  # a broken port must not kill the watchdog
                self.read_errors += 1
                log.debug("read error: %s", exc)
                data = None
                time.sleep(POLL)
            now = self.clock()
            for line in self._lines(data) if data else ():
                self._take(line, now)
            self._tick(now)

    def _take(self, line: bytes, now: float) -> None:
        with self._lock:
            known = self.tracker.board_version
            frame = self.tracker.offer_line(line)
            said = self.tracker.board_version
        if said != known and self.version_error:
            self._send_counted(encode_stop(self.key), "STOP")
            self._event(f"protocol: {self.version_error}; its frames are refused")
        with self._lock:
            if frame is None:
                return
            self._frame = frame
            resumed = self.watchdog.feed(now)
        if resumed:
            self._event("watchdog: frames resumed")

    def _tick(self, now: float) -> None:
        with self._lock:
            quiet = self.watchdog.check(now)
            if quiet is not None:
                # The robot may have restarted while quiet: accept its new numbering.
                self.tracker.reset()
        if quiet is not None:
            self._send_counted(encode_stop(self.key), "STOP")
            self._last_hb = now
            self._event(f"watchdog: link quiet for {quiet:.2f} s, motors stopped")
        period = STOP_REPEAT if self.heartbeat is None else self.heartbeat
        if now - self._last_hb < period:
            return
        if self.watchdog.tripped:
            # A STOP can be lost like any datagram: repeat it, and send no heartbeat (which a
            # board could take for a live host) until frames resume.
            self._last_hb = now
            self._send_counted(encode_stop(self.key), "STOP")
        elif self.heartbeat is not None:
            self._last_hb = now
            self._send_counted(encode_heartbeat(self._hb_seq, self.key), "H")
            self._hb_seq = (self._hb_seq + 1) % SEQ_MODULUS

    def _event(self, text: str) -> None:
        log.warning(text)  # first: once an event shows in events, its log record exists too
        self.events.append(text)

    def _send_counted(self, data: bytes, kind: str) -> None:
        try:
            with self._send_lock:
                self._send(data)
            self.sent[kind] += 1
        except Exception as exc:
            self.read_errors += 1
            log.debug("write error: %s", exc)

    # -------------------------------------------------------------- RobotIO
    def read_frame(self) -> SensorFrame | None:
        """The latest valid sensor frame (None before the first)."""
        with self._lock:
            return self._frame

    def write_motors(self, left: float, right: float) -> None:
        """Send an M line; held back (not sent) while the watchdog has the motors stopped."""
        if self._closed:
            raise ValueError("the link is closed")
        line = encode_motors(self._seq, left, right, self.key)
        with self._lock:
            stopped = self.watchdog.tripped
        if stopped:
            self.sent["held_back"] += 1
            return
        self._seq = (self._seq + 1) % SEQ_MODULUS
        self._send_counted(line, "M")

    def clock(self) -> float:
        """The host's monotonic clock, seconds."""
        return time.monotonic()

    def wait_until(self, t: float) -> None:
        """Sleep until clock() >= t."""
        wall_sleep_until(self.clock, t)

    @property
    def stopped(self) -> bool:
        """Whether the watchdog has the motors stopped."""
        return self.watchdog.tripped

    def stats(self) -> dict[str, object]:
        """Frames accepted, rejections by reason, lines sent, watchdog events."""
        return {
            "accepted": self.tracker.accepted,
            "rejected": {k: v for k, v in self.tracker.rejected.items() if v},
            "ignored": self.tracker.ignored,
            "sent": dict(self.sent),
            "dropped": dict(self.dropped),
            "events": list(self.events),
        }

    def close(self) -> None:
        """Stop the reader thread, send STOP and release the port (idempotent)."""
        if self._closed:
            return
        self._closed = True
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)
        self._send_counted(encode_stop(self.key), "STOP")
        with contextlib.suppress(Exception):
            self._release()

    def __enter__(self):
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
