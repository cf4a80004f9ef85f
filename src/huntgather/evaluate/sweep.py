"""Parameter sweeps: controller × obstacle density × sensor range × seed, run in parallel.

Every grid cell is a pure function of its parameters and its seed (``huntgather.run`` on the
random arena with that many obstacles, the robot with every sensor's range set, that seed), so
the cells can run anywhere: in this process, in local processes through joblib's loky backend,
or on a Dask cluster. Seeds of one (controller, density, range) go together through
``run_batch`` in chunks; the result is the same whichever way, and in grid order.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from huntgather.config.limits import check, check_int, check_seed
from huntgather.evaluate.arena import RANDOM_TARGETS
from huntgather.evaluate.evaluation import (
    MetricSummary,
    chunks,
    interval_record,
    random_world,
    run_seeds,
    summarise,
    with_threads,
    worker_threads,
    write_json,
)
from huntgather.sim.network import Network
from huntgather.sim.robot import Robot
from huntgather.version import __version__

if TYPE_CHECKING:
    from distributed import Client

#: Version of the sweep JSON layout; bump when a field changes meaning.
SWEEP_SCHEMA_VERSION = 2


def with_sensor_range(robot: Robot, sensor_range: float | None) -> Robot:
    """The robot with every sensor's range set to sensor_range (metres); None keeps it as it is."""
    if sensor_range is None:
        return robot
    check("sensor_range", sensor_range, "sensor range")
    sensors = [s.model_copy(update={"range": float(sensor_range)}) for s in robot.config.sensors]
    return Robot(robot.config.model_copy(update={"sensors": sensors}))


@dataclass(frozen=True)
class Task:
    """The seeds of one (controller, density, range): what one worker runs in one go."""

    controller: str
    network: Network
    robot: Robot
    density: int
    sensor_range: float | None
    targets: int
    seconds: float
    seeds: tuple[int, ...]


def run_task(task: Task) -> list[dict[str, Any]]:
    """One row per seed of task (module-level, so that workers can unpickle it)."""
    world = random_world(task.density, task.targets)
    robot = with_sensor_range(task.robot, task.sensor_range)
    rows = run_seeds(world, robot, task.network, task.seconds, task.seeds)
    cell = {"controller": task.controller, "density": task.density, "range": task.sensor_range}
    return [cell | row for row in rows]


def _serial(tasks: Sequence[Task], done: Callable[[int], None]) -> list[list[dict[str, Any]]]:
    out = []
    for task in tasks:
        out.append(run_task(task))
        done(len(task.seeds))
    return out


def _joblib(tasks: Sequence[Task], jobs: int, done: Callable[[int], None]) -> list[list]:
    from joblib import Parallel, delayed

    pool = Parallel(n_jobs=jobs, backend="loky", return_as="generator")
    threads = worker_threads(jobs)
    out = []
    calls = (delayed(with_threads)(threads, run_task, t) for t in tasks)
    for task, rows in zip(tasks, pool(calls), strict=True):
        out.append(rows)
        done(len(task.seeds))
    return out


#: The --scheduler value that starts a Dask cluster of this machine's cores for one sweep.
LOCAL_SCHEDULER = "local"
#: How that cluster is laid out: a worker process per core (n_workers, unless set here or
#: run_sweep's jobs says how many), one thread each, on this machine only; its web server takes
#: a free port (":0"), so two sweeps at once, or another cluster on 8787, do not clash.
LOCAL_CLUSTER: dict[str, Any] = {
    "threads_per_worker": 1,
    "processes": True,
    "dashboard_address": ":0",
    "host": "127.0.0.1",
}


def local_workers(jobs: int | None = None) -> int:
    """The worker processes of the "local" cluster.

    Jobs if given, else LOCAL_CLUSTER's n_workers if set there, else one per core.
    """
    if jobs is not None:
        return jobs
    return int(LOCAL_CLUSTER.get("n_workers", os.cpu_count() or 1))


def _dask(
    tasks: Sequence[Task], scheduler: Any, done: Callable[[int], None], jobs: int | None = None
) -> list[list]:
    """Run tasks on Dask: on a Client given, on a scheduler's address, or on a local cluster.

    The local cluster ("local", of local_workers(jobs) processes) is started and closed here;
    a Client given stays open.
    """
    from contextlib import ExitStack

    from distributed import Client, LocalCluster

    with ExitStack() as stack:
        if isinstance(scheduler, Client):
            client = scheduler
        elif scheduler == LOCAL_SCHEDULER:
            settings = LOCAL_CLUSTER | {"n_workers": local_workers(jobs)}
            cluster = stack.enter_context(LocalCluster(**settings))
            client = stack.enter_context(Client(cluster))
        elif isinstance(scheduler, str):
            client = stack.enter_context(Client(scheduler, timeout="10s"))
        else:
            raise TypeError(
                f"scheduler: expected an address, {LOCAL_SCHEDULER!r} or a distributed.Client,"
                f" got {type(scheduler).__name__}"
            )
        return _on_client(client, tasks, done)


def _on_client(client: Any, tasks: Sequence[Task], done: Callable[[int], None]) -> list[list]:
    """Tasks mapped over client's workers, gathered in task order as they finish."""
    from distributed import as_completed

    futures = client.map(run_task, tasks, pure=False)
    size = {f.key: len(t.seeds) for f, t in zip(futures, tasks, strict=True)}
    for future in as_completed(futures):
        done(size[future.key])
    return client.gather(futures)


@dataclass
class Sweep:
    """Rows of every grid cell, in grid order, and a summary per (controller, density, range)."""

    settings: dict[str, Any]
    rows: list[dict[str, Any]]
    summaries: list[dict[str, Any]]

    def summary(self, controller: str, density: int, sensor_range: float | None) -> dict:
        """The summary of one (controller, density, range)."""
        for s in self.summaries:
            if (s["controller"], s["density"], s["range"]) == (controller, density, sensor_range):
                return s
        raise KeyError((controller, density, sensor_range))

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready record: schema and package versions, settings, summaries, rows."""
        summaries = [
            s | {"metrics": {k: asdict(v) for k, v in s["metrics"].items()}} for s in self.summaries
        ]
        return {
            "schema_version": SWEEP_SCHEMA_VERSION,
            "huntgather_version": __version__,
            "seed": self.settings["seed"],
            "settings": self.settings,
            "interval": interval_record(self.settings["level"]),
            "summaries": summaries,
            "cells": self.rows,
        }

    def save_json(self, path: str | os.PathLike[str]) -> Path:
        """Write ``to_dict()`` atomically."""
        return write_json(path, self.to_dict())


def _summaries(rows: Sequence[dict[str, Any]], level: float) -> list[dict[str, Any]]:
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for row in rows:
        groups.setdefault((row["controller"], row["density"], row["range"]), []).append(row)
    out = []
    for (controller, density, sensor_range), group in groups.items():
        metrics: dict[str, MetricSummary] = summarise(group, level)
        out.append(
            {
                "controller": controller,
                "density": density,
                "range": sensor_range,
                "worlds": len(group),
                "unplaced": sum(not r["placed"] for r in group),
                "metrics": metrics,
            }
        )
    return out


def run_sweep(
    controllers: Mapping[str, Network],
    robot: Robot,
    densities: Sequence[int],
    ranges: Sequence[float | None],
    seeds: Sequence[int],
    seconds: float,
    targets: int = RANDOM_TARGETS,
    jobs: int | None = None,
    scheduler: str | Client | None = None,
    chunk: int = 64,
    level: float = 0.95,
    progress: Callable[[int], None] | None = None,
) -> Sweep:
    """Run the grid controllers × densities × ranges × seeds and summarise each cell group.

    Args:
        controllers: networks by the label rows carry.
        robot: the robot; each range in ranges replaces all its sensors' ranges (None: keep).
        densities: random obstacles per arena.
        ranges: sensor ranges in metres, or None for the robot's own.
        seeds: the seeds every (controller, density, range) runs.
        seconds: simulated seconds per run.
        targets: random targets per arena.
        jobs: local processes (joblib, loky backend) when no scheduler is given (None or 1
            runs here), or the worker processes of the "local" cluster (None: one per core,
            see local_workers); a scheduler at an address or a Client has its own workers.
        scheduler: where to run the tasks on Dask: a scheduler's address (e.g.
            tcp://127.0.0.1:8786), "local" for a cluster of this machine's cores started and
            closed for this sweep (LOCAL_CLUSTER), or a distributed.Client (left open).
        chunk: most seeds in one task.
        level: confidence level of the summaries' intervals.
        progress: called with the number of cells finished so far.
    """
    if not (controllers and densities and ranges and seeds):
        raise ValueError("a sweep needs at least one controller, density, range and seed")
    if jobs is not None:  # None: one worker per core
        check_int("jobs", jobs, "jobs")
    check_int("random_objects", targets, "targets")
    check("seconds", seconds, "seconds")
    for i, d in enumerate(densities):
        check_int("random_objects", d, f"densities[{i}]")
    seeds = [check_seed(s, f"seeds[{i}]") for i, s in enumerate(seeds)]
    if chunk < 1:
        raise ValueError(f"chunk: expected a whole number >= 1, got {chunk}")
    for r in ranges:
        with_sensor_range(robot, r)
    tasks = [
        Task(label, net, robot, int(d), r, targets, float(seconds), tuple(part))
        for label, net in controllers.items()
        for d in densities
        for r in ranges
        for part in chunks(seeds, chunk)
    ]
    finished = 0

    def done(n: int) -> None:
        nonlocal finished
        finished += n
        if progress is not None:
            progress(finished)

    workers = jobs or 1
    if scheduler is not None:
        if isinstance(scheduler, str) and scheduler == LOCAL_SCHEDULER:
            workers = local_workers(jobs)
        results, backend = _dask(tasks, scheduler, done, workers), "dask"
    elif workers > 1:
        results, backend = _joblib(tasks, workers, done), "loky"
    else:
        results, backend = _serial(tasks, done), "serial"
    rows = [row for part in results for row in part]
    settings = {
        "controllers": {k: v.name for k, v in controllers.items()},
        "densities": [int(d) for d in densities],
        "ranges": list(ranges),
        "seeds": [int(s) for s in seeds],
        "seed": int(seeds[0]),
        "seconds": float(seconds),
        "targets": targets,
        "robot": robot.config.model_dump(mode="json"),
        "backend": backend,
        "jobs": workers,
        "chunk": chunk,
        "level": level,
    }
    return Sweep(settings, rows, _summaries(rows, level))
