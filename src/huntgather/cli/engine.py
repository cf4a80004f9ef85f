"""``huntgather compile``: compile the engine for this machine ahead of the first run."""

from __future__ import annotations

import time

from rich.table import Table

from huntgather.cli.common import _console, app


@app.command("compile")
def compile_command() -> None:
    """Compile every part of the engine for this machine now (or find it in the cache).

    Then no later command waits for it. `make setup` runs this once after installing.
    """
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    from huntgather.evaluate.warmup import warm_up

    console = _console()
    started = time.perf_counter()
    columns = (SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn())
    with Progress(*columns, console=console, transient=True) as progress:
        task = progress.add_task("compiling", total=None)
        done = warm_up(
            note=lambda part: progress.update(task, description=f"compiling: {part.name}")
        )
    table = Table(title="huntgather compile")
    for name in ("part", "used by", "seconds", "compiled"):
        table.add_column(name, justify="right" if name in ("seconds", "compiled") else "left")
    for w in done:
        table.add_row(w.name, w.used_by, f"{w.seconds:.1f}", str(w.compiled))
    console.print(table)
    compiled = sum(w.compiled for w in done)
    took = time.perf_counter() - started
    if compiled:
        console.print(f"compiled {compiled} functions in {took:.1f} s; later runs load them")
    else:
        console.print(f"everything was compiled already (loaded in {took:.1f} s)")
