"""``huntgather check``: every shipped file passes, each kind is told apart, and a bad file of each
kind is one line naming the file, with exit status 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from huntgather.cli.check import check_file
from huntgather.files import shipped_dir

HEADER = {
    "format": "huntgather-teaching",
    "schema_version": 1,
    "rule": "widrow-hoff",
    "eta": 0.01,
    "inputs": ["a"],
    "units": "linear",
    "initial_weights": [[0.0], [0.0]],
    "initial_bias": [0.0, 0.0],
}


def _shipped() -> list[Path]:
    return [p for kind in ("worlds", "robots", "controllers") for p in shipped_dir(kind).glob("*")]


def test_every_shipped_file_passes_as_its_kind(cli) -> None:
    files = _shipped()
    code, out, err = cli(["check", *map(str, files)])
    assert code == 0 and not err
    lines = out.strip().splitlines()
    assert len(lines) == len(files)
    for path, line in zip(files, lines, strict=True):
        kind = {"worlds": "world", "robots": "robot", "controllers": "controller"}
        assert line == f"{path}: ok ({kind[path.parent.name]})"


@pytest.mark.parametrize(
    "name, text, kind",
    [
        ("b.yaml", "drive: {r: forward}\n", "bindings"),
        ("w.yaml", "arena: {width: 3, height: 3}\n", "world"),
        ("r.yaml", "wheel_base: 0.3\n", "robot"),
        ("r.jsonl", json.dumps(HEADER) + "\n", "recording"),
    ],
)
def test_kinds_are_told_by_the_file(tmp_path: Path, name: str, text: str, kind: str) -> None:
    path = tmp_path / name
    path.write_text(text)
    assert check_file(path) == kind


BAD_FILES = [
    ("c.yaml", "units: linear\nweights: [[.nan, 0, 0, 0], [0, 0, 0, 0]]\n", "weights[0][0]"),
    ("w.yaml", "arena: {width: 1.0e+308}\n", "arena.width"),
    ("r.yaml", "max_wheel_speed: 1.0e+300\n", "max_wheel_speed"),
    ("b.yaml", "drive: {r: forwrd}\n", "forwrd"),
    ("r.jsonl", json.dumps(HEADER) + '\n{"i": 0, "i": 0}\n', "duplicate key 'i'"),
    ("x.yaml", "colour: red\n", "cannot tell the kind"),
    ("e.yaml", "", "the file is empty"),
    ("k.yaml", "joystick: {forward_axis: 1000000}\n", "joystick.forward_axis"),
    ("m.yaml", "mode: {ctrl+spce: quit}\n", "did you mean 'space'?"),
    ("p.yaml", "random: {targets: 1, target_radius: 2}\n", "random.targets"),
]


@pytest.mark.parametrize("name, text, words", BAD_FILES)
def test_a_bad_file_is_one_line_naming_it(tmp_path: Path, cli, name, text, words) -> None:
    good = tmp_path / "good.yaml"
    good.write_text("arena: {width: 3, height: 3}\n")
    path = tmp_path / name
    path.write_text(text)
    code, out, err = cli(["check", str(good), str(path)])
    assert code == 2 and out.strip() == f"{good}: ok (world)"
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {path}") and words in lines[0]


def test_kind_can_be_given(tmp_path: Path, cli) -> None:
    path = tmp_path / "odd.yaml"
    path.write_text("name: plain\n")
    code, out, _ = cli(["check", "--kind", "robot", str(path)])
    assert code == 0 and out.strip() == f"{path}: ok (robot)"
    code, _, err = cli(["check", "--kind", "planet", str(path)])
    assert code == 2 and "--kind: expected one of" in err
