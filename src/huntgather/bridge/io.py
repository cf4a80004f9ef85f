"""`RobotIO`: what a controller loop needs from a robot, simulated or real.

A robot gives the latest sensor frame, takes motor commands and has a clock. The simulator
(`SimulatedIO`) and a real board over a serial port or UDP (`huntgather.bridge.links`) both
implement it, so one loop (`drive_loop`) drives either.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from huntgather.bridge.protocol import SEQ_MODULUS, SensorFrame
from huntgather.config.limits import check, check_seed
from huntgather.sim.network import Network
from huntgather.sim.robot import Robot, check_inputs
from huntgather.sim.scene import Scene
from huntgather.sim.simulator import Simulator
from huntgather.sim.world import World
from huntgather.teach.defaults import ROBOT_RATE_HZ

F64 = NDArray[np.float64]
_EPS = 1e-9


@runtime_checkable
class RobotIO(Protocol):
    """A robot seen from the host: sensor frames in, motor commands out, a clock.

    ``names`` are the sensor names in the order of a frame's readings (None if unknown).
    """

    names: Sequence[str] | None

    def read_frame(self) -> SensorFrame | None:
        """The latest sensor frame, or None if none has arrived yet."""
        ...

    def write_motors(self, left: float, right: float) -> None:
        """Command the motors; values in [-1, 1]."""
        ...

    def clock(self) -> float:
        """The robot's clock, seconds (simulated time, or the host's monotonic clock)."""
        ...

    def wait_until(self, t: float) -> None:
        """Return once clock() >= t: the simulator steps there, a real link sleeps."""
        ...

    def close(self) -> None:
        """Stop the motors and release the robot."""
        ...


def write_units(io: RobotIO, network: Network, values: Sequence[float] | F64) -> None:
    """Command unit outputs V: the motors get network.motors @ V."""
    left, right = network.motor_values(np.asarray(values, dtype=float))[:2]
    io.write_motors(float(left), float(right))


class SimulatedIO:
    """`RobotIO` over the engine's Simulator, one robot in one world.

    The world is populated and the simulator seeded exactly as `huntgather.run` does for the
    same seed. A motor command is held (sample and hold) while the simulator steps in 10 ms
    steps up to the time asked of `wait_until`; `read_frame` gives ``sim.sense()[0]`` at the
    current step, sequence-numbered by step.
    """

    def __init__(self, world: World, robot: Robot, seed: int = 0) -> None:
        rng = np.random.default_rng(check_seed(seed))
        self.world = world.populate(rng)
        self.robot = robot
        self.sim = Simulator(Scene.from_worlds([self.world]), robot, [rng])
        self.names: Sequence[str] | None = list(robot.names)
        self.motors = np.zeros((1, 2))
        self.poses: list[F64] = [self.sim.pose[0].copy()]
        self._frame: SensorFrame | None = None
        self.closed = False

    def read_frame(self) -> SensorFrame | None:
        """The frame at the current step (the same object until the simulator steps)."""
        step = self.sim.step_index
        if self._frame is None or self._frame.seq != step % SEQ_MODULUS:
            readings = tuple(float(r) for r in self.sim.sense()[0])
            self._frame = SensorFrame(step % SEQ_MODULUS, round(self.sim.time * 1000), readings)
        return self._frame

    def write_motors(self, left: float, right: float) -> None:
        """Hold this command from now on (clipped to [-1, 1] like a board would)."""
        self.motors = np.clip(np.array([[float(left), float(right)]]), -1.0, 1.0)

    def step(self) -> None:
        """One 10 ms step with the held command."""
        self.sense_if_due()
        self.sim.step(self.motors)
        self.poses.append(self.sim.pose[0].copy())

    def sense_if_due(self) -> None:
        """Keep sample-and-hold sensors as `huntgather.run` does: sense at every step."""
        self.read_frame()

    def wait_until(self, t: float) -> None:
        """Step the simulator until its time reaches t (at the first step at or after t)."""
        while self.sim.time < t - _EPS:
            self.step()

    def clock(self) -> float:
        """Simulated time, seconds."""
        return self.sim.time

    def close(self) -> None:
        """Stop the motors (the simulator is left as it is, for inspection)."""
        self.motors = np.zeros((1, 2))
        self.closed = True

    @property
    def pose(self) -> F64:
        """The axle pose (x, y, heading)."""
        return self.sim.pose[0].copy()


def _input_index(network: Network, names: Sequence[str] | None, n: int) -> NDArray[np.int_]:
    if names is None:
        if n != len(network.inputs):
            raise ValueError(
                f"frames carry {n} readings but the network has {len(network.inputs)} inputs "
                "and the sensor names are unknown"
            )
        return np.arange(n)
    check_inputs(network.inputs, names, f"controller {network.name}" if network.name else "")
    return np.array([list(names).index(i) for i in network.inputs])


def drive_loop(
    io: RobotIO,
    network: Network,
    seconds: float,
    rate_hz: float = ROBOT_RATE_HZ,
    names: Sequence[str] | None = None,
) -> dict[str, object]:
    """Drive a robot with a network at a fixed rate for `seconds` of the robot's clock.

    Tick n falls at t0 + n / rate_hz. At each tick the latest frame is read; if it is a new one,
    the network's outputs V on its readings (in the network's input order) give the motors
    network.motors @ V, which are written. A tick without a new frame sends nothing: a real
    link's watchdog then stops the motors if the link stays quiet. The loop ends at
    t0 + seconds. Returns counters: ticks, frames (new frames used), stale (ticks without a
    new frame), commands (motor commands written), late (ticks begun more than one period
    late), seconds (on the robot's clock) and the last motors.

    Args:
        io: any RobotIO.
        network: the controller.
        seconds: how long to drive.
        rate_hz: control ticks per second.
        names: sensor names of a frame's readings; default io.names.
    """
    check("seconds", seconds, "seconds")
    check("rate", rate_hz, "rate_hz")
    names = names if names is not None else getattr(io, "names", None)
    period = 1.0 / rate_hz
    start = io.clock()
    index: NDArray[np.int_] | None = None
    previous: F64 | None = None
    last: SensorFrame | None = None
    counters = {"ticks": 0, "frames": 0, "stale": 0, "commands": 0, "late": 0}
    motors = (0.0, 0.0)
    n = 0
    while True:
        due = start + n * period
        if due >= start + seconds - _EPS:
            break
        io.wait_until(due)
        if io.clock() > due + period:
            counters["late"] += 1
        counters["ticks"] += 1
        frame = io.read_frame()
        if frame is None or frame is last:
            counters["stale"] += 1
        else:
            last = frame
            counters["frames"] += 1
            if index is None:
                index = _input_index(network, names, len(frame.readings))
            x = np.asarray(frame.readings, dtype=float)[index]
            out = network.outputs(x, previous)
            previous = out if network.recurrent else None
            m = network.motor_values(out)
            motors = (float(m[0]), float(m[1]))
            io.write_motors(*motors)
            counters["commands"] += 1
        n += 1
    io.wait_until(start + seconds)
    return {**counters, "seconds": io.clock() - start, "last_motors": motors}


def wall_sleep_until(clock, t: float, sleep=time.sleep) -> None:
    """Sleep until clock() >= t (for links on the host's clock)."""
    while True:
        left = t - clock()
        if left <= 0:
            return
        sleep(min(left, 0.05))


__all__ = ["RobotIO", "SimulatedIO", "drive_loop", "wall_sleep_until", "write_units"]
