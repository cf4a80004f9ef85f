"""Links against fake robots (threads) on a pseudo-terminal and on loopback UDP, the watchdog,
`drive_loop` against the simulator, and the ``huntgather robot`` command."""

from __future__ import annotations

import os
import select
import socket
import threading
import time
import tty

import numpy as np
import pytest

from huntgather import Network, Robot, load_controller, load_robot, load_world, run
from huntgather.bridge import (
    RobotIO,
    SerialLink,
    SimulatedIO,
    UdpLink,
    drive_loop,
    parse_udp_address,
    write_units,
)
from huntgather.bridge.line_link import Watchdog
from huntgather.bridge.protocol import (
    BAD_CHECKSUM,
    DUPLICATE,
    MALFORMED,
    OUT_OF_ORDER,
    OUT_OF_RANGE,
    TRUNCATED,
    UNKNOWN_TYPE,
    Heartbeat,
    MotorCommand,
    ProtocolError,
    Stop,
    checksum,
    encode_frame,
    parse_line,
)
from huntgather.cli import main

NAMES = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
READINGS = (0.1, 0.2, 0.3, 0.4)
#: Motors = (target_left, target_right): what a frame of READINGS must produce.
NET = Network("linear", NAMES, [[0, 0, 1, 0], [0, 0, 0, 1]], [0.0, 0.0], name="copy-targets")


def signed(payload: str) -> bytes:
    return f"{payload}*{checksum(payload):02X}\n".encode()


#: One line of every kind the link must reject, and the reason it must count.
BAD_LINES = [
    (b"S,50,0,0.100,0.200,0.300,0.400*00\n", BAD_CHECKSUM),
    (b"S,51,0,0.100,0.200,0.3\n", TRUNCATED),
    (signed("S,52,0,0.100,zzz,0.300,0.400"), MALFORMED),
    (signed("S,53,0,0.100,0.200"), MALFORMED),  # too few readings for this robot
    (signed("S,54,0,0.100,0.200,0.300,4.000"), OUT_OF_RANGE),
    (signed("Z,55"), UNKNOWN_TYPE),
    (encode_frame(5, 0, READINGS), OUT_OF_ORDER),  # older than the good frame 10
    (encode_frame(10, 0, READINGS), DUPLICATE),
]


def wait_for(predicate, timeout: float = 2.0) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.005)
    return predicate()


class FakeRobot:
    """A robot board in a thread: records every line it gets (with arrival time), sends lines."""

    def __init__(self) -> None:
        self.received: list[tuple[float, bytes]] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._buffer = bytearray()
        self._streaming: threading.Thread | None = None
        self.last_frame_sent = float("nan")

    def start(self) -> FakeRobot:
        self._thread.start()
        return self

    def _run(self) -> None:
        while not self._stop.is_set():
            data = self._read(0.005)
            if data:
                now = time.monotonic()
                self._buffer.extend(data)
                while b"\n" in self._buffer:
                    line, _, rest = self._buffer.partition(b"\n")
                    self._buffer = bytearray(rest)
                    self.received.append((now, bytes(line)))

    def messages(self, kind=None, after: float = float("-inf")):
        out = []
        for t, line in list(self.received):
            msg = parse_line(line)
            if t > after and (kind is None or isinstance(msg, kind)):
                out.append((t, msg))
        return out

    def stream(self, seconds: float, hz: float = 50.0, first_seq: int = 1) -> None:
        """Send good frames in a thread for `seconds`."""

        def go() -> None:
            seq, end = first_seq, time.monotonic() + seconds
            while time.monotonic() < end:
                self.send(encode_frame(seq, seq * 20, READINGS))
                self.last_frame_sent = time.monotonic()
                seq += 1
                time.sleep(1.0 / hz)

        self._streaming = threading.Thread(target=go, daemon=True)
        self._streaming.start()

    def join_stream(self) -> None:
        if self._streaming is not None:
            self._streaming.join(timeout=5.0)

    def close(self) -> None:
        self._stop.set()
        self.join_stream()
        self._thread.join(timeout=2.0)


class PtyRobot(FakeRobot):
    """The board at the master end of a pseudo-terminal; the link opens the slave's path."""

    def __init__(self) -> None:
        super().__init__()
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)
        self.path = os.ttyname(self.slave)

    def _read(self, timeout: float) -> bytes:
        ready, _, _ = select.select([self.master], [], [], timeout)
        if not ready:
            return b""
        try:
            return os.read(self.master, 4096)
        except OSError:
            return b""

    def send(self, data: bytes) -> None:
        os.write(self.master, data)

    def close(self) -> None:
        super().close()
        os.close(self.master)
        os.close(self.slave)


class UdpRobot(FakeRobot):
    """The board on a loopback UDP socket; it answers whoever last sent it a datagram."""

    def __init__(self) -> None:
        super().__init__()
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.port = self.sock.getsockname()[1]
        self.peer = None

    def _read(self, timeout: float) -> bytes:
        ready, _, _ = select.select([self.sock], [], [], timeout)
        if not ready:
            return b""
        data, self.peer = self.sock.recvfrom(4096)
        return data

    def send(self, data: bytes) -> None:
        assert wait_for(lambda: self.peer is not None, 1.0), "the host never said hello"
        self.sock.sendto(data, self.peer)

    def close(self) -> None:
        super().close()
        self.sock.close()


@pytest.fixture(params=["pty", "udp"])
def pair(request):
    """A fake robot and a link to it."""
    if request.param == "pty":
        robot = PtyRobot().start()
        link = SerialLink(robot.path, names=NAMES)
    else:
        robot = UdpRobot().start()
        link = UdpLink("127.0.0.1", robot.port, names=NAMES)
    yield robot, link
    link.close()
    robot.close()


def test_links_are_robot_io(pair):
    _, link = pair
    assert isinstance(link, RobotIO)


def test_frames_and_motor_commands_round_trip(pair):
    robot, link = pair
    for seq in (1, 2, 3):
        robot.send(encode_frame(seq, 100 * seq, READINGS))
    assert wait_for(lambda: link.read_frame() is not None and link.read_frame().seq == 3)
    frame = link.read_frame()
    assert (frame.t_ms, frame.readings) == (300, READINGS)
    link.write_motors(0.25, -0.5)
    write_units(link, NET, [1.0, -1.0])
    assert wait_for(lambda: len(robot.messages(MotorCommand)) == 2)
    cmds = [m for _, m in robot.messages(MotorCommand)]
    assert cmds == [MotorCommand(0, 0.25, -0.5), MotorCommand(1, 1.0, -1.0)]
    assert link.tracker.accepted == 3 and link.tracker.total_rejected == 0


def test_drive_loop_sends_the_network_s_motors_for_each_new_frame(pair):
    robot, link = pair
    robot.stream(0.6, hz=50)
    counters = drive_loop(link, NET, 0.5, rate_hz=20)
    robot.join_stream()
    assert wait_for(lambda: len(robot.messages(MotorCommand)) >= counters["commands"])
    cmds = [m for _, m in robot.messages(MotorCommand)]
    assert counters["commands"] == len(cmds) >= 7
    assert all((c.left, c.right) == (0.3, 0.4) for c in cmds)
    assert [c.seq for c in cmds] == list(range(len(cmds)))
    assert counters["ticks"] == 10 and counters["seconds"] >= 0.5
    assert link.tracker.total_rejected == 0


def test_bad_frames_are_counted_and_never_crash_the_loop_or_move_the_motors(pair):
    robot, link = pair

    def fake() -> None:
        time.sleep(0.05)
        robot.send(encode_frame(10, 0, READINGS))  # the one good frame
        time.sleep(0.05)
        for _ in range(3):
            for line, _ in BAD_LINES:
                robot.send(line)
                time.sleep(0.005)
        robot.send(b"\xff\xfe garbage \x00\n")

    sender = threading.Thread(target=fake, daemon=True)
    sender.start()
    counters = drive_loop(link, NET, 0.4, rate_hz=25)
    sender.join(timeout=2.0)
    time.sleep(0.05)
    cmds = robot.messages(MotorCommand)
    assert len(cmds) == 1 and counters["commands"] == 1 and counters["frames"] == 1
    assert link.read_frame().seq == 10
    rejected = link.tracker.rejected
    for reason in {r for _, r in BAD_LINES}:
        assert rejected[reason] >= 3, (reason, rejected)
    assert link._thread.is_alive()


def test_watchdog_stops_the_motors_within_half_a_second_of_quiet_and_says_so(pair, caplog):
    robot, link = pair
    robot.stream(0.3, hz=50)
    robot.join_stream()
    quiet_from = robot.last_frame_sent
    assert wait_for(lambda: robot.messages(Stop, after=quiet_from), 1.5)
    stop_at = robot.messages(Stop, after=quiet_from)[0][0]
    assert stop_at - quiet_from < 0.5
    assert link.stopped

    def stop_events():
        return [e for e in link.events if "motors stopped" in e]

    assert wait_for(stop_events, 1.0)  # noted just after the STOP line is sent
    events = stop_events()
    assert events[-1].startswith("watchdog: link quiet for ")
    assert float(events[-1].split()[4]) >= 0.3
    assert any("link quiet" in r.getMessage() for r in caplog.records)
    # While quiet, motor commands are held back; once frames resume they flow again.
    link.write_motors(0.5, 0.5)
    time.sleep(0.05)
    assert not robot.messages(MotorCommand) and link.sent["held_back"] == 1
    robot.send(encode_frame(1000, 0, READINGS))
    assert wait_for(lambda: not link.stopped)
    assert link.events[-1] == "watchdog: frames resumed"
    link.write_motors(0.5, 0.5)
    assert wait_for(lambda: len(robot.messages(MotorCommand)) == 1)


def test_close_sends_stop_and_joins_the_reader(pair):
    robot, link = pair
    robot.send(encode_frame(1, 0, READINGS))
    assert wait_for(lambda: link.read_frame() is not None)
    link.close()
    assert not link._thread.is_alive()
    assert wait_for(lambda: robot.messages(Stop))
    link.close()  # idempotent
    with pytest.raises(ValueError):
        link.write_motors(0.0, 0.0)


def test_udp_link_says_hello_so_the_board_knows_where_to_send():
    robot = UdpRobot().start()
    link = UdpLink("127.0.0.1", robot.port)
    try:
        assert wait_for(lambda: robot.messages(Heartbeat), 1.0)
        assert robot.peer == link.local_address
    finally:
        link.close()
        robot.close()


def test_watchdog_rule():
    dog = Watchdog(timeout=0.3, last_feed=10.0)
    assert dog.check(10.29) is None
    assert dog.check(10.31) == pytest.approx(0.31)
    assert dog.check(10.5) is None  # once per quiet spell
    assert dog.feed(10.6) is True and not dog.tripped
    assert dog.feed(10.7) is False


def test_opening_a_missing_port_is_an_os_error():
    with pytest.raises(OSError, match="cannot open serial port"):
        SerialLink("/dev/no-such-robot-port")


@pytest.mark.parametrize("text", ["localhost", "host:", ":9000", "h:0", "h:70000", "h:x"])
def test_malformed_udp_addresses(text):
    with pytest.raises(ValueError, match="HOST:PORT"):
        parse_udp_address(text)
    assert parse_udp_address("127.0.0.1:9000") == ("127.0.0.1", 9000)


# ------------------------------------------------------------------ the simulator as RobotIO
@pytest.fixture(scope="module")
def arena():
    return load_world({"arena": {"width": 4.0, "height": 4.0}, "targets": [{"x": 3.0, "y": 2.6}]})


def _poses(io: SimulatedIO) -> np.ndarray:
    return np.array(io.poses)


def test_simulated_io_is_robot_io(arena):
    io = SimulatedIO(arena, load_robot(), 0)
    assert isinstance(io, RobotIO)
    frame = io.read_frame()
    assert frame is io.read_frame() and len(frame.readings) == 4


def test_drive_loop_at_100_hz_reproduces_run_exactly(arena):
    robot, net = load_robot(), load_controller("paper-fig2")
    episode = run(arena, robot, net, 3.0, seed=4)
    io = SimulatedIO(arena, robot, 4)
    counters = drive_loop(io, net, 3.0, rate_hz=100)
    assert counters["ticks"] == counters["frames"] == 300
    assert counters["seconds"] == pytest.approx(3.0)
    assert np.abs(_poses(io) - episode.poses).max() <= 1e-9


def test_drive_loop_at_8_hz_matches_a_robot_whose_controller_runs_at_8_hz(arena):
    robot = Robot(load_robot().config.model_copy(update={"controller_rate_hz": 8.0}))
    net = load_controller("paper-fig2")
    episode = run(arena, robot, net, 3.0, seed=1)
    io = SimulatedIO(arena, robot, 1)
    counters = drive_loop(io, net, 3.0, rate_hz=8)
    assert counters["ticks"] == 24
    assert np.abs(_poses(io) - episode.poses).max() <= 1e-9


def test_drive_loop_at_8_hz_travels_the_way_run_does(arena):
    robot, net = load_robot(), load_controller("paper-fig2")
    episode = run(arena, robot, net, 2.0, seed=0)
    io = SimulatedIO(arena, robot, 0)
    drive_loop(io, net, 2.0, rate_hz=8)
    ours = _poses(io)[-1, :2] - _poses(io)[0, :2]
    theirs = episode.poses[-1, :2] - episode.poses[0, :2]
    assert np.linalg.norm(theirs) > 0.1
    cos = ours @ theirs / (np.linalg.norm(ours) * np.linalg.norm(theirs))
    assert cos > 0.95


def test_drive_loop_refuses_a_network_the_robot_cannot_feed(arena):
    io = SimulatedIO(arena, load_robot(), 0)
    bad = Network("linear", ["sonar"], [[1.0], [1.0]], [0.0, 0.0])
    with pytest.raises(ValueError, match="sonar"):
        drive_loop(io, bad, 1.0)
    with pytest.raises(ValueError):
        drive_loop(io, NET, 0.0)


# ----------------------------------------------------------------------------- the command
def _main(argv, capsys):
    with pytest.raises(SystemExit) as stop:
        main(argv)
    out, err = capsys.readouterr()
    return int(stop.value.code or 0), out, err


@pytest.mark.parametrize(
    "argv",
    [
        ["robot"],
        ["robot", "--port", "/dev/x", "--udp", "127.0.0.1:9"],
        ["robot", "--udp", "127.0.0.1"],
        ["robot", "--udp", "127.0.0.1:99999"],
        ["robot", "--port", "/dev/no-such-robot-port"],
        ["robot", "--udp", "127.0.0.1:9", "--seconds", "0"],
        ["robot", "--udp", "127.0.0.1:9", "--rate-hz", "-1"],
    ],
)
def test_robot_command_bad_arguments_are_one_line_exit_2(argv, capsys):
    code, _, err = _main(argv, capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ")


def test_robot_command_drives_a_fake_udp_robot(capsys):
    robot = UdpRobot().start()
    try:

        def feed() -> None:
            wait_for(lambda: robot.peer is not None, 2.0)
            robot.stream(0.5, hz=50)

        helper = threading.Thread(target=feed, daemon=True)
        helper.start()
        code, out, err = _main(
            ["robot", "--udp", f"127.0.0.1:{robot.port}", "--seconds", "0.4", "--rate-hz", "20"],
            capsys,
        )
        helper.join(timeout=2.0)
        # The host stops the motors as it leaves; the board's thread reads that datagram
        # after the command has returned, so give it the time to.
        stopped = wait_for(lambda: bool(robot.messages(Stop)), 2.0)
    finally:
        robot.close()
    assert code == 0, err
    assert "motor commands" in out and "frames accepted" in out
    cmds = robot.messages(MotorCommand)
    assert cmds and stopped
    for _, cmd in cmds:
        assert -1.0 <= cmd.left <= 1.0 and -1.0 <= cmd.right <= 1.0


def test_protocol_error_is_a_value_error():
    assert issubclass(ProtocolError, ValueError)


@pytest.mark.parametrize("seed", [-1, 2.5, 2**64])
def test_the_simulated_board_refuses_a_bad_seed_as_everything_else_does(seed):
    arena = load_world({"arena": {"width": 4.0, "height": 4.0}})
    with pytest.raises(ValueError, match=r"^seed: expected a whole number >= 0"):
        SimulatedIO(arena, load_robot(), seed)
