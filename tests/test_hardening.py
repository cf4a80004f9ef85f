"""Hardening: one test per class of bad input, the limits table against docs/limits.md, and fuzzing.

docs/limits.md is the oracle for the ranges: its table is parsed here and every bound is checked
from both sides against ``config.limits.check`` and, through the CLI, against every numeric
option.

The fuzz suite's size: the distinct bad inputs these tests (and test_hardening_check's) refuse,
by class, are counted from their case lists into ``BAD_INPUT_COUNTS`` when this module is
imported, and the count is appended to this docstring; ``test_the_fuzz_suite_s_size_and_breadth``
requires at least 249 of them across world, robot, controller and bindings files, recordings and
command-line options (the issue's count), besides the Python API's and the derandomized
hypothesis examples.
"""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path

import numpy as np
import pytest
import typer
from hypothesis import given, settings
from hypothesis import strategies as st

from huntgather.cli import app
from huntgather.cli.option_limits import OPTION_LIMITS, numeric_options, with_limits
from huntgather.config import (
    ConfigError,
    load_controller_config,
    load_robot_config,
    load_world_config,
    read_yaml,
)
from huntgather.config.limits import (
    LIMITS,
    MAX_DEPTH,
    MEMORY_BUDGET,
    LimitError,
    check,
    check_array,
    check_memory,
)
from huntgather.config.reading import UnreadableFile, read_regular
from huntgather.files import shipped_dir
from huntgather.sim.network import Network
from huntgather.teach.recording import RecordingError, load_recording

DOCS = Path(__file__).resolve().parents[1] / "docs" / "limits.md"
ROW = re.compile(r"^\| `(\w+)` \| ([>≥]) (\S+) \| (\S+) \| (\S+) \| (real|whole) \|")


def _doc_rows() -> dict[str, tuple[bool, float, float, str, bool]]:
    """The docs' table: name -> (low excluded, low, high, unit, whole numbers only)."""
    rows = {}
    for line in DOCS.read_text(encoding="utf-8").splitlines():
        match = ROW.match(line)
        if match:
            name, op, low, high, unit, kind = match.groups()
            unit = "" if unit == "—" else unit
            number = int if kind == "whole" else float
            rows[name] = (op == ">", number(low), number(high), unit, kind == "whole")
    return rows


DOC_ROWS = _doc_rows()


def test_docs_table_is_the_limits_table() -> None:
    assert set(DOC_ROWS) == set(LIMITS)
    for name, (open_low, low, high, unit, whole) in DOC_ROWS.items():
        limit = LIMITS[name]
        assert (limit.open_low, limit.low, limit.high, limit.unit, limit.integer) == (
            open_low,
            low,
            high,
            unit,
            whole,
        ), name
    text = DOCS.read_text(encoding="utf-8")
    assert f"{MEMORY_BUDGET} bytes" in text and f"| `MAX_DEPTH` | {MAX_DEPTH} |" in text


@pytest.mark.parametrize("name", sorted(DOC_ROWS))
def test_each_bound_from_both_sides(name: str) -> None:
    open_low, low, high, _, whole = DOC_ROWS[name]
    if whole:
        low_i, high_i = int(low), int(high)
        assert check(name, low_i) == low_i and check(name, high_i) == high_i
        for beyond in (low_i - 1, high_i + 1):
            with pytest.raises(LimitError, match=f"^{name}: expected a whole number"):
                check(name, beyond, name)
        with pytest.raises(LimitError):
            check(name, low_i + 0.5)  # not truncated
        return
    assert check(name, high) == high
    with pytest.raises(LimitError, match=f"^{name}: expected a finite number"):
        check(name, math.nextafter(high, math.inf), name)
    inside = math.nextafter(low, math.inf)
    assert check(name, inside) == inside
    if open_low:
        with pytest.raises(LimitError):
            check(name, low)
    else:
        assert check(name, low) == low
        with pytest.raises(LimitError):
            check(name, math.nextafter(low, -math.inf))
    for bad in (math.nan, math.inf, -math.inf, True, "1", 10**400):
        with pytest.raises(LimitError):
            check(name, bad)


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_check_agrees_with_the_docs_on_any_float(value: float) -> None:
    open_low, low, high, _, _ = DOC_ROWS["sensor_range"]
    inside = math.isfinite(value) and (value > low if open_low else value >= low) and value <= high
    try:
        assert check("sensor_range", value) == value and inside
    except LimitError:
        assert not inside


def test_every_shipped_file_is_accepted() -> None:
    for path in shipped_dir("worlds").glob("*.yaml"):
        load_world_config(path)
    for path in shipped_dir("robots").glob("*.yaml"):
        load_robot_config(path)
    for path in shipped_dir("controllers").glob("*.yaml"):
        load_controller_config(path)


# Segfaults: numbers the kernels cannot take never reach them.

CONTROLLER = {"units": "linear", "weights": [[0.0] * 4, [0.0] * 4]}


CONTROLLER_BADS, CONTROLLER_FIELDS = (
    [1e308, -1e7, math.nan, math.inf],
    ["weights", "bias", "motors"],
)


@pytest.mark.parametrize("bad", CONTROLLER_BADS)
@pytest.mark.parametrize("field", CONTROLLER_FIELDS)
def test_controller_numbers_out_of_range_are_refused(field: str, bad: float) -> None:
    data = dict(CONTROLLER, bias=[0.0, 0.0], motors=[[1.0, 0.0], [0.0, 1.0]])
    data[field] = [[bad, *row[1:]] for row in data[field]] if field != "bias" else [bad, 0.0]
    with pytest.raises(ConfigError) as caught:
        load_controller_config(data)
    assert caught.value.field == f"{field}[0]" + ("[0]" if field != "bias" else "")


def _net(**changes):
    args = dict(units="linear", inputs=["a", "b"], weights=np.zeros((2, 2)), bias=np.zeros(2))
    args.update(changes)
    return Network(**args)


NETWORK_CASES = [
    (dict(units="bogus"), "units: expected 'linear' or 'threshold'"),
    (dict(weights=np.array([[np.nan, 0.0], [0.0, 0.0]])), "weights[0][0]: expected"),
    (dict(bias=np.array([0.0, 1e308])), "bias[1]: expected"),
    (dict(motors=np.array([[np.inf, 0.0], [0.0, 1.0]])), "motors[0][0]: expected"),
    (dict(motors=np.ones((3, 2))), "motors must be 2 x 2"),
    (dict(motors=np.ones((2, 3))), "motors must be 2 x 2"),
]


@pytest.mark.parametrize("changes, words", NETWORK_CASES)
def test_network_refuses_bad_units_numbers_and_shapes(changes: dict, words: str) -> None:
    with pytest.raises(ValueError) as caught:
        _net(**changes)
    assert words in str(caught.value)


def test_env_refuses_bad_motor_matrix_and_fractional_frame_skip() -> None:
    from huntgather.envs.hunt_gather import HuntGatherEnv

    with pytest.raises(LimitError, match="motor_matrix"):
        HuntGatherEnv(action_type="units", motor_matrix=[[np.nan, 0.0], [0.0, 1.0]])
    with pytest.raises(LimitError, match="frame_skip"):
        HuntGatherEnv(frame_skip=2.5)


def test_sense_and_run_refuse_non_finite_input() -> None:
    from huntgather.sim.presets import load_controller
    from huntgather.sim.robot import load_robot
    from huntgather.sim.runner import run, sense
    from huntgather.sim.world import load_world

    world, robot = load_world("paper-arena"), load_robot()
    with pytest.raises(LimitError, match=r"^pose"):
        sense(world, robot, (math.nan, 1.0, 0.0))
    with pytest.raises(LimitError, match="heading"):
        sense(world, robot, (1.0, 1.0, math.inf))
    with pytest.raises(LimitError, match=r"^seconds"):
        run(world, robot, load_controller("paper-fig2"), math.inf)
    with pytest.raises(LimitError, match=r"^seed"):
        run(world, robot, load_controller("paper-fig2"), 1.0, seed=-1)


# Hangs and silent nonsense in files: each names its field.


NUMBER_CASES = [
        (load_world_config, {"arena": {"width": 1e308}}, "arena.width"),
        (load_world_config, {"random": {"targets": 10**8}}, "random.targets"),
        (load_world_config, {"start": {"heading_deg": 1e300}}, "start.heading_deg"),
        (load_robot_config, {"max_wheel_speed": 1e300}, "max_wheel_speed"),
        (load_robot_config, {"wheel_base": 1e-300}, "wheel_base"),
        (load_robot_config, {"learning_rate_hz": 1e-300}, "learning_rate_hz"),
        (load_robot_config, {"sensors": [{"name": "a", "kind": "target", "range": 1e300}]},
         "sensors[0].range"),
        (load_robot_config, {"sensors": [{"name": f"s{i}", "kind": "target"} for i in range(2000)]},
         "sensors"),
]  # fmt: skip


@pytest.mark.parametrize("loader, data, field", NUMBER_CASES)
def test_numbers_that_hang_or_mean_nothing_name_their_field(loader, data, field) -> None:
    with pytest.raises(ConfigError) as caught:
        loader(data)
    assert caught.value.field == field


# Random placement that cannot fit: the world file, the field and what did not fit.

PLACEMENT_CASES = [
    # Never fits, whatever the seed: refused when the file is read.
    (
        "random: {targets: 2, target_radius: 1.9}",
        "random.targets",
        "a random target of radius 1.9 m with clearance 0.3 m does not fit in the 4 m x 4 m",
    ),
    (
        "random: {obstacles: 1, obstacle_radius: [1.8, 1.9]}",
        "random.obstacles",
        "a random obstacle of radius 1.8 m",
    ),
    (
        "arena: {width: 0.5, height: 9}\nstart: {x: 0.25, y: 1}\nrandom: {targets: 1}",
        "random.targets",
        "in the 0.5 m x 9 m arena",
    ),
    ("random: {obstacles: 2, clearance: 2}", "random.obstacles", "with clearance 2 m does not fit"),
    # Depends on the draws: refused when the seed's layout is made.
    (
        "arena: {width: 2, height: 2}\nrandom: {obstacles: 400}",
        "random.obstacles",
        "could not place a disc of radius",
    ),
    (
        "arena: {width: 2, height: 2}\nrandom: {obstacles: 2, targets: 400}",
        "random.targets",
        "of 400: could not place a disc of radius 0.04 m without overlaps after 2000 tries",
    ),
    (
        "arena: {width: 2, height: 2}\nrandom: {obstacles: 3, obstacle_radius: [0.2, 1.5]}",
        "random.obstacles",
        "obstacle 1 of 3: a disc of radius 1.028 m with clearance 0.3 m does not fit in the 2 m",
    ),
    (
        "arena: {width: 2, height: 2}\nrandom: {obstacles: 300, polygons: true}",
        "random.obstacles",
        "could not place",
    ),
]


@pytest.mark.parametrize("text, field, words", PLACEMENT_CASES)
def test_placement_that_cannot_fit_names_the_file_field_and_object(
    tmp_path: Path, cli, text: str, field: str, words: str
) -> None:
    path = tmp_path / "crowded.yaml"
    path.write_text(text + "\n")
    code, _, err = cli(["run", "--world", str(path), "--seconds", "0.01", "--out", str(tmp_path)])
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert lines[0].startswith(f"error: {path}: {field}: ") and words in lines[0], err


def test_placement_errors_name_the_world_in_the_python_api(tmp_path: Path) -> None:
    from huntgather.sim.world import PlacementError, load_world

    path = tmp_path / "w.yaml"
    path.write_text("arena: {width: 2, height: 2}\nrandom: {obstacles: 400}\n")
    world = load_world(path)
    for rng in (np.random.default_rng(0), np.random.Generator(np.random.MT19937(0))):
        with pytest.raises(PlacementError, match=rf"^{re.escape(str(path))}: random.obstacles: "):
            world.populate(rng)
    with pytest.raises(PlacementError, match=r"^<mapping>: random.obstacles: obstacle \d+ of 400"):
        load_world({"arena": {"width": 2, "height": 2}, "random": {"obstacles": 400}}).populate(
            np.random.default_rng(0)
        )


# A controller whose inputs the robot lacks: both files and the inputs field.

MISMATCH_COMMANDS = [
    ["run", "--world", "paper-arena", "--seconds", "0.1", "--out", "{out}"],
    ["eval", "--worlds", "1", "--seconds", "0.1"],
    ["teach", "--world", "paper-arena", "--samples", "1", "--out", "{out}"],
    ["robot", "--udp", "127.0.0.1:9", "--seconds", "0.1"],
    ["drive", "--no-record"],
]


@pytest.mark.parametrize("default_robot", [False, True])
@pytest.mark.parametrize("argv", MISMATCH_COMMANDS, ids=lambda argv: argv[0])
def test_sensor_mismatch_names_both_files_and_the_inputs_field(
    tmp_path: Path, cli, argv: list[str], default_robot: bool
) -> None:
    controller = tmp_path / "c.yaml"
    controller.write_text(
        "units: linear\ninputs: [sonar, target_left]\nweights: [[0, 0], [0, 0]]\n"
    )
    robot = tmp_path / "r.yaml"
    robot.write_text(
        "sensors: [{name: target_left, kind: target}, {name: lidar, kind: obstacle}]\n"
    )
    argv = [a.format(out=tmp_path / "out") for a in argv] + ["--controller", str(controller)]
    sensors = "(its sensors: obstacle_left, obstacle_right, target_left, target_right)"
    if not default_robot:
        argv += ["--robot", str(robot)]
        sensors = "(its sensors: target_left, lidar)"
    code, _, err = cli(argv)
    which = "the default robot" if default_robot else f"the robot {robot}"
    assert code == 2 and err.strip().splitlines() == [
        f"error: {controller}: inputs: 'sonar' is not a sensor of {which} {sensors}"
    ], err


def test_sensor_mismatch_in_the_python_api() -> None:
    from huntgather.sim.robot import load_robot
    from huntgather.sim.runner import run
    from huntgather.sim.world import load_world

    net = _net(inputs=["sonar", "target_left"])
    with pytest.raises(
        ValueError, match=r"^controller: inputs: 'sonar' is not a sensor of the default robot \(its"
    ):
        run(load_world("paper-arena"), load_robot(), net, 0.1)


# Seeds: one check (config.limits.check_seed), one message, for every way in.

SEED_WORDS = "expected a whole number >= 0 and <= 9223372036854775807, got"
BAD_SEEDS = [-1, 2.5, 2**63, True, "3", math.nan, None]


def _seed_entries():
    from huntgather.envs.hunt_gather import HuntGatherEnv
    from huntgather.envs.vector import HuntGatherVectorEnv
    from huntgather.evaluate.evaluation import evaluate_controller, run_seeds
    from huntgather.evaluate.sweep import run_sweep
    from huntgather.sim.presets import load_controller
    from huntgather.sim.robot import load_robot
    from huntgather.sim.runner import run, run_batch, sense
    from huntgather.sim.world import load_world

    world, robot, net = load_world("paper-arena"), load_robot(), load_controller("paper-fig2")
    return {
        "run": ("seed", lambda s: run(world, robot, net, 0.1, seed=s)),
        "run_batch": ("seeds[0]", lambda s: run_batch([world], robot, net, 0.1, [s])),
        "sense": ("seed", lambda s: sense(world, robot, (1.0, 1.0, 0.0), seed=s)),
        "env.reset": ("seed", lambda s: HuntGatherEnv().reset(seed=s)),
        "vector.reset": ("seed[0]", lambda s: HuntGatherVectorEnv(2).reset(seed=[s, 1])),
        "evaluate_controller": ("seed", lambda s: evaluate_controller(net, robot, 1, 0.1, seed=s)),
        "run_seeds": ("seeds[0]", lambda s: run_seeds(world, robot, net, 0.1, [s])),
        "run_sweep": (
            "seeds[0]",
            lambda s: run_sweep({"n": net}, robot, [0], [None], [s], 0.1),
        ),
    }


SEED_ENTRIES = [
    "run", "run_batch", "sense", "env.reset", "vector.reset", "evaluate_controller", "run_seeds",
    "run_sweep",
]  # fmt: skip


@pytest.mark.parametrize("seed", BAD_SEEDS, ids=repr)
@pytest.mark.parametrize("entry", SEED_ENTRIES)
def test_a_bad_seed_is_one_message_at_every_entry(entry: str, seed) -> None:
    if seed is None and entry in ("env.reset", "vector.reset"):
        return  # None: a fresh seed from the OS, as Gymnasium's contract says
    where, call = _seed_entries()[entry]
    with pytest.raises(LimitError) as caught:
        call(seed)
    assert str(caught.value).startswith(f"{where}: {SEED_WORDS}"), str(caught.value)


@pytest.mark.parametrize("seed", ["-1", "9223372036854775808"])
@pytest.mark.parametrize("command", ["run", "eval", "sweep", "teach", "drive"])
def test_a_bad_seed_option_is_the_same_message(cli, command: str, seed: str) -> None:
    code, _, err = cli([command, *NEEDS.get((command,), []), "--seed", seed])
    assert code == 2 and err.strip() == f"error: --seed: {SEED_WORDS} {seed}", err


def test_the_last_seed_of_an_evaluation_is_checked_too(cli) -> None:
    code, _, err = cli(["eval", "--seed", str(2**63 - 1), "--worlds", "2", "--seconds", "0.1"])
    assert code == 2 and "the last world's seed): " + SEED_WORDS in err, err


# Checks the limits table owns: the bridge, the live sessions, lessons, evaluations and the
# env refuse with the table's own words, not a comparison of their own.


def _owned_cases():
    from huntgather.bridge import SerialLink, SimulatedIO, UdpLink, drive_loop, teach_loop
    from huntgather.bridge.links import parse_udp_address
    from huntgather.envs.hunt_gather import HuntGatherEnv
    from huntgather.evaluate.evaluation import evaluate_controller
    from huntgather.evaluate.sweep import run_sweep, with_sensor_range
    from huntgather.sim.presets import load_controller
    from huntgather.sim.robot import load_robot
    from huntgather.sim.world import load_world
    from huntgather.teach.lesson import teach

    world, robot, net = load_world("paper-arena"), load_robot(), load_controller("paper-fig2")

    def sim():
        return SimulatedIO(world, robot, 0)

    def teach_with(**kw):
        return teach_loop(sim(), robot, net, "widrow-hoff", 0.01, lambda x, t: None, **kw)

    return {
        "drive_loop seconds": ("seconds", math.inf, "seconds", lambda v: drive_loop(sim(), net, v)),
        "drive_loop rate": (
            "rate",
            1e-300,
            "rate_hz",
            lambda v: drive_loop(sim(), net, 1.0, rate_hz=v),
        ),
        "teach_loop seconds": ("seconds", math.nan, "seconds", lambda v: teach_with(seconds=v)),
        "teach_loop rate": ("rate", 0.0, "rate_hz", lambda v: teach_with(seconds=1.0, rate_hz=v)),
        "teach_loop seed": ("seed", -1, "seed", lambda v: teach_with(seconds=1.0, seed=v)),
        "udp address port 0": ("port", 0, "--udp HOST:PORT", lambda v: parse_udp_address(f"h:{v}")),
        "udp address port": (
            "port",
            70000,
            "--udp HOST:PORT",
            lambda v: parse_udp_address(f"h:{v}"),
        ),
        "UdpLink port": ("port", 70000, "port", lambda v: UdpLink("127.0.0.1", v)),
        "UdpLink local port": (
            "local_port",
            70000,
            "local_port",
            lambda v: UdpLink("127.0.0.1", 9, local_port=v),
        ),
        "UdpLink timeout": (
            "link_period",
            0.0,
            "watchdog timeout",
            lambda v: UdpLink("127.0.0.1", 9, timeout=v),
        ),
        "UdpLink heartbeat": (
            "link_period",
            1e-9,
            "heartbeat",
            lambda v: UdpLink("127.0.0.1", 9, heartbeat=v),
        ),
        "SerialLink baud": ("baud", 10**9, "baud", lambda v: SerialLink("/dev/null", baud=v)),
        "SerialLink timeout": (
            "link_period",
            math.inf,
            "watchdog timeout",
            lambda v: SerialLink("/dev/null", timeout=v),
        ),
        "teach rounds": (
            "seconds",
            -1.0,
            "rounds",
            lambda v: teach(world, robot, net, "widrow-hoff", 0.01, 1, rounds=v),
        ),
        "evaluate worlds": (
            "worlds",
            0,
            "worlds",
            lambda v: evaluate_controller(net, robot, v, 1.0),
        ),
        "evaluate jobs": (
            "jobs",
            0,
            "jobs",
            lambda v: evaluate_controller(net, robot, 1, 1.0, jobs=v),
        ),
        "evaluate seconds": (
            "seconds",
            math.inf,
            "seconds",
            lambda v: evaluate_controller(net, robot, 1, v),
        ),
        "evaluate obstacles": (
            "random_objects",
            -1,
            "obstacles",
            lambda v: evaluate_controller(net, robot, 1, 1.0, obstacles=v),
        ),
        "sweep density": (
            "random_objects",
            10**5,
            "densities[0]",
            lambda v: run_sweep({"n": net}, robot, [v], [None], [0], 1.0),
        ),
        "sweep seconds": (
            "seconds",
            0.0,
            "seconds",
            lambda v: run_sweep({"n": net}, robot, [0], [None], [0], v),
        ),
        "sensor range": (
            "sensor_range",
            1e300,
            "sensor range",
            lambda v: with_sensor_range(robot, v),
        ),
        "env max_seconds": (
            "seconds",
            math.inf,
            "max_seconds",
            lambda v: HuntGatherEnv(max_seconds=v),
        ),
    }


OWNED_CASES = [
    "drive_loop seconds", "drive_loop rate", "teach_loop seconds", "teach_loop rate",
    "teach_loop seed", "udp address port 0", "udp address port", "UdpLink port",
    "UdpLink local port", "UdpLink timeout", "UdpLink heartbeat", "SerialLink baud",
    "SerialLink timeout", "teach rounds", "evaluate worlds", "evaluate jobs", "evaluate seconds",
    "evaluate obstacles", "sweep density", "sweep seconds", "sensor range", "env max_seconds",
]  # fmt: skip


@pytest.mark.parametrize("case", OWNED_CASES)
def test_checks_the_limits_table_owns_say_its_words(case: str) -> None:
    name, value, where, call = _owned_cases()[case]
    with pytest.raises(LimitError) as wanted:
        check(name, value, where)
    with pytest.raises(LimitError) as caught:
        call(value)
    assert str(caught.value) == str(wanted.value)


def test_bench_threads_are_checked_as_jobs(cli) -> None:
    code, _, err = cli(["bench", "--threads", "1,0"])
    assert (
        code == 2
        and err.strip() == "error: --threads: expected a whole number >= 1 and <= 1024, got 0"
    )


# World, robot and controller files: each bad field named.

WORLD_CASES = [
    ("arena: {width: 0}", "arena.width"),
    ("arena: {width: -1}", "arena.width"),
    ("arena: {width: 1001}", "arena.width"),
    ("arena: {height: .nan}", "arena.height"),
    ("arena: {height: '4'}", "arena.height"),
    ("arena: {height: true}", "arena.height"),
    ("arena: 4", "arena"),
    ("obstacles: [{shape: disc, x: 1, y: 1, radius: 0}]", "obstacles[0].radius"),
    ("obstacles: [{shape: disc, x: 1, y: 1, radius: 101}]", "obstacles[0].radius"),
    ("obstacles: [{shape: disc, x: 1.0e+4, y: 1, radius: 0.1}]", "obstacles[0].x"),
    ("obstacles: [{shape: disc, x: 9, y: 1, radius: 0.1}]", "obstacles[0]"),
    ("obstacles: [{shape: disc, x: 1, y: 1, radius: 0.1, velocity: [101, 0]}]",
     "obstacles[0].velocity[0]"),
    ("obstacles: [{shape: disc, x: 1, y: 1, radius: 0.1, waypoints: [[2, 2]], speed: 0}]",
     "obstacles[0].speed"),
    ("obstacles: [{shape: disc, x: 1, y: 1, radius: 0.1, waypoints: [[9, 2]]}]",
     "obstacles[0].waypoints[0]"),
    ("obstacles: [{shape: segment, from: [1, 1], to: [1, 1]}]", "obstacles[0]"),
    ("obstacles: [{shape: segment, from: [1, 1], to: [1, 90]}]", "obstacles[0].to"),
    ("obstacles: [{shape: polygon, points: [[0, 0], [1, 0]]}]", "obstacles[0].points"),
    ("obstacles: [{shape: polygon, points: [[1, 1], [2, 1], [3, 1]]}]", "obstacles[0].points"),
    ("obstacles: [{shape: blob}]", "obstacles[0].shape"),
    ("targets: [{x: 1, y: 1, radius: -0.1}]", "targets[0].radius"),
    ("targets: [{x: 1, y: 5}]", "targets[0]"),
    ("start: {x: 0, y: 1}", "start"),
    ("start: {heading_deg: .inf}", "start.heading_deg"),
    ("random: {obstacles: -1}", "random.obstacles"),
    ("random: {obstacles: 10001}", "random.obstacles"),
    ("random: {targets: 2.5}", "random.targets"),
    ("random: {clearance: -1}", "random.clearance"),
    ("random: {obstacle_radius: [0.3, 0.1]}", "random.obstacle_radius"),
    ("random: {target_radius: 0}", "random.target_radius"),
    ("gather: sometimes", "gather"),
    ("walls: 1", "walls"),
    ("arena: {widht: 4}", "arena"),
]  # fmt: skip

ROBOT_CASES = [
    ("body_radius: 0", "body_radius"),
    ("body_radius: 11", "body_radius"),
    ("wheel_base: 0", "wheel_base"),
    ("wheel_base: 11", "wheel_base"),
    ("max_wheel_speed: 0", "max_wheel_speed"),
    ("max_wheel_speed: .nan", "max_wheel_speed"),
    ("max_wheel_speed: 11", "max_wheel_speed"),
    ("body_offset: 1.0e+4", "body_offset"),
    ("motor: {model: first_order, tau: 0}", "motor.tau"),
    ("motor: {model: warp}", "motor.model"),
    ("controller_rate_hz: 0.001", "controller_rate_hz"),
    ("controller_rate_hz: 1.0e+4", "controller_rate_hz"),
    ("learning_rate_hz: .inf", "learning_rate_hz"),
    ("sensors: [{name: a, kind: target, range: 0}]", "sensors[0].range"),
    ("sensors: [{name: a, kind: target, range: 101}]", "sensors[0].range"),
    ("sensors: [{name: a, kind: target, direction_deg: 1.0e+5}]", "sensors[0].direction_deg"),
    ("sensors: [{name: a, kind: target, mount: [1.0e+4, 0]}]", "sensors[0].mount[0]"),
    ("sensors: [{name: a, kind: target, rate_hz: 1.0e-300}]", "sensors[0].rate_hz"),
    ("sensors: [{name: a, kind: sonar}]", "sensors[0].kind"),
    ("sensors: []", "sensors"),
    ("sensors: [{name: a, kind: target}, {name: a, kind: obstacle}]", "sensors[1].name"),
    ("sensor: []", ""),
]  # fmt: skip

CONTROLLER_FILE_CASES = [
    ("units: bogus\nweights: [[0, 0, 0, 0], [0, 0, 0, 0]]", "units"),
    ("units: linear\nweights: [[0, 0, 0], [0, 0, 0, 0]]", "weights[0]"),
    ("units: linear\nweights: []", "weights"),
    ("units: linear\nweights: [[0, 0, 0, 0], [0, 0, 0, 0]]\nbias: [0]", "bias"),
    ("units: linear\nweights: [[0, 0, 0, 0], [0, 0, 0, 0]]\nmask: [[1, 1], [1, 1]]", "mask[0]"),
    ("units: linear\nweights: [[0, 0, 0, 0], [0, 0, 0, 0]]\nmotors: [[1, 0, 0], [0, 1, 0]]",
     "motors[0]"),
    ("units: linear\ninputs: [a, b]\nweights: [[0, 0, 0, 0], [0, 0, 0, 0]]", "weights[0]"),
    ("units: linear\nweights: [[0, 0, 0, 0], [0, 0, 0, 0]]\nrecurrent: true", "weights[0]"),
    ("units: linear\nweights: [[true, 0, 0, 0], [0, 0, 0, 0]]", "weights[0][0]"),
    ("units: linear\nweights: [[1.0e+7, 0, 0, 0], [0, 0, 0, 0]]", "weights[0][0]"),
    ("units: linear\nweights: [[0, 0, 0, 0], [0, 0, 0, 0]]\nweigths: []", ""),
]  # fmt: skip

FILE_CASES = [
    *((load_world_config, text, field) for text, field in WORLD_CASES),
    *((load_robot_config, text, field) for text, field in ROBOT_CASES),
    *((load_controller_config, text, field) for text, field in CONTROLLER_FILE_CASES),
]


@pytest.mark.parametrize("loader, text, field", FILE_CASES)
def test_a_bad_field_is_one_line_naming_the_file_and_field(
    tmp_path: Path, loader, text: str, field: str
) -> None:
    path = tmp_path / "file.yaml"
    path.write_text(text + "\n")
    with pytest.raises(ConfigError) as caught:
        loader(path)
    assert caught.value.source == str(path) and "\n" not in str(caught.value)
    assert caught.value.field == field, str(caught.value)


# Loaders: regular files only, size and depth limits, keys.


def test_a_fifo_is_refused_without_blocking(tmp_path: Path) -> None:
    fifo = tmp_path / "world.yaml"
    os.mkfifo(fifo)
    with pytest.raises(ConfigError, match="expected a regular file, got a FIFO"):
        load_world_config(fifo)
    with pytest.raises(RecordingError, match="expected a regular file, got a FIFO"):
        load_recording(fifo)


def test_size_limit(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    path.write_text("a: 1\n" * 10)
    assert read_regular(path, limit=50) == path.read_bytes()
    with pytest.raises(UnreadableFile, match="more than the 49 byte limit"):
        read_regular(path, limit=49)


YAML_CASES = [
    ("a: " + "[" * 100_000 + "]" * 100_000, f"nested deeper than {MAX_DEPTH} levels"),
    ("? [1, 2]\n: 3\n", "expected a text key, got a list"),
    ("? {a: 1}\n: 3\n", "expected a text key, got a mapping"),
    ("", "the file is empty"),
    ("a: 1\na: 2\n", "duplicate key 'a'"),
]


@pytest.mark.parametrize("text, words", YAML_CASES)
def test_yaml_loader_refuses_with_one_line(tmp_path: Path, text: str, words: str) -> None:
    path = tmp_path / "world.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as caught:
        load_world_config(path)
    assert words in str(caught.value) and "\n" not in str(caught.value)
    assert str(caught.value).startswith(str(path))


def test_depth_limit_from_both_sides(tmp_path: Path) -> None:
    path = tmp_path / "deep.yaml"
    path.write_text("a: " + "[" * (MAX_DEPTH - 1) + "]" * (MAX_DEPTH - 1))
    read_yaml(path)
    path.write_text("a: " + "[" * MAX_DEPTH + "]" * MAX_DEPTH)
    with pytest.raises(ConfigError, match="nested deeper"):
        read_yaml(path)


@given(st.text(max_size=200))
@settings(max_examples=60)
def test_any_text_loads_or_is_one_config_error(tmp_path_factory, text: str) -> None:
    path = tmp_path_factory.mktemp("fuzz") / "w.yaml"
    path.write_text(text, encoding="utf-8")
    try:
        load_world_config(path)
    except ConfigError as err:
        assert "\n" not in str(err)


# Bindings files: numbers through the limits table, key and action names known, each refusal
# naming the file and the field.

BINDINGS_CASES = [
    ("joystick: {forward_axis: 1000000}", "joystick.forward_axis", "<= 63, got 1000000"),
    ("joystick: {forward_axis: 64}", "joystick.forward_axis", "<= 63, got 64"),
    ("joystick: {turn_axis: -1}", "joystick.turn_axis", "expected a whole number >= 0"),
    ("joystick: {turn_axis: 2.5}", "joystick.turn_axis", "expected a whole number"),
    ("joystick: {turn_axis: true}", "joystick.turn_axis", "got True"),
    ("joystick: {turn_axis: '3'}", "joystick.turn_axis", "got '3'"),
    ("joystick: {forward_axis: 1.0e+400}", "joystick.forward_axis", "expected a whole number"),
    ("joystick: {dead_zone: .nan}", "joystick.dead_zone", "finite number >= 0 and <= 0.99"),
    ("joystick: {dead_zone: .inf}", "joystick.dead_zone", "got inf"),
    ("joystick: {dead_zone: -0.1}", "joystick.dead_zone", "got -0.1"),
    ("joystick: {dead_zone: 1.0}", "joystick.dead_zone", "<= 0.99, got 1"),
    ("joystick: {dead_zone: null}", "joystick.dead_zone", "got None"),
    ("joystick: {buttons: {64: save}}", "joystick.buttons.64", "<= 63, got 64"),
    ("joystick: {buttons: {-1: save}}", "joystick.buttons.-1", ">= 0 and <= 63, got -1"),
    ("joystick: {buttons: {1000000: save}}", "joystick.buttons.1000000", "got 1000000"),
    ("joystick: {buttons: {x: save}}", "joystick.buttons", "expected button numbers"),
    ("joystick: {buttons: {4: sav}}", "joystick.buttons.4", "action 'sav' (did you mean 'save'?)"),
    ("joystick: {buttons: [save]}", "joystick.buttons", "expected a mapping"),
    ("joystick: 3", "joystick", "expected a mapping"),
    ("joystick: {deadzone: 0.1}", "joystick", "did you mean 'dead_zone'?"),
    ("drive: {spce: stop}", "drive.spce", "unknown key name 'spce' (did you mean 'space'?)"),
    ("drive: {uparrow: forward}", "drive.uparrow", "unknown key name 'uparrow'"),
    ("drive: {leftshift: stop}", "drive.leftshift", "(did you mean 'left shift'?)"),
    ("drive: {10: forward}", "drive.10", "unknown key name '10'"),
    ("drive: {f16: forward}", "drive.f16", "unknown key name 'f16'"),
    ("drive: {ctrl+w: forward}", "drive.ctrl+w", "chords are for mode keys only"),
    ("drive: {' ': stop}", "drive", "expected a key name, got an empty one"),
    ("drive: {i: fwd}", "drive.i", "unknown command 'fwd'"),
    ("drive: {i: 3}", "drive.i", "unknown command 3"),
    ("drive: {i: quit}", "drive.i", "unknown command 'quit'"),
    ("mode: {escpe: quit}", "mode.escpe", "(did you mean 'escape'?)"),
    ("mode: {ctrl+spce: quit}", "mode.ctrl+spce", "key name 'spce' (did you mean 'space'?)"),
    ("mode: {ctrl+: quit}", "mode.ctrl+", "unknown key name ''"),
    ("mode: {m: toggle-mod}", "mode.m", "'toggle-mod' (did you mean 'toggle-mode'?)"),
    ("mode: {m: forward}", "mode.m", "unknown action 'forward'"),
    ("keys: grade", "keys", "(did you mean 'graded'?)"),
    ("joystik: {}", "", "(did you mean 'joystick'?)"),
]  # fmt: skip


@pytest.mark.parametrize("text, field, words", BINDINGS_CASES)
def test_bindings_problems_name_the_file_and_field(tmp_path: Path, text, field, words) -> None:
    from huntgather.live.controls import load_bindings

    path = tmp_path / "keys.yaml"
    path.write_text(text + "\n")
    with pytest.raises(ConfigError) as caught:
        load_bindings(path)
    assert caught.value.field == field and words in caught.value.problem, str(caught.value)
    assert str(caught.value).startswith(f"{path}: ") and "\n" not in str(caught.value)


def test_bindings_load_without_pygame() -> None:
    import subprocess
    import sys

    code = (
        "import sys; from huntgather.live.controls import load_bindings; "
        "load_bindings({'mode': {'ctrl+s': 'save'}}); assert 'pygame' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True, env=os.environ)


def _recording(tmp_path: Path, header_changes=None, sample_text=None) -> Path:
    header = {
        "format": "huntgather-teaching",
        "schema_version": 1,
        "rule": "widrow-hoff",
        "eta": 0.01,
        "inputs": ["a"],
        "units": "linear",
        "initial_weights": [[0.0], [0.0]],
        "initial_bias": [0.0, 0.0],
    }
    header.update(header_changes or {})
    path = tmp_path / "r.jsonl"
    lines = [json.dumps(header)]
    if sample_text is not None:
        lines.append(sample_text)
    path.write_text("\n".join(lines) + "\n")
    return path


def test_recording_template_loads(tmp_path: Path) -> None:
    from huntgather.teach.recording import FORMAT

    assert FORMAT == "huntgather-teaching"
    assert len(load_recording(_recording(tmp_path))) == 0


RECORDING_CASES = [
    ({"initial_bias": [10**400, 0]}, None, "'initial_bias' must be a list of 2 finite numbers"),
    ({"initial_bias": [1e7, 0]}, None, "'initial_bias' entries must be"),
    ({"notes": {"motors": [[1, 0]]}}, None, "'notes.motors' must be 2 x 2"),
    ({"notes": {"motors": [[1, "x"], [0, 1]]}}, None, "'notes.motors'"),
    ({"notes": "x"}, None, "'notes' must be null or an object"),
    (None, '{"i": 0, "i": 1}', "line 2: duplicate key 'i'"),
    (None, "[" * 5000 + "]" * 5000, "line 2: nested deeper than"),
    (None, "[" * 100_000 + "]" * 100_000, "line 2: nested deeper than"),
    ({"format": "huntgather-teachin"}, None, "format"),
    ({"schema_version": 99}, None, "schema_version"),
    ({"rule": "hebb"}, None, "rule"),
    ({"eta": -1}, None, "eta"),
    ({"eta": "0.1"}, None, "eta"),
    ({"units": "bogus"}, None, "units"),
    ({"inputs": []}, None, "inputs"),
    ({"initial_weights": [[0.0]]}, None, "initial_weights"),
    ({"initial_weights": [[math.nan], [0.0]]}, None, "line 1 is not a JSON header"),
    ({"initial_bias": [0.0]}, None, "must be 1 x 1"),
    (None, "not json", "line 2"),
    (None, "[1, 2]", "line 2"),
    (None, '{"t": NaN}', "line 2"),
    (None, '{"t": 1e999}', "line 2"),
]


@pytest.mark.parametrize("header, sample, words", RECORDING_CASES)
def test_recording_problems_are_one_line(tmp_path: Path, header, sample, words) -> None:
    with pytest.raises(RecordingError) as caught:
        load_recording(_recording(tmp_path, header, sample))
    assert words in str(caught.value) and "\n" not in str(caught.value)


@given(st.binary(max_size=300))
@settings(max_examples=60)
def test_any_bytes_load_or_are_one_recording_error(tmp_path_factory, data: bytes) -> None:
    path = tmp_path_factory.mktemp("fuzz") / "r.jsonl"
    path.write_bytes(data)
    with pytest.raises(RecordingError):
        load_recording(path)


def test_check_array_names_the_first_bad_entry() -> None:
    with pytest.raises(LimitError, match=r"^w\[1\]\[0\]: expected"):
        check_array("weight", [[0.0, 1.0], [2e6, np.nan]], "w")


def test_memory_budget_from_both_sides() -> None:
    check_memory(MEMORY_BUDGET, "x")
    with pytest.raises(LimitError, match=r"^--worlds 9: needs about"):
        check_memory(MEMORY_BUDGET + 1, "--worlds 9")


# The CLI: every numeric option has a range, and each is enforced from both sides.

#: What each command needs besides the option under test to get as far as parsing it.
NEEDS = {("run",): ["--world", "w.yaml"], ("replay",): ["r.jsonl"]}


def _cases():
    command = typer.main.get_command(app)
    for path, param in numeric_options(command):
        yield " ".join(path), param.opts[0]


def test_every_numeric_option_has_a_range() -> None:
    command = with_limits(typer.main.get_command(app))
    found = {param.opts[0] for _, param in numeric_options(command)}
    assert found <= set(OPTION_LIMITS)
    assert all(getattr(p.callback, "limit", None) for _, p in numeric_options(command))


def _sides(option: str) -> list[str]:
    """The bad values an option is tried with: beyond each bound, and NaN and inf for a real."""
    limit = LIMITS[OPTION_LIMITS[option]]
    if limit.integer:
        return [repr(int(limit.high) + 1), repr(int(limit.low) - 1)]
    low = limit.low if limit.open_low else math.nextafter(limit.low, -math.inf)
    return [repr(math.nextafter(limit.high, math.inf)), repr(low), "nan", "inf"]


OPTION_CASES = sorted(
    (command, option, value) for command, option in set(_cases()) for value in _sides(option)
)


@pytest.mark.parametrize("command, option, value", OPTION_CASES)
def test_option_beyond_its_range_is_one_line(command: str, option: str, value: str, cli) -> None:
    argv = [*command.split(), *NEEDS.get(tuple(command.split()), []), option, value]
    code, _, err = cli(argv)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert lines[0].startswith(f"error: {option}: expected"), err


def test_json_output_is_not_overwritten_and_is_checked_first(tmp_path: Path, cli) -> None:
    precious = tmp_path / "teaching.jsonl"
    precious.write_text("keep me\n")
    code, _, err = cli(["eval", "--worlds", "1", "--seconds", "0.1", "--json", str(precious)])
    assert code == 2 and "already exists" in err and "--force" in err
    assert precious.read_text() == "keep me\n"
    code, _, err = cli(["eval", "--worlds", "2000000", "--seconds", "0.1"])
    assert code == 2 and "GiB" in err


def test_replay_out_does_not_replace_a_controller(tmp_path: Path, cli) -> None:
    (tmp_path / "controller.yaml").write_text("taught: true\n")
    code, _, err = cli(["replay", str(_recording(tmp_path)), "--out", str(tmp_path)])
    assert code == 2 and "controller.yaml: already exists" in err
    assert (tmp_path / "controller.yaml").read_text() == "taught: true\n"


# The fuzz suite's size, counted from the case lists above (docstring at the top).


def _counts() -> dict[str, int]:
    from test_hardening_check import BAD_FILES

    def by(loader) -> int:
        return sum(1 for case in NUMBER_CASES if case[0] is loader)

    return {
        "world files": len(WORLD_CASES) + by(load_world_config) + len(PLACEMENT_CASES)
        + len(YAML_CASES) + 1,  # the FIFO
        "robot files": len(ROBOT_CASES) + by(load_robot_config),
        "controller files": len(CONTROLLER_FILE_CASES)
        + len(CONTROLLER_BADS) * len(CONTROLLER_FIELDS) + len(MISMATCH_COMMANDS) * 2,
        "bindings files": len(BINDINGS_CASES),
        "recordings": len(RECORDING_CASES) + 1,  # the FIFO
        "any file (huntgather check)": len(BAD_FILES),
        "CLI options": len(OPTION_CASES) + 5 * 2 + 1 + 1,  # --seed, the last seed, --threads
        "Python API": len(NETWORK_CASES) + len(OWNED_CASES)
        + len(SEED_ENTRIES) * len(BAD_SEEDS) - 2 + 4 + 2,  # sense and run, the env
    }  # fmt: skip


BAD_INPUT_COUNTS = _counts()
#: Bad inputs in files and options, the issue's classes (the Python API's are extra).
FILE_AND_OPTION_CASES = sum(n for k, n in BAD_INPUT_COUNTS.items() if k != "Python API")
__doc__ += (
    f"\nCounted now: {FILE_AND_OPTION_CASES} bad inputs in files and options ("
    + ", ".join(f"{k} {n}" for k, n in BAD_INPUT_COUNTS.items() if k != "Python API")
    + f"), and {BAD_INPUT_COUNTS['Python API']} through the Python API.\n"
)


def test_the_fuzz_suite_s_size_and_breadth() -> None:
    assert FILE_AND_OPTION_CASES >= 249, BAD_INPUT_COUNTS
    assert all(n >= 10 for n in BAD_INPUT_COUNTS.values()), BAD_INPUT_COUNTS
    assert f"{FILE_AND_OPTION_CASES} bad inputs" in __doc__
