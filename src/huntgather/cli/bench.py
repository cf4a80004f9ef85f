"""``huntgather bench``: engine, learning and evaluation throughput on this machine."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from huntgather.cli.common import JsonOption, app, parse_list, wide_console
from huntgather.config.limits import check_int


def _rate(value: float) -> str:
    return f"{value:,.0f}"


def _on(threads: int) -> str:
    return f", {threads} thread" + ("s" if threads > 1 else "")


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
            f"batch: {b['robots']} robot" + ("s" if b["robots"] > 1 else "") + _on(b["threads"]),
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
        f"evaluation: {ev['worlds']} worlds × {ev['steps']} steps" + _on(ev["threads"]),
        f"(layouts alone: {ev['placement_seconds']:.2f} s)",
        f"{ev['seconds']:.2f}",
        f"{ev['episodes_per_second']:,.1f} episodes",
    )
    c = result["compile"]
    table.add_row(
        "run: first call "
        + ("(compiled)" if c["run_first_call_compiled"] else "(from the cache)")
        + " / warm",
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
    if c["cold_start"] is not None:
        cold = c["cold_start"]
        table.add_row(
            "cold start: first run / whole process",
            "empty cache, 5 steps",
            f"{cold['run_first_call_seconds']:.1f} / {cold['process_seconds']:.1f}",
            "",
        )
    window = result.get("window")
    if window is not None:
        scoring = window["scoring_fps"]
        table.add_row(
            "live window, live score running (headless)",
            f"{window['frames']} frames, {window['sim_seconds']:g} s driven",
            f"{window['seconds']:.2f}",
            f"{window['fps']:.1f} frames (cap {window['cap']})"
            + ("" if scoring is None else f"; {scoring:.1f} while scoring"),
        )
    return table


def best_table(result: dict) -> Table:
    """The fastest batch on each thread count: the figures the engine is judged by."""
    table = Table(title="best batch")
    for name in ("threads", "robots", "robot-steps per second"):
        table.add_column(name, justify="right")
    for n in sorted({b["threads"] for b in result["batches"]}):
        best = max(
            (b for b in result["batches"] if b["threads"] == n),
            key=lambda b: b["robot_steps_per_second"],
        )
        table.add_row(str(n), str(best["robots"]), _rate(best["robot_steps_per_second"]))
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
    threads: Annotated[
        str | None,
        typer.Option(
            help="Thread counts to measure batches on, comma-separated (default: 1 and all)."
        ),
    ] = None,
    cold: Annotated[
        bool | None,
        typer.Option(
            "--cold/--no-cold",
            help="Also time the first run in a fresh process with an empty kernel cache "
            "(default: yes, except with --quick).",
        ),
    ] = None,
    repeats: Annotated[
        int | None,
        typer.Option(
            help="Take each engine and evaluation timing as the best of this many runs "
            "(default: 3, or 1 with --quick; more on a busy machine).",
        ),
    ] = None,
    window: Annotated[
        bool,
        typer.Option(
            "--window",
            help="Also measure the live window's frames per second while a script drives it "
            "and the live score runs (headless).",
        ),
    ] = False,
) -> None:
    """Measure robot-steps/s (1 to 16384 robots), learning updates/s and evaluations/s."""
    from huntgather.evaluate.benchmarks import run_benchmarks
    from huntgather.evaluate.evaluation import write_json

    counts = None
    if threads is not None:
        listed = parse_list("--threads", threads, int, "1,2")
        counts = [check_int("jobs", n, "--threads") for n in listed]
    with Console(stderr=True).status("benchmarking") as status:
        result = run_benchmarks(
            quick,
            lambda what: status.update(f"benchmarking: {what}"),
            counts,
            cold,
            repeats,
            window,
        )
    console = wide_console()
    console.print(throughput_table(result))
    console.print(best_table(result))
    console.print(machine_table(result))
    if json_path is not None:
        console.print(f"wrote {write_json(Path(json_path), result)}")
