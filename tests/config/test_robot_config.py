"""Tests for the robot file: defaults, the paper robot, and the error messages."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from huntgather.config import (
    DEFAULT_SENSORS,
    MISSING_FIELD,
    NO_SUCH_FILE,
    NOT_YAML,
    ConfigError,
    RobotConfig,
    SensorConfig,
    load_robot_config,
)

REPO = Path(__file__).resolve().parents[2]

SPEC_ROBOT = """\
body_radius: 0.10
body_offset: 0.08          # body centre ahead of the axle
wheel_base: 0.20
max_wheel_speed: 0.30      # m/s at motor value 1
motor: {model: ideal}      # or {model: first_order, tau: 0.4}
sensors:
  - {name: obstacle_left,  kind: obstacle, direction_deg: 15,  beam_deg: 60, range: 1.0, mount: [0.18, 0.0]}
  - {name: obstacle_right, kind: obstacle, direction_deg: -15, beam_deg: 60, range: 1.0, mount: [0.18, 0.0]}
  - {name: target_left,    kind: target,   direction_deg: 15,  beam_deg: 60, range: 1.0, mount: [0.18, 0.0]}
  - {name: target_right,   kind: target,   direction_deg: -15, beam_deg: 60, range: 1.0, mount: [0.18, 0.0]}
"""  # noqa: E501


def sensor(**extra: object) -> dict:
    """A valid sensor mapping, with overrides."""
    return {"name": "s", "kind": "target", **extra}


def error_for(data: dict) -> ConfigError:
    """Validate a mapping that must fail and return the error."""
    with pytest.raises(ConfigError) as info:
        load_robot_config(data)
    assert "\n" not in str(info.value)
    assert info.value.source == "<mapping>"
    return info.value


def test_default_robot_equals_paper_yaml() -> None:
    assert load_robot_config(REPO / "robots" / "paper.yaml") == load_robot_config()


def test_spec_example_equals_default(tmp_path: Path) -> None:
    path = tmp_path / "r.yaml"
    path.write_text(SPEC_ROBOT, encoding="utf-8")
    assert load_robot_config(str(path)) == RobotConfig()


def test_defaults() -> None:
    robot = load_robot_config()
    assert (robot.body_radius, robot.body_offset, robot.wheel_base) == (0.10, 0.08, 0.20)
    assert robot.max_wheel_speed == 0.30
    assert (robot.motor.model, robot.motor.tau) == ("ideal", 0.4)
    assert robot.controller_rate_hz is None
    assert robot.sensor_names == ["obstacle_left", "obstacle_right", "target_left", "target_right"]
    assert robot.sensors == list(DEFAULT_SENSORS)
    assert load_robot_config({}) == robot


def test_default_sensor_layout() -> None:
    left, right = DEFAULT_SENSORS[0], DEFAULT_SENSORS[1]
    assert [s.kind for s in DEFAULT_SENSORS] == ["obstacle", "obstacle", "target", "target"]
    assert left.direction == pytest.approx(math.radians(15))
    assert right.direction == pytest.approx(math.radians(-15))
    for s in DEFAULT_SENSORS:
        assert s.beam == pytest.approx(math.radians(60))
        assert (s.range, s.mount, s.output, s.reliability, s.rate_hz) == (
            1.0,
            (0.18, 0.0),
            "proximity",
            1.0,
            None,
        )


def test_real_robot_style_sensors() -> None:
    robot = load_robot_config(
        {
            "motor": {"model": "first_order", "tau": 0.5},
            "sensors": [
                sensor(name="ball_left", output="presence", reliability=0.82, rate_hz=9),
                sensor(name="ball_right", output="presence", reliability=0.82, rate_hz=9),
            ],
            "controller_rate_hz": 8,
        }
    )
    assert robot.motor.model == "first_order" and robot.motor.tau == 0.5
    assert robot.sensors[0] == SensorConfig(
        name="ball_left", kind="target", output="presence", reliability=0.82, rate_hz=9.0
    )
    assert robot.controller_rate_hz == 8.0


def test_duplicate_sensor_names() -> None:
    err = error_for({"sensors": [sensor(name="a"), sensor(name="b"), sensor(name="a")]})
    assert err.field == "sensors[2].name"
    assert err.problem == "duplicate sensor name 'a' (also sensors[0])"


def test_at_least_one_sensor() -> None:
    err = error_for({"sensors": []})
    assert (err.field, err.problem) == ("sensors", "expected at least 1 item, got 0")


@pytest.mark.parametrize(
    ("extra", "field", "problem"),
    [
        ({"beam_deg": 200}, "beam_deg", "expected a number <= 180, got 200"),
        ({"beam_deg": 0}, "beam_deg", "expected a number > 0, got 0"),
        ({"range": -1}, "range", "expected a number > 0, got -1"),
        ({"reliability": 1.5}, "reliability", "expected a number <= 1, got 1.5"),
        ({"reliability": -0.1}, "reliability", "expected a number >= 0, got -0.1"),
        ({"rate_hz": 0}, "rate_hz", "expected a number >= 0.01, got 0"),
        ({"mount": [0.1]}, "mount", "expected 2 values, got 1"),
        ({"mount": [0.1, 0, 0]}, "mount", "expected 2 values, got 3"),
        ({"kind": "wall"}, "kind", "expected one of 'obstacle', 'target', got 'wall'"),
        ({"output": "range"}, "output", "expected one of 'proximity', 'presence', got 'range'"),
        ({"direction_deg": "left"}, "direction_deg", "expected a number, got 'left'"),
        ({"name": 3}, "name", "expected a string, got 3"),
    ],
)
def test_bad_sensor_values(extra: dict, field: str, problem: str) -> None:
    err = error_for({"sensors": [sensor(name="ok"), sensor(**extra)]})
    assert (err.field, err.problem) == (f"sensors[1].{field}", problem)


def test_missing_sensor_fields() -> None:
    err = error_for({"sensors": [{"kind": "target"}]})
    assert str(err) == f"<mapping>: sensors[0].name: {MISSING_FIELD}"
    err = error_for({"sensors": [{"name": "a"}]})
    assert err.field == "sensors[0].kind"


def test_unknown_keys_suggest() -> None:
    err = error_for({"sensors": [sensor(relability=0.5)]})
    assert err.field == "sensors[0]"
    assert err.problem == "unknown key 'relability' (did you mean 'reliability'?)"
    err = error_for({"motor": {"model": "first_order", "tua": 1}})
    assert str(err) == "<mapping>: motor: unknown key 'tua' (did you mean 'tau'?)"
    err = error_for({"wheelbase": 0.2})
    assert str(err) == "<mapping>: unknown key 'wheelbase' (did you mean 'wheel_base'?)"


@pytest.mark.parametrize(
    ("data", "field", "problem"),
    [
        ({"body_radius": 0}, "body_radius", "expected a number > 0, got 0"),
        ({"wheel_base": -0.2}, "wheel_base", "expected a number >= 0.01, got -0.2"),
        ({"max_wheel_speed": "fast"}, "max_wheel_speed", "expected a number, got 'fast'"),
        (
            {"motor": {"model": "servo"}},
            "motor.model",
            "expected one of 'ideal', 'first_order', got 'servo'",
        ),
        ({"motor": {"tau": 0}}, "motor.tau", "expected a number >= 0.001, got 0"),
        ({"controller_rate_hz": -8}, "controller_rate_hz", "expected a number >= 0.01, got -8"),
        ({"sensors": "all"}, "sensors", "expected a list, got 'all'"),
        ({"motor": "ideal"}, "motor", "expected a mapping, got 'ideal'"),
    ],
)
def test_bad_robot_values(data: dict, field: str, problem: str) -> None:
    err = error_for(data)
    assert (err.field, err.problem) == (field, problem)


def test_file_errors(tmp_path: Path) -> None:
    missing = str(tmp_path / "nope.yaml")
    with pytest.raises(ConfigError, match=f"^{missing}: {NO_SUCH_FILE}$"):
        load_robot_config(missing)
    bad = tmp_path / "bad.yaml"
    bad.write_text("sensors: [{name: a, kind: target}\n", encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_robot_config(bad)
    assert str(info.value).startswith(f"{bad}: {NOT_YAML} (line ")
    listed = tmp_path / "list.yaml"
    listed.write_text("[1, 2]\n", encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_robot_config(listed)
    assert str(info.value) == f"{listed}: expected a mapping at the top level, got list"
    with pytest.raises(ConfigError) as info:
        load_robot_config(tmp_path)
    assert info.value.problem == "expected a file, got a directory"


def test_error_names_file_and_field(tmp_path: Path) -> None:
    path = tmp_path / "r.yaml"
    path.write_text("sensors:\n  - {name: a, kind: target, range: 0}\n", encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_robot_config(str(path))
    assert str(info.value) == f"{path}: sensors[0].range: expected a number > 0, got 0"
