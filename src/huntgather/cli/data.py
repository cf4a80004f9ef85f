"""``huntgather export``: a teaching recording as a Minari dataset."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from huntgather.cli.common import _console, _fail, app


@app.command("export")
def export_command(
    recordings: Annotated[
        list[Path], typer.Argument(help="Teaching recordings (.jsonl), one dataset for all.")
    ],
    dataset_id: Annotated[
        str,
        typer.Option("--dataset-id", help="Minari id, e.g. huntgather/arena-demonstrator-v0."),
    ],
    root: Annotated[
        Path | None,
        typer.Option("--root", help="Folder for the dataset; default: Minari's own."),
    ] = None,
    force: Annotated[
        bool, typer.Option("--force", help="Replace a dataset of that id if there is one.")
    ] = False,
) -> None:
    r"""Write recordings as one Minari dataset, an episode a round (needs huntgather\[data])."""
    try:
        from huntgather.teach.datasets import export_minari
    except ImportError as exc:
        _fail(str(exc))
    dataset = export_minari(recordings, dataset_id, root, force=force)
    episodes = dataset.total_episodes
    _console().print(
        f"wrote Minari dataset {dataset_id!r}: {episodes} episode{'s' * (episodes != 1)}, "
        f"{dataset.total_steps} steps" + ("" if root is None else f", under {root}")
    )
