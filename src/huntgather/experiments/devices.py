"""The scripted people by the input device they work: plain keys, graded keys, the gamepad.

Each is the shared driver of `people.Person` (the intent every frame: where to go and how fast),
with the hands of one device: the five plain commands as arrow keys and Space
(`PlainKeysPerson`), the window's ramped keyboard scheme (`GradedKeysPerson`), or the gamepad's
analog stick (`GamepadPerson`). `PEOPLE` names them for the teaching study.

Coached (`CoachedGradedKeysPerson`, `CoachedGamepadPerson`, added after the study had measured
why taught robots roll on through balls, and frozen before any lesson used them): the same
people following the window's how-to-teach card, "slow down as soon as you see a ball, the
nearer the slower". They start slowing 0.9 m before the resting gap instead of 0.35 m
(APPROACH), so fwd* = clip((gap - 0.10) / 0.9, 0, 1) * max(0, cos theta)^2; nothing else
differs, and each keeps the uncoached person's seed, side and slips.
"""

from __future__ import annotations

import math

from huntgather.experiments.people import FRAME, Person

__all__ = [
    "PEOPLE",
    "CoachedGamepadPerson",
    "CoachedGradedKeysPerson",
    "GamepadPerson",
    "GradedKeysPerson",
    "PlainKeysPerson",
    "keyboard_of",
]


class PlainKeysPerson(Person):
    """(a) Holds one of the five plain commands as arrow keys / space (the issue's person)."""

    def device(self, fwd, turn, rest, view):
        """The one plain command nearest the intent.

        Space at rest, down to back off, left or right for a sharp turn (or a turn on the spot), up
        to drive on, else space.
        """
        if rest:
            return frozenset({"space"})
        if fwd < 0:
            return frozenset({"down"})
        if abs(turn) > 0.5 or (fwd <= 0.15 and abs(turn) > 0.15):
            return frozenset({"left" if turn > 0 else "right"})
        if fwd > 0.15:
            return frozenset({"up"})
        return frozenset({"space"})


class GradedKeysPerson(Person):
    """(b) Works the GradedKeys scheme: presses/releases keys to bring (s, d) to (fwd*, turn*).

    Sees the scheme's state (s, d) as the robot shows it (speed and turning), at decision time.
      Up if s < fwd* - 0.08; Down if fwd* < 0 and s > fwd* + 0.08; Space if s > fwd* + 0.3 or
      at the ball (REST); else release Up/Down (coast). Left if d < turn* - 0.1, Right if
      d > turn* + 0.1, else release (d eases to 0).
    """

    def device(self, fwd, turn, rest, view):
        """The keys to hold now to bring the scheme's (s, d) to the intent, by the class's rules."""
        s, d = self.scheme.s, self.scheme.d
        if rest:
            return frozenset({"space"})
        held = set()
        if s > fwd + 0.3:
            return frozenset({"space"})
        if s < fwd - 0.08:
            held.add("up")
        elif fwd < 0 and s > fwd + 0.08:
            held.add("down")
        if d < turn - 0.1:
            held.add("left")
        elif d > turn + 0.1:
            held.add("right")
        return frozenset(held)


class GamepadPerson(Person):
    """(c) Holds the stick at the intent: y = -fwd*, x = -turn* (pygame axes).

    The stick follows through a thumb lag (time constant 0.08 s) plus tremor (Ornstein-Uhlenbeck,
    sd 0.1, time constant 0.3 s); each axis clipped to [-1, 1]. At the ball (REST) the thumb lets
    go: the stick springs to the centre (tremor sd 0.02). A slip: the stick jerks to a uniform
    random (x, y).
    """

    LAG, TREMOR, TREMOR_TAU = 0.08, 0.1, 0.3

    def reset(self, world_cfg) -> None:
        """Centre the stick and still the tremor, then get ready as every person does."""
        self.stick = [0.0, 0.0]
        self.tremor = [0.0, 0.0]
        super().reset(world_cfg)

    def neutral(self):
        """The stick let go: centred."""
        return (0.0, 0.0)

    def device(self, fwd, turn, rest, view):
        """The stick's (x, y) this frame: the thumb lagging towards the intent, plus tremor.

        Worked in floats, axis by axis (x, then y): the same roundings as on (2,) arrays.
        """
        a = FRAME / self.TREMOR_TAU
        kick = self.TREMOR * math.sqrt(2 * a)
        z = self.rng.standard_normal(2).tolist()
        self.tremor = [t + (-a * t + kick * zt) for t, zt in zip(self.tremor, z, strict=True)]
        if rest:
            self.stick = [0.0, 0.0]
            noise = [t * 0.2 for t in self.tremor]
        else:
            lag = 1 - math.exp(-FRAME / self.LAG)
            goal = (-turn, -fwd)
            self.stick = [st + (g - st) * lag for st, g in zip(self.stick, goal, strict=True)]
            noise = self.tremor
        x, y = (min(1.0, max(-1.0, st + e)) for st, e in zip(self.stick, noise, strict=True))
        return (float(x), float(y))

    def slip(self):
        """A slip of the thumb: the stick jerks to a uniform random (x, y)."""
        return tuple(float(v) for v in self.rng.uniform(-1, 1, 2))


class CoachedGradedKeysPerson(GradedKeysPerson):
    """(d) The graded-keys person slowing for a ball from as far as it shows (the card's advice)."""

    APPROACH = 0.9


class CoachedGamepadPerson(GamepadPerson):
    """(e) The gamepad person slowing for a ball from as far as it shows (the card's advice)."""

    APPROACH = 0.9


PEOPLE: dict[str, type[Person]] = {
    "plain-keys": PlainKeysPerson,
    "graded-keys": GradedKeysPerson,
    "gamepad": GamepadPerson,
    "coached-graded-keys": CoachedGradedKeysPerson,
    "coached-gamepad": CoachedGamepadPerson,
}


def keyboard_of(kind: str) -> str:
    """The window's keyboard scheme a kind of person works: "plain" or "graded"."""
    return "plain" if issubclass(PEOPLE[kind], PlainKeysPerson) else "graded"
