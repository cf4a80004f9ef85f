"""``huntgather teach`` and ``replay``: teaching a network by driving it, and re-learning."""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from huntgather.cli.common import (
    ObstacleWeightOption,
    RobotOption,
    WorldOption,
    _check_eta,
    _choice,
    _console,
    _metric_text,
    _parse_route,
    _weights_table,
    app,
    compile_notice,
    obstacle_weight_option,
    progress_bar,
)
from huntgather.cli.learning_options import learner_options, with_learner_options
from huntgather.cli.option_limits import ForceOption, fresh_output
from huntgather.teach.scripted import ROUTE_INSET


@app.command("teach")
@with_learner_options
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
        str,
        typer.Option(
            "--rule",
            help="widrow-hoff or least-squares (linear units; least-squares keeps every sample) "
            "or perceptron (threshold).",
        ),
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
    delay: Annotated[
        float,
        typer.Option(
            "--delay",
            help="The teacher's reaction time, s: each target is learned with what it saw this "
            "long before it; default 0 (a programmed teacher answers at once).",
        ),
    ] = 0.0,
    obstacle_weight: ObstacleWeightOption = None,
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
    progress: Annotated[
        bool | None,
        typer.Option(
            "--progress/--no-progress",
            help="A progress bar of the samples taught, on stderr; default: at a terminal.",
        ),
    ] = None,
    learner: dict | None = None,
) -> None:
    """Teach a network by driving it; write DIR/controller.yaml, teaching.png, session.json."""
    from huntgather.teach.online import INITS
    from huntgather.teach.rules import RULES
    from huntgather.teach.scripted import TEACHERS, scripted_lesson

    rule = _choice("--rule", rule, list(RULES))
    teacher = _choice("--teacher", teacher, TEACHERS)
    if init is not None:
        init = _choice("--init", init, INITS)
    if eta is not None:
        _check_eta(eta)
    # --samples, --try-seconds, --learn-hz, --rounds, --delay, --average and --power-t are
    # checked by their options' ranges.
    learning = {
        "delay": delay,
        "obstacle_weight": obstacle_weight_option(rule, obstacle_weight),
        **learner_options(rule, **(learner or {})),
    }
    if route is not None and teacher != "route":
        raise ValueError("--route is only for --teacher route")
    waypoints = _parse_route(route) if route is not None else None
    stamp = datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    record = out / f"teaching-{stamp}.jsonl" if record is None else record
    if record.exists():
        raise ValueError(f"--record {record}: already exists; refusing to overwrite a recording")

    compile_notice(stepwise=True)
    with progress_bar("teaching", samples, show=progress) as done:
        lesson = scripted_lesson(
            world, record, out, robot, teacher, rule, eta, samples, init, controller, learn_hz,
            seed, rounds, waypoints, try_seconds, progress=done, learning=learning,
        )  # fmt: skip

    table = Table(title=lesson.title)
    table.add_column("")
    table.add_column("metric")
    table.add_column("value", justify="right")
    for key, value in lesson.taught.items():
        table.add_row("taught", key, _metric_text(value))
    for key, value in lesson.episode.metrics.items():
        table.add_row("alone", key, _metric_text(value))
    console = _console()
    console.print(table)
    console.print(_weights_table(lesson.session.network))
    f = lesson.files
    console.print(f"wrote {f['controller']}, {f['figure']}, {f['summary']} and {f['recording']}")


@app.command("replay")
@with_learner_options(recorded=True)
def replay_command(
    recordings: Annotated[
        list[Path],
        typer.Argument(
            help="Teaching recordings (.jsonl), learned one after another in the order given."
        ),
    ],
    rule: Annotated[
        str | None, typer.Option("--rule", help="Rule to re-learn with; default: the recorded.")
    ] = None,
    eta: Annotated[
        float | None,
        typer.Option("--eta", help="Learning rate; default: the (first) recorded one."),
    ] = None,
    passes: Annotated[
        int,
        typer.Option("--passes", help="Times through all the samples (epochs); the session: 1."),
    ] = 1,
    out: Annotated[
        Path | None,
        typer.Option("--out", help="Write DIR/controller.yaml and DIR/learning.png here."),
    ] = None,
    force: ForceOption = False,
    obstacle_weight: Annotated[
        float | None,
        typer.Option(
            "--obstacle-weight",
            help="Least squares: each sample counts 1 + this x its highest obstacle reading; "
            "default: the recorded one.",
        ),
    ] = None,
    learner: dict | None = None,
) -> None:
    """Re-learn recorded sessions; one with its recorded rule and eta: check the weights match.

    Several recordings are learned one after another, from the first's initial weights; they
    must share their rule, units and inputs. Exit status 1 if one recording's rule and eta, in
    one pass, do not reproduce its recorded weights exactly. The learner's options given
    (--average, --pocket, --learning-rate, --power-t, --keep-rests, --obstacle-weight) replace
    the recorded ones: what the same samples teach with them; --no-average, --no-pocket and
    --no-keep-rests turn off one the recording was taught with.
    """
    import numpy as np

    from huntgather.config import dump_controller_config
    from huntgather.plots.teaching import plot_learning
    from huntgather.plots.trajectory import save
    from huntgather.teach.online import input_names
    from huntgather.teach.recording import load_recording
    from huntgather.teach.replay import check_alike, new_changes, replay
    from huntgather.teach.rules import RULES

    if rule is not None:
        rule = _choice("--rule", rule, list(RULES))
    if eta is not None:
        _check_eta(eta)
    if out is not None:
        for name in ("controller.yaml", "learning.png"):
            fresh_output(out / name, "--out", force)
    recs = [load_recording(path) for path in recordings]
    check_alike(recs, [str(path) for path in recordings])
    rec = recs[0]
    recorded_rule, recorded_eta = rec.header["rule"], float(rec.header["eta"])
    changes = learner_options(recorded_rule if rule is None else rule, **(learner or {}))
    if obstacle_weight is not None:
        changes["obstacle_weight"] = obstacle_weight_option(
            recorded_rule if rule is None else rule, obstacle_weight
        )
    changes = new_changes(rec, changes)  # an option given as recorded changes nothing
    result = replay(recs, rule, eta, passes, changes)
    rule = recorded_rule if rule is None else rule
    eta = recorded_eta if eta is None else eta
    net = result.network
    console = _console()
    times = "" if passes == 1 else f", {passes} passes"
    for path, each in zip(recordings, recs, strict=True):
        note = "" if each.complete else " (its last line was cut off and dropped)"
        console.print(f"{path}: {len(each)} samples{note}")
    changed = "".join(f", {key} {value}" for key, value in changes.items())
    console.print(f"replayed with {rule}, eta {eta:g}{times}{changed}")
    console.print(_weights_table(net, "replayed weights"))
    mismatch = False
    if len(recs) > 1:
        console.print(
            f"({len(recs)} recordings one after another: no exactness check; that is for one)"
        )
    elif rule == recorded_rule and eta == recorded_eta and passes == 1 and not changes:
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
            f"(recorded with {recorded_rule}, eta {recorded_eta:g}, one pass and its own options: "
            "no exactness check)"
        )
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        controller_path = out / "controller.yaml"
        dump_controller_config(net.to_config(), controller_path)
        what = recordings[0].name if len(recs) == 1 else f"{len(recs)} recordings"
        fig = plot_learning(
            result.errors,
            result.weights,
            result.bias,
            input_names(net),
            title=f"{what} replayed with {rule}, η = {eta:g}{times}",
            motors=net.motors,
        )
        png_path = save(fig, out / "learning.png")
        console.print(f"wrote {controller_path} and {png_path}")
    if mismatch:
        raise typer.Exit(1)
