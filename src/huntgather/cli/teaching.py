"""``huntgather teach`` and ``replay``: teaching a network by driving it, and re-learning."""

from __future__ import annotations

import json
import math
from datetime import UTC, datetime
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.table import Table

from huntgather.cli.common import (
    DEFAULT_INPUTS,
    ROUTE_INSET,
    TEACHERS,
    RobotOption,
    WorldOption,
    _choice,
    _console,
    _default_route,
    _metric_text,
    _parse_route,
    _weights_table,
    app,
    compile_notice,
)
from huntgather.sim.network import Network
from huntgather.sim.presets import load_controller
from huntgather.sim.robot import Robot, load_robot
from huntgather.sim.runner import run as run_episode
from huntgather.sim.world import World, load_world
from huntgather.teach.rules import RULE_DEFAULTS, RULES, check_eta
from huntgather.teach.settings import TeachingSettings


@app.command("teach")
def teach_command(
    world: WorldOption,
    robot: RobotOption = None,
    teacher: Annotated[
        str,
        typer.Option(
            "--teacher",
            help="demonstrator (drives like a careful person), tapping (means graded wheel "
            "speeds and taps the keys to get them; defaults to its lesson: --rounds 30, "
            "--learn-hz 5 and, for widrow-hoff, --eta 0.05) or route.",
        ),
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
    rounds: Annotated[
        float | None,
        typer.Option(
            "--rounds",
            help="Every this many seconds, put the robot down somewhere else and scatter the "
            "targets; default: one round from the start.",
        ),
    ] = None,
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
    from huntgather.plots.demonstration import plot_teaching
    from huntgather.plots.trajectory import save
    from huntgather.teach.lesson import session_seconds, teach
    from huntgather.teach.online import INITS
    from huntgather.teach.tapping import (
        LESSON_ETA,
        LESSON_HZ,
        LESSON_ROUNDS,
        TappingDemonstrator,
        taught_blank,
    )
    from huntgather.teach.teachers import Demonstrator, RouteFollower

    rule = _choice("--rule", rule, list(RULES))
    teacher = _choice("--teacher", teacher, TEACHERS)
    if init is not None:
        init = _choice("--init", init, INITS)
    default_init, default_eta = RULE_DEFAULTS[rule]["init"], RULE_DEFAULTS[rule]["eta"]
    if teacher == "tapping":
        # The lesson the tapping demonstrator is measured with, unless told otherwise.
        default_eta = LESSON_ETA if rule == "widrow-hoff" else default_eta
        rounds = LESSON_ROUNDS if rounds is None else rounds
    eta = check_eta(default_eta if eta is None else eta, "--eta")
    if samples < 1:
        raise ValueError(f"--samples must be at least 1, got {samples}")
    if not (math.isfinite(try_seconds) and try_seconds > 0):
        raise ValueError(f"--try-seconds must be a finite number > 0, got {try_seconds:g}")
    if learn_hz is not None and not (math.isfinite(learn_hz) and learn_hz > 0):
        raise ValueError(f"--learn-hz must be a finite number > 0, got {learn_hz:g}")
    if rounds is not None and not (math.isfinite(rounds) and rounds > 0):
        raise ValueError(f"--rounds must be a finite number of seconds > 0, got {rounds:g}")
    if route is not None and teacher != "route":
        raise ValueError("--route is only for --teacher route")
    waypoints = _parse_route(route) if route is not None else None
    stamp = datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    record = out / f"teaching-{stamp}.jsonl" if record is None else record
    if record.exists():
        raise ValueError(f"--record {record}: already exists; refusing to overwrite a recording")

    w, r = load_world(world), load_robot(robot)
    if learn_hz is None and teacher == "tapping" and r.config.learning_rate_hz is None:
        learn_hz = LESSON_HZ
    if learn_hz is not None:
        r = Robot(r.config.model_copy(update={"learning_rate_hz": learn_hz}))
    if controller is not None:
        net = load_controller(controller)
        init = init or "network"
    else:
        if init == "network":
            raise ValueError("--init network needs a starting network: give --controller")
        units = RULES[rule][0]
        if teacher == "tapping":
            net = taught_blank(units)
        else:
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
    elif teacher == "tapping":
        guide = TappingDemonstrator(r)
    else:
        guide = Demonstrator(r)

    out.mkdir(parents=True, exist_ok=True)
    record.parent.mkdir(parents=True, exist_ok=True)
    compile_notice(stepwise=True)
    session = teach(
        w,
        r,
        net,
        guide,
        TeachingSettings(rule=rule, eta=eta, init=init),
        samples,
        seed=seed,
        record=record,
        rounds=rounds,
    )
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
        "rounds": rounds,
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


@app.command("replay")
def replay_command(
    recording: Annotated[Path, typer.Argument(help="A teaching recording (.jsonl).")],
    rule: Annotated[
        str | None, typer.Option("--rule", help="Rule to re-learn with; default: the recorded.")
    ] = None,
    eta: Annotated[
        float | None, typer.Option("--eta", help="Learning rate; default: the recorded one.")
    ] = None,
    passes: Annotated[
        int, typer.Option("--passes", help="Times through the samples (epochs); the session: 1.")
    ] = 1,
    out: Annotated[
        Path | None,
        typer.Option("--out", help="Write DIR/controller.yaml and DIR/learning.png here."),
    ] = None,
) -> None:
    """Re-learn a recorded session; with the recorded rule and eta, check the weights match.

    Exit status 1 if the recorded rule and eta, in one pass, do not reproduce the recorded
    weights exactly.
    """
    from huntgather.config import dump_controller_config
    from huntgather.plots.teaching import plot_learning
    from huntgather.plots.trajectory import save
    from huntgather.teach.online import input_names
    from huntgather.teach.recording import load_recording
    from huntgather.teach.replay import replay

    if rule is not None:
        rule = _choice("--rule", rule, list(RULES))
    if eta is not None:
        check_eta(eta, "--eta")
    if passes < 1:
        raise ValueError(f"--passes must be at least 1, got {passes}")
    rec = load_recording(recording)
    recorded_rule, recorded_eta = rec.header["rule"], float(rec.header["eta"])
    result = replay(rec, rule, eta, passes)
    rule = recorded_rule if rule is None else rule
    eta = recorded_eta if eta is None else eta
    net = result.network
    console = _console()
    note = "" if rec.complete else " (its last line was cut off and dropped)"
    times = "" if passes == 1 else f", {passes} passes"
    console.print(
        f"{recording}: {len(rec)} samples{note}; replayed with {rule}, eta {eta:g}{times}"
    )
    console.print(_weights_table(net, "replayed weights"))
    mismatch = False
    if rule == recorded_rule and eta == recorded_eta and passes == 1:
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
        console.print(
            f"(recorded with {recorded_rule}, eta {recorded_eta:g}, one pass: no exactness check)"
        )
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        controller_path = out / "controller.yaml"
        dump_controller_config(net.to_config(), controller_path)
        fig = plot_learning(
            result.errors,
            result.weights,
            result.bias,
            input_names(net),
            title=f"{recording.name} replayed with {rule}, η = {eta:g}{times}",
            motors=net.motors,
        )
        png_path = save(fig, out / "learning.png")
        console.print(f"wrote {controller_path} and {png_path}")
    if mismatch:
        raise typer.Exit(1)


#: The world `drive` opens without --world: a 4 m room with a little furniture and two balls.
