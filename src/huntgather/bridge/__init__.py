"""The hardware bridge: one controller loop for the simulator and for a real robot board.

`RobotIO` is what a loop needs from a robot; `SimulatedIO` implements it over the simulator,
`SerialLink` and `UdpLink` over the line protocol of `huntgather.bridge.protocol` (see
docs/protocol.md). `drive_loop` drives any of them with a network.
"""

from huntgather.bridge.io import RobotIO, SimulatedIO, drive_loop, write_units
from huntgather.bridge.line_link import Watchdog
from huntgather.bridge.links import SerialLink, UdpLink, parse_udp_address
from huntgather.bridge.protocol import (
    FrameTracker,
    Heartbeat,
    Message,
    MotorCommand,
    ProtocolError,
    SensorFrame,
    Stop,
    encode_frame,
    encode_heartbeat,
    encode_motors,
    encode_stop,
    parse_line,
)
from huntgather.bridge.teaching_loop import teach_loop

__all__ = [
    "FrameTracker",
    "Heartbeat",
    "Message",
    "MotorCommand",
    "ProtocolError",
    "RobotIO",
    "SensorFrame",
    "SerialLink",
    "SimulatedIO",
    "Stop",
    "UdpLink",
    "Watchdog",
    "drive_loop",
    "encode_frame",
    "encode_heartbeat",
    "encode_motors",
    "encode_stop",
    "parse_line",
    "parse_udp_address",
    "teach_loop",
    "write_units",
]
