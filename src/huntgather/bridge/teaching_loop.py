"""Teaching through the bridge: the same online learning, on any RobotIO (simulator or robot).

A command source (a person's keys or joystick, or a script) is asked for a command at every
control tick: a command name, or graded wheel targets (one number in [-1, 1] per motor). The
robot is driven by the unit targets that stand for it through the network's fixed motor matrix
while the network learns, exactly as in the simulator's `Lesson`. With no command the network
drives and nothing is learned (watching). On a real robot the pose is unknown, so samples carry
(0, 0, 0) and the recording's notes say so.
"""

from __future__ import annotations

import os
from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np

from huntgather.bridge.io import RobotIO
from huntgather.config.limits import check, check_seed
from huntgather.sim.network import Network
from huntgather.sim.robot import Robot
from huntgather.teach.commands import targets_for, targets_from_wheels
from huntgather.teach.defaults import ROBOT_RATE_HZ
from huntgather.teach.online import Learning
from huntgather.teach.settings import TeachingSettings

#: A command source: given the readings and the robot's time, the command to teach (a name or
#: graded wheel targets), or None.
CommandSource = Callable[[np.ndarray, float], str | np.ndarray | None]
_EPS = 1e-9


def unit_inputs(network: Network, x: np.ndarray, previous: np.ndarray) -> np.ndarray:
    """The units' inputs at a tick: the readings, then the previous outputs if recurrent."""
    return np.concatenate([x, previous]) if network.recurrent else x


def teach_tick(
    io: RobotIO,
    learning: Learning,
    x: np.ndarray,
    previous: np.ndarray,
    command: str | np.ndarray | None,
    t: float,
    tag: str | None = "robot",
    seen: deque[np.ndarray] | None = None,
) -> np.ndarray:
    """One control tick on a new frame: drive by the command and learn, or let the network drive.

    Args:
        io: the robot; its motors get ``network.motors @ out``.
        learning: the learning (its network's shape, command table and samples).
        x: the frame's readings in the network's input order.
        previous: the unit outputs of the last tick (the recurrent inputs).
        command: the command to teach: a command name, or graded wheel targets (one number
            per motor, clipped to [-1, 1]), turned into unit targets by `targets_from_wheels`
            and recorded as command "graded" with the wheels beside them; or None: the network
            drives and nothing is learned.
        t: the sample's time, seconds.
        tag: the sample's tag in the recording.
        seen: for a reaction delay of k ticks, the inputs of the ticks before (a deque of
            maxlen k + 1): this tick's inputs are added, and the target is learned with the
            oldest, what was seen k ticks ago; until k ticks have been seen nothing is learned.
            None: no delay, the target is learned with this tick's inputs.

    Returns:
        The unit outputs driven this tick (the targets of the command, or the network's).
    """
    network = learning.template
    inputs = unit_inputs(network, x, previous)
    if seen is not None:
        seen.append(inputs)
    if command is None:
        out = learning.unit_outputs(inputs)
    else:
        wheels = None
        if isinstance(command, str):
            out = targets_for(learning.table, command)
        else:
            wheels = np.clip(np.asarray(command, dtype=float), -1.0, 1.0)
            out = targets_from_wheels(network.motors, network.threshold, wheels)
            command = "graded"
        if seen is None or len(seen) == seen.maxlen:
            shown = inputs if seen is None else seen[0]
            pose = np.asarray(io.pose, dtype=float) if hasattr(io, "pose") else np.zeros(3)
            learning.learn(t, pose, shown, command, out, tag=tag, wheels=wheels)
    left, right = network.motors @ out
    io.write_motors(float(left), float(right))
    return out


def teach_loop(
    io: RobotIO,
    robot: Robot,
    network: Network,
    rule: str,
    eta: float,
    commands: CommandSource,
    seconds: float,
    rate_hz: float = ROBOT_RATE_HZ,
    init: str = "network",
    record: str | os.PathLike[str] | None = None,
    seed: int = 0,
) -> tuple[Learning, dict[str, Any]]:
    """Teach a network on a robot for `seconds` of the robot's clock, one sample per tick.

    Args:
        io: the robot (or `SimulatedIO`); its frames' readings are in `robot`'s sensor order.
        robot: the robot's description (sensor names, the command table).
        network: the network to teach (and, with init="network", its starting weights).
        rule: the learning rule, as in `huntgather.teach.lesson.teach`.
        eta: the learning rate, as there.
        commands: the command source, asked once per tick.
        seconds: how long to teach.
        rate_hz: learning ticks per second (the paper's robot: about 8).
        init: "network", "zero" or "random" initial weights.
        record: a recording file written as the session happens.
        seed: seeds random initial weights.

    Returns:
        The learning (its `network`, samples and weights history) and counters.
    """
    check("seconds", seconds, "seconds")
    check("rate", rate_hz, "rate_hz")
    check_seed(seed)
    has_pose = hasattr(io, "pose")
    learning = Learning(
        robot,
        network,
        TeachingSettings(rule=rule, eta=eta, init=init),
        np.random.default_rng(seed),
        record,
        seed=seed,
        notes={"driver": "bridge", "pose": "simulated" if has_pose else "unknown (zeros)"},
    )
    counters = {"ticks": 0, "samples": 0, "watched": 0, "stale": 0}
    previous = np.zeros(network.n_units)
    period, start, last, n = 1.0 / rate_hz, io.clock(), None, 0
    try:
        while start + n * period < start + seconds - _EPS:
            io.wait_until(start + n * period)
            n += 1
            counters["ticks"] += 1
            frame = io.read_frame()
            if frame is None or frame is last:
                counters["stale"] += 1
                continue
            last = frame
            x = np.asarray(frame.readings, dtype=float)[learning.index]
            command = commands(x, io.clock() - start)
            previous = teach_tick(io, learning, x, previous, command, io.clock() - start)
            counters["watched" if command is None else "samples"] += 1
        io.wait_until(start + seconds)
    finally:
        learning.close()
    return learning, counters
