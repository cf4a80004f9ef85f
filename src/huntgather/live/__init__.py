"""The live teaching window: drive the robot with keys or a joystick while it learns.

``controls`` (the key and button table), ``graded`` (held keys and the stick as graded wheel
targets) and ``session`` (the state the window shows) are pure and importable without pygame;
the drawing and the event loop live in ``huntgather.live.render`` and ``huntgather.live.window``,
which import pygame themselves.
"""

from huntgather.live.controls import (
    ACTIONS,
    DRIVE_KEYS,
    MODE_KEYS,
    Bindings,
    JoystickBindings,
    command_from_keys,
    default_bindings,
    help_lines,
    load_bindings,
)
from huntgather.live.graded import DriveInput, GradedKeys, wheels, wheels_from_axes
from huntgather.live.session import SPEEDS, LiveSession, default_recording_path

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
