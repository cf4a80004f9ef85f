"""Shared pieces of the ``huntgather`` command: the app, common options, error reporting.

Bad input (a config file with a problem, a missing file, an unknown preset or experiment, a bad
argument) ends with one red line on stderr, ``error: <message>``, and exit status 2; never a
traceback. Typer's own usage errors exit 2 as well.

Nothing heavy is imported here, nor at the top of the command modules: each command imports
the library it calls, so that ``huntgather --help`` loads neither numpy nor numba.
"""

from __future__ import annotations

import difflib
import math
import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NamedTuple

import typer
from rich.console import Console
from rich.table import Table

from huntgather.teach.defaults import WINDOW_LESSON, obstacle_weight_for

if TYPE_CHECKING:
    from huntgather.live.controls import Bindings
    from huntgather.sim.network import Network
    from huntgather.sim.robot import Robot

#: Exceptions that mean "the input was wrong", reported as one line and exit status 2. A
#: config.ConfigError (a bad file) and a sim.world.PlacementError (a world that cannot be laid
#: out) are ValueErrors.
USER_ERRORS = (ValueError, OSError)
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
    str,
    typer.Option(
        "--rule",
        help="widrow-hoff or least-squares (linear units), perceptron (threshold units).",
    ),
]
EtaOption = Annotated[
    float | None,
    typer.Option(
        "--eta", help="Learning rate; default: the paper's (0.01 / 0.5); least squares has none."
    ),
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
DelayOption = Annotated[
    float,
    typer.Option(
        "--delay",
        help="Your reaction time, s: each target is learned with what you saw this long before it.",
    ),
]
ObstacleWeightOption = Annotated[
    float | None,
    typer.Option(
        "--obstacle-weight",
        help="Least squares: each sample counts 1 + this x its highest obstacle reading; "
        f"default {WINDOW_LESSON['obstacle_weight']:g} (0: all count the same).",
    ),
]
JobsOption = Annotated[
    int, typer.Option("--jobs", help="Worker processes (joblib, loky backend); 1: this one.")
]
JsonOption = Annotated[Path | None, typer.Option("--json", help="Write the results here (JSON).")]


def _console() -> Console:
    """A console on the current stdout that never wraps lines."""
    return Console(soft_wrap=True)


def _fail(message: str) -> None:
    """One red line on stderr, then exit status 2."""
    typer.secho(f"error: {message}", err=True, fg=typer.colors.RED)
    sys.exit(EXIT_USER_ERROR)


#: Shown at a terminal when the engine is about to compile (the first run after installing).
COMPILING = (
    "compiling the engine for this machine, once: some 10 to 25 s (later runs reuse it; "
    "`huntgather compile` does every part ahead)"
)


def compile_notice(fused: bool = True, stepwise: bool = False, force: bool = False) -> bool:
    """Tell a person at a terminal (or anyone, with force) that the engine compiles now.

    It tells when the loops a command uses (see kernels.compiled_on_disk) are not in the cache, so
    that the first run's wait is not a silent one. Returns whether it told.
    """
    if not (force or sys.stderr.isatty()):
        return False
    from huntgather.kernels import compiled_on_disk

    if compiled_on_disk(fused, stepwise) is not False:
        return False
    typer.secho(COMPILING, err=True, dim=True)
    return True


DRIVE_MODES = ("teach", "watch")


def _choice(option: str, value: str, known: Sequence[str]) -> str:
    """The value if it is one of known, else a ValueError with a did-you-mean."""
    if value in known:
        return value
    close = difflib.get_close_matches(value, list(known), n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    raise ValueError(
        f"{option}: unknown {option.lstrip('-')} {value!r}{hint}; known: {', '.join(known)}"
    )


def _check_eta(eta: float) -> float:
    """The learning rate, checked where every learner's is (`teach.checks.check_eta`)."""
    from huntgather.teach.checks import check_eta

    return check_eta(eta, "--eta")


class TeachingOptions(NamedTuple):
    """The live window's teaching options (`drive`, `robot --teach`), checked."""

    rule: str
    mode: str
    eta: float
    record: Path | None  # None: --no-record
    keys: Bindings


def obstacle_weight_option(rule: str, given: float | None) -> float:
    """`--obstacle-weight` for a rule: the rule's default unless given.

    Only least squares has one: a weight given with another rule is refused in one line.
    """
    if given is None:
        return obstacle_weight_for(rule)
    if given and rule != "least-squares":
        raise ValueError(f"--obstacle-weight is a least-squares option; --rule {rule} has none")
    return given


def teaching_options(
    rule: str, mode: str, eta: float | None, record: Path | None, no_record: bool,
    bindings: Path | None,
) -> TeachingOptions:  # fmt: skip
    """Check the live window's options and gather them.

    The rule and mode are checked by name, eta defaults to the rule's, the recording to a new
    timestamped file here (an existing one is refused), and the bindings are loaded over the
    defaults.
    """
    from huntgather.live.controls import default_bindings, load_bindings
    from huntgather.live.mode_switch import default_recording_path
    from huntgather.teach.rules import RULE_DEFAULTS, RULES

    rule = _choice("--rule", rule, list(RULES))
    mode = _choice("--mode", mode, DRIVE_MODES)
    eta = _check_eta(RULE_DEFAULTS[rule]["eta"] if eta is None else eta)
    if no_record and record is not None:
        raise ValueError("give --record FILE or --no-record, not both")
    if not no_record:
        record = default_recording_path(Path.cwd()) if record is None else record
        if record.exists():
            raise ValueError(
                f"--record {record}: already exists; refusing to overwrite a recording"
            )
    keys = default_bindings() if bindings is None else load_bindings(bindings)
    return TeachingOptions(rule, mode, eta, record, keys)


def _parse_route(text: str) -> list[tuple[float, float]]:
    """The waypoints of a route written "x1,y1;x2,y2;..."."""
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


def _metric_text(value: object) -> str:
    if value is None:
        return "—"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def _weights_table(net: Network, title: str = "trained weights") -> Table:
    """One row per input (and the bias), one column per unit."""
    from huntgather.plots.teaching import unit_names
    from huntgather.teach.online import input_names

    table = Table(title=title)
    table.add_column("input")
    for label in unit_names(net.motors, net.n_units):
        table.add_column(label.replace("unit ", "V"), justify="right")
    for j, name in enumerate(input_names(net)):
        table.add_row(name, *(f"{v:.6g}" for v in net.weights[:, j]))
    table.add_row("bias θ", *(f"{v:.6g}" for v in net.bias))
    return table


def load_pair(controller: str, robot_file: Path | None) -> tuple[Network, Robot]:
    """The controller and robot, checked to fit each other before anything runs."""
    from huntgather.sim.presets import load_controller
    from huntgather.sim.robot import load_robot
    from huntgather.sim.runner import ControllerBank

    robot = load_robot(robot_file)
    net = load_controller(controller)
    robot.check_inputs(net.inputs, controller)
    ControllerBank([net], robot)
    return net, robot


@contextmanager
def progress_bar(
    description: str, total: int, show: bool | None = None
) -> Iterator[Callable[[int], None]]:
    """A rich progress bar on stderr, at a terminal only (gone when done), unless show says.

    show=True off a terminal gives the finished bar, once, at the end.

    Yields a function taking the number done so far.
    """
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
    )
    console = Console(stderr=True)
    with Progress(
        *columns,
        console=console,
        transient=console.is_terminal,
        disable=not (console.is_terminal if show is None else show),
    ) as bar:
        task = bar.add_task(description, total=total)
        yield lambda done: bar.update(task, completed=done)


def wide_console() -> Console:
    """A console on stdout that never wraps lines; 140 columns wide when not a terminal."""
    console = _console()
    if not console.is_terminal:
        console.width = max(console.width, 140)
    return console


def parse_list(option: str, text: str, kind: type, example: str = "0,6,12") -> list:
    """A comma-separated list of kind (int or float), each finite.

    A bad list is a ValueError naming option (and showing example).
    """
    items = [part.strip() for part in text.split(",") if part.strip()]
    if not items:
        raise ValueError(f"{option}: expected a comma-separated list, got {text!r}")
    out = []
    for item in items:
        try:
            value = kind(item)
            if not math.isfinite(value):
                raise ValueError
        except ValueError:
            what = "whole numbers" if kind is int else "numbers"
            raise ValueError(
                f"{option}: expected {what} like {example}, could not read {item!r}"
            ) from None
        out.append(value)
    return out
