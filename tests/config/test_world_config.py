"""Tests for the world file: loading, defaults, and the error messages."""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import pytest

from huntgather.config import (
    DID_YOU_MEAN,
    MAPPING_SOURCE,
    MISSING_FIELD,
    NO_SUCH_FILE,
    NOT_YAML,
    UNKNOWN_KEY,
    ConfigError,
    DiscObstacle,
    PolygonObstacle,
    SegmentObstacle,
    WorldConfig,
    load_world_config,
    read_yaml,
    validate,
)

REPO = Path(__file__).resolve().parents[2]

SPEC_WORLD = """\
name: paper-arena                     # optional
arena: {width: 4.0, height: 4.0}      # walls along the boundary; origin at the lower-left corner
obstacles:
  - {shape: disc, x: 1.0, y: 2.0, radius: 0.2}
  - {shape: segment, from: [0.5, 0.5], to: [1.5, 0.5]}
  - {shape: polygon, points: [[2.0, 2.0], [2.5, 2.0], [2.5, 2.4]]}
  - {shape: disc, x: 3.0, y: 1.0, radius: 0.1, velocity: [0.05, 0.0]}   # a dynamic obstacle
targets:
  - {x: 3.0, y: 3.0}                  # radius defaults to 0.04
start: {x: 0.5, y: 0.5, heading_deg: 45}
random: {obstacles: 6, targets: 3}    # optional: extra objects placed from the run's seed
"""


def write(tmp_path: Path, text: str, name: str = "x.yaml") -> str:
    """Write a world file and return its path as a string."""
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def error_for(data: dict) -> ConfigError:
    """Validate a mapping that must fail and return the error."""
    with pytest.raises(ConfigError) as info:
        load_world_config(data)
    err = info.value
    assert "\n" not in str(err)
    assert str(err).startswith(MAPPING_SOURCE + ": ")
    return err


def disc(**extra: object) -> dict:
    """A valid disc obstacle, with overrides."""
    return {"shape": "disc", "x": 1.0, "y": 1.0, "radius": 0.2, **extra}


@pytest.mark.parametrize("path", sorted((REPO / "worlds").glob("*.yaml")), ids=lambda p: p.name)
def test_repo_worlds_load(path: Path) -> None:
    assert isinstance(load_world_config(path), WorldConfig)


def test_repo_world_examples_exist() -> None:
    names = {p.name for p in (REPO / "worlds").glob("*.yaml")}
    assert {"paper-arena.yaml", "random.yaml", "dynamic.yaml"} <= names


def test_paper_arena_contents() -> None:
    world = load_world_config(REPO / "worlds" / "paper-arena.yaml")
    assert (world.arena.width, world.arena.height) == (4.0, 4.0)
    assert len(world.targets) == 2
    assert {type(o) for o in world.obstacles} == {DiscObstacle, SegmentObstacle, PolygonObstacle}
    assert world.start.pose == pytest.approx((0.5, 0.5, math.pi / 4))


def test_random_and_dynamic_examples() -> None:
    random_world = load_world_config(REPO / "worlds" / "random.yaml")
    assert random_world.obstacles == [] and random_world.targets == []
    assert random_world.random is not None
    assert (random_world.random.obstacles, random_world.random.targets) == (6, 3)
    dynamic = load_world_config(REPO / "worlds" / "dynamic.yaml")
    assert any(o.velocity is not None for o in dynamic.obstacles if isinstance(o, DiscObstacle))
    assert any(t.waypoints is not None for t in dynamic.targets)


def test_spec_example_loads(tmp_path: Path) -> None:
    world = load_world_config(write(tmp_path, SPEC_WORLD))
    assert world.name == "paper-arena"
    segment = world.obstacles[1]
    assert isinstance(segment, SegmentObstacle)
    assert segment.start == (0.5, 0.5) and segment.end == (1.5, 0.5)
    assert world.obstacles[3].dynamic and not world.obstacles[0].dynamic
    assert world.targets[0].radius == 0.04


def test_defaults_and_empty_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="the file is empty"):
        load_world_config(write(tmp_path, ""))
    world = load_world_config({})
    assert world == WorldConfig()
    assert world.walls and world.gather == "rest" and world.on_gather == "remove"
    assert not world.end_on_collision and world.random is None
    assert world.start.heading == pytest.approx(math.radians(45))


def test_segment_accepts_python_names() -> None:
    world = load_world_config(
        {"obstacles": [{"shape": "segment", "start": [0.0, 1.0], "end": [1.0, 1.0]}]}
    )
    dumped = world.obstacles[0].model_dump(by_alias=True)
    assert dumped == {"shape": "segment", "from": (0.0, 1.0), "to": (1.0, 1.0)}


def test_clockwise_polygon_is_stored_counter_clockwise() -> None:
    clockwise = [[1.0, 1.0], [1.0, 2.0], [2.0, 2.0], [2.0, 1.0]]
    world = load_world_config({"obstacles": [{"shape": "polygon", "points": clockwise}]})
    points = world.obstacles[0].points
    assert points == [tuple(p) for p in reversed(clockwise)]
    area2 = sum(
        points[i - 1][0] * points[i][1] - points[i][0] * points[i - 1][1]
        for i in range(len(points))
    )
    assert area2 > 0


def test_counter_clockwise_polygon_kept() -> None:
    ccw = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0]]
    world = load_world_config({"obstacles": [{"shape": "polygon", "points": ccw}]})
    assert world.obstacles[0].points == [tuple(p) for p in ccw]


def test_error_attributes_and_format(tmp_path: Path) -> None:
    path = write(tmp_path, "obstacles:\n  - {shape: disc, x: 1, y: 1, radius: -1}\n")
    with pytest.raises(ConfigError) as info:
        load_world_config(path)
    err = info.value
    assert isinstance(err, ValueError)
    assert (err.source, err.field) == (path, "obstacles[0].radius")
    assert err.problem == "expected a number > 0, got -1"
    assert str(err) == f"{path}: obstacles[0].radius: expected a number > 0, got -1"


def test_unknown_key_suggests_close_one(tmp_path: Path) -> None:
    path = write(tmp_path, "obstacles:\n  - {shape: disc, x: 1, y: 1, radus: 0.2}\n")
    with pytest.raises(ConfigError) as info:
        load_world_config(path)
    expected = UNKNOWN_KEY.format(key="radus") + DID_YOU_MEAN.format(suggestion="radius")
    assert str(info.value) == f"{path}: obstacles[0]: {expected}"


def test_unknown_key_alias_suggested() -> None:
    err = error_for({"obstacles": [{"shape": "segment", "form": [0, 0], "to": [1, 1]}]})
    assert err.field == "obstacles[0]"
    assert "'form'" in err.problem and "did you mean 'from'?" in err.problem


def test_unknown_top_level_key() -> None:
    err = error_for({"arenna": {}})
    assert str(err) == "<mapping>: unknown key 'arenna' (did you mean 'arena'?)"
    err = error_for({"zzzzzz": 1})
    assert err.problem == "unknown key 'zzzzzz'"


def test_missing_required_field() -> None:
    err = error_for({"targets": [{"y": 1.0}]})
    assert str(err) == f"<mapping>: targets[0].x: {MISSING_FIELD}"


def test_bad_shape_and_missing_shape() -> None:
    err = error_for({"obstacles": [disc(shape="circle")]})
    assert err.field == "obstacles[0].shape"
    assert err.problem == "expected one of 'disc', 'segment', 'polygon', got 'circle'"
    err = error_for({"obstacles": [{"x": 1, "y": 1, "radius": 0.2}]})
    assert err.field == "obstacles[0].shape"
    assert err.problem.startswith(MISSING_FIELD)


@pytest.mark.parametrize(
    ("value", "problem"),
    [
        ("a", "expected a number, got 'a'"),
        (True, "expected a number, got true"),
        (None, "expected a number, got null"),
        (float("nan"), "expected a finite number, got nan"),
        ([1], "expected a number, got list"),
    ],
)
def test_bad_number(value: object, problem: str) -> None:
    err = error_for({"obstacles": [disc(), disc(x=value)]})
    assert (err.field, err.problem) == ("obstacles[1].x", problem)


def test_wrong_container_types() -> None:
    assert error_for({"obstacles": {"shape": "disc"}}).problem == "expected a list, got mapping"
    assert error_for({"arena": [4, 4]}).problem == "expected a mapping, got list"
    err = error_for({"obstacles": [{"shape": "segment", "from": [0, 0, 0], "to": [1, 1]}]})
    assert (err.field, err.problem) == ("obstacles[0].from", "expected 2 values, got 3")
    err = error_for({"obstacles": [{"shape": "segment", "from": [0], "to": [1, 1]}]})
    assert (err.field, err.problem) == ("obstacles[0].from", "expected 2 values, got 1")


def test_not_yaml(tmp_path: Path) -> None:
    path = write(tmp_path, "arena:\n  width: 4\n    height: [1\n")
    with pytest.raises(ConfigError) as info:
        load_world_config(path)
    message = str(info.value)
    assert message.startswith(f"{path}: {NOT_YAML} (line 3, column ")
    assert "\n" not in message


def test_duplicate_key_is_an_error(tmp_path: Path) -> None:
    path = write(tmp_path, "arena: {width: 4}\narena: {width: 3}\n")
    with pytest.raises(ConfigError) as info:
        load_world_config(path)
    assert str(info.value).startswith(f"{path}: {NOT_YAML} (line 2, column 1)")
    assert "duplicate key 'arena'" in str(info.value)


def test_no_such_file(tmp_path: Path) -> None:
    path = str(tmp_path / "missing.yaml")
    with pytest.raises(ConfigError) as info:
        load_world_config(path)
    assert str(info.value) == f"{path}: {NO_SUCH_FILE}"


def test_top_level_not_a_mapping(tmp_path: Path) -> None:
    path = write(tmp_path, "- 1\n- 2\n")
    with pytest.raises(ConfigError) as info:
        load_world_config(path)
    assert str(info.value) == f"{path}: expected a mapping at the top level, got list"


def test_velocity_and_waypoints_together() -> None:
    err = error_for({"obstacles": [disc(velocity=[0.1, 0], waypoints=[[1, 1], [2, 2]])]})
    assert err.field == "obstacles[0]"
    assert "velocity" in err.problem and "waypoints" in err.problem


def test_waypoints_need_a_second_point() -> None:
    err = error_for({"targets": [{"x": 1, "y": 1, "waypoints": []}]})
    assert (err.field, err.problem) == ("targets[0].waypoints", "expected at least 1 item, got 0")
    err = error_for({"targets": [{"x": 1, "y": 1, "waypoints": [[1, 1], [1, 1]]}]})
    assert err.field == "targets[0].waypoints"
    assert "other than (x, y)" in err.problem
    world = load_world_config({"targets": [{"x": 1, "y": 1, "waypoints": [[2, 1]]}]})
    assert world.targets[0].waypoints == [(2.0, 1.0)]


def test_speed_must_be_positive() -> None:
    err = error_for({"targets": [{"x": 1, "y": 1, "speed": 0, "waypoints": [[1, 1], [2, 2]]}]})
    assert (err.field, err.problem) == ("targets[0].speed", "expected a number > 0, got 0")


def test_dynamic_property() -> None:
    world = load_world_config(
        {"targets": [{"x": 1, "y": 1}, {"x": 1, "y": 1, "velocity": [0.1, 0.0]}]}
    )
    assert [t.dynamic for t in world.targets] == [False, True]


@pytest.mark.parametrize(
    ("points", "fragment"),
    [
        ([[0.5, 0.5], [1.5, 1.5], [1.5, 0.5], [0.5, 1.5]], "convex"),
        ([[0.5, 0.5], [1.5, 0.5], [3.0, 0.5]], "line"),
        ([[0.5, 0.5], [0.5, 0.5], [1.5, 1.5]], "same point"),
        ([[1, 1], [2, 1], [2, 2], [1.5, 1.2], [1, 2]], "convex"),
    ],
)
def test_bad_polygons(points: list, fragment: str) -> None:
    err = error_for({"obstacles": [{"shape": "polygon", "points": points}]})
    assert err.field == "obstacles[0].points"
    assert fragment in err.problem


def test_star_polygon_rejected() -> None:
    star = [
        (2 + math.cos(math.radians(90 + 144 * k)), 2 + math.sin(math.radians(90 + 144 * k)))
        for k in range(5)
    ]
    err = error_for({"obstacles": [{"shape": "polygon", "points": star}]})
    assert "convex" in err.problem


def test_polygon_too_few_points() -> None:
    err = error_for({"obstacles": [{"shape": "polygon", "points": [[0, 0], [1, 1]]}]})
    assert (err.field, err.problem) == ("obstacles[0].points", "expected at least 3 items, got 2")


def test_zero_length_segment() -> None:
    err = error_for({"obstacles": [{"shape": "segment", "from": [1, 1], "to": [1, 1]}]})
    assert err.field == "obstacles[0]"
    assert "length > 0" in err.problem


def test_start_outside_arena() -> None:
    err = error_for({"start": {"x": 5.0}})
    assert err.field == "start"
    assert "inside the arena" in err.problem and "(5, 0.5)" in err.problem


def test_objects_outside_arena_name_their_index() -> None:
    err = error_for({"obstacles": [disc(), disc(x=3.9)]})
    assert err.field == "obstacles[1]"
    assert "inside the arena" in err.problem
    err = error_for({"obstacles": [{"shape": "segment", "from": [0, 0], "to": [4.5, 0]}]})
    assert err.field == "obstacles[0].to"
    err = error_for({"obstacles": [{"shape": "polygon", "points": [[1, 1], [5, 1], [1, 2]]}]})
    assert err.field == "obstacles[0].points[1]"
    err = error_for({"targets": [{"x": 1, "y": 1}, {"x": -1, "y": 1}]})
    assert err.field == "targets[1]"
    err = error_for({"targets": [{"x": 1, "y": 1, "waypoints": [[1, 1], [1, 9]]}]})
    assert err.field == "targets[0].waypoints[1]"


def test_objects_along_the_walls_are_inside() -> None:
    world = load_world_config(
        {
            "arena": {"width": 2, "height": 1},
            "obstacles": [
                {"shape": "segment", "from": [0, 0], "to": [2, 0]},
                disc(x=1.8, y=0.8),
            ],
        }
    )
    assert len(world.obstacles) == 2


def test_arena_must_be_positive() -> None:
    err = error_for({"arena": {"width": 0}})
    assert (err.field, err.problem) == ("arena.width", "expected a number > 0, got 0")


def test_random_config() -> None:
    err = error_for({"random": {"obstacle_radius": [0.3, 0.1]}})
    assert err.field == "random.obstacle_radius"
    err = error_for({"random": {"obstacles": 1.5}})
    assert (err.field, err.problem) == ("random.obstacles", "expected a whole number, got 1.5")
    err = error_for({"random": {"targets": -1}})
    assert (err.field, err.problem) == ("random.targets", "expected a number >= 0, got -1")
    err = error_for({"random": {"obstacle": 3}})
    assert err.problem == "unknown key 'obstacle' (did you mean 'obstacles'?)"
    world = load_world_config({"random": {"obstacles": 2, "polygons": True}})
    assert world.random is not None and world.random.polygons
    assert world.random.clearance == 0.3 and world.random.target_radius == 0.04


def test_literals_and_booleans() -> None:
    err = error_for({"gather": "sit"})
    assert (err.field, err.problem) == ("gather", "expected one of 'rest', 'touch', got 'sit'")
    err = error_for({"on_gather": "keep"})
    assert err.problem == "expected one of 'remove', 'replace', got 'keep'"
    err = error_for({"walls": "yes"})
    assert (err.field, err.problem) == ("walls", "expected true or false, got 'yes'")


def test_models_are_frozen() -> None:
    world = load_world_config({})
    with pytest.raises(ValueError):
        world.walls = False  # type: ignore[misc]


def test_path_like_source(tmp_path: Path) -> None:
    path = tmp_path / "x.yaml"
    path.write_text("arena: {width: -1}\n", encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_world_config(path)
    assert info.value.source == str(path)


def test_read_yaml_copies_mappings_and_validate_labels() -> None:
    given = {"targets": [{"x": 1.0, "y": 1.0}]}
    data, label = read_yaml(given)
    assert (data, label) == (given, MAPPING_SOURCE)
    data["targets"].append({"x": 2.0})
    assert len(given["targets"]) == 1
    with pytest.raises(ConfigError) as info:
        validate(WorldConfig, [1, 2], "w.yaml")
    assert str(info.value) == "w.yaml: expected a mapping at the top level, got list"


def test_error_pickles() -> None:
    err = ConfigError("w.yaml", "arena.width", "expected a number > 0, got 0")
    again = pickle.loads(pickle.dumps(err))
    assert (again.source, again.field, again.problem, str(again)) == (
        err.source,
        err.field,
        err.problem,
        str(err),
    )
