"""A demonstrator that drives by feel: it means graded wheel speeds and taps keys to get them.

A person with four keys cannot hold "left wheel at 40 %", but can tap: forward for a while, a
turn key for a moment, stop now and then. Tapped fast enough, the keys average to the speeds
meant. This teacher does exactly that. At every 10 ms step it works out the wheel speeds it
means from what the robot's own sensors read (its *intent*, a linear rule a person could state:
ease off the wheel on a target's side the closer it looks; ease off the right wheel for
anything in the way). It then presses the one key whose wheels best match a single uniform draw
r: a wheel runs while r lies below its meant speed. Each wheel therefore runs for exactly its
meant share of the steps, at any learning rate. Because the meant speeds follow the readings, a
single layer can learn them from the keys alone. The keys themselves are all-or-nothing, so
they are noisy.

Its privileged knowledge is what a person watching has. It notices the robot stalled at
something it cannot reach, and turns away. Used with `teach(..., rounds=S)`, it teaches in
short rounds: every S seconds the robot is put down somewhere else and the balls are scattered
again.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from huntgather.sim.network import Network
from huntgather.sim.presets import INPUTS
from huntgather.sim.robot import DT, Robot
from huntgather.sim.sensors import frame, sense_scene
from huntgather.sim.simulator import Simulator
from huntgather.teach.commands import TWO_UNITS

#: The intent's weights, rows (left wheel, right wheel), columns as `presets.INPUTS`. A target
#: eases off the wheel on its own side (-1.11, so the meant speeds reach 0 with the front about
#: 0.1 m from the ball). Anything in the way eases off the right wheel above all: a right-handed
#: driver. They were picked from 250 random variations of such rules, by gathering and collisions
#: in random worlds (seeds 5000-5099, checked on 7000-7099), and they drive better than
#: `paper-fig2`.
INTENT_WEIGHTS = ((0.14, -0.10, -1.11, 0.0), (-0.59, -1.15, 0.0, -1.11))
INTENT_BIAS = (1.0, 1.0)
#: Which connections a network taught by this demonstrator needs: every obstacle connection,
#: and the uncrossed target connections of paper Fig 2a.
TAUGHT_MASK = ((True, True, True, False), (True, True, False, True))
#: The key for each pair (left wheel runs, right wheel runs), read off the default command table.
KEYS = {
    (left > 0, right > 0): key for key, (left, right) in TWO_UNITS.items() if min(left, right) >= 0
}
#: Below this meant speed on both wheels the robot counts as held up, not driving.
STALLED = 0.05
#: A lesson that works (measured in the report's study): Widrow-Hoff at this eta, a sample at
#: this rate, rounds of this many seconds; about 3000 samples.
LESSON_ETA, LESSON_HZ, LESSON_ROUNDS = 0.05, 5.0, 30.0


def default_intent() -> Network:
    """The demonstrator's intent as a network of linear units (wheel speeds from readings)."""
    return Network(
        "linear",
        INPUTS,
        np.array(INTENT_WEIGHTS),
        np.array(INTENT_BIAS),
        mask=np.array(TAUGHT_MASK),
        name="tapping-intent",
        description="the tapping demonstrator's meant wheel speeds",
    )


def taught_blank(units: str = "linear") -> Network:
    """A zero network with the connections the tapping demonstrator teaches (`TAUGHT_MASK`)."""
    return Network(
        units,
        INPUTS,
        np.zeros((2, 4)),
        np.zeros(2),
        mask=np.array(TAUGHT_MASK),
        name="taught",
    )


@dataclass
class TappingDemonstrator:
    """Means wheel speeds from the robot's readings and taps the four keys to get them.

    Attributes:
        robot: the robot being driven (its sensors give the readings the intent reads).
        intent: wheel speeds meant for each reading, a network of two units (left, right
            motor) over the robot's sensors in order; speeds are clipped to [0, 1].
        unstick: seconds held up (both meant speeds below `STALLED`) before turning away;
            0: never. A ball against a chair holds this intent up for good.
        away: seconds the turn away lasts (the right key: the intent is right-handed).
    """

    robot: Robot
    intent: Network = field(default_factory=default_intent)
    unstick: float = 2.0
    away: float = 1.0
    _rng: np.random.Generator | None = field(default=None, init=False, repr=False)
    _held: float = field(default=0.0, init=False)
    _turning: float = field(default=0.0, init=False)

    def __post_init__(self) -> None:
        if self.intent.threshold or self.intent.recurrent or self.intent.n_units != 2:
            raise ValueError("the intent must be two linear, non-recurrent units (left, right)")
        if list(self.intent.inputs) != list(self.robot.names):
            raise ValueError(
                f"the intent reads {', '.join(self.intent.inputs)}; the robot's sensors are "
                f"{', '.join(self.robot.names)} (same names, same order needed)"
            )
        if self.unstick < 0 or self.away < 0:
            raise ValueError("unstick and away must be >= 0 seconds")

    @property
    def done(self) -> bool:
        """A demonstrator never runs out of things to show."""
        return False

    def reset(self, rng: np.random.Generator) -> None:
        """Start afresh, tapping with draws from rng."""
        self._rng, self._held, self._turning = rng, 0.0, 0.0

    def meant(self, sim: Simulator) -> np.ndarray:
        """The wheel speeds meant now, each in [0, 1], from the robot's noise-free readings."""
        where = frame(sim.pose[:1])
        readings = sense_scene(
            sim.scene, self.robot, where, sim.time, sim.targets, sim.present, True
        )[0]
        return np.clip(self.intent.motors @ self.intent.outputs(readings), 0.0, 1.0)

    def command(self, sim: Simulator) -> str:
        """The key to hold for this step."""
        if self._rng is None:
            raise RuntimeError("call reset(rng) before the first command")
        speeds = self.meant(sim)
        if self._turning > 0:
            self._turning -= DT
            return "right"
        if self.unstick > 0:
            self._held = self._held + DT if speeds.max() < STALLED else 0.0
            if self._held > self.unstick:
                self._held, self._turning = 0.0, self.away - DT
                return "right"
        r = self._rng.random()
        return KEYS[bool(r < speeds[0]), bool(r < speeds[1])]
