"""``huntgather export``: a teaching recording as a Minari dataset."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from huntgather.cli.common import _console, _fail, app


@app.command("export")
def export_command(
    recording: Annotated[Path, typer.Argument(help="A teaching recording (.jsonl).")],
    dataset_id: Annotated[
        str,
        typer.Option("--dataset-id", help="Minari id, e.g. huntgather/arena-demonstrator-v0."),
    ],
    root: Annotated[
        Path | None,
        typer.Option("--root", help="Folder for the dataset; default: Minari's own."),
    ] = None,
) -> None:
    """Write a teaching recording as a Minari dataset (needs huntgather[data])."""
    try:
        from huntgather.teach.datasets import export_minari
    except ImportError as exc:
        _fail(str(exc))
    dataset = export_minari(recording, dataset_id, root)
    _console().print(
        f"wrote Minari dataset {dataset_id!r}: {dataset.total_episodes} episode, "
        f"{dataset.total_steps} steps" + ("" if root is None else f", under {root}")
    )
