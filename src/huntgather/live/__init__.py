"""The live teaching window: drive the robot with keys or a joystick while it learns.

``controls`` (the key and button table), ``help_card`` (the help card's text from it),
``graded`` (held keys and the stick as graded wheel targets), ``session`` (the state the window
shows) and ``mode_switch`` (what it shares with the real robot's session) are pure and
importable without pygame; the drawing and the event loop
live in ``huntgather.live.render`` and ``huntgather.live.window``, which import pygame themselves.

The names load their modules on first use (PEP 562): the key table alone (``drive --help``
lists it) needs no numpy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from huntgather.lazy import lazy_exports

if TYPE_CHECKING:
    from huntgather.live.controls import (
        ACTIONS,
        DRIVE_KEYS,
        MODE_KEYS,
        Bindings,
        JoystickBindings,
        command_from_keys,
        default_bindings,
        load_bindings,
    )
    from huntgather.live.graded import DriveInput, GradedKeys, wheels, wheels_from_axes
    from huntgather.live.help_card import help_lines
    from huntgather.live.mode_switch import default_recording_path
    from huntgather.live.session import SPEEDS, LiveSession

#: Each exported name and the module that defines it, imported when the name is first read.
_EXPORTS = {
    "ACTIONS": "huntgather.live.controls",
    "DRIVE_KEYS": "huntgather.live.controls",
    "MODE_KEYS": "huntgather.live.controls",
    "Bindings": "huntgather.live.controls",
    "JoystickBindings": "huntgather.live.controls",
    "command_from_keys": "huntgather.live.controls",
    "default_bindings": "huntgather.live.controls",
    "help_lines": "huntgather.live.help_card",
    "load_bindings": "huntgather.live.controls",
    "DriveInput": "huntgather.live.graded",
    "GradedKeys": "huntgather.live.graded",
    "wheels": "huntgather.live.graded",
    "wheels_from_axes": "huntgather.live.graded",
    "SPEEDS": "huntgather.live.session",
    "LiveSession": "huntgather.live.session",
    "default_recording_path": "huntgather.live.mode_switch",
}

__all__ = [
    "ACTIONS",
    "DRIVE_KEYS",
    "MODE_KEYS",
    "SPEEDS",
    "Bindings",
    "DriveInput",
    "GradedKeys",
    "JoystickBindings",
    "LiveSession",
    "command_from_keys",
    "default_bindings",
    "default_recording_path",
    "help_lines",
    "load_bindings",
    "wheels",
    "wheels_from_axes",
]


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, __all__)
