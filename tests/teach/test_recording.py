"""Tests for the teaching-session recording format (huntgather.teach.recording)."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from huntgather import __version__
from huntgather.teach.recording import (
    FORMAT,
    SCHEMA_VERSION,
    Recording,
    RecordingError,
    RecordingWriter,
    _plain,
    load_recording,
    make_header,
)

INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]


def header(**overrides: Any) -> dict[str, Any]:
    """A header for two linear units over the four standard inputs."""
    base = make_header(
        rule="widrow-hoff",
        eta=0.05,
        inputs=INPUTS,
        units="linear",
        initial_weights=np.zeros((2, 4)),
        initial_bias=np.ones(2),
        mask=np.ones((2, 4), dtype=bool),
        seed=7,
        notes={"teacher": "test"},
    )
    base.update(overrides)
    return base


def sample(rng: np.random.Generator, i: int | None = None) -> dict[str, Any]:
    """A random, well-formed sample (numpy values, as a trainer would pass them)."""
    s: dict[str, Any] = {
        "t": float(rng.random() * 100),
        "pose": rng.normal(size=3),
        "x": rng.random(4),
        "command": str(rng.choice(["forward", "left", "right", "stop"])),
        "zeta": rng.normal(size=2),
        "v": rng.normal(size=2),
        "w": rng.normal(size=(2, 4)),
        "b": rng.normal(size=2),
    }
    if i is not None:
        s["i"] = i
    return s


def write_samples(path: Path, n: int, seed: int = 0) -> list[dict[str, Any]]:
    rng = np.random.default_rng(seed)
    samples = [sample(rng) for _ in range(n)]
    with RecordingWriter(path, header()) as writer:
        for k, s in enumerate(samples):
            if k % 10 == 0:
                s["tag"] = "retrain"
            writer.write(s)
    return samples


def test_round_trip_is_exact(tmp_path: Path) -> None:
    path = tmp_path / "session.jsonl"
    samples = write_samples(path, 100)
    rec = load_recording(path)
    assert isinstance(rec, Recording)
    assert rec.complete and len(rec) == 100
    assert rec.header["format"] == FORMAT and rec.header["schema_version"] == SCHEMA_VERSION
    assert rec.header["huntgather_version"] == __version__
    assert rec.header["inputs"] == INPUTS and rec.header["seed"] == 7
    assert rec.header["mask"] == [[True] * 4] * 2
    for key in ("pose", "x", "zeta", "v", "w", "b"):
        expected = np.array([s[key] for s in samples])
        assert getattr(rec, key).shape == expected.shape
        assert np.array_equal(getattr(rec, key), expected), key
    assert np.array_equal(rec.t, [s["t"] for s in samples])
    assert rec.command == [s["command"] for s in samples]
    assert rec.tag[0] == "retrain" and rec.tag[1] is None
    w0, b0 = rec.weights_at(0)
    assert np.array_equal(w0, np.zeros((2, 4))) and np.array_equal(b0, np.ones(2))
    w, b = rec.weights_at(37)
    assert np.array_equal(w, samples[36]["w"]) and np.array_equal(b, samples[36]["b"])
    with pytest.raises(IndexError):
        rec.weights_at(101)


def test_every_line_is_json_with_header_first(tmp_path: Path) -> None:
    path = tmp_path / "session.jsonl"
    write_samples(path, 3)
    lines = path.read_text(encoding="utf-8").splitlines()
    assert len(lines) == 4
    head = json.loads(lines[0])
    assert head["created"] and head["world"] is None and head["rule"] == "widrow-hoff"
    assert [json.loads(line)["i"] for line in lines[1:]] == [0, 1, 2]


def test_empty_recording_loads(tmp_path: Path) -> None:
    path = tmp_path / "session.jsonl"
    RecordingWriter(path, header()).close()
    rec = load_recording(path)
    assert len(rec) == 0 and rec.complete and rec.w.shape == (0, 2, 4)


CHILD = """
import sys
import numpy as np
from huntgather.teach.recording import RecordingWriter, make_header
head = make_header(rule="widrow-hoff", eta=0.1, inputs=["a", "b", "c", "d"], units="linear",
                   initial_weights=np.zeros((2, 4)), initial_bias=np.zeros(2))
rng = np.random.default_rng(0)
writer = RecordingWriter(sys.argv[1], head)
n = 0
while True:
    writer.write({"t": n * 0.1, "pose": rng.normal(size=3), "x": rng.random(4), "command": "left",
                  "zeta": rng.normal(size=2), "v": rng.normal(size=2),
                  "w": rng.normal(size=(2, 4)), "b": rng.normal(size=2)})
    n += 1
    print(n, flush=True)
"""


def test_killed_writer_loses_nothing_flushed(tmp_path: Path) -> None:
    path = tmp_path / "killed.jsonl"
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    written = 0
    try:
        assert child.stdout is not None
        deadline = time.monotonic() + 30
        while written < 200 and time.monotonic() < deadline:
            line = child.stdout.readline()
            if not line:
                break
            written = int(line)
    finally:
        child.send_signal(signal.SIGKILL)
        _, err = child.communicate()
    assert written >= 200, err
    rec = load_recording(path)
    assert len(rec) >= written
    assert rec.w.shape == (len(rec), 2, 4) and np.all(np.isfinite(rec.w))
    assert rec.command == ["left"] * len(rec)
    assert np.allclose(rec.t, np.arange(len(rec)) * 0.1)


def test_cut_off_tail_is_dropped(tmp_path: Path) -> None:
    path = tmp_path / "cut.jsonl"
    write_samples(path, 5)
    last = path.read_text(encoding="utf-8").splitlines()[-1]
    with path.open("a", encoding="utf-8") as f:
        f.write(last.replace('"i":4', '"i":5')[: len(last) // 2])
    rec = load_recording(path)
    assert not rec.complete and len(rec) == 5


def test_terminated_final_line_without_newline_is_kept(tmp_path: Path) -> None:
    path = tmp_path / "nonl.jsonl"
    write_samples(path, 5)
    path.write_text(path.read_text(encoding="utf-8").rstrip("\n"), encoding="utf-8")
    rec = load_recording(path)
    assert rec.complete and len(rec) == 5


def test_corrupted_middle_line_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.jsonl"
    write_samples(path, 5)
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    lines[3] = lines[3][:20] + "\n"
    path.write_text("".join(lines), encoding="utf-8")
    with pytest.raises(RecordingError, match=r"bad\.jsonl: line 4: not valid JSON$"):
        load_recording(path)


def test_inconsistent_middle_line_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.jsonl"
    write_samples(path, 5)
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    obj = json.loads(lines[2])
    obj["x"] = obj["x"][:3]
    lines[2] = json.dumps(obj) + "\n"
    path.write_text("".join(lines), encoding="utf-8")
    with pytest.raises(RecordingError, match=r"line 3: 'x' has width 3, expected width 4"):
        load_recording(path)


def test_missing_key_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.jsonl"
    write_samples(path, 2)
    with path.open("a", encoding="utf-8") as f:
        f.write('{"i": 2, "t": 1.0}\n')
    with pytest.raises(RecordingError, match=r"line 4: missing key 'pose'"):
        load_recording(path)


def test_schema_version_3_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "future.jsonl"
    path.write_text(json.dumps(header(schema_version=3)) + "\n", encoding="utf-8")
    with pytest.raises(
        RecordingError,
        match=r"schema_version 3 is not supported \(this huntgather reads versions 1 and 2\)",
    ):
        load_recording(path)


def test_schema_version_1_still_loads(tmp_path: Path) -> None:
    path = tmp_path / "old.jsonl"
    rng = np.random.default_rng(4)
    lines = [header(schema_version=1), *(sample(rng, i) for i in range(3))]
    path.write_text("".join(json.dumps(_plain(x)) + "\n" for x in lines), encoding="utf-8")
    rec = load_recording(path)
    assert len(rec) == 3 and rec.round == [0, 0, 0] and rec.wheels is None and rec.undone == 0


@pytest.mark.parametrize(
    "text",
    [
        "units: linear\ninputs: [a, b]\n",
        '{"some": "json"}\n',
        "[1, 2, 3]\n",
        '{"format": "other"}\n',
    ],
)
def test_not_a_recording(tmp_path: Path, text: str) -> None:
    path = tmp_path / "other.txt"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(RecordingError, match=r"other\.txt: not a huntgather teaching recording"):
        load_recording(path)


def test_empty_file_and_missing_path(tmp_path: Path) -> None:
    empty = tmp_path / "empty.jsonl"
    empty.write_text("", encoding="utf-8")
    with pytest.raises(RecordingError, match=r"empty\.jsonl: the file is empty"):
        load_recording(empty)
    with pytest.raises(RecordingError, match=r"nope\.jsonl: no such file"):
        load_recording(tmp_path / "nope.jsonl")


def test_wrong_width_on_write_is_value_error(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    with RecordingWriter(tmp_path / "w.jsonl", header()) as writer:
        bad = sample(rng)
        bad["zeta"] = np.zeros(3)
        with pytest.raises(ValueError, match=r"'zeta' has width 3, expected width 2"):
            writer.write(bad)
        bad = sample(rng)
        bad["w"] = np.zeros((2, 3))
        with pytest.raises(ValueError, match=r"'w' must be 2 x 4"):
            writer.write(bad)
        missing = sample(rng)
        del missing["command"]
        with pytest.raises(ValueError, match=r"missing key 'command'"):
            writer.write(missing)
        writer.write(sample(rng))
    assert len(load_recording(tmp_path / "w.jsonl")) == 1


def test_nan_is_refused_on_write(tmp_path: Path) -> None:
    rng = np.random.default_rng(2)
    with RecordingWriter(tmp_path / "n.jsonl", header()) as writer:
        bad = sample(rng)
        bad["t"] = float("nan")
        with pytest.raises(ValueError, match="'t'"):
            writer.write(bad)


def test_bad_header_on_write(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="'units'"):
        RecordingWriter(tmp_path / "h.jsonl", header(units="sigmoid"))
    assert not (tmp_path / "h.jsonl").exists()


def test_refuses_to_overwrite(tmp_path: Path) -> None:
    path = tmp_path / "session.jsonl"
    write_samples(path, 3)
    with pytest.raises(FileExistsError, match="overwrite=True"):
        RecordingWriter(path, header())
    assert len(load_recording(path)) == 3
    RecordingWriter(path, header(), overwrite=True).close()
    assert len(load_recording(path)) == 0
