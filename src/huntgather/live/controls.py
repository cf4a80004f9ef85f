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
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from huntgather.config.errors import ConfigError
from huntgather.config.limits import LimitError, check

__all__ = [
    "ACTIONS",
    "ACTION_LABELS",
    "COMMAND_LABELS",
    "DRIVE_KEYS",
    "HELD_ACTIONS",
    "JOYSTICK_BUTTONS",
    "KEY_NAMES",
    "KEY_SCHEMES",
    "MODE_KEYS",
    "Bindings",
    "JoystickBindings",
    "command_from_keys",
    "default_bindings",
    "load_bindings",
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
#: pygame's names (``pygame.key.name``) of the keys longer than one character, lower-cased; a
#: single printable character names its own key ("a", "1", "/", "ö"). A test checks this list
#: against pygame's, which is not imported here (a bindings file is checked without it).
KEY_NAMES: frozenset[str] = frozenset(
    [f"[{c}]" for c in "*+-./0123456789"]
    + [f"f{n}" for n in range(1, 16)]
    + ["ac back", "alt gr", "backspace", "break", "caps lock", "clear", "currencysubunit"]
    + ["delete", "down", "end", "enter", "equals", "escape", "euro", "help", "home", "insert"]
    + ["left", "left alt", "left ctrl", "left meta", "left shift", "menu", "numlock"]
    + ["page down", "page up", "power", "print screen", "return", "right", "right alt"]
    + ["right ctrl", "right meta", "right shift", "scroll lock", "space", "sys req", "tab", "up"]
)
#: A mode key may be a chord: this prefix and a key name (Ctrl held with the key).
CHORD = "ctrl+"
_TOP_KEYS = ("keys", "drive", "mode", "joystick")
_JOYSTICK_KEYS = ("dead_zone", "forward_axis", "turn_axis", "buttons")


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


def _is_key(name: str) -> bool:
    """Whether pygame.key.name gives this name for some key (see KEY_NAMES)."""
    return name in KEY_NAMES or (len(name) == 1 and name.isprintable() and not name.isspace())


def _key_name(key: Any, label: str, table: str) -> str:
    if isinstance(key, bool) or not isinstance(key, str | int):
        raise ConfigError(label, table, f"expected key names as text (quote them), got key {key!r}")
    name = str(key).strip().lower()
    if not name:
        raise ConfigError(label, table, "expected a key name, got an empty one")
    bare = name.removeprefix(CHORD) if table == "mode" else name
    if not _is_key(bare):
        chord = table == "drive" and name.startswith(CHORD)
        problem = f"unknown key name {bare!r}" + (
            f" ({CHORD}... chords are for mode keys only)" if chord else _hint(bare, KEY_NAMES)
        )
        raise ConfigError(
            label, f"{table}.{name}", f"{problem}; keys are pygame's names: up, w, space, f1, ..."
        )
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


def _limited(name: str, value: Any, label: str, where: str) -> Any:
    """Value checked against LIMITS[name] (config.limits), a ConfigError naming the field."""
    try:
        return check(name, value)
    except LimitError as exc:
        raise ConfigError(label, where, str(exc)) from None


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
    dead = _limited("dead_zone", data.get("dead_zone", base.dead_zone), label, "joystick.dead_zone")
    fwd = _limited(
        "axis", data.get("forward_axis", base.forward_axis), label, "joystick.forward_axis"
    )
    turn = _limited("axis", data.get("turn_axis", base.turn_axis), label, "joystick.turn_axis")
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
        if isinstance(key, bool) or not isinstance(key, int):
            raise ConfigError(
                label, "joystick.buttons", f"expected button numbers (whole numbers), got {key!r}"
            )
        _limited("axis", key, label, f"joystick.buttons.{key}")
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
    # deferred: the table itself (`drive --help` lists it) needs neither pydantic nor numpy
    from huntgather.config.base import read_yaml
    from huntgather.teach.commands import COMMANDS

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
