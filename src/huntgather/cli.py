"""The ``huntgather`` command: run one episode, list presets, reproduce the paper's figures.

Bad input (a config file with a problem, a missing file, an unknown preset or experiment, a bad
argument) ends with one red line on stderr, ``error: <message>``, and exit status 2; never a
traceback. Typer's own usage errors exit 2 as well.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn
from rich.table import Table
from rich.text import Text

from huntgather import __version__
from huntgather.config import ConfigError
from huntgather.presets import PRESETS, load_controller, preset_names
from huntgather.robot import load_robot
from huntgather.runner import run as run_episode
from huntgather.world import PlacementError, load_world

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


def _console() -> Console:
    """A console on the current stdout that never wraps lines."""
    return Console(soft_wrap=True)


@app.command("run")
def run_command(
    world: Annotated[Path, typer.Option("--world", help="World file (YAML).")],
    robot: Annotated[
        Path | None, typer.Option("--robot", help="Robot file (YAML); default: the paper's.")
    ] = None,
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
        list[str] | None, typer.Argument(help="Experiments: fig1 fig2 fig3 fig4, or all.")
    ] = None,
    out: Annotated[Path, typer.Option("--out", help="Output directory.")] = Path("out"),
) -> None:
    """Reproduce the paper's figures and write DIR/report.md and DIR/results.json."""
    from huntgather.experiments import EXPERIMENTS, resolve
    from huntgather.report import write_report

    keys = resolve(list(names or ["all"]))
    out.mkdir(parents=True, exist_ok=True)
    console = _console()
    started = time.perf_counter()
    sections, timings = [], {}
    columns = (
        SpinnerColumn(),
        TextColumn("[bold]{task.fields[key]}"),
        TextColumn("{task.description}"),
        TimeElapsedColumn(),
    )
    with Progress(*columns, console=console) as progress:
        tasks = {k: progress.add_task("waiting", total=1, key=k) for k in keys}
        for key in keys:
            task = tasks[key]
            progress.start_task(task)
            t0 = time.perf_counter()

            def status(message: str, task: int = task) -> None:
                progress.update(task, description=message)

            sections.append(EXPERIMENTS[key].run(out, status))
            timings[key] = round(time.perf_counter() - t0, 2)
            progress.update(task, completed=1, description=f"done in {timings[key]:.1f} s")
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


if __name__ == "__main__":
    main()
