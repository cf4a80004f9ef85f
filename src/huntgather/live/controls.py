"""What the keys and the joystick mean in the live window: a pure, rebindable table.

Key names are pygame's ``pygame.key.name()`` strings ("up", "w", "space", "left shift",
"f1", ...); nothing here imports pygame, so the table can be tested without a display. Drive
keys map to teacher commands (:data:`huntgather.teach.commands.COMMANDS`); mode keys and joystick
buttons map to window actions (:data:`ACTIONS`). A bindings file overrides the defaults::

    keys: graded                               # or plain: the five commands, on/off
    drive: {i: forward, k: reverse, w: null}   # null unbinds a default key
    mode: {m: toggle-mode}
    joystick: {dead_zone: 0.2, forward_axis: 1, turn_axis: 0, buttons: {4: save}}

With graded keys (the default) held drive keys ramp graded wheel targets
(:mod:`huntgather.live.graded`); with plain keys each held key is one of the five commands.
"""

from __future__ import annotations

import difflib
import os
import textwrap
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from huntgather.config import ConfigError, read_yaml
from huntgather.teach.commands import COMMANDS

__all__ = [
    "ACTIONS",
    "ACTION_LABELS",
    "COMMAND_LABELS",
    "DRIVE_KEYS",
    "HELD_ACTIONS",
    "JOYSTICK_BUTTONS",
    "KEY_SCHEMES",
    "MODE_KEYS",
    "Bindings",
    "JoystickBindings",
    "command_from_keys",
    "default_bindings",
    "help_lines",
    "key_label",
    "load_bindings",
    "teaching_tips",
]

DRIVE_KEYS: dict[str, str] = {
    "up": "forward",
    "w": "forward",
    "left": "left",
    "a": "left",
    "right": "right",
    "d": "right",
    "down": "reverse",
    "s": "reverse",
    "space": "stop",
}
MODE_KEYS: dict[str, str] = {
    "t": "teach",
    "v": "watch",
    "left shift": "takeover",
    "right shift": "takeover",
    "p": "pause",
    "r": "reset",
    "1": "speed-0.25",
    "2": "speed-1",
    "3": "speed-4",
    "c": "save",
    "n": "new-round",
    "u": "undo",
    "backspace": "undo",
    "f12": "screenshot",
    "e": "view",
    "g": "keys",
    "h": "help",
    "f1": "help",
    "q": "quit",
    "escape": "quit",
}
JOYSTICK_BUTTONS: dict[int, str] = {
    0: "takeover",
    1: "toggle-mode",
    2: "pause",
    3: "reset",
    7: "quit",
}

#: Window actions, with the words the help overlay shows for them.
ACTION_LABELS: dict[str, str] = {
    "teach": "teach mode (you drive, it learns)",
    "watch": "watch mode (the network drives)",
    "toggle-mode": "switch teach / watch",
    "takeover": "(hold) take over",
    "pause": "pause / resume",
    "reset": "reset the run (keeps the weights)",
    "speed-0.25": "speed ×0.25",
    "speed-1": "speed ×1",
    "speed-4": "speed ×4",
    "save": "save the controller",
    "new-round": "new round (robot elsewhere, balls scattered)",
    "undo": "undo the last 3 s of teaching",
    "screenshot": "save a screenshot (PNG)",
    "view": "switch map / robot's-eye view",
    "keys": "switch graded / plain keys",
    "help": "show / hide this help",
    "quit": "quit",
}
ACTIONS: tuple[str, ...] = tuple(ACTION_LABELS)
#: Actions that last while their key or button is held (the others fire on press).
HELD_ACTIONS: frozenset[str] = frozenset({"takeover"})
COMMAND_LABELS: dict[str, str] = {
    "forward": "forward",
    "left": "turn left",
    "right": "turn right",
    "reverse": "reverse",
    "stop": "stop",
}

#: The keyboard's driving schemes: graded wheel targets (default) or the five plain commands.
KEY_SCHEMES: tuple[str, ...] = ("graded", "plain")
_TOP_KEYS = ("keys", "drive", "mode", "joystick")
_JOYSTICK_KEYS = ("dead_zone", "forward_axis", "turn_axis", "buttons")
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


@dataclass(frozen=True)
class JoystickBindings:
    """Joystick or gamepad: two axes (with a dead zone) for driving, buttons for actions.

    Attributes:
        dead_zone: deflections with magnitude <= this count as centred, in [0, 1) (radial:
            the stick's distance from the centre); beyond it the deflection is rescaled.
        forward_axis: the axis whose negative deflection is forward (up on a gamepad stick).
        turn_axis: the axis whose negative deflection is a left turn.
        buttons: button number -> action.
    """

    dead_zone: float = 0.1
    forward_axis: int = 1
    turn_axis: int = 0
    buttons: dict[int, str] = field(default_factory=lambda: dict(JOYSTICK_BUTTONS))


@dataclass(frozen=True)
class Bindings:
    """The window's bindings of the keys and the joystick to what they do.

    Key name -> command (drive), key name -> action (mode), the joystick's bindings and the
    keyboard's scheme (KEY_SCHEMES).
    """

    drive: dict[str, str] = field(default_factory=lambda: dict(DRIVE_KEYS))
    mode: dict[str, str] = field(default_factory=lambda: dict(MODE_KEYS))
    joystick: JoystickBindings = field(default_factory=JoystickBindings)
    keys: str = "graded"


def default_bindings() -> Bindings:
    """The default keyboard and joystick bindings (fresh copies)."""
    return Bindings()


def _hint(name: Any, known: Iterable[str]) -> str:
    close = difflib.get_close_matches(str(name), list(known), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _known(name: Any, known: Iterable[str], what: str) -> str:
    """The 'unknown X ...; known: ...' problem text."""
    known = list(known)
    return f"unknown {what} {name!r}{_hint(name, known)}; known: {', '.join(known)}"


def _key_name(key: Any, label: str, table: str) -> str:
    if isinstance(key, bool) or not isinstance(key, str | int):
        raise ConfigError(label, table, f"expected key names as text (quote them), got key {key!r}")
    name = str(key).strip().lower()
    if not name:
        raise ConfigError(label, table, "expected a key name, got an empty one")
    return name


def _table(data: Any, label: str, table: str, allowed: Iterable[str], what: str) -> dict:
    """A user's {key: value-or-null} table, keys normalised, values checked."""
    if data is None:
        return {}
    if not isinstance(data, Mapping):
        raise ConfigError(label, table, f"expected a mapping of key name to {what}")
    allowed = list(allowed)
    out: dict[str, str | None] = {}
    for key, value in data.items():
        name = _key_name(key, label, table)
        if value is not None and (not isinstance(value, str) or value not in allowed):
            raise ConfigError(label, f"{table}.{name}", _known(value, allowed, what))
        out[name] = value
    return out


def _merge(defaults: dict, user: dict) -> dict:
    merged = {**defaults, **user}
    return {k: v for k, v in merged.items() if v is not None}


def _number(value: Any, label: str, where: str, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not low <= value < high:
        raise ConfigError(
            label, where, f"expected a number >= {low:g} and < {high:g}, got {value!r}"
        )
    return float(value)


def _axis(value: Any, label: str, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ConfigError(label, where, f"expected an axis number >= 0, got {value!r}")
    return value


def _joystick(data: Any, label: str) -> JoystickBindings:
    base = JoystickBindings()
    if data is None:
        return base
    if not isinstance(data, Mapping):
        raise ConfigError(label, "joystick", "expected a mapping")
    for key in data:
        if key not in _JOYSTICK_KEYS:
            problem = f"unknown key {key!r}{_hint(key, _JOYSTICK_KEYS)}"
            raise ConfigError(label, "joystick", problem)
    dead = _number(data.get("dead_zone", base.dead_zone), label, "joystick.dead_zone", 0.0, 1.0)
    fwd = _axis(data.get("forward_axis", base.forward_axis), label, "joystick.forward_axis")
    turn = _axis(data.get("turn_axis", base.turn_axis), label, "joystick.turn_axis")
    if fwd == turn:
        raise ConfigError(
            label, "joystick.turn_axis", f"expected an axis other than forward_axis ({fwd})"
        )
    raw = data.get("buttons") or {}
    if not isinstance(raw, Mapping):
        raise ConfigError(
            label, "joystick.buttons", "expected a mapping of button number to action"
        )
    buttons: dict[int, str | None] = {}
    for key, value in raw.items():
        if isinstance(key, bool) or not isinstance(key, int) or key < 0:
            raise ConfigError(
                label, "joystick.buttons", f"expected button numbers >= 0, got {key!r}"
            )
        if value is not None and value not in ACTIONS:
            raise ConfigError(label, f"joystick.buttons.{key}", _known(value, ACTIONS, "action"))
        buttons[key] = value
    return JoystickBindings(dead, fwd, turn, _merge(base.buttons, buttons))


def load_bindings(path: str | os.PathLike[str] | Mapping[str, Any]) -> Bindings:
    """Read a bindings file (or mapping) and merge it over the defaults.

    A key bound by the file in one table is taken out of the other table's defaults (so
    ``drive: {r: forward}`` rebinds R from reset to forward); a value of null unbinds a key.

    Raises:
        ConfigError: the file is unreadable, or a key, command or action is unknown.
    """
    data, label = read_yaml(path)
    for key in data:
        if key not in _TOP_KEYS:
            raise ConfigError(label, "", f"unknown key {key!r}{_hint(key, _TOP_KEYS)}")
    keys = data.get("keys", "graded")
    if keys not in KEY_SCHEMES:
        raise ConfigError(label, "keys", _known(keys, KEY_SCHEMES, "keys scheme"))
    drive = _table(data.get("drive"), label, "drive", COMMANDS, "command")
    mode = _table(data.get("mode"), label, "mode", ACTIONS, "action")
    both = sorted(k for k in drive if drive[k] is not None and mode.get(k) is not None)
    if both:
        raise ConfigError(label, f"mode.{both[0]}", f"key {both[0]!r} is also bound in drive")
    drive_defaults = {k: v for k, v in DRIVE_KEYS.items() if mode.get(k) is None}
    mode_defaults = {k: v for k, v in MODE_KEYS.items() if drive.get(k) is None}
    return Bindings(
        drive=_merge(drive_defaults, drive),
        mode=_merge(mode_defaults, mode),
        joystick=_joystick(data.get("joystick"), label),
        keys=keys,
    )


def command_from_keys(pressed: Iterable[str], bindings: Bindings) -> str | None:
    """The command of the drive keys held now, or None when none is held.

    With several held: "stop" wins; then a turn (left or right) wins over forward or reverse;
    opposite keys alone (left with right, forward with reverse) cancel out to None.
    Commands outside the five standard ones are taken when held alone.
    """
    held = {bindings.drive[k] for k in pressed if k in bindings.drive}
    if not held:
        return None
    if "stop" in held:
        return "stop"
    turn = held & {"left", "right"}
    if len(turn) == 1:
        return turn.pop()
    along = held & {"forward", "reverse"}
    if len(along) == 1:
        return along.pop()
    other = sorted(held - {"left", "right", "forward", "reverse"})
    return other[0] if len(other) == 1 and not turn and not along else None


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
        "Turn away from obstacles before you touch them.",
        "Steer by what the beams show: the robot senses nothing else "
        f"({keys('view', 'the view key')}: robot's-eye view).",
        f"Press {keys('new-round', 'the round key')} often: a new round puts the robot "
        "elsewhere; show many situations, not one route.",
        f"Watch ({keys('watch', 'the watch key')}) and hold {keys('takeover', 'take-over')} "
        "to take over where the robot goes wrong.",
        f"A bad moment? {keys('undo', 'The undo key')} takes back the last 3 s.",
        "Letting go of every key teaches nothing: the robot waits.",
    ]
    lines: list[str] = []
    for tip in tips:
        wrapped = textwrap.wrap(tip, TIP_WIDTH)
        lines += [f"• {wrapped[0]}", *(f"  {w}" for w in wrapped[1:]), ""]
    return lines[:-1]
