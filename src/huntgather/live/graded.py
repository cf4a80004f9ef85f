"""Graded driving: held keys and an analog stick as wheel targets (left, right) in [-1, 1].

One layer of units learns graded wheel targets far better than the on/off targets of five
commands, so the window turns what a person does into graded targets: held arrow keys ramp a
speed and a turn up and let them ease back (:class:`GradedKeys`), and a stick's deflection is
an arcade drive (:func:`wheels_from_axes`). Both end in :func:`wheels`. :class:`DriveInput`
is what the window asks each frame: keyboard (graded or plain) first, then the stick.

Pure: nothing here imports pygame, so every rule can be tested against its reference.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray

from huntgather.live.controls import KEY_SCHEMES, Bindings, command_from_keys

__all__ = [
    "STICK_STOP",
    "TURN_GAIN",
    "DriveInput",
    "GradedKeys",
    "stick_axes",
    "wheels",
    "wheels_from_axes",
]

F64 = NDArray[np.float64]
#: How much of the turn goes to each wheel: zL = s - TURN_GAIN d, zR = s + TURN_GAIN d.
TURN_GAIN = 0.5
#: Seconds after the stick was last pushed during which letting it go means "stop" (a sample
#: of standing still, as Space gives on the keyboard); a stick left alone longer teaches nothing.
STICK_STOP = 2.0
#: Drive commands as the graded scheme's keys.
_GRADED = {"forward": "up", "reverse": "down", "left": "left", "right": "right", "stop": "space"}


def wheels(speed: float, turn: float) -> F64:
    """Wheel targets (left, right) of a forward speed and a turn (left positive), clipped."""
    return np.clip([speed - TURN_GAIN * turn, speed + TURN_GAIN * turn], -1.0, 1.0)


def _toward(value: float, goal: float, rate: float, dt: float) -> float:
    step = rate * dt
    return min(goal, value + step) if value < goal else max(goal, value - step)


class GradedKeys:
    """Held drive keys ramp a speed s in [-0.5, 1] and a turn d in [-1, 1].

    Released, they ease back to 0.

    Up: s -> 1 at 1.0/s. Down: s -> -0.5 at 1.5/s. Neither or both: s -> 0 at 0.5/s. Left:
    d -> +1 at 3/s. Right: d -> -1 at 3/s. Neither or both: d -> 0 at 4/s. Space (stop) brakes
    both to 0 at 4/s, overriding the rest. These rates are fixed: the scripted people that
    measure teaching by hand were written against exactly them.
    """

    UP, DOWN, COAST, TURN, TURN_BACK, BRAKE = 1.0, 1.5, 0.5, 3.0, 4.0, 4.0
    SLOWEST, FASTEST = -0.5, 1.0

    def __init__(self) -> None:
        self.speed, self.turn = 0.0, 0.0

    def reset(self) -> None:
        """Back to standing still."""
        self.speed, self.turn = 0.0, 0.0

    def update(self, held: Iterable[str], dt: float) -> F64:
        """Move s and d by dt seconds of the held keys; returns the wheel targets.

        The held keys are among "up", "down", "left", "right" and "space".
        """
        held = set(held)
        if "space" in held:
            self.speed = _toward(self.speed, 0.0, self.BRAKE, dt)
            self.turn = _toward(self.turn, 0.0, self.BRAKE, dt)
            return wheels(self.speed, self.turn)
        up, down = "up" in held, "down" in held
        if up != down:
            goal, rate = (self.FASTEST, self.UP) if up else (self.SLOWEST, self.DOWN)
            self.speed = _toward(self.speed, goal, rate, dt)
        else:
            self.speed = _toward(self.speed, 0.0, self.COAST, dt)
        left, right = "left" in held, "right" in held
        if left != right:
            self.turn = _toward(self.turn, 1.0 if left else -1.0, self.TURN, dt)
        else:
            self.turn = _toward(self.turn, 0.0, self.TURN_BACK, dt)
        return wheels(self.speed, self.turn)


def stick_axes(x: float, y: float) -> tuple[float, float] | None:
    """The stick's (x, y) when both are numbers in [-1, 1]; None for NaN or out of range."""
    try:
        x, y = float(x), float(y)
    except (TypeError, ValueError):
        return None
    if not (math.isfinite(x) and math.isfinite(y)) or max(abs(x), abs(y)) > 1.0 + 1e-6:
        return None
    return x, y


def wheels_from_axes(x: float, y: float, dead_zone: float) -> F64 | None:
    """Arcade drive of a stick: y up (negative, as pygame reports) is forward, x left turns left.

    x left is negative. A radial dead zone: |(x, y)| <= dead_zone is centred (None), beyond it the
    deflection is rescaled to run from 0 at the dead zone to 1 at full.
    """
    r = math.hypot(x, y)
    if r <= dead_zone:
        return None
    f = (r - dead_zone) / (1.0 - dead_zone) / r
    return wheels(-y * f, -x * f)


class DriveInput:
    """What the person asks for this frame: a command name, graded wheel targets, or None.

    Keyboard first (graded: :class:`GradedKeys`; plain: the five commands), then the stick
    (always graded). A stick let go to its centre means stop for STICK_STOP seconds (the way a
    person stops at a ball with a gamepad), then nothing. None when nothing is asked: the session
    holds the robot still and learns nothing.

    Attributes:
        scheme: "graded" or "plain", the keyboard's scheme.
        wheels: the wheel targets asked for last, or None.
        stick_fault: set when the stick read NaN or out of range (read as centred), until the
            window has shown it; the window clears it.
    """

    def __init__(self, bindings: Bindings, scheme: str | None = None) -> None:
        self.bindings = bindings
        self.scheme = scheme or bindings.keys
        if self.scheme not in KEY_SCHEMES:
            raise ValueError(f"unknown keys {self.scheme!r}; known: {', '.join(KEY_SCHEMES)}")
        self.keys = GradedKeys()
        self.wheels: F64 | None = None
        self.stick_fault = False
        self._since_stick = math.inf

    def toggle(self) -> str:
        """Switch graded <-> plain keys (from standing still); returns the new scheme."""
        self.scheme = "plain" if self.scheme == "graded" else "graded"
        self.keys.reset()
        return self.scheme

    def _keyboard(self, pressed: Iterable[str], dt: float) -> str | F64 | None:
        if self.scheme == "plain":
            return command_from_keys(pressed, self.bindings)
        commands = {self.bindings.drive[k] for k in pressed if k in self.bindings.drive}
        held = {_GRADED[c] for c in commands if c in _GRADED}
        out = self.keys.update(held, dt)
        if not held and self.keys.speed == 0.0 and self.keys.turn == 0.0:
            return None
        return out

    def update(
        self, pressed: Iterable[str], dt: float, axes: tuple[float, float] | None = None
    ) -> str | F64 | None:
        """The drive of this frame from the held keys and the stick.

        dt is the seconds since the last frame; axes the stick's (turn, forward) axes (None: no
        stick).
        """
        drive = self._keyboard(pressed, dt)
        self._since_stick += dt
        if drive is None and axes is not None:
            stick = stick_axes(*axes)
            if stick is None:
                self.stick_fault = True
            else:
                drive = wheels_from_axes(*stick, self.bindings.joystick.dead_zone)
                if drive is not None:
                    self._since_stick = 0.0
                elif self._since_stick <= STICK_STOP:
                    drive = wheels(0.0, 0.0)  # let go to stop: teaches "stop here"
        self.wheels = None if isinstance(drive, str) or drive is None else drive
        return drive
