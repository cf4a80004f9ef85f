"""Links to a real robot board: a serial port (pyserial) or UDP, both `RobotIO`.

Each only moves the bytes: it opens the port or socket, sends, receives and splits lines. What
they share (the reader thread that keeps the latest valid sensor frame, the ``M`` lines, the
`Watchdog` that stops the motors when the link goes quiet, the heartbeat) is `LineLink`, in
`huntgather.bridge.line_link`.
"""

from __future__ import annotations

import select
import socket
from collections.abc import Sequence

from huntgather.bridge.line_link import POLL, LineLink, check_periods
from huntgather.bridge.protocol import split_lines
from huntgather.config.limits import check_int

#: The largest datagram a board sends (bytes); larger ones are dropped and counted.
MAX_DATAGRAM = 4096


class SerialLink(LineLink):
    """A board on a serial port (or any pyserial URL, e.g. a pseudo-terminal's path)."""

    def __init__(
        self,
        port: str,
        baud: int = 115200,
        names: Sequence[str] | None = None,
        timeout: float = 0.3,
        heartbeat: float | None = None,
        key: bytes | None = None,
    ) -> None:
        try:
            import serial
        except ImportError:  # pragma: no cover - depends on the install
            raise ValueError(
                "the serial link needs pyserial: pip install 'huntgather[robot]'"
            ) from None
        check_int("baud", baud, "baud")
        check_periods(timeout, heartbeat)
        try:
            self.port = serial.serial_for_url(port, baudrate=baud, timeout=POLL, write_timeout=1.0)
        except (serial.SerialException, ValueError) as exc:
            raise OSError(f"cannot open serial port {port}: {exc}") from None
        self._buffer = bytearray()
        super().__init__(names, timeout, heartbeat, key)
        self._start()

    def _send(self, data: bytes) -> None:
        self.port.write(data)
        self.port.flush()

    def _receive(self, timeout: float) -> bytes | None:
        waiting = self.port.in_waiting
        return self.port.read(waiting or 1)

    def _lines(self, data: bytes) -> Sequence[bytes]:
        self._buffer.extend(data)
        return split_lines(self._buffer)

    def _release(self) -> None:
        self.port.close()


def _local_address_for(address: tuple[str, int]) -> str:
    """The local IP address the host would use to reach ``address`` (no datagram is sent)."""
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        probe.connect(address)
        return probe.getsockname()[0]
    finally:
        probe.close()


def parse_udp_address(text: str) -> tuple[str, int]:
    """HOST:PORT into (host, port); ValueError if malformed."""
    host, sep, port = text.rpartition(":")
    host = host.strip("[]")
    if not sep or not host or not port.isdigit():
        raise ValueError(f"--udp: expected HOST:PORT with a port in 1..65535, got {text!r}")
    return host, check_int("port", int(port), "--udp HOST:PORT")


class UdpLink(LineLink):
    """A board on UDP: frames arrive as datagrams of one or more lines.

    Commands go to (host, port). A heartbeat goes out every 0.2 s so that the board learns where to
    send.
    """

    def __init__(
        self,
        host: str,
        port: int,
        local_port: int = 0,
        names: Sequence[str] | None = None,
        timeout: float = 0.3,
        heartbeat: float | None = 0.2,
        key: bytes | None = None,
    ) -> None:
        check_int("port", port, "port")
        check_int("local_port", local_port, "local_port")
        check_periods(timeout, heartbeat)
        try:
            info = socket.getaddrinfo(host, port, socket.AF_INET, socket.SOCK_DGRAM)
        except OSError as exc:
            raise OSError(f"cannot resolve {host}:{port}: {exc}") from None
        ip, port_number = info[0][4][:2]  # AF_INET: (host, port)
        self.address = (str(ip), int(port_number))
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            # Bind to the interface that reaches the board, not 0.0.0.0, and connect, so the
            # kernel delivers only the board's datagrams; _receive checks the sender as well.
            self.sock.bind((_local_address_for(self.address), int(local_port)))
            self.sock.connect(self.address)
        except OSError as exc:
            self.sock.close()
            raise OSError(f"cannot bind UDP port {local_port}: {exc}") from None
        self.sock.setblocking(False)
        self.local_address = self.sock.getsockname()
        super().__init__(names, timeout, heartbeat, key)
        self._start()

    def _send(self, data: bytes) -> None:
        self.sock.sendto(data, self.address)

    def _receive(self, timeout: float) -> bytes | None:
        ready, _, _ = select.select([self.sock], [], [], timeout)
        if not ready:
            return None
        chunks = []
        while True:
            try:
                data, sender = self.sock.recvfrom(MAX_DATAGRAM + 1)
            except (BlockingIOError, InterruptedError):
                break
            except ConnectionRefusedError:  # an ICMP error from an earlier send
                continue
            if sender[:2] != self.address[:2]:
                self.dropped["foreign"] += 1
                continue
            if len(data) > MAX_DATAGRAM:
                self.dropped["oversize"] += 1
                continue
            chunks.append(data if data.endswith(b"\n") else data + b"\n")
        return b"".join(chunks)

    def _lines(self, data: bytes) -> Sequence[bytes]:
        return [line for line in data.split(b"\n")[:-1]]

    def _release(self) -> None:
        self.sock.close()
