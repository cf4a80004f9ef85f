"""The live window's key and joystick table: defaults, files, validation, help."""

import pytest

from huntgather.config import ConfigError
from huntgather.live.controls import (
    ACTION_LABELS,
    COMMAND_LABELS,
    DRIVE_KEYS,
    MODE_KEYS,
    Bindings,
    JoystickBindings,
    command_from_axes,
    command_from_keys,
    default_bindings,
    help_lines,
    load_bindings,
)

B = default_bindings()


def write(tmp_path, text):
    path = tmp_path / "keys.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_defaults():
    assert B.drive == DRIVE_KEYS and B.mode == MODE_KEYS
    assert B.drive["up"] == "forward" and B.drive["space"] == "stop"
    assert B.mode["left shift"] == "takeover" and B.mode["escape"] == "quit"
    joy = B.joystick
    assert (joy.dead_zone, joy.forward_axis, joy.turn_axis) == (0.3, 1, 0)
    assert joy.buttons == {0: "takeover", 1: "toggle-mode", 2: "pause", 3: "reset", 7: "quit"}
    B.drive["x"] = "forward"  # copies: changing one leaves the defaults alone
    assert "x" not in default_bindings().drive and "x" not in DRIVE_KEYS
    del B.drive["x"]


def test_a_file_merges_over_the_defaults(tmp_path):
    path = write(
        tmp_path,
        "drive: {i: forward, W: null, r: reverse}\n"
        "mode: {m: toggle-mode}\n"
        "joystick: {dead_zone: 0.1, buttons: {4: save, 7: null}}\n",
    )
    b = load_bindings(path)
    assert b.drive["i"] == "forward" and b.drive["up"] == "forward"
    assert "w" not in b.drive  # null unbinds; names are lower-cased like pygame's
    assert b.drive["r"] == "reverse" and "r" not in b.mode  # rebound from reset
    assert b.mode["m"] == "toggle-mode" and b.mode["q"] == "quit"
    assert b.joystick.dead_zone == 0.1 and b.joystick.forward_axis == 1
    assert b.joystick.buttons == {
        0: "takeover",
        1: "toggle-mode",
        2: "pause",
        3: "reset",
        4: "save",
    }
    assert load_bindings(write(tmp_path, "")) == default_bindings()


def test_the_example_file_loads():
    from pathlib import Path

    example = Path(__file__).parents[2] / "bindings.example.yaml"
    b = load_bindings(example)
    assert b.drive["i"] == "forward" and "s" not in b.drive


@pytest.mark.parametrize(
    ("text", "field", "words"),
    [
        ("drvie: {}\n", "", "unknown key 'drvie' (did you mean 'drive'?)"),
        ("drive: {i: forwrd}\n", "drive.i", "unknown command 'forwrd' (did you mean 'forward'?)"),
        ("mode: {m: pase}\n", "mode.m", "unknown action 'pase' (did you mean 'pause'?)"),
        ("joystick: {deadzone: 0.2}\n", "joystick", "did you mean 'dead_zone'?"),
        ("joystick: {dead_zone: 1.5}\n", "joystick.dead_zone", "expected a number >= 0 and < 1"),
        ("joystick: {buttons: {2: reste}}\n", "joystick.buttons.2", "did you mean 'reset'?"),
        ("joystick: {turn_axis: 1}\n", "joystick.turn_axis", "other than forward_axis"),
        ("drive: {z: forward}\nmode: {z: quit}\n", "mode.z", "also bound in drive"),
        ("drive: [up]\n", "drive", "expected a mapping"),
    ],
)
def test_bad_files_name_the_file_the_field_and_a_suggestion(tmp_path, text, field, words):
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as info:
        load_bindings(path)
    err = info.value
    assert err.source == str(path) and err.field == field
    assert words in err.problem
    assert str(err).startswith(str(path))


def test_a_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="no such file"):
        load_bindings(tmp_path / "nope.yaml")


@pytest.mark.parametrize(
    ("keys", "command"),
    [
        ([], None),
        (["x"], None),  # unbound keys are ignored
        (["up"], "forward"),
        (["w"], "forward"),
        (["s"], "reverse"),
        (["a"], "left"),
        (["right"], "right"),
        (["space"], "stop"),
        (["up", "left"], "left"),  # a turn wins over forward
        (["down", "right"], "right"),
        (["up", "left", "space"], "stop"),  # stop wins
        (["up", "w"], "forward"),
        (["left", "right"], None),  # opposites cancel
        (["up", "down"], None),
        (["left", "right", "up"], "forward"),
        (["up", "left shift"], "forward"),  # mode keys are not drive keys
    ],
)
def test_command_from_keys(keys, command):
    assert command_from_keys(keys, B) == command
    assert command_from_keys(set(keys), B) == command


@pytest.mark.parametrize(
    ("x", "y", "command"),
    [
        (0.0, 0.0, None),
        (0.29, -0.3, None),  # inside the dead zone
        (0.0, -0.9, "forward"),  # stick up is negative on gamepads
        (0.0, 0.9, "reverse"),
        (-0.8, 0.1, "left"),
        (0.8, -0.5, "right"),  # the larger deflection decides
        (0.4, -0.7, "forward"),
        (0.2, -0.31, "forward"),
    ],
)
def test_command_from_axes(x, y, command):
    assert command_from_axes(x, y, B) == command


def test_the_dead_zone_comes_from_the_bindings():
    wide = Bindings(joystick=JoystickBindings(dead_zone=0.6))
    assert command_from_axes(0.0, -0.5, wide) is None
    assert command_from_axes(0.0, -0.5, B) == "forward"


def test_help_mentions_every_bound_command_and_action(tmp_path):
    for b in (B, load_bindings(write(tmp_path, "mode: {m: toggle-mode}\n"))):
        text = "\n".join(help_lines(b))
        for command in set(b.drive.values()):
            assert COMMAND_LABELS[command] in text
        for action in set(b.mode.values()) | set(b.joystick.buttons.values()):
            assert ACTION_LABELS[action] in text
    lines = help_lines(B)
    assert "↑/W forward" in lines
    assert "Shift (hold) take over" in lines
    assert "Q/Esc quit" in lines
    assert any("dead zone 0.3" in line for line in lines)
