"""Signed lines (--key): the host against the board's reference implementation in
docs/protocol.md, which is extracted and run here as the oracle."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from bridge.test_links import NAMES, READINGS, UdpRobot, wait_for
from huntgather.bridge import UdpLink
from huntgather.bridge.protocol import (
    BAD_CHECKSUM,
    MotorCommand,
    ProtocolError,
    SensorFrame,
    Stop,
    encode_frame,
    encode_heartbeat,
    encode_motors,
    encode_stop,
    load_key,
    parse_line,
)
from huntgather.cli import main

KEY = b"a shared key of 32 bytes, kept.."
DOC = Path(__file__).resolve().parents[2] / "docs" / "protocol.md"


def _board() -> dict:
    text = DOC.read_text(encoding="utf-8")
    section = text[text.index("## Signed lines") :]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    namespace: dict = {}
    exec(compile(code, str(DOC), "exec"), namespace)  # the documented board side
    return namespace


BOARD = _board()


@pytest.mark.parametrize(
    "line",
    [
        encode_motors(7, 0.25, -0.5, KEY),
        encode_stop(KEY),
        encode_heartbeat(65535, KEY),
    ],
)
def test_the_board_accepts_the_host_s_signed_lines(line: bytes) -> None:
    payload = BOARD["board_check"](KEY, line)
    assert payload is not None and line == payload + b"*" + BOARD["board_tag"](KEY, payload) + b"\n"
    assert BOARD["board_check"](b"another key, also 32 bytes long.", line) is None
    tampered = line.replace(b"0.250", b"0.950").replace(b"STOP", b"STOQ").replace(b"H,", b"H,1")
    assert BOARD["board_check"](KEY, tampered) is None


def test_the_host_accepts_the_board_s_signed_frames_and_nothing_else() -> None:
    line = BOARD["board_sign"](KEY, b"S,7,700,0.100,0.200,0.300,0.400")
    assert parse_line(line, KEY) == SensorFrame(7, 700, READINGS)
    assert line == encode_frame(7, 700, READINGS, KEY)
    for bad in (
        encode_frame(7, 700, READINGS),  # the XOR checksum
        BOARD["board_sign"](b"another key, also 32 bytes long.", b"S,7,700,0.1"),
        line.replace(b"0.100", b"0.900"),
        line[:-5] + b"\n",
    ):
        with pytest.raises(ProtocolError) as caught:
            parse_line(bad, KEY)
        assert caught.value.reason == BAD_CHECKSUM
    assert parse_line(encode_motors(1, 1, -1, KEY), KEY) == MotorCommand(1, 1.0, -1.0)
    assert parse_line(encode_stop(KEY), KEY) == Stop()


def test_a_keyed_link_takes_only_signed_frames() -> None:
    robot = UdpRobot().start()
    link = UdpLink("127.0.0.1", robot.port, names=NAMES, key=KEY)
    try:
        robot.send(encode_frame(1, 100, READINGS))  # unsigned: refused
        robot.send(BOARD["board_sign"](KEY, b"S,2,200,0.100,0.200,0.300,0.400"))
        assert wait_for(lambda: link.read_frame() is not None)
        assert link.read_frame().seq == 2
        assert link.stats()["rejected"] == {BAD_CHECKSUM: 1}
        link.write_motors(0.5, 0.5)
        assert wait_for(lambda: any(line.startswith(b"M,") for _, line in list(robot.received)))
        sent = next(line for _, line in list(robot.received) if line.startswith(b"M,"))
        assert BOARD["board_check"](KEY, sent) == b"M,0,0.500,0.500"
    finally:
        link.close()
        robot.close()


def test_key_files(tmp_path: Path, capsys) -> None:
    good = tmp_path / "key"
    good.write_bytes(b"  " + KEY + b"\n")
    assert load_key(good) == KEY
    short = tmp_path / "short"
    short.write_bytes(b"0123456789abcde")
    with pytest.raises(ValueError, match="at least 16 bytes, got 15"):
        load_key(short)
    with pytest.raises(ValueError, match="no such file"):
        load_key(tmp_path / "missing")
    with pytest.raises(SystemExit) as stop:
        main(["robot", "--udp", "127.0.0.1:9", "--key", str(short)])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and err.count("\n") == 1 and "--key" in err
