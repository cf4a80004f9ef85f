"""The differential-drive robot: geometry, motor models and exact kinematics (paper §2)."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from huntgather.config import RobotConfig, SensorConfig, load_robot_config
from huntgather.files import by_name
from huntgather.kernels import constants as k
from huntgather.kernels import kinematics, sensing
from huntgather.kernels.constants import (
    B_ALPHA,
    B_IDEAL,
    B_MAX_SPEED,
    OBSTACLE,
    PRESENCE,
    PROXIMITY,
    TARGET,
)

F64 = NDArray[np.float64]

#: The simulator's step, seconds (paper §2: "each step of the simulator lasting only 10 ms").
DT = 0.010
__all__ = [
    "BLANK",
    "DT",
    "OBSTACLE",
    "PRESENCE",
    "PROXIMITY",
    "TARGET",
    "Robot",
    "check_inputs",
    "integrate",
    "load_robot",
]


@dataclass(frozen=True)
class Robot:
    """A robot's configuration, with its sensors as arrays for the vectorised sensor code.

    Attributes:
        config: The validated robot file.
        source: The file it came from, as given ("" for the default robot or a mapping); for
            messages, not compared.
    """

    config: RobotConfig
    source: str = field(default="", compare=False)

    def check_inputs(self, inputs: Sequence[str], controller: str = "") -> None:
        """Refuse a controller whose inputs this robot has no sensor for (see check_inputs)."""
        if self.source:
            robot = f"the robot {self.source}"
        else:
            robot = "the default robot" if self.config == RobotConfig() else "the robot"
        check_inputs(inputs, self.names, controller, robot)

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
    def _sensor_terms(self) -> dict[bool, tuple[F64, NDArray[np.bool_], F64, NDArray[np.bool_]]]:
        table = self.sensor_table
        return {flag: sensing.sensor_terms(table, flag) for flag in (True, False)}

    def sensor_terms(
        self, as_readings: bool
    ) -> tuple[F64, NDArray[np.bool_], F64, NDArray[np.bool_]]:
        """`kernels.sensing.sensor_terms` of the sensor table, made once per robot."""
        return self._sensor_terms[bool(as_readings)]

    @cached_property
    def reliability(self) -> F64:
        """Probability that a sensor reports the truth in a frame, (S,)."""
        return np.array([s.reliability for s in self.config.sensors])

    def check_fits(self, width: float, height: float) -> None:
        """Refuse, in one line, an arena too small for the body: every step would be a collision.

        Too small: the body's diameter is not less than the arena's shorter side.
        """
        r = self.config.body_radius
        if 2.0 * r >= min(width, height):
            raise ValueError(
                f"the robot's body (radius {r:g} m) does not fit in the arena "
                f"({width:g} m x {height:g} m)"
            )

    @cached_property
    def sensor_table(self) -> F64:
        """The sensors as the compiled kernels take them: one row each, columns S_*."""
        return sensor_table(self.config.sensors)

    def body_table(self, dt: float = DT) -> F64:
        """Body and drive as the compiled kernels take them, for steps of dt."""
        if dt == DT:
            return self._body_table
        return body_table(self.config, dt)

    @cached_property
    def _body_table(self) -> F64:
        return body_table(self.config, DT)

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
        wheels, motors = np.broadcast_arrays(np.asarray(wheels, float), np.asarray(motors, float))
        shape = wheels.shape
        p = self.body_table(dt)
        out = np.empty(wheels.size)
        kinematics.wheel_speeds(
            np.ascontiguousarray(wheels).reshape(-1),
            np.ascontiguousarray(motors).reshape(-1),
            float(p[B_MAX_SPEED]),
            float(p[B_ALPHA]),
            bool(p[B_IDEAL]),
            out,
        )
        return out.reshape(shape)


def load_robot(source: str | os.PathLike[str] | Mapping[str, Any] | Robot | None = None) -> Robot:
    """Load and validate a robot file; no argument gives the paper's default robot."""
    if isinstance(source, Robot):
        return source
    if source is None or isinstance(source, Mapping):
        return Robot(load_robot_config(source))
    found = by_name("robots", source)  # a path: source is not a mapping here
    label = "" if isinstance(found, Mapping) else os.fspath(found)
    return Robot(load_robot_config(source), label)


#: How a sensor mismatch names the blank network a command teaches when given no controller.
BLANK = "the blank network (no --controller)"


def check_inputs(
    inputs: Sequence[str], sensors: Sequence[str], controller: str = "", robot: str = "the robot"
) -> None:
    """Refuse a controller with an input the robot has no sensor for, in one line naming both.

    Args:
        inputs: The controller's inputs (its file's ``inputs`` field).
        sensors: The robot's sensor names.
        controller: The controller's file or preset name, as given ("" if unknown).
        robot: The robot, in words ("the robot robots/corgi.yaml", "the default robot").

    Raises:
        ValueError: e.g. ``c.yaml: inputs: 'sonar' is not a sensor of the default robot (its
            sensors: obstacle_left, ...)``.
    """
    missing = [name for name in inputs if name not in sensors]
    if missing:
        raise ValueError(
            f"{controller or 'controller'}: inputs: {missing[0]!r} is not a sensor of {robot} "
            f"(its sensors: {', '.join(sensors)})"
        )


def integrate(pose: F64, left: F64, right: F64, wheel_base: float, dt: float) -> F64:
    """Move poses (..., 3) for dt seconds with constant wheel speeds: an exact arc.

    The chord of a circular arc of turn w*dt has length v*dt*sinc(w*dt/2) and points along the
    mean heading, which is exact for any turn rate, including none (a straight line) and a spin
    on the spot (v = 0). The arithmetic is the engine's kernel (kernels.kinematics.arc).
    """
    pose = np.asarray(pose, dtype=float)
    shape = np.broadcast_shapes(pose.shape, (*np.shape(left), 3), (*np.shape(right), 3))
    lead = shape[:-1]
    flat = np.ascontiguousarray(np.broadcast_to(pose, shape)).reshape(-1, 3)
    lf = np.ascontiguousarray(np.broadcast_to(np.asarray(left, dtype=float), lead)).reshape(-1)
    rf = np.ascontiguousarray(np.broadcast_to(np.asarray(right, dtype=float), lead)).reshape(-1)
    out = np.empty_like(flat)
    kinematics.arcs(flat, lf, rf, float(wheel_base), float(dt), out)
    return out.reshape(shape)


def sensor_table(sensors: Sequence[SensorConfig]) -> F64:
    """Sensors as the kernels take them: one row each, columns S_* (robot frame)."""
    rows = []
    for i, s in enumerate(sensors):
        right, left = s.direction - s.beam / 2.0, s.direction + s.beam / 2.0
        lo, hi = _group_run(sensors, i)
        g_right, g_span = group_wedge([(t.direction, t.beam) for t in sensors[lo:hi]])
        slack = k.WEDGE_SLACK if g_span < math.pi - 1e-6 else math.inf
        g_left = g_right + g_span
        rows.append(
            [
                s.mount[0],
                s.mount[1],
                math.cos(right),
                math.sin(right),
                math.cos(left),
                math.sin(left),
                s.range,
                k.TARGET if s.kind == "target" else k.OBSTACLE,
                k.PRESENCE if s.output == "presence" else k.PROXIMITY,
                math.cos(g_right),
                math.sin(g_right),
                math.cos(g_left),
                math.sin(g_left),
                slack,
            ]
        )
    return np.array(rows, dtype=float).reshape(-1, k.N_SENSOR_COLUMNS)


def _group_run(sensors: Sequence[SensorConfig], i: int) -> tuple[int, int]:
    """The run of consecutive sensors around sensor i that share its mount and kind."""
    key = (sensors[i].mount, sensors[i].kind)
    lo, hi = i, i + 1
    while lo > 0 and (sensors[lo - 1].mount, sensors[lo - 1].kind) == key:
        lo -= 1
    while hi < len(sensors) and (sensors[hi].mount, sensors[hi].kind) == key:
        hi += 1
    return lo, hi


def group_wedge(beams: Sequence[tuple[float, float]]) -> tuple[float, float]:
    """The narrowest wedge holding every (direction, beam) sector: its right edge and span.

    The sensing kernel skips objects wholly outside a group's wedge (when it is convex) before
    the per-sensor tests.
    """
    best = (0.0, math.inf)
    for d, b in beams:
        start = d - b / 2.0
        span = max(((e - f / 2.0 - start) % math.tau) + f for e, f in beams)
        if span < best[1]:
            best = (start, span)
    return best


def body_table(cfg: RobotConfig, dt: float) -> F64:
    """A robot's body and drive for steps of dt seconds, entries B_*."""
    ideal = cfg.motor.model == "ideal"
    out = np.zeros(k.N_BODY)
    out[k.B_RADIUS] = cfg.body_radius
    out[k.B_OFFSET] = cfg.body_offset
    out[k.B_REACH] = cfg.body_offset + cfg.body_radius
    out[k.B_WHEEL_BASE] = cfg.wheel_base
    out[k.B_MAX_SPEED] = cfg.max_wheel_speed
    # First-order lag: the fraction of the gap to the command closed in one step.
    out[k.B_ALPHA] = 1.0 if ideal else 1.0 - math.exp(-dt / cfg.motor.tau)
    out[k.B_IDEAL] = ideal
    out[k.B_STENCIL] = math.ceil(cfg.body_radius / k.COVERAGE_CELL) + 1
    return out
