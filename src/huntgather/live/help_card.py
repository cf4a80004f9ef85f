"""The help card of the live window (H): the keys and buttons bound, and how to teach.

Worked out from the bindings (`controls.Bindings`) as text lines, so that what the card says
always names the keys that are bound, and so that it can be tested without a display.
"""

from __future__ import annotations

import textwrap
from collections.abc import Mapping
from typing import Any

from huntgather.live.controls import ACTION_LABELS, COMMAND_LABELS, Bindings

__all__ = ["TIP_WIDTH", "help_lines", "key_label", "teaching_tips"]

#: How a key is shown where its name is not the label (the rest: upper case, or title case).
_SYMBOLS = {
    "up": "↑",
    "down": "↓",
    "left": "←",
    "right": "→",
    "space": "Space",
    "escape": "Esc",
    "return": "Enter",
    "left shift": "Shift",
    "right shift": "Shift",
    "left ctrl": "Ctrl",
    "right ctrl": "Ctrl",
    "left alt": "Alt",
    "right alt": "Alt",
    "tab": "Tab",
    "backspace": "Backspace",
}


def key_label(name: str) -> str:
    """How a pygame key name is shown to a person: "up" -> "↑", "w" -> "W", "f1" -> "F1"."""
    if name in _SYMBOLS:
        return _SYMBOLS[name]
    if len(name) <= 3:
        return name.upper()
    return name.title()


def _keys_of(table: Mapping[Any, str], value: str) -> str:
    labels: list[str] = []
    for key, bound in table.items():
        label = key_label(key) if isinstance(key, str) else str(key)
        if bound == value and label not in labels:
            labels.append(label)
    return "/".join(labels)


def help_lines(bindings: Bindings) -> list[str]:
    """Lines for the help overlay: every bound command and action with its keys and buttons."""
    lines = [f"keys at start: {bindings.keys} (graded: held keys ramp the wheels)"]
    for command in dict.fromkeys(bindings.drive.values()):
        lines.append(f"{_keys_of(bindings.drive, command)} {COMMAND_LABELS.get(command, command)}")
    for action in dict.fromkeys(bindings.mode.values()):
        words = ACTION_LABELS[action]
        keys = _keys_of(bindings.mode, action)
        lines.append(f"{keys} {words}")
    joy = bindings.joystick
    lines.append(
        f"Stick: axis {joy.forward_axis} forward, {joy.turn_axis} turn "
        f"(dead zone {joy.dead_zone:g})"
    )
    for action in dict.fromkeys(joy.buttons.values()):
        buttons = "/".join(str(b) for b, a in sorted(joy.buttons.items()) if a == action)
        lines.append(f"Button {buttons} {ACTION_LABELS[action]}")
    return lines


#: Width of a line of the help card's "how to teach" column, characters.
TIP_WIDTH = 42


def teaching_tips(bindings: Bindings) -> list[str]:
    """The help card's "how to teach": what to show the robot, with the keys bound to it."""

    def keys(action: str, fallback: str) -> str:
        return _keys_of(bindings.mode, action) or fallback

    stop = _keys_of(bindings.drive, "stop") or "the stop key"
    tips = [
        f"Drive toward a ball and stop on it (hold {stop}) until it is gathered.",
        "Slow down as soon as you see a ball, the nearer the slower: the robot can copy "
        "a steady slow-down, not a late brake.",
        "Turn away from obstacles before you touch them: what you do near them counts most.",
        "Steer by what the beams show: the robot senses nothing else "
        f"({keys('view', 'the view key')}: robot's-eye view).",
        f"Press {keys('new-round', 'the round key')} often: a new round puts the robot "
        "elsewhere; show many situations, not one route.",
        f"After two minutes or so, watch ({keys('watch', 'the watch key')}) and hold "
        f"{keys('takeover', 'take-over')} to take over where the robot goes wrong: "
        "corrections teach what driving alone does not.",
        f"A bad moment? {keys('undo', 'The undo key')} takes back the last 3 s.",
        "Letting go of every key teaches nothing: the robot waits.",
    ]
    lines: list[str] = []
    for tip in tips:
        wrapped = textwrap.wrap(tip, TIP_WIDTH)
        lines += [f"• {wrapped[0]}", *(f"  {w}" for w in wrapped[1:]), ""]
    return lines[:-1]
