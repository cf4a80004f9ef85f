"""``huntgather robot``: drive or teach a real robot through the bridge."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from huntgather.cli.common import (
    BindingsOption,
    DelayOption,
    EtaOption,
    NoRecordOption,
    ObstacleWeightOption,
    RecordOption,
    RobotOption,
    _console,
    _fail,
    app,
    obstacle_weight_option,
    teaching_options,
)
from huntgather.cli.learning_options import learner_options, with_learner_options
from huntgather.teach.defaults import ROBOT_RATE_HZ, WINDOW_LESSON

if TYPE_CHECKING:
    from huntgather.sim.network import Network
    from huntgather.sim.robot import Robot


@app.command("robot")
@with_learner_options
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
    rate_hz: Annotated[
        float, typer.Option("--rate-hz", help="Control ticks per second.")
    ] = ROBOT_RATE_HZ,
    baud: Annotated[int, typer.Option("--baud", help="Serial baud rate.")] = 115200,
    local_port: Annotated[
        int, typer.Option("--local-port", help="Local UDP port to listen on; 0: any.")
    ] = 0,
    key: Annotated[
        Path | None,
        typer.Option("--key", help="Shared key file: sign lines with HMAC, not the checksum."),
    ] = None,
    teach: Annotated[
        bool,
        typer.Option(
            "--teach", help="Open the live window and teach the robot with keys or a joystick."
        ),
    ] = False,
    rule: Annotated[
        str | None,
        typer.Option(
            "--rule",
            help="With --teach: widrow-hoff or least-squares (linear units), perceptron "
            "(threshold units); default: least-squares or perceptron, by the controller's units.",
        ),
    ] = None,
    eta: EtaOption = None,
    delay: DelayOption = WINDOW_LESSON["delay"],
    obstacle_weight: ObstacleWeightOption = None,
    bindings: BindingsOption = None,
    record: RecordOption = None,
    no_record: NoRecordOption = False,
    mode: Annotated[
        str,
        typer.Option(
            "--mode", help="With --teach: start in teach (you drive) or watch (it drives)."
        ),
    ] = "teach",
    learner: dict | None = None,
) -> None:
    """Drive a real robot with a network over the line protocol (docs/protocol.md).

    With --teach, open the live window over the link and teach the robot as
    `drive` teaches the simulated one, graded keys and stick included; the
    controller's weights are the start and --seconds does not apply. The rule
    fits the controller's units unless given; --delay counts in control ticks.
    """
    from huntgather.bridge import drive_loop
    from huntgather.sim.presets import load_controller
    from huntgather.sim.robot import load_robot

    if (port is None) == (udp is None):
        raise ValueError("give exactly one of --port DEV and --udp HOST:PORT")
    if not teach:
        # the options of a lesson: without --teach the robot only drives, and nothing learns
        lesson = {
            "--rule": rule is not None,
            "--eta": eta is not None,
            "--delay": delay != WINDOW_LESSON["delay"],
            "--obstacle-weight": obstacle_weight is not None,
            "--bindings": bindings is not None,
            "--record": record is not None,
            "--no-record": no_record,
            "--mode": mode != "teach",
            **{
                "--" + name.replace("_", "-"): value not in (None, False, "constant")
                for name, value in (learner or {}).items()
            },
        }
        given = [option for option, on in lesson.items() if on]
        if given:
            raise ValueError(
                f"{given[0]} is an option of --teach; without it the controller only drives"
            )
    from huntgather.bridge.protocol import load_key

    secret = None if key is None else load_key(key)
    r, net = load_robot(robot), load_controller(controller)
    r.check_inputs(net.inputs, controller)
    if teach:
        _teach_robot(
            r,
            net,
            port,
            udp,
            baud,
            local_port,
            secret,
            rate_hz,
            rule,
            eta,
            delay,
            obstacle_weight,
            learner or {},
            bindings,
            record,
            no_record,
            mode,
        )
        return
    link, where = _open_link(r.names, port, udp, baud, local_port, secret)
    try:
        link.wait_hello()  # a board of another protocol version is refused here, in one line
        counters = drive_loop(link, net, seconds, rate_hz=rate_hz)
    finally:
        link.close()
    if link.version_error:
        raise ValueError(link.version_error)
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


def _open_link(
    names, port: str | None, udp: str | None, baud: int, local_port: int, key: bytes | None
):
    """The link to the robot board and where it is, e.g. ("serial /dev/ttyUSB0")."""
    from huntgather.bridge import SerialLink, UdpLink, parse_udp_address

    if udp is not None:
        host, udp_port = parse_udp_address(udp)
        link = UdpLink(host, udp_port, local_port=local_port, names=names, key=key)
        return link, f"udp {udp}"
    assert port is not None  # the commands take exactly one of --port and --udp
    return SerialLink(port, baud=baud, names=names, key=key), f"serial {port}"


def _teach_robot(
    r: Robot,
    net: Network,
    port: str | None,
    udp: str | None,
    baud: int,
    local_port: int,
    key: bytes | None,
    rate_hz: float,
    rule: str | None,
    eta: float | None,
    delay: float,
    obstacle_weight: float | None,
    given: dict[str, Any],
    bindings: Path | None,
    record: Path | None,
    no_record: bool,
    mode: str,
) -> None:
    """`robot --teach`: the live window over the link, with a RobotSession.

    Without --rule the rule is the one that fits the controller's units (`rule_for_units`);
    without --obstacle-weight, the rule's (`obstacle_weight_for`). given holds the learner's
    options as given (`learner_options`' arguments but the rule).
    """
    from huntgather.live.render import Renderer
    from huntgather.live.robot_session import RobotSession
    from huntgather.live.window import NoDisplay, open_window, pygame_quit, run_window
    from huntgather.teach.rules import RULES, rule_for_units

    rule = rule_for_units(net.units) if rule is None else rule
    rule, mode, eta, record, keys = teaching_options(rule, mode, eta, record, no_record, bindings)
    if RULES[rule][0] != net.units:
        raise ValueError(
            f"--rule {rule} trains {RULES[rule][0]} units; the controller has {net.units}"
        )
    weight = obstacle_weight_option(rule, obstacle_weight)
    options = learner_options(rule, **given)
    try:
        open_window(Renderer.DEFAULT_SIZE, title="huntgather robot")
    except NoDisplay as exc:
        _fail(str(exc))
    try:
        link, where = _open_link(r.names, port, udp, baud, local_port, key)
    except BaseException:
        pygame_quit()
        raise
    try:
        try:
            if record is not None:
                record.parent.mkdir(parents=True, exist_ok=True)
            session = RobotSession(
                link, r, net, rule, eta, rate_hz=rate_hz, record=record, mode=mode, delay=delay,
                obstacle_weight=weight, options=options,
            )  # fmt: skip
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
