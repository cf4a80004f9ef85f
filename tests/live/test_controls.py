"""The live window's key and joystick table: defaults, files, validation, help; and the graded
drive (held keys and the stick as wheel targets) against a hand-written reference."""

import math
import textwrap

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from huntgather.config import ConfigError
from huntgather.live.controls import (
    ACTION_LABELS,
    COMMAND_LABELS,
    DRIVE_KEYS,
    MODE_KEYS,
    Bindings,
    JoystickBindings,
    command_from_keys,
    default_bindings,
    load_bindings,
)
from huntgather.live.graded import DriveInput, GradedKeys, stick_axes, wheels_from_axes
from huntgather.live.help_card import help_lines, teaching_tips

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
    assert (joy.dead_zone, joy.forward_axis, joy.turn_axis) == (0.1, 1, 0)
    assert B.keys == "graded"
    assert B.mode["n"] == "new-round" and B.mode["u"] == B.mode["backspace"] == "undo"
    assert B.mode["f12"] == "screenshot" and B.mode["e"] == "view"
    assert B.mode["g"] == "keys"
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
    assert b.keys == "graded"


def test_the_keys_scheme_comes_from_the_file(tmp_path):
    assert load_bindings(write(tmp_path, "keys: plain\n")).keys == "plain"
    with pytest.raises(ConfigError) as info:
        load_bindings(write(tmp_path, "keys: gradd\n"))
    assert info.value.field == "keys" and "did you mean 'graded'?" in info.value.problem


@pytest.mark.parametrize(
    ("text", "field", "words"),
    [
        ("drvie: {}\n", "", "unknown key 'drvie' (did you mean 'drive'?)"),
        ("drive: {i: forwrd}\n", "drive.i", "unknown command 'forwrd' (did you mean 'forward'?)"),
        ("mode: {m: pase}\n", "mode.m", "unknown action 'pase' (did you mean 'pause'?)"),
        ("joystick: {deadzone: 0.2}\n", "joystick", "did you mean 'dead_zone'?"),
        (
            "joystick: {dead_zone: 1.5}\n",
            "joystick.dead_zone",
            "expected a finite number >= 0 and <= 0.99, got 1.5",
        ),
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


def test_key_names_are_pygame_s():
    """KEY_NAMES (checked without pygame) is what pygame.key.name gives, lower-cased, for every
    key longer than one character; and the window can look each one up."""
    pygame = pytest.importorskip("pygame")
    from huntgather.live.controls import KEY_NAMES

    pygame.init()
    try:
        codes = [getattr(pygame, name) for name in dir(pygame) if name.startswith("K_")]
        names = {pygame.key.name(code).lower() for code in codes}
        assert {name for name in names if len(name) > 1} == KEY_NAMES
        for name in KEY_NAMES:
            pygame.key.key_code(name)
    finally:
        pygame.quit()


def test_every_default_key_is_a_known_name(tmp_path):
    text = "".join(f"'{k}': {v}\n" for k, v in MODE_KEYS.items())
    assert load_bindings(write(tmp_path, "mode:\n" + textwrap.indent(text, "  "))).mode == MODE_KEYS
    keys = "drive: {'[8]': forward, 'ö': left, F5: right}\nmode: {ctrl+s: save, 'Ctrl+[0]': quit}\n"
    b = load_bindings(write(tmp_path, keys))
    assert b.drive["[8]"] == "forward" and b.drive["ö"] == "left" and b.drive["f5"] == "right"
    assert b.mode["ctrl+s"] == "save" and b.mode["ctrl+[0]"] == "quit"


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


# --------------------------------------------------------------------------- graded driving
class ReferenceGradedKeys:
    """The frozen scheme the scripted people were written against, restated by hand."""

    def __init__(self):
        self.s, self.d = 0.0, 0.0

    @staticmethod
    def toward(v, goal, rate, dt):
        return min(goal, v + rate * dt) if v < goal else max(goal, v - rate * dt)

    def update(self, held, dt):
        if "space" in held:
            self.s = self.toward(self.s, 0.0, 4.0, dt)
            self.d = self.toward(self.d, 0.0, 4.0, dt)
        else:
            up, down = "up" in held, "down" in held
            if up and not down:
                self.s = self.toward(self.s, 1.0, 1.0, dt)
            elif down and not up:
                self.s = self.toward(self.s, -0.5, 1.5, dt)
            else:
                self.s = self.toward(self.s, 0.0, 0.5, dt)
            left, right = "left" in held, "right" in held
            if left and not right:
                self.d = self.toward(self.d, 1.0, 3.0, dt)
            elif right and not left:
                self.d = self.toward(self.d, -1.0, 3.0, dt)
            else:
                self.d = self.toward(self.d, 0.0, 4.0, dt)
        s, d = self.s, self.d
        return (min(1.0, max(-1.0, s - 0.5 * d)), min(1.0, max(-1.0, s + 0.5 * d)))


KEYS = ("up", "down", "left", "right", "space")
held_sets = st.frozensets(st.sampled_from(KEYS))


@given(st.lists(st.tuples(held_sets, st.floats(0.0, 0.1)), max_size=300))
def test_graded_keys_follow_the_reference_exactly(frames):
    ours, ref = GradedKeys(), ReferenceGradedKeys()
    for held, dt in frames:
        got = ours.update(held, dt)
        assert tuple(got) == ref.update(held, dt)  # bit for bit
        assert -0.5 <= ours.speed <= 1.0 and -1.0 <= ours.turn <= 1.0


def test_graded_keys_ramp_at_the_frozen_rates():
    keys = GradedKeys()
    for _ in range(30):  # 0.5 s of Up at 60 frames/s: s = 0.5
        keys.update({"up"}, 1 / 60)
    assert keys.speed == pytest.approx(0.5)
    left, right = keys.update({"up", "left"}, 0.1)  # d = 0.3, s = 0.6
    assert (left, right) == pytest.approx((0.6 - 0.15, 0.6 + 0.15))
    keys.update({"space", "up"}, 0.1)  # the brake overrides: s 0.6 -> 0.2, d 0.3 -> 0
    assert (keys.speed, keys.turn) == pytest.approx((0.2, 0.0))


def reference_stick(x, y, dead=0.1):
    r = math.hypot(x, y)
    if r <= dead:
        return None
    f = (r - dead) / (1 - dead) / r
    fwd, turn = -y * f, -x * f
    return (min(1.0, max(-1.0, fwd - 0.5 * turn)), min(1.0, max(-1.0, fwd + 0.5 * turn)))


@given(st.floats(-1, 1), st.floats(-1, 1))
def test_the_stick_is_an_arcade_drive_with_a_radial_dead_zone(x, y):
    got = wheels_from_axes(x, y, 0.1)
    want = reference_stick(x, y)
    assert (got is None) == (want is None)
    if want is not None:
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_stick_directions_and_the_dead_zone():
    np.testing.assert_allclose(wheels_from_axes(0.0, -1.0, 0.1), [1.0, 1.0])  # up: forward
    left, right = wheels_from_axes(-1.0, 0.0, 0.1)  # left on the stick turns left
    assert right > left and (left, right) == pytest.approx((-0.5, 0.5))
    assert wheels_from_axes(0.07, -0.07, 0.1) is None  # radial: |(x, y)| = 0.099
    np.testing.assert_allclose(wheels_from_axes(0.0, -0.55, 0.1), [0.5, 0.5])  # rescaled
    wide = Bindings(joystick=JoystickBindings(dead_zone=0.6))
    assert DriveInput(wide).update((), 0.016, (0.0, -0.5)) is None
    assert DriveInput(B).update((), 0.016, (0.0, -0.5)) is not None


@pytest.mark.parametrize("axes", [(math.nan, 0.0), (0.0, math.inf), (1.7, 0.0), ("x", 0.2)])
def test_a_stick_reading_nan_or_out_of_range_is_centred_and_flagged(axes):
    assert stick_axes(*axes) is None
    drive = DriveInput(B)
    assert drive.update((), 0.016, axes) is None
    assert drive.stick_fault


def test_drive_input_graded_plain_and_idle():
    drive = DriveInput(B)
    assert drive.scheme == "graded"
    assert drive.update((), 0.016) is None  # nothing held, standing still: nothing asked
    out = drive.update({"w"}, 0.5)  # bound drive keys count, by their command
    np.testing.assert_allclose(out, [0.5, 0.5])
    np.testing.assert_array_equal(drive.wheels, out)
    assert drive.update((), 0.5) is not None  # coasting down: still asked
    assert drive.update((), 1.0) is None  # eased back to 0
    # the keyboard wins over the stick
    np.testing.assert_allclose(drive.update({"space"}, 0.1, (0.0, -1.0)), [0.0, 0.0])
    assert drive.toggle() == "plain"
    assert drive.update({"up", "left"}, 0.1, (0.0, -1.0)) == "left"
    assert drive.wheels is None
    assert drive.update((), 0.1, (0.0, -1.0)) is not None  # the stick stays graded
    assert drive.toggle() == "graded" and drive.keys.speed == 0.0
    assert DriveInput(B, "plain").scheme == "plain"
    with pytest.raises(ValueError, match="unknown keys"):
        DriveInput(B, "analog")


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
    assert any("dead zone 0.1" in line for line in lines)
    for action in ("new-round", "undo", "screenshot", "view", "keys"):
        assert ACTION_LABELS[action] in "\n".join(lines)
    assert "U/Backspace undo the last 3 s of teaching" in lines
    assert "F12 save a screenshot (PNG)" in lines


def test_teaching_tips_name_the_bound_keys(tmp_path):
    text = " ".join(" ".join(line.split()) for line in teaching_tips(B))
    for words in ("stop on it (hold Space)", "Press N", "U/Backspace", "Shift", "E:"):
        assert words in text
    other = load_bindings(write(tmp_path, "mode: {r: new-round, n: null}\n"))
    assert "Press R" in " ".join(teaching_tips(other))


def test_a_stick_let_go_means_stop_for_a_while_then_nothing():
    from huntgather.live.graded import STICK_STOP, DriveInput

    drive = DriveInput(default_bindings())
    assert drive.update((), 0.016, (0.0, 0.0)) is None  # never pushed: nothing
    assert drive.update((), 0.016, (0.0, -1.0)) is not None
    stop = drive.update((), 0.016, (0.0, 0.0))
    np.testing.assert_array_equal(stop, [0.0, 0.0])  # let go: stop, and it is learned
    t = 0.016
    while t < STICK_STOP - 0.1:
        assert drive.update((), 0.1, (0.02, 0.0)) is not None
        t += 0.1
    assert drive.update((), 0.2, (0.0, 0.0)) is None  # left alone: idle, nothing learned
