"""The live window's session over a RobotIO: teach (or watch) a real robot, or `SimulatedIO`.

`RobotSession` offers what the window and the renderer read from a `LiveSession`, but moves a
robot through the bridge: every control tick (``rate_hz`` a second, on the robot's clock) is
exactly a tick of `huntgather.bridge.teaching_loop.teach_loop` (`teach_tick`), with the command
taken from the keys held or the stick: a command name or, as in the simulated window, graded
wheel targets (one number in [-1, 1] per motor), recorded as command "graded". There is no map:
`world` and `sim` are None, and the renderer draws a robot-centred view of the readings instead.

A reaction delay (``delay`` seconds, as the simulated lesson's) is counted in control ticks:
each target is learned with the readings of round(delay * rate_hz) ticks before it. Only ticks
with a fresh frame count as seen.

Modes, as in the simulator's live session:
    teach: the command drives and teaches; with no command the motors are stopped and nothing
        is learned.
    watch: the network drives and nothing is learned; while take-over is held with a command,
        the command drives and teaches, recorded with the tag "takeover".
"""

from __future__ import annotations

import math
import os
from collections import deque
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from huntgather.bridge.io import RobotIO
from huntgather.bridge.protocol import SensorFrame
from huntgather.bridge.teaching_loop import teach_tick, unit_inputs
from huntgather.config.limits import check
from huntgather.sim.network import Network
from huntgather.sim.presets import load_controller as _load_network
from huntgather.sim.robot import Robot
from huntgather.teach.defaults import ROBOT_RATE_HZ
from huntgather.teach.online import Learning

from .mode_switch import MAX_CATCH_UP, TAKEOVER_TAG, ModeSwitch

__all__ = ["RobotSession"]

F64 = NDArray[np.float64]
_EPS = 1e-9


class RobotSession(ModeSwitch):
    """A live teaching session on a robot through a RobotIO, built on `learning_loop.Learning`.

    The io is not closed by `close`: whoever opened it owns it.
    """

    #: The window may drive it with graded wheel targets as well as commands.
    takes_graded = True

    def __init__(
        self,
        io: RobotIO,
        robot: Robot,
        network: Network,
        rule: str,
        eta: float,
        rate_hz: float = ROBOT_RATE_HZ,
        init: str = "network",
        record: str | os.PathLike[str] | None = None,
        mode: str = "teach",
        seed: int = 0,
        delay: float = 0.0,
        obstacle_weight: float = 0.0,
        options: Mapping[str, Any] | None = None,
    ) -> None:
        check("rate", rate_hz, "rate_hz")
        record_to = self._begin(mode, record)
        self.io, self.robot, self.rule, self.eta, self.seed = io, robot, rule, eta, seed
        self.rate_hz, self.dt = float(rate_hz), 1.0 / float(rate_hz)
        # all checked by the TeachingSettings the learning is built with
        self.delay, self.obstacle_weight = delay, obstacle_weight
        self.options = dict(options or {})
        self._has_pose = hasattr(io, "pose")
        self.learning = self._new_learning(network, record_to, init)
        #: Ticks between what the person saw and what they did (their reaction time): each
        #: target is learned with the inputs of that many ticks (with fresh frames) before it.
        self.delay_ticks = round(self.delay * self.rate_hz)
        self.world = None
        self.sim = None
        self.gathered = 0
        self.collisions = 0
        self._readings = np.zeros(robot.n_sensors)
        self._closed = False
        self._start_clock()

    def _new_learning(
        self, network: Network, record: Path | None, init: str = "network"
    ) -> Learning:
        """A learning on the robot; when it starts again, the robot stays where it is."""
        notes = {
            "driver": "live-robot",
            "pose": "simulated" if self._has_pose else "unknown (zeros)",
            "rate_hz": self.rate_hz,
            **({"delay": self.delay} if self.delay else {}),
        }
        return Learning(
            self.robot,
            network,
            self._settings(init),
            np.random.default_rng(self.seed),
            record,
            seed=self.seed,
            notes=notes,
        )

    def _start_clock(self) -> None:
        """Ticks from now: tick n falls at t0 + n * dt."""
        self._t0 = self.io.clock()
        self._n = 0
        self._end = self._t0
        self._last: SensorFrame | None = None
        self._previous = np.zeros(self.learning.template.n_units)
        self._outputs = np.zeros(self.learning.template.n_units)
        self._path_from = len(self._poses()) - 1 if self._has_pose else 0
        # What was seen before the start does not count (the robot may have been moved).
        self._seen: deque[F64] = deque(maxlen=self.delay_ticks + 1)

    # ------------------------------------------------------------------ what is shown
    @property
    def readings(self) -> F64:
        """The latest frame's readings in the robot's sensor order (zeros before the first)."""
        return self._readings

    @property
    def outputs(self) -> F64:
        """The unit outputs driven at the last tick."""
        return self._outputs

    @property
    def time(self) -> float:
        """Seconds on the robot's clock since the (last) start."""
        return self.io.clock() - self._t0

    @property
    def path(self) -> F64:
        """The simulated robot's poses since the (last) start; empty (0, 3) for a real robot."""
        if not self._has_pose:
            return np.zeros((0, 3))
        return np.array(self._poses()[self._path_from :], dtype=float).reshape(-1, 3)

    def _poses(self) -> list[F64]:
        """The poses a simulated robot's io keeps (`SimulatedIO.poses`); none for a real one."""
        poses: list[F64] = getattr(self.io, "poses", [])
        return poses

    # ------------------------------------------------------------------ ticking
    def _stop(self) -> None:
        self.io.write_motors(0.0, 0.0)

    def tick(self, command: str | F64 | None, takeover: bool = False) -> bool:
        """One control tick now, as `teach_loop`'s; returns whether it learned.

        The command is a command name, graded wheel targets (one per motor, in [-1, 1]) or None.
        """
        self.takeover = bool(takeover)
        if self.mode == "watch" and not (self.takeover and command is not None):
            command, tag = None, None
        else:
            tag = TAKEOVER_TAG if self.mode == "watch" else "robot"
        frame = self.io.read_frame()
        fresh = frame is not None and frame is not self._last
        if frame is not None and fresh:
            self._last = frame
            self._readings = np.asarray(frame.readings, dtype=float)
        if command is None or isinstance(command, str):
            self.command, self.wheels = command, None
        else:
            self.command, self.wheels = "graded", np.clip(np.asarray(command, float), -1, 1)
        x = self._readings[self.learning.index]
        if self.mode == "teach" and command is None:
            self._stop()  # idle time teaches nothing: the robot is held still
            if fresh:  # ... but what the person sees meanwhile counts, for the reaction delay
                self._seen.append(unit_inputs(self.learning.template, x, self._previous))
            self._previous = self._outputs = np.zeros(self.learning.template.n_units)
            return False
        if not fresh:
            return False  # nothing new to act on: a real link's watchdog stops the motors
        n = len(self.learning)
        out = teach_tick(
            self.io, self.learning, x, self._previous, command, self.time, tag, self._seen
        )
        self._previous = self._outputs = out
        learned = len(self.learning) > n
        if learned:
            self._note_error()
        return learned

    def advance(
        self, real_seconds: float, command: str | F64 | None, takeover: bool = False
    ) -> int:
        """Run the control ticks that fall due in the next real_seconds; returns ticks run.

        The simulator (`SimulatedIO`) steps to each tick; a real link sleeps until it, so a
        call lasts at most about real_seconds. At most MAX_CATCH_UP seconds run per call, and a
        session left far behind the robot's clock skips the ticks it missed.
        """
        self.takeover = bool(takeover)
        if self.paused:
            return 0
        if not math.isfinite(real_seconds) or real_seconds < 0:
            raise ValueError(f"real_seconds must be a finite number >= 0, got {real_seconds}")
        now = self.io.clock()
        self._end = max(self._end + min(real_seconds, MAX_CATCH_UP), now - MAX_CATCH_UP)
        first = math.ceil((self._end - MAX_CATCH_UP - self._t0) / self.dt - _EPS)
        self._n = max(self._n, first)
        ticks = 0
        while self._t0 + self._n * self.dt <= self._end + _EPS:
            self.io.wait_until(self._t0 + self._n * self.dt)
            self._n += 1
            self.tick(command, takeover)
            ticks += 1
        return ticks

    # ------------------------------------------------------------------ controls
    def toggle_pause(self) -> bool:
        """Pause (the motors stop) or resume; returns whether paused now."""
        self.paused = not self.paused
        if self.paused:
            self._stop()
            self.command, self.wheels = None, None
        else:  # ticks go on from now: none are run for the time spent paused
            now = self.io.clock()
            self._n = max(self._n, math.ceil((now - self._t0) / self.dt - _EPS))
            self._end = now
        return self.paused

    def set_speed(self, speed: float) -> None:
        """Refuse any speed but 1 (a ValueError): a real robot runs in real time."""
        if speed != 1.0:
            raise ValueError("a real robot runs in real time")
        self.speed = 1.0

    def _started_again(self) -> None:
        self._stop()
        self._start_clock()

    def load_controller(self, source: str | os.PathLike[str] | Network) -> None:
        """Replace the network by a preset or controller file and start again from it."""
        network = _load_network(source)
        self.robot.check_inputs(network.inputs, "" if isinstance(source, Network) else str(source))
        self._restart(network)

    def close(self) -> None:
        """Stop the motors and finish the recording (the io is left open)."""
        if self._closed:
            return
        self._closed = True
        try:
            self._stop()
        finally:
            self.learning.close()
