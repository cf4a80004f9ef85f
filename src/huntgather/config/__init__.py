"""Validated configuration: the world, robot and controller files a user writes.

Each ``load_*_config`` takes a path or an already-parsed mapping and returns a frozen
pydantic model; anything wrong raises :class:`ConfigError` with a one-line message
naming the file, the field and what was expected.
"""

from huntgather.config.base import ConfigModel, read_yaml, validate
from huntgather.config.controller_file import (
    DEFAULT_INPUTS,
    SCHEMA_VERSION,
    ControllerConfig,
    controller_to_yaml,
    dump_controller_config,
    load_controller_config,
)
from huntgather.config.errors import (
    DID_YOU_MEAN,
    DUPLICATE_KEY,
    MAPPING_SOURCE,
    MISSING_FIELD,
    NO_SUCH_FILE,
    NOT_A_FILE,
    NOT_A_MAPPING,
    NOT_READABLE,
    NOT_YAML,
    UNKNOWN_KEY,
    ConfigError,
    FieldProblem,
)
from huntgather.config.robot_file import (
    DEFAULT_SENSORS,
    MotorConfig,
    RobotConfig,
    SensorConfig,
    load_robot_config,
)
from huntgather.config.world_file import (
    ArenaConfig,
    DiscObstacle,
    Obstacle,
    PolygonObstacle,
    RandomConfig,
    SegmentObstacle,
    StartConfig,
    TargetConfig,
    WorldConfig,
    load_world_config,
)

__all__ = [
    "DEFAULT_INPUTS",
    "DEFAULT_SENSORS",
    "DID_YOU_MEAN",
    "DUPLICATE_KEY",
    "MAPPING_SOURCE",
    "MISSING_FIELD",
    "NOT_A_FILE",
    "NOT_A_MAPPING",
    "NOT_READABLE",
    "NOT_YAML",
    "NO_SUCH_FILE",
    "SCHEMA_VERSION",
    "UNKNOWN_KEY",
    "ArenaConfig",
    "ConfigError",
    "ConfigModel",
    "ControllerConfig",
    "DiscObstacle",
    "FieldProblem",
    "MotorConfig",
    "Obstacle",
    "PolygonObstacle",
    "RandomConfig",
    "RobotConfig",
    "SegmentObstacle",
    "SensorConfig",
    "StartConfig",
    "TargetConfig",
    "WorldConfig",
    "controller_to_yaml",
    "dump_controller_config",
    "load_controller_config",
    "load_robot_config",
    "load_world_config",
    "read_yaml",
    "validate",
]
