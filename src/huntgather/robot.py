"""The differential-drive robot: geometry, motor models and exact kinematics (paper §2)."""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from huntgather.config import RobotConfig, load_robot_config

F64 = NDArray[np.float64]

#: The simulator's step, seconds (paper §2: "each step of the simulator lasting only 10 ms").
DT = 0.010
OBSTACLE, TARGET = 0, 1
PROXIMITY, PRESENCE = 0, 1


@dataclass(frozen=True)
class Robot:
    """A robot's configuration, with its sensors as arrays for the vectorised sensor code."""

    config: RobotConfig

    @cached_property
    def names(self) -> list[str]:
        """Sensor names in reading order."""
        return [s.name for s in self.config.sensors]

    @cached_property
    def n_sensors(self) -> int:
        """How many readings a sensor frame has."""
        return len(self.config.sensors)

    @cached_property
    def kind(self) -> NDArray[np.int8]:
        """OBSTACLE or TARGET for each sensor."""
        return np.array([OBSTACLE if s.kind == "obstacle" else TARGET for s in self.config.sensors])

    @cached_property
    def mount(self) -> F64:
        """Mount points in the robot frame, (S, 2)."""
        return np.array([s.mount for s in self.config.sensors], dtype=float)

    @cached_property
    def direction(self) -> F64:
        """Beam axes relative to the heading, radians, (S,)."""
        return np.array([s.direction for s in self.config.sensors])

    @cached_property
    def half_beam(self) -> F64:
        """Half the beam width, radians, (S,)."""
        return np.array([s.beam / 2.0 for s in self.config.sensors])

    @cached_property
    def range(self) -> F64:
        """Sensor ranges, metres, (S,)."""
        return np.array([s.range for s in self.config.sensors])

    @cached_property
    def output(self) -> NDArray[np.int8]:
        """PROXIMITY or PRESENCE for each sensor."""
        return np.array(
            [PRESENCE if s.output == "presence" else PROXIMITY for s in self.config.sensors]
        )

    @cached_property
    def reliability(self) -> F64:
        """Probability that a sensor reports the truth in a frame, (S,)."""
        return np.array([s.reliability for s in self.config.sensors])

    def body_centre(self, pose: F64) -> tuple[F64, F64]:
        """Centre of the body disc for poses (..., 3)."""
        off = self.config.body_offset
        return pose[..., 0] + off * np.cos(pose[..., 2]), pose[..., 1] + off * np.sin(pose[..., 2])

    def front(self, pose: F64) -> tuple[F64, F64]:
        """Foremost point of the body for poses (..., 3)."""
        reach = self.config.body_offset + self.config.body_radius
        return (
            pose[..., 0] + reach * np.cos(pose[..., 2]),
            pose[..., 1] + reach * np.sin(pose[..., 2]),
        )

    def wheel_targets(self, motors: F64) -> F64:
        """Wheel speeds (m/s) commanded by motor values (..., 2): linear, clipped to [-1, 1]."""
        return self.config.max_wheel_speed * np.clip(motors, -1.0, 1.0)

    def motor_response(self, wheels: F64, motors: F64, dt: float = DT) -> F64:
        """Wheel speeds over the next step, given the current ones and the motor command.

        `ideal` motors follow the command at once. `first_order` motors follow it through a lag
        with time constant tau, discretised exactly for a command held over the step.
        """
        target = self.wheel_targets(motors)
        if self.config.motor.model == "ideal":
            return target
        alpha = 1.0 - np.exp(-dt / self.config.motor.tau)
        return wheels + alpha * (target - wheels)


def load_robot(source: str | os.PathLike[str] | Mapping[str, Any] | Robot | None = None) -> Robot:
    """Load and validate a robot file; no argument gives the paper's default robot."""
    if isinstance(source, Robot):
        return source
    return Robot(load_robot_config(source))


def integrate(pose: F64, left: F64, right: F64, wheel_base: float, dt: float) -> F64:
    """Move poses (..., 3) for dt seconds with constant wheel speeds: an exact arc.

    The chord of a circular arc of turn w*dt has length v*dt*sinc(w*dt/2) and points along the
    mean heading, which is exact for any turn rate, including none (a straight line) and a spin
    on the spot (v = 0).
    """
    v = 0.5 * (left + right)
    w = (right - left) / wheel_base
    half = 0.5 * w * dt
    chord = v * dt * np.sinc(half / np.pi)
    mid = pose[..., 2] + half
    out = np.empty(np.broadcast_shapes(pose.shape, (*np.shape(v), 3)))
    out[..., 0] = pose[..., 0] + chord * np.cos(mid)
    out[..., 1] = pose[..., 1] + chord * np.sin(mid)
    out[..., 2] = pose[..., 2] + w * dt
    return out
