"""The robot file (``robots/*.yaml``): body, wheels, motors and sensors.

Every field is optional; the defaults are the paper's robot (see SPEC, "The robot"
and "Sensors"). Lengths are metres in the robot frame (x forward from the axle
midpoint, y to the robot's left); angles in the file are degrees, left positive.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from huntgather.config.base import ConfigModel, Coordinate, Point, read_yaml, validate
from huntgather.config.errors import FieldProblem
from huntgather.config.limits import LIMITS, bounded
from huntgather.files import by_name

__all__ = [
    "DEFAULT_SENSORS",
    "MotorConfig",
    "RobotConfig",
    "SensorConfig",
    "load_robot_config",
]

Probability = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0, le=1)]
BeamWidth = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0, le=180)]
Angle = Annotated[float, bounded("angle")]
Rate = Annotated[float, bounded("rate")]
Weight = Annotated[float, bounded("weight")]
MAX_SENSORS = int(LIMITS["sensors"].high)


class MotorConfig(ConfigModel):
    """How a wheel follows its motor command.

    ``ideal``: wheel speed = max_wheel_speed × clip(u, -1, 1), at once.
    ``first_order``: the wheel speed follows that value through a first-order lag
    with time constant ``tau`` seconds.
    """

    model: Literal["ideal", "first_order"] = "ideal"
    tau: Annotated[float, bounded("tau")] = 0.4


class SensorConfig(ConfigModel):
    """One sensor: a sector with its apex at ``mount``, seeing one kind of object.

    ``output: proximity`` reads ``1 - d/range`` for the closest object inside the
    sector (0 when none); ``output: presence`` reads 1 when anything is inside, else 0.
    With ``reliability`` p < 1 each reading is the truth with probability p and the
    opposite otherwise (presence sensors). ``rate_hz`` None means every step.
    """

    name: Annotated[str, Field(strict=True, min_length=1)]
    kind: Literal["obstacle", "target"]
    direction_deg: Angle = 0.0
    beam_deg: BeamWidth = 60.0
    range: Annotated[float, bounded("sensor_range")] = 1.0
    mount: Point = (0.18, 0.0)
    output: Literal["proximity", "presence"] = "proximity"
    reliability: Probability = 1.0
    rate_hz: Rate | None = None

    @property
    def direction(self) -> float:
        """The sensor's direction relative to the heading, in radians (left positive)."""
        return math.radians(self.direction_deg)

    @property
    def beam(self) -> float:
        """The full beam width, in radians."""
        return math.radians(self.beam_deg)


DEFAULT_SENSORS: tuple[SensorConfig, ...] = (
    SensorConfig(name="obstacle_left", kind="obstacle", direction_deg=15.0),
    SensorConfig(name="obstacle_right", kind="obstacle", direction_deg=-15.0),
    SensorConfig(name="target_left", kind="target", direction_deg=15.0),
    SensorConfig(name="target_right", kind="target", direction_deg=-15.0),
)
"""The paper's sensors, in the default controller input order."""


def _default_sensors() -> list[SensorConfig]:
    """A fresh list of the default sensors."""
    return list(DEFAULT_SENSORS)


class RobotConfig(ConfigModel):
    """A whole robot file.

    The pose is the axle midpoint; the body is a disc of ``body_radius`` whose centre
    lies ``body_offset`` ahead of the axle. ``controller_rate_hz`` None means the
    controller runs every simulation step (10 ms); ``learning_rate_hz`` likewise for the
    learning loop while a teacher drives. ``commands`` maps each teacher command (forward,
    left, right, stop, reverse, ...) to the target value of every unit; None gives the
    defaults for one or two units per motor (huntgather.teach.commands).
    """

    name: Annotated[str, Field(strict=True)] | None = None
    body_radius: Annotated[float, bounded("body_radius")] = 0.10
    body_offset: Coordinate = 0.08
    wheel_base: Annotated[float, bounded("wheel_base")] = 0.20
    max_wheel_speed: Annotated[float, bounded("wheel_speed")] = 0.30
    motor: MotorConfig = MotorConfig()
    sensors: Annotated[list[SensorConfig], Field(min_length=1, max_length=MAX_SENSORS)] = Field(
        default_factory=_default_sensors
    )
    controller_rate_hz: Rate | None = None
    learning_rate_hz: Rate | None = None
    commands: dict[str, Annotated[list[Weight], Field(min_length=1)]] | None = None

    @model_validator(mode="after")
    def _commands_agree(self) -> RobotConfig:
        if self.commands:
            widths = {len(v) for v in self.commands.values()}
            if len(widths) > 1:
                raise FieldProblem(
                    ("commands",), "expected the same number of unit targets for every command"
                )
        return self

    @model_validator(mode="after")
    def _unique_names(self) -> RobotConfig:
        seen: dict[str, int] = {}
        for i, sensor in enumerate(self.sensors):
            if sensor.name in seen:
                raise FieldProblem(
                    ("sensors", i, "name"),
                    f"duplicate sensor name {sensor.name!r} (also sensors[{seen[sensor.name]}])",
                )
            seen[sensor.name] = i
        return self

    @property
    def sensor_names(self) -> list[str]:
        """The sensors' names, in order."""
        return [sensor.name for sensor in self.sensors]


def load_robot_config(
    source: str | os.PathLike[str] | Mapping[str, Any] | None = None,
) -> RobotConfig:
    """Read and validate a robot file (or mapping); no argument gives the default robot.

    Args:
        source: Path to a YAML file, an already-parsed mapping, or None.

    Returns:
        The validated robot.

    Raises:
        ConfigError: The file is missing, not YAML, or does not describe a valid robot.
    """
    if source is None:
        return RobotConfig()
    data, label = read_yaml(by_name("robots", source))
    return validate(RobotConfig, data, label)
