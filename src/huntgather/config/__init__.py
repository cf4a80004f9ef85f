"""Validated configuration: the world, robot and controller files a user writes.

Each ``load_*_config`` takes a path or an already-parsed mapping and returns a frozen
pydantic model; anything wrong raises :class:`ConfigError` with a one-line message
naming the file, the field and what was expected.

The names load their modules on first use (PEP 562), so that a command's ``--help``, which
needs only the limits table, does not pay for pydantic's models of every file.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from huntgather.lazy import lazy_exports

if TYPE_CHECKING:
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

#: Each exported name and the module that defines it, imported when the name is first read.
_EXPORTS = {
    "ConfigModel": "huntgather.config.base",
    "read_yaml": "huntgather.config.base",
    "validate": "huntgather.config.base",
    "DEFAULT_INPUTS": "huntgather.config.controller_file",
    "SCHEMA_VERSION": "huntgather.config.controller_file",
    "ControllerConfig": "huntgather.config.controller_file",
    "controller_to_yaml": "huntgather.config.controller_file",
    "dump_controller_config": "huntgather.config.controller_file",
    "load_controller_config": "huntgather.config.controller_file",
    "DID_YOU_MEAN": "huntgather.config.errors",
    "DUPLICATE_KEY": "huntgather.config.errors",
    "MAPPING_SOURCE": "huntgather.config.errors",
    "MISSING_FIELD": "huntgather.config.errors",
    "NO_SUCH_FILE": "huntgather.config.errors",
    "NOT_A_FILE": "huntgather.config.errors",
    "NOT_A_MAPPING": "huntgather.config.errors",
    "NOT_READABLE": "huntgather.config.errors",
    "NOT_YAML": "huntgather.config.errors",
    "UNKNOWN_KEY": "huntgather.config.errors",
    "ConfigError": "huntgather.config.errors",
    "FieldProblem": "huntgather.config.errors",
    "DEFAULT_SENSORS": "huntgather.config.robot_file",
    "MotorConfig": "huntgather.config.robot_file",
    "RobotConfig": "huntgather.config.robot_file",
    "SensorConfig": "huntgather.config.robot_file",
    "load_robot_config": "huntgather.config.robot_file",
    "ArenaConfig": "huntgather.config.world_file",
    "DiscObstacle": "huntgather.config.world_file",
    "Obstacle": "huntgather.config.world_file",
    "PolygonObstacle": "huntgather.config.world_file",
    "RandomConfig": "huntgather.config.world_file",
    "SegmentObstacle": "huntgather.config.world_file",
    "StartConfig": "huntgather.config.world_file",
    "TargetConfig": "huntgather.config.world_file",
    "WorldConfig": "huntgather.config.world_file",
    "load_world_config": "huntgather.config.world_file",
}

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


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, __all__)
