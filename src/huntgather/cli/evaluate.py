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
    wide_console,
)
from huntgather.cli.option_limits import ForceOption, evaluation_bytes, fresh_output
from huntgather.config.limits import check_memory
from huntgather.evaluate.arena import RANDOM_OBSTACLES, RANDOM_TARGETS

if TYPE_CHECKING:
    from huntgather.evaluate.comparison import Comparison
    from huntgather.evaluate.evaluation import Evaluation, MetricSummary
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


def _interval(s: MetricSummary) -> str:
    """A mean with its interval, "1.23 [0.9, 1.5]"; the mean alone without one."""
    if not math.isfinite(s.mean):
        return "—"
    if not math.isfinite(s.ci_low):
        return _num(s.mean, 3)
    return f"{_num(s.mean, 3)} [{_num(s.ci_low, 3)}, {_num(s.ci_high, 3)}]"


def comparison_table(comparison: Comparison, title: str, caption: str = "") -> Table:
    """The comparison as a table, one row per controller.

    Each row: its worlds, each compared metric's mean and interval, and the paired difference
    from the baseline (the first row) with its interval.
    """
    from huntgather.evaluate.comparison import COMPARED

    table = Table(title=title, caption=caption)
    table.add_column("controller", no_wrap=True)
    table.add_column("worlds", justify="right")
    short = {"gathered_per_minute": "gathered/min", "collisions_per_minute": "collisions/min"}
    for name in COMPARED:
        table.add_column(short[name], justify="right", no_wrap=True)
        table.add_column(f"Δ {short[name]}", justify="right", no_wrap=True)
    table.add_column("collision-free", justify="right", no_wrap=True)
    for label, evaluation in comparison.evaluations.items():
        cells = [label, str(len(evaluation.rows) - evaluation.unplaced)]
        for name in COMPARED:
            cells.append(_interval(evaluation.aggregates[name]))
            paired = comparison.paired.get(label)
            cells.append("baseline" if paired is None else _interval(paired[name]))
        cells.append(_interval(evaluation.aggregates["collision_free"]))
        table.add_row(*cells)
    return table


@app.command("eval")
def eval_command(
    controllers: Annotated[
        list[str] | None,
        typer.Option(
            "--controller",
            help="Preset name or controller file (YAML); give it again to compare several on "
            "the same worlds, the first as the baseline. Default: paper-fig2.",
        ),
    ] = None,
    worlds: Annotated[int, typer.Option("--worlds", help="Random worlds to run.")] = 100,
    seconds: Annotated[float, typer.Option("--seconds", help="Simulated seconds each.")] = 60.0,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the first world.")] = 0,
    robot: RobotOption = None,
    density: Annotated[
        int, typer.Option("--density", help="Random obstacles per world.")
    ] = RANDOM_OBSTACLES,
    targets: Annotated[
        int, typer.Option("--targets", help="Random targets per world.")
    ] = RANDOM_TARGETS,
    json_path: JsonOption = None,
    plots: Annotated[
        Path | None,
        typer.Option(
            "--plots",
            help="Write distribution and density/range sweep figures here (one controller).",
        ),
    ] = None,
    plot: Annotated[
        Path | None,
        typer.Option("--plot", help="Write one figure of the controllers side by side, FILE.png."),
    ] = None,
    jobs: JobsOption = 1,
    force: ForceOption = False,
) -> None:
    """Evaluate controllers on random 4 m x 4 m worlds (seeds K .. K+N−1): means, 95 % CIs."""
    names = list(controllers or ["paper-fig2"])
    twice = [n for i, n in enumerate(names) if n in names[:i]]
    if twice:
        raise ValueError(f"--controller: {twice[0]!r} is given twice")
    if plots is not None and len(names) > 1:
        raise ValueError(
            "--plots: the sweep figures are of one controller; --plot FILE.png draws several "
            "side by side"
        )
    if plot is not None and plot.suffix.lower() != ".png":
        raise ValueError(f"--plot {plot}: expected a .png file")
    check_memory(evaluation_bytes(worlds * len(names)), f"--worlds {worlds}")
    fresh_output(json_path, "--json", force)
    fresh_output(plot, "--plot", force)
    pairs = [load_pair(name, robot) for name in names]
    bot = pairs[0][1]
    compile_notice()
    if len(names) == 1:
        _evaluate_one(
            names[0], pairs[0][0], bot, worlds, seconds, seed, density, targets, json_path, plots,
            plot, jobs,
        )  # fmt: skip
    else:
        _compare(
            names, [net for net, _ in pairs], bot, worlds, seconds, seed, density, targets,
            json_path, plot, jobs,
        )  # fmt: skip


def _scope(worlds: int, seed: int, seconds: float, density: int, targets: int) -> str:
    return (
        f"{worlds} worlds ({density} obstacles, {targets} targets), "
        f"seeds {seed}..{seed + worlds - 1}, {seconds:g} s"
    )


def _evaluate_one(
    controller: str, net: Network, bot: Robot, worlds: int, seconds: float, seed: int,
    density: int, targets: int, json_path: Path | None, plots: Path | None, plot: Path | None,
    jobs: int,
) -> None:  # fmt: skip
    """One controller: the metric table, and its JSON, sweep figures and --plot figure."""
    from huntgather.evaluate.evaluation import (
        INTERVAL_METHOD,
        PROPORTION_METHOD,
        PROPORTIONS,
        evaluate_controller,
        write_json,
    )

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
    title = f"{net.name or controller}: {_scope(worlds, seed, seconds, density, targets)}"
    console = _console()
    console.print(summary_table(title, result.aggregates, level, caption))
    data = result.to_dict()
    if plots is not None:
        data["sweeps"] = _plot(result, net, bot, plots, seed, seconds, density, targets, jobs)
    if plot is not None:
        from huntgather.evaluate.comparison import Comparison

        label = net.name or controller
        _write_plot(Comparison({label: result}, {}), plot, title)
    if json_path is not None:
        console.print(f"wrote {write_json(json_path, data)}")


def _compare(
    names: list[str], nets: list[Network], bot: Robot, worlds: int, seconds: float, seed: int,
    density: int, targets: int, json_path: Path | None, plot: Path | None, jobs: int,
) -> None:  # fmt: skip
    """Several controllers on the same worlds: one table, paired by world; JSON and figure."""
    from huntgather.evaluate.comparison import compare_controllers
    from huntgather.evaluate.evaluation import INTERVAL_METHOD, PROPORTION_METHOD

    labels = [net.name or name for net, name in zip(nets, names, strict=True)]
    if len(set(labels)) < len(labels):  # two files of the same network name: their paths
        labels = names
    with progress_bar("eval", worlds * len(nets)) as done:
        comparison = compare_controllers(
            dict(zip(labels, nets, strict=True)), bot, worlds, seconds, seed, density, targets,
            jobs, progress=done,
        )  # fmt: skip
    level = comparison.settings["level"]
    caption = (
        f"mean [{level:.0%} {INTERVAL_METHOD} interval]; Δ: the difference from "
        f"{comparison.baseline} world by world (paired), with its interval; collision-free: "
        f"the share of worlds, {PROPORTION_METHOD} interval"
    )
    unplaced = comparison.evaluations[comparison.baseline].unplaced
    if unplaced:
        caption += f"; {unplaced} world(s) could not be laid out and are left out"
    title = f"{len(nets)} controllers: {_scope(worlds, seed, seconds, density, targets)}"
    console = wide_console()
    console.print(comparison_table(comparison, title, caption))
    if plot is not None:
        _write_plot(comparison, plot, title)
    if json_path is not None:
        console.print(f"wrote {comparison.save_json(json_path)}")


def _write_plot(comparison: Comparison, path: Path, title: str) -> None:
    from huntgather.plots.metrics import plot_comparison
    from huntgather.plots.trajectory import save

    _console().print(f"wrote {save(plot_comparison(comparison, title), path)}")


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
