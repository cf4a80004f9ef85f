"""``huntgather run``, ``presets`` and ``reproduce``: episodes and the paper's figures."""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.table import Table
from rich.text import Text

from huntgather.cli.common import (
    RobotOption,
    WorldOption,
    _console,
    app,
    compile_notice,
)
from huntgather.cli.option_limits import episode_bytes
from huntgather.config.limits import check_memory

if TYPE_CHECKING:
    from rich.progress import TaskID

    from huntgather.experiments.base import Section

#: What `reproduce` can run, for its --help (the experiments package is not imported for help;
#: a test checks this against `huntgather.experiments.EXPERIMENTS` and `GROUPS`).
EXPERIMENT_NAMES = (
    "fig1 ... fig6, correcting, study, teaching, corgi, scale, experience, separable, "
    "claims (experience and separable), or all"
)


@app.command("run")
def run_command(
    world: WorldOption,
    robot: RobotOption = None,
    controller: Annotated[
        str, typer.Option("--controller", help="Preset name or controller file (YAML).")
    ] = "paper-fig2",
    seconds: Annotated[float, typer.Option("--seconds", help="Simulated seconds.")] = 60.0,
    seed: Annotated[int, typer.Option("--seed", help="Seed for random objects and noise.")] = 0,
    out: Annotated[
        Path,
        typer.Option(
            "--out", help="Output directory; its episode.json and episode.png are replaced."
        ),
    ] = Path("out/run"),
    video: Annotated[
        Path | None,
        typer.Option(
            "--video",
            help="Also write the episode as an animation, FILE.gif or FILE.mp4 (15 frames a "
            r"simulated second; a long run plays faster); MP4 needs huntgather\[video].",
        ),
    ] = None,
    force: Annotated[
        bool, typer.Option("--force", help="Replace an existing --video file.")
    ] = False,
) -> None:
    """Run one episode; write DIR/episode.json and DIR/episode.png and print its metrics."""
    from huntgather.plots.trajectory import plot_episode, save
    from huntgather.sim.presets import load_controller
    from huntgather.sim.robot import load_robot
    from huntgather.sim.runner import run as run_episode
    from huntgather.sim.world import load_world

    writer = _video_writer(video, force)
    w, r, net = load_world(world), load_robot(robot), load_controller(controller)
    r.check_inputs(net.inputs, controller)
    check_memory(episode_bytes(seconds, r.n_sensors, net.n_units), f"--seconds {seconds:g}")
    compile_notice()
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
    if writer is not None:
        from huntgather.plots.animation import write_video

        made = write_video(episode, r, writer, f"{net.name or controller} in {name}, seed {seed}")
        pace = "" if abs(made.speed - 1) < 0.01 else f", played x{made.speed:.2g}"
        console.print(f"wrote {made.path} ({made.frames} frames{pace})")


def _video_writer(video: Path | None, force: bool):
    """The writer for --video, checked before any work (format, encoder, an existing file)."""
    if video is None:
        return None
    from huntgather.cli.option_limits import fresh_output
    from huntgather.plots.animation import VIDEO_FPS
    from huntgather.plots.video import VideoError, VideoWriter

    fresh_output(video, "--video", force)
    try:
        return VideoWriter(video, fps=VIDEO_FPS, force=force)
    except VideoError as exc:
        raise ValueError(f"--video {exc}") from None


@app.command("presets")
def presets_command() -> None:
    """List the hand-wired controllers: one line each, name — description."""
    from huntgather.sim.presets import PRESETS, preset_names

    console = _console()
    for name in preset_names():
        line = Text(name, style="bold")
        line.append(f" — {PRESETS[name].description or ''}")
        console.print(line)


@app.command("reproduce")
def reproduce_command(
    names: Annotated[
        list[str] | None, typer.Argument(help=f"Experiments: {EXPERIMENT_NAMES}.")
    ] = None,
    out: Annotated[Path, typer.Option("--out", help="Output directory.")] = Path("out"),
    jobs: Annotated[
        int, typer.Option("--jobs", help="Experiments run at once, each in a process.")
    ] = min(2, os.cpu_count() or 1),
) -> None:
    """Reproduce the paper's figures and write DIR/report.md and DIR/results.json."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    from huntgather.experiments import EXPERIMENTS, resolve
    from huntgather.experiments.report import write_report
    from huntgather.version import __version__

    keys = resolve(list(names or ["all"]))
    out.mkdir(parents=True, exist_ok=True)
    compile_notice(stepwise=True)
    console = _console()
    started = time.perf_counter()
    results: dict[str, Section] = {}
    timings: dict[str, float] = {}
    columns = (
        SpinnerColumn(),
        TextColumn("[bold]{task.fields[key]}"),
        TextColumn("{task.description}"),
        TimeElapsedColumn(),
    )
    with Progress(*columns, console=console) as progress:
        tasks = {k: progress.add_task("waiting", total=1, key=k, start=False) for k in keys}
        if jobs == 1 or len(keys) == 1:
            for key in keys:
                progress.start_task(tasks[key])

                def status(message: str, task: TaskID = tasks[key]) -> None:
                    progress.update(task, description=message)

                results[key], timings[key] = _timed(key, out, status)
                progress.update(
                    tasks[key], completed=1, description=f"done in {timings[key]:.1f} s"
                )
        else:
            # The slowest experiments start first, so that the workers finish together.
            order = sorted(keys, key=lambda k: -getattr(EXPERIMENTS[k], "COST", 5.0))
            # Spawned, not forked: a forked worker ends without running its exit handlers, so
            # the temporary folder joblib registers for a study's own worker processes (the
            # teaching study's) was reported as leaked at the end; and forking a process whose
            # compiled kernels' threads may be running is unsafe.
            spawn = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(max_workers=jobs, mp_context=spawn) as pool:
                futures = {pool.submit(_timed, key, out): key for key in order}
                for key in order:
                    progress.start_task(tasks[key])
                    progress.update(tasks[key], description="running")
                for future in as_completed(futures):
                    key = futures[future]
                    results[key], timings[key] = future.result()
                    progress.update(
                        tasks[key], completed=1, description=f"done in {timings[key]:.1f} s"
                    )
    sections = [results[key] for key in keys]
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


def _timed(
    key: str, out: Path, status: Callable[[str], None] | None = None
) -> tuple[Section, float]:
    """Run one experiment; its section and how long it took (used in worker processes too)."""
    from huntgather.experiments import EXPERIMENTS

    t0 = time.perf_counter()
    section = EXPERIMENTS[key].run(out, status)
    return section, round(time.perf_counter() - t0, 2)
