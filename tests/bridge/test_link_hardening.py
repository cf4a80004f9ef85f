"""The UDP link accepts only its board: bound to the board's interface, foreign and oversize
datagrams dropped and counted, and STOP repeated (without heartbeats) while stopped."""

from __future__ import annotations

import socket
import time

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
