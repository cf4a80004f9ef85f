"""The line protocol: encoding, parsing, every kind of bad line, and the frame tracker."""

import contextlib

import pytest
from hypothesis import given
from hypothesis import strategies as st

from huntgather.bridge.protocol import (
    BAD_CHECKSUM,
    DUPLICATE,
    MALFORMED,
    OUT_OF_ORDER,
    OUT_OF_RANGE,
    TRUNCATED,
    UNKNOWN_TYPE,
    FrameTracker,
    Heartbeat,
    MotorCommand,
    ProtocolError,
    SensorFrame,
    Stop,
    checksum,
    encode_frame,
    encode_heartbeat,
    encode_motors,
    encode_stop,
    parse_line,
    seq_newer,
    split_lines,
)


def signed(payload: str) -> str:
    return f"{payload}*{checksum(payload):02X}"


def test_checksum_is_the_xor_of_the_bytes_before_the_star():
    assert checksum("STOP") == ord("S") ^ ord("T") ^ ord("O") ^ ord("P") == 0x18
    assert encode_stop() == b"STOP*18\n"
    assert encode_frame(7, 1250, [0.0, 0.5, 0.25, 1.0]) == b"S,7,1250,0.000,0.500,0.250,1.000*61\n"
    assert encode_motors(8, 0.25, -0.5) == b"M,8,0.250,-0.500*76\n"
    assert encode_heartbeat(3) == b"H,3*57\n"


def test_round_trips():
    frame = parse_line(encode_frame(65535, 99, [0.1234, 0.9996, 0.0]))
    assert frame == SensorFrame(65535, 99, (0.123, 1.0, 0.0))
    assert frame.time == pytest.approx(0.099)
    assert parse_line(encode_motors(3, -0.25, 0.5)) == MotorCommand(3, -0.25, 0.5)
    assert parse_line(encode_motors(70000, -3.0, 2.0)) == MotorCommand(70000 % 65536, -1.0, 1.0)
    assert parse_line(encode_motors(1, -0.0001, 0.0)) == MotorCommand(1, 0.0, 0.0)
    assert parse_line(encode_stop()) == Stop()
    assert parse_line(encode_heartbeat(12).decode()) == Heartbeat(12)
    assert parse_line(encode_stop().replace(b"\n", b"\r\n")) == Stop()


@given(
    st.integers(0, 65535),
    st.integers(0, 10**9),
    st.lists(st.floats(0.0, 1.0), min_size=1, max_size=8),
)
def test_frames_round_trip_to_three_decimals(seq, t_ms, readings):
    frame = parse_line(encode_frame(seq, t_ms, readings))
    assert (frame.seq, frame.t_ms) == (seq, t_ms)
    assert frame.readings == pytest.approx(readings, abs=5e-4)


@given(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0))
def test_motor_commands_round_trip(left, right):
    cmd = parse_line(encode_motors(5, left, right))
    assert (cmd.left, cmd.right) == pytest.approx((left, right), abs=5e-4)


def test_encoders_refuse_what_cannot_be_sent():
    with pytest.raises(ValueError):
        encode_frame(1, 0, [1.5])
    with pytest.raises(ValueError):
        encode_frame(1, 0, [])
    with pytest.raises(ValueError):
        encode_motors(1, float("nan"), 0.0)


BAD = [
    (signed("S,1,10,0.500,0.500")[:-1] + "0", BAD_CHECKSUM),  # one wrong checksum digit
    ("S,1,10,0.500,0.600*" + f"{checksum('S,1,10,0.500,0.500'):02X}", BAD_CHECKSUM),
    ("S,1,10,0.500,0.5", TRUNCATED),  # cut before the checksum
    (signed("S,1,10,0.500")[:-1], TRUNCATED),  # cut inside the checksum
    ("", TRUNCATED),
    (signed("S,1,10,0.500")[:-2], TRUNCATED),  # just the star left
    ("S,1,10,0.500*ZZ", MALFORMED),
    ("S,1,10,0.500*ABC", MALFORMED),
    (signed("S,1,10"), MALFORMED),  # no readings
    (signed("S,x,10,0.500"), MALFORMED),
    (signed("S,1,-10,0.500"), MALFORMED),
    (signed("S,1,10,nan"), MALFORMED),
    (signed("S,1,10,1e-3"), MALFORMED),
    (signed("S,1,10,,0.5"), MALFORMED),
    (signed("M,1,0.5"), MALFORMED),
    (signed("M,1,0.5,0.5,0.5"), MALFORMED),
    (signed("STOP,1"), MALFORMED),
    (signed("H"), MALFORMED),
    ("S,1,10,\x00.5*00", MALFORMED),
    (b"S,1,\xff,0.5*00", MALFORMED),
    ("S,1,10,0.5é*00", MALFORMED),
    ("S," + "0.5," * 200 + "*00", MALFORMED),
    (signed("S,1,10,1.001"), OUT_OF_RANGE),
    (signed("S,1,10,-0.100"), OUT_OF_RANGE),
    (signed("S,65536,10,0.500"), OUT_OF_RANGE),
    (signed("M,1,1.500,0.000"), OUT_OF_RANGE),
    (signed("M,1,0.000,-1.001"), OUT_OF_RANGE),
    (signed("X,1,2"), UNKNOWN_TYPE),
    (signed("s,1,10,0.500"), UNKNOWN_TYPE),
]


@pytest.mark.parametrize(("line", "reason"), BAD)
def test_every_kind_of_bad_line_is_rejected_with_its_reason(line, reason):
    with pytest.raises(ProtocolError) as info:
        parse_line(line)
    assert info.value.reason == reason


def test_a_line_of_another_type_is_malformed_not_a_crash():
    with pytest.raises(ProtocolError) as info:
        parse_line(12)  # type: ignore[arg-type]
    assert info.value.reason == MALFORMED


@given(st.binary(max_size=80))
def test_parse_line_raises_only_protocol_errors(data):
    with contextlib.suppress(ProtocolError):
        parse_line(data)


@given(st.text(alphabet="SMHTOP,.*0123456789ABCDEF-", max_size=40))
def test_parse_line_raises_only_protocol_errors_on_near_misses(text):
    with contextlib.suppress(ProtocolError):
        parse_line(text)


def test_sequence_order_wraps_at_2_16():
    assert seq_newer(1, 0) and not seq_newer(0, 1) and not seq_newer(5, 5)
    assert seq_newer(0, 65535) and seq_newer(3, 65530) and not seq_newer(65530, 3)


def test_tracker_accepts_increasing_frames_and_counts_rejections():
    tracker = FrameTracker(n_readings=2)
    lines = [
        encode_frame(10, 0, [0.1, 0.2]),  # accepted
        encode_frame(11, 10, [0.1, 0.2]),  # accepted
        encode_frame(11, 10, [0.1, 0.2]),  # duplicate
        encode_frame(9, 20, [0.1, 0.2]),  # out of order
        encode_frame(12, 30, [0.1]),  # wrong length: malformed
        b"S,13,40,0.100,0.2",  # truncated
        b"S,13,40,0.100,0.200*00",  # bad checksum
        signed("S,13,40,0.100,7.000").encode(),  # out of range
        signed("Q,1").encode(),  # unknown type
        encode_heartbeat(3),  # valid, not a frame
        encode_frame(13, 40, [0.3, 0.4]),  # accepted
    ]
    accepted = [f for f in map(tracker.offer_line, lines) if f is not None]
    assert [f.seq for f in accepted] == [10, 11, 13]
    assert accepted[-1].readings == (0.3, 0.4)
    assert tracker.accepted == 3 and tracker.ignored == 1
    assert tracker.rejected == {
        BAD_CHECKSUM: 1,
        TRUNCATED: 1,
        MALFORMED: 1,
        OUT_OF_RANGE: 1,
        UNKNOWN_TYPE: 1,
        OUT_OF_ORDER: 1,
        DUPLICATE: 1,
        "version": 0,
    }
    assert tracker.total_rejected == 7


def test_tracker_follows_the_wrap_and_resets():
    tracker = FrameTracker()
    for seq in (65534, 65535, 0, 1):
        assert tracker.offer(SensorFrame(seq, 0, (0.0,)))
    assert not tracker.offer(SensorFrame(65535, 0, (0.0,)))
    tracker.reset()
    assert tracker.offer(SensorFrame(40000, 0, (0.0,)))


def test_split_lines_keeps_the_partial_tail_and_bounds_the_buffer():
    buf = bytearray(b"STOP*18\nS,1,2")
    assert split_lines(buf) == [b"STOP*18"] and buf == bytearray(b"S,1,2")
    buf = bytearray(b"x" * 600)
    (line,) = split_lines(buf)
    assert not buf
    with pytest.raises(ProtocolError) as info:
        parse_line(line)
    assert info.value.reason == MALFORMED
