"""``huntgather drive``: teach or watch in the live window."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from huntgather.cli.common import (
    BindingsOption,
    DelayOption,
    EtaOption,
    NoRecordOption,
    ObstacleWeightOption,
    RecordOption,
    RobotOption,
    RuleOption,
    _choice,
    _console,
    _fail,
    app,
    compile_notice,
    obstacle_weight_option,
    teaching_options,
)
from huntgather.cli.learning_options import learner_options, with_learner_options
from huntgather.teach.defaults import WINDOW_LESSON

#: The world drive opens in without --world: a small furnished room (worlds/drive-room.yaml).
DRIVE_ROOM = "drive-room"


@app.command("drive")
@with_learner_options
def drive_command(
    world: Annotated[
        Path | None,
        typer.Option(
            "--world", help=f"World file (YAML); default: {DRIVE_ROOM}, a small furnished room."
        ),
    ] = None,
    robot: RobotOption = None,
    controller: Annotated[
        str | None,
        typer.Option(
            "--controller",
            help="Preset or controller file to continue teaching; default: a zero network.",
        ),
    ] = None,
    rule: RuleOption = WINDOW_LESSON["rule"],
    eta: EtaOption = None,
    init: Annotated[
        str | None,
        typer.Option(
            "--init",
            help=f"Initial weights: zero, random or network; default: {WINDOW_LESSON['init']} "
            "(network with --controller).",
        ),
    ] = None,
    learn_hz: Annotated[
        float | None,
        typer.Option(
            "--learn-hz",
            help="Learning samples per second; default: the robot file's, else every step.",
        ),
    ] = None,
    seed: Annotated[
        int, typer.Option("--seed", help="Seed for the world's random objects and weights.")
    ] = 0,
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
    keys: Annotated[
        str | None,
        typer.Option(
            "--keys",
            help="graded (held keys ramp the wheels) or plain (five commands); "
            "default: the bindings file's, else graded.",
        ),
    ] = None,
    view: Annotated[
        str | None,
        typer.Option(
            "--view",
            help="map or robot (the robot's-eye view); default: robot while "
            "teaching, map while watching.",
        ),
    ] = None,
    video: Annotated[
        Path | None,
        typer.Option("--video", help="Record the window to FILE.gif or FILE.mp4 (15 frames/s)."),
    ] = None,
    delay: DelayOption = WINDOW_LESSON["delay"],
    obstacle_weight: ObstacleWeightOption = None,
    rounds: Annotated[
        float,
        typer.Option("--rounds", help="A new round (robot put down elsewhere) every N seconds."),
    ] = WINDOW_LESSON["rounds"],
    no_rounds: Annotated[
        bool, typer.Option("--no-rounds", help="No rounds but the ones you ask for (N key).")
    ] = False,
    score: Annotated[
        bool,
        typer.Option(
            "--score/--no-score",
            help="Score the weights every few seconds on unseen worlds, beside paper-fig2.",
        ),
    ] = True,
    force: Annotated[
        bool, typer.Option("--force", help="Replace an existing --video file.")
    ] = False,
    learner: dict | None = None,
) -> None:
    """Open the live window: drive the robot with keys or a joystick while the network learns."""
    from huntgather.live.controls import KEY_SCHEMES
    from huntgather.live.render import VIEWS
    from huntgather.live.session import LiveSession
    from huntgather.live.window import NoDisplay, open_window, pygame_quit, run_window
    from huntgather.sim.presets import load_controller
    from huntgather.sim.robot import BLANK, load_robot
    from huntgather.sim.world import load_world
    from huntgather.teach.online import INITS
    from huntgather.teach.rules import RULES
    from huntgather.teach.scripted import blank_network

    rule, mode, eta, record, bound = teaching_options(rule, mode, eta, record, no_record, bindings)
    obstacle_weight = obstacle_weight_option(rule, obstacle_weight)
    options = learner_options(rule, **(learner or {}))
    keys = _choice("--keys", keys, KEY_SCHEMES) if keys is not None else bound.keys
    view = "auto" if view is None else _choice("--view", view, VIEWS[:2])
    if init is not None:
        init = _choice("--init", init, INITS)
    if init == "network" and controller is None:
        raise ValueError("--init network needs a starting network: give --controller")
    w = load_world(DRIVE_ROOM if world is None else world)
    r = load_robot(robot)
    net = blank_network(RULES[rule][0]) if controller is None else load_controller(controller)
    r.check_inputs(net.inputs, BLANK if controller is None else str(controller))
    net.name = net.name or f"taught-{rule}"

    from huntgather.live.render import Renderer
    from huntgather.live.window import VIDEO_EVERY
    from huntgather.plots.video import VideoWriter

    writer = None if video is None else VideoWriter(video, fps=60 / VIDEO_EVERY, force=force)
    compile_notice(fused=False, stepwise=True)
    try:
        open_window(Renderer.DEFAULT_SIZE)
    except NoDisplay as exc:
        _fail(str(exc))
    try:
        if record is not None:
            record.parent.mkdir(parents=True, exist_ok=True)
        if init is None:
            init = "network" if controller is not None else WINDOW_LESSON["init"]
        session = LiveSession(
            w, r, net, rule, eta, seed=seed, init=init, record=record, mode=mode, delay=delay,
            rounds=None if no_rounds else rounds, score=score, learn_hz=learn_hz,
            obstacle_weight=obstacle_weight, options=options,
        )  # fmt: skip
    except BaseException:
        pygame_quit()
        raise
    stats = run_window(session, bound, max_seconds=max_seconds, view=view, keys=keys, video=writer)
    console = _console()
    console.print(
        f"{stats['sim_seconds']:.1f} s simulated in {stats['wall_seconds']:.1f} s "
        f"({stats['fps']:.0f} frames/s, realtime x{stats['realtime_factor']:.2f}); "
        f"{session.samples} samples, gathered {session.gathered}, "
        f"collisions {session.collisions}"
    )
    saved = _save_on_quit(session)
    for line in saved:
        console.print(line)
    if session.recording is not None:
        console.print(f"recording: {session.recording}")
    if writer is not None:
        console.print(
            f"video: {video} ({stats['video_frames']} frames)"
            if stats["video_frames"]
            else "video: no frames, nothing written"
        )


def _save_on_quit(session) -> list[str]:
    """Save the taught controller (and the best the live score kept) beside the recording.

    The files get names no other file has; returns what to print.
    """
    from datetime import UTC, datetime

    where = Path(session.recording).parent if session.recording else Path.cwd()
    stamp = datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    lines = []
    if session.samples:
        final = _free(where / f"controller-{stamp}.yaml")
        lines.append(f"controller: {session.save_controller(final)}")
        best = session.save_best(_free(where / f"controller-{stamp}-best.yaml"))
        if best is not None:
            lines.append(f"best scored: {best}")
        if session.recording is not None:
            lines.append(f"re-learn it: huntgather replay {session.recording} --passes 5")
            if session.could_keep_rests:  # the option the live score's advice names
                lines.append(
                    "or keep your rests at a ball: "
                    f"huntgather replay {session.recording} --keep-rests"
                )
    return lines


def _free(path: Path) -> Path:
    """path, or path with -2, -3, ... when it exists: nothing is overwritten."""
    n, out = 2, path
    while out.exists():
        out = path.with_name(f"{path.stem}-{n}{path.suffix}")
        n += 1
    return out
