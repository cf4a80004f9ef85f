"""Shared pieces of the ``huntgather`` command: the app, common options, error reporting.

Bad input (a config file with a problem, a missing file, an unknown preset or experiment, a bad
argument) ends with one red line on stderr, ``error: <message>``, and exit status 2; never a
traceback. Typer's own usage errors exit 2 as well.
"""

from __future__ import annotations

import difflib
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NamedTuple

import typer
from rich.console import Console
from rich.table import Table

from huntgather.config import ConfigError
from huntgather.sim.network import Network
from huntgather.sim.world import PlacementError, World
from huntgather.teach.rules import RULE_DEFAULTS, RULES, check_eta

if TYPE_CHECKING:
    from huntgather.live.controls import Bindings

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
    """Tell a person at a terminal (or anyone, with force) that the engine compiles now, so the
    first run's wait is not a silent one: the loops a command uses (see
    kernels.compiled_on_disk) are not in the cache. Returns whether it told."""
    if not (force or sys.stderr.isatty()):
        return False
    from huntgather.kernels import compiled_on_disk

    if compiled_on_disk(fused, stepwise) is not False:
        return False
    typer.secho(COMPILING, err=True, dim=True)
    return True


TEACHERS = ("demonstrator", "tapping", "route")
DRIVE_MODES = ("teach", "watch")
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


class TeachingOptions(NamedTuple):
    """The live window's teaching options (`drive`, `robot --teach`), checked."""

    rule: str
    mode: str
    eta: float
    record: Path | None  # None: --no-record
    keys: Bindings


def teaching_options(
    rule: str, mode: str, eta: float | None, record: Path | None, no_record: bool,
    bindings: Path | None,
) -> TeachingOptions:  # fmt: skip
    """Check the live window's options: the rule and mode by name, eta (default: the rule's),
    the recording (default: a new timestamped file here; an existing one is refused) and the
    bindings (loaded over the defaults)."""
    from huntgather.live.controls import default_bindings, load_bindings
    from huntgather.live.session import default_recording_path

    rule = _choice("--rule", rule, list(RULES))
    mode = _choice("--mode", mode, DRIVE_MODES)
    eta = check_eta(RULE_DEFAULTS[rule]["eta"] if eta is None else eta, "--eta")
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
