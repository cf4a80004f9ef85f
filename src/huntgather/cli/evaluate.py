"""``huntgather eval``: a controller on many random worlds, with confidence intervals.

Bad input raises ValueError naming the option, which the entry point turns into one line and
exit status 2.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.table import Table

from huntgather.cli.common import (
    JobsOption,
    JsonOption,
    RobotOption,
    _console,
    app,
    compile_notice,
    load_pair,
    progress_bar,
)
from huntgather.cli.option_limits import ForceOption, evaluation_bytes, fresh_output
from huntgather.config.limits import check_memory

if TYPE_CHECKING:
    from huntgather.evaluate.evaluation import Evaluation
    from huntgather.sim.network import Network
    from huntgather.sim.robot import Robot

#: The sweeps behind ``--plots``: obstacle densities, and sensor ranges (m).
PLOT_DENSITIES = (0, 2, 4, 6, 8, 10, 12)
PLOT_RANGES = (0.5, 0.75, 1.0, 1.25, 1.5)
#: The plot sweeps run at most this many of the evaluation's seeds per point.
PLOT_WORLDS = 50


def _num(value: float, digits: int = 4) -> str:
    return f"{value:.{digits}g}" if math.isfinite(value) else "—"


def summary_table(title: str, aggregates: dict, level: float, caption: str = "") -> Table:
    """One row per shown metric: mean, interval, spread and how many worlds had a value."""
    from huntgather.evaluate.evaluation import AGGREGATED

    table = Table(title=title, caption=caption)
    table.add_column("metric", no_wrap=True)
    for name in ("mean", f"{level:.0%} CI", "std", "n"):
        table.add_column(name, justify="right", no_wrap=True)
    for name in AGGREGATED:
        if name == "collisions":  # the raw count: the rate per minute is shown
            continue
        s = aggregates[name]
        ci = f"[{_num(s.ci_low, 3)}, {_num(s.ci_high, 3)}]" if math.isfinite(s.ci_low) else "—"
        table.add_row(name, _num(s.mean), ci, _num(s.std, 3), str(s.n))
    return table


@app.command("eval")
def eval_command(
    controller: Annotated[
        str, typer.Option("--controller", help="Preset name or controller file (YAML).")
    ] = "paper-fig2",
    worlds: Annotated[int, typer.Option("--worlds", help="Random worlds to run.")] = 100,
    seconds: Annotated[float, typer.Option("--seconds", help="Simulated seconds each.")] = 60.0,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the first world.")] = 0,
    robot: RobotOption = None,
    density: Annotated[int, typer.Option("--density", help="Random obstacles per world.")] = 6,
    targets: Annotated[int, typer.Option("--targets", help="Random targets per world.")] = 4,
    json_path: JsonOption = None,
    plots: Annotated[
        Path | None,
        typer.Option("--plots", help="Write distribution and density/range sweep figures here."),
    ] = None,
    jobs: JobsOption = 1,
    force: ForceOption = False,
) -> None:
    """Evaluate a controller on random 4 m x 4 m worlds (seeds K .. K+N−1): means, 95 % CIs."""
    from huntgather.evaluate.evaluation import (
        INTERVAL_METHOD,
        PROPORTION_METHOD,
        PROPORTIONS,
        evaluate_controller,
        write_json,
    )

    check_memory(evaluation_bytes(worlds), f"--worlds {worlds}")
    fresh_output(json_path, "--json", force)
    net, bot = load_pair(controller, robot)
    compile_notice()
    with progress_bar(f"eval {net.name or controller}", worlds) as done:
        result = evaluate_controller(
            net, bot, worlds, seconds, seed, density, targets, jobs, progress=done
        )
    level = result.settings["level"]
    caption = (
        f"{INTERVAL_METHOD} intervals for the mean; {PROPORTION_METHOD} for "
        f"{', '.join(PROPORTIONS)}"
    )
    if result.unplaced:
        caption += f"; {result.unplaced} world(s) could not be laid out and are left out"
    title = (
        f"{net.name or controller}: {worlds} worlds ({density} obstacles, {targets} targets), "
        f"seeds {seed}..{seed + worlds - 1}, {seconds:g} s"
    )
    console = _console()
    console.print(summary_table(title, result.aggregates, level, caption))
    data = result.to_dict()
    if plots is not None:
        data["sweeps"] = _plot(result, net, bot, plots, seed, seconds, density, targets, jobs)
    if json_path is not None:
        console.print(f"wrote {write_json(json_path, data)}")


def _plot(
    result: Evaluation,
    net: Network,
    bot: Robot,
    out: Path,
    seed: int,
    seconds: float,
    density: int,
    targets: int,
    jobs: int,
) -> dict:
    """Run the two sweeps behind the figures, write them, and return their summaries."""
    from huntgather.evaluate.sweep import run_sweep
    from huntgather.plots.metrics import write_evaluation_plots

    seeds = list(range(seed, seed + min(PLOT_WORLDS, result.settings["worlds"])))
    label = net.name or "controller"
    nets = {label: net}
    with progress_bar("density sweep", len(PLOT_DENSITIES) * len(seeds)) as done:
        by_density = run_sweep(
            nets, bot, PLOT_DENSITIES, [None], seeds, seconds, targets, jobs, progress=done
        )
    with progress_bar("range sweep", len(PLOT_RANGES) * len(seeds)) as done:
        by_range = run_sweep(
            nets, bot, [density], PLOT_RANGES, seeds, seconds, targets, jobs, progress=done
        )
    for path in write_evaluation_plots(result, out, by_density, by_range):
        _console().print(f"wrote {path}")
    return {"density": by_density.to_dict(), "range": by_range.to_dict()}
