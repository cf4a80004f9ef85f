"""``huntgather sweep``: controllers × obstacle densities × sensor ranges × seeds, in parallel."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from huntgather.cli.common import (
    JsonOption,
    RobotOption,
    _fail,
    app,
    compile_notice,
    load_pair,
    parse_list,
    progress_bar,
    wide_console,
)
from huntgather.cli.option_limits import ForceOption, evaluation_bytes, fresh_output
from huntgather.config.limits import check, check_memory
from huntgather.evaluate.arena import RANDOM_TARGETS


def _cell(s: dict, name: str) -> str:
    """A metric's mean ± the half-width of its t interval, or a proportion's Wilson interval.

    The half-width is the upper one: the lower end may be cut at 0. A proportion shows its mean and
    Wilson interval.
    """
    from huntgather.evaluate.evaluation import PROPORTIONS

    m = s["metrics"][name]
    if not math.isfinite(m.mean):
        return "—"
    if not math.isfinite(m.ci_low):
        return f"{m.mean:.3g}"
    if name in PROPORTIONS:
        return f"{m.mean:.3g} [{m.ci_low:.3g}, {m.ci_high:.3g}]"
    return f"{m.mean:.3g} ± {m.ci_high - m.mean:.2g}"


@app.command("sweep")
def sweep_command(
    controllers: Annotated[
        str, typer.Option("--controllers", help="Presets or controller files, comma-separated.")
    ] = "paper-fig2,paper-fig4b",
    densities: Annotated[
        str, typer.Option("--densities", help="Random obstacles per world, e.g. 0,6,12.")
    ] = "0,6,12",
    ranges: Annotated[
        str | None,
        typer.Option("--ranges", help="Sensor ranges in metres, e.g. 0.5,1.0; default: robot's."),
    ] = None,
    seeds: Annotated[int, typer.Option("--seeds", help="Seeds (worlds) per grid point.")] = 20,
    seed: Annotated[int, typer.Option("--seed", help="The first seed.")] = 0,
    seconds: Annotated[float, typer.Option("--seconds", help="Simulated seconds each.")] = 60.0,
    targets: Annotated[
        int, typer.Option("--targets", help="Random targets per world.")
    ] = RANDOM_TARGETS,
    robot: RobotOption = None,
    jobs: Annotated[
        int | None,
        typer.Option(
            "--jobs",
            help="Worker processes: joblib's (loky) here, default 1 (this one); with "
            "--scheduler local, the Dask cluster's, default one per core.",
        ),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            help="Dask: a scheduler's address (tcp://HOST:PORT; its workers are its own), or "
            "local for a cluster of --jobs workers on this machine, started and closed here.",
        ),
    ] = None,
    json_path: JsonOption = None,
    force: ForceOption = False,
) -> None:
    """Run the grid in parallel (joblib here, or Dask with --scheduler); print a mean ± CI table."""
    from huntgather.evaluate.sweep import LOCAL_SCHEDULER, run_sweep

    if jobs is not None and scheduler not in (None, LOCAL_SCHEDULER):
        raise ValueError(
            f"--jobs: the scheduler at {scheduler} has its own workers; --jobs is for local "
            f"runs and --scheduler {LOCAL_SCHEDULER}"
        )
    names = [n.strip() for n in controllers.split(",") if n.strip()]
    if not names or len(set(names)) != len(names):
        raise ValueError(f"--controllers: expected distinct names, got {controllers!r}")
    grid_densities = parse_list("--densities", densities, int)
    for d in grid_densities:
        check("random_objects", d, "--densities")
    grid_ranges = [None] if ranges is None else parse_list("--ranges", ranges, float)
    for r in grid_ranges:
        if r is not None:
            check("sensor_range", r, "--ranges")
    total = len(names) * len(grid_densities) * len(grid_ranges) * seeds
    check_memory(evaluation_bytes(total), f"a sweep of {total} runs")
    fresh_output(None if json_path is None else Path(json_path), "--json", force)
    nets = {}
    for name in names:
        nets[name], bot = load_pair(name, robot)
    compile_notice()
    try:
        with progress_bar("sweep", total) as done:
            result = run_sweep(
                nets,
                bot,
                grid_densities,
                grid_ranges,
                range(seed, seed + seeds),
                seconds,
                targets,
                jobs,
                scheduler,
                progress=done,
            )
    except ImportError as exc:
        _fail(f"--scheduler needs dask.distributed (pip install 'huntgather[cluster]'): {exc}")
    level = result.settings["level"]
    table = Table(
        title=f"sweep: {seeds} seeds from {seed}, {seconds:g} s each "
        f"({result.settings['backend']})",
        caption=f"mean ± half-width of the {level:.0%} Student-t interval; "
        "collision-free: mean [Wilson interval]",
    )
    for column in ("controller", "density", "range (m)", "worlds"):
        table.add_column(column, justify="left" if column == "controller" else "right")
    for column in ("gathered/min", "collisions/min", "coverage", "collision-free"):
        table.add_column(column, justify="right")
    for s in result.summaries:
        shown = "robot's" if s["range"] is None else f"{s['range']:g}"
        placed = str(s["worlds"] - s["unplaced"])
        metrics = ("gathered_per_minute", "collisions_per_minute", "coverage", "collision_free")
        cells = [_cell(s, name) for name in metrics]
        table.add_row(s["controller"], str(s["density"]), shown, placed, *cells)
    console = wide_console()
    console.print(table)
    if json_path is not None:
        console.print(f"wrote {result.save_json(Path(json_path))}")
