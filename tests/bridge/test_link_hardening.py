"""The UDP link accepts only its board: bound to the board's interface, foreign and oversize
datagrams dropped and counted, and STOP repeated (without heartbeats) while stopped."""

from __future__ import annotations

import socket
import time

import pytest

from bridge.test_links import NAMES, READINGS, UdpRobot, wait_for
from huntgather.bridge import UdpLink
from huntgather.bridge.links import MAX_DATAGRAM
from huntgather.bridge.protocol import Heartbeat, Stop, encode_frame


def _pair() -> tuple[UdpRobot, UdpLink]:
    robot = UdpRobot().start()
    return robot, UdpLink("127.0.0.1", robot.port, names=NAMES)


def test_the_link_binds_to_the_board_s_interface_not_every_one() -> None:
    robot, link = _pair()
    try:
        assert link.local_address[0] == "127.0.0.1"
    finally:
        link.close()
        robot.close()


def test_frames_from_another_sender_do_not_reach_the_motors() -> None:
    robot, link = _pair()
    intruder = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    intruder.bind(("127.0.0.1", 0))
    try:
        robot.send(encode_frame(1, 100, READINGS))
        assert wait_for(lambda: link.read_frame() is not None)
        for seq in range(500, 510):  # numbered ahead, as if to take over
            intruder.sendto(encode_frame(seq, 0, (0.9, 0.9, 0.9, 0.9)), link.local_address)
        robot.send(encode_frame(2, 200, READINGS))
        assert wait_for(lambda: link.read_frame().seq == 2)
        assert link.read_frame().readings == READINGS
        assert link.tracker.accepted == 2
    finally:
        intruder.close()
        link.close()
        robot.close()


def test_oversize_datagrams_are_dropped_and_counted() -> None:
    robot, link = _pair()
    try:
        robot.send(encode_frame(1, 100, READINGS))
        assert wait_for(lambda: link.read_frame() is not None)
        robot.send(b"S," + b"0" * MAX_DATAGRAM + b"\n")
        robot.send(encode_frame(2, 200, READINGS))
        assert wait_for(lambda: link.read_frame().seq == 2)
        assert link.stats()["dropped"] == {"foreign": 0, "oversize": 1}
        assert link.tracker.total_rejected == 0
    finally:
        link.close()
        robot.close()


def test_stop_is_repeated_and_heartbeats_pause_while_stopped() -> None:
    robot, link = _pair()
    try:
        robot.send(encode_frame(1, 100, READINGS))
        assert wait_for(lambda: link.stopped, 2.0)  # no more frames: the watchdog trips
        first_stop = robot.messages(Stop)[0][0] if wait_for(lambda: robot.messages(Stop)) else 0
        assert wait_for(lambda: len(robot.messages(Stop)) >= 3, 5.0)
        assert not robot.messages(Heartbeat, after=first_stop)
        robot.send(encode_frame(2, 200, READINGS))
        assert wait_for(lambda: not link.stopped)
        resumed = time.monotonic()
        assert wait_for(lambda: robot.messages(Heartbeat, after=resumed), 2.0)
    finally:
        link.close()
        robot.close()


# The protocol's version: the host says hello first and refuses a board of another version.


def test_hello_lines_round_trip_and_bad_ones_are_refused():
    from huntgather.bridge.protocol import (
        MALFORMED,
        PROTOCOL_VERSION,
        Hello,
        ProtocolError,
        checksum,
        encode_hello,
        parse_line,
    )

    assert encode_hello() == b"V,2*%02X\n" % (ord("V") ^ ord(",") ^ ord("2"))
    assert parse_line(encode_hello()) == Hello(PROTOCOL_VERSION)
    key = b"k" * 16
    assert parse_line(encode_hello(key, 7), key) == Hello(7)
    for payload in ("V", "V,", "V,-1", "V,1,2", "V,123456", "V,x"):
        with pytest.raises(ProtocolError) as caught:
            parse_line(f"{payload}*{checksum(payload):02X}")
        assert caught.value.reason == MALFORMED


def test_a_board_of_another_version_is_refused_in_one_line(cli):
    """The host says V,2 first; a board answering V,1 has its frames refused (counted), the
    motors stopped, and ``huntgather robot`` ends with one line and exit status 2."""
    from huntgather.bridge import UdpLink
    from huntgather.bridge.protocol import Hello, encode_frame, encode_hello

    robot = UdpRobot().start()
    link = UdpLink("127.0.0.1", robot.port, names=["a"])
    try:
        assert wait_for(lambda: robot.messages(Hello), 1.0)
        assert robot.messages()[0][1] == Hello(2)  # the host's first line
        robot.send(encode_frame(1, 0, [0.5]))
        assert wait_for(lambda: link.tracker.accepted == 1)  # no hello yet: taken
        robot.send(encode_hello(version=1))
        robot.send(encode_frame(2, 10, [0.5]))
        assert wait_for(lambda: link.tracker.rejected["version"] == 1)
        assert link.version_error.startswith("the robot board speaks protocol version 1, ")
        assert any(e.startswith("protocol: the robot board speaks") for e in link.events)
        with pytest.raises(ValueError, match="protocol version 1, this host version 2"):
            link.wait_hello(0.1)
    finally:
        link.close()
        robot.close()


def test_the_robot_command_refuses_a_board_of_another_version(cli):
    import threading

    from huntgather.bridge.protocol import Hello, encode_hello

    robot = UdpRobot().start()

    def answer() -> None:
        if wait_for(lambda: robot.messages(Hello), 2.0):
            robot.send(encode_hello(version=1))

    helper = threading.Thread(target=answer)
    helper.start()
    try:
        code, _, err = cli(["robot", "--udp", f"127.0.0.1:{robot.port}", "--seconds", "5"])
    finally:
        helper.join()
        robot.close()
    assert code == 2 and err.strip().splitlines() == [
        "error: the robot board speaks protocol version 1, this host version 2: update the "
        "board's firmware or huntgather (docs/protocol.md)"
    ], err
