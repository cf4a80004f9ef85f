"""``huntgather bench``: engine, learning and evaluation throughput on this machine."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from huntgather.cli.common import app
from huntgather.cli.evaluate import JsonOption, wide_console


def _rate(value: float) -> str:
    return f"{value:,.0f}"


def throughput_table(result: dict) -> Table:
    """One row per measurement: the work done, the time it took, the rate."""
    table = Table(title="huntgather bench" + (" (quick)" if result["quick"] else ""))
    for name in ("measurement", "work", "seconds", "per second"):
        table.add_column(name, justify="left" if name == "measurement" else "right")
    single = result["single"]
    table.add_row(
        "run: 1 robot",
        f"{single['steps']} steps",
        f"{single['seconds']:.3f}",
        _rate(single["robot_steps_per_second"]) + " robot-steps",
    )
    for b in result["batches"]:
        table.add_row(
            f"batch: {b['robots']} robot" + ("s" if b["robots"] > 1 else ""),
            f"{b['robot_steps']:,} robot-steps",
            f"{b['seconds']:.3f}",
            _rate(b["robot_steps_per_second"]) + " robot-steps",
        )
    learning = result["learning"]
    for label, key in (("partial_fit, sample loop", "single"), ("batched learning", "batched")):
        m = learning[key]
        table.add_row(
            label,
            f"{m['updates']:,} updates",
            f"{m['seconds']:.3f}",
            _rate(m["updates_per_second"]),
        )
    ev = result["evaluation"]
    table.add_row(
        f"evaluation: {ev['worlds']} worlds × {ev['steps']} steps",
        f"(layouts alone: {ev['placement_seconds']:.2f} s)",
        f"{ev['seconds']:.2f}",
        f"{ev['episodes_per_second']:,.1f} episodes",
    )
    c = result["compile"]
    table.add_row(
        "run: first call / warm",
        "5 steps",
        f"{c['run_first_call_seconds']:.3f} / {c['run_warm_call_seconds']:.4f}",
        "",
    )
    table.add_row(
        "batched learning: first call / warm",
        "1 update",
        f"{c['learning_first_call_seconds']:.3f} / {c['learning_warm_call_seconds']:.5f}",
        "",
    )
    return table


def machine_table(result: dict) -> Table:
    """The machine and the versions the numbers were measured with."""
    m = result["machine"]
    table = Table(title="machine", show_header=False)
    table.add_column("what")
    table.add_column("value")
    table.add_row("cpu", str(m["cpu"]))
    table.add_row("cores", str(m["cores"]))
    table.add_row("numba threads", str(m["numba_threads"]))
    table.add_row("platform", str(m["platform"]))
    for name, version in m["versions"].items():
        table.add_row(name, str(version))
    return table


@app.command("bench")
def bench_command(
    json_path: JsonOption = None,
    quick: Annotated[
        bool, typer.Option("--quick", help="A seconds-long run with tiny sizes (for tests).")
    ] = False,
) -> None:
    """Measure robot-steps/s (1 to 16384 robots), learning updates/s and evaluations/s."""
    from huntgather.bench import run_benchmarks
    from huntgather.evaluation import write_json

    with Console(stderr=True).status("benchmarking") as status:
        result = run_benchmarks(quick, note=lambda what: status.update(f"benchmarking: {what}"))
    console = wide_console()
    console.print(throughput_table(result))
    console.print(machine_table(result))
    if json_path is not None:
        console.print(f"wrote {write_json(Path(json_path), result)}")
