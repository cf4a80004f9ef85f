"""The ``huntgather`` command, one module per group of commands.

It runs one episode, lists presets, reproduces the paper's figures, teaches a network by driving
it (scripted, or live in a window), replays a teaching recording, drives or teaches a real robot,
exports a recording as a dataset, evaluates, sweeps and benchmarks at scale, and compiles the
engine ahead. Each group of commands lives in its own module, which imports the library it calls
inside each command, so that ``huntgather --help`` stays light.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Annotated

import typer

from huntgather.cli import (
    bench,
    check,
    data,
    engine,
    episodes,
    evaluate,
    helptext,
    live,
    robot_link,
    sweep,
    teaching,
)
from huntgather.cli.common import EXIT_USER_ERROR, USER_ERRORS, _fail, app
from huntgather.cli.option_limits import with_limits

if TYPE_CHECKING:
    from typer._click.exceptions import UsageError

#: ``huntgather --help`` lists the commands in panels (run and look, teach, a real robot,
#: evaluate at scale, reproduce), each command with examples (helptext.PANELS, EXAMPLES).
helptext.apply(app)


def _print_version(value: bool) -> None:
    """Print the package's version and stop (read from its metadata: nothing heavy loads)."""
    if value:
        from huntgather.version import __version__

        typer.echo(f"huntgather {__version__}")
        raise typer.Exit()


@app.callback()
def _options(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_print_version, is_eager=True, help="Print the version and exit."
        ),
    ] = False,
) -> None:
    """The options before any command (the app's help text stays the one given to Typer)."""


__all__ = [
    "EXIT_USER_ERROR",
    "app",
    "bench",
    "check",
    "data",
    "engine",
    "episodes",
    "evaluate",
    "helptext",
    "live",
    "main",
    "robot_link",
    "sweep",
    "teaching",
]


def main(argv: list[str] | None = None) -> None:
    """Console entry point: run the app, turning bad input into one line and exit status 2.

    Click runs outside its standalone mode, so that its own usage errors (an unknown option, a
    value of the wrong type, a missing argument) become the same one line as every other bad
    input, not a boxed usage message.
    """
    usage_error = _usage_error()
    try:
        command = with_limits(typer.main.get_command(app))
        code = command(args=argv, prog_name="huntgather", standalone_mode=False)
    except usage_error as exc:
        _fail(" ".join(exc.format_message().split()))
    except USER_ERRORS as exc:
        _fail(" ".join(str(exc).split()) or type(exc).__name__)
    except (KeyboardInterrupt, typer.Abort):
        typer.secho("interrupted", err=True, fg=typer.colors.RED)
        sys.exit(130)
    sys.exit(code if isinstance(code, int) else 0)


def _usage_error() -> type[UsageError]:
    """Click's UsageError: typer's own copy of click where it carries one, else click's."""
    try:
        from typer._click.exceptions import UsageError
    except ImportError:  # a typer that uses click itself: the same class, from click
        from click.exceptions import UsageError  # type: ignore[assignment]
    return UsageError
