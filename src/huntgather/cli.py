"""The ``huntgather`` command: run one episode, list presets, reproduce the paper's figures,
teach a network by driving it (scripted, or live in a window), and replay a teaching recording.

Bad input (a config file with a problem, a missing file, an unknown preset or experiment, a bad
argument) ends with one red line on stderr, ``error: <message>``, and exit status 2; never a
traceback. Typer's own usage errors exit 2 as well.
"""

from __future__ import annotations

import difflib
import json
import math
import os
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from datetime import UTC, datetime
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.console import Console
from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn
from rich.table import Table
from rich.text import Text

from huntgather import __version__
from huntgather.config import ConfigError
from huntgather.learning import RULES
from huntgather.network import Network
from huntgather.presets import PRESETS, load_controller, preset_names
from huntgather.robot import Robot, load_robot
from huntgather.runner import run as run_episode
from huntgather.world import PlacementError, World, load_world

#: Exceptions that mean "the input was wrong", reported as one line and exit status 2.
USER_ERRORS = (ConfigError, ValueError, OSError, PlacementError)
EXIT_USER_ERROR = 2

app = typer.Typer(
    name="huntgather",
    help="Hunt-and-gather robots with single-layer neural controllers (after Wyeth).",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
)


WorldOption = Annotated[Path, typer.Option("--world", help="World file (YAML).")]
RobotOption = Annotated[
    Path | None, typer.Option("--robot", help="Robot file (YAML); default: the paper's.")
]
RuleOption = Annotated[
    str, typer.Option("--rule", help="widrow-hoff (linear units) or perceptron (threshold).")
]
EtaOption = Annotated[
    float | None, typer.Option("--eta", help="Learning rate; default: the paper's (0.01 / 0.5).")
]
BindingsOption = Annotated[
    Path | None,
    typer.Option("--bindings", help="Key and joystick bindings (YAML) over the defaults."),
]
RecordOption = Annotated[
    Path | None,
    typer.Option("--record", help="Recording to write; default ./teaching-<UTC time>.jsonl."),
]
NoRecordOption = Annotated[bool, typer.Option("--no-record", help="Do not write a recording.")]


def _console() -> Console:
    """A console on the current stdout that never wraps lines."""
    return Console(soft_wrap=True)


@app.command("run")
def run_command(
    world: WorldOption,
    robot: RobotOption = None,
    controller: Annotated[
        str, typer.Option("--controller", help="Preset name or controller file (YAML).")
    ] = "paper-fig2",
    seconds: Annotated[float, typer.Option("--seconds", help="Simulated seconds.")] = 60.0,
    seed: Annotated[int, typer.Option("--seed", help="Seed for random objects and noise.")] = 0,
    out: Annotated[Path, typer.Option("--out", help="Output directory.")] = Path("out/run"),
) -> None:
    """Run one episode; write DIR/episode.json and DIR/episode.png and print its metrics."""
    from huntgather.plots.trajectory import plot_episode, save

    if not seconds > 0:
        raise ValueError(f"--seconds: expected a number > 0, got {seconds:g}")
    w, r, net = load_world(world), load_robot(robot), load_controller(controller)
    episode = run_episode(w, r, net, seconds, seed)
    out.mkdir(parents=True, exist_ok=True)
    json_path = episode.save_json(out / "episode.json")
    name = w.config.name or Path(world).stem
    png_path = save(
        plot_episode(episode, r, f"{net.name or controller} in {name}, seed {seed}"),
        out / "episode.png",
    )
    table = Table(title=f"{net.name or controller} in {name}, seed {seed}")
    table.add_column("metric")
    table.add_column("value", justify="right")
    for key, value in episode.metrics.items():
        shown = "—" if value is None else f"{value:.4g}" if isinstance(value, float) else value
        table.add_row(key, str(shown))
    console = _console()
    console.print(table)
    console.print(f"wrote {json_path} and {png_path}")


@app.command("presets")
def presets_command() -> None:
    """List the hand-wired controllers: one line each, name — description."""
    console = _console()
    for name in preset_names():
        line = Text(name, style="bold")
        line.append(f" — {PRESETS[name].description or ''}")
        console.print(line)


@app.command("reproduce")
def reproduce_command(
    names: Annotated[
        list[str] | None, typer.Argument(help="Experiments: fig1 ... fig6, study, or all.")
    ] = None,
    out: Annotated[Path, typer.Option("--out", help="Output directory.")] = Path("out"),
    jobs: Annotated[
        int, typer.Option("--jobs", min=1, help="Experiments run at once, each in a process.")
    ] = min(2, os.cpu_count() or 1),
) -> None:
    """Reproduce the paper's figures and write DIR/report.md and DIR/results.json."""
    from huntgather.experiments import EXPERIMENTS, resolve
    from huntgather.report import write_report

    keys = resolve(list(names or ["all"]))
    out.mkdir(parents=True, exist_ok=True)
    console = _console()
    started = time.perf_counter()
    results: dict[str, object] = {}
    timings: dict[str, float] = {}
    columns = (
        SpinnerColumn(),
        TextColumn("[bold]{task.fields[key]}"),
        TextColumn("{task.description}"),
        TimeElapsedColumn(),
    )
    with Progress(*columns, console=console) as progress:
        tasks = {k: progress.add_task("waiting", total=1, key=k, start=False) for k in keys}
        if jobs == 1 or len(keys) == 1:
            for key in keys:
                progress.start_task(tasks[key])

                def status(message: str, task: int = tasks[key]) -> None:
                    progress.update(task, description=message)

                results[key], timings[key] = _timed(key, out, status)
                progress.update(
                    tasks[key], completed=1, description=f"done in {timings[key]:.1f} s"
                )
        else:
            # The slowest experiments start first, so that the workers finish together.
            order = sorted(keys, key=lambda k: -getattr(EXPERIMENTS[k], "COST", 5.0))
            with ProcessPoolExecutor(max_workers=jobs) as pool:
                futures = {pool.submit(_timed, key, out): key for key in order}
                for key in order:
                    progress.start_task(tasks[key])
                    progress.update(tasks[key], description="running")
                for future in as_completed(futures):
                    key = futures[future]
                    results[key], timings[key] = future.result()
                    progress.update(
                        tasks[key], completed=1, description=f"done in {timings[key]:.1f} s"
                    )
    sections = [results[key] for key in keys]
    elapsed = time.perf_counter() - started
    command = " ".join(["huntgather reproduce", *(names or ["all"]), "--out", str(out)])
    report = write_report(
        sections,
        out,
        {
            "command": command,
            "elapsed_seconds": round(elapsed, 2),
            "timings": timings,
            "version": __version__,
        },
    )
    console.print(
        f"report: {report} (and {report.with_name('results.json')}); {elapsed:.1f} s elapsed"
    )


def _timed(key: str, out: Path, status=None):
    """Run one experiment; its section and how long it took (used in worker processes too)."""
    from huntgather.experiments import EXPERIMENTS

    t0 = time.perf_counter()
    section = EXPERIMENTS[key].run(out, status)
    return section, round(time.perf_counter() - t0, 2)


TEACHERS = ("demonstrator", "route")
#: The paper's settings for each rule (§3.2): initial weights, learning rate.
RULE_DEFAULTS = {
    "widrow-hoff": ("random", 0.01),
    "perceptron": ("zero", 0.5),
    "perceptron-literal": ("zero", 0.5),
}
DEFAULT_INPUTS = ["obstacle_left", "obstacle_right", "target_left", "target_right"]
#: The default route runs this far inside the walls.
ROUTE_INSET = 0.6


def _choice(option: str, value: str, known: Sequence[str]) -> str:
    """value if it is one of known, else a ValueError with a did-you-mean."""
    if value in known:
        return value
    close = difflib.get_close_matches(value, list(known), n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    raise ValueError(
        f"{option}: unknown {option.lstrip('-')} {value!r}{hint}; known: {', '.join(known)}"
    )


def _check_eta(eta: float) -> float:
    if not (math.isfinite(eta) and eta > 0):
        raise ValueError(f"--eta must be a finite number > 0, got {eta:g}")
    return eta


def _parse_route(text: str) -> list[tuple[float, float]]:
    """ "x1,y1;x2,y2;..." as waypoints."""
    points = []
    for part in text.split(";"):
        if not part.strip():
            continue
        coords = part.split(",")
        try:
            if len(coords) != 2:
                raise ValueError
            x, y = (float(c) for c in coords)
            if not (math.isfinite(x) and math.isfinite(y)):
                raise ValueError
        except ValueError:
            raise ValueError(
                f"--route: expected waypoints 'x1,y1;x2,y2;...' in metres, "
                f"could not read {part.strip()!r}"
            ) from None
        points.append((x, y))
    if not points:
        raise ValueError("--route: expected waypoints 'x1,y1;x2,y2;...', got no points")
    return points


def _default_route(world: World) -> list[tuple[float, float]]:
    """A loop ROUTE_INSET inside the walls, from the corner nearest the start, anticlockwise."""
    w, h, d = world.width, world.height, ROUTE_INSET
    if w <= 2 * d or h <= 2 * d:
        raise ValueError(
            f"the arena ({w:g} m x {h:g} m) is too small for the default route "
            f"{d:g} m inside the walls; give one with --route"
        )
    corners = [(d, d), (w - d, d), (w - d, h - d), (d, h - d)]
    sx, sy, _ = world.config.start.pose
    first = min(range(4), key=lambda k: math.hypot(corners[k][0] - sx, corners[k][1] - sy))
    return corners[first:] + corners[:first]


def _metric_text(value: object) -> str:
    if value is None:
        return "—"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


@app.command("teach")
def teach_command(
    world: WorldOption,
    robot: RobotOption = None,
    teacher: Annotated[
        str, typer.Option("--teacher", help="demonstrator (drives like a careful person) or route.")
    ] = "demonstrator",
    route: Annotated[
        str | None,
        typer.Option(
            "--route",
            help="Waypoints 'x1,y1;x2,y2;...' (m) for --teacher route, driven over and over; "
            f"default: a loop {ROUTE_INSET} m inside the walls.",
        ),
    ] = None,
    rule: Annotated[
        str, typer.Option("--rule", help="widrow-hoff (linear units) or perceptron (threshold).")
    ] = "widrow-hoff",
    eta: Annotated[
        float | None,
        typer.Option("--eta", help="Learning rate; default: the paper's (0.01 / 0.5)."),
    ] = None,
    samples: Annotated[int, typer.Option("--samples", help="Learning updates to make.")] = 2000,
    init: Annotated[
        str | None,
        typer.Option(
            "--init",
            help="Initial weights: zero, random or network; default: the paper's for the rule "
            "(network with --controller).",
        ),
    ] = None,
    controller: Annotated[
        str | None,
        typer.Option("--controller", help="Preset or controller file to start from / shape."),
    ] = None,
    learn_hz: Annotated[
        float | None,
        typer.Option("--learn-hz", help="Learning samples per second; default: every step."),
    ] = None,
    seed: Annotated[int, typer.Option("--seed", help="Seed for the world, weights, teacher.")] = 0,
    record: Annotated[
        Path | None,
        typer.Option("--record", help="Recording to write; default DIR/teaching-<UTC time>.jsonl."),
    ] = None,
    try_seconds: Annotated[
        float,
        typer.Option("--try-seconds", help="Seconds the trained network then drives itself."),
    ] = 60.0,
    out: Annotated[Path, typer.Option("--out", help="Output directory.")] = Path("out/teach"),
) -> None:
    """Teach a network by driving it; write DIR/controller.yaml, teaching.png, session.json."""
    from huntgather.config import dump_controller_config
    from huntgather.plots.teaching import plot_teaching
    from huntgather.plots.trajectory import save
    from huntgather.teachers import Demonstrator, RouteFollower
    from huntgather.teaching import INITS, session_seconds, teach

    rule = _choice("--rule", rule, list(RULES))
    teacher = _choice("--teacher", teacher, TEACHERS)
    if init is not None:
        init = _choice("--init", init, INITS)
    default_init, default_eta = RULE_DEFAULTS[rule]
    eta = _check_eta(default_eta if eta is None else eta)
    if samples < 1:
        raise ValueError(f"--samples must be at least 1, got {samples}")
    if not (math.isfinite(try_seconds) and try_seconds > 0):
        raise ValueError(f"--try-seconds must be a finite number > 0, got {try_seconds:g}")
    if learn_hz is not None and not (math.isfinite(learn_hz) and learn_hz > 0):
        raise ValueError(f"--learn-hz must be a finite number > 0, got {learn_hz:g}")
    if route is not None and teacher != "route":
        raise ValueError("--route is only for --teacher route")
    waypoints = _parse_route(route) if route is not None else None
    stamp = datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    record = out / f"teaching-{stamp}.jsonl" if record is None else record
    if record.exists():
        raise ValueError(f"--record {record}: already exists; refusing to overwrite a recording")

    w, r = load_world(world), load_robot(robot)
    if learn_hz is not None:
        r = Robot(r.config.model_copy(update={"learning_rate_hz": learn_hz}))
    if controller is not None:
        net = load_controller(controller)
        init = init or "network"
    else:
        if init == "network":
            raise ValueError("--init network needs a starting network: give --controller")
        units = RULES[rule][0]
        net = Network(units, list(DEFAULT_INPUTS), [[0.0] * 4] * 2, [0.0, 0.0])
        init = init or default_init
    missing = [n for n in net.inputs if n not in r.names]
    if missing:
        raise ValueError(f"the robot has no sensor {missing[0]!r} (it has {', '.join(r.names)})")
    net.name = f"taught-{rule}"
    net.description = f"taught by {teacher}, {rule}, eta {eta:g}, seed {seed}"
    if teacher == "route":
        points = waypoints or _default_route(w)
        for x, y in points:
            if not (0 <= x <= w.width and 0 <= y <= w.height):
                raise ValueError(
                    f"--route: waypoint ({x:g}, {y:g}) lies outside the arena "
                    f"({w.width:g} m x {w.height:g} m)"
                )
        # Driven over and over, so that the samples, not the route, end the session.
        guide = RouteFollower(points, loops=1_000_000)
    else:
        guide = Demonstrator(r)

    out.mkdir(parents=True, exist_ok=True)
    record.parent.mkdir(parents=True, exist_ok=True)
    session = teach(w, r, net, guide, rule, eta, samples, seed=seed, init=init, record=record)
    trained = session.network
    # The trained network drives itself in the same world (same random objects) from the start.
    alone = World(session.world.config.model_copy(update={"on_gather": w.config.on_gather}))
    episode = run_episode(alone, r, trained, try_seconds, seed)

    controller_path = out / "controller.yaml"
    dump_controller_config(trained.to_config(), controller_path)
    name = w.config.name or Path(world).stem
    title = f"{rule} taught by {teacher} in {name}, seed {seed}"
    png_path = save(plot_teaching(session, r, episode, title=title), out / "teaching.png")
    taught = {
        "samples": len(session),
        "seconds": round(session_seconds(session), 6),
        "gathered": sum(e.kind == "gather" for e in session.events),
        "collisions": sum(e.kind == "collision" for e in session.events),
    }
    summary = {
        "world": str(world),
        "robot": None if robot is None else str(robot),
        "teacher": teacher,
        "route": None if teacher != "route" else [list(p) for p in guide.waypoints],
        "rule": rule,
        "eta": eta,
        "init": init,
        "seed": seed,
        "learning_rate_hz": r.config.learning_rate_hz,
        "samples_requested": samples,
        "taught": taught,
        "trained": {"seconds": try_seconds, "metrics": episode.metrics},
        "weights": trained.weights.tolist(),
        "bias": trained.bias.tolist(),
        "files": {
            "controller": str(controller_path),
            "figure": str(png_path),
            "recording": str(record),
        },
    }
    json_path = out / "session.json"
    json_path.write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n")

    table = Table(title=title)
    table.add_column("")
    table.add_column("metric")
    table.add_column("value", justify="right")
    for key, value in taught.items():
        table.add_row("taught", key, _metric_text(value))
    for key, value in episode.metrics.items():
        table.add_row("alone", key, _metric_text(value))
    console = _console()
    console.print(table)
    console.print(_weights_table(trained))
    console.print(f"wrote {controller_path}, {png_path}, {json_path} and {record}")


def _weights_table(net: Network, title: str = "trained weights") -> Table:
    """One row per input (and the bias), one column per unit."""
    from huntgather.plots.teaching import unit_names
    from huntgather.teaching import input_names

    table = Table(title=title)
    table.add_column("input")
    for label in unit_names(net.motors, net.n_units):
        table.add_column(label.replace("unit ", "V"), justify="right")
    for j, name in enumerate(input_names(net)):
        table.add_row(name, *(f"{v:.6g}" for v in net.weights[:, j]))
    table.add_row("bias θ", *(f"{v:.6g}" for v in net.bias))
    return table


@app.command("replay")
def replay_command(
    recording: Annotated[Path, typer.Argument(help="A teaching recording (.jsonl).")],
    rule: Annotated[
        str | None, typer.Option("--rule", help="Rule to re-learn with; default: the recorded.")
    ] = None,
    eta: Annotated[
        float | None, typer.Option("--eta", help="Learning rate; default: the recorded one.")
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option("--out", help="Write DIR/controller.yaml and DIR/learning.png here."),
    ] = None,
) -> None:
    """Re-learn a recorded session; with the recorded rule and eta, check the weights match.

    Exit status 1 if the recorded rule and eta do not reproduce the recorded weights exactly.
    """
    from huntgather.config import dump_controller_config
    from huntgather.plots.teaching import plot_learning
    from huntgather.plots.trajectory import save
    from huntgather.recording import load_recording
    from huntgather.replay import replay
    from huntgather.teaching import input_names

    if rule is not None:
        rule = _choice("--rule", rule, list(RULES))
    if eta is not None:
        _check_eta(eta)
    rec = load_recording(recording)
    recorded_rule, recorded_eta = rec.header["rule"], float(rec.header["eta"])
    result = replay(rec, rule, eta)
    rule = recorded_rule if rule is None else rule
    eta = recorded_eta if eta is None else eta
    net = result.network
    console = _console()
    note = "" if rec.complete else " (its last line was cut off and dropped)"
    console.print(f"{recording}: {len(rec)} samples{note}; replayed with {rule}, eta {eta:g}")
    console.print(_weights_table(net, "replayed weights"))
    mismatch = False
    if rule == recorded_rule and eta == recorded_eta:
        w_rec, b_rec = rec.weights_at(len(rec))
        same = np.array_equal(net.weights, w_rec) and np.array_equal(net.bias, b_rec)
        if same:
            console.print("the replayed weights equal the recorded final weights exactly")
        else:
            gap = max(
                float(np.max(np.abs(net.weights - w_rec), initial=0.0)),
                float(np.max(np.abs(net.bias - b_rec), initial=0.0)),
            )
            console.print(
                f"[red]the replayed weights differ from the recorded ones "
                f"(largest difference {gap:.3g})[/red]"
            )
            mismatch = True
    else:
        console.print(f"(recorded with {recorded_rule}, eta {recorded_eta:g}: no exactness check)")
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        controller_path = out / "controller.yaml"
        dump_controller_config(net.to_config(), controller_path)
        fig = plot_learning(
            result.errors,
            result.weights,
            result.bias,
            input_names(net),
            title=f"{recording.name} replayed with {rule}, η = {eta:g}",
            motors=net.motors,
        )
        png_path = save(fig, out / "learning.png")
        console.print(f"wrote {controller_path} and {png_path}")
    if mismatch:
        raise typer.Exit(1)


#: The world `drive` opens without --world: a 4 m room with a little furniture and two balls.
DRIVE_WORLD = {
    "name": "drive-room",
    "arena": {"width": 4.0, "height": 4.0},
    "obstacles": [
        {"shape": "polygon", "points": [[1.5, 1.7], [2.3, 1.7], [2.3, 2.3], [1.5, 2.3]]},
        {"shape": "disc", "x": 3.3, "y": 3.2, "radius": 0.25},
        {"shape": "disc", "x": 0.8, "y": 3.0, "radius": 0.15},
        {"shape": "segment", "from": [2.8, 0.0], "to": [2.8, 1.2]},
    ],
    "targets": [{"x": 3.4, "y": 0.6}, {"x": 1.8, "y": 1.2}],
    "start": {"x": 0.5, "y": 0.5, "heading_deg": 45},
}
DRIVE_MODES = ("teach", "watch")


@app.command("drive")
def drive_command(
    world: Annotated[
        Path | None,
        typer.Option("--world", help="World file (YAML); default: a small furnished room."),
    ] = None,
    robot: RobotOption = None,
    controller: Annotated[
        str | None,
        typer.Option(
            "--controller",
            help="Preset or controller file to continue teaching; default: a zero network.",
        ),
    ] = None,
    rule: RuleOption = "widrow-hoff",
    eta: EtaOption = None,
    record: RecordOption = None,
    no_record: NoRecordOption = False,
    bindings: BindingsOption = None,
    max_seconds: Annotated[
        float | None,
        typer.Option("--max-seconds", help="Stop after this many simulated seconds."),
    ] = None,
    mode: Annotated[
        str, typer.Option("--mode", help="Start in teach (you drive) or watch (it drives).")
    ] = "teach",
) -> None:
    """Open the live window: drive the robot with keys or a joystick while the network learns."""
    from huntgather.live.controls import default_bindings, load_bindings
    from huntgather.live.session import LiveSession, default_recording_path
    from huntgather.live.window import NoDisplay, open_window, pygame_quit, run_window

    rule = _choice("--rule", rule, list(RULES))
    mode = _choice("--mode", mode, DRIVE_MODES)
    eta = _check_eta(RULE_DEFAULTS[rule][1] if eta is None else eta)
    if max_seconds is not None and not (math.isfinite(max_seconds) and max_seconds > 0):
        raise ValueError(f"--max-seconds must be a finite number > 0, got {max_seconds:g}")
    if no_record and record is not None:
        raise ValueError("give --record FILE or --no-record, not both")
    if not no_record:
        record = default_recording_path(Path.cwd()) if record is None else record
        if record.exists():
            raise ValueError(
                f"--record {record}: already exists; refusing to overwrite a recording"
            )
    keys = default_bindings() if bindings is None else load_bindings(bindings)
    w = load_world(DRIVE_WORLD if world is None else world)
    r = load_robot(robot)
    if controller is not None:
        net = load_controller(controller)
    else:
        net = Network(RULES[rule][0], list(DEFAULT_INPUTS), [[0.0] * 4] * 2, [0.0, 0.0])
    missing = [n for n in net.inputs if n not in r.names]
    if missing:
        raise ValueError(f"the robot has no sensor {missing[0]!r} (it has {', '.join(r.names)})")
    net.name = net.name or f"taught-{rule}"

    from huntgather.live.render import Renderer

    try:
        open_window(Renderer.DEFAULT_SIZE)
    except NoDisplay as exc:
        _fail(str(exc))
    try:
        if record is not None:
            record.parent.mkdir(parents=True, exist_ok=True)
        session = LiveSession(w, r, net, rule, eta, init="network", record=record, mode=mode)
    except BaseException:
        pygame_quit()
        raise
    stats = run_window(session, keys, max_seconds=max_seconds)
    console = _console()
    console.print(
        f"{stats['sim_seconds']:.1f} s simulated in {stats['wall_seconds']:.1f} s "
        f"({stats['fps']:.0f} frames/s, realtime x{stats['realtime_factor']:.2f}); "
        f"{session.samples} samples, gathered {session.gathered}, "
        f"collisions {session.collisions}"
    )
    if session.recording is not None:
        console.print(f"recording: {session.recording}")


def _fail(message: str) -> None:
    """One red line on stderr, then exit status 2."""
    typer.secho(f"error: {message}", err=True, fg=typer.colors.RED)
    sys.exit(EXIT_USER_ERROR)


def main(argv: list[str] | None = None) -> None:
    """Console entry point: run the app, turning bad input into one line and exit status 2."""
    try:
        app(args=argv, prog_name="huntgather")
    except USER_ERRORS as exc:
        _fail(" ".join(str(exc).split()) or type(exc).__name__)
    except KeyboardInterrupt:
        typer.secho("interrupted", err=True, fg=typer.colors.RED)
        sys.exit(130)


@app.command("robot")
def robot_command(
    port: Annotated[
        str | None,
        typer.Option("--port", help="Serial port of the robot board, e.g. /dev/ttyUSB0."),
    ] = None,
    udp: Annotated[
        str | None, typer.Option("--udp", help="HOST:PORT of a robot board on UDP.")
    ] = None,
    controller: Annotated[
        str, typer.Option("--controller", help="Preset name or controller file (YAML).")
    ] = "paper-fig2",
    robot: RobotOption = None,
    seconds: Annotated[float, typer.Option("--seconds", help="Seconds to drive.")] = 60.0,
    rate_hz: Annotated[float, typer.Option("--rate-hz", help="Control ticks per second.")] = 8.0,
    baud: Annotated[int, typer.Option("--baud", help="Serial baud rate.")] = 115200,
    local_port: Annotated[
        int, typer.Option("--local-port", help="Local UDP port to listen on; 0: any.")
    ] = 0,
    teach: Annotated[
        bool,
        typer.Option(
            "--teach", help="Open the live window and teach the robot with keys or a joystick."
        ),
    ] = False,
    rule: RuleOption = "widrow-hoff",
    eta: EtaOption = None,
    bindings: BindingsOption = None,
    record: RecordOption = None,
    no_record: NoRecordOption = False,
    mode: Annotated[
        str,
        typer.Option(
            "--mode", help="With --teach: start in teach (you drive) or watch (it drives)."
        ),
    ] = "teach",
) -> None:
    """Drive a real robot with a network over the line protocol (docs/protocol.md).

    With --teach, open the live window over the link and teach the robot as `drive` teaches the
    simulated one (the controller's weights are the start; --seconds does not apply).
    """
    from huntgather.bridge import SerialLink, UdpLink, drive_loop, parse_udp_address

    if (port is None) == (udp is None):
        raise ValueError("give exactly one of --port DEV and --udp HOST:PORT")
    if not seconds > 0:
        raise ValueError(f"--seconds: expected a number > 0, got {seconds:g}")
    if not (math.isfinite(rate_hz) and rate_hz > 0):
        raise ValueError(f"--rate-hz: expected a number > 0, got {rate_hz:g}")
    r, net = load_robot(robot), load_controller(controller)
    unknown = [n for n in net.inputs if n not in r.names]
    if unknown:
        raise ValueError(f"controller input {unknown[0]!r} is not a sensor of this robot")
    if teach:
        _teach_robot(
            r,
            net,
            port,
            udp,
            baud,
            local_port,
            rate_hz,
            rule,
            eta,
            bindings,
            record,
            no_record,
            mode,
        )
        return
    if udp is not None:
        host, udp_port = parse_udp_address(udp)
        link = UdpLink(host, udp_port, local_port=local_port, names=r.names)
        where = f"udp {host}:{udp_port}"
    else:
        link = SerialLink(port, baud=baud, names=r.names)
        where = f"serial {port}"
    try:
        counters = drive_loop(link, net, seconds, rate_hz=rate_hz)
    finally:
        link.close()
    stats = link.stats()
    console = _console()
    console.print(
        f"{net.name or controller} on {where}: {counters['ticks']} ticks, "
        f"{counters['frames']} frames used, {counters['commands']} motor commands, "
        f"{counters['stale']} ticks without a new frame"
    )
    rejected = ", ".join(f"{k} {v}" for k, v in stats["rejected"].items()) or "none"
    console.print(f"frames accepted {stats['accepted']}, rejected: {rejected}")
    for event in stats["events"]:
        console.print(event)


def _open_link(names, port: str | None, udp: str | None, baud: int, local_port: int):
    """The link to the robot board and where it is, e.g. ("serial /dev/ttyUSB0")."""
    from huntgather.bridge import SerialLink, UdpLink, parse_udp_address

    if udp is not None:
        host, udp_port = parse_udp_address(udp)
        return UdpLink(host, udp_port, local_port=local_port, names=names), f"udp {udp}"
    return SerialLink(port, baud=baud, names=names), f"serial {port}"


def _teach_robot(
    r: Robot,
    net: Network,
    port: str | None,
    udp: str | None,
    baud: int,
    local_port: int,
    rate_hz: float,
    rule: str,
    eta: float | None,
    bindings: Path | None,
    record: Path | None,
    no_record: bool,
    mode: str,
) -> None:
    """`robot --teach`: the live window over the link, with a RobotSession."""
    from huntgather.live.controls import default_bindings, load_bindings
    from huntgather.live.render import Renderer
    from huntgather.live.robot_session import RobotSession
    from huntgather.live.session import default_recording_path
    from huntgather.live.window import NoDisplay, open_window, pygame_quit, run_window

    rule = _choice("--rule", rule, list(RULES))
    mode = _choice("--mode", mode, DRIVE_MODES)
    eta = _check_eta(RULE_DEFAULTS[rule][1] if eta is None else eta)
    if no_record and record is not None:
        raise ValueError("give --record FILE or --no-record, not both")
    if not no_record:
        record = default_recording_path(Path.cwd()) if record is None else record
        if record.exists():
            raise ValueError(
                f"--record {record}: already exists; refusing to overwrite a recording"
            )
    keys = default_bindings() if bindings is None else load_bindings(bindings)
    if RULES[rule][0] != net.units:
        raise ValueError(
            f"--rule {rule} trains {RULES[rule][0]} units; the controller has {net.units}"
        )
    try:
        open_window(Renderer.DEFAULT_SIZE, title="huntgather robot")
    except NoDisplay as exc:
        _fail(str(exc))
    try:
        link, where = _open_link(r.names, port, udp, baud, local_port)
    except BaseException:
        pygame_quit()
        raise
    try:
        try:
            if record is not None:
                record.parent.mkdir(parents=True, exist_ok=True)
            session = RobotSession(
                link, r, net, rule, eta, rate_hz=rate_hz, record=record, mode=mode
            )
        except BaseException:
            pygame_quit()
            raise
        stats = run_window(session, keys, renderer=Renderer(None, r))
    finally:
        link.close()
    console = _console()
    console.print(
        f"taught on {where}: {stats['sim_seconds']:.1f} s of control ticks in "
        f"{stats['wall_seconds']:.1f} s ({stats['fps']:.0f} frames/s); {session.samples} samples"
    )
    if session.recording is not None:
        console.print(f"recording: {session.recording}")


if __name__ == "__main__":
    main()
